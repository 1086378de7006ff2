//! YADE's crushing engines agree with polyoracle's `split` on the golden cases they can run:
//! the same decisions, and pieces of the same volumes and centroids within stated tolerances.
//!
//! Reads `golden/cases/split.json`, `golden/exact/split.json` (ours, `polyoracle golden`) and
//! `golden/yade/split.json` (YADE 2023.02a's `PolyhedraSplitter` on the `yade_von_mises` cases
//! and `SplitPolyTauMax` on the `tau_max` cases, with the case's contact points and forces
//! prescribed on real interactions; `scripts/yade/split.py`, format and method in
//! `golden/yade/README.md`, figures in `golden/yade/REPORT.md`). Checked for every case YADE ran:
//! - the decision equals ours (no exception is needed: every golden threshold case is 1e-9 away
//!   from its strength, far beyond YADE's double rounding; a case within [`NEAR`] of the
//!   threshold would be allowed to differ);
//! - when it splits, YADE made as many pieces as we did, and where the cutting planes are
//!   determined by the stress (the principal directions they use are simple, and for the normal
//!   test of `tau_max` no tie |sigma_I| = |sigma_III|), YADE's pieces match ours one to one by
//!   centroid within [`CENTROID_TOL`] and in volume within [`VOLUME_TOL`]. `SplitPolyTauMax`'s
//!   shear plane is normalize(e_1 + e_3) with Eigen's eigenvector signs, i.e. either of the two
//!   45-degree planes: ours is e_I + e_III with our signs, so YADE's pieces are matched against
//!   ours and against our exact pieces of the other plane (e_I - e_III, from our f64 directions,
//!   same point and gap), whichever fits;
//! - the gap is YADE's: over the compared pieces, the median volume error is at least
//!   [`GAP_FACTOR`] times smaller than it is against our pieces of the same planes without a
//!   gap.
//!
//! The same figures are in `scripts/yade/split_report.py`, which `scripts/yade/run --check`
//! applies to a fresh YADE run; the tolerances of both are in `golden/yade/tolerances.json`
//! (`split`), with the measurements they rest on. A missing input file fails the test.

use polyoracle::ConvexPolyhedron;
use polyoracle::exact::{Plane, Point, rational_to_f64};
use polyoracle::geometry::split::{Criterion, Cut, cut, pieces};
use polyoracle::io::{Op, parse_cases};
use rug::{Integer, Rational};
use serde_json::Value;
use std::collections::BTreeMap;
use std::sync::LazyLock;
mod common;
use common::tolerances::value;
use common::{V3, arr, golden, num, read_json, vec3};

/// Relative piece volume error allowed, |V_yade - V| / V.
static VOLUME_TOL: LazyLock<f64> = LazyLock::new(|| value(&["split", "volume_tol"]));
/// Centroid distance allowed between matched pieces, in equivalent-sphere diameters of the
/// grain.
static CENTROID_TOL: LazyLock<f64> = LazyLock::new(|| value(&["split", "centroid_tol"]));
/// The median volume error with the gap must be this many times below the one without it.
static GAP_FACTOR: LazyLock<f64> = LazyLock::new(|| value(&["split", "gap_factor"]));
/// Relative distance to the threshold, |sigma / f - 1|, below which the decisions may differ.
static NEAR: LazyLock<f64> = LazyLock::new(|| value(&["split", "near"]));

struct Piece {
    volume: f64,
    centroid: V3,
}

fn dist(a: &V3, b: &V3) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

/// YADE's pieces matched greedily to `ours` by nearest centroid: the largest centroid distance
/// and the relative volume errors.
fn matched(yade: &[Piece], ours: &[Piece]) -> (f64, Vec<f64>) {
    let mut used = vec![false; ours.len()];
    let mut worst = 0f64;
    let mut errors = Vec::new();
    for y in yade {
        let k = (0..ours.len())
            .filter(|&k| !used[k])
            .min_by(|&a, &b| {
                dist(&y.centroid, &ours[a].centroid)
                    .total_cmp(&dist(&y.centroid, &ours[b].centroid))
            })
            .expect("as many pieces");
        used[k] = true;
        worst = worst.max(dist(&y.centroid, &ours[k].centroid));
        errors.push((y.volume - ours[k].volume).abs() / ours[k].volume);
    }
    (worst, errors)
}

fn exact_pieces(grain: &ConvexPolyhedron, cuts: &[Cut]) -> Vec<Piece> {
    pieces(grain, cuts)
        .into_iter()
        .map(|p| {
            let (v, c) = p
                .expect("no empty piece in a compared case")
                .volume_centroid();
            Piece {
                volume: rational_to_f64(&v),
                centroid: c.map(|x| rational_to_f64(&x)),
            }
        })
        .collect()
}

fn plane_of(v: &Value) -> Plane {
    let k: [Integer; 4] = std::array::from_fn(|i| v[i].as_str().unwrap().parse().unwrap());
    Plane::from_integers(k).unwrap()
}

fn rational(v: &Value) -> Rational {
    polyoracle::exact::parse_rational_string(v.as_str().unwrap()).unwrap()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[test]
fn yade_splitters_agree_with_the_exact_split() {
    let text = std::fs::read_to_string(golden("cases/split.json")).unwrap();
    let cases: BTreeMap<String, _> = parse_cases(&text)
        .unwrap()
        .into_iter()
        .map(|c| (c.id.clone(), c))
        .collect();
    let exact = read_json(&golden("exact/split.json"), "`polyoracle golden`");
    let exact: BTreeMap<&str, &Value> = arr(&exact["results"], "results")
        .iter()
        .map(|r| (r["id"].as_str().unwrap(), r))
        .collect();
    let yade = read_json(&golden("yade/split.json"), "scripts/yade/run");
    assert_eq!(yade["format"], "polyoracle-yade-split/1");
    let (mut ran, mut splits, mut compared, mut mirrored, mut not_unique) = (0, 0, 0, 0, 0);
    let (mut with_gap, mut without_gap) = (Vec::new(), Vec::new());
    let mut engines = BTreeMap::new();
    for y in arr(&yade["cases"], "cases") {
        let id = y["id"].as_str().unwrap();
        assert!(y.get("yade_error").is_none(), "{id}: {}", y["yade_error"]);
        let r = exact[id];
        let case = &cases[id];
        let Op::Split {
            vertices,
            splitting,
            ..
        } = &case.op
        else {
            panic!("{id}: not a split case")
        };
        ran += 1;
        *engines.entry(y["engine"].as_str().unwrap()).or_insert(0) += 1;
        let tau_max = splitting.criterion == Criterion::TauMax;
        assert_eq!(
            y["engine"],
            if tau_max {
                "SplitPolyTauMax"
            } else {
                "PolyhedraSplitter"
            },
            "{id}"
        );
        // The decision.
        let ours = r["split"].as_bool().unwrap();
        if y["split"].as_bool().unwrap() != ours {
            // |sigma / f - 1| of each test there is (tau_max may have no shear test).
            let margin = |s: &str, f: &str| match (r[s]["f64"].as_f64(), r[f]["f64"].as_f64()) {
                (Some(x), Some(y)) => (x / y - 1.0).abs(),
                _ => f64::INFINITY,
            };
            let near = margin("sigma_e", "f_t").min(margin("sigma_n", "f_n"));
            assert!(
                near <= *NEAR,
                "{id}: YADE decides {} against our {ours}",
                y["split"]
            );
            continue;
        }
        if !ours {
            continue;
        }
        splits += 1;
        let ours_pieces: Vec<Piece> = arr(&r["pieces"], "pieces")
            .iter()
            .map(|p| Piece {
                volume: num(&p["volume"]["f64"], "volume"),
                centroid: vec3(&p["centroid"]["f64"], "centroid"),
            })
            .collect();
        let yade_pieces: Vec<Piece> = arr(&y["pieces"], "YADE pieces")
            .iter()
            .map(|p| Piece {
                volume: num(&p["volume"], "volume"),
                centroid: vec3(&p["centroid"], "centroid"),
            })
            .collect();
        assert_eq!(yade_pieces.len(), ours_pieces.len(), "{id}: piece count");
        // Are the planes determined by the stress?
        let repeated = r["principal"]["repeated"].as_str().unwrap();
        let values: Vec<f64> = (0..3)
            .map(|k| num(&r["principal"]["values"][k], "value"))
            .collect();
        let unique = match r["mode"].as_str() {
            Some("normal") => {
                // the normal test's axis: e_I when |sigma_I| > |sigma_III|, else e_III
                let tie = values[0] == -values[2];
                let first = values[0].abs() > values[2].abs();
                !tie && match repeated {
                    "none" => true,
                    "I=II" => !first,
                    "II=III" => first,
                    _ => false,
                }
            }
            _ => repeated == "none",
        };
        if !unique {
            not_unique += 1;
            continue;
        }
        compared += 1;
        let pts: Vec<Point> = vertices.iter().map(Point::from_rationals).collect();
        let grain = ConvexPolyhedron::from_points(&pts).unwrap();
        let (v, c) = grain.volume_centroid();
        let d_eq = (6.0 * rational_to_f64(&v) / std::f64::consts::PI).cbrt();
        let through = c.map(|x| Rational::from_f64(rational_to_f64(&x)).unwrap());
        let gap = rational(&r["gap"]["exact"]);
        // Our cuts, and for the shear test of tau_max the other 45-degree plane.
        let planes: Vec<Plane> = arr(&r["planes"], "planes").iter().map(plane_of).collect();
        let no_gap = |p: &Plane| Cut {
            plane: p.clone(),
            below: p.clone(),
            above: p.clone(),
        };
        let mut candidates: Vec<(Vec<Piece>, Vec<Cut>)> =
            vec![(ours_pieces, planes.iter().map(no_gap).collect())];
        if r["mode"] == "shear" {
            let dir = |k: usize| vec3(&r["principal"]["directions"][k], "direction");
            let (e1, e3) = (dir(0), dir(2));
            let n: [Rational; 3] =
                std::array::from_fn(|i| Rational::from_f64(e1[i] - e3[i]).unwrap());
            let other = cut(&n, &through, &gap);
            let zero = cut(&n, &through, &Rational::new());
            candidates.push((exact_pieces(&grain, &[other]), vec![zero]));
        }
        let fits: Vec<(f64, Vec<f64>)> = candidates
            .iter()
            .map(|(p, _)| matched(&yade_pieces, p))
            .collect();
        let best = (0..fits.len())
            .min_by(|&a, &b| fits[a].0.total_cmp(&fits[b].0))
            .unwrap();
        if best == 1 {
            mirrored += 1;
        }
        let (worst, errors) = &fits[best];
        assert!(
            *worst <= *CENTROID_TOL * d_eq,
            "{id}: YADE's pieces are {:.3e} d_eq from ours",
            worst / d_eq
        );
        for (k, e) in errors.iter().enumerate() {
            assert!(
                *e <= *VOLUME_TOL,
                "{id}: YADE piece {k}: volume error {e:.3e}"
            );
        }
        with_gap.extend(errors.iter().copied());
        let (_, e0) = matched(&yade_pieces, &exact_pieces(&grain, &candidates[best].1));
        without_gap.extend(e0);
    }
    eprintln!(
        "YADE split: {ran} cases ({engines:?}), {splits} split, {compared} compared \
         ({mirrored} along the other 45-degree plane), {not_unique} with planes not determined; \
         median volume error {:.3e} with the gap, {:.3e} without",
        median(with_gap.clone()),
        median(without_gap.clone())
    );
    assert!(
        ran >= 90 && splits >= 50 && compared >= 40,
        "ran {ran}, split {splits}, compared {compared}"
    );
    assert!(
        median(with_gap) * *GAP_FACTOR < median(without_gap),
        "the pieces do not show YADE's gap"
    );
}
