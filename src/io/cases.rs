//! Reading case files (`polyoracle-cases/1`, see `golden/README.md`).
//!
//! Every problem is reported as an [`InputError`] naming the case and the field; nothing panics.

use crate::error::{InputError, Place};
use crate::exact::num::{NumberError, parse_json_number, parse_rational_string};
use crate::geometry::contact::Candidate;
use crate::geometry::grain::GrainParams;
use crate::geometry::split::{ContactLoad, Criterion, Splitting, Strength};
use rug::Rational;
use serde_json::Value;
use std::collections::HashSet;

/// The format tag of a case file.
pub const CASES_FORMAT: &str = "polyoracle-cases/1";

/// The text of a case file of `cases` (each one JSON object), one case a line.
pub fn case_file_text(cases: &[String]) -> String {
    format!(
        "{{\"format\": \"{CASES_FORMAT}\", \"cases\": [\n{}\n]}}\n",
        cases.join(",\n")
    )
}

/// An operation and its inputs.
#[derive(Clone, Debug)]
pub enum Op {
    /// Convex hull of points.
    Hull {
        /// The points (any number, duplicates allowed).
        points: Vec<[Rational; 3]>,
    },
    /// Intersection of half-spaces `a x + b y + c z + d <= 0`.
    Halfspaces {
        /// The planes `[a, b, c, d]`.
        planes: Vec<[Rational; 4]>,
    },
    /// Mass properties of the hull of vertices.
    Mass {
        /// The vertices (their hull is measured).
        vertices: Vec<[Rational; 3]>,
    },
    /// The hull of vertices cut by a plane.
    Clip {
        /// The vertices (their hull is cut).
        vertices: Vec<[Rational; 3]>,
        /// The cutting plane `[a, b, c, d]`, non-zero normal.
        plane: [Rational; 4],
    },
    /// The Voronoi cell of one nucleus within a box.
    VoronoiCell {
        /// The nuclei.
        nuclei: Vec<[Rational; 3]>,
        /// Which nucleus's cell.
        index: usize,
        /// Lower corner of the box.
        lo: [Rational; 3],
        /// Upper corner of the box (greater on every axis).
        hi: [Rational; 3],
    },
    /// A random Voronoi grain from a seed.
    Grain {
        /// The seed of the portable generator.
        seed: u64,
        /// Generator parameters.
        params: GrainParams,
    },
    /// The contact of two grains (hulls of their vertices).
    Contact {
        /// Vertices of grain A.
        a: Vec<[Rational; 3]>,
        /// Vertices of grain B.
        b: Vec<[Rational; 3]>,
        /// Volumetric normal stiffness k_n, N/m^3, if the normal force is wanted.
        k_n: Option<Rational>,
        /// A separating-plane candidate to try first.
        hint: Option<Candidate>,
    },
    /// The crushing criterion of a loaded grain and, if it fails, its pieces.
    Split {
        /// The vertices (the grain is their hull).
        vertices: Vec<[Rational; 3]>,
        /// The contact forces on the grain.
        contacts: Vec<ContactLoad>,
        /// The criterion, its strengths and the gap.
        splitting: Splitting,
    },
}

impl Op {
    /// The op's name in the file format.
    pub fn name(&self) -> &'static str {
        match self {
            Op::Hull { .. } => "hull",
            Op::Halfspaces { .. } => "halfspaces",
            Op::Mass { .. } => "mass",
            Op::Clip { .. } => "clip",
            Op::Contact { .. } => "contact",
            Op::VoronoiCell { .. } => "voronoi_cell",
            Op::Grain { .. } => "grain",
            Op::Split { .. } => "split",
        }
    }
}

/// One case of a case file.
#[derive(Clone, Debug)]
pub struct Case {
    /// The case's id (unique in its file).
    pub id: String,
    /// What to compute.
    pub op: Op,
}

struct Ctx<'a> {
    case: &'a str,
}

impl Ctx<'_> {
    fn err(&self, field: &str, message: impl Into<String>) -> InputError {
        InputError::new(Place::Case(self.case.to_string()), field, message)
    }

    fn number(&self, v: &Value, field: &str) -> Result<Rational, InputError> {
        let r = match v {
            Value::Number(n) => parse_json_number(&n.to_string()),
            Value::String(s) => parse_rational_string(s),
            _ => Err(NumberError::WrongType),
        };
        r.map_err(|e| self.err(field, e.to_string()))
    }

    fn tuple<const N: usize>(&self, v: &Value, field: &str) -> Result<[Rational; N], InputError> {
        let a = v
            .as_array()
            .ok_or_else(|| self.err(field, format!("expected an array of {N} numbers")))?;
        if a.len() != N {
            return Err(self.err(field, format!("expected {N} numbers, found {}", a.len())));
        }
        let mut out: [Rational; N] = std::array::from_fn(|_| Rational::new());
        for (i, x) in a.iter().enumerate() {
            out[i] = self.number(x, &format!("{field}[{i}]"))?;
        }
        Ok(out)
    }

    fn list<const N: usize>(
        &self,
        obj: &Value,
        key: &str,
    ) -> Result<Vec<[Rational; N]>, InputError> {
        self.list_at(obj, key, key)
    }

    /// `obj[key]` as a list of N-tuples; `path` names the field in messages.
    fn list_at<const N: usize>(
        &self,
        obj: &Value,
        key: &str,
        path: &str,
    ) -> Result<Vec<[Rational; N]>, InputError> {
        let v = obj.get(key).ok_or_else(|| self.err(path, "missing"))?;
        let a = v
            .as_array()
            .ok_or_else(|| self.err(path, "expected an array"))?;
        a.iter()
            .enumerate()
            .map(|(i, x)| self.tuple::<N>(x, &format!("{path}[{i}]")))
            .collect()
    }

    /// A grain: `obj[key]` = `{"vertices": [...]}`.
    fn grain(&self, obj: &Value, key: &str) -> Result<Vec<[Rational; 3]>, InputError> {
        let g = obj.get(key).ok_or_else(|| self.err(key, "missing"))?;
        if !g.is_object() {
            return Err(self.err(key, "expected an object {\"vertices\": [...]}"));
        }
        self.list_at(g, "vertices", &format!("{key}.vertices"))
    }

    fn index(&self, v: Option<&Value>, path: &str) -> Result<usize, InputError> {
        let v = v.ok_or_else(|| self.err(path, "missing"))?;
        v.as_u64()
            .and_then(|x| usize::try_from(x).ok())
            .ok_or_else(|| self.err(path, "expected a non-negative integer"))
    }

    /// A non-negative integer that fits u64: a JSON integer or a string of digits.
    fn u64_at(&self, v: Option<&Value>, path: &str) -> Result<u64, InputError> {
        let v = v.ok_or_else(|| self.err(path, "missing"))?;
        let text = match v {
            Value::Number(n) => n.to_string(),
            Value::String(s) => s.clone(),
            _ => return Err(self.err(path, "expected a non-negative integer")),
        };
        text.parse::<u64>()
            .map_err(|_| self.err(path, format!("{text} is not an integer in [0, 2^64)")))
    }

    fn grain_params(&self, obj: &Value) -> Result<GrainParams, InputError> {
        let mut p = GrainParams::default();
        let Some(params) = obj.get("params") else {
            return Ok(p);
        };
        if !params.is_object() {
            return Err(self.err("params", "expected an object"));
        }
        if let Some(v) = params.get("l_min") {
            p.l_min = self.number(v, "params.l_min")?;
        }
        if let Some(v) = params.get("scale") {
            p.scale = self.tuple::<3>(v, "params.scale")?;
        }
        let small =
            |x: u64, path: &str| u32::try_from(x).map_err(|_| self.err(path, "must be below 2^32"));
        if params.get("max_rejections").is_some() {
            let x = self.u64_at(params.get("max_rejections"), "params.max_rejections")?;
            p.max_rejections = small(x, "params.max_rejections")?;
        }
        if params.get("max_nuclei").is_some() {
            let x = self.u64_at(params.get("max_nuclei"), "params.max_nuclei")?;
            p.max_nuclei = small(x, "params.max_nuclei")?;
        }
        if let Some(v) = params.get("grading") {
            let g = self.tuple::<2>(v, "params.grading")?;
            if !(g[0] > 0 && g[0] <= g[1]) {
                return Err(self.err("params.grading", "must be [lo, hi] with 0 < lo <= hi"));
            }
            p.grading = Some(g);
        }
        const KNOWN: [&str; 5] = ["l_min", "scale", "max_rejections", "max_nuclei", "grading"];
        if let Some(k) = params
            .as_object()
            .and_then(|o| o.keys().find(|k| !KNOWN.contains(&k.as_str())))
        {
            return Err(self.err(
                &format!("params.{k}"),
                "unknown key (known: l_min, scale, max_rejections, max_nuclei, grading)",
            ));
        }
        if p.l_min <= 0 {
            return Err(self.err("params.l_min", "must be positive"));
        }
        if let Some(k) = (0..3).find(|&k| p.scale[k] <= 0) {
            return Err(self.err(&format!("params.scale[{k}]"), "must be positive"));
        }
        if let Some((k, why)) = p.out_of_range() {
            return Err(self.err(&format!("params.{k}"), why));
        }
        Ok(p)
    }

    fn hint(&self, obj: &Value) -> Result<Option<Candidate>, InputError> {
        let Some(h) = obj.get("hint") else {
            return Ok(None);
        };
        Candidate::from_json(h, |field, m| self.err(&format!("hint.{field}"), m)).map(Some)
    }

    /// `contacts`: an array of `{"point": [x, y, z], "force": [fx, fy, fz]}` (no other keys).
    fn contacts(&self, obj: &Value) -> Result<Vec<ContactLoad>, InputError> {
        let v = obj
            .get("contacts")
            .ok_or_else(|| self.err("contacts", "missing"))?;
        let a = v
            .as_array()
            .ok_or_else(|| self.err("contacts", "expected an array"))?;
        a.iter()
            .enumerate()
            .map(|(i, c)| {
                let at = format!("contacts[{i}]");
                let o = c.as_object().ok_or_else(|| {
                    self.err(
                        &at,
                        "expected an object {\"point\": [...], \"force\": [...]}",
                    )
                })?;
                if let Some(k) = o.keys().find(|k| *k != "point" && *k != "force") {
                    return Err(self.err(&format!("{at}.{k}"), "unknown key (known: point, force)"));
                }
                let get = |key: &str| -> Result<[Rational; 3], InputError> {
                    let path = format!("{at}.{key}");
                    let v = o.get(key).ok_or_else(|| self.err(&path, "missing"))?;
                    self.tuple::<3>(v, &path)
                };
                Ok(ContactLoad {
                    point: get("point")?,
                    force: get("force")?,
                })
            })
            .collect()
    }

    fn criterion(&self, obj: &Value) -> Result<Criterion, InputError> {
        match obj.get("criterion") {
            None => Ok(Criterion::Paper),
            Some(Value::String(s)) => match s.as_str() {
                "paper" => Ok(Criterion::Paper),
                "yade_von_mises" => Ok(Criterion::YadeVonMises),
                "tau_max" => Ok(Criterion::TauMax),
                other => Err(self.err(
                    "criterion",
                    format!(
                        "unknown criterion \"{other}\" (known: paper, yade_von_mises, tau_max)"
                    ),
                )),
            },
            Some(_) => Err(self.err("criterion", "expected a string")),
        }
    }

    /// A strength object `key` (`strength`, `shear_strength`): keys f0, r0, alpha, each
    /// optional with the defaults of [`Strength::default`] unless `f0_required`.
    fn strength_object(
        &self,
        v: &Value,
        key: &str,
        f0_required: bool,
    ) -> Result<Strength, InputError> {
        let mut s = Strength::default();
        let o = v
            .as_object()
            .ok_or_else(|| self.err(key, "expected an object"))?;
        if let Some(k) = o
            .keys()
            .find(|k| !["f0", "r0", "alpha"].contains(&k.as_str()))
        {
            return Err(self.err(&format!("{key}.{k}"), "unknown key (known: f0, r0, alpha)"));
        }
        match o.get("f0") {
            Some(x) => s.f0 = self.number(x, &format!("{key}.f0"))?,
            None if f0_required => return Err(self.err(&format!("{key}.f0"), "missing")),
            None => {}
        }
        if let Some(x) = o.get("r0") {
            s.r0 = self.number(x, &format!("{key}.r0"))?;
        }
        if let Some(x) = o.get("alpha") {
            s.alpha = self.number(x, &format!("{key}.alpha"))?;
        }
        if let Some((k, why)) = s.out_of_range() {
            return Err(self.err(&format!("{key}.{k}"), &why));
        }
        Ok(s)
    }

    /// `criterion`, `strength`, `shear_strength` (tau_max only) and `gap` of a split case.
    fn splitting(&self, obj: &Value) -> Result<Splitting, InputError> {
        let criterion = self.criterion(obj)?;
        let strength = match obj.get("strength") {
            None => Strength::default(),
            Some(v) => self.strength_object(v, "strength", false)?,
        };
        let shear_strength = match obj.get("shear_strength") {
            None => None,
            Some(_) if criterion != Criterion::TauMax => {
                return Err(self.err(
                    "shear_strength",
                    "only for criterion tau_max (YADE's strengthTau)",
                ));
            }
            Some(v) => Some(self.strength_object(v, "shear_strength", true)?),
        };
        let gap = match obj.get("gap") {
            None => criterion.default_gap(),
            Some(v) => {
                let g = self.number(v, "gap")?;
                if g < 0 {
                    return Err(self.err("gap", "must be zero or positive"));
                }
                g
            }
        };
        Ok(Splitting {
            criterion,
            strength,
            shear_strength,
            gap,
        })
    }

    fn single<const N: usize>(&self, obj: &Value, key: &str) -> Result<[Rational; N], InputError> {
        let v = obj.get(key).ok_or_else(|| self.err(key, "missing"))?;
        self.tuple::<N>(v, key)
    }
}

/// Parses a whole case file. The first problem found is returned.
pub fn parse_cases(text: &str) -> Result<Vec<Case>, InputError> {
    let file_err = |field: &str, message: String| InputError::new(Place::File, field, message);
    let root: Value = crate::fs::parse_json(text)
        .map_err(|e| file_err("(file)", format!("malformed JSON: {e}")))?;
    match root.get("format").and_then(Value::as_str) {
        Some(CASES_FORMAT) => {}
        Some(other) => {
            return Err(file_err(
                "format",
                format!("expected \"{CASES_FORMAT}\", found \"{other}\""),
            ));
        }
        None => {
            return Err(file_err(
                "format",
                format!("missing; expected \"{CASES_FORMAT}\""),
            ));
        }
    }
    let cases = root
        .get("cases")
        .and_then(Value::as_array)
        .ok_or_else(|| file_err("cases", "missing or not an array".into()))?;
    let mut seen = HashSet::new();
    let mut out = Vec::with_capacity(cases.len());
    for (i, c) in cases.iter().enumerate() {
        let pos = format!("#{i}");
        if !c.is_object() {
            return Err(InputError::new(
                Place::Case(pos),
                "(case)",
                "expected an object",
            ));
        }
        let id = match c.get("id") {
            Some(Value::String(s)) if !s.is_empty() => s.clone(),
            Some(_) => {
                return Err(InputError::new(
                    Place::Case(pos),
                    "id",
                    "expected a non-empty string",
                ));
            }
            None => {
                return Err(InputError::new(Place::Case(pos), "id", "missing"));
            }
        };
        let ctx = Ctx { case: &id };
        if !seen.insert(id.clone()) {
            return Err(ctx.err("id", "duplicate id"));
        }
        let op = match c.get("op") {
            None => return Err(ctx.err("op", "missing")),
            Some(Value::String(s)) => s.as_str(),
            Some(_) => return Err(ctx.err("op", "expected a string")),
        };
        let op = match op {
            "hull" => Op::Hull {
                points: ctx.list::<3>(c, "points")?,
            },
            "halfspaces" => Op::Halfspaces {
                planes: ctx.list::<4>(c, "planes")?,
            },
            "mass" => Op::Mass {
                vertices: ctx.list::<3>(c, "vertices")?,
            },
            "clip" => {
                let vertices = ctx.list::<3>(c, "vertices")?;
                let plane = ctx.single::<4>(c, "plane")?;
                if plane[..3].iter().all(|x| *x == 0) {
                    return Err(ctx.err("plane", "the normal (a, b, c) is zero"));
                }
                Op::Clip { vertices, plane }
            }
            "contact" => {
                let k_n = match c.get("k_n") {
                    None => None,
                    Some(v) => Some(ctx.number(v, "k_n")?),
                };
                Op::Contact {
                    a: ctx.grain(c, "a")?,
                    b: ctx.grain(c, "b")?,
                    k_n,
                    hint: ctx.hint(c)?,
                }
            }
            "split" => Op::Split {
                vertices: ctx.list::<3>(c, "vertices")?,
                contacts: ctx.contacts(c)?,
                splitting: ctx.splitting(c)?,
            },
            "grain" => Op::Grain {
                seed: ctx.u64_at(c.get("seed"), "seed")?,
                params: ctx.grain_params(c)?,
            },
            "voronoi_cell" => {
                let nuclei = ctx.list::<3>(c, "nuclei")?;
                let index = ctx.index(c.get("index"), "index")?;
                if index >= nuclei.len() {
                    return Err(ctx.err(
                        "index",
                        format!("{index} is out of range ({} nuclei)", nuclei.len()),
                    ));
                }
                let corners = ctx.list::<3>(c, "box")?;
                let [lo, hi]: [[Rational; 3]; 2] = corners.try_into().map_err(|v: Vec<_>| {
                    ctx.err(
                        "box",
                        format!(
                            "expected [[xmin, ymin, zmin], [xmax, ymax, zmax]], found {} corners",
                            v.len()
                        ),
                    )
                })?;
                if let Some(k) = (0..3).find(|&k| lo[k] >= hi[k]) {
                    return Err(ctx.err(
                        &format!("box[1][{k}]"),
                        "the box's max must exceed its min on every axis",
                    ));
                }
                Op::VoronoiCell {
                    nuclei,
                    index,
                    lo,
                    hi,
                }
            }
            other => {
                return Err(ctx.err(
                    "op",
                    format!(
                        "unknown op \"{other}\" (known: hull, halfspaces, mass, clip, contact, voronoi_cell, grain, split)"
                    ),
                ));
            }
        };
        out.push(Case { id, op });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        parse_cases(text).unwrap_err().to_string()
    }

    #[test]
    fn errors_name_case_and_field() {
        let head = r#"{"format":"polyoracle-cases/1","cases":["#;
        assert_eq!(
            err(&format!(
                r#"{head}{{"id":"a","op":"hull","points":[[1,2]]}}]}}"#
            )),
            "case a: field points[0]: expected 3 numbers, found 2"
        );
        assert_eq!(
            err(&format!(
                r#"{head}{{"id":"a","op":"hull","points":[[1,2,1e400]]}}]}}"#
            )),
            "case a: field points[0][2]: number 1e+400 is not a finite f64"
        );
        assert_eq!(
            err(&format!(
                r#"{head}{{"id":"b","op":"clip","vertices":[]}}]}}"#
            )),
            "case b: field plane: missing"
        );
        assert_eq!(
            err(&format!(
                r#"{head}{{"id":"b","op":"halfspaces","planes":[[1,0,0,"1/0"]]}}]}}"#
            )),
            "case b: field planes[0][3]: rational \"1/0\" has a zero denominator"
        );
        assert_eq!(
            err(&format!(r#"{head}{{"op":"hull"}}]}}"#)),
            "case #0: field id: missing"
        );
        assert_eq!(
            err(&format!(
                r#"{head}{{"id":"x","op":"hull","points":[]}},{{"id":"x","op":"hull","points":[]}}]}}"#
            )),
            "case x: field id: duplicate id"
        );
        assert!(err("{").starts_with("field (file): malformed JSON"));
        assert!(err(r#"{"format":"x","cases":[]}"#).starts_with("field format"));
        assert!(err(&format!(r#"{head}{{"id":"q","op":"voronoi"}}]}}"#)).contains("unknown op"));
        let cube = r#""vertices":[[0,0,0],[1,0,0],[0,1,0],[0,0,1]]"#;
        assert_eq!(
            err(&format!(
                r#"{head}{{"id":"s","op":"split",{cube},"contacts":[{{"point":[0,0,0]}}]}}]}}"#
            )),
            "case s: field contacts[0].force: missing"
        );
        assert_eq!(
            err(&format!(r#"{head}{{"id":"s","op":"split",{cube}}}]}}"#)),
            "case s: field contacts: missing"
        );
        assert_eq!(
            err(&format!(
                r#"{head}{{"id":"s","op":"split",{cube},"contacts":[],"shear_strength":{{"f0":1}}}}]}}"#
            )),
            "case s: field shear_strength: only for criterion tau_max (YADE's strengthTau)"
        );
        assert_eq!(
            err(&format!(
                r#"{head}{{"id":"s","op":"split",{cube},"contacts":[],"criterion":"tau_max","shear_strength":{{"r0":1}}}}]}}"#
            )),
            "case s: field shear_strength.f0: missing"
        );
        assert_eq!(
            err(&format!(
                r#"{head}{{"id":"s","op":"split",{cube},"contacts":[],"gap":-1e-8}}]}}"#
            )),
            "case s: field gap: must be zero or positive"
        );
        assert!(
            err(&format!(
                r#"{head}{{"id":"s","op":"split",{cube},"contacts":[],"criterion":"mohr"}}]}}"#
            ))
            .starts_with("case s: field criterion: unknown criterion")
        );
        assert_eq!(
            err(&format!(
                r#"{head}{{"id":"s","op":"split",{cube},"contacts":[],"strength":{{"r0":0}}}}]}}"#
            )),
            "case s: field strength.r0: must be positive, within the f64 range"
        );
        assert_eq!(
            err(&format!(
                r#"{head}{{"id":"s","op":"split",{cube},"contacts":[{{"point":[0,0,0],"force":[1,2]}}]}}]}}"#
            )),
            "case s: field contacts[0].force: expected 3 numbers, found 2"
        );
        assert!(
            err(&format!(
                r#"{head}{{"id":"q","op":"hull","points":[[true,0,0]]}}]}}"#
            ))
            .contains("points[0][0]")
        );
    }

    #[test]
    fn numbers_are_exact() {
        let c = parse_cases(r#"{"format":"polyoracle-cases/1","cases":[{"id":"a","op":"hull","points":[[0.1,"-2/4",3]]}]}"#)
            .unwrap();
        let Op::Hull { points } = &c[0].op else {
            panic!()
        };
        assert_eq!(points[0][0], Rational::from_f64(0.1).unwrap());
        assert_eq!(points[0][1], Rational::from((-1, 2)));
        assert_eq!(points[0][2], Rational::from(3));
    }
}
