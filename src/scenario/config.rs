//! The oedometer's configuration (`polyoracle-oedometer/1`, a JSON object): the two presets and
//! the merge of a user's file onto one of them. Every key, its unit, its default and where the
//! default comes from: golden/README.md, "Oedometer configuration". A user file holds only the
//! keys it changes; an unknown key, or a value of the wrong kind, is an error naming its path.

use crate::error::{InputError, Place};
use crate::exact::exact_f64;
use serde_json::{Value, json};

/// The format tag.
pub const CONFIG_FORMAT: &str = "polyoracle-oedometer/1";

/// The paper preset (section 5 of the paper; each value and its source or reason: golden/README.md,
/// "Oedometer"): every default.
fn paper() -> Value {
    json!({
        "format": CONFIG_FORMAT,
        "name": "paper",
        "grains": {"count": 450, "seed": 1, "grading_mm": [37.5, 50.0], "l_min": 1.0},
        "placement": {"seed": 1, "diameter": 0.3, "height": 1.0, "staves": 24, "wall": 0.02,
                      "max_tries": 1000},
        "materials": {
            "ballast": {"density": 2600.0, "k_n": 1e11, "k_s": 1e7, "friction": 0.5},
            "steel": {"density": 7800.0, "k_n": 1e12, "k_s": 1e8, "friction": 0.5}
        },
        "dt_safety": 0.2,
        "damping": 0.2,
        "g": 9.81,
        "fall": {"gravity_factor": 5.0, "friction": 0.1, "unbalanced": 0.05,
                 "min_time": 0.1, "max_time": 1.0},
        "removal": {"height": 0.18},
        "vibration": {"cycles": 3, "interval": 0.02, "acceleration_factor": 5.0,
                      "gravity_factor": 5.0},
        "settle": {"gravity_factor": 1.0, "unbalanced": 0.05, "min_time": 0.02, "max_time": 0.5},
        "loading": {"peak_force": 1.5e6, "load_time": 0.3333333333333333,
                    "unload_time": 0.3333333333333333, "plate_thickness": 0.02},
        "crushing": {"criterion": "paper", "f0": [4e8, 5e8, 6e8], "r0": 0.001, "alpha": 1.0,
                     "interval": 0.001, "min_volume": 1e-6},
        "output": {"every": 200, "checkpoint_every": 2000}
    })
}

/// The smoke preset: the paper's test scaled down to run in minutes and still show its physics
/// (golden/README.md says what is scaled and why): 80 grains of 31.5-40 mm asked in a 0.15 m
/// cylinder 0.4 m tall (about 37 kept), both stiffnesses 100 x softer, the load and the
/// strengths 100 x smaller or less (the same overlaps at a 10 x larger time step), dt at 0.3 of
/// the estimate, damping 0.4, the steel 10 x lighter (mass scaling of the plate, the only steel
/// body that moves; its mass does not enter a quasi-static response), loading in 120 ms and
/// unloading in 60 ms, a row at every step.
fn smoke() -> Value {
    let mut v = paper();
    let over = json!({
        "name": "smoke",
        "grains": {"count": 80, "grading_mm": [31.5, 40.0]},
        "placement": {"diameter": 0.15, "height": 0.4},
        "materials": {
            "ballast": {"k_n": 1e9, "k_s": 1e5},
            "steel": {"density": 780.0, "k_n": 1e10, "k_s": 1e6}
        },
        "dt_safety": 0.3,
        "damping": 0.4,
        "fall": {"min_time": 0.02, "max_time": 0.6},
        "removal": {"height": 0.1},
        "vibration": {"cycles": 1, "interval": 0.003},
        "settle": {"min_time": 0.003, "max_time": 0.2},
        "loading": {"peak_force": 3750.0, "load_time": 0.12, "unload_time": 0.06},
        "crushing": {"f0": [5e6, 6e6, 8e6]},
        "output": {"every": 1, "checkpoint_every": 500}
    });
    merge(&mut v, &over, "smoke").expect("the smoke preset names only paper keys");
    v
}

/// The names of the presets.
pub const PRESETS: [&str; 2] = ["smoke", "paper"];

/// A preset's full configuration.
pub fn preset(name: &str) -> Option<Value> {
    match name {
        "paper" => Some(paper()),
        "smoke" => Some(smoke()),
        _ => None,
    }
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// Merges `over` onto `base`: objects key by key, everything else replaced; a key `base` does not
/// have, or a value of another kind, is an error naming its path.
pub fn merge(base: &mut Value, over: &Value, config: &str) -> Result<(), InputError> {
    fn go(base: &mut Value, over: &Value, path: &str, config: &str) -> Result<(), InputError> {
        let err = |m: String| {
            let field = if path.is_empty() { "(top)" } else { path };
            InputError::new(Place::Config(config.into()), field, m)
        };
        match (base, over) {
            (Value::Object(b), Value::Object(o)) => {
                for (k, v) in o {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    match b.get_mut(k) {
                        Some(slot) => go(slot, v, &p, config)?,
                        None => {
                            return Err(InputError::new(
                                Place::Config(config.into()),
                                p,
                                "unknown key",
                            ));
                        }
                    }
                }
                Ok(())
            }
            (b, o) if kind(b) == kind(o) => {
                *b = o.clone();
                Ok(())
            }
            (b, o) => Err(err(format!("expected {}, got {}", kind(b), kind(o)))),
        }
    }
    go(base, over, "", config)
}

/// Material values.
#[derive(Clone, Debug, PartialEq)]
pub struct MaterialConfig {
    /// kg/m^3.
    pub density: f64,
    /// Volumetric normal stiffness, N/m^3.
    pub k_n: f64,
    /// Shear stiffness, N/m.
    pub k_s: f64,
    /// Friction angle, rad.
    pub friction: f64,
}

/// A phase that ends on a low unbalanced force.
#[derive(Clone, Debug, PartialEq)]
pub struct SettleConfig {
    /// Vertical gravity in units of g.
    pub gravity_factor: f64,
    /// End when the unbalanced-force ratio is below this ...
    pub unbalanced: f64,
    /// ... and at least this long has passed (s); at the latest after `max_time` (s).
    pub min_time: f64,
    /// Latest end, s.
    pub max_time: f64,
}

/// The typed configuration (module documentation; golden/README.md).
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    /// Name.
    pub name: String,
    /// Grains generated (library order; placement may skip some).
    pub grains: u64,
    /// The library seed.
    pub grain_seed: u64,
    /// Sieve-size interval, mm.
    pub grading_mm: [f64; 2],
    /// Minimal nucleus distance of the generator (5 x 5 x 5 units).
    pub l_min: f64,
    /// Seed of the placement offsets.
    pub placement_seed: u64,
    /// Cylinder inner diameter, m.
    pub diameter: f64,
    /// Placement height (and stave height), m.
    pub height: f64,
    /// Number of staves.
    pub staves: u32,
    /// Wall and floor thickness, m.
    pub wall: f64,
    /// Trials per grain.
    pub max_tries: u32,
    /// Ballast.
    pub ballast: MaterialConfig,
    /// Steel (cylinder and plate).
    pub steel: MaterialConfig,
    /// Safety factor on the critical time step estimate.
    pub dt_safety: f64,
    /// Local damping (YADE's form).
    pub damping: f64,
    /// g, m/s^2.
    pub g: f64,
    /// Free fall (its friction replaces the ballast's during the fall).
    pub fall: SettleConfig,
    /// Friction angle during the fall, rad.
    pub fall_friction: f64,
    /// Grains with a vertex above this height (m) are removed after the fall.
    pub removal_height: f64,
    /// Vibration cycles.
    pub cycles: u32,
    /// Duration of each of the four intervals of a cycle, s.
    pub interval: f64,
    /// Horizontal acceleration in units of g.
    pub acceleration_factor: f64,
    /// Vertical gravity during the vibration, in units of g.
    pub vibration_gravity_factor: f64,
    /// Settling after the vibration.
    pub settle: SettleConfig,
    /// Peak load on the plate, N.
    pub peak_force: f64,
    /// Time to the peak, s.
    pub load_time: f64,
    /// Time from the peak back to zero, s.
    pub unload_time: f64,
    /// Plate thickness, m.
    pub plate_thickness: f64,
    /// Crushing criterion name (as in scene files).
    pub criterion: String,
    /// The strength variants f0, Pa.
    pub f0: Vec<f64>,
    /// r0, m.
    pub r0: f64,
    /// alpha.
    pub alpha: f64,
    /// Crushing check interval, s.
    pub crush_interval: f64,
    /// Pieces below this volume are removed, m^3.
    pub min_volume: f64,
    /// Rows of the CSV outputs every this many steps.
    pub output_every: u64,
    /// Checkpoint every this many steps.
    pub checkpoint_every: u64,
}

struct Reader<'a> {
    doc: &'a Value,
    config: String,
}

impl Reader<'_> {
    fn err(&self, field: &str, m: impl Into<String>) -> InputError {
        InputError::new(Place::Config(self.config.clone()), field, m)
    }
    fn get(&self, field: &str) -> Result<&Value, InputError> {
        field
            .split('.')
            .try_fold(self.doc, |v, k| v.get(k))
            .ok_or_else(|| self.err(field, "missing"))
    }
    fn num(&self, field: &str) -> Result<f64, InputError> {
        self.get(field)?
            .as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| self.err(field, "expected a finite number"))
    }
    fn positive(&self, field: &str) -> Result<f64, InputError> {
        let x = self.num(field)?;
        if x > 0.0 {
            Ok(x)
        } else {
            Err(self.err(field, format!("must be positive, got {x}")))
        }
    }
    fn non_negative(&self, field: &str) -> Result<f64, InputError> {
        let x = self.num(field)?;
        if x >= 0.0 {
            Ok(x)
        } else {
            Err(self.err(field, format!("must be >= 0, got {x}")))
        }
    }
    fn count(&self, field: &str, min: u64) -> Result<u64, InputError> {
        self.get(field)?
            .as_u64()
            .filter(|&x| x >= min)
            .ok_or_else(|| self.err(field, format!("expected an integer >= {min}")))
    }
    fn count_u32(&self, field: &str, min: u64) -> Result<u32, InputError> {
        u32::try_from(self.count(field, min)?).map_err(|_| self.err(field, "too large"))
    }
    fn material(&self, name: &str) -> Result<MaterialConfig, InputError> {
        let f = |k: &str| format!("materials.{name}.{k}");
        Ok(MaterialConfig {
            density: self.positive(&f("density"))?,
            k_n: self.positive(&f("k_n"))?,
            k_s: self.non_negative(&f("k_s"))?,
            friction: {
                let x = self.non_negative(&f("friction"))?;
                if x >= std::f64::consts::FRAC_PI_2 {
                    return Err(self.err(
                        &f("friction"),
                        format!("expected an angle in [0, pi/2) radians, got {x}"),
                    ));
                }
                x
            },
        })
    }
    fn settle(&self, p: &str) -> Result<SettleConfig, InputError> {
        let s = SettleConfig {
            gravity_factor: self.non_negative(&format!("{p}.gravity_factor"))?,
            unbalanced: self.positive(&format!("{p}.unbalanced"))?,
            min_time: self.non_negative(&format!("{p}.min_time"))?,
            max_time: self.positive(&format!("{p}.max_time"))?,
        };
        if s.max_time < s.min_time {
            return Err(self.err(&format!("{p}.max_time"), "must be >= min_time"));
        }
        Ok(s)
    }
}

impl Config {
    /// The grain generator's parameters of the library: `l_min`, and the grading in metres.
    pub fn grain_params(&self) -> crate::geometry::grain::GrainParams {
        let m = |x: f64| exact_f64(x) / 1000u32;
        crate::geometry::grain::GrainParams {
            l_min: exact_f64(self.l_min),
            grading: Some([m(self.grading_mm[0]), m(self.grading_mm[1])]),
            ..Default::default()
        }
    }
}

/// The typed configuration of a full (merged) document.
pub fn parse_config(doc: &Value) -> Result<Config, InputError> {
    let name = doc
        .get("name")
        .and_then(Value::as_str)
        .unwrap_or("(unnamed)")
        .to_string();
    let r = Reader {
        doc,
        config: name.clone(),
    };
    if r.get("format")?.as_str() != Some(CONFIG_FORMAT) {
        return Err(r.err("format", format!("expected \"{CONFIG_FORMAT}\"")));
    }
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err(r.err(
            "name",
            "expected a non-empty name of letters, digits, - and _",
        ));
    }
    let grading = r.get("grains.grading_mm")?;
    let grading_mm: [f64; 2] = grading
        .as_array()
        .filter(|a| a.len() == 2)
        .and_then(|a| Some([a[0].as_f64()?, a[1].as_f64()?]))
        .filter(|g| g[0] > 0.0 && g[0] <= g[1] && g[1].is_finite())
        .ok_or_else(|| r.err("grains.grading_mm", "expected [lo, hi] with 0 < lo <= hi"))?;
    let f0: Vec<f64> = r
        .get("crushing.f0")?
        .as_array()
        .filter(|a| !a.is_empty())
        .and_then(|a| a.iter().map(Value::as_f64).collect::<Option<Vec<f64>>>())
        .filter(|a| a.iter().all(|x| x.is_finite() && *x > 0.0))
        .ok_or_else(|| {
            r.err(
                "crushing.f0",
                "expected a non-empty array of positive numbers",
            )
        })?;
    for (i, x) in f0.iter().enumerate() {
        if f0[..i].contains(x) {
            return Err(r.err("crushing.f0", format!("{x} is listed twice")));
        }
    }
    let criterion = r
        .get("crushing.criterion")?
        .as_str()
        .filter(|c| ["paper", "yade_von_mises", "tau_max"].contains(c))
        .ok_or_else(|| {
            r.err(
                "crushing.criterion",
                "expected \"paper\", \"yade_von_mises\" or \"tau_max\"",
            )
        })?
        .to_string();
    let c = Config {
        name,
        grains: r.count("grains.count", 1)?,
        grain_seed: r.count("grains.seed", 0)?,
        grading_mm,
        l_min: r.positive("grains.l_min")?,
        placement_seed: r.count("placement.seed", 0)?,
        diameter: r.positive("placement.diameter")?,
        height: r.positive("placement.height")?,
        staves: r.count_u32("placement.staves", 3)?,
        wall: r.positive("placement.wall")?,
        max_tries: r.count_u32("placement.max_tries", 1)?,
        ballast: r.material("ballast")?,
        steel: r.material("steel")?,
        dt_safety: r.positive("dt_safety")?,
        damping: r.non_negative("damping")?,
        g: r.positive("g")?,
        fall: r.settle("fall")?,
        fall_friction: r.non_negative("fall.friction")?,
        removal_height: r.positive("removal.height")?,
        cycles: r.count_u32("vibration.cycles", 0)?,
        interval: r.positive("vibration.interval")?,
        acceleration_factor: r.non_negative("vibration.acceleration_factor")?,
        vibration_gravity_factor: r.non_negative("vibration.gravity_factor")?,
        settle: r.settle("settle")?,
        peak_force: r.positive("loading.peak_force")?,
        load_time: r.positive("loading.load_time")?,
        unload_time: r.positive("loading.unload_time")?,
        plate_thickness: r.positive("loading.plate_thickness")?,
        criterion,
        f0,
        r0: r.positive("crushing.r0")?,
        alpha: {
            let x = r.num("crushing.alpha")?;
            let max = f64::from(crate::geometry::split::MAX_ABS_ALPHA);
            if x.abs() > max {
                return Err(r.err("crushing.alpha", format!("|alpha| must be at most {max}")));
            }
            x
        },
        crush_interval: r.positive("crushing.interval")?,
        min_volume: r.non_negative("crushing.min_volume")?,
        output_every: r.count("output.every", 1)?,
        checkpoint_every: r.count("output.checkpoint_every", 1)?,
    };
    // Limits that bound the cost of a configuration of a few bytes (each far above the paper's
    // 450 grains, 24 staves, 3 x 4 vibration cycles): beyond them a run would take days or the
    // placement gigabytes.
    for (x, key, max) in [
        (c.grains, "grains.count", 100_000),
        (
            u64::from(c.staves),
            "placement.staves",
            u64::from(super::placement::MAX_STAVES),
        ),
        (u64::from(c.max_tries), "placement.max_tries", 1_000_000),
        (u64::from(c.cycles), "vibration.cycles", 1_000),
    ] {
        if x > max {
            return Err(r.err(key, format!("{x} is above the limit {max}")));
        }
    }
    if !(1e-6..=5.0).contains(&c.l_min) {
        return Err(r.err("grains.l_min", "expected a value in [1e-6, 5]"));
    }
    if let Err(e) = c.grain_params().check() {
        return Err(r.err("grains.grading_mm", e.to_string()));
    }
    if c.dt_safety > 1.0 {
        return Err(r.err("dt_safety", "expected a safety factor in (0, 1]"));
    }
    if c.damping >= 1.0 {
        return Err(r.err("damping", "expected 0 <= damping < 1"));
    }
    if c.removal_height > c.height {
        return Err(r.err("removal.height", "above the placement height"));
    }
    Ok(c)
}

/// The full configuration: `preset`, then the user's file `over` (if any), then `f0` (if any).
pub fn resolve(
    preset_name: &str,
    over: Option<(&str, &Value)>,
    f0: Option<&[f64]>,
) -> Result<(Value, Config), InputError> {
    let mut doc = preset(preset_name).ok_or_else(|| {
        InputError::new(
            Place::Config(preset_name.into()),
            "--preset",
            format!("expected one of {}", PRESETS.join(", ")),
        )
    })?;
    if let Some((file, v)) = over {
        if !v.is_object() {
            return Err(InputError::new(
                Place::Config(file.into()),
                "(top)",
                "expected a JSON object",
            ));
        }
        merge(&mut doc, v, file)?;
    }
    if let Some(f) = f0 {
        doc["crushing"]["f0"] = json!(f);
    }
    let c = parse_config(&doc)?;
    Ok((doc, c))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_parse_and_overrides_are_checked() {
        for p in PRESETS {
            let (_, c) = resolve(p, None, None).unwrap();
            assert_eq!(c.name, p);
            assert_eq!(c.f0.len(), 3);
        }
        let (_, c) = resolve("paper", None, Some(&[5e8])).unwrap();
        assert_eq!(c.f0, vec![5e8]);
        let bad = json!({"fall": {"unbalancd": 0.1}});
        let e = resolve("smoke", Some(("my.json", &bad)), None).unwrap_err();
        assert_eq!(e.field, "fall.unbalancd");
        assert_eq!(e.message, "unknown key");
        let bad = json!({"loading": {"peak_force": "big"}});
        let e = resolve("smoke", Some(("my.json", &bad)), None).unwrap_err();
        assert_eq!(e.field, "loading.peak_force");
        let bad = json!({"loading": {"peak_force": -1.0}});
        let e = resolve("smoke", Some(("my.json", &bad)), None).unwrap_err();
        assert!(
            e.to_string()
                .contains("loading.peak_force: must be positive"),
            "{e}"
        );
        let e = resolve("huge", None, None).unwrap_err();
        assert_eq!(e.field, "--preset");
    }
}
