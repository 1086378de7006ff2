//! The shared preparation: the grain library and its placement, the fall, the removal above
//! the height limit, the vibration and the settling; the settled packing.

use super::super::config::Config;
use super::super::placement::{Cylinder, Placement, PlacementSpec, SceneParams, place, scene_text};
use super::drivers::{Fall, Settling, StageDriver, Vibrate};
use super::stage::{Budget, run_stage};
use super::{OedometerError, Progress, Res, io, read_json, read_rows, steps_for, write_json};
use crate::dem::body::Motion;
use crate::dem::file::{parse_scene, scene_at};
use crate::dem::scene::Scene;
use crate::exact::exact_f64;
use crate::geometry::ConvexPolyhedron;
use crate::geometry::grain::grain;
use crate::io::library::grain_seed;
use rug::Rational;
use serde_json::{Value, json};
use std::path::Path;

/// The grains of the library, generated in-process (the `grains` op with the library seed).
fn library(cfg: &Config) -> Res<Vec<ConvexPolyhedron>> {
    let params = cfg.grain_params();
    (0..cfg.grains)
        .map(|i| {
            grain(grain_seed(cfg.grain_seed, i), &params)
                .map(|g| g.polyhedron)
                .map_err(|e| OedometerError::Input(format!("grains: grain {i}: {e}")))
        })
        .collect()
}

/// The stages' materials: the ballast (index [`BALLAST`](super::BALLAST); crushable in the load stages) and steel.
pub(super) fn materials_json(cfg: &Config, crushable: bool) -> Value {
    let b = &cfg.ballast;
    let s = &cfg.steel;
    json!([
        {"name": "ballast", "density": b.density, "k_n": b.k_n, "k_s": b.k_s,
         "friction": b.friction, "crushable": crushable},
        {"name": "steel", "density": s.density, "k_n": s.k_n, "k_s": s.k_s, "friction": s.friction}
    ])
}

/// What the placement stage records.
fn placement_json(p: &Placement, asked: u64) -> Value {
    json!({"asked": asked, "placed": p.placed.len(), "skipped": p.skipped.len(),
           "tries": p.tries, "rejected_container": p.rejected_container,
           "rejected_collision": p.rejected_collision})
}

/// The exact largest z of the active free bodies' world vertices.
pub(super) fn top_of(scene: &Scene) -> Option<Rational> {
    scene
        .bodies
        .iter()
        .filter(|b| b.active && b.motion == Motion::Free)
        .flat_map(|b| {
            b.world_shape()
                .vertices()
                .iter()
                .map(|v| v.coords()[2].clone())
                .collect::<Vec<_>>()
        })
        .max()
}

/// The outcome of the preparation, for the summary.
pub(super) struct Prep {
    pub(super) settled: Value,
    pub(super) dt: f64,
    pub(super) placement: Value,
    pub(super) fall: Value,
    pub(super) removal: Value,
    pub(super) vibrate: Value,
}

/// A settling stage's record: where it ended, the unbalanced-force ratio of its last step (from
/// its last CSV row: a restored checkpoint holds no contact forces) and whether it ended on the
/// threshold (else on its time limit).
fn stage_record(dir: &Path, scene: &Scene, from: u64, s: &Settling) -> Res<Value> {
    let rows = read_rows(&dir.join("series.csv"))?;
    let u = rows.last().and_then(|r| r.get("unbalanced").copied());
    let reached = scene.step >= from + s.min && u.is_some_and(|u| u < s.threshold);
    Ok(
        json!({"steps": scene.step, "time": scene.time, "unbalanced": u,
              "reached_threshold": reached, "kinetic": scene.kinetic_energy()}),
    )
}

pub(super) fn prepare(
    cfg: &Config,
    out: &Path,
    budget: &mut Budget,
    progress: &mut dyn FnMut(Progress),
) -> Res<Prep> {
    let prep = out.join("prep");
    std::fs::create_dir_all(&prep).map_err(io(&prep))?;
    // 1. Placement (deterministic; redone on every start, it takes seconds).
    let placed_path = prep.join("placed.json");
    let placement_rec_path = prep.join("placement.json");
    let (placed, placement_rec) = if placed_path.exists() && placement_rec_path.exists() {
        (read_json(&placed_path)?, read_json(&placement_rec_path)?)
    } else {
        progress(Progress {
            stage: "placement".into(),
            phase: format!("{} grains", cfg.grains),
            step: 0,
            max_steps: cfg.grains,
            time: 0.0,
        });
        let grains = library(cfg)?;
        let spec = PlacementSpec {
            seed: cfg.placement_seed,
            cylinder: Cylinder {
                diameter: cfg.diameter,
                staves: cfg.staves,
                wall: cfg.wall,
                top: cfg.height,
            },
            floor: 0.0,
            height: cfg.height,
            max_tries: cfg.max_tries,
        };
        let p = place(&grains, &spec, |placed, skipped| {
            progress(Progress {
                stage: "placement".into(),
                phase: format!("{placed} placed, {skipped} skipped"),
                step: (placed + skipped) as u64,
                max_steps: cfg.grains,
                time: 0.0,
            })
        });
        if p.placed.is_empty() {
            return Err(OedometerError::Input(format!(
                "placement: no grain fits the cylinder (diameter {} m, height {} m)",
                cfg.diameter, cfg.height
            )));
        }
        let params = SceneParams {
            name: format!("{}-fall", cfg.name),
            steps: 0,
            dt_safety: cfg.dt_safety,
        };
        let text = scene_text(&grains, &spec, &p, &params, "(generated in-process)");
        let mut doc: Value = serde_json::from_str(&text).expect("scene_text writes JSON");
        doc["materials"] = materials_json(cfg, false);
        doc["damping"] = json!(cfg.damping);
        doc["gravity"] = json!([0.0, 0.0, -cfg.fall.gravity_factor * cfg.g]);
        let rec = placement_json(&p, cfg.grains);
        write_json(&placed_path, &doc)?;
        write_json(&placement_rec_path, &rec)?;
        (doc, rec)
    };
    // dt: the estimate on the placed grains, fixed from here on.
    let dt = parse_scene(&placed)
        .map_err(OedometerError::Scene)?
        .scene
        .params
        .dt;
    // 2. Fall.
    let settling = Settling::of(&cfg.fall, dt);
    let mut fall_doc = placed.clone();
    fall_doc["dt"] = json!(dt);
    fall_doc["steps"] = json!(settling.max);
    fall_doc["output"] =
        json!({"every": cfg.output_every, "checkpoint_every": cfg.checkpoint_every});
    let fall = Fall {
        gravity: cfg.fall.gravity_factor * cfg.g,
        friction: cfg.fall_friction,
        settling,
    };
    let (ffile, fscene) = run_stage(
        "fall",
        &prep.join("fall"),
        &fall_doc,
        &fall,
        budget,
        progress,
    )?;
    let fall_rec = stage_record(&prep.join("fall"), &fscene, 0, &settling)?;
    // 3. Removal above the height limit (exact).
    let limit = exact_f64(cfg.removal_height);
    let mut trimmed = scene_at(&ffile, &fscene, 0);
    let (mut kept, mut removed, mut removed_mass) = (0u64, 0u64, 0.0);
    if let Some(bodies) = trimmed.get_mut("bodies").and_then(Value::as_array_mut) {
        let mut keep = Vec::new();
        for (b, body) in bodies.iter().zip(&fscene.bodies) {
            let free = body.motion == Motion::Free;
            let above = free
                && body
                    .world_shape()
                    .vertices()
                    .iter()
                    .any(|v| v.coords()[2] > limit);
            if above {
                removed += 1;
                removed_mass += body.mass;
            } else {
                kept += u64::from(free);
                keep.push(b.clone());
            }
        }
        *bodies = keep;
    }
    if kept == 0 {
        return Err(OedometerError::Input(format!(
            "removal.height: no grain is below {} m after the fall",
            cfg.removal_height
        )));
    }
    let removal_rec = json!({"height": cfg.removal_height, "removed": removed, "kept": kept,
                             "removed_mass": removed_mass});
    // 4. Vibration and settling, full friction.
    let vib = Vibrate {
        interval: steps_for(cfg.interval, dt),
        intervals: 4 * u64::from(cfg.cycles),
        acceleration: cfg.acceleration_factor * cfg.g,
        vertical: cfg.vibration_gravity_factor * cfg.g,
        settle_gravity: cfg.settle.gravity_factor * cfg.g,
        settling: Settling::of(&cfg.settle, dt),
    };
    trimmed["name"] = json!(format!("{}-vibrate", cfg.name));
    trimmed["materials"] = materials_json(cfg, false);
    trimmed["steps"] = json!(vib.max_steps());
    trimmed["gravity"] = json!([0.0, 0.0, -cfg.settle.gravity_factor * cfg.g]);
    let (vfile, vscene) = run_stage(
        "vibrate",
        &prep.join("vibrate"),
        &trimmed,
        &vib,
        budget,
        progress,
    )?;
    let mut vib_rec = stage_record(
        &prep.join("vibrate"),
        &vscene,
        vib.vibration_steps(),
        &vib.settling,
    )?;
    vib_rec["vibration_steps"] = json!(vib.vibration_steps());
    // 5. The settled packing: the load stages' common start.
    let mut settled = scene_at(&vfile, &vscene, 0);
    settled["name"] = json!(format!("{}-settled", cfg.name));
    settled["gravity"] = json!([0.0, 0.0, -cfg.settle.gravity_factor * cfg.g]);
    write_json(&prep.join("settled.json"), &settled)?;
    Ok(Prep {
        settled,
        dt,
        placement: placement_rec,
        fall: fall_rec,
        removal: removal_rec,
        vibrate: vib_rec,
    })
}
