# Settle a polyoracle scene in YADE and export its state (polyoracle-state/1) on every step where
# a new contact appears and every EVERY steps, for `polyoracle audit` (scripts/yade/audit_demo
# runs this, pinned, then the audits and the summary).
#
#     PYTHONPATH=/usr/lib/x86_64-linux-gnu/yade-double/py OMP_NUM_THREADS=1 \
#         /usr/bin/python3.11 scripts/yade/audit_demo.py SCENE.json OUTDIR STEPS EVERY [MAX_STATES]
#
# The scene is built exactly as scripts/yade/scenes.py builds it (its read_scene and the same
# bodies, materials and engines), plus export_state's PyRunner just before NewtonIntegrator. At
# most MAX_STATES (default 60) states are written. Before stepping, the frame convention of the
# export is checked: pos + ori * v for YADE's local vertices v must give back the vertices each
# body was made from, up to rounding (the largest deviation relative to the body size is
# printed; more than 1e-12 is an error). Writes OUTDIR/state_STEP.json and OUTDIR/run.json (what
# was run). Standard library only, besides YADE.

import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0] if sys.argv and sys.argv[0] else __file__)))
import common  # noqa: E402  (same directory)
import export_state  # noqa: E402  (same directory)
import scenes  # noqa: E402  (same directory; importing it runs nothing)

from yade import *  # noqa: F401,F403,E402
from yade.minieigenHP import Vector3  # noqa: E402

FRAME_TOLERANCE = 1e-12


def build(sc):
    """Materials, bodies and engines as scripts/yade/scenes.py's run_scene makes them."""
    O.reset()
    mats = common.materials(sc["materials"])
    worst = 0.0
    for i, bd in enumerate(sc["bodies"]):
        b = common.polyhedron(mats[bd["material"]], bd["vertices"], bd["fixed"], 1 + i)
        b.state.vel = Vector3(*bd["velocity"])
        O.bodies.append(b)
        # The export's frame convention: world = pos + ori * v gives back the given vertices.
        world = [b.state.pos + b.state.ori * v for v in b.shape.v]
        size = max((w - b.state.pos).norm() for w in world)
        for w in world:
            d = min(sum((w[k] - g[k]) ** 2 for k in range(3)) ** 0.5 for g in bd["vertices"])
            worst = max(worst, d / size)
    if worst > FRAME_TOLERANCE:
        raise RuntimeError("pos + ori * v is %g (relative) from the given vertices" % worst)
    O.engines = common.engines(sc["damping"], tuple(sc["gravity"]))
    O.dt = sc["dt"]
    return worst


def main(argv):
    if len(argv) not in (5, 6):
        sys.stderr.write("usage: audit_demo.py SCENE.json OUTDIR STEPS EVERY [MAX_STATES]\n")
        return 2
    src, out, steps, every = argv[1], argv[2], int(argv[3]), int(argv[4])
    max_states = int(argv[5]) if len(argv) == 6 else 60
    sc = scenes.read_scene(src)
    frame = build(sc)
    written = []

    def when():
        if len(written) >= max_states:
            return False
        if O.iter % every == 0 or export_state.new_contacts():
            written.append(int(O.iter))
            return True
        return False

    export_state.insert_exporter(out, when=when)
    t0 = time.perf_counter()
    O.run(steps, True)
    seconds = time.perf_counter() - t0
    info = {"scene": os.path.basename(src), "steps": steps, "every": every, "max_states": max_states,
            "states": ["state_%08d.json" % s for s in written], "frame_check": frame,
            "yade_seconds": seconds, "header": export_state.header()}
    with open(os.path.join(out, "run.json"), "w") as fh:
        json.dump(info, fh, indent=1)
        fh.write("\n")
    sys.stderr.write("audit_demo.py: %d steps in %.1f s, %d states written to %s (frame check %.2g)\n"
                     % (steps, seconds, len(written), out, frame))
    return 0


if __name__ == "__main__" or __name__ == "yade":
    common.entry(main, "audit_demo.py", scenes.isolate.InputError)
