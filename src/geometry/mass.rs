//! Mass properties for unit density: exact volume, centroid and inertia tensor; principal
//! moments (correctly rounded f64) and principal axes (MPFR).

use super::polyhedron::ConvexPolyhedron;
use crate::exact::{Precision, rational_to_f64};
use rug::{Float, Rational};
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
    /// Exact volume, centroid and inertia by decomposition into tetrahedra (a fan over each face
    /// from the first vertex). Integral of x x^T over a tetrahedron with vertices 0, a, b, c:
    /// V/20 (a a^T + b b^T + c c^T + s s^T), s = a + b + c.
    pub fn mass_properties(&self) -> MassProperties {
        let v = self.vertices();
        let r = v[0].coords();
        let rel: Vec<[Rational; 3]> =
            v.iter().map(|p| { let c = p.coords(); [0, 1, 2].map(|i| Rational::from(&c[i] - &r[i])) }).collect();
        let mut six_v = Rational::new();
        let mut first = [Rational::new(), Rational::new(), Rational::new()]; // times 24
        let mut second: [[Rational; 3]; 3] = Default::default(); // times 120
        for f in self.faces() {
            let c = &f.corners;
            for k in 1..c.len() - 1 {
                let (a, b, d) = (&rel[c[0]], &rel[c[k]], &rel[c[k + 1]]);
                let det = det3(a, b, d);
                if det == 0 {
                    continue;
                }
                let s: [Rational; 3] = [0, 1, 2].map(|i| Rational::from(&a[i] + &b[i]) + &d[i]);
                for i in 0..3 {
                    first[i] += Rational::from(&det * &s[i]);
                    for j in i..3 {
                        let mut t = Rational::from(&a[i] * &a[j]);
                        t += Rational::from(&b[i] * &b[j]);
                        t += Rational::from(&d[i] * &d[j]);
                        t += Rational::from(&s[i] * &s[j]);
                        second[i][j] += t * &det;
                    }
                }
                six_v += det;
            }
        }
        let volume = Rational::from(&six_v / 6u32);
        // centroid offset = first / 24 / V = first / (4 * six_v)
        let off: [Rational; 3] = [0, 1, 2].map(|i| Rational::from(&first[i] / &six_v) / 4u32);
        let mut cov: [[Rational; 3]; 3] = Default::default();
        for i in 0..3 {
            for j in i..3 {
                let s = Rational::from(&second[i][j] / 120u32);
                let shift = Rational::from(&off[i] * &off[j]) * &volume;
                cov[i][j] = s - shift;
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
        let centroid = [0, 1, 2].map(|i| Rational::from(&r[i] + &off[i]));
        MassProperties { volume, centroid, inertia }
    }
}

fn det3(a: &[Rational; 3], b: &[Rational; 3], c: &[Rational; 3]) -> Rational {
    let m = |x: &Rational, y: &Rational| Rational::from(x * y);
    let t1 = m(&b[1], &c[2]) - m(&b[2], &c[1]);
    let t2 = m(&b[0], &c[2]) - m(&b[2], &c[0]);
    let t3 = m(&b[0], &c[1]) - m(&b[1], &c[0]);
    m(&a[0], &t1) - m(&a[1], &t2) + m(&a[2], &t3)
}

/// A polynomial with rational coefficients, lowest degree first.
#[derive(Clone, Debug)]
struct Poly(Vec<Rational>);

impl Poly {
    fn trim(mut self) -> Poly {
        while self.0.len() > 1 && self.0.last().is_some_and(|c| *c == 0) {
            self.0.pop();
        }
        self
    }
    fn degree(&self) -> usize {
        self.0.len() - 1
    }
    fn eval(&self, x: &Rational) -> Rational {
        let mut acc = Rational::new();
        for c in self.0.iter().rev() {
            acc *= x;
            acc += c;
        }
        acc
    }
    fn derivative(&self) -> Poly {
        Poly((1..self.0.len()).map(|i| Rational::from(&self.0[i] * i as u32)).collect()).trim()
    }
    /// Remainder of self divided by `d` (d non-zero).
    fn rem(&self, d: &Poly) -> Poly {
        let mut r = self.0.clone();
        let dd = d.degree();
        let lead = d.0[dd].clone();
        while r.len() > dd && !(r.len() == 1 && r[0] == 0) {
            let k = r.len() - 1;
            let f = Rational::from(&r[k] / &lead);
            for i in 0..=dd {
                r[k - dd + i] -= Rational::from(&f * &d.0[i]);
            }
            r.pop();
            if r.is_empty() {
                r.push(Rational::new());
            }
        }
        Poly(r).trim()
    }
    fn is_zero(&self) -> bool {
        self.0.len() == 1 && self.0[0] == 0
    }
}

/// Sturm chain of a square-free polynomial.
fn sturm_chain(p: &Poly) -> Vec<Poly> {
    let mut chain = vec![p.clone(), p.derivative()];
    loop {
        let n = chain.len();
        let r = chain[n - 2].rem(&chain[n - 1]);
        if r.is_zero() {
            break;
        }
        chain.push(Poly(r.0.into_iter().map(|c| -c).collect()));
    }
    chain
}

fn sign_changes(values: impl Iterator<Item = Ordering>) -> usize {
    let mut last = Ordering::Equal;
    let mut n = 0;
    for s in values.filter(|s| *s != Ordering::Equal) {
        if last != Ordering::Equal && s != last {
            n += 1;
        }
        last = s;
    }
    n
}

/// Number of distinct real roots `<= x` of the square-free polynomial with Sturm chain `chain`.
fn roots_at_most(chain: &[Poly], x: &Rational) -> usize {
    let at_minus_inf = sign_changes(chain.iter().map(|p| {
        let lead = p.0[p.degree()].cmp0();
        if p.degree() % 2 == 1 { lead.reverse() } else { lead }
    }));
    at_minus_inf - sign_changes(chain.iter().map(|p| p.eval(x).cmp0()))
}

/// The correctly rounded f64 of the `k`-th smallest (0-based) non-negative root of a square-free
/// polynomial, by bisection over f64 bit patterns with exact Sturm counts, then an exact
/// comparison with the midpoint between the two bracketing f64s (ties to even).
fn rounded_root(chain: &[Poly], k: usize) -> f64 {
    let value = |bits: u64| Rational::from_f64(f64::from_bits(bits)).unwrap();
    // Precondition (inertia tensors): no negative root, so the k-th root is the (k+1)-th from -inf.
    let target = k + 1;
    let (mut lo, mut hi) = (0u64, f64::MAX.to_bits());
    if roots_at_most(chain, &value(hi)) < target {
        return f64::INFINITY;
    }
    // Invariant: N(value(hi)) >= target, N(value(lo)) < target unless lo == 0 holds it.
    if roots_at_most(chain, &value(0)) >= target {
        return 0.0;
    }
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if roots_at_most(chain, &value(mid)) >= target {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    // Root in (value(lo), value(hi)].
    let (xl, xh) = (value(lo), value(hi));
    if chain[0].eval(&xh) == 0 && roots_at_most(chain, &xh) == target {
        return f64::from_bits(hi);
    }
    let m = Rational::from(&xl + &xh) / 2u32;
    let at_m = roots_at_most(chain, &m);
    let root_at_m = chain[0].eval(&m) == 0;
    let below_m = at_m - usize::from(root_at_m);
    if below_m >= target {
        f64::from_bits(lo)
    } else if at_m >= target {
        // Exact tie: even significand.
        if lo & 1 == 0 { f64::from_bits(lo) } else { f64::from_bits(hi) }
    } else {
        f64::from_bits(hi)
    }
}

/// Correctly rounded eigenvalues (ascending) of a symmetric rational 3x3 matrix with non-negative
/// eigenvalues (an inertia tensor).
///
/// Repeated eigenvalues are rational and found exactly from gcd(p, p'); three simple ones are
/// isolated with a Sturm chain of the characteristic polynomial p and rounded by
/// [`rounded_root`]. No floating-point decision anywhere.
pub fn eigenvalues_rounded(m: &[[Rational; 3]; 3]) -> [f64; 3] {
    let mul = |a: &Rational, b: &Rational| Rational::from(a * b);
    let tr = Rational::from(&m[0][0] + &m[1][1]) + &m[2][2];
    let minors = mul(&m[0][0], &m[1][1]) - mul(&m[0][1], &m[1][0]) + mul(&m[0][0], &m[2][2])
        - mul(&m[0][2], &m[2][0])
        + mul(&m[1][1], &m[2][2])
        - mul(&m[1][2], &m[2][1]);
    let det = det3(&m[0], &m[1], &m[2]);
    // p(x) = x^3 - tr x^2 + minors x - det
    let p = Poly(vec![-det, minors, -tr.clone(), Rational::from(1)]);
    let dp = p.derivative();
    // gcd(p, p') by Euclid.
    let (mut a, mut b) = (p.clone(), dp);
    while !b.is_zero() {
        let r = a.rem(&b);
        a = b;
        b = r;
    }
    match a.degree() {
        0 => {
            let chain = sturm_chain(&p);
            [0, 1, 2].map(|k| rounded_root(&chain, k))
        }
        1 => {
            // (x - r)^2 (x - s): r is the root of the gcd, s = tr - 2 r.
            let r = -Rational::from(&a.0[0] / &a.0[1]);
            let s = tr - Rational::from(&r * 2u32);
            let (r, s) = (rational_to_f64(&r), rational_to_f64(&s));
            if r <= s { [r, r, s] } else { [s, r, r] }
        }
        _ => {
            let r = rational_to_f64(&(tr / 3u32));
            [r, r, r]
        }
    }
}

/// Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations in MPFR.
///
/// Stops when every off-diagonal entry is exactly zero at the working precision or after
/// [`JACOBI_MAX_SWEEPS`] sweeps (Jacobi converges quadratically: 256-bit accuracy needs about 6).
/// Returns (approximate eigenvalues, columns = unit eigenvectors).
pub fn jacobi_mpfr(m: &[[Rational; 3]; 3], prec: Precision) -> ([Float; 3], [[Float; 3]; 3]) {
    let p = prec.bits();
    let mut a: [[Float; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| Float::with_val(p, &m[i][j])));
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
            let theta = Float::with_val(p, &a[j][j] - &a[i][i]) / Float::with_val(p, &a[i][j] * 2u32);
            let root = Float::with_val(p, theta.clone().square() + 1u32).sqrt();
            let mut t = Float::with_val(p, 1u32) / (Float::with_val(p, theta.abs_ref()) + root);
            if theta.is_sign_negative() {
                t = -t;
            }
            let c = Float::with_val(p, 1u32) / Float::with_val(p, t.clone().square() + 1u32).sqrt();
            let s = Float::with_val(p, &t * &c);
            // A <- J^T A J with J the rotation in the (i, j) plane.
            for k in 0..3 {
                let aki = a[k][i].clone();
                let akj = a[k][j].clone();
                a[k][i] = Float::with_val(p, &c * &aki) - Float::with_val(p, &s * &akj);
                a[k][j] = Float::with_val(p, &s * &aki) + Float::with_val(p, &c * &akj);
            }
            for k in 0..3 {
                let aik = a[i][k].clone();
                let ajk = a[j][k].clone();
                a[i][k] = Float::with_val(p, &c * &aik) - Float::with_val(p, &s * &ajk);
                a[j][k] = Float::with_val(p, &s * &aik) + Float::with_val(p, &c * &ajk);
            }
            a[i][j] = Float::with_val(p, 0u32);
            a[j][i] = Float::with_val(p, 0u32);
            for k in 0..3 {
                let vki = v[k][i].clone();
                let vkj = v[k][j].clone();
                v[k][i] = Float::with_val(p, &c * &vki) - Float::with_val(p, &s * &vkj);
                v[k][j] = Float::with_val(p, &s * &vki) + Float::with_val(p, &c * &vkj);
            }
        }
    }
    let vals = [a[0][0].clone(), a[1][1].clone(), a[2][2].clone()];
    (vals, v)
}

/// Maximum number of Jacobi sweeps in [`jacobi_mpfr`].
pub const JACOBI_MAX_SWEEPS: usize = 50;

impl MassProperties {
    /// Principal moments (correctly rounded) and axes (MPFR at `prec`, then rounded to f64).
    ///
    /// Axes are ordered like the moments; each is made to have a positive first non-zero f64
    /// component. For a repeated moment the axes are one orthonormal basis of its eigenspace.
    pub fn principal(&self, prec: Precision) -> Principal {
        let moments = eigenvalues_rounded(&self.inertia);
        let (vals, vecs) = jacobi_mpfr(&self.inertia, prec);
        let mut order = [0usize, 1, 2];
        order.sort_by(|&x, &y| vals[x].partial_cmp(&vals[y]).unwrap_or(Ordering::Equal).then(x.cmp(&y)));
        let axes = order.map(|col| {
            let mut ax = [0, 1, 2].map(|row| vecs[row][col].to_f64());
            if ax.iter().find(|x| **x != 0.0).is_some_and(|x| *x < 0.0) {
                ax = ax.map(|x| -x);
            }
            ax.map(|x| if x == 0.0 { 0.0 } else { x })
        });
        Principal { moments, axes, precision: prec }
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
            let x = [(i & 1) as i64 * a, (i >> 1 & 1) as i64 * b, (i >> 2 & 1) as i64 * c];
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
        let m = ConvexPolyhedron::from_points(&pts).unwrap().mass_properties();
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
        let m = [[r(2, 1), r(1, 1), r(0, 1)], [r(1, 1), r(3, 1), r(1, 1)], [r(0, 1), r(1, 1), r(5, 1)]];
        let e = eigenvalues_rounded(&m);
        let (vals, _) = jacobi_mpfr(&m, Precision(512));
        let mut approx: Vec<f64> = vals.iter().map(|v| v.to_f64()).collect();
        approx.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(e.to_vec(), approx);
        assert!(e[0] < e[1] && e[1] < e[2]);
    }
}
