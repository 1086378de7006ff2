"""The text of a case file, and --check: the text re-read the way an engine reads it, every
stated expectation verified."""

import json
import re
from fractions import Fraction as Fr

from exact_hull import dot

from .collect import clip_expect, expect_points
from .contact import check_contact
from .geometry import brute_hull, positively_spanning
from .split import check_split
from .voronoi import check_tiles, check_voronoi


FORMAT = "polyoracle-cases/1"


def render(f):
    lines = [json.dumps(c, ensure_ascii=True, allow_nan=False) for c in f.cases]
    return ('{"format": "' + FORMAT + '",\n "cases": [\n  ' + ",\n  ".join(lines) + "\n ]}\n")


def check_file(f, text):
    """Re-read the emitted text the way an engine does and verify the stated expectations."""
    doc = json.loads(text, parse_int=lambda s: Fr(float(s)), parse_float=lambda s: Fr(float(s)))
    plain = {c["id"]: c for c in json.loads(text)["cases"]}  # JSON types as written (hints)
    assert doc["format"] == FORMAT
    assert len(doc["cases"]) == len(f.cases)
    nchecked = 0
    tiles = {}
    for raw, (case, cert) in zip(doc["cases"], f.checks):
        cid = raw["id"]
        assert cid == case["id"] and cid
        note = raw["note"]
        exp = note.rsplit("expect: ", 1)[1] if "expect: " in note else None

        def num(v):
            return Fr(v) if isinstance(v, str) else v

        def pts(key):
            arr = raw[key]
            assert all(len(p) == 3 for p in arr), cid
            return [[num(c) for c in p] for p in arr]

        if raw["op"] in ("hull", "mass"):
            key = "points" if raw["op"] == "hull" else "vertices"
            assert exp == expect_points(pts(key)), cid
            claims = {}
            for m in re.finditer(r"(?:all )?(\d+) (?:are )?(vertices|faces)", note):
                claims[m.group(2)] = int(m.group(1))
            if claims:
                nv, nf = brute_hull(pts(key))
                assert claims.get("vertices", nv) == nv, (cid, "vertices", nv)
                assert claims.get("faces", nf) == nf, (cid, "faces", nf)
                nchecked += 1
        elif raw["op"] == "clip":
            pl = [num(c) for c in raw["plane"]]
            assert len(pl) == 4 and any(pl[:3]), cid
            assert exp == clip_expect(pts("vertices"), pl), cid
        elif raw["op"] == "halfspaces":
            planes = [[num(c) for c in p] for p in raw["planes"]]
            assert all(len(p) == 4 for p in planes), cid
            e = cert["expect"]
            w, lam = cert["witness"], cert["lam"]

            def vals(x):
                return [dot(p[:3], x) + p[3] for p in planes]

            bounded = positively_spanning([p[:3] for p in planes])
            assert e == exp, cid
            if e in ("ok", "unbounded", "degenerate"):
                v = vals(w)
                if e == "ok":  # strictly inside every plane with a nonzero normal
                    assert all(x < 0 or (x <= 0 and not any(p[:3]))
                               for x, p in zip(v, planes)), (cid, "witness not strictly inside")
                else:
                    assert all(x <= 0 for x in v), (cid, "witness outside")
                assert bounded == (e != "unbounded"), (cid, "boundedness", bounded)
            if e in ("empty", "degenerate"):
                assert len(lam) == len(planes) and all(x >= 0 for x in lam), cid
                comb = [sum(Fr(l) * p[k] for l, p in zip(lam, planes)) for k in range(4)]
                assert comb[:3] == [0, 0, 0], (cid, comb)
                if e == "empty":
                    assert comb[3] > 0, (cid, "Farkas")
                else:
                    assert comb[3] == 0, (cid, "flatness")
                    assert any(l > 0 and any(p[:3]) for l, p in zip(lam, planes)), cid
        elif raw["op"] == "contact":
            nchecked += check_contact(raw, plain[cid], exp)
        elif raw["op"] == "voronoi_cell":
            assert type(plain[cid]["index"]) is int, cid
            nchecked += check_voronoi(raw, exp, cert, tiles)
        elif raw["op"] == "split":
            nchecked += check_split(raw, plain[cid], exp, cert)
        elif raw["op"] == "grain":
            seed = plain[cid]["seed"]
            assert (type(seed) is int or seed.isdigit()) and 0 <= int(seed) < 2 ** 64, cid
            known = {"l_min", "scale", "max_rejections", "max_nuclei", "grading"}
            assert set(plain[cid].get("params", {})) <= known, cid
        else:
            raise AssertionError(cid)
    if tiles:
        check_tiles(tiles)
        print(f"  tile sets {', '.join(sorted(tiles))}: every index present, exact volumes sum "
              "to the box volume")
    return nchecked
