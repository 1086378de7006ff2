//! The load stages: per f0, the settled packing with the plate and crushing, run side by side;
//! each variant's summary record (displacements, breakages, mass balance, how quasi-static).

use super::super::config::Config;
use super::drivers::{LOAD_HEAD_WITHOUT_STAVES, Load, cos_cr, crushable_volume, sin_cr};
use super::prepare::{Prep, materials_json};
use super::stage::{Budget, run_stage, series_head};
use super::{
    OedometerError, Options, Progress, Res, is_grain, mass_of, read_rows, restore, root_of,
    steps_for, variant_name, write_timing,
};
use crate::dem::file::parse_scene;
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
        .ok_or_else(|| OedometerError::Failed(format!("no body \"{name}\" in the load stage")))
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
    let dir = out.join(&name);
    let doc = load_doc(cfg, &prep.settled, top, prep.dt, f0);
    let start = parse_scene(&doc).map_err(|e| OedometerError::Failed(e.to_string()))?;
    let plate = body_index(&start.scene, "plate")?;
    let floor = body_index(&start.scene, "floor")?;
    let begun_without_staves = dir.join("checkpoint.json").exists()
        && series_head(&dir).as_deref() == Some(LOAD_HEAD_WITHOUT_STAVES);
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
        peak: cfg.peak_force,
        load_time: cfg.load_time,
        unload_time: cfg.unload_time,
        steps: start.steps,
        peak_step: steps_for(cfg.load_time, prep.dt),
        dt: prep.dt,
    };
    let (_, end) = run_stage(&name, &dir, &doc, &driver, budget, progress)?;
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
    let quasi_static = quasi_static(cfg, &driver, &rows, &start.scene);
    let m0 = mass_of(&start.scene);
    let m1 = mass_of(&end);
    let removed_volume = Rational::from(&driver.volume0 - &crushable_volume(&end));
    let density = cfg.ballast.density;
    let removed_mass = Rational::from(&removed_volume * &exact_f64(density));
    Ok(json!({
        "f0": f0,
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
    cfg: &Config,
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
        let ratio = net.abs() / cfg.peak_force;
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
            let weight = cfg.ballast.density * get(r, "volume") * g;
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
