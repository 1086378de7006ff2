//! Mass properties for unit density: exact volume, centroid and inertia tensor; principal
//! moments (correctly rounded f64) and principal axes (MPFR).

use super::polyhedron::ConvexPolyhedron;
use super::sturm::{Characteristic, Eigenvalues, zero_eigenvector_components};
use crate::exact::{Point, Precision, rational_to_f64};
use rug::{Float, Integer, Rational};
use std::cmp::Ordering;

/// Exact mass properties of a polyhedron of unit density.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MassProperties {
    /// Volume.
    pub volume: Rational,
    /// Centroid (centre of mass).
    pub centroid: [Rational; 3],
    /// Inertia tensor about the centroid, I = integral of (|r|^2 Id - r r^T) dV, r from the centroid.
    pub inertia: [[Rational; 3]; 3],
}

/// Principal moments and axes of an inertia tensor.
#[derive(Clone, Debug, PartialEq)]
pub struct Principal {
    /// Principal moments, ascending: the correctly rounded f64 of the exact eigenvalues.
    pub moments: [f64; 3],
    /// Unit axes (row k belongs to moment k): MPFR values at `precision` rounded to f64.
    pub axes: [[f64; 3]; 3],
    /// The MPFR precision used for the axes.
    pub precision: Precision,
}

impl ConvexPolyhedron {
    /// Exact volume and centroid only: the contact quantities, cheaper than
    /// [`Self::mass_properties`] (no second moments).
    pub fn volume_centroid(&self) -> (Rational, [Rational; 3]) {
        let m = self.moments(false);
        (m.volume(), m.centroid(self))
    }

    /// Exact volume, centroid and inertia (unit density) by decomposition into tetrahedra.
    pub fn mass_properties(&self) -> MassProperties {
        let m = self.moments(true);
        let volume = m.volume();
        let centroid = m.centroid(self);
        // Second moments about vertex 0, then about the centroid: C = S - V d d^T, d = c - v_0.
        let d: [Rational; 3] =
            [0, 1, 2].map(|i| Rational::from(&centroid[i] - &self.vertices()[0].coord(i)));
        let mut cov: [[Rational; 3]; 3] = Default::default();
        let mut slot = 0;
        for i in 0..3 {
            for j in i..3 {
                let s = Rational::from(&m.second[slot] / 120u32);
                slot += 1;
                cov[i][j] = s - Rational::from(&d[i] * &d[j]) * &volume;
                cov[j][i] = cov[i][j].clone();
            }
        }
        let trace = Rational::from(&cov[0][0] + &cov[1][1]) + &cov[2][2];
        let mut inertia: [[Rational; 3]; 3] = Default::default();
        for i in 0..3 {
            for j in 0..3 {
                inertia[i][j] = -cov[i][j].clone();
            }
            inertia[i][i] += &trace;
        }
        MassProperties {
            volume,
            centroid,
            inertia,
        }
    }

    /// Exact moments of a fan of tetrahedra from vertex 0 over every face, relative to vertex 0:
    /// 6 V, 24 x first moment and (if asked) 120 x second moments (xx, xy, xz, yy, yz, zz).
    ///
    /// Summed face by face in integers: the face's vertices and vertex 0 are put over their common
    /// denominator L_f (lcm of their homogeneous W), so with r the integer vectors relative to
    /// vertex 0 and D = det[r_a; r_b; r_c] per tetrahedron, the face contributes
    /// 6 V = sum D / L_f^3, 24 first = sum D s / L_f^4 and
    /// 120 second = sum D (r_a r_a^T + r_b r_b^T + r_c r_c^T + s s^T) / L_f^5, s = r_a + r_b + r_c
    /// (integral of x x^T over a tetrahedron 0, a, b, c = V/20 (a a^T + b b^T + c c^T + s s^T)).
    /// The face terms are then added exactly as a balanced tree. Exact.
    fn moments(&self, second: bool) -> Moments {
        let v = self.vertices();
        let n_second = if second { 6 } else { 0 };
        let mut terms: Vec<Vec<Rational>> = vec![Vec::new(); 4 + n_second];
        for f in self.faces() {
            let c = &f.corners;
            if c.contains(&0) {
                continue; // tetrahedra with the apex on their base have no volume
            }
            let mut l = v[0].homogeneous()[3].clone();
            for &i in c {
                l.lcm_mut(&v[i].homogeneous()[3]);
            }
            let scale = |p: &Point| -> [Integer; 3] {
                let h = p.homogeneous();
                let f = Integer::from(&l / &h[3]);
                [0, 1, 2].map(|k| Integer::from(&h[k] * &f))
            };
            let o = scale(&v[0]);
            let rel: Vec<[Integer; 3]> = c
                .iter()
                .map(|&i| {
                    let q = scale(&v[i]);
                    [0, 1, 2].map(|k| Integer::from(&q[k] - &o[k]))
                })
                .collect();
            let mut sums: Vec<Integer> = vec![Integer::new(); 4 + n_second];
            for k in 1..rel.len() - 1 {
                let (a, b, d) = (&rel[0], &rel[k], &rel[k + 1]);
                let det = det3_int(a, b, d);
                let s: [Integer; 3] = [0, 1, 2].map(|i| Integer::from(&a[i] + &b[i]) + &d[i]);
                for i in 0..3 {
                    sums[1 + i] += Integer::from(&s[i] * &det);
                }
                if second {
                    let mut slot = 4;
                    for i in 0..3 {
                        for j in i..3 {
                            let mut t = Integer::from(&a[i] * &a[j]);
                            t += Integer::from(&b[i] * &b[j]);
                            t += Integer::from(&d[i] * &d[j]);
                            t += Integer::from(&s[i] * &s[j]);
                            sums[slot] += t * &det;
                            slot += 1;
                        }
                    }
                }
                sums[0] += det;
            }
            let mut den = Integer::from(&l * &l) * &l;
            for (k, x) in sums.into_iter().enumerate() {
                if k == 1 || k == 4 {
                    den *= &l; // L^4 for the first moments, L^5 for the second
                }
                terms[k].push(Rational::from((x, den.clone())));
            }
        }
        let mut sums = terms.into_iter().map(tree_sum);
        let six_v = sums.next().expect("volume term");
        let first = [0, 1, 2].map(|_| sums.next().expect("first moments"));
        Moments {
            six_v,
            first,
            second: sums.collect(),
        }
    }
}

/// See [`ConvexPolyhedron::moments`].
struct Moments {
    six_v: Rational,
    first: [Rational; 3],
    second: Vec<Rational>,
}

impl Moments {
    fn volume(&self) -> Rational {
        Rational::from(&self.six_v / 6u32)
    }

    /// v_0 + first / (4 six_v).
    fn centroid(&self, p: &ConvexPolyhedron) -> [Rational; 3] {
        let den = Rational::from(&self.six_v * 4u32);
        [0, 1, 2].map(|i| Rational::from(&self.first[i] / &den) + p.vertices()[0].coord(i))
    }
}

fn det3_int(a: &[Integer; 3], b: &[Integer; 3], c: &[Integer; 3]) -> Integer {
    let m = |x: &Integer, y: &Integer| Integer::from(x * y);
    let t1 = m(&b[1], &c[2]) - m(&b[2], &c[1]);
    let t2 = m(&b[0], &c[2]) - m(&b[2], &c[0]);
    let t3 = m(&b[0], &c[1]) - m(&b[1], &c[0]);
    m(&a[0], &t1) - m(&a[1], &t2) + m(&a[2], &t3)
}

/// The exact sum of `v`, added pairwise (a balanced tree).
fn tree_sum(mut v: Vec<Rational>) -> Rational {
    if v.is_empty() {
        return Rational::new();
    }
    while v.len() > 1 {
        let mut next = Vec::with_capacity(v.len().div_ceil(2));
        let mut it = v.into_iter();
        while let Some(a) = it.next() {
            match it.next() {
                Some(b) => next.push(a + b),
                None => next.push(a),
            }
        }
        v = next;
    }
    v.pop().unwrap()
}

/// Correctly rounded eigenvalues (ascending) of a symmetric rational 3x3 matrix with non-negative
/// eigenvalues (an inertia tensor).
///
/// Repeated eigenvalues are rational and found exactly from gcd(p, p'); three simple ones are
/// counted with a Sturm chain of the characteristic polynomial p and rounded by
/// [`RootCounter::rounded_root`](super::sturm::RootCounter::rounded_root) (module
/// [`super::sturm`], shared with the principal stresses). The f64 guesses from Jacobi are only
/// candidates: every answer is certified by exact sign evaluations. An eigenvalue above
/// f64::MAX (the only way out of the f64 range for non-negative ones) is reported as infinity.
pub fn eigenvalues_rounded(m: &[[Rational; 3]; 3]) -> [f64; 3] {
    rounded_eigenvalues(m, Characteristic::of(m).eigenvalues)
}

/// [`eigenvalues_rounded`] of `m` with its eigenvalues by multiplicity already known.
fn rounded_eigenvalues(m: &[[Rational; 3]; 3], eigenvalues: Eigenvalues) -> [f64; 3] {
    match eigenvalues {
        Eigenvalues::Distinct(counter) => {
            let mut guess = approximate_eigenvalues(m);
            guess.sort_by(f64::total_cmp);
            [0, 1, 2].map(|k| counter.rounded_root(k, guess[k]).unwrap_or(f64::INFINITY))
        }
        Eigenvalues::Double { double, simple } => {
            let (r, s) = (rational_to_f64(&double), rational_to_f64(&simple));
            if r <= s { [r, r, s] } else { [s, r, r] }
        }
        Eigenvalues::Triple(r) => [rational_to_f64(&r); 3],
    }
}

/// Eigenvalue guesses for [`eigenvalues_rounded`]: Jacobi at 128 bits, rounded. Only a
/// starting point; the answer is certified exactly either way.
fn approximate_eigenvalues(m: &[[Rational; 3]; 3]) -> [f64; 3] {
    jacobi_mpfr(m, Precision(128)).0.map(|v| v.to_f64())
}

/// Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations in MPFR.
///
/// Stops when every off-diagonal entry is exactly zero at the working precision or after
/// [`JACOBI_MAX_SWEEPS`] sweeps (Jacobi converges quadratically: 256-bit accuracy needs about 6).
/// Returns (approximate eigenvalues, columns = unit eigenvectors).
pub fn jacobi_mpfr(m: &[[Rational; 3]; 3], prec: Precision) -> ([Float; 3], [[Float; 3]; 3]) {
    let p = prec.bits();
    jacobi_mpfr_floats(
        std::array::from_fn(|i| std::array::from_fn(|j| Float::with_val(p, &m[i][j]))),
        prec,
    )
}

/// [`jacobi_mpfr`] on a symmetric matrix already in MPFR.
pub fn jacobi_mpfr_floats(
    mut a: [[Float; 3]; 3],
    prec: Precision,
) -> ([Float; 3], [[Float; 3]; 3]) {
    let p = prec.bits();
    let mut v: [[Float; 3]; 3] =
        std::array::from_fn(|i| std::array::from_fn(|j| Float::with_val(p, u32::from(i == j))));
    for _ in 0..JACOBI_MAX_SWEEPS {
        if a[0][1].is_zero() && a[0][2].is_zero() && a[1][2].is_zero() {
            break;
        }
        for (i, j) in [(0, 1), (0, 2), (1, 2)] {
            if a[i][j].is_zero() {
                continue;
            }
            // theta = (a_jj - a_ii) / (2 a_ij); t = sign(theta) / (|theta| + sqrt(theta^2 + 1))
            let theta =
                Float::with_val(p, &a[j][j] - &a[i][i]) / Float::with_val(p, &a[i][j] * 2u32);
            let root = Float::with_val(p, theta.clone().square() + 1u32).sqrt();
            let mut t = Float::with_val(p, 1u32) / (Float::with_val(p, theta.abs_ref()) + root);
            if theta.is_sign_negative() {
                t = -t;
            }
            let c = Float::with_val(p, 1u32) / Float::with_val(p, t.clone().square() + 1u32).sqrt();
            let s = Float::with_val(p, &t * &c);
            // A <- J^T A J with J the rotation in the (i, j) plane; V <- V J.
            let rotate = |x: &mut Float, y: &mut Float| {
                let (x0, y0) = (x.clone(), y.clone());
                *x = Float::with_val(p, &c * &x0) - Float::with_val(p, &s * &y0);
                *y = Float::with_val(p, &s * &x0) + Float::with_val(p, &c * &y0);
            };
            for row in a.iter_mut().chain(v.iter_mut()) {
                let (left, right) = row.split_at_mut(j);
                rotate(&mut left[i], &mut right[0]);
            }
            let (top, bottom) = a.split_at_mut(j);
            for (x, y) in top[i].iter_mut().zip(bottom[0].iter_mut()) {
                rotate(x, y);
            }
            a[i][j] = Float::with_val(p, 0u32);
            a[j][i] = Float::with_val(p, 0u32);
        }
    }
    let vals = [a[0][0].clone(), a[1][1].clone(), a[2][2].clone()];
    (vals, v)
}

/// The columns of Jacobi's eigenvalues `vals` ordered by value, ascending or `descending`;
/// equal (or unordered) values keep their column order.
pub(crate) fn columns_by_value(vals: &[Float; 3], descending: bool) -> [usize; 3] {
    let mut order = [0usize, 1, 2];
    order.sort_by(|&x, &y| {
        let o = vals[x].partial_cmp(&vals[y]).unwrap_or(Ordering::Equal);
        if descending { o.reverse() } else { o }
    });
    order
}

/// Maximum number of Jacobi sweeps in [`jacobi_mpfr`].
pub const JACOBI_MAX_SWEEPS: usize = 50;

impl MassProperties {
    /// Principal moments (correctly rounded) and axes (MPFR at `prec`, then rounded to f64, exact
    /// zeros decided exactly).
    ///
    /// Axes are ordered like the moments; each is made to have a positive first non-zero f64
    /// component. For a repeated moment the axes are one orthonormal basis of its eigenspace.
    pub fn principal(&self, prec: Precision) -> Principal {
        let eigenvalues = Characteristic::of(&self.inertia).eigenvalues;
        let distinct = matches!(eigenvalues, Eigenvalues::Distinct(_));
        let moments = rounded_eigenvalues(&self.inertia, eigenvalues);
        let (vals, mut vecs) = jacobi_mpfr(&self.inertia, prec);
        let order = columns_by_value(&vals, false);
        // Three distinct eigenvalues: the components of their eigenvectors that are exactly zero
        // (decided exactly, `zero_eigenvector_components`) are set to zero and the rest
        // renormalised, so that no rounding residue stands for an exact zero (and decides the
        // sign rule below).
        if distinct {
            let zero = zero_eigenvector_components(&self.inertia);
            let p = prec.bits();
            for (rank, &col) in order.iter().enumerate() {
                if zero[rank].iter().any(|&z| z) {
                    for (row, &z) in zero[rank].iter().enumerate() {
                        if z {
                            vecs[row][col] = Float::with_val(p, 0);
                        }
                    }
                    let n2 = (0..3).fold(Float::with_val(p, 0), |acc, row| {
                        acc + Float::with_val(p, &vecs[row][col] * &vecs[row][col])
                    });
                    let norm = n2.sqrt();
                    for row in &mut vecs {
                        row[col] = Float::with_val(p, &row[col] / &norm);
                    }
                }
            }
        }
        let axes = order.map(|col| {
            let mut ax = [0, 1, 2].map(|row| vecs[row][col].to_f64());
            if ax.iter().find(|x| **x != 0.0).is_some_and(|x| *x < 0.0) {
                ax = ax.map(|x| -x);
            }
            ax.map(|x| if x == 0.0 { 0.0 } else { x })
        });
        Principal {
            moments,
            axes,
            precision: prec,
        }
    }
}

/// Integer helper used by tests: exact rational from a pair.
#[cfg(test)]
fn r(n: i64, d: i64) -> Rational {
    Rational::from((n, d))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::Point;

    fn boxp(a: i64, b: i64, c: i64) -> ConvexPolyhedron {
        let mut pts = Vec::new();
        for i in 0..8 {
            let x = [
                (i & 1) as i64 * a,
                (i >> 1 & 1) as i64 * b,
                (i >> 2 & 1) as i64 * c,
            ];
            pts.push(Point::from_rationals(&x.map(Rational::from)));
        }
        ConvexPolyhedron::from_points(&pts).unwrap()
    }

    #[test]
    fn box_mass_properties_are_analytic() {
        // Box a x b x c: V = abc, I_xx = V (b^2 + c^2) / 12.
        let m = boxp(1, 2, 3).mass_properties();
        assert_eq!(m.volume, Rational::from(6));
        assert_eq!(m.centroid, [r(1, 2), r(1, 1), r(3, 2)]);
        assert_eq!(m.inertia[0][0], r(6 * 13, 12));
        assert_eq!(m.inertia[1][1], r(6 * 10, 12));
        assert_eq!(m.inertia[2][2], r(6 * 5, 12));
        assert_eq!(m.inertia[0][1], 0);
        assert_eq!(
            boxp(1, 2, 3).volume_centroid(),
            (m.volume.clone(), m.centroid.clone())
        );
        let p = m.principal(Precision(256));
        assert_eq!(p.moments, [2.5, 5.0, 6.5]);
        assert_eq!(p.axes, [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]);
        // Cube: triple moment.
        let c = boxp(2, 2, 2).mass_properties().principal(Precision(256));
        assert_eq!(c.moments, [8.0 * 8.0 / 12.0; 3]);
    }

    #[test]
    fn unit_tetrahedron() {
        let pts: Vec<Point> = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
            .iter()
            .map(|c| Point::from_rationals(&c.map(Rational::from)))
            .collect();
        let m = ConvexPolyhedron::from_points(&pts)
            .unwrap()
            .mass_properties();
        assert_eq!(m.volume, r(1, 6));
        assert_eq!(m.centroid, [r(1, 4), r(1, 4), r(1, 4)]);
        // Known: I_xx about the centroid = 1/80, products = 1/480 (sign: -(-integral xy)).
        assert_eq!(m.inertia[0][0], r(1, 80));
        assert_eq!(m.inertia[0][1], r(1, 480));
        // Eigenvalues a - b (double) = 1/96 and a + 2b = 1/60 for a = 1/80, b = 1/480: rational.
        let p = m.principal(Precision(256));
        assert_eq!(p.moments, [1.0 / 96.0, 1.0 / 96.0, 1.0 / 60.0]);
    }

    #[test]
    fn distinct_irrational_eigenvalues_are_correctly_rounded() {
        // [[2,1,0],[1,3,1],[0,1,5]]: char. poly has three simple irrational roots.
        let m = [
            [r(2, 1), r(1, 1), r(0, 1)],
            [r(1, 1), r(3, 1), r(1, 1)],
            [r(0, 1), r(1, 1), r(5, 1)],
        ];
        let e = eigenvalues_rounded(&m);
        let (vals, _) = jacobi_mpfr(&m, Precision(512));
        let mut approx: Vec<f64> = vals.iter().map(|v| v.to_f64()).collect();
        approx.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(e.to_vec(), approx);
        assert!(e[0] < e[1] && e[1] < e[2]);
        // The bisection path (a wrong guess) is tested in `sturm`.
    }
}
