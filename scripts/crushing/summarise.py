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
their bytes differ (another heap layout): what is stable across heap layouts, with the bounds and
reasons given at verify() below (same breakage count, each within one check interval, the load
curve before the first breakage and the peak to 1e-4, the pieces to 1e-2, an envelope after).
The standard library and polyoracle's Python package (python/, with numpy) for the CSV files.
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "python"))
import polyoracle  # noqa: E402

PLATE = 1  # the driven plate's index in scripts/crushing/make_scene.py's scenes
RUNS = ["crush_paper", "crush_vm", "crush_vm_friction"]


def columns(path, *names):
    """Columns of a CSV file as Python lists (int or float)."""
    table = polyoracle.load(path)
    return [table[n].tolist() if n != "piece_volumes" else [v.tolist() for v in table[n]] for n in names]


def plate_curve(steps, z, fz):
    """(step, displacement_mm, force_kN) per row."""
    return [(s, (z[0] - zz) * 1e3, f / 1e3) for s, zz, f in zip(steps, z, fz)]


def ours(run):
    bodies = polyoracle.load(os.path.join(run, "bodies.csv")).where(body=PLATE)
    curve = plate_curve(bodies["step"].tolist(), bodies["z"].tolist(), bodies["fz"].tolist())
    breaks = []
    for step, parent, pieces, sigma_e, f_t in zip(*columns(os.path.join(run, "breakages.csv"), "step",
                                                           "parent_volume", "piece_volumes", "sigma_e", "f_t")):
        breaks.append({"step": step, "parent_volume_cm3": parent * 1e6,
                       "piece_volumes_cm3": sorted(v * 1e6 for v in pieces),
                       "sigma_e_MPa": sigma_e / 1e6, "f_t_MPa": f_t / 1e6})
    return curve, breaks


def yade(prefix):
    curve = plate_curve(*columns(prefix + ".csv", "step", "plate_z", "fz"))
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


# The fallback check of a fresh YADE crushing run whose bytes differ from the checked-in one
# (another heap layout moves YADE's hull vertices, hence the last digits of every volume, and
# through friction and the fragments' motion more than that). Each bound is about ten times the
# largest difference measured over seven heap layouts (golden/yade/README.md, "Reproducibility"),
# and each names why the quantity is stable:
# - before the first breakage the plate load is the grain's elastic response, so it changes only
#   by YADE's rounding: measured 1.7e-6 of the peak load;
PRE_BREAKAGE_CURVE = 1e-4
# - the peak load is reached before the breakage, so the same holds: measured 0 to 1e-9;
PEAK_LOAD = 1e-4
# - the breakages are threshold crossings of a stress that rises steadily while loading; checked
#   every iterPeriod steps, a crossing moves by at most one interval; count and step: equal;
# - the pieces follow planes along the grain's principal stress directions, which the
#   history-dependent frictional forces turn a little: measured 1.5e-3 relative per piece;
PIECE_VOLUME = 1e-2
# - the pieces' sum over the parent volume is what the splitting gap removes: measured within 2e-8
#   (absolute) of the checked-in ratio;
GAP_LOSS = 1e-6
# - after the breakage the four pieces move chaotically: the load stays within an envelope of the
#   checked-in curve, measured 3.5e-2 of its peak.
POST_BREAKAGE_ENVELOPE = 0.1


def verify(checked, fresh):
    ca, a, ia = yade(checked)
    cb, b, _ = yade(fresh)
    every = ia["mapping"]["iterPeriod"]
    bad = []
    if [s for s, _, _ in ca] != [s for s, _, _ in cb]:
        bad.append("the output steps differ")
    if len(a) != len(b):
        bad.append("%d breakages, the checked-in run has %d" % (len(b), len(a)))
    for i, (x, y) in enumerate(zip(a, b)):
        if abs(x["step"] - y["step"]) > every:
            bad.append("breakage %d at step %d, checked-in %d (more than one check interval, %d)" % (i, y["step"], x["step"], every))
        p, q = x["piece_volumes_cm3"], y["piece_volumes_cm3"]
        if len(p) != len(q):
            bad.append("breakage %d: %d pieces, checked-in %d" % (i, len(q), len(p)))
            continue
        for u, v in zip(p, q):
            if abs(u - v) > PIECE_VOLUME * u:
                bad.append("breakage %d: piece %.6g cm^3, checked-in %.6g (more than %g relative)" % (i, v, u, PIECE_VOLUME))
        ra, rb = sum(p) / x["parent_volume_cm3"], sum(q) / y["parent_volume_cm3"]
        if abs(ra - rb) > GAP_LOSS:
            bad.append("breakage %d: pieces / parent %.9f, checked-in %.9f" % (i, rb, ra))
    if not bad:
        peak = max(f for _, _, f in ca)
        first = a[0]["step"] if a else None
        for (s, _, f), (_, _, g) in zip(ca, cb):
            bound = POST_BREAKAGE_ENVELOPE if first is not None and s >= first else PRE_BREAKAGE_CURVE
            if abs(f - g) > bound * peak:
                bad.append("step %d: load %.6g kN, checked-in %.6g (bound %g of the peak)" % (s, g, f, bound))
                break
        fresh_peak = max(g for _, _, g in cb)
        if abs(fresh_peak - peak) > PEAK_LOAD * peak:
            bad.append("peak load %.6g kN, checked-in %.6g" % (fresh_peak, peak))
    for m in bad:
        print("summarise.py --verify: FAIL %s" % m)
    print("summarise.py --verify: %d vs %d breakages, %s" % (len(a), len(b), "DISAGREE" if bad else "agree"))
    return 1 if bad else 0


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
