//! The engine against closed forms. Each tolerance is derived from the integrator's known error
//! (the leapfrog's exact discrete solution of a linear spring, the phase error of sampling a
//! contact at step boundaries, the rotation scheme's per-step angle) or, where the discrete
//! solution is exact, from f64 rounding alone; the derivation is next to each bound.
//!
//! The leapfrog (`src/dem/integrator.rs`): forces at the positions x_n, then v_{n+1/2} =
//! v_{n-1/2} + dt a_n and x_{n+1} = x_n + dt v_{n+1/2}; a body's velocity in the state is the
//! half-step one. For a linear spring of angular frequency w this is the recurrence
//! u_{n+1} - 2 u_n + u_{n-1} = -(w dt)^2 u_n, solved exactly by sampled sinusoids of the
//! frequency w' with sin(w' dt / 2) = w dt / 2, and it keeps Q_n = v_{n-1/2} v_{n+1/2} + w^2 u_n^2
//! exactly constant.

use polyoracle::dem::ContactState;
use polyoracle::dem::Scene;
use polyoracle::dem::parse_scene;
use serde_json::{Value, json};

const EPS: f64 = f64::EPSILON;

mod common;
use common::{V3, cross, dot, norm, sub};

fn scene(doc: &Value) -> Scene {
    parse_scene(doc).expect("a valid scene").scene
}

/// The body-to-world matrix of a unit quaternion (w, x, y, z), written out here from its
/// definition, not taken from the engine.
fn rotation(q: [f64; 4]) -> [[f64; 3]; 3] {
    let [w, x, y, z] = q;
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

fn mat_vec(m: &[[f64; 3]; 3], v: V3) -> V3 {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

fn mat_t_vec(m: &[[f64; 3]; 3], v: V3) -> V3 {
    std::array::from_fn(|k| m[0][k] * v[0] + m[1][k] * v[1] + m[2][k] * v[2])
}

/// A free box in empty space with gravity and no damping: the leapfrog is exact for a constant
/// acceleration. With v_{-1/2} = v0 (the state's initial velocity), after N steps
/// v = v0 + N dt g and x = x0 + N dt v0 + dt^2 g N (N + 1) / 2 exactly; the only error is f64
/// rounding: at most one half-ulp per operation, two operations per step on each of v and x, and
/// the velocity errors carried into x, so |error of v| <= 2 N eps |v|max and |error of x| <=
/// 2 N eps (|x|max + N dt |v|max). The bound allowed is twice that.
#[test]
fn free_fall_is_the_leapfrog_closed_form() {
    let (dt, n) = (1e-4, 3000u32);
    let v0 = [0.3, -0.2, 1.5];
    let g = [0.0, 0.0, -9.81];
    let mut s = scene(
        &json!({"format": "polyoracle-scene/1", "name": "fall", "dt": dt, "steps": n,
        "gravity": g, "damping": 0,
        "materials": [{"name": "m", "density": 2600, "k_n": 1e9}],
        "bodies": [{"name": "b", "material": "m",
            "shape": {"box": [["-1/100", "-1/50", "-3/100"], ["1/100", "1/50", "3/100"]], "offset": [0, 0, 2]},
            "velocity": v0}]}),
    );
    let x0 = s.bodies[0].state.pos;
    let (mut vmax, mut xmax) = (norm(v0), norm(x0));
    for _ in 0..n {
        s.advance().unwrap();
        vmax = vmax.max(norm(s.bodies[0].state.vel));
        xmax = xmax.max(norm(s.bodies[0].state.pos));
    }
    let nf = f64::from(n);
    let bv = 4.0 * nf * EPS * vmax;
    let bx = 4.0 * nf * EPS * (xmax + nf * dt * vmax);
    let st = &s.bodies[0].state;
    for k in 0..3 {
        let v = v0[k] + nf * dt * g[k];
        let x = x0[k] + nf * dt * v0[k] + dt * dt * g[k] * nf * (nf + 1.0) / 2.0;
        assert!((st.vel[k] - v).abs() <= bv, "v[{k}] {} vs {v}", st.vel[k]);
        assert!((st.pos[k] - x).abs() <= bx, "x[{k}] {} vs {x}", st.pos[k]);
    }
    assert!(s.last_contacts.is_empty());
    assert_eq!(st.angvel, [0.0; 3]);
}

/// Two cubes face on: A of side 40 mm, B of side 30 mm, B's face inside A's, so V_I = (30 mm)^2
/// delta for an overlap delta and the volumetric law is a linear spring of stiffness
/// k = k_n A with k_n the pair's (springs in series: k_n / 2 for one material). Velocities are
/// set so that the total momentum is zero (the centre of mass at rest).
struct HeadOn {
    scene: Scene,
    /// Relative approach speed (m/s).
    speed: f64,
    /// Spring stiffness k (N/m) and reduced mass m* (kg).
    k: f64,
    m_star: f64,
}

fn head_on(dt: f64, damping: f64) -> HeadOn {
    let mut s = scene(
        &json!({"format": "polyoracle-scene/1", "name": "head_on", "dt": dt,
        "steps": 1, "gravity": [0, 0, 0], "damping": damping,
        "materials": [{"name": "m", "density": 2600, "k_n": 1e10}],
        "bodies": [
            {"name": "a", "material": "m", "shape": {"box": [["-1/50", "-1/50", "-1/50"], ["1/50", "1/50", "1/50"]]}},
            {"name": "b", "material": "m", "shape": {"box": [["-3/200", "-3/200", "-3/200"], ["3/200", "3/200", "3/200"]], "offset": ["351/10000", 0, 0]}}]}),
    );
    let (ma, mb) = (s.bodies[0].mass, s.bodies[1].mass);
    let speed = 1.0;
    s.bodies[0].state.vel = [speed * mb / (ma + mb), 0.0, 0.0];
    s.bodies[1].state.vel = [-speed * ma / (ma + mb), 0.0, 0.0];
    HeadOn {
        scene: s,
        speed,
        k: 1e10 / 2.0 * 9e-4,
        m_star: ma * mb / (ma + mb),
    }
}

/// What one head-on collision did, step by step.
struct Collision {
    /// Steps with a contact record (the forces were computed at an overlapping x_n).
    contact_steps: u32,
    /// Relative velocity v_B - v_A along x before and after.
    before: f64,
    after: f64,
    /// Largest relative deviation of the shadow energy (below) from the initial kinetic energy.
    shadow_deviation: f64,
    /// Largest |total momentum| and the momentum scale m |v| it is relative to.
    momentum: f64,
    momentum_scale: f64,
}

fn collide(mut h: HeadOn) -> Collision {
    let s = &mut h.scene;
    let (ma, mb) = (s.bodies[0].mass, s.bodies[1].mass);
    let ke = |s: &Scene| {
        0.5 * ma * dot(s.bodies[0].state.vel, s.bodies[0].state.vel)
            + 0.5 * mb * dot(s.bodies[1].state.vel, s.bodies[1].state.vel)
    };
    let ke0 = ke(s);
    let before = s.bodies[1].state.vel[0] - s.bodies[0].state.vel[0];
    let overlap =
        |s: &Scene| (s.bodies[0].state.pos[0] + 0.02) - (s.bodies[1].state.pos[0] - 0.015);
    let (mut contact_steps, mut shadow_deviation, mut momentum) = (0u32, 0.0f64, 0.0f64);
    let mut separated_for = 0;
    let mut step = 0;
    while separated_for < 3 {
        let v_before = [s.bodies[0].state.vel, s.bodies[1].state.vel];
        let delta = overlap(s);
        s.advance().unwrap();
        step += 1;
        assert!(step < 100_000, "the cubes never separated");
        if s.last_contacts.is_empty() {
            if contact_steps > 0 {
                separated_for += 1;
            }
        } else {
            contact_steps += 1;
            // The volumetric law's elastic energy from its own integral: k_n V_I = k delta,
            // so E = k delta^2 / 2 at x_n; the kinetic part in the leapfrog's invariant form
            // (m/2) v_{n-1/2} . v_{n+1/2}, summed over the bodies (equal to m*/2 v_rel- v_rel+
            // with the centre of mass at rest).
            let kin: f64 = (0..2)
                .map(|i| 0.5 * s.bodies[i].mass * dot(v_before[i], s.bodies[i].state.vel))
                .sum();
            let shadow = kin + 0.5 * h.k * delta.max(0.0) * delta.max(0.0);
            shadow_deviation = shadow_deviation.max((shadow - ke0).abs() / ke0);
        }
        let p = ma * s.bodies[0].state.vel[0] + mb * s.bodies[1].state.vel[0];
        momentum = momentum.max(p.abs());
        // Nothing but the x axis moves: no torque, no transverse force.
        for b in &s.bodies {
            assert_eq!((b.state.vel[1], b.state.vel[2]), (0.0, 0.0));
            assert_eq!(b.state.angvel, [0.0; 3]);
        }
    }
    let after = s.bodies[1].state.vel[0] - s.bodies[0].state.vel[0];
    Collision {
        contact_steps,
        before,
        after,
        shadow_deviation,
        momentum,
        momentum_scale: ma * s.bodies[0].state.vel[0].abs().max(h.speed),
    }
}

/// The discrete frequency w' of the leapfrog for a spring of frequency w: sin(w' dt/2) = w dt/2.
fn leapfrog_frequency(w: f64, dt: f64) -> f64 {
    2.0 * (w * dt / 2.0).asin() / dt
}

/// Contact duration pi sqrt(m*/k) and elastic exit velocities, at two time steps.
///
/// Duration: inside the contact the overlap is a sampled sinusoid of frequency w' (module
/// documentation) through the last sample before the contact and the first one in it, so the
/// steps with a positive overlap are the integers in an open interval of length P = pi / (w' dt):
/// their count is within 1 of P. Against the continuous pi / w the bound adds the frequency
/// error pi / w' - pi / w <= (pi / w) (w dt)^2 / 24 (to first order; bound doubled).
///
/// Exit velocity: the relative velocities on entry and exit are the sinusoid's slopes between
/// two samples, 2 C sin(w' dt/2) cos(theta) / dt, with the phase theta of the midpoint within
/// w' dt / 2 of a zero crossing at both ends, so |v_out / v_in| lies in [cos(w' dt/2),
/// 1 / cos(w' dt/2)]; rounding adds ~1e-13 (allowed: 1e-12).
///
/// Energy: the leapfrog's invariant Q (module documentation) with the elastic energy
/// k delta^2 / 2 of the volumetric law: exactly constant inside the contact; the step that
/// enters it changes it by w^2 delta (delta - dt v) with 0 < delta <= dt v, at most
/// (w dt)^2 / 4 of the kinetic energy. Allowed: that plus 1e-12 for rounding.
#[test]
fn face_on_cubes_are_a_linear_spring() {
    for dt in [2e-6, 1e-6] {
        let h = head_on(dt, 0.0);
        let w = (h.k / h.m_star).sqrt();
        let wd = leapfrog_frequency(w, dt);
        let c = collide(h);
        let p = std::f64::consts::PI / (wd * dt);
        let count = f64::from(c.contact_steps);
        assert!(
            (count - p).abs() <= 1.0,
            "dt {dt}: {count} contact steps, the leapfrog's half period is {p} steps"
        );
        let continuous = std::f64::consts::PI / w;
        assert!(
            (count * dt - continuous).abs() <= dt + continuous * (w * dt).powi(2) / 12.0,
            "dt {dt}: duration {} s, pi sqrt(m*/k) = {continuous} s",
            count * dt
        );
        let ratio = -c.after / c.before;
        let cos = (wd * dt / 2.0).cos();
        assert!(
            ratio >= cos - 1e-12 && ratio <= 1.0 / cos + 1e-12,
            "dt {dt}: exit/entry velocity {ratio}, allowed [{cos}, {}]",
            1.0 / cos
        );
        let allowed = (w * dt).powi(2) / 4.0 + 1e-12;
        assert!(
            c.shadow_deviation <= allowed,
            "dt {dt}: energy deviation {} > {allowed}",
            c.shadow_deviation
        );
        assert!(
            c.momentum <= 64.0 * EPS * c.momentum_scale * count,
            "dt {dt}: momentum {} not conserved",
            c.momentum
        );
    }
}

/// The restitution of local non-viscous damping d: while the overlap grows every acceleration
/// is scaled by (1 + d), while it shrinks by (1 - d) (the sign test sgn(a (v + a dt/2)) with the
/// centre of mass at rest switches both bodies at the same step), so the collision is two
/// springs k (1 + d) and k (1 - d) joined at the peak: e = |v_out / v_in| = sqrt((1 - d) / (1 + d)).
/// Discrete error: entry and exit phases as for the elastic case, at most (w_1' dt)^2 / 8 and
/// (w_2' dt)^2 / 8; the switch happens at the sample nearest the peak, where the kinetic part of
/// the invariant is at most (w_1 dt)^2 of the elastic one, so it moves e by at most 2 (w_1 dt)^2
/// (counting both springs). Allowed: the sum.
#[test]
fn damping_gives_its_restitution_coefficient() {
    for d in [0.1, 0.4] {
        let dt = 1e-6;
        let h = head_on(dt, d);
        let w = (h.k / h.m_star).sqrt();
        let (w1, w2) = (w * (1.0f64 + d).sqrt(), w * (1.0f64 - d).sqrt());
        let c = collide(h);
        let e = -c.after / c.before;
        let expected = ((1.0 - d) / (1.0 + d)).sqrt();
        let allowed = (leapfrog_frequency(w1, dt) * dt).powi(2) / 8.0
            + (leapfrog_frequency(w2, dt) * dt).powi(2) / 8.0
            + 2.0 * (w1 * dt).powi(2);
        assert!(
            (e / expected - 1.0).abs() <= allowed,
            "damping {d}: restitution {e}, sqrt((1-d)/(1+d)) = {expected}, relative error {} > {allowed}",
            (e / expected - 1.0).abs()
        );
    }
}

/// A cube on a fixed plate with gravity tilted by theta (the incline; the plate's top face is the
/// slope), rotations held so that it cannot tip. Chosen so that every number is exact in f64:
/// side 2^-6 m, overlap 2^-23 m, density 2600, pair k_n 3.25e9 N/m^3, so k_n V_I = m g_z exactly
/// with g_z = 1.25e6 2^-17 m/s^2: the normal force balances gravity to the last bit and the
/// normal direction never moves.
fn incline(dt: f64, g_x: f64, k_s: f64) -> Scene {
    let h = 1.0 / 128.0;
    let z = h - 2f64.powi(-23);
    scene(
        &json!({"format": "polyoracle-scene/1", "name": "incline", "dt": dt, "steps": 1,
        "gravity": [g_x, 0, -G_Z], "damping": 0,
        "materials": [{"name": "m", "density": 2600, "k_n": 6.5e9, "k_s": 2.0 * k_s, "friction": FRICTION}],
        "bodies": [
            {"name": "slope", "material": "m", "motion": "fixed", "shape": {"box": [["-1/10", "-1/10", "-1/50"], ["1/10", "1/10", 0]]}},
            {"name": "block", "material": "m", "blocked": "XYZ",
             "shape": {"box": [["-1/128", "-1/128", "-1/128"], ["1/128", "1/128", "1/128"]], "offset": [0, 0, z]}}]}),
    )
}

const G_Z: f64 = 9.5367431640625;
const FRICTION: f64 = 0.5;

/// The block starts in the state of static equilibrium on the slope: the shear force holds the
/// tangential weight, F_s = -m g_x (a contact state given before the first step). Below the
/// friction angle (tan theta < mu) |F_s| < mu F_n and nothing moves: the tangential acceleration
/// g_x + F_s / m is a rounding residual (at most 2 eps g_x), so after N steps |v| <= 2 N eps g_x dt
/// and |x - x0| <= N^2 dt^2 eps g_x (allowed: 4 times). Above it the first step caps F_s at
/// mu F_n and the block slides with a = g_x - mu g_z = g (sin theta - mu cos theta) (g cos theta =
/// g_z), constant, so v_N = N dt a; rounding: the cap's scaling and the division by m (4 eps of
/// the forces per step), the velocity sum (eps |v| per step).
#[test]
fn a_block_sticks_below_the_friction_angle_and_slides_above_it() {
    let mu = polyoracle::dem::tan_correctly_rounded(FRICTION);
    let (dt, n) = (1e-5, 2000u32);
    let nf = f64::from(n);
    for (theta, sticks) in [(FRICTION - 0.02, true), (FRICTION + 0.05, false)] {
        let g_x = G_Z * theta.tan();
        let mut s = incline(dt, g_x, 1e5);
        let m = s.bodies[1].mass;
        s.contacts.insert(
            (0, 1),
            ContactState {
                shear: [-m * g_x, 0.0, 0.0],
                normal: [0.0, 0.0, 1.0],
            },
        );
        let x0 = s.bodies[1].state.pos;
        for _ in 0..n {
            s.advance().unwrap();
            let c = &s.last_contacts[0].forces;
            assert_eq!(c.normal, [0.0, 0.0, 1.0], "the normal moved");
            assert_eq!(c.f_n, m * G_Z, "the normal force left equilibrium");
        }
        let st = &s.bodies[1].state;
        assert_eq!(
            st.pos[2], x0[2],
            "theta {theta}: the block moved normal to the slope"
        );
        let f_s = s.last_contacts[0].forces.shear;
        if sticks {
            assert!(
                (f_s[0] + m * g_x).abs() <= 4.0 * EPS * m * g_x,
                "theta {theta}: shear {f_s:?}"
            );
            let bv = 8.0 * nf * EPS * g_x * dt;
            let bx = 4.0 * nf * nf * dt * dt * EPS * g_x;
            assert!(
                st.vel[0].abs() <= bv,
                "theta {theta}: velocity {:?}",
                st.vel
            );
            assert!(
                (st.pos[0] - x0[0]).abs() <= bx,
                "theta {theta}: slid {}",
                st.pos[0] - x0[0]
            );
        } else {
            let a = g_x - mu * G_Z;
            assert!(a > 0.0);
            let cap = mu * m * G_Z;
            assert!(
                (f_s[0] + cap).abs() <= 4.0 * EPS * cap,
                "theta {theta}: shear {f_s:?} not at the cap {cap}"
            );
            let v = nf * dt * a;
            let bound = nf * dt * 4.0 * EPS * (g_x + mu * G_Z) + nf * EPS * v;
            assert!(
                (st.vel[0] - v).abs() <= bound,
                "theta {theta}: v {} vs N dt g (sin - mu cos) = {v} (bound {bound})",
                st.vel[0]
            );
            let x = dt * dt * a * nf * (nf + 1.0) / 2.0;
            assert!(
                (st.pos[0] - x0[0] - x).abs()
                    <= nf * bound * dt + 4.0 * nf * EPS * x0[0].abs().max(x),
                "theta {theta}: slid {} vs {x}",
                st.pos[0] - x0[0]
            );
        }
        assert_eq!((st.vel[1], st.pos[1]), (0.0, x0[1]));
    }
}

/// From rest on a gentle slope (2 tan theta < mu, so the shear spring's overshoot stays below
/// the cap), the incremental shear force is F_s = -k_s (x_n - x_0) exactly (it adds -k_s dt
/// v_{n-1/2} = -k_s (x_n - x_{n-1}) every step), a linear spring in the leapfrog: with
/// u_eq = m g_x / k_s and u_0 = u_{-1} = 0 the recurrence's exact solution is u_n = u_eq (1 -
/// cos(w' n dt) + tan(w' dt / 2) sin(w' n dt)), w' the leapfrog frequency of sqrt(k_s / m). The
/// engine must follow it to rounding (allowed: 1e-9 u_eq after thousands of steps, from a
/// per-step relative error of a few eps amplified at most linearly by the stable oscillation).
#[test]
fn the_shear_spring_oscillates_as_the_leapfrog_closed_form() {
    let mu = polyoracle::dem::tan_correctly_rounded(FRICTION);
    let theta = (mu / 2.0).atan() * 0.8;
    let g_x = G_Z * theta.tan();
    let k_s = 1e4;
    let (dt, n) = (2e-5, 3000u32);
    let mut s = incline(dt, g_x, k_s);
    let m = s.bodies[1].mass;
    let w = (k_s / m).sqrt();
    let wd = leapfrog_frequency(w, dt);
    assert!(
        wd * dt * f64::from(n) > 4.0 * std::f64::consts::PI,
        "less than two periods"
    );
    let u_eq = m * g_x / k_s;
    let x0 = s.bodies[1].state.pos[0];
    let mut worst = 0.0f64;
    let mut peak = 0.0f64;
    for i in 1..=n {
        s.advance().unwrap();
        let t = wd * dt * f64::from(i);
        let u = u_eq * (1.0 - t.cos() + (wd * dt / 2.0).tan() * t.sin());
        let got = s.bodies[1].state.pos[0] - x0;
        worst = worst.max((got - u).abs());
        peak = peak.max(got);
        let f_s = s.last_contacts[0].forces.shear[0];
        assert!(
            f_s.abs() < mu * m * G_Z,
            "step {i}: the shear force reached the cap"
        );
    }
    assert!(
        worst <= 1e-9 * u_eq,
        "largest deviation {worst} m, u_eq {u_eq} m"
    );
    // The overshoot: twice the static displacement, to the leapfrog's amplitude factor.
    assert!((peak / u_eq - 2.0).abs() < 1e-3, "peak {peak}, u_eq {u_eq}");
}

/// What a torque-free spin of the asymmetric box did.
struct Spin {
    /// Largest relative change of the recomputed world angular momentum.
    momentum: f64,
    /// Largest relative change of the kinetic energy.
    energy: f64,
    /// Whether the box's intermediate axis turned over (it tumbled).
    tumbled: bool,
}

/// An asymmetric box (sides 20, 30, 40 mm along x, y, z) spinning freely at w0 for a time t.
///
/// The world angular momentum L is recomputed from the state alone with the box's analytic
/// inertia I_0 = m/12 diag(b^2 + c^2, a^2 + c^2, a^2 + b^2) (world frame at the start), not the
/// engine's: the scheme stores w(t + dt/2) = A(q_{n+1}) I^-1 A(q_n)^T L (body frame through q_n,
/// world through q_{n+1}), so L = A(q_n) I_b A(q_{n+1})^T w with I_b = A(q_0)^T I_0 A(q_0) the
/// body-frame inertia. The kinetic energy is that of the same body-frame w.
fn spin(w0: V3, dt: f64, t: f64) -> Spin {
    let n = (t / dt).round() as u64;
    let mut s = scene(
        &json!({"format": "polyoracle-scene/1", "name": "spin", "dt": dt, "steps": n,
        "gravity": [0, 0, 0], "damping": 0,
        "materials": [{"name": "m", "density": 2000, "k_n": 1e9}],
        "bodies": [{"name": "b", "material": "m",
            "shape": {"box": [["-1/100", "-3/200", "-1/50"], ["1/100", "3/200", "1/50"]]},
            "angular_velocity": w0}]}),
    );
    let m = 2000.0 * 0.02 * 0.03 * 0.04;
    assert!((s.bodies[0].mass / m - 1.0).abs() <= 2.0 * EPS);
    let (a, b, c) = (0.02f64, 0.03f64, 0.04f64);
    let i0 = [
        m / 12.0 * (b * b + c * c),
        m / 12.0 * (a * a + c * c),
        m / 12.0 * (a * a + b * b),
    ];
    let l0: V3 = std::array::from_fn(|k| i0[k] * w0[k]);
    let r0 = rotation(s.bodies[0].state.ori);
    // I_b x = A(q0)^T I_0 A(q0) x.
    let inertia_body = |x: V3| -> V3 {
        let world = mat_vec(&r0, x);
        mat_t_vec(&r0, std::array::from_fn(|k| i0[k] * world[k]))
    };
    let e0 = 0.5 * dot(w0, l0);
    let mut out = Spin {
        momentum: 0.0,
        energy: 0.0,
        tumbled: false,
    };
    for _ in 0..n {
        let q_n = s.bodies[0].state.ori;
        s.advance().unwrap();
        let st = &s.bodies[0].state;
        let w_body = mat_t_vec(&rotation(st.ori), st.angvel);
        let l_body = inertia_body(w_body);
        let l = mat_vec(&rotation(q_n), l_body);
        out.momentum = out.momentum.max(norm(sub(l, l0)) / norm(l0));
        out.energy = out.energy.max((0.5 * dot(w_body, l_body) - e0).abs() / e0);
        let qn: f64 = st.ori.iter().map(|x| x * x).sum();
        assert!((qn - 1.0).abs() <= 8.0 * EPS, "|q|^2 = {qn}");
        // The box's y axis (its intermediate one), in the world: it turns over when it tumbles.
        let y_axis = mat_vec(&rotation(st.ori), mat_t_vec(&r0, [0.0, 1.0, 0.0]));
        out.tumbled |= dot(y_axis, l0) < 0.0;
    }
    out
}

/// Torque-free rotation near the intermediate axis, where the motion is unstable and the box
/// tumbles: the world angular momentum must not change. Only rounding separates the recomputed L
/// from L_0 (allowed 1e-12 relative: a few hundred eps of matrix products).
#[test]
fn torque_free_rotation_keeps_the_angular_momentum() {
    let r = spin([1.0, 12.0, 0.5], 1e-4, 2.0);
    assert!(
        r.tumbled,
        "the box never tumbled: the test did not exercise the instability"
    );
    assert!(
        r.momentum <= 1e-12,
        "angular momentum changed by {} (relative)",
        r.momentum
    );
}

/// The rotation scheme is YADE's `leapfrogAsphericalRotate`: the half-step body angular velocity
/// is taken in the frame of q_n, not of q_{n+1/2}, which makes the orientation update first
/// order. The kinetic energy of a free asymmetric body is therefore conserved to O(|w| dt): its
/// largest deviation over a fixed time is C dt + O(dt^2), and halving dt halves it up to the
/// relative O(|w| dt) of the next term (|w| dt ~ 1e-3 here; allowed: a ratio within 5 % of 2).
/// A second-order scheme would give a ratio near 4, a drift from a wrong inertia or frame a ratio
/// near 1. Both for the tumbling spin and for a stable one near the major axis.
#[test]
fn the_rotation_scheme_conserves_energy_to_first_order() {
    for w0 in [[1.0, 12.0, 0.5], [12.0, 1.0, 0.5]] {
        let errors: Vec<f64> = [1e-4, 5e-5, 2.5e-5]
            .iter()
            .map(|&dt| spin(w0, dt, 2.0).energy)
            .collect();
        for pair in errors.windows(2) {
            let ratio = pair[0] / pair[1];
            assert!(
                (ratio / 2.0 - 1.0).abs() <= 0.05,
                "w0 {w0:?}: energy deviations {errors:?}, ratio {ratio} (first order: 2)"
            );
        }
        let wdt = norm(w0) * 1e-4;
        assert!(
            errors[0] <= wdt,
            "w0 {w0:?}: energy deviation {} above |w| dt = {wdt}",
            errors[0]
        );
    }
}

/// Spin about a principal axis is uniform rotation. The scheme turns the body per step by the
/// angle alpha with tan(alpha / 2) = (|w| dt / 2) / (1 - (|w| dt)^2 / 8) (one midpoint quaternion
/// step, normalised), which differs from the exact |w| dt by (|w| dt)^3 / 24 to leading order.
/// After N steps the orientation must be the rotation by N alpha about the axis (to rounding:
/// 1e-12 over 10^4 steps), and within N (|w| dt)^3 / 12 of the continuous N |w| dt.
#[test]
fn spin_about_a_principal_axis_is_uniform_rotation() {
    let (dt, n) = (1e-4, 10_000u32);
    let w = 7.0;
    let mut s = scene(
        &json!({"format": "polyoracle-scene/1", "name": "spin", "dt": dt, "steps": n,
        "gravity": [0, 0, 0], "damping": 0,
        "materials": [{"name": "m", "density": 2000, "k_n": 1e9}],
        "bodies": [{"name": "b", "material": "m",
            "shape": {"box": [["-1/100", "-3/200", "-1/50"], ["1/100", "3/200", "1/50"]]},
            "angular_velocity": [0, 0, w]}]}),
    );
    let r0 = rotation(s.bodies[0].state.ori);
    for _ in 0..n {
        s.advance().unwrap();
    }
    let st = &s.bodies[0].state;
    assert!(
        norm(sub(st.angvel, [0.0, 0.0, w])) <= 1e-12 * w,
        "the angular velocity of a principal spin changed: {:?}",
        st.angvel
    );
    let h = w * dt;
    let alpha = 2.0 * ((h / 2.0) / (1.0 - h * h / 8.0)).atan();
    let nf = f64::from(n);
    // A body axis lying in the xy plane (world), before and after: the angle it turned about z.
    let r = rotation(st.ori);
    let k = (0..3)
        .min_by(|&i, &j| r0[2][i].abs().total_cmp(&r0[2][j].abs()))
        .expect("three axes");
    let (x0, x1) = ([r0[0][k], r0[1][k], r0[2][k]], [r[0][k], r[1][k], r[2][k]]);
    let got = cross(x0, x1)[2].atan2(dot(x0, x1));
    // Difference of two angles modulo 2 pi, in (-pi, pi].
    let apart = |a: f64, b: f64| {
        let tau = 2.0 * std::f64::consts::PI;
        ((a - b + std::f64::consts::PI).rem_euclid(tau) - std::f64::consts::PI).abs()
    };
    let expected = nf * alpha;
    assert!(
        apart(got, expected) <= 1e-10,
        "turned {got} rad, N alpha = {expected} rad"
    );
    let continuous = nf * h;
    assert!(
        apart(got, continuous) <= nf * h.powi(3) / 12.0,
        "turned {got} rad, N |w| dt = {continuous} rad"
    );
}

/// A frictional oblique collision of two spinning grains (no gravity, no damping): contact
/// forces are equal and opposite and act at one point, so the total linear momentum sum m v and
/// the total angular momentum about the origin sum (x x m v + L) do not change. In the leapfrog
/// both hold exactly before rounding: x_{n+1} x v_{n+1/2} = x_n x v_{n+1/2}, and the change
/// x_n x F dt of the orbital part plus (C - x_n) x F dt of the spin part, summed over the pair
/// with F and -F, is C x 0. Rounding: each step's m (dt F / m) is dt F to 2 eps, and the sums to
/// eps of their terms; allowed: 16 eps times the accumulated impulse (and its moment) plus the
/// momenta.
#[test]
fn an_oblique_frictional_collision_keeps_both_momenta() {
    let mut s = scene(
        &json!({"format": "polyoracle-scene/1", "name": "oblique", "dt": 2e-6,
        "steps": 1, "gravity": [0, 0, 0], "damping": 0,
        "materials": [{"name": "m", "density": 2600, "k_n": 1e9, "k_s": 1e6, "friction": 0.5}],
        "bodies": [
            {"name": "a", "material": "m", "shape": {"grain": {"seed": 3, "params": {"grading": ["3/80", "1/20"]}}},
             "velocity": [0.3, 0.05, 0], "angular_velocity": [1, -2, 3]},
            {"name": "b", "material": "m", "shape": {"grain": {"seed": 4, "params": {"grading": ["3/80", "1/20"]}}, "offset": ["37/1000", "1/200", 0]},
             "velocity": [-0.3, 0, 0.02], "angular_velocity": [0, 4, -1]}]}),
    );
    let momenta = |s: &Scene| -> (V3, V3, f64) {
        let mut p = [0.0; 3];
        let mut l = [0.0; 3];
        let mut scale = 0.0;
        for b in &s.bodies {
            let mv = b.state.vel.map(|x| b.mass * x);
            let orbital = cross(b.state.pos, mv);
            for k in 0..3 {
                p[k] += mv[k];
                l[k] += orbital[k] + b.state.angmom[k];
            }
            scale += norm(b.state.pos) * norm(mv) + norm(b.state.angmom);
        }
        (p, l, scale)
    };
    let (p0, l0, _) = momenta(&s);
    let (mut impulse, mut moment, mut with_contact, mut capped) = (0.0, 0.0, 0u32, false);
    let mut scale_p = s
        .bodies
        .iter()
        .map(|b| b.mass * norm(b.state.vel))
        .sum::<f64>();
    let mut scale_l = 0.0f64;
    for _ in 0..400 {
        s.advance().unwrap();
        let dt = s.params.dt;
        for c in &s.last_contacts {
            with_contact += 1;
            let f = norm(c.forces.force);
            impulse += dt * f;
            moment += dt
                * f
                * (norm(c.forces.point) + s.bodies.iter().map(|b| norm(b.state.pos)).sum::<f64>());
            capped |= c.forces.friction_dissipation > 0.0;
        }
        let (p, l, sl) = momenta(&s);
        scale_p = scale_p.max(s.bodies.iter().map(|b| b.mass * norm(b.state.vel)).sum());
        scale_l = scale_l.max(sl);
        let bp = 16.0 * EPS * (impulse + scale_p);
        let bl = 16.0 * EPS * (moment + scale_l);
        assert!(
            norm(sub(p, p0)) <= bp,
            "step {}: momentum {p:?} vs {p0:?} (bound {bp})",
            s.step
        );
        assert!(
            norm(sub(l, l0)) <= bl,
            "step {}: angular momentum {l:?} vs {l0:?} (bound {bl})",
            s.step
        );
    }
    assert!(
        with_contact > 50,
        "the grains touched in {with_contact} steps only"
    );
    assert!(
        impulse > 1e-3 * scale_p,
        "the contact impulse {impulse} is negligible"
    );
    assert!(
        capped,
        "the Coulomb cap never acted: the collision was not frictional"
    );
}
