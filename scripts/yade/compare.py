#!/usr/bin/env python3
"""Check a fresh YADE contact output against the checked-in one when their bytes differ.

    python3 scripts/yade/compare.py CHECKED_IN.json NEW.json EXACT.json

Used by `scripts/yade/run --check`. YADE's results depend on heap addresses (golden/yade/README.md,
"Reproducibility"): pinned runs repeat bit for bit, but a run under another heap layout is a
different sample. Its step-1 results change a lot, and through step 1 some step-2 flags too (a
contact missed on step 1 is again new on step 2; a containment whose rounded V falls on the
other side of min(V_A, V_B)); its step-2 numbers change within the error models. So this checks:
  - the header (format, YADE and CGAL versions, steps) and the case ids, in order (must match);
  - that NEW passes what tests/yade_contact.rs asserts, with the same models and bounds (those
    of golden/yade/tolerances.json, through report.py): no step-2 disagreement with the exact
    results, at most the allowed numbers (report.py's) of pairs far from the origin, never
    established, or not evaluated, no ghost contact.
It prints how many cases differ from the checked-in file, for information.
Exit status 0 when the checks pass, 1 otherwise (each failure listed).
"""

import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402  (same directory)
import report  # noqa: E402  (same directory)

FORMAT = "polyoracle-yade-contact/1"


def main(argv):
    if len(argv) != 4:
        sys.stderr.write(__doc__)
        return 2
    old, new = (json.load(open(p)) for p in argv[1:3])
    exact, _ = report.load(argv[3], report.EXACT_FORMAT, "results")
    bad = common.header_differences(old, new, ("format", "yade_version", "cgal_version", "real_type", "steps"),
                                    FORMAT)
    ids = [c["id"] for c in new["cases"]]
    if [c["id"] for c in old["cases"]] != ids:
        bad.append("case ids differ (or their order)")
    ex = {r["id"]: r for r in exact["results"] if r.get("op") == "contact"}
    if set(ex) != set(ids):
        bad.append("NEW and EXACT hold different cases")
    differ = [sum(1 for o, n in zip(old["cases"], new["cases"]) if o["steps"][k] != n["steps"][k])
              for k in range(2)] if not bad else [0, 0]
    classes = {}
    if not bad:
        for y in new["cases"]:
            e = ex[y["id"]]
            if e["status"] != "overlap":
                if y["steps"][1]["active"]:
                    bad.append("%s: ghost contact on step 2 (we: %s)" % (y["id"], e["status"]))
                continue
            c, d = report.step2_verdict(e, y)
            classes.setdefault(c, []).append((y["id"], d))
        bounds = [("disagreement", report.MAX_DISAGREEMENTS),
                  ("far from the origin", report.MAX_FAR_DISAGREEMENTS),
                  ("never established", report.MAX_NEVER_ESTABLISHED),
                  ("not evaluated", report.MAX_NOT_EVALUATED)]
        for c, mx in bounds:
            got = classes.get(c, [])
            if len(got) > mx:
                bad.append("%d step-2 overlaps classed '%s' (at most %d): %s"
                           % (len(got), c, mx, "; ".join("%s %s" % g for g in got)))
    sys.stderr.write("compare.py: %d case(s); records differing from the checked-in file: step 1 %d, "
                     "step 2 %d; step-2 classes of the new run: %s\n"
                     % (len(ids), differ[0], differ[1],
                        ", ".join("%s %d" % (c, len(v)) for c, v in sorted(classes.items()))))
    for b in bad:
        sys.stderr.write("compare.py: %s\n" % b)
    if bad:
        return 1
    sys.stderr.write("compare.py: the new run passes the checks of tests/yade_contact.rs\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
