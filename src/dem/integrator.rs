//! The integrator: leapfrog as YADE's `NewtonIntegrator`, with local non-viscous damping and the
//! exact-aspherical rotation scheme (YADE's `exactAsphericalRot`, after Omelyan 1998).
//!
//! Per free body, with F the total force (contacts + m g + external) and T the contact torque:
//! - **translation**: a = F / m (zero along blocked axes); damping (YADE's `cundallDamp2nd`):
//!   a_k <- a_k (1 - d sgn(a_k (v_k + a_k dt / 2))); v(t + dt/2) = v(t - dt/2) + dt a;
//!   x(t + dt) = x(t) + dt v(t + dt/2);
//! - **rotation**: T_k <- T_k (1 - d sgn(T_k w_k)) (YADE's `cundallDamp1st`, world frame, zero
//!   along blocked rotations); with A the body-to-world matrix of q(t), L the world angular
//!   momentum at t - dt/2 and I the principal inertia: L_n = L + dt T / 2, w_b = A^T L_n / I,
//!   q_half = q + dt/2 dq/dt(w_b, q); L <- L + dt T; w_b' = A^T L / I;
//!   q(t + dt) = normalise(q + dt dq/dt(w_b', q_half)); w(t + dt/2) = A(q(t + dt)) w_b' (world).
//!   dq/dt(w, q) = q (0, w) / 2 (YADE's `DotQ`).
//!   As in YADE, the half-step body angular velocity w_b' is taken in the frame of q(t), not of
//!   q_half: the orientation update is first order, and the kinetic energy of a free asymmetric
//!   body is kept to O(|w| dt) (halving dt halves its deviation; `tests/analytic.rs`), while the
//!   world angular momentum is kept to rounding.
//!
//! **Energy bookkeeping** (J), per step with v̄ = (v(t - dt/2) + v(t + dt/2)) / 2 and w̄ likewise:
//! the work of each force part over the step is part . v̄ dt (torques: . w̄ dt). For translation
//! this is exact bookkeeping of the half-step kinetic energy: (m/2)(|v+|^2 - |v-|^2) = m (v+ - v-)
//! . v̄ = (dt a) m . v̄. Kept: the work of contact forces and torques (`contact_work`), of
//! gravity, of external forces and of damping (whose negative is the energy it dissipated), and
//! the friction dissipation of the Coulomb cap (law). Balance: kinetic + gravity potential -
//! contact work - damping work - external work = constant up to the rotation scheme's error and
//! rounding ([`Energy`]).

use super::body::Body;
use super::params::Params;
use super::vec::{V3, add, dot, dot_q, mat_t_vec, mat_vec, normalized, quat_matrix, scale, sub};

/// Accumulated energies (module documentation).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energy {
    /// Work done by contact forces and torques on the bodies.
    pub contact_work: f64,
    /// Work done by gravity.
    pub gravity_work: f64,
    /// Work done by the bodies' external forces.
    pub external_work: f64,
    /// Work done by damping (negative: energy removed).
    pub damping_work: f64,
    /// Energy dissipated by the Coulomb cap (YADE's formula), included in -contact_work.
    pub friction: f64,
    /// Kinetic energy (translation) carried away by pieces removed after crushing.
    pub removed_kinetic: f64,
}

fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Kinetic energy of a body (translation + rotation about its principal axes).
pub fn kinetic(b: &Body) -> f64 {
    let s = &b.state;
    let a = quat_matrix(s.ori);
    let wb = mat_t_vec(&a, s.angvel);
    let rot: f64 = (0..3).map(|k| b.inertia[k] * wb[k] * wb[k]).sum();
    0.5 * b.mass * dot(s.vel, s.vel) + 0.5 * rot
}

/// Moves a prescribed body with its velocities (orientation by the same quaternion rule).
pub fn move_prescribed(b: &mut Body, dt: f64) {
    let s = &mut b.state;
    s.pos = add(s.pos, scale(dt, s.vel));
    let a = quat_matrix(s.ori);
    let wb = mat_t_vec(&a, s.angvel);
    let dq = dot_q(wb, s.ori);
    s.ori = normalized(std::array::from_fn(|k| s.ori[k] + dt * dq[k]));
}

/// Sine and cosine, correctly rounded (MPFR at 53 bits).
fn sin_cos(x: f64) -> (f64, f64) {
    let f = rug::Float::with_val(53, x);
    let (s, c) = f.sin_cos(rug::Float::new(53));
    (s.to_f64(), c.to_f64())
}

/// Hamilton product a b.
fn qmul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// One leapfrog step of a free body under the force `f` (contacts + external, without gravity)
/// and the contact torque `t`.
pub fn integrate_body(b: &mut Body, f: V3, t: V3, p: &Params, e: &mut Energy) {
    let dt = p.dt;
    let d = p.damping;
    let m = b.mass;
    let blocked = b.blocked;
    let s = &mut b.state;
    // Translation: a = F / m + g on free axes (YADE's dampGravity = True), then damping.
    let mut a: V3 = std::array::from_fn(|k| {
        if blocked[k] {
            0.0
        } else {
            f[k] / m + p.gravity[k]
        }
    });
    let undamped = a;
    for k in 0..3 {
        a[k] *= 1.0 - d * sgn(a[k] * (s.vel[k] + 0.5 * dt * a[k]));
    }
    let v_old = s.vel;
    s.vel = add(s.vel, scale(dt, a));
    s.pos = add(s.pos, scale(dt, s.vel));
    let vbar = scale(0.5, add(v_old, s.vel));
    let free = |x: V3| -> V3 { std::array::from_fn(|k| if blocked[k] { 0.0 } else { x[k] }) };
    let contact_force = free(sub(f, b.external_force));
    e.contact_work += dt * dot(contact_force, vbar);
    e.gravity_work += dt * m * dot(free(p.gravity), vbar);
    e.external_work += dt * dot(free(b.external_force), vbar);
    e.damping_work += dt * m * dot(sub(a, undamped), vbar);
    // Rotation.
    let w_old = s.angvel;
    let (applied, damped): (V3, V3) = if blocked[3..].iter().any(|&x| x) {
        // Some rotation blocked: YADE's spherical scheme (alpha = T / I componentwise in the
        // world frame, damped like the translation, rotation by the angle |w| dt).
        let mut alpha: V3 = std::array::from_fn(|k| {
            if blocked[3 + k] {
                0.0
            } else {
                t[k] / b.inertia[k]
            }
        });
        let und = alpha;
        for k in 0..3 {
            alpha[k] *= 1.0 - d * sgn(alpha[k] * (s.angvel[k] + 0.5 * dt * alpha[k]));
        }
        s.angvel = add(s.angvel, scale(dt, alpha));
        let wn = super::vec::norm(s.angvel);
        if wn > 0.0 {
            let (sn, cs) = sin_cos(wn * dt / 2.0);
            let axis = scale(sn / wn, s.angvel);
            s.ori = normalized(qmul([cs, axis[0], axis[1], axis[2]], s.ori));
        }
        let a = quat_matrix(s.ori);
        let wb = mat_t_vec(&a, s.angvel);
        s.angmom = mat_vec(&a, std::array::from_fn(|k| b.inertia[k] * wb[k]));
        let to_torque = |x: V3| -> V3 { std::array::from_fn(|k| x[k] * b.inertia[k]) };
        let applied: V3 = std::array::from_fn(|k| if blocked[3 + k] { 0.0 } else { t[k] });
        (applied, sub(to_torque(alpha), to_torque(und)))
    } else {
        // YADE's leapfrogAsphericalRotate with cundallDamp1st on the torque.
        let mut torque = t;
        for k in 0..3 {
            torque[k] *= 1.0 - d * sgn(torque[k] * s.angvel[k]);
        }
        let am = quat_matrix(s.ori);
        let l_n = add(s.angmom, scale(dt / 2.0, torque));
        let lb_n = mat_t_vec(&am, l_n);
        let wb_n: V3 = std::array::from_fn(|k| lb_n[k] / b.inertia[k]);
        let dq_n = dot_q(wb_n, s.ori);
        let q_half: [f64; 4] = std::array::from_fn(|k| s.ori[k] + dt / 2.0 * dq_n[k]);
        s.angmom = add(s.angmom, scale(dt, torque));
        let lb_half = mat_t_vec(&am, s.angmom);
        let wb_half: V3 = std::array::from_fn(|k| lb_half[k] / b.inertia[k]);
        let dq_half = dot_q(wb_half, q_half);
        s.ori = normalized(std::array::from_fn(|k| s.ori[k] + dt * dq_half[k]));
        s.angvel = mat_vec(&quat_matrix(s.ori), wb_half);
        (t, sub(torque, t))
    };
    let wbar = scale(0.5, add(w_old, s.angvel));
    e.contact_work += dt * dot(applied, wbar);
    e.damping_work += dt * dot(damped, wbar);
}
