//! The grain stress of the crushing check: the load moment of the contact forces about a point,
//! and the average stress about the exact centroid.

use super::ContactLoad;
use rug::Rational;

/// The load moment M = sym(sum_c l_c F_c^T), l_c = point - reference: YADE's `PolyhedraSplitter`
/// S (symmetrised), the stress times the volume when `reference` is the centroid. Exact.
pub fn load_moment(reference: &[Rational; 3], loads: &[ContactLoad]) -> [[Rational; 3]; 3] {
    let mut s: [[Rational; 3]; 3] = Default::default();
    for c in loads {
        let l: [Rational; 3] = std::array::from_fn(|i| Rational::from(&c.point[i] - &reference[i]));
        for (row, li) in s.iter_mut().zip(&l) {
            for (x, fj) in row.iter_mut().zip(&c.force) {
                *x += Rational::from(li * fj);
            }
        }
    }
    std::array::from_fn(|i| std::array::from_fn(|j| Rational::from(&s[i][j] + &s[j][i]) / 2u32))
}

/// The average stress sigma = (1/V) sym(sum_c l_c F_c^T), l_c = point - centroid: exact.
/// `volume` must be positive.
pub fn grain_stress(
    volume: &Rational,
    centroid: &[Rational; 3],
    loads: &[ContactLoad],
) -> [[Rational; 3]; 3] {
    load_moment(centroid, loads).map(|row| row.map(|x| x / volume))
}
