//! Checkpoints (`polyoracle-checkpoint/1`): the state of a running scene written with every f64
//! as its shortest round-trip decimal and read back bit for bit; and `scene_at`, that state as a
//! new scene file for other engines.

use super::{CHECKPOINT_FORMAT, Ctx, SceneFile, parse_scene};
use crate::dem::body::Body;
use crate::dem::crush::{Breakage, PieceRecord};
use crate::dem::scene::Scene;
use crate::error::InputError;
use crate::exact::Point;
use crate::exact::num::{points_json, rational_json};
use crate::geometry::ConvexPolyhedron;
use crate::geometry::contact::Candidate;
use serde_json::{Value, json};

/// The checkpoint of `scene` (run from `file`): everything that changes, f64 values as shortest
/// round-trip decimals (read back bit for bit).
pub fn checkpoint_json(file: &SceneFile, scene: &Scene) -> Value {
    let bodies: Vec<Value> = scene
        .bodies
        .iter()
        .map(|b| {
            let s = &b.state;
            json!({"pos": s.pos, "vel": s.vel, "ori": s.ori, "angvel": s.angvel, "angmom": s.angmom})
        })
        .collect();
    let contacts: Vec<Value> = scene
        .contacts
        .iter()
        .map(|(p, c)| json!({"pair": [p.0, p.1], "shear": c.shear, "normal": c.normal}))
        .collect();
    let hints: Vec<Value> = scene
        .hints
        .iter()
        .map(|(p, c)| json!({"pair": [p.0, p.1], "hint": c.to_json()}))
        .collect();
    let e = &scene.energy;
    let pieces: Vec<Value> = scene
        .pieces
        .iter()
        .map(|p| {
            let vertices = points_json(p.vertices.iter().map(Point::coords), rational_json);
            json!({"name": p.name, "material": p.material, "vertices": vertices})
        })
        .collect();
    let breakages: Vec<Value> = scene
        .breakages
        .iter()
        .map(|b| {
            json!({"step": b.step, "body": b.body, "pieces": b.pieces, "sigma_e": b.sigma_e,
                   "f_t": b.f_t, "removed_volume": b.removed_volume,
                   "removed_mass": b.removed_mass, "removed_kinetic": b.removed_kinetic})
        })
        .collect();
    let active: Vec<bool> = scene.bodies.iter().map(|b| b.active).collect();
    json!({
        "format": CHECKPOINT_FORMAT,
        "pieces": pieces,
        "active": active,
        "breakages": breakages,
        "removed_mass": scene.removed_mass,
        "undecided": scene.undecided,
        "scene": file.source,
        "step": scene.step,
        "time": scene.time,
        "bodies": bodies,
        "contacts": contacts,
        "hints": hints,
        "energy": {"contact_work": e.contact_work, "gravity_work": e.gravity_work,
                   "external_work": e.external_work, "damping_work": e.damping_work,
                   "friction": e.friction, "removed_kinetic": e.removed_kinetic},
    })
}

/// The scene of `file` at the state of `scene`, as a new scene file running `steps` steps: every
/// active body's shape becomes its exact world-frame vertices at that state (no offset), with its
/// velocity and angular velocity; everything else is copied. The parents of crushed grains are
/// left out and their pieces follow the scene's bodies, in their order, as free bodies of their
/// parent's material named `PARENT.K`. (A new scene, not a resumption: the body frames are
/// derived again from the world shapes, so the continuation agrees with the original run only
/// up to rounding.) Used to give other engines the same packing.
pub fn scene_at(file: &SceneFile, scene: &Scene, steps: u64) -> Value {
    let mut doc = file.source.clone();
    doc["name"] = json!(format!("{}-at-{}", file.name, scene.step));
    doc["steps"] = json!(steps);
    let source: Vec<Value> = doc
        .get("bodies")
        .and_then(Value::as_array)
        .cloned()
        .unwrap_or_default();
    let mut bodies = Vec::with_capacity(scene.bodies.len());
    for (i, body) in scene.bodies.iter().enumerate().filter(|(_, b)| b.active) {
        let mut b = source.get(i).cloned().unwrap_or_else(
            || json!({"name": body.name, "material": scene.materials[body.material].name}),
        );
        let shape = body.world_shape();
        let vertices = points_json(shape.vertices().iter().map(Point::coords), rational_json);
        b["shape"] = json!({ "vertices": vertices });
        b["velocity"] = json!(body.state.vel);
        b["angular_velocity"] = json!(body.state.angvel);
        bodies.push(b);
    }
    doc["bodies"] = Value::Array(bodies);
    doc
}

/// Restores a checkpoint: the scene file it came from, with the state at its step.
pub fn restore_checkpoint(doc: &Value) -> Result<SceneFile, InputError> {
    let ctx = Ctx {
        scene: "(checkpoint)".into(),
    };
    if doc.get("format").and_then(Value::as_str) != Some(CHECKPOINT_FORMAT) {
        return Err(ctx.err("format", format!("expected \"{CHECKPOINT_FORMAT}\"")));
    }
    ctx.known(
        doc,
        "",
        &[
            "format",
            "pieces",
            "active",
            "breakages",
            "removed_mass",
            "undecided",
            "scene",
            "step",
            "time",
            "bodies",
            "contacts",
            "hints",
            "energy",
        ],
    )?;
    let mut file = parse_scene(
        doc.get("scene")
            .ok_or_else(|| ctx.err("scene", "missing"))?,
    )?;
    let ctx = Ctx {
        scene: file.name.clone(),
    };
    let s = &mut file.scene;
    // The pieces made by crushing, rebuilt exactly as they were made (deterministic).
    for (k, p) in entries(doc, "pieces") {
        let f = format!("pieces[{k}]");
        let name = p
            .get("name")
            .and_then(Value::as_str)
            .ok_or_else(|| ctx.err(&format!("{f}.name"), "expected a string"))?;
        let material = p
            .get("material")
            .and_then(Value::as_u64)
            .map(|m| m as usize)
            .filter(|&m| m < s.materials.len())
            .ok_or_else(|| ctx.err(&format!("{f}.material"), "expected a material index"))?;
        let vs = p
            .get("vertices")
            .and_then(Value::as_array)
            .ok_or_else(|| ctx.err(&format!("{f}.vertices"), "expected an array"))?;
        let pts: Vec<Point> = vs
            .iter()
            .enumerate()
            .map(|(i, v)| ctx.exact3(Some(v), &format!("{f}.vertices[{i}]")))
            .map(|c| c.map(|c| Point::from_rationals(&c)))
            .collect::<Result<_, _>>()?;
        let shape = ConvexPolyhedron::from_points(&pts)
            .map_err(|_| ctx.err(&format!("{f}.vertices"), "flat"))?;
        let body = Body::new(
            name,
            &shape,
            s.materials[material].density,
            material,
            s.params.precision,
        )
        .map_err(|e| ctx.err(&f, e.to_string()))?;
        s.pieces.push(PieceRecord {
            name: name.to_string(),
            material,
            vertices: shape.vertices().to_vec(),
        });
        s.add_body(body);
    }
    if let Some(a) = doc.get("active") {
        let a = a
            .as_array()
            .filter(|a| a.len() == s.bodies.len())
            .ok_or_else(|| ctx.err("active", "expected one flag per body"))?;
        for (b, v) in s.bodies.iter_mut().zip(a) {
            b.active = v
                .as_bool()
                .ok_or_else(|| ctx.err("active", "expected booleans"))?;
        }
    }
    for (k, b) in entries(doc, "breakages") {
        let f = |x: &str| format!("breakages[{k}].{x}");
        let u = |x: &str| {
            b.get(x)
                .and_then(Value::as_u64)
                .ok_or_else(|| ctx.err(&f(x), "expected a non-negative integer"))
        };
        s.breakages.push(Breakage {
            step: u("step")?,
            body: u("body")? as usize,
            pieces: b
                .get("pieces")
                .and_then(Value::as_array)
                .ok_or_else(|| ctx.err(&f("pieces"), "expected an array"))?
                .iter()
                .map(|x| {
                    x.as_u64()
                        .map(|x| x as usize)
                        .ok_or_else(|| ctx.err(&f("pieces"), "expected indices"))
                })
                .collect::<Result<_, _>>()?,
            sigma_e: ctx.f64_at(b.get("sigma_e"), &f("sigma_e"))?,
            f_t: ctx.f64_at(b.get("f_t"), &f("f_t"))?,
            removed_volume: ctx.f64_at(b.get("removed_volume"), &f("removed_volume"))?,
            removed_mass: ctx.f64_at(b.get("removed_mass"), &f("removed_mass"))?,
            removed_kinetic: ctx.f64_at(b.get("removed_kinetic"), &f("removed_kinetic"))?,
        });
    }
    let n = s.bodies.len();
    if let Some((k, _)) = s
        .breakages
        .iter()
        .enumerate()
        .find(|(_, b)| b.body >= n || b.pieces.iter().any(|&p| p >= n))
    {
        return Err(ctx.err(
            &format!("breakages[{k}]"),
            format!("names a body beyond the checkpoint's {n}"),
        ));
    }
    s.removed_mass = ctx.f64_or(doc.get("removed_mass"), "removed_mass", 0.0)?;
    s.undecided = match doc.get("undecided") {
        None => 0,
        Some(v) => v
            .as_u64()
            .ok_or_else(|| ctx.err("undecided", "expected a non-negative integer"))?,
    };
    s.step = doc
        .get("step")
        .and_then(Value::as_u64)
        .ok_or_else(|| ctx.err("step", "expected a non-negative integer"))?;
    if s.step > file.steps {
        return Err(ctx.err(
            "step",
            format!("{} is beyond the scene's {} steps", s.step, file.steps),
        ));
    }
    s.time = ctx.f64_at(doc.get("time"), "time")?;
    let bodies = doc
        .get("bodies")
        .and_then(Value::as_array)
        .filter(|a| a.len() == s.bodies.len())
        .ok_or_else(|| ctx.err("bodies", "expected one state per body of the scene"))?;
    for (i, (b, v)) in s.bodies.iter_mut().zip(bodies).enumerate() {
        let f = |k: &str| format!("bodies[{i}].{k}");
        b.state.pos = ctx.vec3(v.get("pos"), &f("pos"))?;
        b.state.vel = ctx.vec3(v.get("vel"), &f("vel"))?;
        b.state.angvel = ctx.vec3(v.get("angvel"), &f("angvel"))?;
        b.state.angmom = ctx.vec3(v.get("angmom"), &f("angmom"))?;
        let q = v
            .get("ori")
            .and_then(Value::as_array)
            .filter(|a| a.len() == 4)
            .ok_or_else(|| ctx.err(&f("ori"), "expected [w, x, y, z]"))?;
        for k in 0..4 {
            b.state.ori[k] = ctx.f64_at(q.get(k), &format!("{}[{k}]", f("ori")))?;
        }
        if b.state.ori.iter().all(|x| *x == 0.0) {
            return Err(ctx.err(&f("ori"), "the zero quaternion is no orientation"));
        }
    }
    let n = s.bodies.len();
    let pair = |v: &Value, field: &str| -> Result<(usize, usize), InputError> {
        let p = v.get("pair").and_then(Value::as_array);
        let get = |k: usize| {
            p.and_then(|p| p.get(k))
                .and_then(Value::as_u64)
                .map(|x| x as usize)
        };
        match (get(0), get(1)) {
            (Some(i), Some(j)) if i < j && j < n => Ok((i, j)),
            _ => Err(ctx.err(field, "expected a pair [i, j] of body indices, i < j")),
        }
    };
    for (k, c) in entries(doc, "contacts") {
        let f = format!("contacts[{k}]");
        let p = pair(c, &format!("{f}.pair"))?;
        let state = crate::dem::law::ContactState {
            shear: ctx.vec3(c.get("shear"), &format!("{f}.shear"))?,
            normal: ctx.vec3(c.get("normal"), &format!("{f}.normal"))?,
        };
        s.contacts.insert(p, state);
    }
    for (k, h) in entries(doc, "hints") {
        let f = format!("hints[{k}]");
        let p = pair(h, &format!("{f}.pair"))?;
        let bad = || {
            ctx.err(
                &format!("{f}.hint"),
                "expected a separating-plane candidate",
            )
        };
        let c = h.get("hint").ok_or_else(bad)?;
        let c = Candidate::from_json(c, |_, _| bad())?;
        let (a, b) = (&s.bodies[p.0].local, &s.bodies[p.1].local);
        let edge = |e: (usize, usize), n: usize| e.0 < e.1 && e.1 < n;
        let fits = match &c {
            Candidate::FaceA(k) => *k < a.faces().len(),
            Candidate::FaceB(k) => *k < b.faces().len(),
            Candidate::Edges { a: ea, b: eb } => {
                edge(*ea, a.vertices().len()) && edge(*eb, b.vertices().len())
            }
        };
        if !fits {
            return Err(ctx.err(
                &format!("{f}.hint"),
                "names a face or vertex its bodies do not have",
            ));
        }
        s.hints.insert(p, c);
    }
    let e = doc.get("energy");
    let g = |k: &str| ctx.f64_at(e.and_then(|e| e.get(k)), &format!("energy.{k}"));
    s.energy.contact_work = g("contact_work")?;
    s.energy.gravity_work = g("gravity_work")?;
    s.energy.external_work = g("external_work")?;
    s.energy.damping_work = g("damping_work")?;
    s.energy.friction = g("friction")?;
    s.energy.removed_kinetic = ctx.f64_or(
        e.and_then(|e| e.get("removed_kinetic")),
        "energy.removed_kinetic",
        0.0,
    )?;
    Ok(file)
}

/// The entries of the array `key` of `doc`, numbered (none when it is absent or not an array).
fn entries<'a>(doc: &'a Value, key: &str) -> impl Iterator<Item = (usize, &'a Value)> {
    doc.get(key)
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
        .enumerate()
}
