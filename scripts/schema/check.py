"""Validates JSON files against the JSON Schemas of golden/schema/ (draft 2020-12, the
`jsonschema` package from PyPI, pinned by scripts/setup).

    check.py [--jobs N] [--expect-invalid] FILE...   validate these files
    check.py --repo [--jobs N]                        every JSON file of the repository (git ls-files)

A file's schema comes from its "format" tag (FORMATS), or, for the formats without one, from its
name (BY_NAME). A JSON file with no schema is an error, unless NOT_POLYORACLE lists it with the
reason. Every error is printed as `FILE: JSON-PATH: message`; exit status 1 on any failure.
With --expect-invalid every file must be rejected (planted errors): a file that passes is the
failure; FILE.expect beside a file may name the JSON path and the text of the error required.
"""

import argparse
import fnmatch
import json
import os
import signal
import subprocess
import sys
from concurrent.futures import ProcessPoolExecutor

import jsonschema
import referencing
import referencing.jsonschema

REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SCHEMAS = os.path.join(REPO, "golden", "schema")

# format tag "polyoracle-NAME/1" -> (schema file NAME-1, JSON pointer of the subschema: the root)
FORMATS = {f"polyoracle-{name}/1": (f"{name}-1", "") for name in (
    "cases", "results", "state", "scene", "checkpoint", "grains", "grain-vertices", "grain-stats",
    "filter-counts", "ledger", "audit-thresholds", "audit", "oedometer", "oedometer-summary",
    "oedometer-stage")}

# Files known by their path (glob on the path relative to the repository or to a run's output
# directory, or on the base name), first match wins. A configuration file for --config holds only
# the keys it changes, and may lack the format tag.
BY_NAME = [
    ("scripts/oedometer/*.json", ("oedometer-1", "/$defs/file")),
    ("*/prep/placement.json", ("oedometer-placement-1", "")),
    ("prep/placement.json", ("oedometer-placement-1", "")),
    ("timing.json", ("oedometer-timing-1", "")),
]

# JSON files that are no polyoracle format (the binary neither reads nor writes them), each with
# why; they are written and read by the project's other programs, which check them themselves.
NOT_POLYORACLE = [
    ("golden/schema/*.schema.json",
     "the schemas themselves (each checked against the draft 2020-12 metaschema when loaded)"),
    ("golden/oracle/*.json",
     "the independent Python oracle's values (scripts/oracle/), read by tests/oracle_*.rs"),
    ("golden/yade/tolerances.json",
     "the YADE comparison's tolerances, written by hand, read and checked by"
     " tests/common/tolerances.rs and scripts/yade/tolerances.py"),
    ("golden/yade/*.json",
     "YADE's raw outputs and its generator's grains made by scripts/yade/, read by tests/yade_*.rs"
     " (golden/yade/generator.json is a polyoracle-grain-vertices/1 input and is validated)"),
    ("golden/yade/*/*.json", "YADE's raw outputs (scripts/yade/), read by tests/yade_*.rs"),
    ("docs/crushing/summary.json",
     "the crushing comparison's summary, written by scripts/crushing/ from both engines' CSVs"),
    ("docs/oedometer/yade/yade_*.json",
     "YADE's run of an oedometer load stage (scripts/yade/oedometer.py)"),
]
# Files of NOT_POLYORACLE's patterns that are polyoracle formats after all: validated.
VALIDATED_ANYWAY = ["golden/yade/generator.json"]


def load_registry():
    resources = []
    schemas = {}
    for name in sorted(os.listdir(SCHEMAS)):
        if not name.endswith(".schema.json"):
            continue
        with open(os.path.join(SCHEMAS, name)) as f:
            s = json.load(f)
        jsonschema.Draft202012Validator.check_schema(s)
        key = name[: -len(".schema.json")]
        if s.get("$id") != "urn:polyoracle:golden:" + key:
            raise SystemExit("%s: $id must be urn:polyoracle:golden:%s" % (name, key))
        schemas[key] = s
        resources.append((s["$id"], referencing.Resource.from_contents(
            s, default_specification=referencing.jsonschema.DRAFT202012)))
    return schemas, referencing.Registry().with_resources(resources)


SCHEMA_SET = None


def validator(key, pointer):
    global SCHEMA_SET
    if SCHEMA_SET is None:
        SCHEMA_SET = load_registry()
    schemas, registry = SCHEMA_SET
    if key not in schemas:
        raise KeyError("no schema golden/schema/%s.schema.json" % key)
    schema = {"$ref": "urn:polyoracle:golden:%s#%s" % (key, pointer)} if pointer else schemas[key]
    return jsonschema.Draft202012Validator(schema, registry=registry)


def matches(rel, pattern):
    return fnmatch.fnmatchcase(rel, pattern) or fnmatch.fnmatchcase(os.path.basename(rel), pattern)


def excluded(rel):
    if rel in VALIDATED_ANYWAY:
        return None
    for pattern, why in NOT_POLYORACLE:
        if fnmatch.fnmatchcase(rel, pattern):
            return why
    return None


def schema_of(rel, doc):
    fmt = doc.get("format") if isinstance(doc, dict) else None
    for pattern, target in BY_NAME:
        if matches(rel, pattern):
            return target
    if isinstance(fmt, str):
        if fmt in FORMATS:
            return FORMATS[fmt]
        raise KeyError('format "%s" has no schema' % fmt)
    raise KeyError("no format tag and no schema for its path")


def json_path(error):
    p = "$"
    for k in error.absolute_path:
        p += "[%d]" % k if isinstance(k, int) else "." + k
    return p


def check_file(args):
    """(relative path, schema, [(JSON path, message)]) of one file."""
    path, rel = args
    try:
        with open(path) as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        return rel, None, [("$", "not JSON: %s" % e)]
    try:
        key, pointer = schema_of(rel, doc)
        v = validator(key, pointer)
    except KeyError as e:
        return rel, None, [("$", e.args[0])]
    errors = []
    for e in v.iter_errors(doc):
        # The deepest cause of an anyOf/oneOf is the most telling.
        best = jsonschema.exceptions.best_match([e])
        errors.append((json_path(best), best.message[:300]))
        if len(errors) >= 50:
            break
    return rel, key + (("#" + pointer) if pointer else ""), errors


def planted_caught(path, errors):
    """With --expect-invalid: FILE.expect, if present, holds "JSON-PATH<TAB>TEXT": some error must
    be at that path with that text in its message."""
    try:
        with open(path + ".expect") as f:
            where, what = f.read().rstrip("\n").split("\t")
    except FileNotFoundError:
        return bool(errors), errors[:1]
    hits = [e for e in errors if e[0] == where and what in e[1]]
    return bool(hits), hits[:1] or [(where, "no error with %r (errors: %s)" % (what, errors[:3]))]


def quiet_interrupt():
    """Workers end on Ctrl-C without a traceback (the main process reports it)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("files", nargs="*")
    ap.add_argument("--repo", action="store_true", help="every JSON file of the repository")
    ap.add_argument("--root", help="report paths relative to this directory")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--expect-invalid", action="store_true")
    a = ap.parse_args()
    load_registry()  # the schemas must themselves be valid
    jobs = []
    skipped = []
    if a.repo:
        listed = subprocess.run(["git", "-C", REPO, "ls-files", "-z", "--", "*.json"],
                                check=True, capture_output=True).stdout.decode().split("\0")
        for rel in sorted(x for x in listed if x):
            why = excluded(rel)
            if why:
                skipped.append((rel, why))
            else:
                jobs.append((os.path.join(REPO, rel), rel))
    root = a.root or os.getcwd()
    for f in a.files:
        jobs.append((f, os.path.relpath(f, root)))
    # Largest first, so that two workers finish together.
    jobs.sort(key=lambda j: -os.path.getsize(j[0]))
    failed = 0
    by_schema = {}
    with ProcessPoolExecutor(max_workers=max(1, a.jobs), initializer=quiet_interrupt) as pool:
        for (path, _), (rel, key, errors) in zip(jobs, pool.map(check_file, jobs)):
            by_schema[key or "(none)"] = by_schema.get(key or "(none)", 0) + 1
            if a.expect_invalid:
                caught, shown = planted_caught(path, errors)
                if caught:
                    print("rejected as planted: %s: %s: %s" % (rel, shown[0][0], shown[0][1]))
                else:
                    failed += 1
                    shown = shown or [("$", "no error at all")]
                    print("%s: the planted error was not caught (schema %s): %s: %s"
                          % (rel, key, shown[0][0], shown[0][1]), file=sys.stderr)
            elif errors:
                failed += 1
                for e in errors[:10]:
                    print("%s: %s: %s" % (rel, e[0], e[1]), file=sys.stderr)
                if len(errors) > 10:
                    print("%s: (more errors not shown)" % rel, file=sys.stderr)
    if a.repo:
        for rel, why in skipped:
            print("not a polyoracle format: %s (%s)" % (rel, why))
    counts = ", ".join("%s %d" % (k, n) for k, n in sorted(by_schema.items()))
    what = "rejected" if a.expect_invalid else "valid"
    print("%d of %d files %s (%s)%s" % (len(jobs) - failed, len(jobs), what, counts,
                                      "; %d not polyoracle formats" % len(skipped) if a.repo else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        os._exit(130)
