//! golden/exact/contact.json against the independent Python oracle golden/oracle/contact.json
//! (`scripts/oracle/contact.py`, written from golden/README.md alone; `scripts/oracle/run`
//! writes it). Per case: the status; the separating plane's property, checked here directly with
//! exact rationals on the case's input vertices, and its kind, index, plane and
//! `candidates_tested` equal to the oracle's (the documented candidate order determines them);
//! the touching set; the intersection's vertices, face loops and origins and volume; the shell
//! curve exactly; the covariance, the normal (status, f64 bits with the sign of zero) and the
//! normal force bit for bit against the oracle's certified, correctly rounded values.
//!
//! The comparison is a function returning the list of mismatches, so that the perturbation tests
//! below can show that a planted error (one ulp in a normal, a flipped sign, a changed squared
//! length, a wrong count, a shifted plane) is caught.

mod common;

use rug::{Integer, Rational};
use serde_json::Value;
use std::collections::BTreeMap;

/// Cases whose covariance may differ from the oracle's correctly rounded value by an MPFR residue
/// where the exact entry is zero. None: polyoracle certifies its covariance output
/// (`covariance_rounded`, golden/README.md). Kept as the mechanism should a documented exception
/// ever be needed: for a listed case each differing entry must be such a residue (the oracle's
/// value 0.0, ours at most 2^-240 of the matrix's largest entry), and a listed case that agrees
/// fails until it leaves the list.
const COVARIANCE_MPFR_RESIDUE: &[&str] = &[];

/// Fewest compared values per field, so that the comparison cannot pass vacuously.
const MINIMUM: &[(&str, usize)] = &[
    ("status", 380),
    ("separating_plane", 150),
    ("separating_plane property", 150),
    ("candidates_tested", 370),
    ("touching", 50),
    ("intersection", 200),
    ("shell_curve", 200),
    ("covariance", 200),
    ("normal", 200),
    ("normal_force", 100),
];

struct Files {
    cases: Value,
    exact: Value,
    oracle: Value,
}

fn load() -> Files {
    load_named("contact", "scripts/gen_cases.py")
}

/// golden/{cases,exact,oracle}/NAME.json; `made_by` names what writes the case file.
fn load_named(name: &str, made_by: &str) -> Files {
    Files {
        cases: common::read_json(&common::golden(&format!("cases/{name}.json")), made_by),
        exact: common::read_json(
            &common::golden(&format!("exact/{name}.json")),
            "polyoracle golden",
        ),
        oracle: common::read_json(
            &common::golden(&format!("oracle/{name}.json")),
            "scripts/oracle/run (python3 scripts/oracle/contact.py)",
        ),
    }
}

/// An input number (golden/README.md "Numbers"): a JSON number is its nearest f64, used exactly;
/// a string is an exact rational "p" or "p/q".
fn input_number(v: &Value) -> Option<Rational> {
    match v {
        Value::String(s) => s.parse::<Rational>().ok(),
        Value::Number(_) => Rational::from_f64(v.as_f64()?),
        _ => None,
    }
}

fn vertices(g: &Value) -> Option<Vec<[Rational; 3]>> {
    g["vertices"]
        .as_array()?
        .iter()
        .map(|p| {
            let a = p.as_array()?;
            Some([
                input_number(a.first()?)?,
                input_number(a.get(1)?)?,
                input_number(a.get(2)?)?,
            ])
        })
        .collect()
}

fn f64_bits(v: &Value) -> Option<u64> {
    v.as_f64().map(f64::to_bits)
}

/// The separating-plane property, exactly on the input vertices: A on `plane <= 0`, B on
/// `plane >= 0`, a primitive integer plane with a non-zero normal; `separated`: a grain strictly
/// off the plane; `touching`: both grains touch it.
fn plane_property(case: &Value, plane: &Value, status: &str) -> Result<(), String> {
    let coeff: Vec<Integer> = plane
        .as_array()
        .ok_or("plane is not an array")?
        .iter()
        .map(|c| c.as_str().and_then(|s| s.parse::<Integer>().ok()))
        .collect::<Option<_>>()
        .ok_or("plane coefficients are not integer strings")?;
    if coeff.len() != 4 {
        return Err("plane has not 4 coefficients".into());
    }
    if coeff[..3].iter().all(|c| *c == 0) {
        return Err("plane has a zero normal".into());
    }
    let g = coeff.iter().fold(Integer::new(), |g, c| g.gcd(c));
    if g != 1 {
        return Err(format!("plane is not primitive (gcd {g})"));
    }
    let side = |p: &[Rational; 3]| -> Rational {
        let mut s = Rational::from(&coeff[3]);
        for k in 0..3 {
            s += Rational::from(&p[k] * &coeff[k]);
        }
        s
    };
    let a = vertices(&case["a"]).ok_or("case a: bad vertices")?;
    let b = vertices(&case["b"]).ok_or("case b: bad vertices")?;
    let sa: Vec<Rational> = a.iter().map(side).collect();
    let sb: Vec<Rational> = b.iter().map(side).collect();
    if let Some(k) = sa.iter().position(|s| *s > 0) {
        return Err(format!("vertex a[{k}] is on the positive side"));
    }
    if let Some(k) = sb.iter().position(|s| *s < 0) {
        return Err(format!("vertex b[{k}] is on the negative side"));
    }
    let a_off = sa.iter().all(|s| *s < 0);
    let b_off = sb.iter().all(|s| *s > 0);
    match status {
        "separated" if !(a_off || b_off) => Err("no grain is strictly off the plane".into()),
        "touching" if a_off || b_off => Err("a grain does not touch the plane".into()),
        _ => Ok(()),
    }
}

/// The outcome of a comparison: mismatches ("case ID: field: ...") and compared values per field.
#[derive(Default)]
struct Report {
    mismatches: Vec<String>,
    compared: BTreeMap<&'static str, usize>,
    residues: usize,
}

impl Report {
    fn check(&mut self, id: &str, field: &'static str, ok: bool, what: impl FnOnce() -> String) {
        *self.compared.entry(field).or_default() += 1;
        if !ok {
            self.mismatches
                .push(format!("case {id}: {field}: {}", what()));
        }
    }
}

/// Equal f64 bit patterns, component by component, of two equally shaped arrays of numbers.
fn same_bits(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| same_bits(p, q))
        }
        _ => f64_bits(a).is_some() && f64_bits(a) == f64_bits(b),
    }
}

fn exact_points(v: &Value) -> Value {
    Value::Array(
        v.as_array()
            .map(|a| a.iter().map(|p| p["exact"].clone()).collect())
            .unwrap_or_default(),
    )
}

/// The covariance: every entry bit-equal to the oracle's correctly rounded value (or inside its
/// enclosure where the oracle could not certify it), except the documented MPFR residues.
fn compare_covariance(rep: &mut Report, id: &str, ours: &Value, oracle: &Value) {
    let unc: Vec<(usize, usize, f64, f64)> = oracle["uncertified"]
        .as_array()
        .map(|l| {
            l.iter()
                .filter_map(|e| {
                    Some((
                        e[0].as_u64()? as usize,
                        e[1].as_u64()? as usize,
                        e[2][0].as_f64()?,
                        e[2][1].as_f64()?,
                    ))
                })
                .collect()
        })
        .unwrap_or_default();
    let (o, x) = (&oracle["f64"], &ours["f64"]);
    let max = (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .filter_map(|(i, j)| o[i][j].as_f64())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let known = COVARIANCE_MPFR_RESIDUE.contains(&id);
    let mut differing = Vec::new();
    let mut bad = Vec::new();
    for i in 0..3 {
        for j in 0..3 {
            let mine = x[i][j].as_f64();
            if let Some(&(_, _, lo, hi)) = unc.iter().find(|u| u.0 == i && u.1 == j) {
                if !mine.is_some_and(|m| lo <= m && m <= hi) {
                    bad.push(format!("[{i}][{j}] {:?} outside [{lo:e}, {hi:e}]", mine));
                }
                continue;
            }
            if same_bits(&x[i][j], &o[i][j]) {
                continue;
            }
            differing.push((i, j));
            let residue = known
                && o[i][j].as_f64().is_some_and(|v| v.to_bits() == 0)
                && mine.is_some_and(|m| m.abs() <= max * 2f64.powi(-240));
            if !residue {
                bad.push(format!("[{i}][{j}] ours {} oracle {}", x[i][j], o[i][j]));
            }
        }
    }
    if known && differing.is_empty() {
        bad.push("agrees now: remove the case from COVARIANCE_MPFR_RESIDUE".into());
    }
    if known && !differing.is_empty() && bad.is_empty() {
        rep.residues += 1;
    }
    rep.check(id, "covariance", bad.is_empty(), || {
        format!(
            "{} (uncertified by the oracle: {})",
            bad.join("; "),
            unc.len()
        )
    });
}

fn compare_overlap(rep: &mut Report, id: &str, case: &Value, ours: &Value, oracle: &Value) {
    let (xi, oi) = (&ours["intersection"], &oracle["intersection"]);
    let faces: Vec<Value> = xi["faces"]
        .as_array()
        .map(|f| {
            f.iter()
                .map(|f| serde_json::json!({"loop": f["loop"], "origin": f["origin"]}))
                .collect()
        })
        .unwrap_or_default();
    rep.check(
        id,
        "intersection",
        exact_points(&xi["vertices"]) == oi["vertices"]
            && Value::Array(faces) == oi["faces"]
            && xi["volume"]["exact"] == oi["volume"],
        || "vertices, face loops and origins or volume differ".into(),
    );
    rep.check(
        id,
        "shell_curve",
        ours["shell_curve"]["segments"] == oracle["shell_curve"]["segments"]
            && ours["shell_curve"]["length_squared"] == oracle["shell_curve"]["length_squared"],
        || {
            format!(
                "ours {} oracle {}",
                ours["shell_curve"], oracle["shell_curve"]
            )
        },
    );
    compare_covariance(rep, id, &ours["covariance"], &oracle["covariance"]);
    let (xn, on) = (&ours["normal"], &oracle["normal"]);
    rep.check(
        id,
        "normal",
        // An eigenvector the oracle cannot certify at 16384 bits cannot be certified at polyoracle's
        // 16 P = 4096 either: then polyoracle must fall back (`repeated_eigenvalue`) and both
        // write the fallback vector.
        (xn["status"] == on["status"]
            || (on["status"] == "uncertified" && xn["status"] == "repeated_eigenvalue"))
            && same_bits(&xn["f64"], &on["f64"]),
        || {
            format!(
                "ours {} {} oracle {} {}",
                xn["status"], xn["f64"], on["status"], on["f64"]
            )
        },
    );
    let has_k = case.get("k_n").is_some();
    let (xf, of) = (&ours["normal_force"], &oracle["normal_force"]);
    if has_k || !xf.is_null() || !of.is_null() {
        rep.check(
            id,
            "normal_force",
            has_k && same_bits(&xf["f64"], &of["f64"]),
            || format!("ours {xf} oracle {of} (k_n given: {has_k})"),
        );
    }
}

/// Every mismatch between polyoracle's results and the oracle's.
fn compare(cases: &Value, exact: &Value, oracle: &Value) -> Report {
    let mut rep = Report::default();
    let empty = Vec::new();
    let cs = cases["cases"].as_array().unwrap_or(&empty);
    let xs = exact["results"].as_array().unwrap_or(&empty);
    let os = oracle["results"].as_array().unwrap_or(&empty);
    if oracle["format"] != "polyoracle-oracle/1" || oracle["op"] != "contact" {
        rep.mismatches
            .push("golden/oracle/contact.json: not polyoracle-oracle/1 for op contact".into());
    }
    if cs.len() != xs.len() || cs.len() != os.len() {
        rep.mismatches.push(format!(
            "{} cases, {} exact results, {} oracle results",
            cs.len(),
            xs.len(),
            os.len()
        ));
    }
    for ((case, ours), orc) in cs.iter().zip(xs).zip(os) {
        let id = case["id"].as_str().unwrap_or("?");
        if ours["id"] != case["id"] || orc["id"] != case["id"] {
            rep.mismatches.push(format!(
                "case {id}: ids out of step: exact {} oracle {}",
                ours["id"], orc["id"]
            ));
            continue;
        }
        let status = ours["status"].as_str().unwrap_or("?");
        rep.check(id, "status", ours["status"] == orc["status"], || {
            format!("ours {} oracle {}", ours["status"], orc["status"])
        });
        if ours["status"] != orc["status"] {
            continue;
        }
        if status != "degenerate" {
            rep.check(
                id,
                "candidates_tested",
                ours["candidates_tested"] == orc["candidates_tested"]
                    && ours["candidates_tested"].is_u64(),
                || {
                    format!(
                        "ours {} oracle {}",
                        ours["candidates_tested"], orc["candidates_tested"]
                    )
                },
            );
        }
        match status {
            "separated" | "touching" => {
                let sp = &ours["separating_plane"];
                let prop = plane_property(case, &sp["plane"], status);
                rep.check(id, "separating_plane property", prop.is_ok(), || {
                    format!("{sp}: {}", prop.clone().unwrap_err())
                });
                rep.check(
                    id,
                    "separating_plane",
                    *sp == orc["separating_plane"],
                    || format!("ours {sp} oracle {}", orc["separating_plane"]),
                );
                if status == "touching" {
                    let (xt, ot) = (&ours["touching"], &orc["touching"]);
                    rep.check(
                        id,
                        "touching",
                        xt["kind"] == ot["kind"] && exact_points(&xt["points"]) == ot["points"],
                        || format!("ours {xt} oracle {ot}"),
                    );
                }
            }
            "overlap" => compare_overlap(&mut rep, id, case, ours, orc),
            _ => {}
        }
    }
    rep
}

#[test]
fn polyoracle_contact_results_agree_with_the_independent_oracle() {
    let f = load();
    let rep = compare(&f.cases, &f.exact, &f.oracle);
    assert!(
        rep.mismatches.is_empty(),
        "{} mismatch(es) with golden/oracle/contact.json:\n{}",
        rep.mismatches.len(),
        rep.mismatches.join("\n")
    );
    for (field, min) in MINIMUM {
        let n = rep.compared.get(field).copied().unwrap_or(0);
        assert!(
            n >= *min,
            "only {n} cases compared for {field} (at least {min} expected): {:?}",
            rep.compared
        );
    }
    assert_eq!(
        rep.residues,
        COVARIANCE_MPFR_RESIDUE.len(),
        "every listed covariance residue case must be seen"
    );
    let uncertified = f.oracle["results"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| {
            !r["covariance"]["uncertified"].is_null() || r["normal"]["status"] == "uncertified"
        })
        .count();
    eprintln!(
        "oracle_contact: compared {:?}; {} known covariance MPFR residue case(s); {uncertified} \
         value(s) the oracle could not certify",
        rep.compared, rep.residues
    );
}

/// The contacts of the paper's test at its peak load (golden/cases/paper_peak.json): every one
/// an overlap, every field compared with the oracle.
#[test]
fn paper_peak_contacts_agree_with_the_independent_oracle() {
    let f = load_named("paper_peak", "polyoracle contact-cases (golden/README.md)");
    let rep = compare(&f.cases, &f.exact, &f.oracle);
    assert!(
        rep.mismatches.is_empty(),
        "{} mismatch(es) with golden/oracle/paper_peak.json:\n{}",
        rep.mismatches.len(),
        rep.mismatches.join("\n")
    );
    for field in [
        "status",
        "intersection",
        "shell_curve",
        "covariance",
        "normal",
        "normal_force",
    ] {
        let n = rep.compared.get(field).copied().unwrap_or(0);
        assert!(
            n >= 200,
            "only {n} cases compared for {field}: {:?}",
            rep.compared
        );
    }
    // A planted one-ulp error in the normal of the most ill-conditioned certified contact is
    // caught there too.
    let at = first(&f.exact, |r| {
        r["normal"]["status"] == "ok"
            && r["id"]
                .as_str()
                .is_some_and(|i| i.starts_with("paper-peak-ill_conditioned-"))
    });
    let mut m = f.exact.clone();
    let x = m["results"][at]["normal"]["f64"][0].as_f64().unwrap();
    m["results"][at]["normal"]["f64"][0] = number(x.next_up());
    assert_caught(&f, &m, at, "normal");
}

// ---------------------------------------------------------------------------------------------
// perturbations: each planted error must be reported, naming its case and field

/// The first exact result (index) with this status for which `pick` holds.
fn first(exact: &Value, pick: impl Fn(&Value) -> bool) -> usize {
    exact["results"]
        .as_array()
        .unwrap()
        .iter()
        .position(pick)
        .expect("no result to perturb")
}

fn assert_caught(f: &Files, mutated: &Value, at: usize, field: &str) {
    assert!(
        compare(&f.cases, &f.exact, &f.oracle).mismatches.is_empty(),
        "the unperturbed data must agree"
    );
    let id = mutated["results"][at]["id"].as_str().unwrap().to_string();
    let rep = compare(&f.cases, mutated, &f.oracle);
    assert!(
        rep.mismatches
            .iter()
            .any(|m| m.starts_with(&format!("case {id}: {field}"))),
        "the planted error in {id}/{field} was not caught: {:?}",
        rep.mismatches
    );
}

fn number(x: f64) -> Value {
    Value::Number(serde_json::Number::from_f64(x).unwrap())
}

#[test]
fn perturbation_one_ulp_in_a_normal_is_caught() {
    let f = load();
    let at = first(&f.exact, |r| r["normal"]["status"] == "ok");
    let mut m = f.exact.clone();
    let x = m["results"][at]["normal"]["f64"][0].as_f64().unwrap();
    m["results"][at]["normal"]["f64"][0] = number(x.next_up());
    assert_caught(&f, &m, at, "normal");
}

#[test]
fn perturbation_flipped_normal_is_caught() {
    let f = load();
    let at = first(&f.exact, |r| r["normal"]["status"] == "ok");
    let mut m = f.exact.clone();
    for k in 0..3 {
        let x = m["results"][at]["normal"]["f64"][k].as_f64().unwrap();
        m["results"][at]["normal"]["f64"][k] = number(-x);
    }
    assert_caught(&f, &m, at, "normal");
}

#[test]
fn perturbation_sign_of_a_zero_normal_component_is_caught() {
    let f = load();
    let at = first(&f.exact, |r| {
        r["normal"]["status"] == "ok"
            && r["normal"]["f64"]
                .as_array()
                .is_some_and(|n| n.iter().any(|x| x.as_f64() == Some(0.0)))
    });
    let mut m = f.exact.clone();
    let n = m["results"][at]["normal"]["f64"].as_array_mut().unwrap();
    let k = n.iter().position(|x| x.as_f64() == Some(0.0)).unwrap();
    n[k] = number(-n[k].as_f64().unwrap());
    assert_caught(&f, &m, at, "normal");
}

#[test]
fn perturbation_one_ulp_in_a_normal_force_is_caught() {
    let f = load();
    let at = first(&f.exact, |r| r.get("normal_force").is_some());
    let mut m = f.exact.clone();
    let x = m["results"][at]["normal_force"]["f64"][1].as_f64().unwrap();
    m["results"][at]["normal_force"]["f64"][1] = number(x.next_down());
    assert_caught(&f, &m, at, "normal_force");
}

#[test]
fn perturbation_one_ulp_in_a_covariance_is_caught() {
    let f = load();
    let at = first(&f.exact, |r| {
        r["status"] == "overlap"
            && !COVARIANCE_MPFR_RESIDUE.contains(&r["id"].as_str().unwrap())
            && r["covariance"]["f64"][0][0]
                .as_f64()
                .is_some_and(|x| x > 0.0)
    });
    let mut m = f.exact.clone();
    let x = m["results"][at]["covariance"]["f64"][0][0]
        .as_f64()
        .unwrap();
    m["results"][at]["covariance"]["f64"][0][0] = number(x.next_up());
    assert_caught(&f, &m, at, "covariance");
}

#[test]
fn perturbation_changed_length_squared_is_caught() {
    let f = load();
    let at = first(&f.exact, |r| {
        r["shell_curve"]["length_squared"]
            .as_array()
            .is_some_and(|l| !l.is_empty())
    });
    let mut m = f.exact.clone();
    let s = m["results"][at]["shell_curve"]["length_squared"][0]
        .as_str()
        .unwrap()
        .parse::<Rational>()
        .unwrap();
    let changed = s + Rational::from((1, 1u64 << 60));
    m["results"][at]["shell_curve"]["length_squared"][0] =
        Value::String(format!("{}/{}", changed.numer(), changed.denom()));
    assert_caught(&f, &m, at, "shell_curve");
}

#[test]
fn perturbation_wrong_candidate_count_is_caught() {
    let f = load();
    let at = first(&f.exact, |r| r["status"] == "separated");
    let mut m = f.exact.clone();
    let n = m["results"][at]["candidates_tested"].as_u64().unwrap();
    m["results"][at]["candidates_tested"] = Value::from(n + 1);
    assert_caught(&f, &m, at, "candidates_tested");
}

#[test]
fn perturbation_shifted_separating_plane_is_caught() {
    let f = load();
    for status in ["separated", "touching"] {
        let at = first(&f.exact, |r| r["status"] == status);
        let mut m = f.exact.clone();
        let d = m["results"][at]["separating_plane"]["plane"][3]
            .as_str()
            .unwrap()
            .parse::<Integer>()
            .unwrap();
        m["results"][at]["separating_plane"]["plane"][3] = Value::String((d + 1u32).to_string());
        assert_caught(&f, &m, at, "separating_plane");
        // A touching plane moved by one is no longer touched by both grains: the property fails
        // on its own, without the oracle.
        if status == "touching" {
            assert_caught(&f, &m, at, "separating_plane property");
        }
    }
}

#[test]
fn perturbation_changed_status_is_caught() {
    let f = load();
    let at = first(&f.exact, |r| r["status"] == "touching");
    let mut m = f.exact.clone();
    m["results"][at]["status"] = Value::from("separated");
    assert_caught(&f, &m, at, "status");
}

#[test]
fn the_plane_property_check_rejects_wrong_planes() {
    let f = load();
    let cases = f.cases["cases"].as_array().unwrap();
    let results = f.exact["results"].as_array().unwrap();
    let at = first(&f.exact, |r| r["status"] == "separated");
    let plane = &results[at]["separating_plane"]["plane"];
    assert!(plane_property(&cases[at], plane, "separated").is_ok());
    // the opposite orientation puts A on the positive side
    let flipped: Vec<Value> = plane
        .as_array()
        .unwrap()
        .iter()
        .map(|c| Value::String((-c.as_str().unwrap().parse::<Integer>().unwrap()).to_string()))
        .collect();
    assert!(plane_property(&cases[at], &Value::Array(flipped), "separated").is_err());
    // a separated plane does not pass as touching, and a non-primitive one is rejected
    assert!(plane_property(&cases[at], plane, "touching").is_err());
    let doubled: Vec<Value> = plane
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            Value::String((c.as_str().unwrap().parse::<Integer>().unwrap() * 2u32).to_string())
        })
        .collect();
    assert!(plane_property(&cases[at], &Value::Array(doubled), "separated").is_err());
}
