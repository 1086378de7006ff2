#!/usr/bin/env python3
"""The CGAL check of the `split` pieces: the pieces of golden/exact/split.json recomputed as two
levels of `clip` cases that the CGAL oracle evaluates without any change to it.

    python3 scripts/cgal/split_cases.py level1 CASES EXACT OUT.json
    python3 scripts/cgal/split_cases.py level2 EXACT LEVEL1_RESULTS OUT.json
    python3 scripts/cgal/split_cases.py assemble CASES EXACT LEVEL1_RESULTS LEVEL2_RESULTS OUT.json

CASES is golden/cases/split.json, EXACT golden/exact/split.json (which `polyoracle golden --check`
has verified is what the code produces). The planes come from EXACT (CGAL has no eigenvalues: the
stress, the principal directions, the decision and the planes are ours alone, checked by the unit
tests, the golden tests and `scripts/gen_cases.py --check`); everything else is CGAL's. Each cut k
of EXACT is `cut_planes[k]` = [below, above]: the piece below the cut is `below` <= 0, the piece
above is `above` >= 0 (the same plane without a gap; with one, the cutting plane moved by -+ gap/2):

  level1:   per split case `ID`, the clip cases `ID/cut1-below` and `ID/cut1-above`: the case's
            own vertices cut by the below and the above plane of cut 1 (a degenerate grain, or a
            tau_max case without a cut, gets the plane x = 0 twice: the oracle reports
            `degenerate` from the vertices alone);
  level2:   per case that splits with two cuts, `ID/cut1-SIDE/cut2-below` and
            `ID/cut1-SIDE/cut2-above`: the exact vertices of CGAL's own level-1 piece on SIDE
            (below: the `below` of `ID/cut1-below`, above: the `above` of `ID/cut1-above`) cut by
            the below and the above plane of cut 2;
  assemble: the results file CGAL's golden/cgal/split.json: per case `{"id", "op": "split",
            "status", "pieces"}`, status from level 1, `pieces` (only where EXACT has pieces) in
            the documented order: one cut (below, above); two cuts (below, below), (below,
            above), (above, below), (above, above) from level 2, null where a level-1 piece is
            null.

tests/golden.rs then compares these pieces with ours value for value. Standard library only.
"""
import json
import sys

X_PLANE = ["1", "0", "0", "0"]


def load(path, fmt):
    with open(path, encoding="utf-8") as fh:
        doc = json.load(fh)
    if doc.get("format") != fmt:
        raise SystemExit(f"{path}: not a {fmt} file")
    return doc["cases" if fmt.startswith("polyoracle-cases") else "results"]


def split_results(path):
    out = []
    for r in load(path, "polyoracle-results/1"):
        if r.get("op") != "split":
            raise SystemExit(f"{path}: result {r.get('id')}: op is not split")
        if r["status"] not in ("ok", "undecided", "degenerate"):
            raise SystemExit(f"{path}: result {r['id']}: status {r['status']}")
        out.append(r)
    return out


def write_cases(path, cases):
    with open(path, "w", encoding="ascii", newline="\n") as fh:
        fh.write('{"format": "polyoracle-cases/1", "cases": [\n')
        fh.write(",\n".join(json.dumps(c) for c in cases))
        fh.write("\n]}\n")


def by_id(path):
    return {r["id"]: r for r in load(path, "polyoracle-results/1")}


def level1(cases_path, exact_path, out):
    cases = load(cases_path, "polyoracle-cases/1")
    results = split_results(exact_path)
    if [c["id"] for c in cases] != [r["id"] for r in results]:
        raise SystemExit(f"{cases_path} and {exact_path}: the ids differ")
    derived = []
    for c, r in zip(cases, results):
        cut = [X_PLANE, X_PLANE] if r["status"] == "degenerate" or not r["cut_planes"] \
            else r["cut_planes"][0]
        for side, plane in zip(("below", "above"), cut):
            derived.append({"id": f"{c['id']}/cut1-{side}", "op": "clip",
                            "vertices": c["vertices"], "plane": plane})
    write_cases(out, derived)


def level1_piece(first, rid, side):
    """CGAL's level-1 piece on `side` of cut 1 (a result block or None)."""
    return first[f"{rid}/cut1-{side}"].get(side)


def level2(exact_path, level1_path, out):
    first = by_id(level1_path)
    derived = []
    for r in split_results(exact_path):
        if "pieces" not in r or len(r["cut_planes"]) != 2:
            continue
        for side in ("below", "above"):
            piece = level1_piece(first, r["id"], side)
            if piece is None:
                continue
            for side2, plane in zip(("below", "above"), r["cut_planes"][1]):
                derived.append({"id": f"{r['id']}/cut1-{side}/cut2-{side2}", "op": "clip",
                                "vertices": [v["exact"] for v in piece["vertices"]],
                                "plane": plane})
    write_cases(out, derived)


def assemble(cases_path, exact_path, level1_path, level2_path, out):
    cases = load(cases_path, "polyoracle-cases/1")
    first, second = by_id(level1_path), by_id(level2_path)
    lines = []
    for c, r in zip(cases, split_results(exact_path)):
        assert c["id"] == r["id"]
        l1 = [first[f"{r['id']}/cut1-{side}"] for side in ("below", "above")]
        if l1[0]["status"] != l1[1]["status"]:
            raise SystemExit(f"{level1_path}: {r['id']}: the level-1 statuses differ")
        res = {"id": r["id"], "op": "split", "status": l1[0]["status"]}
        if "pieces" in r:
            pieces = []
            for side in ("below", "above"):
                piece = level1_piece(first, r["id"], side)
                if len(r["cut_planes"]) == 1:
                    pieces.append(piece)
                elif piece is None:
                    pieces += [None, None]
                else:
                    for side2 in ("below", "above"):
                        l2 = second[f"{r['id']}/cut1-{side}/cut2-{side2}"]
                        if l2["status"] != "ok":
                            raise SystemExit(f"{level2_path}: {l2['id']}: status {l2['status']}")
                        pieces.append(l2.get(side2))
            res["pieces"] = pieces
        lines.append(json.dumps(res, separators=(",", ":")))
    with open(out, "w", encoding="ascii", newline="\n") as fh:
        fh.write('{"format": "polyoracle-results/1", "results": [\n')
        fh.write(",\n".join(lines))
        fh.write("\n]}\n")


def main(argv):
    commands = {"level1": (level1, 3), "level2": (level2, 3), "assemble": (assemble, 5)}
    if not argv or argv[0] not in commands or len(argv) - 1 != commands[argv[0]][1]:
        raise SystemExit(__doc__)
    fn, _ = commands[argv[0]]
    fn(*argv[1:])


if __name__ == "__main__":
    main(sys.argv[1:])
