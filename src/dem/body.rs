//! Rigid bodies: an exact shape in its (rounded) principal frame, correctly rounded mass and
//! inertia, and an f64 state.
//!
//! **Body frame.** For a shape P given in world coordinates: V, c and the inertia tensor I (about
//! c, unit density) are exact. The frame origin is c~, the correctly rounded f64 of c (a dyadic
//! point, so local coordinates stay short); the frame axes are the principal axes computed in MPFR
//! (Jacobi at the body precision, ascending moments, made right-handed), turned into a quaternion
//! in MPFR (Shepperd's method) and rounded to an f64 quaternion q_p. The local shape is the exact
//! image `R(q_p)^T (x - c~)` with R(q_p) = R(q)/|q|^2 the exactly orthogonal rotation of that
//! f64 quaternion ([`crate::exact::Rotation`]), so placing the body at position c~ and
//! orientation q_p gives back P exactly.
//!
//! What is rounded, and by how much: the local centre of mass is not exactly 0 but c - c~
//! rotated (at most half an ulp of c per coordinate); the local inertia tensor is not exactly
//! diagonal (its off-diagonal entries are of the order of the f64 rounding of the axes, relative
//! ~1e-16; [`Body::off_diagonal`] reports the exact largest ratio). The integrator uses the
//! position as the centre of mass and the correctly rounded diagonal of the exact local inertia
//! tensor times the density as the principal inertia, neglecting both residuals (as every f64
//! engine does).
//!
//! **World geometry** at a state (position x, orientation quaternion q, both f64): the exact image
//! `R(q) local + x` ([`crate::geometry::ConvexPolyhedron::rigid_image`]): exactly a rigid motion
//! of the local shape whatever the rounding of q (no normalisation needed for exactness).

use crate::exact::exact_f64;
use crate::exact::{Precision, Rotation, rational_to_f64};
use crate::geometry::ConvexPolyhedron;
use crate::geometry::mass::{columns_by_value, jacobi_mpfr};
use rug::{Float, Rational};

/// Which degrees of freedom the integrator moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Free: forces and torques move it.
    Free,
    /// Fixed: never moves (walls, supports).
    Fixed,
    /// Prescribed linear velocity (world frame) and angular velocity; forces do not move it
    /// (plates driven by a velocity).
    Prescribed,
}

/// A rigid body.
#[derive(Clone, Debug)]
pub struct Body {
    /// Name (from the scene file).
    pub name: String,
    /// Exact shape in the body frame.
    pub local: ConvexPolyhedron,
    /// Exact volume.
    pub volume: Rational,
    /// Material index.
    pub material: usize,
    /// Mass, correctly rounded (density x exact volume).
    pub mass: f64,
    /// Principal inertia (body frame diagonal), correctly rounded.
    pub inertia: [f64; 3],
    /// Largest |off-diagonal| / largest diagonal entry of the exact local inertia tensor.
    pub off_diagonal: f64,
    /// How it moves.
    pub motion: Motion,
    /// Blocked world-frame translations x, y, z and rotations about x, y, z (free bodies only).
    pub blocked: [bool; 6],
    /// Constant external force (world frame, N), added every step.
    pub external_force: [f64; 3],
    /// Dynamic state.
    pub state: State,
    /// False once the body has been split into pieces (it takes no further part).
    pub active: bool,
}

/// The f64 state of a body (leapfrog: velocities are at half steps).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Position of the body frame origin (the centre of mass).
    pub pos: [f64; 3],
    /// Linear velocity.
    pub vel: [f64; 3],
    /// Orientation quaternion (w, x, y, z), kept normalised in f64 by the integrator; the world
    /// geometry is exact for any value.
    pub ori: [f64; 4],
    /// Angular velocity, world frame.
    pub angvel: [f64; 3],
    /// Angular momentum, world frame (the state of the aspherical rotation scheme; the angular
    /// velocity is derived from it).
    pub angmom: [f64; 3],
}

/// Why a body could not be made.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BodyError(pub String);

impl std::fmt::Display for BodyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BodyError {}

/// The principal frame of `inertia` as an f64 quaternion (module documentation).
pub fn principal_quaternion(inertia: &[[Rational; 3]; 3], prec: Precision) -> [f64; 4] {
    let p = prec.bits();
    let (vals, vecs) = jacobi_mpfr(inertia, prec);
    let order = columns_by_value(&vals, false);
    // Columns of the body-to-world matrix: the eigenvectors, ascending.
    let mut m: [[Float; 3]; 3] =
        std::array::from_fn(|i| std::array::from_fn(|j| vecs[i][order[j]].clone()));
    let det = {
        let minor = |a: usize, b: usize| {
            Float::with_val(p, &m[1][a] * &m[2][b]) - Float::with_val(p, &m[1][b] * &m[2][a])
        };
        Float::with_val(p, &m[0][0] * minor(1, 2)) - Float::with_val(p, &m[0][1] * minor(0, 2))
            + Float::with_val(p, &m[0][2] * minor(0, 1))
    };
    if det.is_sign_negative() {
        for row in &mut m {
            row[2] = -row[2].clone();
        }
    }
    rotation_to_quaternion(&m, prec)
}

/// Shepperd's method in MPFR, each component rounded to f64 (scalar part >= 0).
fn rotation_to_quaternion(m: &[[Float; 3]; 3], prec: Precision) -> [f64; 4] {
    let p = prec.bits();
    let f = |x: &Float| Float::with_val(p, x);
    let tr = f(&m[0][0]) + &m[1][1] + &m[2][2];
    let cands = [tr.clone(), f(&m[0][0]), f(&m[1][1]), f(&m[2][2])];
    let k = (0..4)
        .max_by(|&a, &b| cands[a].partial_cmp(&cands[b]).unwrap().then(b.cmp(&a)))
        .unwrap();
    let q: [Float; 4] = match k {
        0 => {
            let s = (f(&tr) + 1u32).sqrt() * 2u32; // 4 w
            [
                f(&s) / 4u32,
                (f(&m[2][1]) - &m[1][2]) / &s,
                (f(&m[0][2]) - &m[2][0]) / &s,
                (f(&m[1][0]) - &m[0][1]) / &s,
            ]
        }
        i => {
            let (a, b, c) = match i {
                1 => (0, 1, 2),
                2 => (1, 2, 0),
                _ => (2, 0, 1),
            };
            let s = (f(&m[a][a]) - &m[b][b] - &m[c][c] + 1u32).sqrt() * 2u32; // 4 q_a
            let w = (f(&m[c][b]) - &m[b][c]) / &s;
            let qa = f(&s) / 4u32;
            let qb = (f(&m[a][b]) + &m[b][a]) / &s;
            let qc = (f(&m[a][c]) + &m[c][a]) / &s;
            let mut v = [w, Float::new(p), Float::new(p), Float::new(p)];
            v[1 + a] = qa;
            v[1 + b] = qb;
            v[1 + c] = qc;
            v
        }
    };
    let sign = if q[0].is_sign_negative() { -1.0 } else { 1.0 };
    q.map(|x| sign * x.to_f64())
}

impl Body {
    /// A free body of shape `world` (exact, world coordinates) at rest, density `density`
    /// (kg/m^3), material `material`.
    pub fn new(
        name: &str,
        world: &ConvexPolyhedron,
        density: f64,
        material: usize,
        prec: Precision,
    ) -> Result<Body, BodyError> {
        if !(density.is_finite() && density > 0.0) {
            return Err(BodyError(format!(
                "{name}: density must be positive and finite"
            )));
        }
        let m = world.mass_properties();
        let c = m.centroid.clone().map(|x| rational_to_f64(&x));
        if c.iter().any(|x| !x.is_finite()) {
            return Err(BodyError(format!("{name}: centroid beyond the f64 range")));
        }
        let q = principal_quaternion(&m.inertia, prec);
        let r = Rotation::from_f64_quaternion(q).expect("a unit quaternion rounds to non-zero");
        let rt = r.transpose();
        let zero = [Rational::new(), Rational::new(), Rational::new()];
        let shift = c.map(|x| -exact_f64(x));
        let local = world
            .rigid_image(&Rotation::identity(), &shift)
            .rigid_image(&rt, &zero);
        let lm = local.mass_properties();
        let rho = exact_f64(density);
        let mass = rational_to_f64(&Rational::from(&rho * &m.volume));
        let inertia: [f64; 3] =
            std::array::from_fn(|k| rational_to_f64(&Rational::from(&rho * &lm.inertia[k][k])));
        let largest = lm.inertia[0][0]
            .clone()
            .max(lm.inertia[1][1].clone())
            .max(lm.inertia[2][2].clone());
        let off = [(0, 1), (0, 2), (1, 2)]
            .iter()
            .map(|&(i, j)| Rational::from(lm.inertia[i][j].abs_ref()))
            .max()
            .expect("three entries");
        let off_diagonal = rational_to_f64(&(off / largest));
        if !(mass.is_finite() && mass > 0.0 && inertia.iter().all(|x| x.is_finite() && *x > 0.0)) {
            return Err(BodyError(format!(
                "{name}: mass or inertia beyond the f64 range"
            )));
        }
        Ok(Body {
            name: name.to_string(),
            local,
            volume: m.volume,
            material,
            mass,
            inertia,
            off_diagonal,
            motion: Motion::Free,
            blocked: [false; 6],
            external_force: [0.0; 3],
            state: State {
                pos: c,
                vel: [0.0; 3],
                ori: q,
                angvel: [0.0; 3],
                angmom: [0.0; 3],
            },
            active: true,
        })
    }

    /// Sets the angular velocity (world frame) and the matching angular momentum.
    pub fn set_angular_velocity(&mut self, w: [f64; 3]) {
        use super::vec::{mat_t_vec, mat_vec, quat_matrix};
        let a = quat_matrix(self.state.ori);
        let wb = mat_t_vec(&a, w);
        self.state.angvel = w;
        self.state.angmom = mat_vec(&a, std::array::from_fn(|k| self.inertia[k] * wb[k]));
    }

    /// The exact world-frame shape at the current state.
    pub fn world_shape(&self) -> ConvexPolyhedron {
        self.world_shape_mapped().0
    }

    /// [`Self::world_shape`] with the maps from local to world vertex and face indices.
    pub fn world_shape_mapped(&self) -> (ConvexPolyhedron, Vec<usize>, Vec<usize>) {
        let r = Rotation::from_f64_quaternion(self.state.ori)
            .expect("the integrator keeps the orientation finite and non-zero");
        let t = self.state.pos.map(exact_f64);
        self.local.rigid_image_mapped(&r, &t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::Point;

    fn boxed(a: f64, b: f64, c: f64, q: [f64; 4], t: [f64; 3]) -> ConvexPolyhedron {
        let r = Rotation::from_f64_quaternion(q).unwrap();
        let t = t.map(|x| Rational::from_f64(x).unwrap());
        let mut pts = Vec::new();
        for x in [0.0, a] {
            for y in [0.0, b] {
                for z in [0.0, c] {
                    let p = Point::from_f64([x, y, z]).unwrap();
                    pts.push(r.apply(&p, &t));
                }
            }
        }
        ConvexPolyhedron::from_points(&pts).unwrap()
    }

    /// The body placed at its initial state is the given shape exactly; the local frame is the
    /// principal frame (ascending moments, off-diagonal terms at rounding level); mass and
    /// inertia are the analytic values for a box.
    #[test]
    fn body_frame_round_trips_exactly() {
        let world = boxed(0.3, 0.1, 0.2, [0.9, 0.2, -0.1, 0.4], [1.5, -2.0, 0.25]);
        let b = Body::new("box", &world, 2000.0, 0, Precision::default()).unwrap();
        assert_eq!(b.world_shape(), world);
        let m = 2000.0 * 0.3 * 0.1 * 0.2;
        assert!((b.mass - m).abs() <= 1e-15 * m);
        // Ascending principal moments: about the longest axis (0.3) the smallest.
        let want = [
            m / 12.0 * (0.1f64.powi(2) + 0.2f64.powi(2)),
            m / 12.0 * (0.3f64.powi(2) + 0.1f64.powi(2)),
            m / 12.0 * (0.3f64.powi(2) + 0.2f64.powi(2)),
        ];
        for k in 0..3 {
            assert!(
                (b.inertia[k] - want[k]).abs() <= 1e-12 * want[k],
                "{k}: {:?}",
                b.inertia
            );
        }
        assert!(b.off_diagonal < 1e-14, "{}", b.off_diagonal);
        let n: f64 = b.state.ori.iter().map(|x| x * x).sum();
        assert!((n - 1.0).abs() < 1e-15);
    }
}
