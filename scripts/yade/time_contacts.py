# Times YADE's contact geometry (Ig2_Polyhedra_Polyhedra_PolyhedraGeom, with Ip2 and Law2) per
# pair, for the contact benchmark (scripts/bench_contact):
#
#     yade -n -x -j1 -f2 scripts/yade/time_contacts.py CASES.json REPEATS
#
# For every `contact` case: two fixed grains (as in contact.py), one step to create the contact,
# then REPEATS steps re-evaluating the existing contact, timed; minus the same steps with the two
# grains moved 100 grain sizes apart (no interaction: the engines' fixed cost). Prints
# `ID<TAB>seconds per contact` on stdout. Timing only: nothing here feeds a golden file.
import json
import os
import sys
import time
from fractions import Fraction

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0] if sys.argv and sys.argv[0] else __file__)))
import common  # noqa: E402  (same directory)

from yade import *  # noqa: F401,F403,E402

args = [a for a in sys.argv[1:] if not a.startswith("-")]
cases_path, repeats = args[0], int(args[1])


def number(x):
    return float(Fraction(x)) if isinstance(x, str) else float(x)


def scene(va, vb, shift):
    O.reset()
    mat = PolyhedraMat()
    mat.young = 2e8
    O.materials.append(mat)
    O.bodies.append(common.polyhedron(mat, va, True, 1))
    vb = [[p[0] + shift, p[1], p[2]] for p in vb]
    O.bodies.append(common.polyhedron(mat, vb, True, 2))
    O.engines = common.engines(0, (0, 0, 0))
    O.dt = 1e-6
    O.step()


def timed(n):
    t = time.perf_counter()
    for _ in range(n):
        O.step()
    return (time.perf_counter() - t) / n


with open(cases_path) as f:
    cases = json.load(f)["cases"]
for c in cases:
    if c.get("op") != "contact":
        continue
    va = [[number(x) for x in p] for p in c["a"]["vertices"]]
    vb = [[number(x) for x in p] for p in c["b"]["vertices"]]
    size = max(max(abs(x) for p in va for x in p), 1.0)
    scene(va, vb, 0.0)
    i = O.interactions[0, 1] if O.interactions.has(0, 1) else None
    if i is None or not i.isReal:
        print("%s\tnone" % c["id"], flush=True)
        continue
    with_contact = timed(repeats)
    scene(va, vb, 100.0 * size)
    baseline = timed(repeats)
    print("%s\t%.9f" % (c["id"], max(with_contact - baseline, 0.0)), flush=True)
