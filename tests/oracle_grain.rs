//! The grain generator against its independent oracle: `golden/exact/grain.json` (polyoracle)
//! and `golden/oracle/grain.json` (`scripts/oracle/grain.py`, a second implementation of the
//! documented generator in Python Fractions: seeded streams, nuclei, Voronoi cell, per-axis
//! scale, rotation quaternion, sieve size, grading, offset) agree on every golden grain: every
//! exact vertex, the exact volume and centroid, the nuclei count, the quaternion, the target
//! sieve size, the size factor, the offset (f64 bits) and the sieve size, frame and widths.
//!
//! A missing oracle file fails the test; the comparison is never skipped. The perturbation tests
//! plant single changes in a copy of the oracle and check that the comparison reports each one,
//! naming the case and the field.

mod common;
use common::canonical_rational as rational;

use common::{golden, read_json};
use rug::{Integer, Rational};
use serde_json::Value;
use std::collections::BTreeMap;

/// The number of golden grains (golden/cases/grain.json); all of them are compared.
const MIN_GRAINS: usize = 60;

fn exact_file() -> Value {
    read_json(&golden("exact/grain.json"), "`polyoracle golden`")
}

fn oracle_file() -> Value {
    read_json(
        &golden("oracle/grain.json"),
        "scripts/oracle/run (python3 scripts/oracle/grain.py golden/cases/grain.json golden/oracle/grain.json)",
    )
}

/// The exact string of a golden `{"exact": .., "f64": ..}` value.
fn exact_of(v: &Value) -> &Value {
    &v["exact"]
}

/// Collects the mismatch messages of one case.
struct Diff<'a> {
    id: &'a str,
    out: &'a mut Vec<String>,
}

impl Diff<'_> {
    fn fail(&mut self, field: &str, what: String) {
        self.out
            .push(format!("case {}: field {field}: {what}", self.id));
    }

    /// Two exact rationals: both canonical, equal.
    fn rat(&mut self, field: &str, exact: &Value, oracle: &Value) {
        match (rational(exact), rational(oracle)) {
            (Ok(a), Ok(b)) if a == b => {}
            (Ok(_), Ok(_)) => self.fail(field, format!("polyoracle {exact}, oracle {oracle}")),
            (Err(e), _) => self.fail(field, format!("polyoracle: {e}")),
            (_, Err(e)) => self.fail(field, format!("oracle: {e}")),
        }
    }

    /// Two lists of rationals of the same length.
    fn rats(&mut self, field: &str, exact: &[&Value], oracle: &Value) {
        let Some(o) = oracle.as_array() else {
            return self.fail(field, format!("oracle: not an array: {oracle}"));
        };
        if o.len() != exact.len() {
            return self.fail(
                field,
                format!("polyoracle has {}, oracle {}", exact.len(), o.len()),
            );
        }
        for (k, (e, o)) in exact.iter().zip(o).enumerate() {
            self.rat(&format!("{field}[{k}]"), e, o);
        }
    }

    /// Two lists of integers.
    fn ints(&mut self, field: &str, exact: &Value, oracle: &Value) {
        let ints =
            |v: &Value| -> Option<Vec<i64>> { v.as_array()?.iter().map(Value::as_i64).collect() };
        match (ints(exact), ints(oracle)) {
            (Some(a), Some(b)) if a == b => {}
            _ => self.fail(field, format!("polyoracle {exact}, oracle {oracle}")),
        }
    }

    /// Two lists of f64, bit for bit.
    fn f64s(&mut self, field: &str, exact: &Value, oracle: &Value) {
        let bits = |v: &Value| -> Option<Vec<u64>> {
            v.as_array()?
                .iter()
                .map(|x| x.as_f64().map(f64::to_bits))
                .collect()
        };
        match (bits(exact), bits(oracle)) {
            (Some(a), Some(b)) if a.len() == 3 && a == b => {}
            _ => self.fail(field, format!("polyoracle {exact}, oracle {oracle}")),
        }
    }
}

/// Every mismatch between the golden results and the oracle's, one message each naming the case
/// and the field; also the cases missing on either side and the count below [`MIN_GRAINS`].
fn compare(exact: &Value, oracle: &Value) -> Vec<String> {
    let mut out = Vec::new();
    if oracle["format"] != "polyoracle-oracle/1" || oracle["op"] != "grain" {
        out.push(format!(
            "oracle file: format {} op {}",
            oracle["format"], oracle["op"]
        ));
    }
    let by_id = |f: &Value, name: &str, out: &mut Vec<String>| -> BTreeMap<String, Value> {
        let mut m = BTreeMap::new();
        for r in f["results"].as_array().into_iter().flatten() {
            let id = r["id"].as_str().unwrap_or("").to_string();
            if m.insert(id.clone(), r.clone()).is_some() {
                out.push(format!("{name}: case {id} appears twice"));
            }
        }
        m
    };
    let ex = by_id(exact, "golden/exact", &mut out);
    let or = by_id(oracle, "golden/oracle", &mut out);
    for id in or.keys().filter(|id| !ex.contains_key(*id)) {
        out.push(format!("case {id}: in the oracle, not in golden/exact"));
    }
    if ex.len() < MIN_GRAINS {
        out.push(format!(
            "golden/exact has {} grains, fewer than {MIN_GRAINS}",
            ex.len()
        ));
    }
    for (id, e) in &ex {
        let mut d = Diff { id, out: &mut out };
        let Some(o) = or.get(id) else {
            d.fail("id", "missing from the oracle".into());
            continue;
        };
        if e["status"] != "ok" || o["status"] != "ok" {
            d.fail(
                "status",
                format!("polyoracle {}, oracle {}", e["status"], o["status"]),
            );
            continue;
        }
        let p = &e["polyhedron"];
        let ev: Vec<&Value> = p["vertices"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|v| &v["exact"])
            .collect();
        let ov = o["vertices"].as_array().cloned().unwrap_or_default();
        if ev.len() != ov.len() || ev.is_empty() {
            d.fail(
                "vertices",
                format!("polyoracle has {}, oracle {}", ev.len(), ov.len()),
            );
        } else {
            for (k, (a, b)) in ev.iter().zip(&ov).enumerate() {
                let a: Vec<&Value> = a.as_array().into_iter().flatten().collect();
                d.rats(&format!("vertices[{k}]"), &a, b);
            }
        }
        d.rat("volume", exact_of(&p["volume"]), &o["volume"]);
        let ec: Vec<&Value> = p["centroid"]["exact"]
            .as_array()
            .into_iter()
            .flatten()
            .collect();
        d.rats("centroid", &ec, &o["centroid"]);

        let (g, og) = (&e["generator"], &o["generator"]);
        match (g["nuclei"].as_u64(), og["nuclei"].as_u64()) {
            (Some(a), Some(b)) if a == b => {}
            _ => d.fail(
                "generator.nuclei",
                format!("polyoracle {}, oracle {}", g["nuclei"], og["nuclei"]),
            ),
        }
        d.ints("generator.quaternion", &g["quaternion"], &og["quaternion"]);
        match (&g["target_sieve_size"], &og["target_sieve_size"]) {
            (Value::Null, Value::Null) => {}
            (Value::Null, _) | (_, Value::Null) => d.fail(
                "generator.target_sieve_size",
                format!(
                    "polyoracle {}, oracle {}",
                    g["target_sieve_size"], og["target_sieve_size"]
                ),
            ),
            (t, ot) => d.rat("generator.target_sieve_size", exact_of(t), ot),
        }
        d.rat(
            "generator.size_factor",
            exact_of(&g["size_factor"]),
            &og["size_factor"],
        );
        d.f64s("generator.offset", &g["offset"], &og["offset"]);
        let (s, os) = (&g["sieve"], &og["sieve"]);
        d.rat("generator.sieve.size", exact_of(&s["size"]), &os["size"]);
        d.ints("generator.sieve.frame", &s["frame"], &os["frame"]);
        let ew: Vec<&Value> = s["widths"]
            .as_array()
            .into_iter()
            .flatten()
            .map(exact_of)
            .collect();
        if ew.len() != 3 {
            d.fail(
                "generator.sieve.widths",
                format!("polyoracle has {}", ew.len()),
            );
        }
        d.rats("generator.sieve.widths", &ew, &os["widths"]);
    }
    out
}

#[test]
fn the_generator_agrees_with_its_independent_oracle_on_every_golden_grain() {
    let (exact, oracle) = (exact_file(), oracle_file());
    let cases = read_json(&golden("cases/grain.json"), "scripts/gen_cases.py");
    let n = cases["cases"].as_array().map_or(0, Vec::len);
    let e = exact["results"].as_array().map_or(0, Vec::len);
    let o = oracle["results"].as_array().map_or(0, Vec::len);
    assert!(
        n >= MIN_GRAINS && e == n && o == n,
        "{n} cases, {e} golden results, {o} oracle results: all {MIN_GRAINS}+ must be compared"
    );
    let diff = compare(&exact, &oracle);
    assert!(
        diff.is_empty(),
        "{} mismatch(es) between golden/exact/grain.json and golden/oracle/grain.json:\n{}",
        diff.len(),
        diff.join("\n")
    );
}

/// The oracle with one change planted by `plant` in result `index`; the comparison must report
/// exactly the named case and field.
fn assert_caught(index: usize, field: &str, plant: impl FnOnce(&mut Value)) {
    let exact = exact_file();
    let mut oracle = oracle_file();
    let r = &mut oracle["results"][index];
    let id = r["id"].as_str().expect("an id").to_string();
    plant(r);
    let diff = compare(&exact, &oracle);
    let want = format!("case {id}: field {field}");
    assert!(
        !diff.is_empty() && diff.iter().all(|m| m.starts_with(&want)),
        "the planted change in {id} {field} was not reported as such: {diff:?}"
    );
}

#[test]
fn a_one_ulp_change_in_an_offset_is_caught() {
    assert_caught(3, "generator.offset", |r| {
        let x = r["generator"]["offset"][1].as_f64().unwrap();
        let y = f64::from_bits(x.to_bits() + 1);
        assert_ne!(x, y);
        r["generator"]["offset"][1] = serde_json::json!(y);
    });
}

#[test]
fn a_changed_quaternion_component_is_caught() {
    assert_caught(17, "generator.quaternion", |r| {
        let c = r["generator"]["quaternion"][2].as_i64().unwrap();
        r["generator"]["quaternion"][2] = serde_json::json!(c + 1);
    });
}

#[test]
fn a_vertex_moved_by_2_to_the_minus_60_is_caught() {
    assert_caught(40, "vertices[5][0]", |r| {
        let x = rational(&r["vertices"][5][0]).unwrap();
        let y = x + Rational::from((1, Integer::from(1) << 60u32));
        r["vertices"][5][0] = serde_json::json!(format!("{}/{}", y.numer(), y.denom()));
    });
}

#[test]
fn a_different_nuclei_count_is_caught() {
    assert_caught(55, "generator.nuclei", |r| {
        let n = r["generator"]["nuclei"].as_u64().unwrap();
        r["generator"]["nuclei"] = serde_json::json!(n + 1);
    });
}

#[test]
fn a_changed_sieve_frame_or_width_is_caught() {
    assert_caught(20, "generator.sieve.frame", |r| {
        r["generator"]["sieve"]["frame"][0] = serde_json::json!(3);
    });
    assert_caught(21, "generator.sieve.widths[2]", |r| {
        r["generator"]["sieve"]["widths"][2] = serde_json::json!("1/1");
    });
}

#[test]
fn a_non_canonical_rational_is_caught() {
    // "2/2" has the value of "1/1" but is not an output rational (golden/README.md "Numbers").
    assert_caught(0, "generator.size_factor", |r| {
        assert_eq!(r["generator"]["size_factor"], "1/1");
        r["generator"]["size_factor"] = serde_json::json!("2/2");
    });
}

#[test]
fn a_missing_result_is_caught() {
    let exact = exact_file();
    let mut oracle = oracle_file();
    let gone = oracle["results"].as_array_mut().unwrap().remove(30);
    let diff = compare(&exact, &oracle);
    assert_eq!(
        diff,
        [format!(
            "case {}: field id: missing from the oracle",
            gone["id"].as_str().unwrap()
        )]
    );
}
