//! The golden `split` results agree with the independent Python oracle.
//!
//! Reads `golden/cases/split.json`, `golden/exact/split.json` (ours, `polyoracle golden`) and
//! `golden/oracle/split.json` (`scripts/oracle/split.py`: Fractions and `mpmath` intervals from
//! the definitions in golden/README.md, no polyoracle code; `scripts/oracle/run` writes it). For
//! every case, fields named in the messages as `case: field`:
//! - `status`, `principal.repeated`, `split`, `mode` equal;
//! - `grain.volume`, `grain.centroid`, `stress`, `gap`: exact rationals equal and f64 bits equal;
//! - `principal.values`: ours bit-equal to the oracle's correctly rounded f64, and both ends of
//!   the oracle's exact bracket of the eigenvalue round to ours (correct rounding here, not the
//!   library's) so ours is the rounding of the exact eigenvalue; exact rational values equal;
//! - `sigma_e`, `f_t` and for `tau_max` `sigma_n`, `f_n`: f64 bits equal, `exact` equal (both
//!   null when irrational), ours flagged `correctly_rounded` exactly when the oracle certified;
//! - `principal.directions`: bit-equal where the oracle certified the correctly rounded value;
//!   the others (none in the golden data) are counted and within [`ANGLE_TOL`] of the oracle's;
//! - `planes`, `cut_planes`: equal integers.
//!
//! Every field is compared in at least the number of cases in [`MIN_COMPARED`], so nothing
//! passes vacuously. [`KNOWN_DEVIATIONS`] lists the disagreements analysed and left to the code
//! (each is allowed only in its documented form, and must still occur: a fix fails this test
//! until the entry is removed). The perturbation tests plant one error each in our results and
//! check that the comparison reports it. A missing oracle file fails the test.

use rug::{Integer, Rational};
use serde_json::Value;
use std::collections::BTreeMap;
mod common;
use common::{golden, read_json};

/// Largest angle (radians) allowed between our direction and the oracle's where the oracle could
/// not certify its correct rounding. Both are f64 roundings of unit vectors: ours of MPFR Jacobi
/// at 256 bits (error about 2^-256 ||sigma|| / gap, far below an ulp for every golden gap), the
/// oracle's of the midpoint of a 16384-bit enclosure narrower than an ulp; each is within
/// sqrt(3) 2^-53 = 1.9e-16 of the exact unit vector, so they are within 3.9e-16 of each other.
const ANGLE_TOL: f64 = 1e-15;

/// 2^-200: what MPFR Jacobi at 256 bits leaves where an exact direction component is zero (its
/// absolute error is about 2^-256 ||sigma|| / gap, 1e-77 in the golden data).
const MPFR_RESIDUE: f64 = 6.223015277861142e-61;

/// Disagreements that were analysed and admitted, with the field where they occur. None: the
/// two found (an exact zero in `split-triaxial-3-rotated`'s e_I and in `split-triaxial-2-rotated`'s
/// n_1 = e_I + e_III, left by MPFR Jacobi as residues of about 1e-77) were fixed by exact null
/// vectors for rational eigenvalues and exact zero components for irrational ones
/// (`src/geometry/split/`). The mechanism stays for a documented exception: an entry is allowed
/// only in that form (the oracle's value exactly 0 and ours below [`MPFR_RESIDUE`]; for a plane,
/// ours equal to the oracle's but for such a normal component), and must still occur.
const KNOWN_DEVIATIONS: &[(&str, &str)] = &[];

/// Minimum number of compared values per field: the counts of the golden data (248 cases, 245
/// ok, 80 `tau_max`, 116 with three distinct eigenvalues, 87 of them irrational).
const MIN_COMPARED: &[(&str, usize)] = &[
    ("status", 248),
    ("grain.volume", 245),
    ("grain.centroid", 245 * 3),
    ("stress", 245 * 9),
    ("principal.values", 245 * 3),
    ("principal.values.irrational", 87 * 3),
    ("principal.repeated", 245),
    ("principal.directions", 245 * 9 - 1),
    ("principal.directions.distinct", 116 * 9 - 1),
    ("sigma_e", 245),
    ("sigma_e.exact", 150),
    ("sigma_e.irrational", 95),
    ("f_t", 208),
    ("sigma_n", 80),
    ("f_n", 80),
    ("mode", 80),
    ("split", 245),
    ("split.true", 133),
    ("gap", 245),
    ("planes", 385),
    ("cut_planes", 770),
];

/// The outcome of comparing our results with the oracle's.
#[derive(Default)]
struct Report {
    mismatches: Vec<String>,
    compared: BTreeMap<&'static str, usize>,
    /// (case, field) of each disagreement admitted by [`KNOWN_DEVIATIONS`].
    deviations: Vec<(String, String)>,
    /// Direction components the oracle could not certify (compared by angle).
    uncertified: usize,
}

impl Report {
    fn count(&mut self, field: &'static str) {
        *self.compared.entry(field).or_insert(0) += 1;
    }
    fn fail(&mut self, id: &str, field: &str, msg: String) {
        self.mismatches.push(format!("{id}: {field}: {msg}"));
    }
}

fn known(id: &str, field: &str) -> bool {
    KNOWN_DEVIATIONS
        .iter()
        .any(|(i, f)| *i == id && *f == field)
}

fn rat(v: &Value) -> Option<Rational> {
    v.as_str()?.parse::<Rational>().ok()
}

fn int(v: &Value) -> Option<Integer> {
    v.as_str()?.parse::<Integer>().ok()
}

fn float(v: &Value) -> Option<f64> {
    v.as_f64()
}

fn is_even(x: f64) -> bool {
    x.to_bits() & 1 == 0
}

/// The f64 nearest to q (ties to even), by exact comparisons with the midpoints (normal range).
fn round_rational(q: &Rational) -> f64 {
    let mut g = q.to_f64();
    loop {
        let (lo, hi) = (g.next_down(), g.next_up());
        let here = Rational::from_f64(g).unwrap();
        let mlo = (Rational::from_f64(lo).unwrap() + &here) / 2u32;
        let mhi = (Rational::from_f64(hi).unwrap() + &here) / 2u32;
        if *q < mlo {
            g = lo;
        } else if *q == mlo {
            return if is_even(g) { g } else { lo };
        } else if *q > mhi {
            g = hi;
        } else if *q == mhi {
            return if is_even(g) { g } else { hi };
        } else {
            return if g == 0.0 { 0.0 } else { g };
        }
    }
}

fn show(v: &Value) -> String {
    let s = v.to_string();
    if s.len() > 200 {
        format!("{}...", &s[..200])
    } else {
        s
    }
}

/// An `{"exact": "p/q", "f64": x}` value: exact equal, f64 bits equal, the oracle's f64 the
/// rounding of its exact value.
fn exact_f64(r: &mut Report, id: &str, field: &'static str, ours: &Value, oracle: &Value) {
    let (oe, qe) = (rat(&ours["exact"]), rat(&oracle["exact"]));
    let (of, qf) = (float(&ours["f64"]), float(&oracle["f64"]));
    match (oe, qe, of, qf) {
        (Some(a), Some(b), Some(x), Some(y)) => {
            if a != b {
                r.fail(id, field, format!("exact: ours {a}, oracle {b}"));
            } else if x.to_bits() != y.to_bits() {
                r.fail(id, field, format!("f64: ours {x:e}, oracle {y:e}"));
            } else if round_rational(&b).to_bits() != y.to_bits() {
                r.fail(
                    id,
                    field,
                    format!("oracle's f64 {y:e} is not the rounding of {b}"),
                );
            }
            r.count(field);
        }
        _ => r.fail(
            id,
            field,
            format!("ours {}, oracle {}", show(ours), show(oracle)),
        ),
    }
}

/// Vectors (or matrices, flattened) of `{"exact": [...], "f64": [...]}`.
fn exact_f64_array(r: &mut Report, id: &str, field: &'static str, ours: &Value, oracle: &Value) {
    fn flat(v: &Value, out: &mut Vec<Value>) {
        match v {
            Value::Array(a) => a.iter().for_each(|x| flat(x, out)),
            x => out.push(x.clone()),
        }
    }
    let (mut oe, mut qe, mut of, mut qf) = (vec![], vec![], vec![], vec![]);
    flat(&ours["exact"], &mut oe);
    flat(&oracle["exact"], &mut qe);
    flat(&ours["f64"], &mut of);
    flat(&oracle["f64"], &mut qf);
    if oe.len() != qe.len() || of.len() != qf.len() || oe.len() != of.len() || oe.is_empty() {
        r.fail(
            id,
            field,
            format!("shape: ours {}, oracle {}", show(ours), show(oracle)),
        );
        return;
    }
    for k in 0..oe.len() {
        let o = serde_json::json!({"exact": oe[k], "f64": of[k]});
        let q = serde_json::json!({"exact": qe[k], "f64": qf[k]});
        let before = r.mismatches.len();
        exact_f64(r, id, field, &o, &q);
        for m in &mut r.mismatches[before..] {
            *m = m.replacen(field, &format!("{field}[{k}]"), 1);
        }
    }
}

/// sigma_e / f_t / sigma_n / f_n: both null, or f64 bits equal, exact equal or both null, our
/// `correctly_rounded` flag the oracle's `certified`.
fn scalar(r: &mut Report, id: &str, field: &'static str, ours: &Value, oracle: &Value) {
    if ours.is_null() || oracle.is_null() {
        if ours.is_null() != oracle.is_null() {
            r.fail(
                id,
                field,
                format!("ours {}, oracle {}", show(ours), show(oracle)),
            );
        }
        return;
    }
    let (Some(x), Some(y)) = (float(&ours["f64"]), float(&oracle["f64"])) else {
        r.fail(
            id,
            field,
            format!("ours {}, oracle {}", show(ours), show(oracle)),
        );
        return;
    };
    if x.to_bits() != y.to_bits() {
        r.fail(id, field, format!("f64: ours {x:e}, oracle {y:e}"));
    }
    if ours["correctly_rounded"] != oracle["certified"] {
        r.fail(
            id,
            field,
            format!(
                "correctly_rounded: ours {}, oracle certified {}",
                ours["correctly_rounded"], oracle["certified"]
            ),
        );
    }
    match (ours["exact"].is_null(), oracle["exact"].is_null()) {
        (true, true) => {
            if field == "sigma_e" {
                r.count("sigma_e.irrational");
            }
        }
        (false, false) => match (rat(&ours["exact"]), rat(&oracle["exact"])) {
            (Some(a), Some(b)) if a == b => {
                if round_rational(&b).to_bits() != y.to_bits() {
                    r.fail(
                        id,
                        field,
                        format!("oracle's f64 {y:e} is not the rounding of {b}"),
                    );
                }
                if field == "sigma_e" {
                    r.count("sigma_e.exact");
                }
            }
            _ => r.fail(
                id,
                field,
                format!("exact: ours {}, oracle {}", ours["exact"], oracle["exact"]),
            ),
        },
        _ => r.fail(
            id,
            field,
            format!("exact: ours {}, oracle {}", ours["exact"], oracle["exact"]),
        ),
    }
    r.count(field);
}

fn plane_ints(v: &Value) -> Option<Vec<Integer>> {
    let a = v.as_array()?;
    let out: Vec<Integer> = a.iter().filter_map(int).collect();
    (out.len() == 4 && a.len() == 4).then_some(out)
}

/// Whether our plane o is the oracle's q but for normal components that are exactly 0 in q and
/// below 2^-200 (relative to the largest) in o: the other normal components in the same ratios,
/// the offset within 2^-190 relative.
fn residue_plane(o: &[Integer], q: &[Integer]) -> bool {
    let m = (0..3).max_by_key(|&i| q[i].clone().abs()).unwrap();
    if q[m] == 0 || o[m] == 0 {
        return false;
    }
    let tiny = Rational::from_f64(MPFR_RESIDUE).unwrap();
    for i in 0..3 {
        if q[i] == 0 {
            if Rational::from((o[i].clone().abs(), o[m].clone().abs())) >= tiny {
                return false;
            }
        } else if Integer::from(&o[i] * &q[m]) != Integer::from(&q[i] * &o[m]) {
            return false;
        }
    }
    let ro = Rational::from((o[3].clone(), o[m].clone()));
    let rq = Rational::from((q[3].clone(), q[m].clone()));
    let tol =
        Rational::from_f64(2f64.powi(-190)).unwrap() * rq.clone().abs().max(Rational::from(1));
    (ro - rq).abs() <= tol
}

fn compare_plane(r: &mut Report, id: &str, field: &str, ours: &Value, oracle: &Value) -> bool {
    let (Some(o), Some(q)) = (plane_ints(ours), plane_ints(oracle)) else {
        r.fail(
            id,
            field,
            format!("ours {}, oracle {}", show(ours), show(oracle)),
        );
        return false;
    };
    if o == q {
        return true;
    }
    if known(id, field) && residue_plane(&o, &q) {
        r.deviations.push((id.to_string(), field.to_string()));
        return true;
    }
    r.fail(
        id,
        field,
        format!("ours {}, oracle {}", show(ours), show(oracle)),
    );
    false
}

fn angle(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    let dot: f64 = (0..3).map(|i| a[i] * b[i]).sum();
    let c = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    (c.iter().map(|x| x * x).sum::<f64>().sqrt()).atan2(dot)
}

fn vec3(v: &Value) -> Option<[f64; 3]> {
    let a = v.as_array()?;
    if a.len() != 3 {
        return None;
    }
    Some([float(&a[0])?, float(&a[1])?, float(&a[2])?])
}

fn principal(r: &mut Report, id: &str, ours: &Value, oracle: &Value) {
    if ours["repeated"] != oracle["repeated"] {
        r.fail(
            id,
            "principal.repeated",
            format!("ours {}, oracle {}", ours["repeated"], oracle["repeated"]),
        );
    }
    r.count("principal.repeated");
    for k in 0..3 {
        let field = "principal.values";
        let x = float(&ours["values"][k]);
        let y = float(&oracle["values"][k]);
        let lo = rat(&oracle["brackets"][k][0]);
        let hi = rat(&oracle["brackets"][k][1]);
        let (Some(x), Some(y), Some(lo), Some(hi)) = (x, y, lo, hi) else {
            r.fail(id, field, format!("[{k}]: unreadable"));
            continue;
        };
        if x.to_bits() != y.to_bits() {
            r.fail(id, field, format!("[{k}]: ours {x:e}, oracle {y:e}"));
        }
        if lo > hi || round_rational(&lo).to_bits() != x.to_bits() || round_rational(&hi) != x {
            r.fail(
                id,
                field,
                format!("[{k}]: ours {x:e} is not the rounding of the bracket [{lo}, {hi}]"),
            );
        }
        match rat(&oracle["exact"][k]) {
            Some(e) if e != lo || e != hi => r.fail(
                id,
                field,
                format!("[{k}]: oracle's exact {e} not its bracket"),
            ),
            None if lo == hi => r.fail(id, field, format!("[{k}]: point bracket, no exact")),
            None => r.count("principal.values.irrational"),
            _ => {}
        }
        r.count(field);
    }
    let distinct = oracle["repeated"] == "none";
    for k in 0..3 {
        let (Some(a), Some(b)) = (vec3(&ours["directions"][k]), vec3(&oracle["directions"][k]))
        else {
            r.fail(id, "principal.directions", format!("[{k}]: unreadable"));
            continue;
        };
        if oracle["directions_certified"][k] != Value::Bool(true) {
            r.uncertified += 3;
            if angle(&a, &b) > ANGLE_TOL {
                r.fail(
                    id,
                    "principal.directions",
                    format!("[{k}]: ours {a:?}, oracle (uncertified) {b:?}"),
                );
            }
            continue;
        }
        for c in 0..3 {
            let field = format!("principal.directions[{k}][{c}]");
            if a[c].to_bits() == b[c].to_bits() {
                r.count("principal.directions");
                if distinct {
                    r.count("principal.directions.distinct");
                }
            } else if known(id, &field) && b[c] == 0.0 && a[c].abs() < MPFR_RESIDUE {
                r.deviations.push((id.to_string(), field));
            } else {
                r.fail(id, &field, format!("ours {:e}, oracle {:e}", a[c], b[c]));
            }
        }
    }
}

/// Every disagreement between our results and the oracle's, as messages naming case and field.
fn compare(cases: &Value, ours: &Value, oracle: &Value) -> Report {
    let mut r = Report::default();
    if oracle["format"] != "polyoracle-oracle/1" || oracle["op"] != "split" {
        r.fail(
            "-",
            "format",
            format!("oracle file: {} {}", oracle["format"], oracle["op"]),
        );
    }
    let empty = vec![];
    let cs = cases["cases"].as_array().unwrap_or(&empty);
    let os = ours["results"].as_array().unwrap_or(&empty);
    let qs = oracle["results"].as_array().unwrap_or(&empty);
    if cs.len() != os.len() || cs.len() != qs.len() {
        r.fail(
            "-",
            "results",
            format!("{} cases, {} ours, {} oracle", cs.len(), os.len(), qs.len()),
        );
    }
    for ((c, o), q) in cs.iter().zip(os).zip(qs) {
        let id = c["id"].as_str().unwrap_or("?");
        if o["id"] != c["id"] || q["id"] != c["id"] {
            r.fail(id, "id", format!("ours {}, oracle {}", o["id"], q["id"]));
            continue;
        }
        if o["status"] != q["status"] {
            r.fail(
                id,
                "status",
                format!("ours {}, oracle {}", o["status"], q["status"]),
            );
            continue;
        }
        r.count("status");
        if q["status"] == "degenerate" {
            continue;
        }
        exact_f64(
            &mut r,
            id,
            "grain.volume",
            &o["grain"]["volume"],
            &q["grain"]["volume"],
        );
        exact_f64_array(
            &mut r,
            id,
            "grain.centroid",
            &o["grain"]["centroid"],
            &q["grain"]["centroid"],
        );
        exact_f64_array(&mut r, id, "stress", &o["stress"], &q["stress"]);
        principal(&mut r, id, &o["principal"], &q["principal"]);
        scalar(&mut r, id, "sigma_e", &o["sigma_e"], &q["sigma_e"]);
        scalar(&mut r, id, "f_t", &o["f_t"], &q["f_t"]);
        if c["criterion"] == "tau_max" {
            scalar(&mut r, id, "sigma_n", &o["sigma_n"], &q["sigma_n"]);
            scalar(&mut r, id, "f_n", &o["f_n"], &q["f_n"]);
            if o["mode"] != q["mode"] {
                r.fail(
                    id,
                    "mode",
                    format!("ours {}, oracle {}", o["mode"], q["mode"]),
                );
            }
            r.count("mode");
        } else if !o["sigma_n"].is_null() || !q["sigma_n"].is_null() {
            r.fail(id, "sigma_n", "present outside tau_max".to_string());
        }
        if o["split"] != q["split"] {
            r.fail(
                id,
                "split",
                format!("ours {}, oracle {}", o["split"], q["split"]),
            );
        }
        r.count("split");
        if q["split"] == Value::Bool(true) {
            r.count("split.true");
        }
        exact_f64(&mut r, id, "gap", &o["gap"], &q["gap"]);
        if q["planes_certified"] != Value::Bool(true) {
            r.fail(
                id,
                "planes",
                "the oracle could not certify its normals".to_string(),
            );
        }
        let (op, qp) = (
            o["planes"].as_array().unwrap_or(&empty),
            q["planes"].as_array().unwrap_or(&empty),
        );
        let (oc, qc) = (
            o["cut_planes"].as_array().unwrap_or(&empty),
            q["cut_planes"].as_array().unwrap_or(&empty),
        );
        if op.len() != qp.len() || oc.len() != qc.len() || op.len() != oc.len() {
            r.fail(
                id,
                "planes",
                format!("{} ours, {} oracle", show(&o["planes"]), show(&q["planes"])),
            );
            continue;
        }
        for i in 0..qp.len() {
            if compare_plane(&mut r, id, &format!("planes[{i}]"), &op[i], &qp[i]) {
                r.count("planes");
            }
            for s in 0..2 {
                let field = format!("cut_planes[{i}][{s}]");
                if compare_plane(&mut r, id, &field, &oc[i][s], &qc[i][s]) {
                    r.count("cut_planes");
                }
            }
        }
    }
    for (id, field) in KNOWN_DEVIATIONS {
        if !r.deviations.iter().any(|(i, f)| i == id && f == field) {
            r.fail(
                id,
                field,
                "listed in KNOWN_DEVIATIONS but not observed: remove the entry".to_string(),
            );
        }
    }
    r
}

struct Inputs {
    cases: Value,
    ours: Value,
    oracle: Value,
}

fn inputs() -> Inputs {
    Inputs {
        cases: read_json(&golden("cases/split.json"), "scripts/gen_cases.py"),
        ours: read_json(&golden("exact/split.json"), "polyoracle golden"),
        oracle: read_json(&golden("oracle/split.json"), "scripts/oracle/run"),
    }
}

#[test]
fn golden_split_agrees_with_the_independent_oracle() {
    let inp = inputs();
    let r = compare(&inp.cases, &inp.ours, &inp.oracle);
    assert!(
        r.mismatches.is_empty(),
        "{} disagreement(s) with golden/oracle/split.json:\n{}",
        r.mismatches.len(),
        r.mismatches.join("\n")
    );
    for (field, n) in &r.compared {
        println!("{field}: {n} compared, equal");
    }
    for (field, min) in MIN_COMPARED {
        let n = r.compared.get(field).copied().unwrap_or(0);
        assert!(
            n >= *min,
            "{field}: only {n} values compared, expected at least {min}"
        );
    }
    println!(
        "known deviations (MPFR residues at exact zeros): {}; directions the oracle did not \
         certify: {} (within {ANGLE_TOL:e} rad)",
        r.deviations.len(),
        r.uncertified
    );
}

#[test]
#[should_panic(expected = "cannot be read")]
fn a_missing_oracle_file_fails() {
    read_json(&golden("oracle/no-such-split.json"), "scripts/oracle/run");
}

/// The mismatches after `edit` changes our result of the first case `pick` accepts; asserts one
/// names that case and `field`.
fn planted(pick: impl Fn(&Value, &Value) -> bool, field: &str, edit: impl Fn(&mut Value)) {
    let inp = inputs();
    let clean = compare(&inp.cases, &inp.ours, &inp.oracle);
    assert!(clean.mismatches.is_empty(), "{:?}", clean.mismatches);
    let mut ours = inp.ours.clone();
    let cases = inp.cases["cases"].as_array().unwrap();
    let k = ours["results"]
        .as_array()
        .unwrap()
        .iter()
        .zip(cases)
        .position(|(o, c)| o["status"] == "ok" && pick(o, c))
        .expect("a case to perturb");
    let id = cases[k]["id"].as_str().unwrap().to_string();
    edit(&mut ours["results"][k]);
    let r = compare(&inp.cases, &ours, &inp.oracle);
    let want = format!("{id}: {field}");
    assert!(
        r.mismatches.iter().any(|m| m.starts_with(&want)),
        "the planted error in {want} was not reported; got {:?}",
        r.mismatches
    );
}

fn bump_ulp(v: &mut Value) {
    let x = v.as_f64().unwrap();
    *v = serde_json::json!(x.next_up());
}

#[test]
fn perturbation_sigma_e_one_ulp_is_caught() {
    planted(
        |o, _| o["sigma_e"]["exact"].is_null(),
        "sigma_e",
        |o| bump_ulp(&mut o["sigma_e"]["f64"]),
    );
    planted(
        |o, _| !o["sigma_e"]["exact"].is_null(),
        "sigma_e",
        |o| bump_ulp(&mut o["sigma_e"]["f64"]),
    );
}

#[test]
fn perturbation_flipped_decision_is_caught() {
    planted(
        |o, _| o["split"] == Value::Bool(false),
        "split",
        |o| o["split"] = Value::Bool(true),
    );
    planted(
        |o, c| o["split"] == Value::Bool(true) && c["criterion"] == "tau_max",
        "split",
        |o| o["split"] = Value::Bool(false),
    );
}

#[test]
fn perturbation_stress_entry_off_by_1e_minus_30_is_caught() {
    planted(
        |_, _| true,
        "stress[1]",
        |o| {
            let q: Rational = o["stress"]["exact"][0][1]
                .as_str()
                .unwrap()
                .parse()
                .unwrap();
            let q = q + Rational::from((Integer::from(1), Integer::from(Integer::u_pow_u(10, 30))));
            o["stress"]["exact"][0][1] = Value::String(format!("{}/{}", q.numer(), q.denom()));
        },
    );
}

#[test]
fn perturbation_principal_value_one_ulp_is_caught() {
    planted(
        |o, _| o["principal"]["repeated"] == "none",
        "principal.values",
        |o| bump_ulp(&mut o["principal"]["values"][1]),
    );
}

#[test]
fn perturbation_plane_coefficient_is_caught() {
    planted(
        |o, _| o["planes"].as_array().is_some_and(|p| !p.is_empty()),
        "planes[0]",
        |o| {
            let d: Integer = o["planes"][0][3].as_str().unwrap().parse().unwrap();
            o["planes"][0][3] = Value::String((d + 1u32).to_string());
        },
    );
    planted(
        |o, c| c["gap"].is_null() && o["cut_planes"].as_array().is_some_and(|p| p.len() == 1),
        "cut_planes[0][1]",
        |o| {
            let a: Integer = o["cut_planes"][0][1][0].as_str().unwrap().parse().unwrap();
            o["cut_planes"][0][1][0] = Value::String((a * 3u32).to_string());
        },
    );
}

#[test]
fn perturbation_direction_f_t_and_mode_are_caught() {
    planted(
        |o, _| o["principal"]["repeated"] == "none",
        "principal.directions[2][0]",
        |o| bump_ulp(&mut o["principal"]["directions"][2][0]),
    );
    planted(
        |o, _| !o["f_t"].is_null(),
        "f_t",
        |o| bump_ulp(&mut o["f_t"]["f64"]),
    );
    planted(
        |o, _| o["mode"] == "shear",
        "mode",
        |o| o["mode"] = Value::String("normal".into()),
    );
}

/// The residue the oracle found in `split-triaxial-3-rotated` (e_I = (3/5, 0, 4/5) exactly, MPFR
/// Jacobi left y = 2.1e-77; fixed in src by exact null vectors) is caught should it come back.
#[test]
fn the_fixed_mpfr_residue_would_be_caught() {
    let inp = inputs();
    let k = inp.ours["results"]
        .as_array()
        .unwrap()
        .iter()
        .position(|o| o["id"] == "split-triaxial-3-rotated")
        .expect("the case");
    let mut ours = inp.ours.clone();
    ours["results"][k]["principal"]["directions"][0][1] = serde_json::json!(2.105660315437951e-77);
    let r = compare(&inp.cases, &ours, &inp.oracle);
    assert!(
        r.mismatches
            .iter()
            .any(|m| m.starts_with("split-triaxial-3-rotated: principal.directions[0][1]")),
        "{:?}",
        r.mismatches
    );
}
