# Run the work items of a YADE script each in its own forked process, all from one heap state.
#
# Used by every script here that runs YADE on a list of inputs: contact.py, grain.py,
# generator.py, split.py and scenes.py (also under crush.py).
#
# Why (golden/yade/README.md, "Reproducibility"): YADE's results depend on heap addresses (CGAL's
# convex_hull_3 orders its output by vertex handles), and YADE crashes on some inputs. So:
#   - the input file is read and split into one small file per item in a separate child, so
#     that parsing it (3 MB of exact rationals for the grains) leaves no trace in the heap the
#     items start from;
#   - a "zygote" child forks one child per item, one after the other, and does nothing else
#     between forks: every item starts from the same heap, and its result does not depend on
#     the other items or its position;
#   - the cyclic garbage collector is off in the zygote and the items (its runs fall at
#     allocation counts, i.e. at different moments for different positions, and a few contact
#     cases came out differently at different positions in their file; collecting at the start
#     of each item also works but costs 75 ms an item: it touches every page). So an item's
#     result depends on the item alone (checked by reversing and shuffling a file of 123 contact
#     cases: all results bit-identical);
#   - a crash (segmentation fault, heap corruption) costs only its item, which is reported with
#     the stage it was in; so does an item that gives no answer within a time limit, if the
#     caller sets one (YADE loops for ever on some inputs under some heap layouts).
# Children talk to the parent through files in a scratch directory, read after they ended.
# Standard library only.

import gc
import json
import os
import shutil
import signal
import sys
import traceback


class InputError(Exception):
    """An invalid input file (the script reports it and exits with status 2)."""


def fork_and_wait(fn, *args):
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:
        fn(*args)  # never returns
    return os.waitpid(pid, 0)[1]


def _in_path(scratch, k):
    return os.path.join(scratch, "in-%06d.json" % k)


def _out_path(scratch, k):
    return os.path.join(scratch, "out-%06d.json" % k)


def _split(prepare, scratch):
    """(In a child.) items, info = prepare(); one input file per item and index.json."""
    try:
        items, info = prepare()
        for k, item in enumerate(items):
            with open(_in_path(scratch, k), "w") as fh:
                fh.write(json.dumps(item))
        index = {"n": len(items), "info": info, "error": None, "input_error": False}
    except InputError as e:
        index = {"error": str(e), "input_error": True}
    except BaseException:  # noqa: B902 -- reported by the parent
        index = {"error": traceback.format_exc(), "input_error": False}
    with open(os.path.join(scratch, "index.json"), "w") as fh:
        fh.write(json.dumps(index))
    os._exit(0)


def _child(work, scratch, k, seconds):
    """(In a child.) Run item k (stopped by SIGALRM after `seconds`, if given); write its
    progress and result as JSON lines."""
    if seconds:
        signal.alarm(seconds)
    out = open(_out_path(scratch, k), "w")

    def stage(name):
        out.write(json.dumps({"stage": name}) + "\n")
        out.flush()
    try:
        with open(_in_path(scratch, k)) as fh:
            item = json.loads(fh.read())
        res = work(item, stage)
        out.write(json.dumps({"result": res}, allow_nan=False) + "\n")
    except BaseException:  # noqa: B902 -- any failure is reported to the parent
        out.write(json.dumps({"error": traceback.format_exc()}) + "\n")
    out.close()
    os._exit(0)


def _zygote(work, scratch, n, seconds):
    """(In a child.) Fork one child per item, one after the other; write their statuses."""
    gc.disable()
    statuses = [0] * n
    for k in range(n):
        statuses[k] = fork_and_wait(_child, work, scratch, k, seconds)
    with open(os.path.join(scratch, "status.json"), "w") as fh:
        fh.write(json.dumps(statuses))
    os._exit(0)


def run(prepare, work, scratch, seconds=None):
    """Run `work(item, stage)` on every item of `prepare()`, each in its own forked process.

    `prepare()` (run in a child) returns (items, info): JSON-able items and a JSON-able summary;
    it raises InputError for an invalid input. `work` returns a JSON-able result and calls
    `stage(name)` before each step that might crash; with `seconds`, an item still running after
    that long is stopped. Returns (info, outcomes): one per item, (item, {"result": r}) or
    (item, {"crash": "signal 11 (SIGSEGV) while <stage>"}). A Python exception in `work` is a
    bug of the script, not of YADE: it is raised here (RuntimeError)."""
    fork_and_wait(_split, prepare, scratch)
    with open(os.path.join(scratch, "index.json")) as fh:
        index = json.loads(fh.read())
    if index["error"]:
        if index["input_error"]:
            raise InputError(index["error"])
        raise RuntimeError(index["error"])
    n = index["n"]
    zst = fork_and_wait(_zygote, work, scratch, n, seconds)
    status_file = os.path.join(scratch, "status.json")
    if zst != 0 or not os.path.exists(status_file):
        raise RuntimeError("the process forking the items failed (status %d)" % zst)
    with open(status_file) as fh:
        statuses = json.loads(fh.read())
    outcomes = []
    for k in range(n):
        with open(_in_path(scratch, k)) as fh:
            item = json.loads(fh.read())
        msgs = []
        if os.path.exists(_out_path(scratch, k)):
            with open(_out_path(scratch, k)) as fh:
                msgs = [json.loads(line) for line in fh.read().splitlines() if line.strip()]
        last = msgs[-1] if msgs else {}
        if "result" in last:
            outcomes.append((item, {"result": last["result"]}))
            continue
        if "error" in last:
            raise RuntimeError("item %d: %s" % (k, last["error"]))
        status = statuses[k]
        if seconds and os.WIFSIGNALED(status) and os.WTERMSIG(status) == signal.SIGALRM:
            how = "no answer within %d s" % seconds
        elif os.WIFSIGNALED(status):
            sig = os.WTERMSIG(status)
            how = "signal %d (%s)" % (sig, signal.Signals(sig).name)
        else:
            how = "exit status %d" % os.WEXITSTATUS(status)
        outcomes.append((item, {"crash": "%s while %s" % (how, last.get("stage", "starting"))}))
    return index["info"], outcomes


def run_in(scratch, prepare, work, seconds=None):
    """run(prepare, work, scratch, seconds) in a fresh directory `scratch`, removed afterwards."""
    shutil.rmtree(scratch, ignore_errors=True)
    os.mkdir(scratch)
    try:
        return run(prepare, work, scratch, seconds)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def results(outcomes, script, name, crashed):
    """The results of run()'s outcomes, in order. A crashed item is reported on standard error
    ("SCRIPT: NAME: YADE crashed (...)", with NAME = name(item)) and stands as
    crashed(item, "YADE crashed (...)")."""
    out = []
    for item, o in outcomes:
        if "result" in o:
            out.append(o["result"])
            continue
        why = "YADE crashed (%s)" % o["crash"]
        sys.stderr.write("%s: %s: %s\n" % (script, name(item), why))
        out.append(crashed(item, why))
    return out
