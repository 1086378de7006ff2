#!/usr/bin/env python3
"""The CGAL check of the grain generator: turn golden/exact/grain.json (our generated grains) into
a case file of `mass` cases, one per grain with status ok, on the grains' exact vertices.

    python3 scripts/cgal/grain_cases.py golden/exact/grain.json OUT.json

The CGAL oracle cannot run our generator; it recomputes, from the exact vertices alone, the hull
(faces, planes, loops) and the mass properties, which tests/golden.rs then compares with ours
value for value (scripts/cgal/run relabels the results' op back to `grain`). Standard library only.
"""
import json
import sys


def main(argv):
    if len(argv) != 2:
        raise SystemExit(__doc__)
    with open(argv[0], encoding="utf-8") as fh:
        results = json.load(fh)
    if results.get("format") != "polyoracle-results/1":
        raise SystemExit(f"{argv[0]}: not a polyoracle-results/1 file")
    cases = []
    for r in results["results"]:
        if r.get("op") != "grain":
            raise SystemExit(f"{argv[0]}: result {r.get('id')}: op is not grain")
        if r["status"] != "ok":
            raise SystemExit(f"{argv[0]}: result {r['id']}: status {r['status']}, expected ok")
        vertices = [v["exact"] for v in r["polyhedron"]["vertices"]]
        cases.append({"id": r["id"], "op": "mass", "vertices": vertices})
    with open(argv[1], "w", encoding="ascii", newline="\n") as fh:
        fh.write('{"format": "polyoracle-cases/1", "cases": [\n')
        fh.write(",\n".join(json.dumps(c) for c in cases))
        fh.write("\n]}\n")


if __name__ == "__main__":
    main(sys.argv[1:])
