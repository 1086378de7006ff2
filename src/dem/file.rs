//! Scene files (`polyoracle-scene/1`) and checkpoints (`polyoracle-checkpoint/1`); formats in
//! golden/README.md ("Scenes"). Every problem is an error naming the scene and the field; nothing
//! panics.
//!
//! Reading a scene file is here; the state of a running scene written out and read back
//! (checkpoints, `scene_at`) is in [`checkpoint`].

mod checkpoint;

pub use checkpoint::{checkpoint_json, restore_checkpoint, scene_at};

use super::body::{Body, Motion};
use super::crush::Crushing;
use super::law::Material;
use super::scene::{Params, Scene};
use crate::error::{InputError, Place};
use crate::exact::num::{parse_json_number, parse_rational_string};
use crate::exact::{Point, Precision, Rotation};
use crate::geometry::ConvexPolyhedron;
use crate::geometry::grain::{GrainParams, grain};
use crate::geometry::split::{Criterion, Splitting, Strength};
use rug::Rational;
use serde_json::Value;

/// The format tag of a scene file.
pub const SCENE_FORMAT: &str = "polyoracle-scene/1";
/// The format tag of a checkpoint.
pub const CHECKPOINT_FORMAT: &str = "polyoracle-checkpoint/1";

/// A scene read from a file: the simulation, how long to run, how often to write.
#[derive(Clone, Debug)]
pub struct SceneFile {
    /// Name.
    pub name: String,
    /// The simulation at step 0.
    pub scene: Scene,
    /// Steps to run.
    pub steps: u64,
    /// Output interval (steps) of the series and snapshots.
    pub output_every: u64,
    /// Checkpoint interval (steps).
    pub checkpoint_every: u64,
    /// The file's JSON (kept in checkpoints).
    pub source: Value,
}

struct Ctx {
    scene: String,
}

impl Ctx {
    /// An error for the first key of the object `v` (at `field`, "" for the top) not in `keys`.
    fn known(&self, v: &Value, field: &str, keys: &[&str]) -> Result<(), InputError> {
        let Some(o) = v.as_object() else {
            return Err(self.err(
                if field.is_empty() { "(top)" } else { field },
                "expected an object",
            ));
        };
        match o.keys().find(|k| !keys.contains(&k.as_str())) {
            None => Ok(()),
            Some(k) => {
                let at = if field.is_empty() {
                    k.clone()
                } else {
                    format!("{field}.{k}")
                };
                Err(self.err(&at, format!("unknown key (known: {})", keys.join(", "))))
            }
        }
    }
    /// The array `key` of `doc`, which must be non-empty.
    fn non_empty_array<'a>(&self, doc: &'a Value, key: &str) -> Result<&'a Vec<Value>, InputError> {
        doc.get(key)
            .and_then(Value::as_array)
            .filter(|a| !a.is_empty())
            .ok_or_else(|| self.err(key, "expected a non-empty array"))
    }

    fn err(&self, field: &str, m: impl Into<String>) -> InputError {
        InputError::new(Place::Scene(self.scene.clone()), field, m)
    }
    fn f64_at(&self, v: Option<&Value>, field: &str) -> Result<f64, InputError> {
        let x = v
            .and_then(Value::as_f64)
            .ok_or_else(|| self.err(field, "expected a number"))?;
        if !x.is_finite() {
            return Err(self.err(field, "not a finite number"));
        }
        Ok(x)
    }
    fn f64_or(&self, v: Option<&Value>, field: &str, default: f64) -> Result<f64, InputError> {
        match v {
            None => Ok(default),
            Some(_) => self.f64_at(v, field),
        }
    }
    fn vec3(&self, v: Option<&Value>, field: &str) -> Result<[f64; 3], InputError> {
        let a = v
            .and_then(Value::as_array)
            .filter(|a| a.len() == 3)
            .ok_or_else(|| self.err(field, "expected [x, y, z]"))?;
        let mut out = [0.0; 3];
        for k in 0..3 {
            out[k] = self.f64_at(a.get(k), &format!("{field}[{k}]"))?;
        }
        Ok(out)
    }
    fn vec3_or(&self, v: Option<&Value>, field: &str) -> Result<[f64; 3], InputError> {
        match v {
            None => Ok([0.0; 3]),
            Some(_) => self.vec3(v, field),
        }
    }
    fn exact(&self, v: &Value, field: &str) -> Result<Rational, InputError> {
        match v {
            Value::String(s) => parse_rational_string(s),
            Value::Number(n) => parse_json_number(&n.to_string()),
            _ => return Err(self.err(field, "expected a number or a \"p/q\" string")),
        }
        .map_err(|e| self.err(field, e.to_string()))
    }
    fn exact3(&self, v: Option<&Value>, field: &str) -> Result<[Rational; 3], InputError> {
        let a = v
            .and_then(Value::as_array)
            .filter(|a| a.len() == 3)
            .ok_or_else(|| self.err(field, "expected [x, y, z]"))?;
        let mut out: [Rational; 3] = Default::default();
        for k in 0..3 {
            out[k] = self.exact(&a[k], &format!("{field}[{k}]"))?;
        }
        Ok(out)
    }
}

fn shape(ctx: &Ctx, v: Option<&Value>, field: &str) -> Result<ConvexPolyhedron, InputError> {
    let v = v.ok_or_else(|| ctx.err(field, "missing"))?;
    ctx.known(v, field, &["vertices", "box", "grain", "offset"])?;
    if ["vertices", "box", "grain"]
        .iter()
        .filter(|k| v.get(**k).is_some())
        .count()
        > 1
    {
        return Err(ctx.err(field, "give one of \"vertices\", \"box\" and \"grain\""));
    }
    let points: Vec<Point> = if let Some(vs) = v.get("vertices") {
        let vs = vs
            .as_array()
            .ok_or_else(|| ctx.err(&format!("{field}.vertices"), "expected an array"))?;
        vs.iter()
            .enumerate()
            .map(|(i, p)| ctx.exact3(Some(p), &format!("{field}.vertices[{i}]")))
            .map(|c| c.map(|c| Point::from_rationals(&c)))
            .collect::<Result<_, _>>()?
    } else if let Some(b) = v.get("box") {
        let f = format!("{field}.box");
        let lo = ctx.exact3(b.get(0), &format!("{f}[0]"))?;
        let hi = ctx.exact3(b.get(1), &format!("{f}[1]"))?;
        if (0..3).any(|k| lo[k] >= hi[k]) {
            return Err(ctx.err(&f, "expected [min, max] with min < max on every axis"));
        }
        let mut pts = Vec::new();
        for i in 0..8 {
            let c: [Rational; 3] = std::array::from_fn(|k| {
                if i >> k & 1 == 1 {
                    hi[k].clone()
                } else {
                    lo[k].clone()
                }
            });
            pts.push(Point::from_rationals(&c));
        }
        pts
    } else if let Some(g) = v.get("grain") {
        let f = format!("{field}.grain");
        ctx.known(g, &f, &["seed", "params"])?;
        let seed = match g.get("seed") {
            Some(Value::Number(n)) => n.as_u64(),
            Some(Value::String(s)) => s.parse().ok(),
            _ => None,
        }
        .ok_or_else(|| ctx.err(&format!("{f}.seed"), "expected an integer in [0, 2^64)"))?;
        let mut p = GrainParams::default();
        if let Some(params) = g.get("params") {
            ctx.known(
                params,
                &format!("{f}.params"),
                &["l_min", "scale", "grading", "max_rejections", "max_nuclei"],
            )?;
            if let Some(x) = params.get("l_min") {
                p.l_min = ctx.exact(x, &format!("{f}.params.l_min"))?;
            }
            if let Some(x) = params.get("scale") {
                p.scale = ctx.exact3(Some(x), &format!("{f}.params.scale"))?;
            }
            if let Some(x) = params.get("grading") {
                let a = x
                    .as_array()
                    .filter(|a| a.len() == 2)
                    .ok_or_else(|| ctx.err(&format!("{f}.params.grading"), "expected [lo, hi]"))?;
                p.grading = Some([
                    ctx.exact(&a[0], &format!("{f}.params.grading[0]"))?,
                    ctx.exact(&a[1], &format!("{f}.params.grading[1]"))?,
                ]);
            }
            if let Some(x) = params.get("max_nuclei") {
                p.max_nuclei = x
                    .as_u64()
                    .and_then(|x| u32::try_from(x).ok())
                    .ok_or_else(|| {
                        ctx.err(
                            &format!("{f}.params.max_nuclei"),
                            "expected an integer below 2^32",
                        )
                    })?;
            }
            if let Some(x) = params.get("max_rejections") {
                p.max_rejections =
                    x.as_u64()
                        .and_then(|x| u32::try_from(x).ok())
                        .ok_or_else(|| {
                            ctx.err(
                                &format!("{f}.params.max_rejections"),
                                "expected an integer below 2^32",
                            )
                        })?;
            }
        }
        if let Some((k, why)) = p.out_of_range() {
            return Err(ctx.err(&format!("{f}.params.{k}"), why));
        }
        let g = grain(seed, &p).map_err(|e| ctx.err(&format!("{f}.params"), e.to_string()))?;
        g.polyhedron.vertices().to_vec()
    } else {
        return Err(ctx.err(
            field,
            "expected {\"vertices\": ...}, {\"box\": ...} or {\"grain\": ...}",
        ));
    };
    let hull = ConvexPolyhedron::from_points(&points).map_err(|_| {
        ctx.err(
            field,
            "the shape is flat (fewer than 4 affinely independent points)",
        )
    })?;
    Ok(match v.get("offset") {
        None => hull,
        Some(o) => {
            let t = ctx.exact3(Some(o), &format!("{field}.offset"))?;
            hull.rigid_image(&Rotation::identity(), &t)
        }
    })
}

/// Whether `name` is safe as (part of) a file name: 1 to 100 ASCII letters, digits, `-`, `_`
/// and `.`, not starting with `.` (so never `..`, a path or a hidden file).
pub fn is_file_name(name: &str) -> bool {
    (1..=100).contains(&name.len())
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

/// Reads a scene file's JSON.
pub fn parse_scene(doc: &Value) -> Result<SceneFile, InputError> {
    let mut ctx = Ctx {
        scene: "(unnamed)".into(),
    };
    if doc.get("format").and_then(Value::as_str) != Some(SCENE_FORMAT) {
        return Err(ctx.err("format", format!("expected \"{SCENE_FORMAT}\"")));
    }
    let name = doc
        .get("name")
        .and_then(Value::as_str)
        .ok_or_else(|| ctx.err("name", "expected a string"))?
        .to_string();
    if !is_file_name(&name) {
        return Err(ctx.err(
            "name",
            format!("{name:?}: expected 1 to 100 letters, digits, -, _ and . (not first), as it names output files"),
        ));
    }
    ctx.scene = name.clone();
    ctx.known(
        doc,
        "",
        &[
            "format",
            "name",
            "dt",
            "steps",
            "gravity",
            "damping",
            "precision_bits",
            "output",
            "materials",
            "bodies",
            "crushing",
            "placement",
            "oedometer",
        ],
    )?;
    if let Some(o) = doc.get("output") {
        ctx.known(o, "output", &["every", "checkpoint_every"])?;
    }
    if let Some(o @ Value::Object(_)) = doc.get("dt") {
        ctx.known(o, "dt", &["auto"])?;
    }
    let precision = match doc.get("precision_bits") {
        None => Precision::default(),
        Some(v) => Precision(
            v.as_u64()
                .filter(|b| (53..=65536).contains(b))
                .ok_or_else(|| ctx.err("precision_bits", "expected an integer in [53, 65536]"))?
                as u32,
        ),
    };
    let mats = ctx.non_empty_array(doc, "materials")?;
    let mut materials = Vec::new();
    for (i, m) in mats.iter().enumerate() {
        let f = |k: &str| format!("materials[{i}].{k}");
        ctx.known(
            m,
            &format!("materials[{i}]"),
            &["name", "density", "k_n", "k_s", "friction", "crushable"],
        )?;
        let name = m
            .get("name")
            .and_then(Value::as_str)
            .ok_or_else(|| ctx.err(&f("name"), "expected a string"))?;
        let mat = Material {
            name: name.into(),
            density: ctx.f64_at(m.get("density"), &f("density"))?,
            k_n: ctx.f64_at(m.get("k_n"), &f("k_n"))?,
            k_s: ctx.f64_or(m.get("k_s"), &f("k_s"), 0.0)?,
            friction: ctx.f64_or(m.get("friction"), &f("friction"), 0.0)?,
            crushable: match m.get("crushable") {
                None => false,
                Some(v) => v
                    .as_bool()
                    .ok_or_else(|| ctx.err(&f("crushable"), "expected true or false"))?,
            },
        };
        for (x, key, ok, want) in [
            (
                mat.density,
                "density",
                mat.density > 0.0,
                "must be positive",
            ),
            (mat.k_n, "k_n", mat.k_n > 0.0, "must be positive"),
            (mat.k_s, "k_s", mat.k_s >= 0.0, "must be >= 0"),
        ] {
            if !ok {
                return Err(ctx.err(&f(key), format!("{want}, got {x:e}")));
            }
        }
        if !(0.0..std::f64::consts::FRAC_PI_2).contains(&mat.friction) {
            return Err(ctx.err(&f("friction"), "expected an angle in [0, pi/2) radians"));
        }
        if materials.iter().any(|x: &Material| x.name == mat.name) {
            return Err(ctx.err(&f("name"), format!("duplicate material \"{name}\"")));
        }
        materials.push(mat);
    }
    let bs = ctx.non_empty_array(doc, "bodies")?;
    let mut bodies = Vec::new();
    for (i, b) in bs.iter().enumerate() {
        let f = |k: &str| format!("bodies[{i}].{k}");
        ctx.known(
            b,
            &format!("bodies[{i}]"),
            &[
                "name",
                "material",
                "shape",
                "motion",
                "blocked",
                "velocity",
                "angular_velocity",
                "force",
            ],
        )?;
        let bname = b
            .get("name")
            .and_then(Value::as_str)
            .map(str::to_string)
            .unwrap_or_else(|| format!("body{i}"));
        let mname = b
            .get("material")
            .and_then(Value::as_str)
            .ok_or_else(|| ctx.err(&f("material"), "expected a material name"))?;
        let mi = materials
            .iter()
            .position(|m| m.name == mname)
            .ok_or_else(|| ctx.err(&f("material"), format!("no material \"{mname}\"")))?;
        let world = shape(&ctx, b.get("shape"), &f("shape"))?;
        let mut body = Body::new(&bname, &world, materials[mi].density, mi, precision)
            .map_err(|e| ctx.err(&f("shape"), e.to_string()))?;
        body.motion = match b.get("motion").and_then(Value::as_str).unwrap_or("free") {
            "free" => Motion::Free,
            "fixed" => Motion::Fixed,
            "prescribed" => Motion::Prescribed,
            other => {
                return Err(ctx.err(
                    &f("motion"),
                    format!("\"{other}\" is not free, fixed or prescribed"),
                ));
            }
        };
        if let Some(bl) = b.get("blocked") {
            let s = bl
                .as_str()
                .ok_or_else(|| ctx.err(&f("blocked"), "expected a string of xyzXYZ"))?;
            for c in s.chars() {
                let k = "xyzXYZ"
                    .find(c)
                    .ok_or_else(|| ctx.err(&f("blocked"), format!("'{c}' is not one of xyzXYZ")))?;
                body.blocked[k] = true;
            }
        }
        body.state.vel = ctx.vec3_or(b.get("velocity"), &f("velocity"))?;
        let w = ctx.vec3_or(b.get("angular_velocity"), &f("angular_velocity"))?;
        body.set_angular_velocity(w);
        body.external_force = ctx.vec3_or(b.get("force"), &f("force"))?;
        bodies.push(body);
    }
    let dt = match doc.get("dt") {
        Some(Value::Object(o)) => {
            let safety = ctx.f64_at(o.get("auto"), "dt.auto")?;
            if !(safety > 0.0 && safety <= 1.0) {
                return Err(ctx.err("dt.auto", "expected a safety factor in (0, 1]"));
            }
            safety
                * critical_time_step(&bodies, &materials)
                    .ok_or_else(|| ctx.err("dt", "no free body to estimate a time step from"))?
        }
        v => ctx.f64_at(v, "dt")?,
    };
    if dt <= 0.0 {
        return Err(ctx.err("dt", "must be positive"));
    }
    let steps = doc
        .get("steps")
        .and_then(Value::as_u64)
        .ok_or_else(|| ctx.err("steps", "expected a non-negative integer"))?;
    let damping = ctx.f64_or(doc.get("damping"), "damping", 0.2)?;
    if !(0.0..1.0).contains(&damping) {
        return Err(ctx.err("damping", "expected a value in [0, 1)"));
    }
    let every = |key: &str, default: u64| -> Result<u64, InputError> {
        match doc.get("output").and_then(|o| o.get(key)) {
            None => Ok(default),
            Some(v) => v
                .as_u64()
                .filter(|&x| x > 0)
                .ok_or_else(|| ctx.err(&format!("output.{key}"), "expected a positive integer")),
        }
    };
    let params = Params {
        dt,
        gravity: ctx.vec3_or(doc.get("gravity"), "gravity")?,
        damping,
        precision,
    };
    let crushing = match doc.get("crushing") {
        None => None,
        Some(c) => Some(crushing(&ctx, c, dt)?),
    };
    let mut scene = Scene::new(bodies, materials, params);
    scene.crushing = crushing;
    Ok(SceneFile {
        name,
        scene,
        steps,
        output_every: every("every", 100)?,
        checkpoint_every: every("checkpoint_every", 1000)?,
        source: doc.clone(),
    })
}

/// The time-step estimate of `"dt": {"auto": s}` (before the safety factor s): the smallest
/// sqrt(m / (k_n A)) over free bodies, A = pi r_eq^2 the cross-section of the body's
/// equivalent sphere and k_n the stiffest pair k_n the body can form with any material of the
/// scene: the period / (2 pi) of the body on a volumetric spring pressed over a whole
/// cross-section (a face-to-face contact: F = k_n A depth). Ours: YADE's PWaveTimeStep only
/// considers spheres (it returns 1 s for polyhedra), and its GlobalStiffnessTimeStepper misreads
/// polyhedral contacts. Every operation is IEEE (sqrt correctly rounded; the cube root through
/// MPFR at 53 bits), so the estimate is the same on every machine.
pub fn critical_time_step(bodies: &[Body], materials: &[Material]) -> Option<f64> {
    bodies
        .iter()
        .filter(|b| b.motion == Motion::Free)
        .map(|b| {
            let own = &materials[b.material];
            let k = materials
                .iter()
                .map(|m| super::law::pair_props(own, m).k_n)
                .fold(0.0, f64::max);
            let v = crate::exact::rational_to_f64(&b.volume);
            let r = rug::Float::with_val(53, 3.0 * v / (4.0 * std::f64::consts::PI))
                .cbrt()
                .to_f64();
            (b.mass / (k * std::f64::consts::PI * r * r)).sqrt()
        })
        .reduce(f64::min)
}

/// `strength` with the `crushing` object's `{prefix}r0` and `{prefix}alpha` where given, checked
/// ([`Strength::out_of_range`]).
fn size_effect(
    ctx: &Ctx,
    c: &Value,
    prefix: &str,
    mut strength: Strength,
) -> Result<Strength, InputError> {
    if let Some(v) = c.get(format!("{prefix}r0").as_str()) {
        strength.r0 = ctx.exact(v, &format!("crushing.{prefix}r0"))?;
    }
    if let Some(v) = c.get(format!("{prefix}alpha").as_str()) {
        strength.alpha = ctx.exact(v, &format!("crushing.{prefix}alpha"))?;
    }
    if let Some((k, why)) = strength.out_of_range() {
        return Err(ctx.err(&format!("crushing.{prefix}{k}"), why));
    }
    Ok(strength)
}

/// The `crushing` object: `{"every": steps | "interval": seconds (default 0.001 s), "criterion":
/// "paper" | "yade_von_mises" | "tau_max", "f0": Pa, "r0": m, "alpha", "min_volume": m^3, "gap": m,
/// "shear_f0", "shear_r0", "shear_alpha"}` (defaults 500 MPa, 1 mm, 1, 1 cm^3, the criterion's
/// default gap (0 for "paper", YADE's 2e-8 m for the others), no shear test; lengths and
/// strengths exact as written).
fn crushing(ctx: &Ctx, c: &Value, dt: f64) -> Result<Crushing, InputError> {
    const KNOWN: [&str; 11] = [
        "every",
        "interval",
        "criterion",
        "f0",
        "r0",
        "alpha",
        "min_volume",
        "gap",
        "shear_f0",
        "shear_r0",
        "shear_alpha",
    ];
    if let Some(k) = c
        .as_object()
        .ok_or_else(|| ctx.err("crushing", "expected an object"))?
        .keys()
        .find(|k| !KNOWN.contains(&k.as_str()))
    {
        return Err(ctx.err(&format!("crushing.{k}"), "unknown key"));
    }
    let every = match (c.get("every"), c.get("interval")) {
        (Some(e), _) => e
            .as_u64()
            .filter(|&x| x > 0)
            .ok_or_else(|| ctx.err("crushing.every", "expected a positive integer"))?,
        (None, i) => {
            let t = ctx.f64_or(i, "crushing.interval", 1e-3)?;
            if t <= 0.0 {
                return Err(ctx.err("crushing.interval", "must be positive"));
            }
            ((t / dt).round() as u64).max(1)
        }
    };
    let criterion = match c.get("criterion").map(|v| v.as_str()) {
        None | Some(Some("paper")) => Criterion::Paper,
        Some(Some("yade_von_mises")) => Criterion::YadeVonMises,
        Some(Some("tau_max")) => Criterion::TauMax,
        _ => {
            return Err(ctx.err(
                "crushing.criterion",
                "expected \"paper\", \"yade_von_mises\" or \"tau_max\"",
            ));
        }
    };
    let mut strength = Strength::default();
    if let Some(v) = c.get("f0") {
        strength.f0 = ctx.exact(v, "crushing.f0")?;
    }
    let strength = size_effect(ctx, c, "", strength)?;
    let shear_strength = if c.get("shear_f0").is_some() {
        if criterion != Criterion::TauMax {
            return Err(ctx.err("crushing.shear_f0", "only for the criterion \"tau_max\""));
        }
        let s = Strength {
            f0: ctx.exact(&c["shear_f0"], "crushing.shear_f0")?,
            ..Strength::default()
        };
        Some(size_effect(ctx, c, "shear_", s)?)
    } else {
        if let Some(k) = ["shear_r0", "shear_alpha"]
            .into_iter()
            .find(|k| c.get(*k).is_some())
        {
            return Err(ctx.err(&format!("crushing.{k}"), "needs crushing.shear_f0"));
        }
        None
    };
    let gap = match c.get("gap") {
        None => criterion.default_gap(),
        Some(v) => {
            let g = ctx.exact(v, "crushing.gap")?;
            if g < 0 {
                return Err(ctx.err("crushing.gap", "must be >= 0"));
            }
            g
        }
    };
    let min_volume = match c.get("min_volume") {
        None => Rational::from((1, 1_000_000)),
        Some(v) => ctx.exact(v, "crushing.min_volume")?,
    };
    Ok(Crushing {
        every,
        splitting: Splitting {
            criterion,
            strength,
            shear_strength,
            gap,
        },
        min_volume,
    })
}
