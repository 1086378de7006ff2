//! The contact law of the paper (section 3): normal force k_n V_I at the centroid of the
//! intersection along the shell-curve normal; incremental shear force with a Coulomb cap.
//!
//! **Units.** k_n: N/m^3 (force per intersection volume). k_s: N/m (shear force per tangential
//! displacement at the contact point). friction: the angle phi in radians.
//!
//! **Pair properties** (combination rules as YADE's `Ip2_PolyhedraMat_PolyhedraMat_PolyhedraPhys`,
//! named for what they are): the two grains' stiffnesses act as springs in series,
//! k = k_1 k_2 / (k_1 + k_2), for k_n and for k_s; the friction coefficient is tan(min(phi_1,
//! phi_2)) (tan correctly rounded, MPFR). YADE mapping: YADE's `young` of a `PolyhedraMat` is our
//! k_n; its `poisson` is k_s / k_n (YADE's k_s = poisson * young is used as N/m); its
//! `frictionAngle` is phi.
//!
//! **Shear** (per contact, held in that contact's state): on a new contact F_s = 0. Otherwise the
//! previous F_s is rotated as YADE does: F_s -= F_s x (n_old x n); F_s -= F_s x ((dt / 2) (n .
//! (w_A + w_B)) n); F_s -= (n . F_s) n; then F_s -= k_s dt v_t, with v_t the tangential part of
//! the relative velocity of B with respect to A at the contact point C, (v_B + w_B x (C - x_B)) -
//! (v_A + w_A x (C - x_A)). Coulomb: if |F_s| > mu |F_n| it is scaled to mu |F_n|, and the
//! energy (|F_s,trial| - |F_s|) |F_s| / k_s counted as dissipated by friction (YADE's
//! plastic-dissipation formula).
//!
//! **Forces.** n points from A towards B. B receives F = F_n n + F_s at C, A receives -F;
//! torques about each body's position (its centre of mass): (C - x) x F.

use super::vec::{V3, add, cross, dot, norm, scale, sub};
use crate::exact::rational_to_f64;
use rug::{Float, Rational};

/// A contact as seen in a step (for output and for the crushing check's loads).
#[derive(Clone, Debug, PartialEq)]
pub struct ContactRecord {
    /// Body indices, i < j.
    pub pair: (usize, usize),
    /// The forces.
    pub forces: ContactForces,
}

/// A material.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Name.
    pub name: String,
    /// Density, kg/m^3.
    pub density: f64,
    /// Volumetric normal stiffness, N/m^3.
    pub k_n: f64,
    /// Shear stiffness, N/m.
    pub k_s: f64,
    /// Friction angle, rad.
    pub friction: f64,
    /// Whether grains of this material can crush (when the scene has crushing).
    pub crushable: bool,
}

/// Properties of a pair of materials.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairProps {
    /// k_n, N/m^3.
    pub k_n: f64,
    /// k_s, N/m.
    pub k_s: f64,
    /// Friction coefficient mu = tan(phi).
    pub mu: f64,
}

/// Springs in series: a b / (a + b) in f64 (YADE's formula, its roundings); where a b or a + b
/// overflows (stiffnesses near sqrt(f64::MAX)), the exact value correctly rounded, which is at
/// most min(a, b) and so finite.
fn series(a: f64, b: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        return 0.0;
    }
    let s = a * b / (a + b);
    if s.is_finite() {
        return s;
    }
    match (Rational::from_f64(a), Rational::from_f64(b)) {
        (Some(x), Some(y)) => {
            let sum = Rational::from(&x + &y);
            rational_to_f64(&(x * y / sum))
        }
        _ => s,
    }
}

/// tan, correctly rounded (MPFR at 53 bits).
pub fn tan_correctly_rounded(x: f64) -> f64 {
    Float::with_val(53, x).tan().to_f64()
}

/// The combination rules of the module documentation.
pub fn pair_props(a: &Material, b: &Material) -> PairProps {
    PairProps {
        k_n: series(a.k_n, b.k_n),
        k_s: series(a.k_s, b.k_s),
        mu: tan_correctly_rounded(a.friction.min(b.friction)),
    }
}

/// V_I and k_n V_I, each the correctly rounded f64 of the exact value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalLoad {
    /// V_I, m^3.
    pub volume: f64,
    /// |F_n| = k_n V_I, N.
    pub f_n: f64,
}

impl NormalLoad {
    /// From the exact volume and the pair's k_n.
    pub fn exact(props: &PairProps, volume: &Rational) -> NormalLoad {
        let kn = Rational::from_f64(props.k_n).expect("finite stiffness");
        NormalLoad {
            volume: rational_to_f64(volume),
            f_n: rational_to_f64(&(kn * volume)),
        }
    }
}

/// What a contact remembers between steps.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactState {
    /// Shear force on B (N).
    pub shear: V3,
    /// Normal of the last step.
    pub normal: V3,
}

/// The forces of one overlapping pair in one step.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactForces {
    /// Contact point (correctly rounded exact centroid of P_I).
    pub point: V3,
    /// Unit normal from A towards B.
    pub normal: V3,
    /// V_I, correctly rounded.
    pub volume: f64,
    /// |F_n| = k_n V_I (the exact product correctly rounded).
    pub f_n: f64,
    /// Shear force on B.
    pub shear: V3,
    /// Total force on B (A gets the opposite).
    pub force: V3,
    /// Energy dissipated by the Coulomb cap in this step.
    pub friction_dissipation: f64,
}

/// Kinematics of one body for the law: position, velocity, angular velocity (world).
#[derive(Clone, Copy, Debug)]
pub struct Kinematics {
    /// Centre of mass.
    pub pos: V3,
    /// Velocity.
    pub vel: V3,
    /// Angular velocity.
    pub angvel: V3,
}

/// Applies the law to an overlap of volume `volume` (exact) at `point`, normal `normal`; updates
/// `state` (None: a new contact).
#[allow(clippy::too_many_arguments)] // the law's inputs, each named as in the paper
pub fn apply_law(
    props: &PairProps,
    volume: NormalLoad,
    point: V3,
    normal: V3,
    a: &Kinematics,
    b: &Kinematics,
    state: Option<&ContactState>,
    dt: f64,
) -> (ContactForces, ContactState) {
    let f_n = volume.f_n;
    let mut fs = match state {
        None => [0.0; 3],
        Some(s) => {
            let mut fs = s.shear;
            fs = sub(fs, cross(fs, cross(s.normal, normal)));
            let spin = scale(dt / 2.0 * dot(normal, add(a.angvel, b.angvel)), normal);
            fs = sub(fs, cross(fs, spin));
            sub(fs, scale(dot(normal, fs), normal))
        }
    };
    let va = add(a.vel, cross(a.angvel, sub(point, a.pos)));
    let vb = add(b.vel, cross(b.angvel, sub(point, b.pos)));
    let rel = sub(vb, va);
    let vt = sub(rel, scale(dot(normal, rel), normal));
    fs = sub(fs, scale(props.k_s * dt, vt));
    let cap = props.mu * f_n;
    let trial = norm(fs);
    let mut dissipated = 0.0;
    if trial > cap {
        let scaled = if trial > 0.0 {
            scale(cap / trial, fs)
        } else {
            fs
        };
        if props.k_s > 0.0 {
            dissipated = (trial - cap) * cap / props.k_s;
        }
        fs = scaled;
    }
    let force = add(scale(f_n, normal), fs);
    (
        ContactForces {
            point,
            normal,
            volume: volume.volume,
            f_n,
            shear: fs,
            force,
            friction_dissipation: dissipated,
        },
        ContactState { shear: fs, normal },
    )
}
