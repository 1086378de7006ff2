#!/usr/bin/env python3
"""The crushing test's curves and summary from both engines' outputs (scripts/crushing/run).

    python3 scripts/crushing/summarise.py OURS_DIR YADE_DIR DOCS_DIR
    python3 scripts/crushing/summarise.py --verify CHECKED_IN_PREFIX FRESH_PREFIX

OURS_DIR holds polyoracle's runs NAME/ (bodies.csv, breakages.csv) of the scenes of RUNS;
YADE_DIR holds NAME.csv and NAME.json (scripts/yade/crush.py) of those YADE ran. Writes
DOCS_DIR/series/LABEL.csv (displacement_mm, force_kN: the
driven plate's travel and the vertical load on it, every output step up to the end of the run)
and DOCS_DIR/summary.json (per run: the first breakage's step, displacement, load, parent and
piece volumes; the peak load). --verify checks a fresh YADE run against the checked-in one when
their bytes differ (another heap layout): the same number of breakages, each within one check
interval, the same piece volumes to 1e-9 relative (the splitting planes depend on the stress,
which another layout changes only in the last digits). Standard library only.
"""
import csv
import json
import os
import sys

PLATE = 1  # the driven plate's index in scripts/crushing/make_scene.py's scenes
RUNS = ["crush_paper", "crush_vm", "crush_vm_friction"]


def ours(run):
    rows = [r for r in csv.DictReader(open(os.path.join(run, "bodies.csv"))) if int(r["body"]) == PLATE]
    z0 = float(rows[0]["z"])
    curve = [(int(r["step"]), (z0 - float(r["z"])) * 1e3, float(r["fz"]) / 1e3) for r in rows]
    breaks = []
    for r in csv.DictReader(open(os.path.join(run, "breakages.csv"))):
        breaks.append({"step": int(r["step"]), "parent_volume_cm3": float(r["parent_volume"]) * 1e6,
                       "piece_volumes_cm3": sorted(float(v) * 1e6 for v in r["piece_volumes"].split()),
                       "sigma_e_MPa": float(r["sigma_e"]) / 1e6, "f_t_MPa": float(r["f_t"]) / 1e6})
    return curve, breaks


def yade(prefix):
    rows = list(csv.DictReader(open(prefix + ".csv")))
    z0 = float(rows[0]["plate_z"])
    curve = [(int(r["step"]), (z0 - float(r["plate_z"])) * 1e3, float(r["fz"]) / 1e3) for r in rows]
    info = json.load(open(prefix + ".json"))
    breaks = [{"step": b["step"], "parent_volume_cm3": b["parent_volume"] * 1e6,
               "piece_volumes_cm3": sorted(v * 1e6 for v in b["pieces"])} for b in info["breakages"]]
    return curve, breaks, info


def at(curve, step):
    """The curve's point at the last output step <= step (the load just before the breakage:
    the breakage step's own row is written after the pieces replaced the grain)."""
    best = None
    for s, d, f in curve:
        if s < step:
            best = (s, d, f)
    return best


def summary(curve, breaks):
    out = {"output_rows": len(curve), "peak_load_kN": max(f for _, _, f in curve),
           "breakages": len(breaks)}
    if breaks:
        b = breaks[0]
        s, d, f = at(curve, b["step"])
        out["first_breakage"] = dict(b, displacement_mm=d, load_kN=f, load_row_step=s)
    return out


def write_series(path, curve):
    tmp = path + ".tmp"
    with open(tmp, "w", newline="\n") as fh:
        fh.write("step,displacement_mm,force_kN\n")
        for s, d, f in curve:
            fh.write("%d,%r,%r\n" % (s, d, f))
    os.replace(tmp, path)


def verify(checked, fresh):
    _, a, ia = yade(checked)
    _, b, _ = yade(fresh)
    every = ia["mapping"]["iterPeriod"]
    ok = len(a) == len(b)
    for x, y in zip(a, b):
        ok &= abs(x["step"] - y["step"]) <= every
        ok &= len(x["piece_volumes_cm3"]) == len(y["piece_volumes_cm3"])
        ok &= all(abs(p - q) <= 1e-9 * abs(p) for p, q in zip(x["piece_volumes_cm3"], y["piece_volumes_cm3"]))
    print("summarise.py --verify: %d vs %d breakages, %s" % (len(a), len(b), "agree" if ok else "DISAGREE"))
    return 0 if ok else 1


def main(argv):
    if len(argv) == 4 and argv[1] == "--verify":
        return verify(argv[2], argv[3])
    if len(argv) != 4:
        sys.stderr.write(__doc__)
        return 2
    ours_dir, yade_dir, docs = argv[1:]
    os.makedirs(os.path.join(docs, "series"), exist_ok=True)
    doc = {"format": "polyoracle-crushing-summary/1", "runs": {}}
    for name in RUNS:
        curve, breaks = ours(os.path.join(ours_dir, name))
        write_series(os.path.join(docs, "series", "polyoracle_%s.csv" % name), curve)
        doc["runs"]["polyoracle_" + name] = summary(curve, breaks)
        if os.path.exists(os.path.join(yade_dir, name + ".json")):
            curve, breaks, info = yade(os.path.join(yade_dir, name))
            write_series(os.path.join(docs, "series", "yade_%s.csv" % name), curve)
            doc["runs"]["yade_" + name] = summary(curve, breaks)
            doc["yade"] = {"version": info["yade_version"], "cgal": info["cgal_version"]}
            doc["runs"]["yade_" + name]["mapping"] = info["mapping"]
    path = os.path.join(docs, "summary.json")
    with open(path + ".tmp", "w", newline="\n") as fh:
        json.dump(doc, fh, indent=1, sort_keys=True)
        fh.write("\n")
    os.replace(path + ".tmp", path)
    for k, v in doc["runs"].items():
        b = v.get("first_breakage")
        print("%-22s peak %.2f kN; %s" % (k, v["peak_load_kN"], "first breakage at step %d, %.3f mm, %.2f kN, pieces %s cm^3"
              % (b["step"], b["displacement_mm"], b["load_kN"], ", ".join("%.3f" % p for p in b["piece_volumes_cm3"]))
              if b else "no breakage"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
