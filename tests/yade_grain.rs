//! YADE's Polyhedra agrees with polyoracle's exact volume, centroid and principal inertia of the
//! golden grains, within stated relative tolerances.
//!
//! Reads `golden/exact/grain.json` (ours, `polyoracle golden`) and `golden/yade/grain.json`
//! (YADE 2023.02a on the f64 vertices of the same grains, `scripts/yade/run`; format and method
//! in `golden/yade/README.md`, figures in `golden/yade/REPORT.md`). YADE builds each grain with
//! `polyhedra_utils.polyhedra(mat, v=..., fixed=True)` at density 1 and computes in double from
//! the f64 vertices, so it should agree with the correctly rounded exact values to a few units
//! of rounding. Checked for every grain: present in both files, YADE evaluated it without
//! changing its vertex or face count, and volume, centroid, principal moments and principal
//! axes (where the moment is not repeated) agree; the same grains scaled by powers of two (the
//! scale probe) agree in volume and centroid at every scale and in the moments wherever YADE
//! rotated into the principal frame (its absolute "inertia already diagonal" shortcut is allowed
//! only for small grains, where it is a known defect).
//!
//! The same checks are in `scripts/yade/grain_report.py` (`count_failures`), which
//! `scripts/yade/run --check` applies to a fresh YADE run; the tolerances of both are in
//! `golden/yade/tolerances.json` (`grain`), with the measurements they rest on. A missing input
//! file fails the test: the comparison is never skipped.

use serde_json::Value;
use std::collections::BTreeMap;
use std::sync::LazyLock;
mod common;
use common::tolerances::{count as allowed, value};
use common::{V3, arr, cross, dot, golden, norm, num, read_json, sub, vec3};

/// Relative volume error allowed, |V_yade - V| / V.
static VOLUME_TOL: LazyLock<f64> = LazyLock::new(|| value(&["grain", "volume_tol"]));
/// Centroid distance allowed, in equivalent-sphere diameters (6 V / pi)^(1/3).
static CENTROID_TOL: LazyLock<f64> = LazyLock::new(|| value(&["grain", "centroid_tol"]));
/// Principal moment error allowed, |I_k,yade - I_k| / I_3 (I_3 our largest moment).
static MOMENT_TOL: LazyLock<f64> = LazyLock::new(|| value(&["grain", "moment_tol"]));
/// Principal axis angle allowed (as lines), in units of the model eps I_3 / gap_k, gap_k the
/// distance of moment k to the nearest other moment. Axes of a repeated moment are not compared.
static AXIS_K: LazyLock<f64> = LazyLock::new(|| value(&["grain", "axis_k"]));
/// Wrong moments from YADE's "inertia already diagonal" shortcut are allowed only below this
/// equivalent-sphere diameter (m).
static SHORTCUT_DEQ_MAX: LazyLock<f64> = LazyLock::new(|| value(&["grain", "shortcut_deq_max"]));
/// Grains YADE could not evaluate (crash, unusable shape).
static MAX_NOT_EVALUATED: LazyLock<usize> =
    LazyLock::new(|| allowed(&["grain", "max_not_evaluated"]));
/// Grains whose vertex count YADE changed.
static MAX_VERTEX_COUNT_CHANGES: LazyLock<usize> =
    LazyLock::new(|| allowed(&["grain", "max_vertex_count_changes"]));
/// Grains whose face count differs from ours.
static MAX_FACE_COUNT_CHANGES: LazyLock<usize> =
    LazyLock::new(|| allowed(&["grain", "max_face_count_changes"]));

fn count(v: &Value, what: &str) -> u64 {
    v.as_u64()
        .unwrap_or_else(|| panic!("{what}: expected a count, got {v}"))
}

/// Angle between two lines (rad), accurate also for tiny angles.
fn line_angle(a: V3, b: V3) -> f64 {
    norm(cross(a, b)).atan2(dot(a, b).abs())
}

/// Our values for one grain, rounded to f64.
struct Exact {
    volume: f64,
    centroid: V3,
    moments: V3,
    axes: [V3; 3],
    faces: u64,
    /// Equivalent-sphere diameter (6 V / pi)^(1/3).
    d_eq: f64,
}

fn exact_grain(r: &Value, id: &str) -> Exact {
    let p = &r["polyhedron"];
    let volume = num(&p["volume"]["f64"], id);
    let axes = arr(&p["principal"]["axes"], id);
    assert_eq!(axes.len(), 3, "{id}: three principal axes");
    Exact {
        volume,
        centroid: vec3(&p["centroid"]["f64"], id),
        moments: vec3(&p["principal"]["moments"], id),
        axes: [vec3(&axes[0], id), vec3(&axes[1], id), vec3(&axes[2], id)],
        faces: arr(&p["faces"], id).len() as u64,
        d_eq: (6.0 * volume / std::f64::consts::PI).cbrt(),
    }
}

/// Largest error seen of one kind, and where.
#[derive(Default)]
struct Max {
    value: f64,
    at: String,
}

impl Max {
    fn see(&mut self, v: f64, at: &str) {
        if v > self.value || self.at.is_empty() {
            self.value = self.value.max(v);
            self.at = at.to_string();
        }
    }
}

#[test]
fn yade_agrees_with_exact_grain_mass_properties() {
    let exact = read_json(
        &golden("exact/grain.json"),
        "`cargo run --release -- golden`",
    );
    let yade = read_json(
        &golden("yade/grain.json"),
        "scripts/yade/run (needs YADE: apt-get install yade)",
    );
    assert_eq!(exact["format"], "polyoracle-results/1");
    assert_eq!(yade["format"], "polyoracle-yade-grain/1");
    assert_eq!(
        num(&yade["density"], "density"),
        1.0,
        "YADE was run at density 1 (mass = volume, inertia = unit-density inertia)"
    );
    let mut ygrains: BTreeMap<&str, &Value> = BTreeMap::new();
    for g in arr(&yade["grains"], "yade grains") {
        let id = g["id"].as_str().expect("yade grain id");
        assert!(
            ygrains.insert(id, g).is_none(),
            "grain {id} twice in golden/yade/grain.json"
        );
    }
    let results: Vec<&Value> = arr(&exact["results"], "exact results")
        .iter()
        .filter(|r| r["op"] == "grain")
        .collect();
    assert!(!results.is_empty(), "no grain in golden/exact/grain.json");
    for id in ygrains.keys() {
        assert!(
            results.iter().any(|r| r["id"] == *id),
            "grain {id} is in golden/yade/grain.json but not in golden/exact/grain.json: run \
             scripts/yade/run"
        );
    }

    let mut failures: Vec<String> = Vec::new();
    let mut not_evaluated: Vec<String> = Vec::new();
    let mut vertex_changes: Vec<String> = Vec::new();
    let mut face_changes: Vec<String> = Vec::new();
    let [mut vol, mut cen, mut mom, mut axis] = std::array::from_fn(|_| Max::default());
    let mut probes = 0usize;
    let mut shortcut_wrong = 0usize;
    for r in &results {
        let id = r["id"].as_str().expect("exact id");
        let y = ygrains.get(id).unwrap_or_else(|| {
            panic!(
                "grain {id} is in golden/exact/grain.json but not in golden/yade/grain.json: \
                 run scripts/yade/run"
            )
        });
        assert_eq!(r["status"], "ok", "grain {id}: exact status");
        if let Some(e) = y.get("yade_error") {
            not_evaluated.push(format!("{id}: {}", e.as_str().unwrap_or("?")));
            continue;
        }
        let ex = exact_grain(r, id);
        let given = count(&y["vertices_given"], id);
        assert_eq!(
            given,
            arr(&r["polyhedron"]["vertices"], id).len() as u64,
            "{id}: YADE was given our vertices"
        );
        let (vy, fy) = (count(&y["vertices_yade"], id), count(&y["faces_yade"], id));
        if vy != given {
            vertex_changes.push(format!("{id}: {vy} of {given} vertices"));
        }
        if fy != ex.faces {
            face_changes.push(format!("{id}: {fy} faces, ours {}", ex.faces));
        }

        let e_v = (num(&y["volume"], id) - ex.volume).abs() / ex.volume;
        let e_c = norm(sub(vec3(&y["centroid"], id), ex.centroid)) / ex.d_eq;
        let m_yade = vec3(&y["moments"], id);
        let m = ex.moments;
        vol.see(e_v, id);
        cen.see(e_c, id);
        if e_v > *VOLUME_TOL {
            failures.push(format!("{id}: volume error {e_v:.3e}"));
        }
        if e_c > *CENTROID_TOL {
            failures.push(format!("{id}: centroid error {e_c:.3e} d_eq"));
        }
        let yaxes = arr(&y["axes"], id);
        for k in 0..3 {
            let e_m = (m_yade[k] - m[k]).abs() / m[2];
            mom.see(e_m, id);
            if e_m > *MOMENT_TOL {
                failures.push(format!("{id}: moment {} error {e_m:.3e} I_3", k + 1));
            }
            let gap = (0..3)
                .filter(|&j| j != k)
                .map(|j| (m[k] - m[j]).abs())
                .fold(f64::INFINITY, f64::min);
            if gap > 0.0 {
                let ratio =
                    line_angle(vec3(&yaxes[k], id), ex.axes[k]) / (f64::EPSILON * m[2] / gap);
                axis.see(ratio, id);
                if ratio > *AXIS_K {
                    failures.push(format!("{id}: axis {} off by {ratio:.3} x model", k + 1));
                }
            }
        }

        for p in arr(&y["scale_probe"], id) {
            probes += 1;
            let k = p["log2_scale"].as_i64().expect("log2_scale");
            let s = 2f64.powi(k as i32); // exact: our values scale exactly
            let at = format!("{id} scaled by 2^{k} (d_eq {:.3e} m)", ex.d_eq * s);
            let v = ex.volume * s.powi(3);
            let e_v = (num(&p["volume"], &at) - v).abs() / v;
            let c = [ex.centroid[0] * s, ex.centroid[1] * s, ex.centroid[2] * s];
            let e_c = norm(sub(vec3(&p["centroid"], &at), c)) / (ex.d_eq * s);
            vol.see(e_v, &at);
            cen.see(e_c, &at);
            if e_v > *VOLUME_TOL {
                failures.push(format!("{at}: volume error {e_v:.3e}"));
            }
            if e_c > *CENTROID_TOL {
                failures.push(format!("{at}: centroid error {e_c:.3e} d_eq"));
            }
            if (
                count(&p["vertices_yade"], &at),
                count(&p["faces_yade"], &at),
            ) != (vy, fy)
            {
                failures.push(format!(
                    "{at}: YADE's vertex or face count differs from the unscaled grain's"
                ));
            }
            let pm = vec3(&p["moments"], &at);
            let e_m = (0..3)
                .map(|j| (pm[j] - m[j] * s.powi(5)).abs() / (m[2] * s.powi(5)))
                .fold(0.0, f64::max);
            let shortcut = p["identity_orientation"].as_bool().expect("flag");
            if e_m > *MOMENT_TOL {
                if shortcut && ex.d_eq * s < *SHORTCUT_DEQ_MAX {
                    shortcut_wrong += 1;
                } else {
                    failures.push(format!(
                        "{at}: moment error {e_m:.3e} I_3{}",
                        if shortcut {
                            " (YADE's 'already diagonal' shortcut)"
                        } else {
                            ""
                        }
                    ));
                }
            } else if !shortcut {
                mom.see(e_m, &at);
            }
        }
    }
    eprintln!(
        "yade_grain: {} grains, {probes} scaled copies: maxima volume {:.3e} ({}), centroid \
         {:.3e} d_eq ({}), moments {:.3e} I_3 ({}), axes {:.3} x model ({}); {shortcut_wrong} \
         scaled copies below d_eq {} m with YADE's 'already diagonal' shortcut",
        results.len(),
        vol.value,
        vol.at,
        cen.value,
        cen.at,
        mom.value,
        mom.at,
        axis.value,
        axis.at,
        *SHORTCUT_DEQ_MAX
    );
    let lists = [
        (
            "could not be evaluated by YADE",
            &not_evaluated,
            *MAX_NOT_EVALUATED,
        ),
        (
            "changed their vertex count in YADE",
            &vertex_changes,
            *MAX_VERTEX_COUNT_CHANGES,
        ),
        (
            "changed their face count in YADE",
            &face_changes,
            *MAX_FACE_COUNT_CHANGES,
        ),
        ("disagree beyond the tolerances", &failures, 0),
    ];
    for (what, list, max) in lists {
        if list.len() > max {
            panic!(
                "{} grains {what} (at most {max} expected):\n  {}",
                list.len(),
                list.join("\n  ")
            );
        }
    }
}
