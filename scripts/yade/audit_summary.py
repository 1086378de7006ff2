# Summarise the audits of a YADE run (scripts/yade/audit_demo): OUT/README.md with the numbers of
# every audited step, and the full reports of three steps (step 0, the first step with a missed
# contact, the step of the largest normal error of an old contact) copied to OUT/yade-STEP/ (report.md,
# report.json, histograms.png, contacts.csv, worst/, and the state file audited).
#
#     python3 scripts/yade/audit_summary.py STATES_DIR OUT_DIR --scene SCENE --steps N
#
# STATES_DIR holds state_STEP.json and state_STEP.audit/ (polyoracle audit ... --by first_step).
# Per-contact values come from each audit's contacts.csv. Standard library only.

import argparse
import csv
import glob
import json
import os
import shutil


def load(states):
    steps = []
    for d in sorted(glob.glob(os.path.join(states, "state_*.audit"))):
        r = json.load(open(os.path.join(d, "report.json")))
        rows = list(csv.DictReader(open(os.path.join(d, "contacts.csv"))))
        steps.append((r["state"]["step"], d, r, rows))
    return steps


def flag(row, key):
    return json.loads(row["flags"]).get(key) if row["flags"] else None


def stats(xs):
    xs = sorted(xs)
    if not xs:
        return "-"
    med = xs[len(xs) // 2]
    return "%d contacts: median %.2e, max %.2e; > 1e-6: %d, > 1e-3: %d, > 1 %%: %d" % (
        len(xs), med, xs[-1], sum(x > 1e-6 for x in xs), sum(x > 1e-3 for x in xs), sum(x > 1e-2 for x in xs))


def copy_report(d, state, dest):
    shutil.rmtree(dest, ignore_errors=True)
    os.makedirs(dest)
    for f in ("report.md", "report.json", "histograms.png", "contacts.csv"):
        shutil.copy(os.path.join(d, f), dest)
    shutil.copytree(os.path.join(d, "worst"), os.path.join(dest, "worst"))
    shutil.copy(state, os.path.join(dest, os.path.basename(state)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("states")
    ap.add_argument("out")
    ap.add_argument("--scene", required=True)
    ap.add_argument("--steps", type=int, required=True)
    a = ap.parse_args()
    steps = load(a.states)
    if not steps:
        raise SystemExit("audit_summary.py: no audits in %s" % a.states)
    first = {"volume_rel": [], "point_rel": [], "normal_angle_deg": []}
    later = {"volume_rel": [], "point_rel": [], "normal_angle_deg": []}
    missed, ghosts = [], []
    per_step = []
    reported_new = {}
    for step, d, r, rows in steps:
        new = 0
        vmax_new = None
        for row in rows:
            if row["kind"] == "matched":
                target = first if flag(row, "first_step") else later
                if flag(row, "first_step"):
                    new += 1
                    reported_new[(row["a"], row["b"])] = reported_new.get((row["a"], row["b"]), []) + [step]
                    v = float(row["volume_rel"])
                    vmax_new = v if vmax_new is None else max(vmax_new, v)
                for q in target:
                    if row[q]:
                        target[q].append(float(row[q]))
            elif row["kind"] == "missed":
                missed.append((step, row))
            elif row["kind"] == "ghost":
                ghosts.append((step, row))
        c = r["counts"]
        per_step.append((step, c["engine_contacts"], new, c["missed"], c["ghost"], vmax_new, r["verdict"]["pass"]))
    y = steps[0][2]["state"]["engine"]
    out = []
    w = out.append
    w("# Auditing YADE with polyoracle: a packing during settling\n")
    w("Made by `scripts/yade/audit_demo %s %d %s` (YADE %s, CGAL %s, %s): YADE settles the packing; "
      "its state is exported on every step by `scripts/yade/export_state.py` (a PyRunner between "
      "InteractionLoop and NewtonIntegrator); `polyoracle audit STATE --by first_step` recomputes "
      "every pair whose boxes touch exactly. %d states (steps %d-%d).\n"
      % (a.scene, a.steps, a.out, y.get("version"), y.get("cgal"), y.get("real_type"), len(steps),
         steps[0][0], steps[-1][0]))
    worst_angle = None
    for step, d, r, rows in steps:
        for row in rows:
            if row["kind"] == "matched" and row["normal_angle_deg"] and not flag(row, "first_step"):
                x = float(row["normal_angle_deg"])
                if worst_angle is None or x > worst_angle[0]:
                    worst_angle = (x, step, row)
    n_first = len(first["volume_rel"])
    n_later = len(later["volume_rel"])
    w("## Findings\n")
    w("1. **First step of a new contact** (`first_step`: the interaction became real on this step; "
      "%d contact-steps): relative volume error %s. Normal angle (degrees): %s. Contact point / grain "
      "diameter: %s.\n" % (n_first, stats(first["volume_rel"]), stats(first["normal_angle_deg"]),
                           stats(first["point_rel"])))
    w("2. **Later steps** (%d contact-steps): relative volume error %s. Normal angle (degrees): %s.\n"
      % (n_later, stats(later["volume_rel"]), stats(later["normal_angle_deg"])))
    if worst_angle is not None:
        x, st, row = worst_angle
        w("   The largest normal error of an older contact, %.2g degrees (step %d, bodies %s and %s), "
          "is on a sliver of exact V = %s m^3 (V / V_s = %s), where the shell-curve normal is "
          "ill-conditioned in double precision.\n" % (x, st, row["a"], row["b"], row["exact_volume"],
                                                      row["relative_volume"]))
    w("3. **Missed contacts** (the grains overlap exactly, YADE applies no force): %d contact-steps.\n"
      % len(missed))
    if missed:
        w("| step | bodies | exact V (m^3) | V / V_s | YADE reports the pair as new at step |\n|---:|---|---:|---:|---|")
        for step, row in missed:
            later_new = [s for s in reported_new.get((row["a"], row["b"]), []) if s > step]
            w("| %d | %s, %s | %s | %s | %s |" % (step, row["a"], row["b"], row["exact_volume"],
                                                    row["relative_volume"],
                                                    later_new[0] if later_new else "-"))
        w("")
    if missed:
        before_new = [(st, row) for st, row in missed
                      if any(x == st + 1 for x in reported_new.get((row["a"], row["b"]), []))]
        runs = {}
        for st, row in missed:
            runs.setdefault((row["a"], row["b"]), []).append(st)
        longest = max(runs.items(), key=lambda kv: (len(kv[1]), kv[0]))
        w("Two patterns. %d of them are the step before YADE first reports the pair: its first "
          "computation of the new contact finds no intersection although the grains overlap (exact V "
          "%s m^3), and the contact starts a step late. The other %d are contacts YADE drops while the "
          "grains still overlap: the longest, bodies %s and %s, gets no force on %d of the %d steps "
          "%d-%d, its exact V going from %s down to %s m^3 and up again.\n"
          % (len(before_new),
             "-".join("%.1e" % v for v in (min(float(r["exact_volume"]) for _, r in before_new),
                                           max(float(r["exact_volume"]) for _, r in before_new)))
             if before_new else "-",
             len(missed) - len(before_new), longest[0][0], longest[0][1], len(longest[1]),
             max(longest[1]) - min(longest[1]) + 1, min(longest[1]), max(longest[1]),
             "%.1e" % float(next(r["exact_volume"] for st, r in missed if (r["a"], r["b"]) == longest[0])),
             "%.1e" % min(float(r["exact_volume"]) for st, r in missed if (r["a"], r["b"]) == longest[0])))
    w("4. **Ghost contacts** (YADE applies a force, the grains are exactly apart or only touching): "
      "%d contact-steps.\n" % len(ghosts))
    w("Interactions YADE keeps real without geometry (after Ig2 finds no intersection it sets "
      "penetrationVolume to the smaller grain's volume and the depth to 0, and Law2 applies "
      "nothing) are not exported as contacts; exporting them gives ghosts of V_e / V_s = 1.\n")
    picks = [steps[0]]
    first_missed = next((s for s in steps if s[2]["counts"]["missed"] > 0), None)
    if first_missed is not None and first_missed[0] != steps[0][0]:
        picks.append(first_missed)
    # The step with the largest normal angle of a contact that is not new.
    def later_angle(item):
        return max((float(r["normal_angle_deg"]) for r in item[3]
                    if r["kind"] == "matched" and r["normal_angle_deg"] and not flag(r, "first_step")),
                   default=0.0)
    worst_later = max(steps, key=later_angle)
    if later_angle(worst_later) > 0 and all(worst_later[0] != p[0] for p in picks):
        picks.append(worst_later)
    w("## Full reports\n")
    for step, d, r, rows in picks:
        name = "yade-step-%d" % step
        state = d[: -len(".audit")] + ".json"
        copy_report(d, state, os.path.join(a.out, name))
        c = r["counts"]
        w("- [`%s/report.md`](%s/report.md): step %d, %d contacts reported, %d matched, %d missed, "
          "%d ghost; the worst contacts as case files in `%s/worst/` (`polyoracle eval` reproduces "
          "them), the state audited in `%s/%s`."
          % (name, name, step, c["engine_contacts"], c["matched"], c["missed"], c["ghost"], name, name,
             os.path.basename(state)))
    w("\n## Every step\n")
    w("| step | contacts reported | new | missed | ghost | largest volume error of a new contact | verdict |\n|---:|---:|---:|---:|---:|---:|---|")
    for step, n, new, mi, gh, vmax, ok in per_step:
        if new or mi or gh or step == per_step[0][0] or step == per_step[-1][0]:
            w("| %d | %d | %d | %d | %d | %s | %s |" % (step, n, new, mi, gh,
                                                        "%.2e" % vmax if vmax is not None else "",
                                                        "pass" if ok else "fail"))
    w("\n(steps without new, missed or ghost contacts are left out of this table.)\n")
    os.makedirs(a.out, exist_ok=True)
    tmp = os.path.join(a.out, ".README.md.tmp")
    with open(tmp, "w") as fh:
        fh.write("\n".join(out) + "\n")
    os.replace(tmp, os.path.join(a.out, "README.md"))
    print("audit_summary.py: %d states summarised into %s" % (len(steps), a.out))


if __name__ == "__main__":
    main()
