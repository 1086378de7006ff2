"""Write golden/cases/*.json (see the package's doc, scripts/cases/__init__.py).

    python3 scripts/gen_cases.py           # (re)write golden/cases/{hull,halfspaces,mass,clip,bench,contact,voronoi,grain,split}.json
    python3 scripts/gen_cases.py --check   # also verify every stated expectation exactly (slower)
    python3 scripts/gen_cases.py --out DIR # write somewhere else (e.g. to compare two runs)

`python3 -m cases ...` from scripts/ is the same.
"""

import os
import sys

from .bench import gen_bench
from .clip import gen_clip
from .contact import gen_contact
from .grain import gen_grain
from .halfspaces import gen_halfspaces
from .hull import gen_hull
from .mass import gen_mass
from .output import check_file, render
from .split import gen_split
from .voronoi import gen_voronoi


ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main(argv):
    out = os.path.join(ROOT, "golden", "cases")
    check = False
    i = 0
    while i < len(argv):
        if argv[i] == "--check":
            check = True
        elif argv[i] == "--out":
            i += 1
            out = argv[i]
        else:
            raise SystemExit(__doc__)
        i += 1
    files = [gen_hull(), gen_halfspaces(), gen_mass(), gen_clip(), gen_bench(), gen_contact(),
             gen_voronoi(), gen_grain(), gen_split()]
    assert [c["id"] for c in files[4].cases] == ["bench-hull-20", "bench-hull-60",
                                                  "bench-clip-20", "bench-halfspaces-2x20"]
    os.makedirs(out, exist_ok=True)
    total = 0
    for f in files:
        text = render(f)
        with open(os.path.join(out, f.name + ".json"), "w", encoding="ascii", newline="\n") as fh:
            fh.write(text)
        if check:
            nc = check_file(f, text)
        total += len(f.cases)
        what = ("statuses, certificates, hulls and hints of {} cases verified"
                if f.name == "contact" else
                "statuses of {} cases verified (witnesses, exact vertex enumeration)"
                if f.name == "voronoi" else "seeds and parameters of the cases validated"
                if f.name == "grain" else
                "hulls, stresses, eigenvalue brackets and threshold sides of {} cases verified exactly"
                if f.name == "split" else "vertex/face counts in {} notes verified")
        print(f"{f.name}.json: {len(f.cases)} cases" +
              (f" (checked; {what.format(nc)})" if check else ""))
    print(f"total: {total} cases" + (" (expectations checked)" if check else ""))


if __name__ == "__main__":
    main(sys.argv[1:])
