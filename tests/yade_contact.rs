//! YADE's Polyhedra contacts agree with polyoracle's exact ones on the second step of a contact,
//! within error models of YADE's double-precision constructions.
//!
//! Reads `golden/exact/contact.json` (ours, `polyoracle golden`) and `golden/yade/contact.json`
//! (YADE 2023.02a on the same cases, `scripts/yade/run`; format and models in
//! `golden/yade/README.md`, figures in `golden/yade/REPORT.md`). Each pair was stepped twice in
//! YADE without moving. Step 1, YADE's first evaluation of a new contact, is known to be off (an
//! ill-conditioned interior point) and is only reported. Step 2 re-evaluates the same
//! configuration as an existing contact and is checked here for every case where we report
//! `overlap`: YADE has a contact (or a named reason not to), its volume and contact point agree,
//! and where our normal is well determined (status `ok`, no face lying in planes of both grains)
//! its normal and normal force agree, the normal up to YADE's orientation convention.
//!
//! The same classification is in `scripts/yade/report.py` (`step2_verdict`). The bounds both
//! apply are in `golden/yade/tolerances.json` (`contact`, `yade`), with their units and reasons;
//! the counts and named sets of the checked-in run are pinned here. A missing input file fails
//! the test: the comparison is never skipped.

use serde_json::Value;
use std::collections::BTreeMap;
use std::sync::LazyLock;
mod common;
use common::tolerances::value;
use common::{V3, arr, cross, dot, golden, norm, num, read_json, sub, vec3};

/// Relative volume error allowed, in units of the model eps L A / V (L: largest coordinate of
/// P_I, A: its surface area).
static VOLUME_K: LazyLock<f64> = LazyLock::new(|| value(&["contact", "volume_k"]));
/// Normal angle allowed (rad), in units of the model eps (sum of shell-curve segment lengths)
/// L^2 / (lambda_2 - lambda_1).
static ANGLE_K: LazyLock<f64> = LazyLock::new(|| value(&["contact", "angle_k"]));
/// An angle tolerance above this (rad) does not test a normal: YADE's double precision does not
/// determine it. Such normals are not compared, and they must be exactly
/// [`UNDETERMINED_NORMALS`].
static MAX_ANGLE_TOL: LazyLock<f64> = LazyLock::new(|| value(&["contact", "max_angle_tol"]));
/// The overlaps whose normal YADE's double precision does not determine, by the model (its
/// allowed angle in the checked-in data): contact-large-rand-007 (1.5e4 rad),
/// contact-large-rand-012 (4.7e3 rad), contact-large-tetra-apex-1e-6 (3.0e4 rad). All three are
/// far from the origin, where L^2 dwarfs the curve's spread.
const UNDETERMINED_NORMALS: [&str; 3] = [
    "contact-large-rand-007",
    "contact-large-rand-012",
    "contact-large-tetra-apex-1e-6",
];
/// At least this many overlaps agree in volume, contact point and (where determined) normal and
/// force; at least this many normals and normal forces are compared. Measured: 175 agree of 221
/// overlaps (29 are YADE's cutoffs and the named cases account for the rest), 139 normals and
/// 71 normal forces compared (the checked-in file: these are its counts, not margins; the run
/// checked in before it had 176 agreeing, 28 cutoffs: YADE's containment cutoff drops a
/// coincident pair or not depending on its heap layout, golden/yade/README.md).
const MIN_AGREEING: usize = 175;
const MIN_NORMALS_COMPARED: usize = 139;
const MIN_FORCES_COMPARED: usize = 71;
/// Smallest angle tolerance (rad).
static ANGLE_FLOOR: LazyLock<f64> = LazyLock::new(|| value(&["contact", "angle_floor"]));
/// Contact point distance / min(V_A, V_B)^(1/3) allowed.
static POINT_TOL: LazyLock<f64> = LazyLock::new(|| value(&["contact", "point_tol"]));
/// A pair is "far from the origin" when L exceeds this many grain sizes.
static FAR: LazyLock<f64> = LazyLock::new(|| value(&["contact", "far"]));

/// Pairs far from the origin that disagree beyond the models, exactly these. YADE is not
/// translation invariant there: contact-large-rand-005 and -010 (coordinates ~1e3, grain size
/// ~1) are off by 4.8e-3 and 1.9e-5 in V at every step, and agree to 7e-14 and 7e-15 when both
/// grains are moved exactly to the origin.
const FAR_DISAGREEMENTS: [&str; 2] = ["contact-large-rand-005", "contact-large-rand-010"];
/// Overlaps YADE never established in the checked-in run, exactly these: no contact on step 1
/// either, so step 2 was again a first evaluation with the step-1 defect. Moving such a pair so
/// that the origin, YADE's first choice of interior point, is at the exact contact point makes
/// YADE find it (checked on 8 of the 10 with V > 1e-20: errors 0 to 9e-10); the other 2 are
/// slabs thinner than YADE's DISTANCE_LIMIT (2e-11), which has no interior point at all. (Under
/// other heap layouts the set changes with step 1: 16 in each of 4 runs; that is the fallback
/// check's business, `scripts/yade/run --check-other-layout`. This test reads the checked-in
/// file.)
const NEVER_ESTABLISHED: [&str; 15] = [
    "contact-edge-cross-f64-overlap-1e-5",
    "contact-edge-cross-rot45-f64-overlap",
    "contact-ulp-overlap-x",
    "contact-ulp-overlap-1e3",
    "contact-tiny-slab-1e-15",
    "contact-tiny-slab-f64",
    "contact-tiny-edge-cross-1e-5",
    "contact-tiny-slab-1e3",
    "contact-rand-032",
    "contact-rand-082",
    "contact-rand-093",
    "contact-rand-174",
    "contact-rand-185",
    "contact-rand-195",
    "contact-large-rand-002",
];

/// YADE gives no geometry to an intersection with V <= this (m^3).
static YADE_V_MIN: LazyLock<f64> = LazyLock::new(|| value(&["yade", "v_min"]));
/// An exact V this close (relative) to the smaller grain volume is a containment, where YADE
/// gives no geometry.
static CONTAINMENT_REL: LazyLock<f64> = LazyLock::new(|| value(&["yade", "containment_rel"]));

fn neg(a: V3) -> V3 {
    [-a[0], -a[1], -a[2]]
}

/// Angle between two vectors (rad), accurate also for tiny angles.
fn angle(a: V3, b: V3) -> f64 {
    norm(cross(a, b)).atan2(dot(a, b))
}

/// Eigenvalues of a symmetric 3x3 matrix, ascending (trigonometric method, f64).
fn sym_eigenvalues(m: [[f64; 3]; 3]) -> [f64; 3] {
    let p1 = m[0][1].powi(2) + m[0][2].powi(2) + m[1][2].powi(2);
    let q = (m[0][0] + m[1][1] + m[2][2]) / 3.0;
    let mut e = if p1 == 0.0 {
        [m[0][0], m[1][1], m[2][2]]
    } else {
        let p2 = (0..3).map(|i| (m[i][i] - q).powi(2)).sum::<f64>() + 2.0 * p1;
        let p = (p2 / 6.0).sqrt();
        let b = |i: usize, j: usize| (m[i][j] - if i == j { q } else { 0.0 }) / p;
        let det = b(0, 0) * (b(1, 1) * b(2, 2) - b(1, 2) * b(2, 1))
            - b(0, 1) * (b(1, 0) * b(2, 2) - b(1, 2) * b(2, 0))
            + b(0, 2) * (b(1, 0) * b(2, 1) - b(1, 1) * b(2, 0));
        let phi = (det / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
        let e1 = q + 2.0 * p * phi.cos();
        let e3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
        [e3, 3.0 * q - e1 - e3, e1]
    };
    e.sort_by(f64::total_cmp);
    e
}

/// What the error models need from an exact overlap.
struct Exact {
    volume: f64,
    contact_point: V3,
    normal: V3,
    normal_ok: bool,
    coplanar: bool,
    force: Option<V3>,
    /// eps L A / V
    volume_model: f64,
    /// eps (sum of segment lengths) L^2 / (lambda_2 - lambda_1), rad
    angle_model: f64,
    /// L
    coord_scale: f64,
}

fn exact_overlap(r: &Value, id: &str) -> Exact {
    let inter = &r["intersection"];
    let verts: Vec<V3> = arr(&inter["vertices"], id)
        .iter()
        .map(|v| vec3(&v["f64"], id))
        .collect();
    let l = verts
        .iter()
        .flat_map(|v| v.iter())
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let mut area = 0.0;
    let mut coplanar = false;
    for face in arr(&inter["faces"], id) {
        coplanar |= face["origin"] == "AB";
        let lp: Vec<usize> = arr(&face["loop"], id)
            .iter()
            .map(|i| i.as_u64().expect("loop index") as usize)
            .collect();
        for i in 1..lp.len() - 1 {
            let c = cross(
                sub(verts[lp[i]], verts[lp[0]]),
                sub(verts[lp[i + 1]], verts[lp[0]]),
            );
            area += norm(c) / 2.0;
        }
    }
    let volume = num(&inter["volume"]["f64"], id);
    let rows = arr(&r["covariance"]["f64"], id);
    let mut cov = [[0.0; 3]; 3];
    for (i, row) in rows.iter().enumerate() {
        cov[i] = vec3(row, id);
    }
    let lam = sym_eigenvalues(cov);
    let gap = (lam[1] - lam[0]).max(8.0 * f64::EPSILON * lam[2].abs());
    let total: f64 = arr(&r["shell_curve"]["segments"], id)
        .iter()
        .map(|s| {
            let i = s[0].as_u64().expect("segment") as usize;
            let j = s[1].as_u64().expect("segment") as usize;
            norm(sub(verts[i], verts[j]))
        })
        .sum();
    Exact {
        volume,
        contact_point: vec3(&r["contact_point"]["f64"], id),
        normal: vec3(&r["normal"]["f64"], id),
        normal_ok: r["normal"]["status"] == "ok",
        coplanar,
        force: r.get("normal_force").map(|f| vec3(&f["f64"], id)),
        volume_model: f64::EPSILON * l * area / volume,
        angle_model: if gap > 0.0 {
            f64::EPSILON * total * l * l / gap
        } else {
            f64::INFINITY
        },
        coord_scale: l,
    }
}

fn flag(step: &Value, key: &str) -> bool {
    step[key].as_bool().unwrap_or(false)
}

#[derive(Default)]
struct Maxima {
    volume_ratio: f64,
    angle_ratio: f64,
    point: f64,
}

#[test]
fn yade_agrees_with_exact_contacts_on_the_second_step() {
    let exact = read_json(
        &golden("exact/contact.json"),
        "`cargo run --release -- golden`",
    );
    let yade = read_json(
        &golden("yade/contact.json"),
        "scripts/yade/run (needs YADE: apt-get install yade)",
    );
    assert_eq!(exact["format"], "polyoracle-results/1");
    assert_eq!(yade["format"], "polyoracle-yade-contact/1");
    let ycases: BTreeMap<&str, &Value> = arr(&yade["cases"], "yade cases")
        .iter()
        .map(|c| (c["id"].as_str().expect("yade case id"), c))
        .collect();

    let mut disagreements: Vec<String> = Vec::new();
    let mut far: Vec<(String, String)> = Vec::new();
    let mut never_established: Vec<String> = Vec::new();
    let mut undetermined: Vec<String> = Vec::new();
    let (mut normals_compared, mut forces_compared) = (0usize, 0usize);
    let mut cutoffs = 0usize;
    let mut agree = 0usize;
    let mut near_max = Maxima::default();
    let mut overlaps = 0usize;
    for r in arr(&exact["results"], "exact results") {
        if r["op"] != "contact" {
            continue;
        }
        let id = r["id"].as_str().expect("exact id");
        let y = ycases.get(id).unwrap_or_else(|| {
            panic!(
                "case {id} is in golden/exact/contact.json but not in golden/yade/contact.json: \
                 run scripts/yade/run"
            )
        });
        let steps = arr(&y["steps"], id);
        assert!(
            steps.len() >= 2,
            "case {id}: YADE file has fewer than 2 steps"
        );
        let (s1, s2) = (&steps[0], &steps[1]);
        let status = r["status"].as_str().expect("status");
        if status != "overlap" {
            if flag(s2, "active") {
                disagreements.push(format!(
                    "{id}: we find {status}, YADE applies a force (V = {})",
                    s2["penetration_volume"]
                ));
            }
            continue;
        }
        overlaps += 1;
        let ex = exact_overlap(r, id);
        if let Some(e) = y.get("yade_error") {
            disagreements.push(format!(
                "{id}: YADE could not evaluate it: {}",
                e.as_str().unwrap_or("?")
            ));
            continue;
        }
        let va = num(&y["grains"]["a"]["volume"], "V_A");
        let vb = num(&y["grains"]["b"]["volume"], "V_B");
        let v = ex.volume;
        if !flag(s2, "active") {
            if v <= *YADE_V_MIN || v >= (1.0 - *CONTAINMENT_REL) * va.min(vb) {
                cutoffs += 1;
            } else if !flag(s1, "active") {
                never_established.push(id.to_string());
            } else {
                disagreements.push(format!(
                    "{id}: overlap V = {v:e}, YADE had a contact on step 1 and none on step 2"
                ));
            }
            continue;
        }
        let size = va.min(vb).cbrt();
        let is_far = ex.coord_scale > *FAR * size;
        let vy = num(&s2["penetration_volume"], "YADE V");
        let vol_ratio = (vy - v).abs() / v / ex.volume_model;
        let point = norm(sub(
            vec3(&s2["contact_point"], "YADE contact point"),
            ex.contact_point,
        )) / size;
        let mut bad = Vec::new();
        if vol_ratio > *VOLUME_K {
            bad.push(format!("volume {vy:e} vs {v:e} ({vol_ratio:.3e} x model)"));
        }
        if point > *POINT_TOL {
            bad.push(format!("contact point error {point:.3e} x size"));
        }
        let mut angle_ratio = 0.0;
        let tol = *ANGLE_K * ex.angle_model.max(*ANGLE_FLOOR);
        if ex.normal_ok && !ex.coplanar && tol > *MAX_ANGLE_TOL {
            undetermined.push(id.to_string());
        } else if ex.normal_ok && !ex.coplanar {
            normals_compared += 1;
            let ny = vec3(&s2["normal"], "YADE normal");
            let mut n = ex.normal;
            let mut f = ex.force;
            if dot(ny, n) < 0.0 {
                // YADE orients the normal towards B's centroid from the contact point, we from
                // A's centroid to B's: explained if YADE's rule flips our normal.
                let cb = vec3(&y["grains"]["b"]["centroid"], "YADE c_B");
                let xc = vec3(&s2["contact_point"], "YADE contact point");
                if dot(n, sub(cb, xc)) < 0.0 {
                    n = neg(n);
                    f = f.map(neg);
                } else {
                    bad.push(format!(
                        "normal orientation differs: ours {n:?}, YADE {ny:?}"
                    ));
                }
            }
            let ang = angle(ny, n);
            angle_ratio = ang / ex.angle_model.max(*ANGLE_FLOOR);
            if ang > tol {
                bad.push(format!(
                    "normal angle {ang:.3e} rad ({angle_ratio:.3e} x model)"
                ));
            }
            if let Some(f) = f {
                forces_compared += 1;
                let fy = vec3(&s2["normal_force"], "YADE normal force");
                let e_f = norm(sub(fy, f)) / norm(f);
                let tol_f = *VOLUME_K * ex.volume_model + tol + 4.0 * f64::EPSILON;
                if e_f > tol_f {
                    bad.push(format!(
                        "normal force error {e_f:.3e} (allowed {tol_f:.3e})"
                    ));
                }
            }
        }
        if !is_far {
            near_max.volume_ratio = near_max.volume_ratio.max(vol_ratio);
            near_max.angle_ratio = near_max.angle_ratio.max(angle_ratio);
            near_max.point = near_max.point.max(point);
        }
        if bad.is_empty() {
            agree += 1;
        } else if is_far {
            far.push((id.to_string(), bad.join("; ")));
        } else {
            disagreements.push(format!("{id}: {}", bad.join("; ")));
        }
    }
    eprintln!(
        "yade_contact: {overlaps} overlaps: {agree} agree, {cutoffs} YADE cutoffs, {} never \
         established, {} normals undetermined, {} far from the origin, {} disagreements; \
         {normals_compared} normals and {forces_compared} forces compared; near the origin the \
         maxima are volume {:.3} x model, normal {:.3} x model, contact point {:.3e} x size",
        never_established.len(),
        undetermined.len(),
        far.len(),
        disagreements.len(),
        near_max.volume_ratio,
        near_max.angle_ratio,
        near_max.point
    );
    let named = |what: &str, got: &[String], pinned: &[&str]| {
        let got: std::collections::BTreeSet<&str> = got.iter().map(String::as_str).collect();
        let pinned: std::collections::BTreeSet<&str> = pinned.iter().copied().collect();
        assert!(
            got == pinned,
            "the overlaps that {what} changed: now {got:?}, the named ones {pinned:?}"
        );
    };
    assert!(
        disagreements.is_empty(),
        "{} cases disagree on step 2:\n  {}",
        disagreements.len(),
        disagreements.join("\n  ")
    );
    named(
        "YADE never established",
        &never_established,
        &NEVER_ESTABLISHED,
    );
    named(
        "have a normal YADE does not determine",
        &undetermined,
        &UNDETERMINED_NORMALS,
    );
    let far_ids: Vec<String> = far.iter().map(|(id, _)| id.clone()).collect();
    named("disagree far from the origin", &far_ids, &FAR_DISAGREEMENTS);
    assert!(
        agree >= MIN_AGREEING,
        "only {agree} overlaps agree (at least {MIN_AGREEING})"
    );
    assert!(
        normals_compared >= MIN_NORMALS_COMPARED && forces_compared >= MIN_FORCES_COMPARED,
        "only {normals_compared} normals and {forces_compared} forces compared (at least \
         {MIN_NORMALS_COMPARED} and {MIN_FORCES_COMPARED})"
    );
}
