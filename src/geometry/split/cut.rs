//! The cuts of the crushing check: the paper's planes (and YADE's one plane of `tau_max`) from
//! the principal directions, each cut's bounding planes with the gap, and the exact pieces.

use super::spectrum::float_to_f64;
use super::{Criterion, Cut};
use crate::exact::Plane;
use crate::geometry::polyhedron::ConvexPolyhedron;
use rug::{Float, Rational};

/// The four pieces of `grain` cut by `planes[0]` then `planes[1]` without a gap: (below,
/// below), (below, above), (above, below), (above, above); exact, `None` for an empty or
/// zero-volume piece. [`pieces`] of the cuts of the two planes.
pub fn quarter(grain: &ConvexPolyhedron, planes: &[Plane; 2]) -> [Option<ConvexPolyhedron>; 4] {
    let cuts = planes.clone().map(|p| Cut {
        below: p.clone(),
        above: p.clone(),
        plane: p,
    });
    let mut v = pieces(grain, &cuts).into_iter();
    std::array::from_fn(|_| v.next().expect("two cuts make four pieces"))
}

/// The pieces of `grain` cut by each of `cuts` in turn: every piece so far is replaced by its
/// part below the cut (`cut.below` <= 0), then its part above (`cut.above` >= 0); so two cuts
/// give (below, below), (below, above), (above, below), (above, above) and one cut (below,
/// above). Exact; `None` for an empty or zero-volume piece. With a gap, the pieces and the
/// slabs between `below` and `above` partition the grain.
pub fn pieces(grain: &ConvexPolyhedron, cuts: &[Cut]) -> Vec<Option<ConvexPolyhedron>> {
    let mut out = vec![Some(grain.clone())];
    for c in cuts {
        out = out
            .into_iter()
            .flat_map(|p| {
                let Some(p) = p else {
                    return [None, None];
                };
                if c.below == c.above {
                    let (b, a) = p.clip(&c.below);
                    [b, a]
                } else {
                    [p.clip(&c.below).0, p.clip(&c.above).1]
                }
            })
            .collect();
    }
    out
}

/// The two splitting planes of `paper` and `yade_von_mises` through the point `through` (the op
/// uses the f64-rounded centroid) from the MPFR principal directions (rows e_I, e_II, e_III):
/// normals e_I + e_III and e_I - e_III rounded component-wise to f64; no gap.
pub fn splitting_planes(directions: &[[Float; 3]; 3], through: &[Rational; 3]) -> [Plane; 2] {
    let zero = Rational::new();
    [Axis::Sum, Axis::Difference].map(|a| cut(&normal_of(directions, a), through, &zero).plane)
}

/// A cut normal in terms of the principal directions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Axis {
    /// e_I + e_III.
    Sum,
    /// e_I - e_III.
    Difference,
    /// e_I.
    First,
    /// e_III.
    Third,
}

/// The normal `axis` from the MPFR principal directions, rounded component-wise to f64 (exact
/// dyadics; the sum and difference are formed in MPFR, then rounded once).
pub(super) fn normal_of(directions: &[[Float; 3]; 3], axis: Axis) -> [Rational; 3] {
    std::array::from_fn(|k| {
        let (e1, e3) = (&directions[0][k], &directions[2][k]);
        let p = e1.prec().max(e3.prec());
        let x = match axis {
            Axis::Sum => Float::with_val(p, e1 + e3),
            Axis::Difference => Float::with_val(p, e1 - e3),
            Axis::First => e1.clone(),
            Axis::Third => e3.clone(),
        };
        Rational::from_f64(float_to_f64(&x)).expect("unit vectors are finite")
    })
}

/// The normals of the cuts of `criterion`: e_I +- e_III (two planes); for `tau_max`, given the
/// test that split (`side`: `None` when it did not), e_I + e_III (shear), e_I or e_III (normal).
pub(super) fn cut_normals(
    directions: &[[Float; 3]; 3],
    criterion: Criterion,
    side: Option<Axis>,
) -> Vec<[Rational; 3]> {
    match criterion {
        Criterion::Paper | Criterion::YadeVonMises => vec![
            normal_of(directions, Axis::Sum),
            normal_of(directions, Axis::Difference),
        ],
        Criterion::TauMax => side.map(|a| normal_of(directions, a)).into_iter().collect(),
    }
}

/// The cut of normal `n` (non-zero) through `through` with `gap` ([`crate::geometry::split`],
/// "Gap"): exact planes; the offset (gap/2) |n|~ uses the correctly rounded f64 |n|~ of |n|
/// (MPFR square root of the exact n . n), so each bounding plane is gap/2 (1 + delta),
/// |delta| <= 2^-53, from the cutting plane. Panics on a zero normal.
pub fn cut(n: &[Rational; 3], through: &[Rational; 3], gap: &Rational) -> Cut {
    let mut d = Rational::new();
    for k in 0..3 {
        d -= Rational::from(&n[k] * &through[k]);
    }
    let plane_at = |offset: Rational| {
        Plane::from_rationals(&[n[0].clone(), n[1].clone(), n[2].clone(), offset])
            .expect("a cut normal is about a unit vector, never zero")
    };
    let plane = plane_at(d.clone());
    if *gap == 0 {
        return Cut {
            below: plane.clone(),
            above: plane.clone(),
            plane,
        };
    }
    let nn: Rational = n.iter().map(|x| Rational::from(x * x)).sum();
    // nn is a dyadic rational: converted exactly, then one correctly rounded square root.
    let bits = nn
        .numer()
        .significant_bits()
        .max(nn.denom().significant_bits())
        + 2;
    let exact = Float::with_val(bits, &nn);
    let len = Float::with_val(53, exact.sqrt_ref());
    let h = Rational::from(gap / 2u32) * len.to_rational().expect("finite");
    Cut {
        below: plane_at(Rational::from(&d + &h)),
        above: plane_at(d - h),
        plane,
    }
}
