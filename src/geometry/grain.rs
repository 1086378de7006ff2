//! Random Voronoi grains (paper section 2), exact and reproducible from a seed.
//!
//! 1. Nuclei in the volume [0, 5]^3: the first at its centre (5/2, 5/2, 5/2); then candidates drawn
//!    uniformly, each coordinate 5 k / 2^24 with k the top 24 bits (`x >> 40`) of the next output
//!    of the first generator (seeded with `seed`; three consecutive outputs for x, y, z in order)
//!    (exact dyadic rationals on a grid fine enough for any l_min used in practice, coarse enough
//!    to keep the cell's numbers short), accepted when their squared distance to every accepted
//!    nucleus exceeds l_min^2 (exact). **Stopping rule:** stop after `max_rejections` consecutive
//!    rejections, or once `max_nuclei` are accepted.
//! 2. The grain is the exact Voronoi cell of the central nucleus within the volume.
//! 3. Scaled per axis by `scale` (exact rationals: size and aspect ratio), about the origin of
//!    the [0, 5]^3 coordinates (the cell is not re-centred first; steps 4 and 5 likewise act about
//!    that origin, and step 6 moves the grain).
//! 4. Rotated by the rational rotation matrix of the quaternion q / |q|, where q has integer
//!    components `top 17 bits - 2^16` drawn from a second generator seeded with
//!    `seed XOR 0x5EED0F0A7A7105` (so the nuclei do not depend on the rotation), redrawn until
//!    2^28 <= |q|^2 <= 2^32 (a uniform direction on the 3-sphere, up to the integer grid). q =
//!    (a, b, c, d), a the scalar part, takes the next four outputs in that order (`(x >> 47) -
//!    2^16` each); outside the range all four are drawn again. R(q) = [[a^2+b^2-c^2-d^2,
//!    2(bc-ad), 2(bd+ac)], [2(bc+ad), a^2-b^2+c^2-d^2, 2(cd-ab)], [2(bd-ac), 2(cd+ab),
//!    a^2-b^2-c^2+d^2]] (v -> q v q*), applied as x -> R(q) x / |q|^2. The matrix R(q) / |q|^2 is
//!    exactly orthogonal, so faces stay planar and volumes are kept.
//! 5. Graded (when `grading` = [lo, hi] is given): the sieve size s0 of the rotated grain
//!    ([`super::sieve`]) is computed exactly; a target d = lo + (hi - lo) (2 k + 1) / 2^21 is drawn
//!    with k the top 20 bits (`x >> 44`) of the second generator's output after the accepted
//!    quaternion (sieve sizes uniform in the
//!    interval, up to a grid of 2^20 steps); the grain is scaled uniformly by t = d / s0 rounded to
//!    a dyadic rational with 32 significant bits (nearest, ties up), so that its sieve size is
//!    exactly s0 t, within 2^-31 relative of d and always inside [lo, hi] (checked exactly; if it
//!    ever were not, t = d / s0 exactly).
//! 6. Translated by the correctly rounded f64 of its exact centroid: the centroid ends within half
//!    an ulp of that centroid of the origin, and the exact residual centroid is reported by the
//!    mass properties. (Moving the exact centroid to the origin would give every vertex the
//!    centroid's denominator, thousands of digits; a dyadic translation adds at most ~60 bits.)
//!
//! The generator is [`Xoshiro256StarStar`], seeded by SplitMix64 from the seed; nothing goes
//! through floating point arithmetic (step 6 rounds an exact rational once, correctly), so the
//! same seed gives the same exact grain on any machine.

use super::polyhedron::ConvexPolyhedron;
use super::sieve::{SieveSize, sieve_size};
use super::voronoi::voronoi_cell;
use crate::exact::exact_f64;
use crate::exact::num::{f64_to_rational, rational_to_f64};
use crate::exact::rng::Xoshiro256StarStar;
use crate::exact::{Point, Rotation};
use rug::{Integer, Rational};

/// Parameters of the grain generator.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GrainParams {
    /// Minimal distance between nuclei, in the units of the 5 x 5 x 5 volume (default 1).
    pub l_min: Rational,
    /// Scale factors along x, y, z applied to the cell (size and aspect ratio) (default 1, 1, 1).
    pub scale: [Rational; 3],
    /// Stop after this many consecutive rejected candidates (default 1000).
    pub max_rejections: u32,
    /// Stop once this many nuclei are accepted (default 10000).
    pub max_nuclei: u32,
    /// Sieve-size interval [lo, hi] of step 5, in the units of the scaled grain [none: no
    /// grading, the grain keeps the size given by `scale`].
    pub grading: Option<[Rational; 2]>,
}

impl Default for GrainParams {
    fn default() -> Self {
        GrainParams {
            l_min: Rational::from(1),
            scale: [Rational::from(1), Rational::from(1), Rational::from(1)],
            max_rejections: 1000,
            max_nuclei: 10000,
            grading: None,
        }
    }
}

/// A generated grain and how it was made.
#[derive(Clone, Debug)]
pub struct Grain {
    /// The grain, centroid at the origin up to the rounding of step 6.
    pub polyhedron: ConvexPolyhedron,
    /// Its sieve size (exact), the frame attaining it and the widths there.
    pub sieve: SieveSize,
    /// The target sieve size d of step 5, when graded.
    pub target: Option<Rational>,
    /// The uniform scale factor t of step 5 (1 when not graded).
    pub size_factor: Rational,
    /// The translation of step 6 (the grain's centroid before it, rounded to f64).
    pub offset: [f64; 3],
    /// Number of nuclei accepted.
    pub nuclei: usize,
    /// The rotation quaternion (a, b, c, d) before normalisation.
    pub quaternion: [i64; 4],
}

/// Why no grain was produced.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GrainError {
    /// l_min <= 0, a scale factor <= 0, or a grading interval that is not 0 < lo <= hi.
    BadParams(String),
}

impl std::fmt::Display for GrainError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GrainError::BadParams(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for GrainError {}

/// Bits of the nuclei grid of step 1.
const GRID_BITS: u32 = 24;

/// The nuclei of step 1.
pub fn nuclei(seed: u64, p: &GrainParams) -> Vec<[Rational; 3]> {
    // Coordinates are 5 k / 2^24: work with the integers k (the centre is k = 2^23), and compare
    // squared distances exactly in integers: 25 |dk|^2 / 2^48 > l_min^2.
    let mut rng = Xoshiro256StarStar::seed_from_u64(seed);
    let l2 = Rational::from(&p.l_min * &p.l_min);
    let (mut bound_num, mut bound_den) = (
        Integer::from(l2.numer() << (2 * GRID_BITS)),
        Integer::from(l2.denom() * 25u32),
    );
    if bound_num < bound_den {
        // l_min below the grid spacing: any two distinct grid points are farther apart, so the
        // test is d2 > 0 (the same answer, with small numbers however small l_min is).
        (bound_num, bound_den) = (Integer::new(), Integer::from(1));
    }
    let mut accepted: Vec<[i64; 3]> = vec![[1 << (GRID_BITS - 1); 3]];
    // The same comparison in i128 when l_min's numbers are small enough (|dk|^2 < 2^50), which
    // is every practical case: a faster path to the same answer.
    let small = i128::try_from(&bound_num)
        .ok()
        .zip(i128::try_from(&bound_den).ok())
        .filter(|&(_, d)| d < 1i128 << 70);
    let far_from = |c: &[i64; 3], a: &[i64; 3]| -> bool {
        let d2: i128 = (0..3).map(|k| i128::from(c[k] - a[k]).pow(2)).sum();
        match small {
            Some((num, den)) => d2 * den > num,
            None => Integer::from(d2) * &bound_den > bound_num,
        }
    };
    let mut rejections = 0;
    while rejections < p.max_rejections && accepted.len() < p.max_nuclei as usize {
        let c: [i64; 3] = std::array::from_fn(|_| rng.next_bits(GRID_BITS) as i64);
        if accepted.iter().all(|a| far_from(&c, a)) {
            accepted.push(c);
            rejections = 0;
        } else {
            rejections += 1;
        }
    }
    let scale = Integer::from(1u64 << GRID_BITS);
    accepted
        .iter()
        .map(|k| k.map(|x| Rational::from((Integer::from(x) * 5u32, scale.clone()))))
        .collect()
}

/// The quaternion of step 4.
fn quaternion(rng: &mut Xoshiro256StarStar) -> [i64; 4] {
    loop {
        let q: [i64; 4] = std::array::from_fn(|_| rng.next_bits(17) as i64 - (1 << 16));
        let n: i64 = q.iter().map(|x| x * x).sum();
        if (1i64 << 28..=1i64 << 32).contains(&n) {
            return q;
        }
    }
}

/// The rotation matrix R(q) / |q|^2, exact ([`Rotation`]; q is never zero here).
pub fn rotation_matrix(q: [i64; 4]) -> [[Rational; 3]; 3] {
    Rotation::from_integer_quaternion(q.map(Integer::from))
        .expect("the drawn quaternion has |q|^2 >= 2^28")
        .matrix()
}

/// The limits of [`GrainParams`], which bound a grain's cost and keep its f64 outputs finite:
/// lengths (scale factors, grading ends) within [1e-100, 1e100]; l_min at most 5 (the volume's
/// side); at most [`MAX_NUCLEI`] nuclei and [`MAX_REJECTIONS`] consecutive rejections (the
/// nucleus loop costs nuclei x (nuclei + rejections) integer comparisons).
pub const LENGTH_RANGE: (f64, f64) = (1e-100, 1e100);
/// The largest `max_nuclei` ([`GrainParams`]; the default).
pub const MAX_NUCLEI: u32 = 10_000;
/// The largest `max_rejections` ([`GrainParams`]).
pub const MAX_REJECTIONS: u32 = 1_000_000;

impl GrainParams {
    /// The first parameter outside its range (`LENGTH_RANGE`), as (key, why); the key is the
    /// `grain` op's (`l_min`, `scale[k]`, `grading`, `max_nuclei`, `max_rejections`).
    pub fn out_of_range(&self) -> Option<(String, String)> {
        let length_ok = |x: &Rational| {
            let (lo, hi) = LENGTH_RANGE;
            *x >= exact_f64(lo) && *x <= exact_f64(hi)
        };
        if !(self.l_min > 0 && self.l_min <= 5) {
            return Some(("l_min".into(), "must be in (0, 5]".into()));
        }
        if let Some(k) = (0..3).find(|&k| !length_ok(&self.scale[k])) {
            return Some((format!("scale[{k}]"), "must be in [1e-100, 1e100]".into()));
        }
        if let Some([lo, hi]) = &self.grading {
            if !(length_ok(lo) && length_ok(hi) && lo <= hi) {
                return Some((
                    "grading".into(),
                    "must be [lo, hi] with 1e-100 <= lo <= hi <= 1e100".into(),
                ));
            }
        }
        if self.max_nuclei == 0 || self.max_nuclei > MAX_NUCLEI {
            return Some(("max_nuclei".into(), format!("must be in [1, {MAX_NUCLEI}]")));
        }
        if self.max_rejections > MAX_REJECTIONS {
            return Some((
                "max_rejections".into(),
                format!("must be at most {MAX_REJECTIONS}"),
            ));
        }
        None
    }

    /// [`GrainParams::out_of_range`] as an error.
    pub fn check(&self) -> Result<(), GrainError> {
        match self.out_of_range() {
            None => Ok(()),
            Some((k, why)) => Err(GrainError::BadParams(format!("{k} {why}"))),
        }
    }
}

/// Generates the grain of `seed` (steps 1-6 of the module documentation).
pub fn grain(seed: u64, p: &GrainParams) -> Result<Grain, GrainError> {
    p.check()?;
    let nuclei = nuclei(seed, p);
    let points: Vec<Point> = nuclei.iter().map(Point::from_rationals).collect();
    let (lo, hi) = ([0, 0, 0].map(Rational::from), [5, 5, 5].map(Rational::from));
    let cell = voronoi_cell(&points, 0, &lo, &hi)
        .expect("the central nucleus is strictly inside the volume and unique");
    let mut rng = Xoshiro256StarStar::seed_from_u64(seed ^ 0x005E_ED0F_0A7A_7105);
    let q = quaternion(&mut rng);
    let r = rotation_matrix(q);
    let transformed: Vec<[Rational; 3]> = cell
        .vertices()
        .iter()
        .map(|v| {
            let c = v.coords();
            let s: [Rational; 3] = std::array::from_fn(|k| Rational::from(&c[k] * &p.scale[k]));
            std::array::from_fn(|i| {
                (0..3).fold(Rational::new(), |acc, k| {
                    acc + Rational::from(&r[i][k] * &s[k])
                })
            })
        })
        .collect();
    let rotated = hull_of(&transformed);
    let s0 = sieve_size(&rotated);
    let (target, t) = match &p.grading {
        None => (None, Rational::from(1)),
        Some([lo, hi]) => {
            let k = rng.next_bits(20);
            let d = Rational::from(hi - lo) * Rational::from((2 * k + 1, 1u64 << 21)) + lo;
            let exact = Rational::from(&d / &s0.size);
            let t = round_dyadic(&exact, 32);
            let s = Rational::from(&s0.size * &t);
            let t = if lo <= &s && &s <= hi { t } else { exact };
            (Some(d), t)
        }
    };
    let scaled: Vec<[Rational; 3]> = transformed
        .iter()
        .map(|c| c.clone().map(|x| x * &t))
        .collect();
    let (_, centroid) = hull_of(&scaled).volume_centroid();
    let offset = centroid.clone().map(|c| rational_to_f64(&c));
    let shift = offset.map(|o| f64_to_rational(o).expect("a centroid coordinate rounds finitely"));
    let centred: Vec<[Rational; 3]> = scaled
        .iter()
        .map(|c| std::array::from_fn(|k| Rational::from(&c[k] - &shift[k])))
        .collect();
    let polyhedron = hull_of(&centred);
    let sieve = SieveSize {
        size: s0.size * &t,
        frame: s0.frame,
        widths: s0.widths.map(|w| w * &t),
    };
    Ok(Grain {
        polyhedron,
        sieve,
        target,
        size_factor: t,
        offset,
        nuclei: nuclei.len(),
        quaternion: q,
    })
}

/// The hull of points that are the images of a cell's vertices under an invertible affine map.
fn hull_of(points: &[[Rational; 3]]) -> ConvexPolyhedron {
    ConvexPolyhedron::from_points(&points.iter().map(Point::from_rationals).collect::<Vec<_>>())
        .expect("an invertible affine image of a cell has volume")
}

/// `x > 0` rounded to the nearest dyadic rational with `bits` significant bits (ties up).
fn round_dyadic(x: &Rational, bits: u32) -> Rational {
    // e with 2^(bits-1) <= x 2^e < 2^bits.
    let mut e: i64 = i64::from(bits)
        - 1
        - (x.numer().significant_bits() as i64 - x.denom().significant_bits() as i64);
    let scaled = |e: i64| -> Rational {
        if e >= 0 {
            Rational::from(x << e as u32)
        } else {
            Rational::from(x >> (-e) as u32)
        }
    };
    let lo = Integer::from(1) << (bits - 1);
    let hi = Integer::from(1) << bits;
    while scaled(e) < lo {
        e += 1;
    }
    while scaled(e) >= hi {
        e -= 1;
    }
    let m = (scaled(e) + Rational::from((1, 2))).floor().numer().clone();
    let r = Rational::from(m);
    if e >= 0 {
        r >> e as u32
    } else {
        r << (-e) as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_is_exactly_orthogonal() {
        let r = rotation_matrix([3, -1, 4, 1]);
        for i in 0..3 {
            for j in 0..3 {
                let dot = (0..3).fold(Rational::new(), |acc, k| {
                    acc + Rational::from(&r[i][k] * &r[j][k])
                });
                assert_eq!(dot, Rational::from(u32::from(i == j)));
            }
        }
    }

    #[test]
    fn grains_are_reproducible_valid_and_centred() {
        let p = GrainParams {
            l_min: Rational::from((3, 2)),
            max_rejections: 200,
            ..GrainParams::default()
        };
        let g = grain(7, &p).unwrap();
        g.polyhedron.validate().unwrap();
        let (v, c) = g.polyhedron.volume_centroid();
        assert!(v > 0);
        // Step 6: the residual centroid is within half an ulp of the translation applied.
        for (ck, o) in c.iter().zip(g.offset) {
            let x = o.abs();
            let half_ulp = Rational::from_f64(x.next_up() - x).unwrap() / 2u32;
            assert!(Rational::from(ck.abs_ref()) <= half_ulp, "{ck}");
        }
        assert_eq!(grain(7, &p).unwrap().polyhedron, g.polyhedron);
        assert_ne!(grain(8, &p).unwrap().polyhedron, g.polyhedron);
        assert!(g.nuclei > 10);
        // Scaling by (2, 1, 1) doubles the volume exactly.
        let p2 = GrainParams {
            scale: [Rational::from(2), Rational::from(1), Rational::from(1)],
            ..p.clone()
        };
        assert_eq!(
            grain(7, &p2).unwrap().polyhedron.volume_centroid().0,
            v * 2u32
        );
        assert!(
            grain(
                7,
                &GrainParams {
                    l_min: Rational::new(),
                    ..p
                }
            )
            .is_err()
        );
    }
}
