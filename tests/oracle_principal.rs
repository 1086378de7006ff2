//! Principal moments and axes against their independent oracle: every polyhedron block of
//! `golden/exact/*.json` (polyoracle's `principal`) and `golden/oracle/principal.json`
//! (`scripts/oracle/principal.py`: the eigen-decomposition of the CGAL oracle's exact inertia,
//! golden/cgal, in Python integers and Fractions; tests/golden.rs proves that inertia equal to
//! golden/exact's).
//!
//! Per block:
//! - moments: bit-equal to the oracle's; the oracle's exact brackets are re-checked here on
//!   golden/exact's own exact inertia (det(x Id - I) changes sign on each of three disjoint
//!   brackets, or vanishes with the right multiplicity on a point bracket) and both ends of
//!   each round to the moment, so the moments are proven correctly rounded in Rust too;
//! - axes of simple moments the oracle certified (correctly rounded components, exact zeros
//!   decided exactly): bit-equal, exact zeros included (polyoracle decides them exactly too;
//!   before it did, three axes carried MPFR noise of ~1e-77 there, and one was flipped by it:
//!   `ALLOW_NOISE` re-admits such noise only to show, in a test, what it would hide);
//! - axes of simple moments the oracle did not certify: the angle between the lines within
//!   that bound plus the f64 roundings;
//! - axes of repeated moments (not golden values): the oracle writes null; ours must be unit,
//!   orthogonal and eigenvectors (|I a - m a| <= 1e-14 |I|);
//! - every axis of ours: first non-zero component positive, no negative zero, orthonormal.
//!
//! A missing oracle file fails the test; the comparison is never skipped, and every block of
//! golden/exact with an inertia must have its oracle record (same order). The perturbation tests
//! plant single changes and check that the comparison reports each one.

mod common;
use common::canonical_rational as rational;

thread_local! {
    /// Whether a component the oracle proves exactly zero may be MPFR noise within the Jacobi
    /// bound (read as zero, then the sign rule re-applied). Off: polyoracle writes exact zeros.
    static ALLOW_NOISE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

use common::{golden, read_json};
use rug::{Float, Rational};
use serde_json::Value;
use std::collections::BTreeMap;

/// Polyhedron blocks with an exact inertia in golden/exact (all of them are compared).
const MIN_BLOCKS: usize = 921;
/// Axes of simple moments among them.
const MIN_SIMPLE_AXES: usize = 2402;
/// Blocks with an exactly repeated moment.
const MIN_REPEATED_BLOCKS: usize = 145;

/// The constant C of the first-order bound C 2^-precision_bits / relative gap on the error of
/// polyoracle's MPFR (Jacobi) eigenvector: a few dozen rotations each off by a few ulps.
const JACOBI_FACTOR: f64 = 1024.0;

fn oracle_file() -> Value {
    read_json(
        &golden("oracle/principal.json"),
        "scripts/oracle/run (python3 scripts/oracle/principal.py golden golden/oracle/principal.json)",
    )
}

fn exact_file(name: &str) -> Value {
    read_json(
        &golden(&format!("exact/{name}.json")),
        "`polyoracle golden`",
    )
}

/// The f64 nearest to `r` (ties to even); None outside the normal range (never for a moment).
fn round_f64(r: &Rational) -> Option<f64> {
    let x = Float::with_val(53, r).to_f64();
    (x == 0.0 || (x.is_finite() && x.abs() >= f64::MIN_POSITIVE)).then_some(x)
}

fn f64s(v: &Value, n: usize) -> Option<Vec<f64>> {
    let a = v.as_array()?;
    (a.len() == n).then_some(())?;
    a.iter().map(Value::as_f64).collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// The sine of the angle between the lines of a and b.
fn sine(a: &[f64], b: &[f64]) -> f64 {
    let c = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    norm(&c) / (norm(a) * norm(b))
}

/// The documented sign rule: negated when the first non-zero component is negative; zeros +0.0.
fn sign_rule(a: &[f64]) -> Vec<f64> {
    let flip = a.iter().find(|x| **x != 0.0).is_some_and(|x| *x < 0.0);
    a.iter()
        .map(|x| if flip { -x } else { *x })
        .map(|x| if x == 0.0 { 0.0 } else { x })
        .collect()
}

/// Counts of what was compared.
#[derive(Debug)]
struct Stats {
    blocks: usize,
    moments: usize,
    repeated_blocks: usize,
    /// Simple axes compared, certified or not.
    simple_axes: usize,
    certified_bit_equal: usize,
    /// Certified axes equal once polyoracle's MPFR noise in exactly-zero components is read as
    /// zero: (where, the noise, whether the sign rule then flips the axis).
    certified_noise: Vec<String>,
    sign_flipped_by_noise: usize,
    uncertified: usize,
    /// The largest angle / bound among the uncertified axes, and where.
    worst_uncertified: (f64, String),
    repeated_axes: usize,
    /// The smallest eigen-gap of a simple moment relative to |I| (lower bound), and where.
    smallest_relative_gap: (f64, String),
}

impl Default for Stats {
    fn default() -> Self {
        Stats {
            blocks: 0,
            moments: 0,
            repeated_blocks: 0,
            simple_axes: 0,
            certified_bit_equal: 0,
            certified_noise: Vec::new(),
            sign_flipped_by_noise: 0,
            uncertified: 0,
            worst_uncertified: (0.0, String::new()),
            repeated_axes: 0,
            smallest_relative_gap: (f64::INFINITY, String::new()),
        }
    }
}

/// The characteristic polynomial det(x Id - m) = x^3 - t x^2 + s x - d of an exact symmetric
/// matrix, as [t, s, d].
fn characteristic(m: &[[Rational; 3]; 3]) -> [Rational; 3] {
    let t = Rational::from(&m[0][0] + &m[1][1]) + &m[2][2];
    let minor = |i: usize, j: usize| {
        Rational::from(&m[i][i] * &m[j][j]) - Rational::from(&m[i][j] * &m[i][j])
    };
    let s = minor(0, 1) + minor(0, 2) + minor(1, 2);
    let c0 = Rational::from(&m[1][1] * &m[2][2]) - Rational::from(&m[1][2] * &m[2][1]);
    let c1 = Rational::from(&m[1][0] * &m[2][2]) - Rational::from(&m[1][2] * &m[2][0]);
    let c2 = Rational::from(&m[1][0] * &m[2][1]) - Rational::from(&m[1][1] * &m[2][0]);
    let d = Rational::from(&m[0][0] * &c0) - Rational::from(&m[0][1] * &c1)
        + Rational::from(&m[0][2] * &c2);
    [t, s, d]
}

/// p, p', p'' of the characteristic polynomial at x.
fn poly_at(c: &[Rational; 3], x: &Rational) -> [Rational; 3] {
    let [t, s, d] = c;
    let p = (Rational::from(x - t) * x + s) * x - d;
    let dp = (Rational::from(x * 3u32) - Rational::from(t * 2u32)) * x + s;
    let ddp = Rational::from(x * 6u32) - Rational::from(t * 2u32);
    [p, dp, ddp]
}

/// A lower bound (as f64, rounded) of the distance from the k-th eigenvalue to the others: the
/// larger of the gaps between the brackets and min |p'| over bracket k divided by the span of
/// all brackets (p'(lambda_k) is the product of the two distances, each at most the span).
fn gap_lower_bound(poly: &[Rational; 3], brackets: &[(Rational, Rational)], k: usize) -> f64 {
    let between = (0..3)
        .filter(|&j| j != k)
        .map(|j| {
            if j > k {
                Rational::from(&brackets[j].0 - &brackets[k].1)
            } else {
                Rational::from(&brackets[k].0 - &brackets[j].1)
            }
        })
        .min()
        .expect("two others");
    let (lo, hi) = &brackets[k];
    let mut ends = vec![poly_at(poly, lo)[1].clone(), poly_at(poly, hi)[1].clone()];
    let vertex = Rational::from(&poly[0] / 3u32);
    if *lo < vertex && vertex < *hi {
        ends.push(poly_at(poly, &vertex)[1].clone());
    }
    let same_sign = ends.iter().all(|v| v.cmp0() == ends[0].cmp0()) && ends[0] != 0;
    let by_derivative = if same_sign {
        let m = ends.into_iter().map(Rational::abs).min().expect("values");
        m / Rational::from(&brackets[2].1 - &brackets[0].0)
    } else {
        Rational::new()
    };
    between.max(by_derivative).to_f64()
}

/// [`gap_lower_bound`], on brackets bisected here (exact signs of p) until it is positive or
/// they are 2^-400 of their span wide.
fn positive_gap(poly: &[Rational; 3], brackets: &[(Rational, Rational)], k: usize) -> f64 {
    let mut b = brackets.to_vec();
    for _ in 0..400 {
        let g = gap_lower_bound(poly, &b, k);
        if g > 0.0 {
            return g;
        }
        for (lo, hi) in b.iter_mut().filter(|(lo, hi)| lo != hi) {
            let mid = Rational::from(&*lo + &*hi) / 2u32;
            let (pl, pm) = (poly_at(poly, lo)[0].cmp0(), poly_at(poly, &mid)[0].cmp0());
            if pm == std::cmp::Ordering::Equal {
                *hi = mid.clone();
                *lo = mid;
            } else if pm == pl {
                *lo = mid;
            } else {
                *hi = mid;
            }
        }
    }
    0.0
}

/// Every mismatch between polyoracle's `principal` of `block` (a golden/exact block) and the
/// oracle record `rec`, one message each naming file, case, block and field.
fn compare_block(rec: &Value, block: &Value, stats: &mut Stats) -> Vec<String> {
    let here = format!(
        "file {}, case {}, block {}",
        rec["file"].as_str().unwrap_or("?"),
        rec["id"].as_str().unwrap_or("?"),
        rec["block"].as_str().unwrap_or("?")
    );
    let mut out = Vec::new();
    macro_rules! fail {
        ($field:expr, $what:expr $(,)?) => {
            out.push(format!("{here}: {}: {}", $field, $what))
        };
    }

    // --- inputs
    let mut inertia: [[Rational; 3]; 3] = Default::default();
    let mut inertia_f64 = [[0.0f64; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            match rational(&block["inertia"]["exact"][i][j]) {
                Ok(r) => inertia[i][j] = r,
                Err(e) => {
                    fail!(&format!("inertia.exact[{i}][{j}]"), e);
                    return out;
                }
            }
            inertia_f64[i][j] = block["inertia"]["f64"][i][j].as_f64().unwrap_or(f64::NAN);
        }
    }
    let pr = &block["principal"];
    let bits = pr["precision_bits"].as_u64();
    let ours_m = f64s(&pr["moments"], 3);
    let ours_a: Option<Vec<Vec<f64>>> = pr["axes"]
        .as_array()
        .filter(|a| a.len() == 3)
        .and_then(|a| a.iter().map(|v| f64s(v, 3)).collect());
    let (Some(bits), Some(ours_m), Some(ours_a)) = (bits, ours_m, ours_a) else {
        fail!("principal", format!("not a valid principal block: {pr}"));
        return out;
    };
    let Some(or_m) = f64s(&rec["moments"], 3) else {
        fail!("oracle moments", format!("{}", rec["moments"]));
        return out;
    };
    let mut brackets = Vec::new();
    for k in 0..3 {
        match (
            rational(&rec["brackets"][k][0]),
            rational(&rec["brackets"][k][1]),
        ) {
            (Ok(lo), Ok(hi)) if lo <= hi => brackets.push((lo, hi)),
            _ => {
                fail!(
                    &format!("oracle brackets[{k}]"),
                    format!("{}", rec["brackets"][k]),
                );
                return out;
            }
        }
    }
    let repeated: [bool; 3] = match rec["repeated"].as_str() {
        Some("none") => [false; 3],
        Some("12") => [true, true, false],
        Some("23") => [false, true, true],
        Some("123") => [true; 3],
        _ => {
            fail!("oracle repeated", format!("{}", rec["repeated"]));
            return out;
        }
    };
    stats.blocks += 1;
    stats.moments += 3;
    if repeated.contains(&true) {
        stats.repeated_blocks += 1;
    }

    // --- the oracle's brackets, re-proven on golden/exact's inertia
    let poly = characteristic(&inertia);
    for (k, (lo, hi)) in brackets.iter().enumerate() {
        let field = format!("brackets[{k}]");
        let (rl, rh) = (round_f64(lo), round_f64(hi));
        if rl != Some(or_m[k]) || rh != Some(or_m[k]) {
            fail!(
                &field,
                format!("ends round to {rl:?} and {rh:?}, oracle moment {}", or_m[k]),
            );
        }
        let [pl, dpl, ddpl] = poly_at(&poly, lo);
        if lo == hi {
            let mult_ok = match rec["repeated"].as_str() {
                Some("123") => dpl == 0 && ddpl == 0,
                _ if repeated[k] => dpl == 0,
                _ => true,
            };
            if pl != 0 || !mult_ok {
                fail!(
                    &field,
                    format!("{lo} is not an eigenvalue of this multiplicity"),
                );
            }
        } else {
            let ph = poly_at(&poly, hi)[0].clone();
            if pl.cmp0() as i32 * ph.cmp0() as i32 >= 0 || repeated[k] {
                fail!(
                    &field,
                    format!("det(x Id - inertia) does not change sign on [{lo}, {hi}]"),
                );
            }
        }
    }
    for k in 0..2 {
        let (ok, what) = if repeated[k] && repeated[k + 1] {
            (
                brackets[k] == brackets[k + 1],
                "equal (repeated eigenvalue)",
            )
        } else {
            // two proper brackets may share an end: it is no eigenvalue (strict sign changes)
            let (b, c) = (&brackets[k], &brackets[k + 1]);
            let proper = b.0 != b.1 && c.0 != c.1;
            (
                b.1 < c.0 || (proper && b.1 == c.0),
                "disjoint and ascending",
            )
        };
        if !ok {
            fail!(&format!("brackets[{k}..{}]", k + 2), format!("not {what}"));
        }
    }

    // --- moments
    for k in 0..3 {
        if ours_m[k].to_bits() != or_m[k].to_bits() {
            fail!(
                &format!("moments[{k}]"),
                format!("polyoracle {:e}, oracle {:e}", ours_m[k], or_m[k]),
            );
        }
    }

    // --- axes
    let scale = inertia_f64
        .iter()
        .flatten()
        .map(|x| x * x)
        .sum::<f64>()
        .sqrt();
    for (k, a) in ours_a.iter().enumerate() {
        let field = format!("axes[{k}]");
        if sign_rule(a)
            .iter()
            .zip(a)
            .any(|(x, y)| x.to_bits() != y.to_bits())
        {
            fail!(
                &field,
                format!("{a:?}: first non-zero component not positive, or a negative zero"),
            );
        }
        for (l, b) in ours_a.iter().enumerate().skip(k) {
            let want = if k == l { 1.0 } else { 0.0 };
            if (dot(a, b) - want).abs() > 1e-15 {
                fail!(
                    &format!("axes[{k}].axes[{l}]"),
                    format!("{:e}, not orthonormal", dot(a, b)),
                );
            }
        }
    }
    let axes_certified = rec["axes_certified"].as_array();
    for k in 0..3 {
        let field = format!("axes[{k}]");
        let a = &ours_a[k];
        let o = &rec["axes"][k];
        if repeated[k] {
            if !o.is_null() {
                fail!(&field, format!("oracle: axis of a repeated moment {o}"));
            }
            let ia: Vec<f64> = (0..3).map(|i| dot(&inertia_f64[i], a)).collect();
            let res = norm(&[
                ia[0] - ours_m[k] * a[0],
                ia[1] - ours_m[k] * a[1],
                ia[2] - ours_m[k] * a[2],
            ]);
            if res.is_nan() || res > 1e-14 * scale {
                fail!(
                    &field,
                    format!("{a:?}: |I a - m a| = {res:e}, not an eigenvector (|I| = {scale:e})"),
                );
            }
            stats.repeated_axes += 1;
            continue;
        }
        let (Some(o), Some(cert)) = (
            f64s(o, 3),
            axes_certified
                .and_then(|c| c.get(k))
                .and_then(Value::as_bool),
        ) else {
            fail!(&field, format!("oracle: no axis for a simple moment: {o}"),);
            continue;
        };
        stats.simple_axes += 1;
        let gap = positive_gap(&poly, &brackets, k);
        if gap < stats.smallest_relative_gap.0 * scale {
            stats.smallest_relative_gap = (gap / scale, format!("{here}: {field}"));
        }
        let bound = JACOBI_FACTOR * 2f64.powi(-(bits.min(1000) as i32)) * scale / gap;
        if cert {
            let mut z = a.clone();
            let mut noise = Vec::new();
            for i in 0..3 {
                if ALLOW_NOISE.with(|c| c.get())
                    && o[i] == 0.0
                    && z[i] != 0.0
                    && z[i].abs() <= bound
                {
                    noise.push(format!("[{i}] {:e}", z[i]));
                    z[i] = 0.0;
                }
            }
            let z2 = sign_rule(&z);
            let flipped = z2 != z;
            let same = |u: &[f64]| u.iter().zip(&o).all(|(x, y)| x.to_bits() == y.to_bits());
            if same(&z2) {
                if noise.is_empty() {
                    stats.certified_bit_equal += 1;
                } else {
                    stats.certified_noise.push(format!(
                        "{here}: {field}: noise {} (bound {bound:e}){}",
                        noise.join(", "),
                        if flipped {
                            "; sign rule flipped by it"
                        } else {
                            ""
                        }
                    ));
                    stats.sign_flipped_by_noise += usize::from(flipped);
                }
            } else {
                for i in 0..3 {
                    if z2[i].to_bits() != o[i].to_bits() {
                        fail!(
                            &format!("{field}[{i}]"),
                            format!(
                                "polyoracle {:e}, oracle {:e} (certified; axis {a:?})",
                                a[i], o[i]
                            ),
                        );
                    }
                }
            }
        } else {
            stats.uncertified += 1;
            let limit = bound + 8.0 * f64::EPSILON;
            let angle = sine(a, &o);
            let first_small = |u: &[f64]| {
                u.iter()
                    .find(|x| **x != 0.0)
                    .is_some_and(|x| x.abs() <= limit)
            };
            if angle.is_nan() || angle > limit {
                fail!(
                    &field,
                    format!(
                        "polyoracle {a:?}, oracle {o:?} (uncertified): angle {angle:e} > bound {limit:e}"
                    ),
                );
            } else if dot(a, &o) < 0.0 && !first_small(a) && !first_small(&o) {
                fail!(
                    &field,
                    format!("polyoracle {a:?}, oracle {o:?} (uncertified): opposite signs"),
                );
            }
            if angle / limit > stats.worst_uncertified.0 {
                stats.worst_uncertified = (
                    angle / limit,
                    format!("{here}: {field}: angle {angle:e}, bound {limit:e}"),
                );
            }
        }
    }
    out
}

/// Every block holding an exact inertia, with its path (`polyhedron`, `pieces[2]`, `a.b`), in
/// document order: the walk of principal.py.
fn blocks<'a>(v: &'a Value, path: String, out: &mut Vec<(String, &'a Value)>) {
    match v {
        Value::Object(m) => {
            if m.get("inertia").is_some_and(|i| i.get("exact").is_some()) {
                out.push((path, v));
                return;
            }
            for (k, x) in m {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                blocks(x, p, out);
            }
        }
        Value::Array(a) => {
            for (k, x) in a.iter().enumerate() {
                blocks(x, format!("{path}[{k}]"), out);
            }
        }
        _ => {}
    }
}

/// The blocks of every result of a golden/exact file, as ((id, path), block).
fn file_blocks(file: &Value) -> Vec<((String, String), &Value)> {
    let mut out = Vec::new();
    for r in file["results"].as_array().into_iter().flatten() {
        let id = r["id"].as_str().unwrap_or("").to_string();
        let mut b = Vec::new();
        if let Value::Object(m) = r {
            for (k, v) in m {
                blocks(v, k.clone(), &mut b);
            }
        }
        out.extend(b.into_iter().map(|(p, v)| ((id.clone(), p), v)));
    }
    out
}

/// The names of the golden/exact files (sorted).
fn exact_names() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(golden("exact"))
        .expect("golden/exact")
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "json").then(|| p.file_stem()?.to_str().map(String::from))?
        })
        .collect();
    names.sort();
    names
}

/// Every mismatch between golden/exact (all files) and the oracle file, and what was compared.
fn compare_all(oracle: &Value) -> (Vec<String>, Stats) {
    let mut out = Vec::new();
    let mut stats = Stats::default();
    if oracle["format"] != "polyoracle-oracle/1" || oracle["op"] != "principal" {
        out.push(format!(
            "oracle file: format {} op {}",
            oracle["format"], oracle["op"]
        ));
    }
    let mut by_file: BTreeMap<String, Vec<&Value>> = BTreeMap::new();
    for r in oracle["results"].as_array().into_iter().flatten() {
        let f = r["file"].as_str().unwrap_or("?").to_string();
        by_file.entry(f).or_default().push(r);
    }
    let names = exact_names();
    for f in by_file.keys().filter(|f| !names.contains(f)) {
        out.push(format!("file {f}: in the oracle, not in golden/exact"));
    }
    for name in &names {
        let exact = exact_file(name);
        let ours = file_blocks(&exact);
        let recs = by_file.get(name).cloned().unwrap_or_default();
        let keys: Vec<(String, String)> = recs
            .iter()
            .map(|r| {
                (
                    r["id"].as_str().unwrap_or("?").to_string(),
                    r["block"].as_str().unwrap_or("?").to_string(),
                )
            })
            .collect();
        let ours_keys: Vec<&(String, String)> = ours.iter().map(|(k, _)| k).collect();
        let index: BTreeMap<&(String, String), &Value> =
            ours.iter().map(|(k, v)| (k, *v)).collect();
        for (key, rec) in keys.iter().zip(&recs) {
            match index.get(key) {
                Some(b) => out.extend(compare_block(rec, b, &mut stats)),
                None => out.push(format!(
                    "file {name}, case {}, block {}: in the oracle, not in golden/exact",
                    key.0, key.1
                )),
            }
        }
        for key in ours_keys.iter().filter(|k| !keys.contains(k)) {
            out.push(format!(
                "file {name}, case {}, block {}: in golden/exact, not in the oracle",
                key.0, key.1
            ));
        }
        if keys.iter().collect::<Vec<_>>() != ours_keys && out.is_empty() {
            out.push(format!(
                "file {name}: oracle records not in golden/exact's document order"
            ));
        }
    }
    (out, stats)
}

#[test]
fn principal_moments_and_axes_agree_with_the_independent_oracle() {
    let oracle = oracle_file();
    let (diff, stats) = compare_all(&oracle);
    assert!(
        diff.is_empty(),
        "{} mismatch(es) between golden/exact and golden/oracle/principal.json:\n{}",
        diff.len(),
        diff.join("\n")
    );
    println!(
        "{} blocks, {} moments bit-equal; {} simple axes: {} certified and bit-equal, {} \
         certified and equal up to MPFR noise in exact zeros ({} of them sign-flipped by it), \
         {} uncertified (worst angle/bound {:.3e} {}); {} blocks with a repeated moment, {} of \
         their axes checked as eigenvectors; smallest relative eigen-gap of a simple moment \
         {:.3e} ({})",
        stats.blocks,
        stats.moments,
        stats.simple_axes,
        stats.certified_bit_equal,
        stats.certified_noise.len(),
        stats.sign_flipped_by_noise,
        stats.uncertified,
        stats.worst_uncertified.0,
        stats.worst_uncertified.1,
        stats.repeated_blocks,
        stats.repeated_axes,
        stats.smallest_relative_gap.0,
        stats.smallest_relative_gap.1
    );
    for n in &stats.certified_noise {
        println!("  {n}");
    }
    assert!(
        stats.blocks >= MIN_BLOCKS
            && stats.simple_axes >= MIN_SIMPLE_AXES
            && stats.repeated_blocks >= MIN_REPEATED_BLOCKS,
        "too little compared: {stats:?} (need {MIN_BLOCKS} blocks, {MIN_SIMPLE_AXES} simple \
         axes, {MIN_REPEATED_BLOCKS} repeated blocks)"
    );
    assert_eq!(
        stats.certified_bit_equal + stats.certified_noise.len() + stats.uncertified,
        stats.simple_axes
    );
}

// ---------------------------------------------------------------------------------------------
// perturbations

/// The first oracle record of `file` accepted by `pick`, and golden/exact's block for it.
fn record(file: &str, pick: impl Fn(&Value) -> bool) -> (Value, Value) {
    let oracle = oracle_file();
    let rec = oracle["results"]
        .as_array()
        .expect("results")
        .iter()
        .find(|r| r["file"] == file && pick(r))
        .expect("a record to perturb")
        .clone();
    let exact = exact_file(file);
    let key = (
        rec["id"].as_str().unwrap().to_string(),
        rec["block"].as_str().unwrap().to_string(),
    );
    let block = file_blocks(&exact)
        .into_iter()
        .find(|(k, _)| *k == key)
        .expect("the block in golden/exact")
        .1
        .clone();
    (rec, block)
}

/// The comparison of the record and block after `plant` changed polyoracle's `principal`
/// (or, with `in_oracle`, the oracle record); it must be clean before, and report `field` after.
fn assert_caught(
    (rec, block): (Value, Value),
    in_oracle: bool,
    field: &str,
    plant: impl FnOnce(&mut Value),
) {
    let before = compare_block(&rec, &block, &mut Stats::default());
    assert!(before.is_empty(), "not clean before the change: {before:?}");
    let (mut rec, mut block) = (rec, block);
    if in_oracle {
        plant(&mut rec);
    } else {
        plant(&mut block["principal"]);
    }
    let after = compare_block(&rec, &block, &mut Stats::default());
    assert!(
        after.iter().any(|m| m.contains(&format!(": {field}"))),
        "the planted change in {field} was not reported: {after:?}"
    );
}

fn simple_certified(r: &Value) -> bool {
    r["repeated"] == "none" && r["axes_certified"] == serde_json::json!([true, true, true])
}

fn ulp_up(v: &Value) -> Value {
    let x = v.as_f64().unwrap();
    serde_json::json!(f64::from_bits(x.to_bits() + 1))
}

#[test]
fn a_one_ulp_change_in_a_moment_is_caught() {
    assert_caught(record("mass", simple_certified), false, "moments[1]", |p| {
        p["moments"][1] = ulp_up(&p["moments"][1]);
    });
}

#[test]
fn a_swapped_pair_of_moments_is_caught() {
    assert_caught(record("hull", simple_certified), false, "moments[0]", |p| {
        let m = p["moments"].as_array_mut().unwrap();
        assert_ne!(m[0], m[1]);
        m.swap(0, 1);
    });
}

#[test]
fn a_flipped_axis_sign_is_caught() {
    assert_caught(record("voronoi", simple_certified), false, "axes[2]", |p| {
        let a = p["axes"][2].as_array_mut().unwrap();
        for x in a.iter_mut() {
            *x = serde_json::json!(-x.as_f64().unwrap());
        }
    });
}

#[test]
fn an_axis_component_off_by_one_ulp_is_caught() {
    let pick = |r: &Value| simple_certified(r) && r["axes"][0][1].as_f64() != Some(0.0);
    assert_caught(record("split", pick), false, "axes[0][1]", |p| {
        p["axes"][0][1] = ulp_up(&p["axes"][0][1]);
    });
}

#[test]
fn a_bracket_that_misses_the_eigenvalue_is_caught() {
    // both ends still round to the moment, but the eigenvalue is not between them
    let pick = |r: &Value| simple_certified(r) && r["file"] == "grain";
    assert_caught(record("grain", pick), true, "brackets[1]", |r| {
        let hi = rational(&r["brackets"][1][1]).unwrap();
        let lo = rational(&r["brackets"][1][0]).unwrap();
        let w = Rational::from(&hi - &lo);
        let shifted = Rational::from(&hi + &w);
        r["brackets"][1][0] = serde_json::json!(format!("{}/{}", hi.numer(), hi.denom()));
        r["brackets"][1][1] = serde_json::json!(format!("{}/{}", shifted.numer(), shifted.denom()));
    });
}

#[test]
fn noise_in_an_exactly_zero_component_is_caught() {
    // clip-tetra's smallest moment has the axis (0, 1, -1)/sqrt 2 exactly; polyoracle writes the
    // exact 0 (it once wrote MPFR noise, 7.6e-78): noise of that size is caught, and so is 1e-20
    // even where noise within the Jacobi bound is admitted
    let pick = |r: &Value| r["id"] == "clip-tetra" && r["block"] == "below";
    let (rec, block) = record("clip", pick);
    assert_eq!(rec["axes"][0][0].as_f64(), Some(0.0));
    let mut stats = Stats::default();
    assert!(compare_block(&rec, &block, &mut stats).is_empty());
    assert_eq!(stats.certified_noise.len(), 0, "{stats:?}");
    assert_caught((rec.clone(), block.clone()), false, "axes[0][0]", |p| {
        p["axes"][0][0] = serde_json::json!(7.564830845819344e-78);
    });
    ALLOW_NOISE.with(|c| c.set(true));
    assert_caught((rec, block), false, "axes[0][0]", |p| {
        p["axes"][0][0] = serde_json::json!(1e-20);
    });
    ALLOW_NOISE.with(|c| c.set(false));
}

#[test]
fn an_uncertified_axis_is_held_to_the_gap_bound() {
    let (mut rec, block) = record("halfspaces", simple_certified);
    rec["axes_certified"][2] = serde_json::json!(false);
    let mut stats = Stats::default();
    assert!(compare_block(&rec, &block, &mut stats).is_empty());
    assert_eq!(stats.uncertified, 1);
    assert_caught((rec, block), false, "axes[2]", |p| {
        // a rotation by about 1e-9 in the plane of axes 1 and 2
        let a1: Vec<f64> = f64s(&p["axes"][1], 3).unwrap();
        let a2: Vec<f64> = f64s(&p["axes"][2], 3).unwrap();
        let v: Vec<f64> = (0..3).map(|i| a2[i] + 1e-9 * a1[i]).collect();
        p["axes"][2] = serde_json::json!(v);
    });
}

#[test]
fn a_repeated_moment_axis_that_is_no_eigenvector_is_caught() {
    let pick = |r: &Value| r["repeated"] == "12";
    assert_caught(record("split", pick), false, "axes[0]", |p| {
        // a unit vector, but mixing the double eigenspace with the simple axis
        let a0 = f64s(&p["axes"][0], 3).unwrap();
        let a2 = f64s(&p["axes"][2], 3).unwrap();
        let (c, s) = (0.6, 0.8);
        let v: Vec<f64> = (0..3).map(|i| c * a0[i] + s * a2[i]).collect();
        p["axes"][0] = serde_json::json!(v);
    });
}

#[test]
fn a_missing_oracle_record_is_caught() {
    let mut oracle = oracle_file();
    let gone = oracle["results"].as_array_mut().unwrap().remove(7);
    let (diff, _) = compare_all(&oracle);
    let want = format!(
        "file {}, case {}, block {}: in golden/exact, not in the oracle",
        gone["file"].as_str().unwrap(),
        gone["id"].as_str().unwrap(),
        gone["block"].as_str().unwrap()
    );
    assert_eq!(diff, [want]);
}
