//! YADE's Polyhedra contacts on the contacts of the paper's oedometric test at peak load: what
//! YADE achieves there, per category, on a new contact (step 1) and on an existing one (step 2).
//!
//! Reads `golden/exact/paper_peak.json` (ours, `polyoracle golden`; checked against CGAL and the
//! Python oracle elsewhere) and `golden/yade/paper_peak.json` (YADE 2023.02a on the same 220
//! cases, written by `scripts/yade/run` with `scripts/yade/contact.py`, exactly as
//! `golden/yade/contact.json` and in its format; `golden/yade/README.md`). The cases are the
//! overlaps of the state at the peak that test an engine hardest (`polyoracle contact-cases`),
//! with ids `paper-peak-CATEGORY-NNN`: `smallest` (V_I from 1.5e-15 m^3), `most_faces`,
//! `ill_conditioned` (close covariance eigenvalues) and `pieces` (of crushed grains). The
//! vertices are exact rationals of up to about 300 digits; YADE got their correctly rounded f64.
//! Each pair was stepped twice in YADE without moving: step 1 is its first evaluation of a new
//! contact (the interior point of its dual-space intersection is ill-conditioned, README), step
//! 2 the same configuration as an existing contact.
//!
//! Errors, where both have a contact: relative volume error |V_yade - V| / V; contact point
//! distance / min(V_A, V_B)^(1/3) (YADE's grain volumes); the angle between the normals (rad),
//! as lines where YADE's orientation convention (from the contact point towards B's centroid)
//! flips ours; relative normal force error |F_yade - F| / |F| with the same orientation. Per
//! category this asserts, on step 2, a bound on every case's errors, and on step 1 a bound on the
//! median of the volume, point and angle errors (the worst first evaluations are far off, below,
//! and are reported in `golden/yade/REPORT.md`, not bounded).
//!
//! Every bound is about ten times (10 to 23 times) the largest value over ten runs of YADE on
//! these cases: the checked-in one and nine under other heap layouts (another directory, glibc
//! malloc tunables, address randomisation, the `yade` launcher), which change YADE's step 1 a lot
//! and its step 2 in the last digits (README, "Reproducibility"). So the same bounds,
//! `golden/yade/tolerances.json` (`paper_peak`, per category, with the measurements), are also
//! the fallback check of a fresh run under another layout (`scripts/yade/peak_report.py`,
//! `scripts/yade/run --check`); this test reads the checked-in file and also names its missed
//! contacts and pins its counts, so that it cannot pass on fewer cases. The perturbation tests at
//! the end plant one error of each kind and check that it is caught. A missing input file fails
//! the test.

use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::{LazyLock, OnceLock};
mod common;
use common::tolerances::{members, value};
use common::{V3, arr, cross, dot, golden, norm, num, read_json, sub, vec3};

/// Largest errors allowed on step 2 (existing contact), for every compared case of a category.
#[derive(Clone, Copy)]
struct Step2 {
    /// |V_yade - V| / V
    volume: f64,
    /// contact point distance / min(V_A, V_B)^(1/3)
    point: f64,
    /// normal angle, rad
    angle: f64,
    /// |F_yade - F| / |F|
    force: f64,
}

/// Largest medians allowed on step 1 (new contact), over a category's compared cases.
#[derive(Clone, Copy)]
struct Step1Median {
    volume: f64,
    point: f64,
    angle: f64,
}

struct Category {
    /// Its name in golden/yade/tolerances.json, `paper_peak.categories`.
    name: &'static str,
    /// Cases of the category in the case file, all exact overlaps.
    cases: usize,
    /// Cases where YADE has a contact on each step in the checked-in run (and so normals and
    /// forces compared: every exact normal here is a fitted plane without faces of origin `AB`).
    compared: usize,
    step2: Step2,
    step1_median: Step1Median,
}

/// Per category, in the order of golden/yade/tolerances.json: its name, its number of cases and
/// of cases compared on each step in the checked-in run (`Category::cases`, `compared`).
const PINNED: [(&str, usize, usize); 4] = [
    ("smallest", 60, 60),
    ("most_faces", 50, 49),
    ("ill_conditioned", 50, 48),
    ("pieces", 60, 60),
];

/// The categories: the bounds of golden/yade/tolerances.json (`paper_peak.categories`, with what
/// YADE achieves on them) and the counts of [`PINNED`].
fn categories() -> &'static [Category] {
    static CATEGORIES: OnceLock<Vec<Category>> = OnceLock::new();
    CATEGORIES.get_or_init(|| {
        let cats = members(&["paper_peak", "categories"]);
        let names: Vec<&str> = cats.iter().map(|(n, _)| *n).collect();
        let pinned: Vec<&str> = PINNED.iter().map(|p| p.0).collect();
        assert_eq!(
            names, pinned,
            "the categories of golden/yade/tolerances.json are not those pinned here"
        );
        PINNED
            .iter()
            .map(|&(name, cases, compared)| {
                let b =
                    |step: &str, what: &str| value(&["paper_peak", "categories", name, step, what]);
                Category {
                    name,
                    cases,
                    compared,
                    step2: Step2 {
                        volume: b("step2", "volume"),
                        point: b("step2", "point"),
                        angle: b("step2", "angle"),
                        force: b("step2", "force"),
                    },
                    step1_median: Step1Median {
                        volume: b("step1_median", "volume"),
                        point: b("step1_median", "point"),
                        angle: b("step1_median", "angle"),
                    },
                }
            })
            .collect()
    })
}

/// The overlaps YADE never established in the checked-in run (no contact on step 1, so step 2
/// was again a first evaluation), exactly these; they are also its only step-1 misses. Large
/// contacts, not cutoffs: V_I = 3.2e-7, 6.5e-7 and 5.3e-8 m^3, 4 %, 6 % and 0.6 % of the
/// grains. Over the ten runs measured for the bounds the first is missed in all, the second in
/// nine, the third in three: 1 to 3 misses (the fallback check allows 8).
const NEVER_ESTABLISHED: [&str; 3] = [
    "paper-peak-most_faces-034",
    "paper-peak-ill_conditioned-033",
    "paper-peak-ill_conditioned-037",
];

/// YADE gives no geometry to an intersection with V <= this (m^3).
static YADE_V_MIN: LazyLock<f64> = LazyLock::new(|| value(&["yade", "v_min"]));
/// An exact V this close (relative) to the smaller grain volume is a containment, where YADE
/// gives no geometry.
static CONTAINMENT_REL: LazyLock<f64> = LazyLock::new(|| value(&["yade", "containment_rel"]));

/// What the comparison needs of an exact result.
struct Exact {
    overlap: bool,
    volume: f64,
    contact_point: V3,
    normal: V3,
    /// a fitted normal (status `ok`) and no face of P_I of origin `AB`
    normal_compared: bool,
    force: Option<V3>,
}

fn exact_results(doc: &Value) -> BTreeMap<String, Exact> {
    assert_eq!(doc["format"], "polyoracle-results/1");
    let mut out = BTreeMap::new();
    for r in arr(&doc["results"], "exact results") {
        if r["op"] != "contact" {
            continue;
        }
        let id = r["id"].as_str().expect("exact id").to_string();
        let e = if r["status"] == "overlap" {
            let coplanar = arr(&r["intersection"]["faces"], &id)
                .iter()
                .any(|f| f["origin"] == "AB");
            Exact {
                overlap: true,
                volume: num(&r["intersection"]["volume"]["f64"], &id),
                contact_point: vec3(&r["contact_point"]["f64"], &id),
                normal: vec3(&r["normal"]["f64"], &id),
                normal_compared: r["normal"]["status"] == "ok" && !coplanar,
                force: r.get("normal_force").map(|f| vec3(&f["f64"], &id)),
            }
        } else {
            Exact {
                overlap: false,
                volume: 0.0,
                contact_point: [0.0; 3],
                normal: [0.0; 3],
                normal_compared: false,
                force: None,
            }
        };
        out.insert(id, e);
    }
    out
}

/// The exact results by id and YADE's file.
type Inputs = (BTreeMap<String, Exact>, Value);

/// The checked-in files, read once for all the tests of this file.
fn inputs() -> &'static Inputs {
    static INPUTS: OnceLock<Inputs> = OnceLock::new();
    INPUTS.get_or_init(|| {
        let exact = read_json(
            &golden("exact/paper_peak.json"),
            "`cargo run --release -- golden`",
        );
        let yade = read_json(
            &golden("yade/paper_peak.json"),
            "scripts/yade/run (needs YADE: apt-get install yade)",
        );
        (exact_results(&exact), yade)
    })
}

fn neg(a: V3) -> V3 {
    [-a[0], -a[1], -a[2]]
}

/// Angle between two vectors (rad), accurate also for tiny angles.
fn angle(a: V3, b: V3) -> f64 {
    norm(cross(a, b)).atan2(dot(a, b))
}

fn flag(step: &Value, key: &str) -> bool {
    step[key].as_bool().unwrap_or(false)
}

/// YADE's errors on one step where both have a contact.
struct Errors {
    volume: f64,
    point: f64,
    /// where the normal is compared
    angle: Option<f64>,
    force: Option<f64>,
}

#[derive(Default)]
struct StepOutcome {
    compared: Vec<(String, Errors)>,
    missed: Vec<String>,
}

#[derive(Default)]
struct CategoryOutcome {
    cases: usize,
    steps: [StepOutcome; 2],
}

struct Outcome {
    categories: BTreeMap<&'static str, CategoryOutcome>,
    /// everything beyond a bound or unexplained, one line each, naming the case or category
    failures: Vec<String>,
    never_established: BTreeSet<String>,
    step1_missed: BTreeSet<String>,
}

fn category_of(id: &str) -> Option<&'static Category> {
    let rest = id.strip_prefix("paper-peak-")?;
    let (name, num) = rest.rsplit_once('-')?;
    if num.is_empty() || !num.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    categories().iter().find(|c| c.name == name)
}

/// Errors of YADE's step `s` against the exact contact `ex`; an orientation of the normal that
/// YADE's convention does not explain is a failure.
fn errors(id: &str, ex: &Exact, y: &Value, s: &Value, failures: &mut Vec<String>) -> Errors {
    let va = num(&y["grains"]["a"]["volume"], "V_A");
    let vb = num(&y["grains"]["b"]["volume"], "V_B");
    let size = va.min(vb).cbrt();
    let vy = num(&s["penetration_volume"], "YADE V");
    let xc = vec3(&s["contact_point"], "YADE contact point");
    let mut e = Errors {
        volume: (vy - ex.volume).abs() / ex.volume,
        point: norm(sub(xc, ex.contact_point)) / size,
        angle: None,
        force: None,
    };
    if ex.normal_compared {
        let ny = vec3(&s["normal"], "YADE normal");
        let (mut n, mut f) = (ex.normal, ex.force);
        if dot(ny, n) < 0.0 {
            // YADE orients the normal from the contact point towards B's centroid, we from A's
            // centroid to B's: explained when YADE's rule flips our normal.
            let cb = vec3(&y["grains"]["b"]["centroid"], "YADE c_B");
            if dot(n, sub(cb, xc)) < 0.0 {
                n = neg(n);
                f = f.map(neg);
            } else {
                failures.push(format!(
                    "{id}: normal oriented against ours, not by YADE's convention: ours {n:?}, \
                     YADE {ny:?}"
                ));
            }
        }
        e.angle = Some(angle(ny, n));
        e.force = f.map(|f| {
            let fy = vec3(&s["normal_force"], "YADE normal force");
            norm(sub(fy, f)) / norm(f)
        });
    }
    e
}

/// Median (nearest rank, the lower middle for an even count) of the values present.
fn median(vals: impl Iterator<Item = f64>) -> Option<f64> {
    let mut v: Vec<f64> = vals.collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(v[v.len().div_ceil(2) - 1])
}

/// The comparison: per-category errors and every failure of the bounds above. The counts and
/// named sets are asserted by the caller.
fn evaluate(exact: &BTreeMap<String, Exact>, yade: &Value) -> Outcome {
    assert_eq!(yade["format"], "polyoracle-yade-contact/1");
    let mut out = Outcome {
        categories: categories()
            .iter()
            .map(|c| (c.name, CategoryOutcome::default()))
            .collect(),
        failures: Vec::new(),
        never_established: BTreeSet::new(),
        step1_missed: BTreeSet::new(),
    };
    let ycases = arr(&yade["cases"], "yade cases");
    let yids: BTreeSet<&str> = ycases
        .iter()
        .map(|c| c["id"].as_str().expect("yade case id"))
        .collect();
    for id in exact.keys() {
        if !yids.contains(id.as_str()) {
            out.failures.push(format!(
                "{id}: in golden/exact/paper_peak.json, not in the YADE file"
            ));
        }
    }
    for y in ycases {
        let id = y["id"].as_str().expect("yade case id");
        let Some(ex) = exact.get(id) else {
            out.failures
                .push(format!("{id}: in the YADE file, not an exact result"));
            continue;
        };
        let Some(cat) = category_of(id) else {
            out.failures.push(format!("{id}: not of a known category"));
            continue;
        };
        let co = out.categories.get_mut(cat.name).expect("category");
        co.cases += 1;
        let steps = arr(&y["steps"], id);
        assert!(steps.len() >= 2, "case {id}: fewer than 2 YADE steps");
        if !ex.overlap {
            out.failures.push(format!(
                "{id}: the exact result is not an overlap (YADE: contact on step 2 {})",
                flag(&steps[1], "active")
            ));
            continue;
        }
        if let Some(e) = y.get("yade_error") {
            out.failures.push(format!(
                "{id}: YADE could not evaluate it: {}",
                e.as_str().unwrap_or("?")
            ));
            continue;
        }
        let va = num(&y["grains"]["a"]["volume"], "V_A");
        let vb = num(&y["grains"]["b"]["volume"], "V_B");
        let cutoff = ex.volume <= *YADE_V_MIN || ex.volume >= (1.0 - *CONTAINMENT_REL) * va.min(vb);
        for (k, s) in steps.iter().take(2).enumerate() {
            if flag(s, "active") {
                // An orientation against ours fails on step 2 only: step 1's normals come from the
                // ill-conditioned first evaluation (up to 0.22 rad off) and are judged by their
                // median error alone.
                let mut ignored = Vec::new();
                let failures = if k == 1 {
                    &mut out.failures
                } else {
                    &mut ignored
                };
                let e = errors(id, ex, y, s, failures);
                co.steps[k].compared.push((id.to_string(), e));
                continue;
            }
            co.steps[k].missed.push(id.to_string());
            if cutoff {
                continue;
            }
            if k == 0 {
                out.step1_missed.insert(id.to_string());
            } else if out.step1_missed.contains(id) {
                out.never_established.insert(id.to_string());
            } else {
                out.failures.push(format!(
                    "{id}: V = {:e}: YADE had a contact on step 1 and none on step 2",
                    ex.volume
                ));
            }
        }
    }
    for cat in categories() {
        let co = &out.categories[cat.name];
        let b = cat.step2;
        for (id, e) in &co.steps[1].compared {
            let mut check = |what: &str, got: Option<f64>, bound: f64| {
                if let Some(g) = got.filter(|g| g.is_nan() || *g > bound) {
                    out.failures.push(format!(
                        "{id}: step 2: {what} {g:.3e} (allowed {bound:e} for {})",
                        cat.name
                    ));
                }
            };
            check("relative volume error", Some(e.volume), b.volume);
            check("contact point / size", Some(e.point), b.point);
            check("normal angle (rad)", e.angle, b.angle);
            check("relative normal force error", e.force, b.force);
        }
        let m = cat.step1_median;
        let c1 = &co.steps[0].compared;
        let medians = [
            (
                "relative volume error",
                median(c1.iter().map(|(_, e)| e.volume)),
                m.volume,
            ),
            (
                "contact point / size",
                median(c1.iter().map(|(_, e)| e.point)),
                m.point,
            ),
            (
                "normal angle (rad)",
                median(c1.iter().filter_map(|(_, e)| e.angle)),
                m.angle,
            ),
        ];
        for (what, got, bound) in medians {
            if let Some(g) = got.filter(|g| g.is_nan() || *g > bound) {
                out.failures.push(format!(
                    "{}: step 1: median {what} {g:.3e} (allowed {bound:e})",
                    cat.name
                ));
            }
        }
    }
    out
}

/// The maximum of the values present (0 for none).
fn max_of(vals: impl Iterator<Item = f64>) -> f64 {
    vals.fold(0.0, f64::max)
}

#[test]
fn yade_on_the_paper_peak_contacts_meets_the_stated_bounds() {
    let (exact, yade) = inputs();
    let out = evaluate(exact, yade);
    for cat in categories() {
        let co = &out.categories[cat.name];
        for (k, st) in co.steps.iter().enumerate() {
            let c = &st.compared;
            eprintln!(
                "yade_paper_peak: {} step {}: {} compared, {} missed; max volume {:.3e}, point \
                 {:.3e}, angle {:.3e} rad, force {:.3e}; median volume {:.3e}",
                cat.name,
                k + 1,
                c.len(),
                st.missed.len(),
                max_of(c.iter().map(|(_, e)| e.volume)),
                max_of(c.iter().map(|(_, e)| e.point)),
                max_of(c.iter().filter_map(|(_, e)| e.angle)),
                max_of(c.iter().filter_map(|(_, e)| e.force)),
                median(c.iter().map(|(_, e)| e.volume)).unwrap_or(f64::NAN),
            );
        }
    }
    assert!(
        out.failures.is_empty(),
        "{} failures:\n  {}",
        out.failures.len(),
        out.failures.join("\n  ")
    );
    let named: BTreeSet<String> = NEVER_ESTABLISHED.iter().map(|s| s.to_string()).collect();
    assert_eq!(
        out.never_established, named,
        "the overlaps YADE never established changed"
    );
    assert_eq!(
        out.step1_missed, named,
        "the overlaps without a YADE contact on step 1 changed"
    );
    for cat in categories() {
        let co = &out.categories[cat.name];
        assert_eq!(co.cases, cat.cases, "{}: number of cases", cat.name);
        for (k, st) in co.steps.iter().enumerate() {
            let normals = st
                .compared
                .iter()
                .filter(|(_, e)| e.angle.is_some())
                .count();
            let forces = st
                .compared
                .iter()
                .filter(|(_, e)| e.force.is_some())
                .count();
            assert!(
                st.compared.len() >= cat.compared
                    && normals >= cat.compared
                    && forces >= cat.compared,
                "{} step {}: only {} cases, {normals} normals and {forces} forces compared (at \
                 least {} each)",
                cat.name,
                k + 1,
                st.compared.len(),
                cat.compared
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// perturbations: each planted error must be reported, naming its case or category

/// The failures of the checked-in data with `plant` applied to YADE's file.
fn failures_with(plant: impl FnOnce(&mut Value)) -> Vec<String> {
    let (exact, yade) = inputs();
    assert!(
        evaluate(exact, yade).failures.is_empty(),
        "the unperturbed data must pass"
    );
    let mut y = yade.clone();
    plant(&mut y);
    evaluate(exact, &y).failures
}

/// The first case of `category` with a contact on both steps.
fn case_of(yade: &mut Value, category: &str) -> (String, usize) {
    let cases = yade["cases"].as_array().expect("cases");
    let k = cases
        .iter()
        .position(|c| {
            category_of(c["id"].as_str().unwrap()).is_some_and(|x| x.name == category)
                && flag(&c["steps"][0], "active")
                && flag(&c["steps"][1], "active")
        })
        .expect("a case with contacts");
    (cases[k]["id"].as_str().unwrap().to_string(), k)
}

fn assert_caught(failures: &[String], what: &str, needle: &str) {
    assert!(
        failures
            .iter()
            .any(|f| f.contains(needle) && f.contains(what)),
        "the planted {what} in {needle} was not caught: {failures:?}"
    );
}

fn set_vec(v: &mut Value, x: V3) {
    *v = serde_json::json!(x);
}

fn get_vec(v: &Value) -> V3 {
    vec3(v, "planted vector")
}

#[test]
fn perturbation_volume_error_is_caught() {
    for cat in categories() {
        let mut id = String::new();
        let f = failures_with(|y| {
            let (i, k) = case_of(y, cat.name);
            id = i;
            let s = &mut y["cases"][k]["steps"][1];
            let v = num(&s["penetration_volume"], "V");
            s["penetration_volume"] = serde_json::json!(v * (1.0 + 3.0 * cat.step2.volume));
        });
        assert_caught(&f, "relative volume error", &id);
    }
}

#[test]
fn perturbation_contact_point_shift_is_caught() {
    for cat in categories() {
        let mut id = String::new();
        let f = failures_with(|y| {
            let (i, k) = case_of(y, cat.name);
            id = i;
            let c = &mut y["cases"][k];
            let size = num(&c["grains"]["a"]["volume"], "V_A")
                .min(num(&c["grains"]["b"]["volume"], "V_B"))
                .cbrt();
            let p = get_vec(&c["steps"][1]["contact_point"]);
            let d = 3.0 * cat.step2.point * size;
            set_vec(&mut c["steps"][1]["contact_point"], [p[0] + d, p[1], p[2]]);
        });
        assert_caught(&f, "contact point", &id);
    }
}

#[test]
fn perturbation_normal_rotation_is_caught() {
    for cat in categories() {
        let mut id = String::new();
        let f = failures_with(|y| {
            let (i, k) = case_of(y, cat.name);
            id = i;
            let s = &mut y["cases"][k]["steps"][1];
            let n = get_vec(&s["normal"]);
            // turn by 3 x the bound about an axis perpendicular to n
            let t = cross(
                n,
                if n[0].abs() < 0.9 {
                    [1.0, 0.0, 0.0]
                } else {
                    [0.0, 1.0, 0.0]
                },
            );
            let t = [t[0] / norm(t), t[1] / norm(t), t[2] / norm(t)];
            let a = 3.0 * cat.step2.angle;
            let r = [0, 1, 2].map(|j| n[j] * a.cos() + t[j] * a.sin());
            set_vec(&mut s["normal"], r);
        });
        assert_caught(&f, "normal angle", &id);
    }
}

#[test]
fn perturbation_normal_force_error_is_caught() {
    for cat in categories() {
        let mut id = String::new();
        let f = failures_with(|y| {
            let (i, k) = case_of(y, cat.name);
            id = i;
            let s = &mut y["cases"][k]["steps"][1];
            let fy = get_vec(&s["normal_force"]);
            let g = 1.0 + 3.0 * cat.step2.force;
            set_vec(&mut s["normal_force"], [fy[0] * g, fy[1] * g, fy[2] * g]);
        });
        assert_caught(&f, "normal force", &id);
    }
}

#[test]
fn perturbation_unexplained_flip_is_caught() {
    let mut id = String::new();
    let f = failures_with(|y| {
        let (i, k) = case_of(y, "pieces");
        id = i;
        let s = &mut y["cases"][k]["steps"][1];
        let n = get_vec(&s["normal"]);
        set_vec(&mut s["normal"], neg(n));
    });
    // either YADE's rule does not explain the flip, or it does and the line is then wrong
    assert!(
        f.iter().any(|x| x.contains(&id)),
        "the flipped normal of {id} was not caught: {f:?}"
    );
}

#[test]
fn perturbation_step1_median_is_caught() {
    for cat in categories() {
        let f = failures_with(|y| {
            for c in y["cases"].as_array_mut().unwrap() {
                let in_cat =
                    category_of(c["id"].as_str().unwrap()).is_some_and(|x| x.name == cat.name);
                let s = &mut c["steps"][0];
                if in_cat && flag(s, "active") {
                    let v = num(&s["penetration_volume"], "V");
                    s["penetration_volume"] =
                        serde_json::json!(v * (1.0 + 3.0 * cat.step1_median.volume));
                }
            }
        });
        assert_caught(&f, "step 1: median relative volume error", cat.name);
    }
}

#[test]
fn perturbation_lost_contact_crash_and_missing_case_are_caught() {
    let mut id = String::new();
    let f = failures_with(|y| {
        let (i, k) = case_of(y, "most_faces");
        id = i;
        y["cases"][k]["steps"][1]["active"] = Value::Bool(false);
    });
    assert_caught(&f, "none on step 2", &id);

    let f = failures_with(|y| {
        let (i, k) = case_of(y, "smallest");
        id = i;
        y["cases"][k]["yade_error"] = Value::String("YADE crashed (planted)".into());
    });
    assert_caught(&f, "could not evaluate", &id);

    let f = failures_with(|y| {
        let (i, k) = case_of(y, "ill_conditioned");
        id = i;
        y["cases"].as_array_mut().unwrap().remove(k);
    });
    assert_caught(&f, "not in the YADE file", &id);
}

#[test]
fn perturbation_a_new_miss_changes_the_named_set() {
    let (exact, yade) = inputs();
    let mut y = yade.clone();
    let (id, k) = case_of(&mut y, "smallest");
    for s in 0..2 {
        y["cases"][k]["steps"][s]["active"] = Value::Bool(false);
    }
    let out = evaluate(exact, &y);
    assert!(
        out.never_established.contains(&id)
            && out.never_established.len() == NEVER_ESTABLISHED.len() + 1,
        "a planted never-established {id} is not seen: {:?}",
        out.never_established
    );
}
