//! Our DEM engine and YADE's Polyhedra module on the same scenes.
//!
//! Each test runs one scene file of `scripts/scenes/` through our engine (the library: parse,
//! then step) and compares it with YADE 2023.02a's run of the same file, checked in under
//! `golden/yade/scenes/` by `scripts/yade/run` (`scripts/yade/scenes.py`; mapping, observed
//! differences and their causes in `golden/yade/README.md`, "Scenes"; figures in
//! `golden/yade/SCENES.md`). Compared: the steps with a contact force (time of first impact,
//! contact durations, bounces), the bodies at YADE's output steps (positions, velocities, angular
//! velocities, rotations since step 0), the contact forces at every step, kinetic energies and
//! the final state. Which checks each scene makes, and their tolerances, each chosen from the
//! measured difference (quoted) with a margin and a reason, are in `golden/yade/tolerances.json`
//! (`scenes`); `scripts/yade/scenes_report.py` makes the same checks with the same tolerances for
//! the report and for `scripts/yade/run --check`. A missing YADE file fails.

use polyoracle::dem::parse_scene;
use polyoracle::dem::vec::{V3, dot, mat_t_vec, norm, quat_matrix, sub};
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
mod common;
use common::tolerances::{members, value};

/// The checks, as in scenes_report.py (`checks`), each under its name in
/// golden/yade/tolerances.json ([`Check::named`]). Units: steps, m, m/s, rad/s, rad; `Rel`:
/// relative to our value (to our peak for force series).
#[derive(Clone, Copy, Debug)]
enum Check {
    /// |first step with a contact force, ours - YADE's| (steps).
    FirstContact,
    /// The contact intervals (runs of steps with a contact force): the same number, and the
    /// largest shift of an interval's first or last step (steps).
    Intervals,
    /// Largest |x_ours - x_yade| over YADE's output steps and the free bodies (m).
    Position,
    /// Largest velocity difference (m/s).
    Velocity,
    /// Largest angular velocity difference (rad/s).
    AngularVelocity,
    /// Largest angle between the two rotations since step 0 (rad).
    Rotation,
    /// Largest |sum of |F_n| at a step, ours - YADE's| over all steps / our peak sum.
    ForceSeriesRel,
    /// Largest |F_s ours - F_s YADE| over the contacts both have at a step / our peak sum of
    /// |F_n|.
    ShearRel,
    /// |peak sum of |F_n|, ours - YADE's| / ours.
    PeakForceRel,
    /// |x velocity at the end, ours - YADE's| per free body (m/s).
    FinalVx,
    /// |height at the end, ours - YADE's| per free body (m).
    FinalHeight,
    /// |kinetic energy at the end, ours - YADE's| / ours.
    KineticEndRel,
    /// |KE_end / KE_0 - 1|, each engine (a bound, not a comparison).
    EnergyChange,
    /// Largest |(v_y, v_z)| of a free body at the end, each engine (m/s).
    SidewaysSpeed,
    /// Largest |w| of a free body at the end, each engine (rad/s).
    Spin,
    /// |sum of |F_n| at the end / weight - 1| per free body, each engine.
    SupportRel,
    /// Largest |x|, |y| of a free body over the output steps, each engine (m).
    Drift,
    /// Largest |w| of a free body over the output steps, each engine (rad/s).
    DriftSpin,
    /// |contact steps at the Coulomb cap (|F_s| >= (1 - cap_slack) tan(phi) |F_n|), ours -
    /// YADE's| (a count of (step, contact) pairs).
    CapSteps,
    /// The pairs of bodies that touched: the same set in both, and the largest shift of a pair's
    /// first contact step (steps).
    PairFirsts,
    /// Largest position difference over the output steps up to the given step (m).
    EarlyPosition(u64),
    /// Largest angular velocity difference over the output steps up to the given step (rad/s).
    EarlyAngularVelocity(u64),
    /// Largest |mean height of the free bodies, ours - YADE's| over the output steps (m).
    MeanHeight,
    /// Largest |kinetic energy, ours - YADE's| over the output steps / our largest.
    KineticEnvelopeRel,
    /// Largest |number of contacts, ours - YADE's| over the output steps.
    ContactCount,
    /// Largest |load on the fixed bodies (their contact force along gravity), ours - YADE's|
    /// over the output steps / the weight of the free bodies.
    LoadRel,
    /// |E_lost ours - E_lost YADE| / E_lost ours, E_lost the kinetic + gravity potential energy
    /// lost from step 0 to the end.
    EnergyLostRel,
    /// Largest displacement across gravity of a free body at rest at step 0, over the output
    /// steps, ours (m).
    RestDrift,
    /// The same for YADE, which must be at least the value (its shared shear force).
    RestDriftYadeAtLeast,
    /// Largest |F_s| / (tan(phi) |F_n|) on the contacts of the bodies at rest at step 0, ours.
    RestShear,
    /// The same for YADE, at least the value.
    RestShearYadeAtLeast,
}
use Check::*;

impl Check {
    /// The check of name `name` in golden/yade/tolerances.json; `entry` its entry (for the step
    /// of the early-window checks).
    fn named(name: &str, entry: &Value) -> Check {
        let until = || {
            entry["until_step"].as_u64().unwrap_or_else(|| {
                panic!("golden/yade/tolerances.json: {name} needs an until_step")
            })
        };
        match name {
            "first_contact" => FirstContact,
            "intervals" => Intervals,
            "position" => Position,
            "velocity" => Velocity,
            "angular_velocity" => AngularVelocity,
            "rotation" => Rotation,
            "force_series_rel" => ForceSeriesRel,
            "shear_rel" => ShearRel,
            "peak_force_rel" => PeakForceRel,
            "final_vx" => FinalVx,
            "final_height" => FinalHeight,
            "kinetic_end_rel" => KineticEndRel,
            "energy_change" => EnergyChange,
            "sideways_speed" => SidewaysSpeed,
            "spin" => Spin,
            "support_rel" => SupportRel,
            "drift" => Drift,
            "drift_spin" => DriftSpin,
            "cap_steps" => CapSteps,
            "pair_firsts" => PairFirsts,
            "early_position" => EarlyPosition(until()),
            "early_angular_velocity" => EarlyAngularVelocity(until()),
            "mean_height" => MeanHeight,
            "kinetic_envelope_rel" => KineticEnvelopeRel,
            "contact_count" => ContactCount,
            "load_rel" => LoadRel,
            "energy_lost_rel" => EnergyLostRel,
            "rest_drift" => RestDrift,
            "rest_drift_yade_at_least" => RestDriftYadeAtLeast,
            "rest_shear" => RestShear,
            "rest_shear_yade_at_least" => RestShearYadeAtLeast,
            _ => panic!("golden/yade/tolerances.json: no check is named {name}"),
        }
    }
}

/// A scene's name and its checks with their tolerances.
type SceneChecks = (&'static str, Vec<(Check, f64)>);

/// The scenes and their checks, in the order of golden/yade/tolerances.json (`scenes.scenes`),
/// which is that of golden/yade/scenes/index.json.
fn scenes() -> &'static [SceneChecks] {
    static SCENES: OnceLock<Vec<SceneChecks>> = OnceLock::new();
    SCENES.get_or_init(|| {
        members(&["scenes", "scenes"])
            .into_iter()
            .map(|(name, _)| {
                let checks = members(&["scenes", "scenes", name, "checks"])
                    .into_iter()
                    .map(|(c, entry)| {
                        let tol = value(&["scenes", "scenes", name, "checks", c]);
                        (Check::named(c, entry), tol)
                    })
                    .collect();
                (name, checks)
            })
            .collect()
    })
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(p: &Path, how_to_make: &str) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| {
        panic!(
            "{} cannot be read ({e}); it is written by {how_to_make}",
            p.display()
        )
    })
}

/// A body at an output step.
#[derive(Clone, Copy, Debug)]
struct BodyRow {
    pos: V3,
    vel: V3,
    angvel: V3,
    ori: [f64; 4],
    /// The total contact force on the body in that step (for a fixed body the reaction).
    force: V3,
}

/// A contact at a step (volumes and normals are compared in SCENES.md, not asserted).
#[derive(Clone, Copy, Debug)]
struct ContactRow {
    pair: (usize, usize),
    f_n: f64,
    shear: V3,
}

/// One engine's run of a scene.
#[derive(Default)]
struct Run {
    /// At the output steps, per body.
    bodies: BTreeMap<u64, Vec<BodyRow>>,
    /// At every step with a contact force.
    contacts: BTreeMap<u64, Vec<ContactRow>>,
    /// Kinetic energy of the free bodies at the output steps.
    kinetic: BTreeMap<u64, f64>,
    /// Gravity potential of the free bodies at the output steps.
    potential: BTreeMap<u64, f64>,
    /// Masses (kg).
    mass: Vec<f64>,
    /// The contact rows are complete at every step (else, YADE's many-body scenes, only at the
    /// output steps and on the first step of each contact).
    every_step: bool,
}

impl Run {
    fn force_sum(&self, step: u64) -> f64 {
        self.contacts
            .get(&step)
            .map_or(0.0, |c| c.iter().map(|r| r.f_n).sum())
    }
}

/// The scene, its free bodies and our run of it.
fn run_ours(name: &str) -> (Value, Vec<usize>, Run) {
    let path = root().join("scripts/scenes").join(format!("{name}.json"));
    let doc: Value = serde_json::from_str(&read(&path, "hand (a scene file)")).unwrap();
    let mut file = parse_scene(&doc).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let free: Vec<usize> = (0..file.scene.bodies.len())
        .filter(|&i| doc["bodies"][i]["motion"].as_str().unwrap_or("free") == "free")
        .collect();
    let mut run = Run {
        mass: file.scene.bodies.iter().map(|b| b.mass).collect(),
        every_step: true,
        ..Run::default()
    };
    let record = |s: &polyoracle::dem::Scene, run: &mut Run| {
        let rows = s
            .bodies
            .iter()
            .enumerate()
            .map(|(i, b)| BodyRow {
                pos: b.state.pos,
                vel: b.state.vel,
                angvel: b.state.angvel,
                ori: b.state.ori,
                force: s.last_forces.get(i).copied().unwrap_or([0.0; 3]),
            })
            .collect();
        run.bodies.insert(s.step, rows);
        run.kinetic.insert(s.step, s.kinetic_energy());
        run.potential.insert(s.step, s.gravity_potential());
    };
    record(&file.scene, &mut run);
    while file.scene.step < file.steps {
        file.scene.advance().unwrap();
        let s = &file.scene;
        let rows: Vec<ContactRow> = s
            .last_contacts
            .iter()
            .map(|c| ContactRow {
                pair: c.pair,
                f_n: c.forces.f_n,
                shear: c.forces.shear,
            })
            .collect();
        if !rows.is_empty() {
            run.contacts.insert(s.step, rows);
        }
        if s.step % file.output_every == 0 || s.step == file.steps {
            record(s, &mut run);
        }
    }
    (doc, free, run)
}

/// CSV rows as maps from column name to value.
fn csv(p: &Path) -> Vec<BTreeMap<String, f64>> {
    let text = read(p, "scripts/yade/run (scripts/yade/scenes.py)");
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().expect("a header").split(',').collect();
    lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            assert_eq!(v.len(), head.len(), "{}: {l}", p.display());
            head.iter()
                .zip(v)
                .map(|(k, x)| {
                    let x: f64 = x
                        .parse()
                        .unwrap_or_else(|_| panic!("{}: {k} = {x}", p.display()));
                    (k.to_string(), x)
                })
                .collect()
        })
        .collect()
}

fn v3(r: &BTreeMap<String, f64>, k: [&str; 3]) -> V3 {
    k.map(|k| r[k])
}

/// YADE's run of the scene (golden/yade/scenes/), with its kinetic energies computed from its
/// masses and principal inertia (index.json).
fn run_yade(name: &str, free: &[usize], gravity: V3) -> Run {
    let dir = root().join("golden/yade/scenes");
    let index: Value =
        serde_json::from_str(&read(&dir.join("index.json"), "scripts/yade/run")).unwrap();
    assert_eq!(index["format"], "polyoracle-yade-scenes/1");
    let entry = index["scenes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == name)
        .unwrap_or_else(|| panic!("golden/yade/scenes/index.json has no scene {name}"));
    assert!(entry.get("yade_error").is_none(), "{name}: {entry}");
    let bodies = entry["bodies"].as_array().unwrap();
    let mut run = Run {
        mass: bodies.iter().map(|b| b["mass"].as_f64().unwrap()).collect(),
        every_step: entry["contact_rows"].as_str().unwrap_or("every step") == "every step",
        ..Run::default()
    };
    for r in csv(&dir.join(entry["files"]["bodies"].as_str().unwrap())) {
        let row = BodyRow {
            pos: v3(&r, ["x", "y", "z"]),
            vel: v3(&r, ["vx", "vy", "vz"]),
            angvel: v3(&r, ["wx", "wy", "wz"]),
            ori: [r["qw"], r["qx"], r["qy"], r["qz"]],
            force: v3(&r, ["fx", "fy", "fz"]),
        };
        let rows = run.bodies.entry(r["step"] as u64).or_default();
        assert_eq!(
            rows.len(),
            r["body"] as usize,
            "{name}: bodies out of order"
        );
        rows.push(row);
    }
    for (&step, rows) in &run.bodies {
        let (mut ke, mut pe) = (0.0, 0.0);
        for &i in free {
            let b = &rows[i];
            let inertia: Vec<f64> = bodies[i]["inertia"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            let wb = mat_t_vec(&quat_matrix(b.ori), b.angvel);
            ke += 0.5 * run.mass[i] * dot(b.vel, b.vel);
            ke += 0.5 * (0..3).map(|k| inertia[k] * wb[k] * wb[k]).sum::<f64>();
            pe -= run.mass[i] * dot(gravity, b.pos);
        }
        run.kinetic.insert(step, ke);
        run.potential.insert(step, pe);
    }
    for r in csv(&dir.join(entry["files"]["contacts"].as_str().unwrap())) {
        run.contacts
            .entry(r["step"] as u64)
            .or_default()
            .push(ContactRow {
                pair: (r["a"] as usize, r["b"] as usize),
                f_n: r["f_n"],
                shear: v3(&r, ["fsx", "fsy", "fsz"]),
            });
    }
    run
}

/// The scene's gravity (m/s^2; default 0).
fn doc_gravity(doc: &Value) -> V3 {
    doc.get("gravity")
        .and_then(Value::as_array)
        .map_or([0.0; 3], |a| [0, 1, 2].map(|k| a[k].as_f64().unwrap()))
}

fn intervals(steps: impl Iterator<Item = u64>) -> Vec<(u64, u64)> {
    let mut out: Vec<(u64, u64)> = Vec::new();
    for s in steps {
        match out.last_mut() {
            Some(last) if s == last.1 + 1 => last.1 = s,
            _ => out.push((s, s)),
        }
    }
    out
}

fn qmul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

fn qconj(q: [f64; 4]) -> [f64; 4] {
    [q[0], -q[1], -q[2], -q[3]]
}

/// Rotation angle of a unit quaternion, in [0, pi].
fn qangle(q: [f64; 4]) -> f64 {
    2.0 * norm([q[1], q[2], q[3]]).atan2(q[0].abs())
}

/// Evaluates `checks` on the two runs: one line per check, and the failures.
fn evaluate(
    name: &str,
    doc: &Value,
    free: &[usize],
    ours: &Run,
    yade: &Run,
    checks: &[(Check, f64)],
) -> (Vec<String>, Vec<String>) {
    let steps: Vec<u64> = yade.bodies.keys().copied().collect();
    let last = doc["steps"].as_u64().unwrap();
    let every = doc["output"]["every"].as_u64().unwrap_or(100);
    let mut want: BTreeSet<u64> = (0..=last).step_by(every as usize).collect();
    want.insert(last);
    assert_eq!(
        steps,
        want.into_iter().collect::<Vec<_>>(),
        "{name}: YADE's output steps"
    );
    let n = doc["bodies"].as_array().unwrap().len();
    for s in &steps {
        assert_eq!(yade.bodies[s].len(), n, "{name}: step {s}: YADE's bodies");
        assert_eq!(ours.bodies[s].len(), n);
    }
    // YADE's contact rows are complete at every step, or (many bodies) at the output steps
    // (plus the first step of each contact); per-step comparisons use the complete steps.
    let outs: BTreeSet<u64> = steps.iter().copied().collect();
    let complete = |s: &u64| yade.every_step || outs.contains(s);
    let io = intervals(ours.contacts.keys().copied());
    let iy = yade
        .every_step
        .then(|| intervals(yade.contacts.keys().copied()));
    let mut max = [0.0f64; 4]; // position, velocity, angular velocity, rotation
    let mut per_step: BTreeMap<u64, [f64; 4]> = BTreeMap::new();
    for s in &steps {
        let ps = per_step.entry(*s).or_default();
        for &i in free {
            let (o, y) = (ours.bodies[s][i], yade.bodies[s][i]);
            let ro = qmul(o.ori, qconj(ours.bodies[&0][i].ori));
            let ry = qmul(y.ori, qconj(yade.bodies[&0][i].ori));
            let d = [
                norm(sub(o.pos, y.pos)),
                norm(sub(o.vel, y.vel)),
                norm(sub(o.angvel, y.angvel)),
                qangle(qmul(ro, qconj(ry))),
            ];
            for k in 0..4 {
                max[k] = max[k].max(d[k]);
                ps[k] = ps[k].max(d[k]);
            }
        }
    }
    let peak = |r: &Run| {
        r.contacts
            .keys()
            .filter(|s| r.every_step || outs.contains(s))
            .map(|&s| r.force_sum(s))
            .fold(0.0, f64::max)
    };
    let (peak_o, peak_y) = (peak(ours), peak(yade));
    let all: BTreeSet<u64> = ours
        .contacts
        .keys()
        .chain(yade.contacts.keys())
        .filter(|s| complete(s))
        .copied()
        .collect();
    let force_series = all
        .iter()
        .map(|&s| (ours.force_sum(s) - yade.force_sum(s)).abs())
        .fold(0.0, f64::max)
        / peak_o;
    let mut shear = 0.0f64;
    for (s, ys) in &yade.contacts {
        for y in ys {
            if let Some(o) = ours
                .contacts
                .get(s)
                .and_then(|c| c.iter().find(|o| o.pair == y.pair))
            {
                shear = shear.max(norm(sub(o.shear, y.shear)) / peak_o);
            }
        }
    }
    let (ko0, ko1, ky0, ky1) = (
        ours.kinetic[&0],
        ours.kinetic[&last],
        yade.kinetic[&0],
        yade.kinetic[&last],
    );
    let g = norm(doc_gravity(doc));
    // Friction coefficient of a pair: tan(min(phi_a, phi_b)) of the scene's materials.
    let phi: Vec<f64> = doc["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| {
            doc["materials"]
                .as_array()
                .unwrap()
                .iter()
                .find(|m| m["name"] == b["material"])
                .and_then(|m| m["friction"].as_f64())
                .unwrap_or(0.0)
        })
        .collect();
    let mu = |(a, b): (usize, usize)| phi[a].min(phi[b]).tan();
    // A contact at the Coulomb cap (within rounding: the engines' tan may differ by an ulp).
    let cap_slack = value(&["scenes", "cap_slack"]);
    let at_cap = |r: &ContactRow| norm(r.shear) >= (1.0 - cap_slack) * mu(r.pair) * r.f_n;
    let cap_steps = |r: &Run| {
        r.contacts
            .iter()
            .filter(|(s, _)| r.every_step || outs.contains(s))
            .map(|(_, c)| c.iter().filter(|x| at_cap(x)).count())
            .sum::<usize>() as f64
    };
    let pair_firsts = |r: &Run| {
        let mut f: BTreeMap<(usize, usize), u64> = BTreeMap::new();
        for (&s, c) in &r.contacts {
            for x in c {
                f.entry(x.pair).or_insert(s);
            }
        }
        f
    };
    // The free bodies at rest at step 0: displacement across gravity, shear on their contacts.
    let zero = |v: &Value| {
        v.as_array()
            .is_none_or(|a| a.iter().all(|x| x.as_f64() == Some(0.0)))
    };
    let resting: Vec<usize> = free
        .iter()
        .copied()
        .filter(|&i| {
            zero(&doc["bodies"][i]["velocity"]) && zero(&doc["bodies"][i]["angular_velocity"])
        })
        .collect();
    let across = |d: V3| {
        if g == 0.0 {
            return norm(d);
        }
        let gv = doc_gravity(doc);
        let along = dot(d, gv) / g;
        norm(std::array::from_fn(|k| d[k] - along * gv[k] / g))
    };
    let rest_drift = |r: &Run| {
        steps
            .iter()
            .flat_map(|s| resting.iter().map(move |&i| (s, i)))
            .map(|(s, i)| across(sub(r.bodies[s][i].pos, r.bodies[&0][i].pos)))
            .fold(0.0, f64::max)
    };
    let rest_shear = |r: &Run| {
        r.contacts
            .iter()
            .filter(|(s, _)| r.every_step || outs.contains(s))
            .flat_map(|(_, c)| c.iter())
            .filter(|x| {
                (resting.contains(&x.pair.0) || resting.contains(&x.pair.1)) && mu(x.pair) > 0.0
            })
            .map(|x| norm(x.shear) / (mu(x.pair) * x.f_n))
            .fold(0.0, f64::max)
    };
    // Statistics at the output steps: mean height of the free bodies, kinetic energy, number of
    // contacts, load on the fixed bodies (contact force along gravity) / weight (YADE's masses).
    let fixed: Vec<usize> = (0..n).filter(|i| !free.contains(i)).collect();
    let weight = g * free.iter().map(|&i| yade.mass[i]).sum::<f64>();
    let stats = |r: &Run, s: u64| {
        let b = &r.bodies[&s];
        let gv = doc_gravity(doc);
        [
            free.iter().map(|&i| b[i].pos[2]).sum::<f64>() / free.len() as f64,
            r.kinetic[&s],
            r.contacts.get(&s).map_or(0, Vec::len) as f64,
            fixed.iter().map(|&i| dot(b[i].force, gv)).sum::<f64>() / (g * weight),
        ]
    };
    let stat_diff = |k: usize| {
        steps
            .iter()
            .map(|&s| (stats(ours, s)[k] - stats(yade, s)[k]).abs())
            .fold(0.0, f64::max)
    };
    let ke_peak = steps.iter().map(|s| ours.kinetic[s]).fold(0.0, f64::max);
    let lost = |r: &Run| r.kinetic[&0] + r.potential[&0] - r.kinetic[&last] - r.potential[&last];
    let mut lines = Vec::new();
    let mut failures = Vec::new();
    let mut push = |what: String, diff: Option<f64>, tol: f64, at_least: bool| {
        // at_least: a defect of YADE that the checked-in run must show.
        let ok = diff.is_some_and(|d| if at_least { d >= tol } else { d <= tol });
        let line = format!(
            "{name}: {what}: {} ({} {tol:e}){}",
            diff.map_or("numbers differ".to_string(), |d| format!("{d:e}")),
            if at_least { "at least" } else { "allowed" },
            if ok { "" } else { "  FAILS" }
        );
        if !ok {
            failures.push(line.clone());
        }
        lines.push(line);
    };
    let fin = |r: &Run, i: usize| r.bodies[&last][i];
    for &(check, tol) in checks {
        let at_least = matches!(check, RestDriftYadeAtLeast | RestShearYadeAtLeast);
        let mut add = |what: String, diff: Option<f64>, tol: f64| push(what, diff, tol, at_least);
        match check {
            FirstContact => add(
                format!(
                    "first step with a contact force, ours {:?}, YADE {:?}",
                    io.first().map(|x| x.0),
                    iy.as_ref().and_then(|iy| iy.first()).map(|x| x.0)
                ),
                match (io.first(), iy.as_ref().and_then(|iy| iy.first())) {
                    (Some(a), Some(b)) => Some(a.0.abs_diff(b.0) as f64),
                    _ => None,
                },
                tol,
            ),
            Intervals => add(
                format!(
                    "contact intervals: {} (ours), {:?} (YADE); largest shift of an end",
                    io.len(),
                    iy.as_ref().map(Vec::len)
                ),
                iy.as_ref().filter(|iy| iy.len() == io.len()).map(|iy| {
                    io.iter()
                        .zip(iy)
                        .map(|(a, b)| a.0.abs_diff(b.0).max(a.1.abs_diff(b.1)) as f64)
                        .fold(0.0, f64::max)
                }),
                tol,
            ),
            Position => add("largest position difference (m)".into(), Some(max[0]), tol),
            Velocity => add(
                "largest velocity difference (m/s)".into(),
                Some(max[1]),
                tol,
            ),
            AngularVelocity => add(
                "largest angular velocity difference (rad/s)".into(),
                Some(max[2]),
                tol,
            ),
            Rotation => add(
                "largest rotation difference (rad)".into(),
                Some(max[3]),
                tol,
            ),
            ForceSeriesRel => add(
                "largest difference of sum |F_n| at a step / our peak".into(),
                Some(force_series),
                tol,
            ),
            ShearRel => add(
                "largest shear force difference / our peak sum |F_n|".into(),
                Some(shear),
                tol,
            ),
            PeakForceRel => add(
                format!("peak sum |F_n|, ours {peak_o:e} N, YADE {peak_y:e} N, relative"),
                Some((peak_o - peak_y).abs() / peak_o),
                tol,
            ),
            FinalVx => {
                for &i in free {
                    let (o, y) = (fin(ours, i).vel[0], fin(yade, i).vel[0]);
                    add(
                        format!("x velocity of body {i} at the end, ours {o:e}, YADE {y:e}"),
                        Some((o - y).abs()),
                        tol,
                    );
                }
            }
            FinalHeight => {
                for &i in free {
                    let (o, y) = (fin(ours, i).pos[2], fin(yade, i).pos[2]);
                    add(
                        format!("height of body {i} at the end, ours {o:e}, YADE {y:e}"),
                        Some((o - y).abs()),
                        tol,
                    );
                }
            }
            KineticEndRel => add(
                format!("kinetic energy at the end, ours {ko1:e} J, YADE {ky1:e} J, relative"),
                Some((ko1 - ky1).abs() / ko1),
                tol,
            ),
            EnergyChange => {
                add(
                    "|KE_end / KE_0 - 1|, ours".into(),
                    Some((ko1 / ko0 - 1.0).abs()),
                    tol,
                );
                add(
                    "|KE_end / KE_0 - 1|, YADE".into(),
                    Some((ky1 / ky0 - 1.0).abs()),
                    tol,
                );
            }
            SidewaysSpeed | Spin => {
                for (who, r) in [("ours", ours), ("YADE", yade)] {
                    let v = free
                        .iter()
                        .map(|&i| {
                            let b = fin(r, i);
                            match check {
                                Spin => norm(b.angvel),
                                _ => norm([0.0, b.vel[1], b.vel[2]]),
                            }
                        })
                        .fold(0.0, f64::max);
                    add(format!("largest {check:?} at the end, {who}"), Some(v), tol);
                }
            }
            SupportRel => {
                for &i in free {
                    for (who, r) in [("ours", ours), ("YADE", yade)] {
                        let w = r.mass[i] * g;
                        add(
                            format!("|sum |F_n| at the end / weight of body {i} - 1|, {who}"),
                            Some((r.force_sum(last) / w - 1.0).abs()),
                            tol,
                        );
                    }
                }
            }
            Drift | DriftSpin => {
                for &i in free {
                    for (who, r) in [("ours", ours), ("YADE", yade)] {
                        let v = steps
                            .iter()
                            .map(|s| {
                                let b = r.bodies[s][i];
                                match check {
                                    Drift => b.pos[0].abs().max(b.pos[1].abs()),
                                    _ => norm(b.angvel),
                                }
                            })
                            .fold(0.0, f64::max);
                        add(
                            format!("largest {check:?} of body {i}, {who}"),
                            Some(v),
                            tol,
                        );
                    }
                }
            }
            CapSteps => {
                let (co, cy) = (cap_steps(ours), cap_steps(yade));
                add(
                    format!("contact steps at the Coulomb cap, ours {co}, YADE {cy}"),
                    Some((co - cy).abs()),
                    tol,
                );
            }
            PairFirsts => {
                let (fo, fy) = (pair_firsts(ours), pair_firsts(yade));
                let same = fo.keys().eq(fy.keys());
                add(
                    format!(
                        "pairs that touched, ours {}, YADE {} (same: {same}); largest shift of a first step",
                        fo.len(),
                        fy.len()
                    ),
                    same.then(|| {
                        fo.iter()
                            .map(|(p, &s)| s.abs_diff(fy[p]) as f64)
                            .fold(0.0, f64::max)
                    }),
                    tol,
                );
            }
            EarlyPosition(until) | EarlyAngularVelocity(until) => {
                let k = if matches!(check, EarlyPosition(_)) {
                    0
                } else {
                    2
                };
                let v = per_step
                    .range(..=until)
                    .map(|(_, d)| d[k])
                    .fold(0.0, f64::max);
                add(format!("{check:?}: largest difference"), Some(v), tol);
            }
            MeanHeight => add(
                "largest mean height difference (m)".into(),
                Some(stat_diff(0)),
                tol,
            ),
            KineticEnvelopeRel => add(
                format!("largest kinetic energy difference / our peak {ke_peak:e} J"),
                Some(stat_diff(1) / ke_peak),
                tol,
            ),
            ContactCount => add(
                "largest difference of the number of contacts".into(),
                Some(stat_diff(2)),
                tol,
            ),
            LoadRel => add(
                "largest difference of the load on the fixed bodies / weight".into(),
                Some(stat_diff(3)),
                tol,
            ),
            EnergyLostRel => {
                let (lo, ly) = (lost(ours), lost(yade));
                add(
                    format!("energy lost, ours {lo:e} J, YADE {ly:e} J, relative"),
                    Some((lo - ly).abs() / lo),
                    tol,
                );
            }
            RestDrift | RestDriftYadeAtLeast => {
                let r = if matches!(check, RestDrift) {
                    ours
                } else {
                    yade
                };
                add(
                    format!(
                        "{check:?}: largest displacement across gravity of a body at rest at step 0 (m)"
                    ),
                    Some(rest_drift(r)),
                    tol,
                );
            }
            RestShear | RestShearYadeAtLeast => {
                let r = if matches!(check, RestShear) {
                    ours
                } else {
                    yade
                };
                add(
                    format!(
                        "{check:?}: largest |F_s| / (tan(phi) |F_n|) on the contacts of a body at rest"
                    ),
                    Some(rest_shear(r)),
                    tol,
                );
            }
        }
    }
    (lines, failures)
}

fn compare(name: &str) {
    let checks = &scenes()
        .iter()
        .find(|s| s.0 == name)
        .expect("a scene of golden/yade/tolerances.json")
        .1;
    let (doc, free, ours) = run_ours(name);
    let yade = run_yade(name, &free, doc_gravity(&doc));
    let (lines, failures) = evaluate(name, &doc, &free, &ours, &yade, checks);
    for l in &lines {
        eprintln!("{l}");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn head_on() {
    compare("head_on");
}

#[test]
fn head_on_unequal() {
    compare("head_on_unequal");
}

#[test]
fn drop() {
    compare("drop");
}

#[test]
fn drop_spin() {
    compare("drop_spin");
}

#[test]
fn oblique() {
    compare("oblique");
}

#[test]
fn slide() {
    compare("slide");
}

#[test]
fn slide_two() {
    compare("slide_two");
}

#[test]
fn box20_grain0() {
    compare("box20_grain0");
}

#[test]
fn box20_short() {
    compare("box20_short");
}

/// box20_short and box20_grain0 are box20 (scripts/scenes/derive_scene.py): the same parameters
/// and materials, all its bodies or its floor and first grain.
#[test]
fn derived_scenes_are_box20() {
    let load = |n: &str| -> Value {
        let p = root().join("scripts/scenes").join(format!("{n}.json"));
        serde_json::from_str(&read(&p, "scripts/scenes/derive_scene.py")).unwrap()
    };
    let src = load("box20");
    for (name, bodies) in [("box20_short", None), ("box20_grain0", Some([0usize, 5]))] {
        let d = load(name);
        for k in ["format", "dt", "gravity", "damping", "materials"] {
            assert_eq!(d[k], src[k], "{name}: {k}");
        }
        let want: Vec<Value> = match bodies {
            None => src["bodies"].as_array().unwrap().clone(),
            Some(ix) => ix.iter().map(|&i| src["bodies"][i].clone()).collect(),
        };
        assert_eq!(d["bodies"].as_array().unwrap(), &want, "{name}: bodies");
    }
}

/// The YADE index lists exactly the scenes checked here, in this order.
#[test]
fn every_yade_scene_is_checked() {
    let p = root().join("golden/yade/scenes/index.json");
    let index: Value = serde_json::from_str(&read(&p, "scripts/yade/run")).unwrap();
    let names: Vec<&str> = index["scenes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    let ours: Vec<&str> = scenes().iter().map(|s| s.0).collect();
    assert_eq!(names, ours);
}
