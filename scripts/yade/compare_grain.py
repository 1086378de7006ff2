#!/usr/bin/env python3
"""Check a fresh YADE grain or generator output against the checked-in one when their bytes differ.

    python3 scripts/yade/compare_grain.py grain CHECKED_IN.json NEW.json EXACT.json
    python3 scripts/yade/compare_grain.py generator CHECKED_IN.json NEW.json

Used by `scripts/yade/run --check`. Pinned runs repeat bit for bit; a run under another heap
layout (another YADE, Python or C library build) lays out CGAL's hulls differently, so YADE sums
its tetrahedra in another order and the last bits change (golden/yade/README.md,
"Reproducibility"). So this checks:
  - grain: the header (format, YADE and CGAL versions, real type, density) and the grain ids,
    in order; that NEW passes what tests/yade_grain.rs asserts against EXACT (the bounds of
    grain_report.py, which are the test's);
  - generator: the format and source; the same grains (index, seed, size within 1e-12, the
    target sieve size exactly), each with the same number of vertices, every vertex of NEW
    within 1e-12 sieve sizes of a vertex of the checked-in grain and back, and the sieve size
    within 1e-9 of the target.
It prints how many records differ from the checked-in file, for information.
Exit status 0 when the checks pass, 1 otherwise (each failure listed).
"""

import json
import math
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402  (same directory)
import grain_report  # noqa: E402  (same directory)

GRAIN_FORMAT = "polyoracle-yade-grain/1"
GENERATOR_FORMAT = "polyoracle-grain-vertices/1"
# Generator: vertex distance allowed between two runs, in sieve sizes (rounding: ~1e-16).
VERTEX_TOL = 1e-12
SIZE_TOL = 1e-12
SIEVE_TOL = 1e-9


def check_grain(old, new, exact):
    bad = common.header_differences(old, new, ("format", "yade_version", "cgal_version", "real_type", "density"),
                                    GRAIN_FORMAT)
    ids = [g["id"] for g in new["grains"]]
    if [g["id"] for g in old["grains"]] != ids:
        bad.append("grain ids differ (or their order)")
    differ = sum(1 for o, n in zip(old["grains"], new["grains"]) if o != n)
    if not bad:
        pairs = grain_report.pairs_of(exact["results"], new["grains"])
        bad.extend(grain_report.count_failures(pairs))
    return "%d grain(s), %d record(s) differing from the checked-in file" % (len(ids), differ), bad


def nearest(p, pts):
    return min(math.dist(p, q) for q in pts)


def check_generator(old, new):
    bad = []
    if new.get("format") != GENERATOR_FORMAT or old.get("format") != new.get("format"):
        bad.append("format: %r vs %r" % (old.get("format"), new.get("format")))
    if old.get("source") != new.get("source"):
        bad.append("source differs")
    og, ng = old["grains"], new["grains"]
    if len(og) != len(ng):
        bad.append("%d grains, checked in %d" % (len(ng), len(og)))
    differ = 0
    for o, n in zip(og, ng):
        if o != n:
            differ += 1
        at = "grain %s" % n.get("index")
        for k in ("index", "seed", "target_sieve_size"):
            if o.get(k) != n.get(k):
                bad.append("%s: %s %r vs %r" % (at, k, o.get(k), n.get(k)))
        if abs(n["size"] / o["size"] - 1) > SIZE_TOL:
            bad.append("%s: size %r vs %r" % (at, n["size"], o["size"]))
        if abs(n["sieve_size"] / n["target_sieve_size"] - 1) > SIEVE_TOL:
            bad.append("%s: sieve size %r, target %r" % (at, n["sieve_size"], n["target_sieve_size"]))
        if len(o["vertices"]) != len(n["vertices"]):
            bad.append("%s: %d vertices, checked in %d" % (at, len(n["vertices"]), len(o["vertices"])))
            continue
        tol = VERTEX_TOL * o["sieve_size"]
        far = max(max(nearest(p, o["vertices"]) for p in n["vertices"]),
                  max(nearest(p, n["vertices"]) for p in o["vertices"]))
        if far > tol:
            bad.append("%s: a vertex moved by %.3g m (allowed %.3g)" % (at, far, tol))
    return "%d grain(s), %d record(s) differing from the checked-in file" % (len(ng), differ), bad


def main(argv):
    if len(argv) == 5 and argv[1] == "grain":
        old, new = (json.load(open(p)) for p in argv[2:4])
        exact, _ = grain_report.load(argv[4], grain_report.EXACT_FORMAT, "results")
        summary, bad = check_grain(old, new, exact)
        what = "the checks of tests/yade_grain.rs"
    elif len(argv) == 4 and argv[1] == "generator":
        old, new = (json.load(open(p)) for p in argv[2:])
        summary, bad = check_generator(old, new)
        what = "the checked-in grains up to rounding"
    else:
        sys.stderr.write(__doc__)
        return 2
    sys.stderr.write("compare_grain.py: %s: %s\n" % (argv[1], summary))
    for b in bad:
        sys.stderr.write("compare_grain.py: %s\n" % b)
    if bad:
        return 1
    sys.stderr.write("compare_grain.py: the new %s output passes %s\n" % (argv[1], what))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
