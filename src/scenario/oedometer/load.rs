//! The load stages: per f0, the settled packing with the plate and crushing, run side by side;
//! each variant's summary record (displacements, breakages, mass balance, how quasi-static).

use super::super::config::Config;
use super::drivers::{LOAD_HEAD_WITHOUT_STAVES, Load, cos_cr, crushable_volume, sin_cr};
use super::prepare::{Prep, materials_json};
use super::stage::{Budget, run_stage, series_head};
use super::{
    BALLAST, OedometerError, Options, Progress, Res, is_grain, mass_of, read_rows, restore,
    root_of, steps_for, variant_name, write_json, write_timing,
};
use crate::dem::file::{SceneFile, parse_scene};
use crate::dem::scene::Scene;
use crate::exact::exact_f64;
use crate::exact::{rational_string, rational_to_f64};
use rug::Rational;
use serde_json::{Value, json};
use std::path::Path;

/// The smallest f64 >= q.
fn f64_up(q: &Rational) -> f64 {
    let x = rational_to_f64(q);
    if exact_f64(x) >= *q { x } else { x.next_up() }
}

/// The plate: a prism over a regular polygon of `cfg.staves` corners at 0.98 of the inner radius,
/// from z0 to z0 + thickness (f64 values, taken exactly).
fn plate_json(cfg: &Config, z0: f64) -> Value {
    let rho = 0.98 * cfg.diameter / 2.0;
    let z1 = z0 + cfg.plate_thickness;
    let mut v = Vec::new();
    for z in [z0, z1] {
        for i in 0..cfg.staves {
            let t = 2.0 * std::f64::consts::PI * f64::from(i) / f64::from(cfg.staves);
            let c = [rho * cos_cr(t), rho * sin_cr(t), z];
            v.push(
                c.iter()
                    .map(|x| rational_string(&exact_f64(*x)))
                    .collect::<Vec<_>>(),
            );
        }
    }
    json!({"name": "plate", "material": "steel", "motion": "free", "blocked": "xyXYZ",
           "shape": {"vertices": v}})
}

/// The decimal a configuration number stands for, exactly: the shortest decimal that reads back
/// as the f64 (0.001 -> "1/1000", not the binary value nearest to it), as an exact rational
/// string for the scene file (which reads JSON numbers as their nearest f64).
fn decimal(x: f64) -> String {
    let q = crate::exact::num::parse_decimal_exact(&format!("{x}"))
        .expect("Rust's shortest round-trip decimal of a finite f64");
    rational_string(&q)
}

/// The load stage scene of one variant: the settled packing, the plate, crushing with `f0`, and
/// the `oedometer` record (read by scripts/yade/oedometer.py).
fn load_doc(cfg: &Config, settled: &Value, top: &Rational, dt: f64, f0: f64) -> Value {
    let mut doc = settled.clone();
    let steps = steps_for(cfg.load_time + cfg.unload_time, dt);
    doc["name"] = json!(format!("{}-{}", cfg.name, variant_name(f0)));
    doc["steps"] = json!(steps);
    doc["materials"] = materials_json(cfg, true);
    doc["crushing"] = json!({"interval": cfg.crush_interval, "criterion": cfg.criterion,
        "f0": decimal(f0), "r0": decimal(cfg.r0), "alpha": decimal(cfg.alpha),
        "min_volume": decimal(cfg.min_volume)});
    doc["oedometer"] = json!({"format": "polyoracle-oedometer-load/1", "plate": "plate",
        "peak_force": cfg.peak_force, "load_time": cfg.load_time,
        "unload_time": cfg.unload_time, "shape": "haversine", "output_every": cfg.output_every});
    if let Some(b) = doc.get_mut("bodies").and_then(Value::as_array_mut) {
        b.push(plate_json(cfg, f64_up(top)));
    }
    doc
}

fn body_index(scene: &Scene, name: &str) -> Res<usize> {
    scene
        .bodies
        .iter()
        .position(|b| b.name == name)
        .ok_or_else(|| OedometerError::Input(format!("no body \"{name}\" in the load stage")))
}

/// A load stage's load schedule and what its summary record needs besides its scene.
struct LoadSpec {
    /// The loaded body's name.
    plate: String,
    /// The peak load (N), the loading and unloading times (s).
    peak: f64,
    load_time: f64,
    unload_time: f64,
    /// The time step (s).
    dt: f64,
    /// The strength f0 of the stage's crushing (Pa), for the record.
    f0: f64,
    /// The ballast's density (kg/m^3), for the removed mass.
    density: f64,
}

/// One variant's load stage; its summary record.
fn load_variant(
    cfg: &Config,
    out: &Path,
    prep: &Prep,
    top: &Rational,
    f0: f64,
    budget: &mut Budget,
    progress: &mut dyn FnMut(Progress),
) -> Res<Value> {
    let name = variant_name(f0);
    let doc = load_doc(cfg, &prep.settled, top, prep.dt, f0);
    let start = parse_scene(&doc).map_err(|e| OedometerError::Failed(e.to_string()))?;
    let spec = LoadSpec {
        plate: "plate".into(),
        peak: cfg.peak_force,
        load_time: cfg.load_time,
        unload_time: cfg.unload_time,
        dt: prep.dt,
        f0,
        density: cfg.ballast.density,
    };
    load_stage(
        &name,
        &out.join(&name),
        &doc,
        &start,
        &spec,
        budget,
        progress,
    )
}

/// Runs (or resumes, or reads back when done) the load stage `doc` (parsed: `start`) in `dir`;
/// its summary record.
fn load_stage(
    name: &str,
    dir: &Path,
    doc: &Value,
    start: &SceneFile,
    spec: &LoadSpec,
    budget: &mut Budget,
    progress: &mut dyn FnMut(Progress),
) -> Res<Value> {
    let plate = body_index(&start.scene, &spec.plate)?;
    let floor = body_index(&start.scene, "floor")?;
    let begun_without_staves = dir.join("checkpoint.json").exists()
        && series_head(dir).as_deref() == Some(LOAD_HEAD_WITHOUT_STAVES);
    let staves = (!begun_without_staves).then(|| {
        (0..start.scene.bodies.len())
            .filter(|&i| start.scene.bodies[i].name.starts_with("stave"))
            .collect()
    });
    let driver = Load {
        plate,
        floor,
        staves,
        plate_z0: start.scene.bodies[plate].state.pos[2],
        volume0: crushable_volume(&start.scene),
        peak: spec.peak,
        load_time: spec.load_time,
        unload_time: spec.unload_time,
        steps: start.steps,
        peak_step: steps_for(spec.load_time, spec.dt),
        dt: spec.dt,
    };
    let (_, end) = run_stage(name, dir, doc, &driver, budget, progress)?;
    // The state at the peak load (the last state itself when the stage ends there).
    let peak = if dir.join("peak.json").exists() {
        Some(restore(&dir.join("peak.json"))?.scene)
    } else {
        (end.step == driver.peak_step).then(|| end.clone())
    };
    // The record: from the CSV rows (every output step) and the final state.
    let rows = read_rows(&dir.join("series.csv"))?;
    let col = |k: &str| -> Vec<f64> {
        rows.iter()
            .map(|r| r.get(k).copied().unwrap_or(f64::NAN))
            .collect()
    };
    let disp = col("displacement");
    let peak_disp = disp.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let broken: std::collections::BTreeSet<usize> = end
        .breakages
        .iter()
        .map(|b| root_of(&end, b.body))
        .collect();
    let quasi_static = quasi_static(spec, &driver, &rows, &start.scene);
    let m0 = mass_of(&start.scene);
    let m1 = mass_of(&end);
    let removed_volume = Rational::from(&driver.volume0 - &crushable_volume(&end));
    let removed_mass = Rational::from(&removed_volume * &exact_f64(spec.density));
    Ok(json!({
        "f0": spec.f0,
        "steps": end.step,
        "grains_at_start": start.scene.bodies.iter().filter(|b| is_grain(b)).count(),
        "bodies_at_end": end.bodies.iter().filter(|b| b.active && end.materials[b.material].crushable).count(),
        "breakages": end.breakages.len(),
        "broken_grains": broken.len(),
        "undecided_checks": end.undecided,
        "peak_displacement": peak_disp,
        "displacement_at_peak_load": disp.get(rows.iter().position(|r| r.get("step").copied() == Some(driver.peak_step as f64)).unwrap_or(0)).copied(),
        "residual_displacement": disp.last().copied(),
        "peak_plate_force": col("plate_fz").iter().copied().fold(f64::NEG_INFINITY, f64::max),
        "quasi_static": quasi_static,
        "mass": {"start": m0, "end": m1,
                 "removed": rational_to_f64(&removed_mass),
                 "removed_volume": rational_to_f64(&removed_volume),
                 "removed_by_breakages": end.breakages.iter().map(|b| b.removed_volume).fold(0.0, |a, b| a + b)},
        "energy": {"at_peak": peak.map(|p| energy_balance(&start.scene, &p)),
                   "at_end": energy_balance(&start.scene, &end)},
    }))
}

/// The format of a stage summary ([`run_load_stage`]).
pub const STAGE_SUMMARY_FORMAT: &str = "polyoracle-oedometer-stage/1";

/// The keys of a load stage's `oedometer` record.
const LOAD_RECORD_KEYS: [&str; 7] = [
    "format",
    "plate",
    "peak_force",
    "load_time",
    "unload_time",
    "shape",
    "output_every",
];

/// Runs one load stage from its scene file alone (`polyoracle oedometer --stage`): `doc`, read
/// from `file` (named in errors), is a load stage as the pipeline writes it (a variant's
/// `stage.json`: the settled packing, the plate, `crushing` and the `oedometer` record), as it
/// is or edited (other materials, load or strength on the same packing). Its files go into `out`
/// itself, as a variant's into its directory, and `out/summary.json`
/// ([`STAGE_SUMMARY_FORMAT`]: the stage's name, dt and its record, the same as the pipeline's
/// `variants` entry for the same file). Resumes, or reads back, what an earlier run of the same
/// file left in `out`; a stage file the pipeline itself wrote gives the pipeline's bytes.
/// Bad input (the file's fields, an `out` holding a pipeline's run) is
/// [`OedometerError::Input`], checked before anything is written.
pub fn run_load_stage(
    doc: &Value,
    file: &str,
    out: &Path,
    opts: &Options,
    progress: &mut dyn FnMut(Progress),
) -> Res<Value> {
    let bad = |field: &str, what: &str| OedometerError::Input(format!("{file}: {field}: {what}"));
    let rec = doc.get("oedometer").ok_or_else(|| {
        bad(
            "oedometer",
            "missing: not a load stage (the pipeline writes one per variant, its stage.json)",
        )
    })?;
    let Some(obj) = rec.as_object() else {
        return Err(bad("oedometer", "expected an object"));
    };
    if let Some(k) = obj.keys().find(|k| !LOAD_RECORD_KEYS.contains(&k.as_str())) {
        return Err(bad(&format!("oedometer.{k}"), "unknown key"));
    }
    let text = |k: &str, want: &str| -> Res<()> {
        match rec.get(k).and_then(Value::as_str) {
            Some(s) if s == want => Ok(()),
            _ => Err(bad(
                &format!("oedometer.{k}"),
                &format!("expected {want:?}"),
            )),
        }
    };
    text("format", "polyoracle-oedometer-load/1")?;
    text("shape", "haversine")?;
    let positive = |k: &str| -> Res<f64> {
        rec.get(k)
            .and_then(Value::as_f64)
            .filter(|x| x.is_finite() && *x > 0.0)
            .ok_or_else(|| bad(&format!("oedometer.{k}"), "expected a positive number"))
    };
    let (peak, load_time, unload_time) = (
        positive("peak_force")?,
        positive("load_time")?,
        positive("unload_time")?,
    );
    let start = parse_scene(doc).map_err(|e| OedometerError::Input(format!("{file}: {e}")))?;
    let plate = rec
        .get("plate")
        .and_then(Value::as_str)
        .ok_or_else(|| bad("oedometer.plate", "expected the name of a body"))?;
    body_index(&start.scene, plate).map_err(|e| bad("oedometer.plate", &e.to_string()))?;
    body_index(&start.scene, "floor").map_err(|e| bad("bodies", &e.to_string()))?;
    match rec.get("output_every").and_then(Value::as_u64) {
        Some(n) if n == start.output_every => {}
        _ => {
            return Err(bad(
                "oedometer.output_every",
                &format!(
                    "expected the scene's output.every, {} (the rows of both engines)",
                    start.output_every
                ),
            ));
        }
    }
    let Some(crushing) = &start.scene.crushing else {
        return Err(bad(
            "crushing",
            "missing: a load stage crushes its grains (its record names f0)",
        ));
    };
    let f0 = rational_to_f64(&crushing.splitting.strength.f0);
    let Some(ballast) = start.scene.materials.get(BALLAST).filter(|m| m.crushable) else {
        return Err(bad(
            "materials[0]",
            "expected the ballast (crushable), as the pipeline writes it",
        ));
    };
    let density = ballast.density;
    if out.join("config.json").exists() {
        return Err(OedometerError::Input(format!(
            "{}: this directory holds a run of the pipeline; run the stage into a new directory",
            out.display()
        )));
    }
    let spec = LoadSpec {
        plate: plate.to_string(),
        peak,
        load_time,
        unload_time,
        dt: start.scene.params.dt,
        f0,
        density,
    };
    let mut budget = Budget(opts.stop_after, 0);
    let variant = load_stage(&start.name, out, doc, &start, &spec, &mut budget, progress)?;
    let record = json!({"format": STAGE_SUMMARY_FORMAT, "name": start.name,
                        "dt": spec.dt, "variant": variant});
    write_json(&out.join("summary.json"), &record)?;
    Ok(record)
}

/// The energy balance of a load stage from its start to `now` (J): what the plate's load and
/// gravity put in, against the kinetic energy gained, the kinetic energy carried away by
/// removed fragments, the energy dissipated by the Coulomb cap and by the damping, and the rest
/// of the contact forces' work (`contact_rest`: what the overlaps and the shear springs hold,
/// with the volumetric normal law's own path dependence; it is not a potential); the residual is
/// the input less all of these (the integrator's balance, [`crate::dem::integrator`]).
fn energy_balance(start: &Scene, now: &Scene) -> Value {
    let e = &now.energy;
    let kinetic = now.kinetic_energy() - start.kinetic_energy();
    let (friction, damping) = (e.friction, -e.damping_work);
    let contact_rest = -e.contact_work - e.friction;
    let residual = e.external_work + e.gravity_work
        - (kinetic + e.removed_kinetic + friction + damping + contact_rest);
    json!({"step": now.step, "plate_work": e.external_work, "gravity_work": e.gravity_work,
           "kinetic_gain": kinetic, "removed_kinetic": e.removed_kinetic, "friction": friction,
           "damping": damping, "contact_rest": contact_rest, "residual": residual})
}

/// After a breakage, the time its transient is left out of the quasi-static measure "between
/// breakages" (s): a crushed grain's pieces spring apart within a few steps and the load-driven
/// plate loses part of its support, a dynamic event that no loading rate removes.
pub const AFTER_BREAKAGE: f64 = 0.005;

/// How far a load stage is from quasi-static, from its rows (every output step): the plate's
/// out-of-balance force, the total force on it during the step that ended at the row (its contact
/// force `plate_fz`, the applied load of that step, F((n - 1) dt) downwards, and its weight),
/// which is its mass times its acceleration before damping; and at the peak row the grains' out
/// of balance force, the sum of the forces on all grains: their weight (density times the row's
/// exact volume, rounded) minus the contact forces they exert on the plate, the floor and the
/// staves (by action and reaction), with the staves' share of the plate's load (wall friction).
/// Ratios to the peak applied load (the grains' to the plate's contact force at the peak). The
/// plate's measure is given over every row and over the rows outside [`AFTER_BREAKAGE`] after a
/// breakage (rows whose breakage count changed).
fn quasi_static(
    spec: &LoadSpec,
    load: &Load,
    rows: &[std::collections::BTreeMap<String, f64>],
    start: &Scene,
) -> Value {
    let g = start.params.gravity[2];
    let plate_weight = start.bodies[load.plate].mass * g;
    let get = |r: &std::collections::BTreeMap<String, f64>, k: &str| {
        r.get(k).copied().unwrap_or(f64::NAN)
    };
    let after = steps_for(AFTER_BREAKAGE, load.dt);
    let (mut worst, mut between) = ((0.0_f64, 0u64), (0.0_f64, 0u64));
    let (mut breakages, mut last_breakage) = (0.0, None);
    for r in rows {
        let n = get(r, "step") as u64;
        if get(r, "breakages") != breakages {
            breakages = get(r, "breakages");
            last_breakage = Some(n);
        }
        if n == 0 {
            continue;
        }
        let net = get(r, "plate_fz") - load.force(n - 1) + plate_weight;
        let ratio = net.abs() / spec.peak;
        if ratio > worst.0 {
            worst = (ratio, n);
        }
        if last_breakage.is_none_or(|b| n >= b + after) && ratio > between.0 {
            between = (ratio, n);
        }
    }
    let peak = rows
        .iter()
        .find(|r| get(r, "step") as u64 == load.peak_step && r.contains_key("staves_fz"))
        .map(|r| {
            let (p, fl, st) = (get(r, "plate_fz"), get(r, "floor_fz"), get(r, "staves_fz"));
            let weight = spec.density * get(r, "volume") * g;
            json!({"grains_imbalance": (weight - (p + fl + st)).abs() / p,
                   "wall_share": -st / p})
        });
    json!({"max_plate_imbalance": worst.0, "at_step": worst.1,
           "between_breakages": {"max_plate_imbalance": between.0, "at_step": between.1},
           "at_peak": peak})
}

/// The load stages of every variant, `opts.jobs` at a time (one at a time with a step budget,
/// so that where it stops does not depend on the threads' timing); their summary records in the
/// order of `cfg.f0`. Each variant's wall time is added to `timing` as it ends. With several
/// jobs the progress reports them together: the stages' names and phases joined, their steps
/// summed.
#[allow(clippy::too_many_arguments)]
pub(super) fn load_variants(
    cfg: &Config,
    out: &Path,
    opts: &Options,
    prep: &Prep,
    top: &Rational,
    budget: &mut Budget,
    timing: &mut Value,
    progress: &mut dyn FnMut(Progress),
) -> Res<Vec<Value>> {
    let jobs = if budget.0.is_some() {
        1
    } else {
        opts.jobs.clamp(1, cfg.f0.len().max(1))
    };
    let record_time = |timing: &mut Value, f0: f64, t: std::time::Instant| {
        let key = variant_name(f0);
        timing[&key] = json!(timing[&key].as_f64().unwrap_or(0.0) + t.elapsed().as_secs_f64());
        write_timing(out, timing)
    };
    if jobs == 1 {
        let mut variants = Vec::new();
        for &f0 in &cfg.f0 {
            let t = std::time::Instant::now();
            // (the wall time is kept also when the stage stops early)
            let v = load_variant(cfg, out, prep, top, f0, budget, progress);
            record_time(timing, f0, t)?;
            variants.push(v?);
        }
        return Ok(variants);
    }
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let next = AtomicUsize::new(0);
    let shared = Mutex::new(std::mem::take(timing));
    let results: Vec<Mutex<Option<Res<Value>>>> = cfg.f0.iter().map(|_| Mutex::new(None)).collect();
    let record_time = &record_time;
    std::thread::scope(|sc| {
        // The jobs send their progress (per job slot; None when the slot ends) to this thread.
        let (tx, rx) = std::sync::mpsc::channel::<(usize, Option<Progress>)>();
        for slot in 0..jobs {
            let (next, shared, results, tx) = (&next, &shared, &results, tx.clone());
            sc.spawn(move || {
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(&f0) = cfg.f0.get(i) else { break };
                    let t = std::time::Instant::now();
                    let mut own = Budget(None, 0);
                    let mut report = |p: Progress| {
                        let _ = tx.send((slot, Some(p)));
                    };
                    let r = load_variant(cfg, out, prep, top, f0, &mut own, &mut report);
                    let _ = tx.send((slot, None));
                    let mut g = shared.lock().unwrap_or_else(|e| e.into_inner());
                    let recorded = record_time(&mut g, f0, t);
                    let r = r.and_then(|v| recorded.map(|()| v));
                    let failed = r.is_err();
                    *results[i].lock().unwrap_or_else(|e| e.into_inner()) = Some(r);
                    if failed {
                        // No new variant starts after a failure.
                        next.store(cfg.f0.len(), Ordering::SeqCst);
                        break;
                    }
                }
            });
        }
        drop(tx);
        let mut shown: Vec<Option<Progress>> = (0..jobs).map(|_| None).collect();
        for (slot, p) in rx {
            shown[slot] = p;
            let running: Vec<&Progress> = shown.iter().flatten().collect();
            if running.is_empty() {
                continue;
            }
            let joined = |f: fn(&Progress) -> &str| {
                running.iter().map(|p| f(p)).collect::<Vec<_>>().join(" + ")
            };
            progress(Progress {
                stage: joined(|p| &p.stage),
                phase: joined(|p| &p.phase),
                step: running.iter().map(|p| p.step).sum(),
                max_steps: running.iter().map(|p| p.max_steps).sum(),
                time: running.iter().map(|p| p.time).fold(f64::INFINITY, f64::min),
            });
        }
    });
    *timing = shared.into_inner().unwrap_or_else(|e| e.into_inner());
    // The first failure in the order of cfg.f0 (variants not started after it have no result).
    let mut variants = Vec::new();
    for r in results {
        match r.into_inner().unwrap_or_else(|e| e.into_inner()) {
            Some(r) => variants.push(r?),
            None => {
                return Err(OedometerError::Failed(
                    "a variant was not run after another failed".into(),
                ));
            }
        }
    }
    Ok(variants)
}
