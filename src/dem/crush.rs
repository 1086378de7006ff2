//! Crushing inside the engine (paper section 4), with the exact kernel of
//! [`crate::geometry::split`].
//!
//! Every `every` steps (default: the step count closest to 0.001 s of simulated time, the
//! paper's interval), during the step, after the contacts are computed and before the bodies
//! move: for every active free body of a crushable material with contacts, the loads are its
//! contact points and the total contact forces on it in this step (the f64 values, taken
//! exactly), and [`check_with`] decides with certainty (an `undecided` outcome counts as intact and is
//! counted). The stress is taken about the body's f64 position (YADE's `PolyhedraSplitter` does
//! the same): a body's exact world shape has its exact centroid at pos + R(q) c_l, with c_l the
//! local centroid, fixed when the body was made (within half an ulp of the origin: the position
//! was the correctly rounded centroid), so the reference is within rounding of the centroid and
//! the stress differs from the centroid's by (c - pos) (sum F)^T, of the order of 1e-16 of the
//! forces' moments; the two cutting planes pass through the position. This keeps the exact
//! numbers of the check small (the position and the loads are f64s; the exact volume enters
//! only as a divisor), while the pieces are still cut exactly from the exact world shape. A body that splits is deactivated; each of its four exact pieces with volume >=
//! `min_volume` (default 1 cm^3, the paper's) becomes a new body (its own principal frame) that
//! inherits the parent's rigid velocity field: v = v_0 + w_0 x (x_piece - x_0), w = w_0. Smaller
//! pieces are removed; their mass and the kinetic energy they carried are logged. With a gap
//! (YADE's variants: 2e-8 m by default, [`Splitting`]) the slabs between the pieces are removed
//! too: the logged volume is exactly the parent's minus the kept pieces', rounded once; the
//! slabs' kinetic energy (about 1e-6 of the parent's) is not in `removed_kinetic`. Contacts: the
//! parent's contact states and hints are dropped; the pieces start without contacts (their
//! contact forces begin at the next step, shear from zero) and miss this step's forces.
//! Mass is conserved exactly up to the removal: without a gap the pieces' exact volumes and first
//! moments sum to the parent's ([`crate::geometry::split`]; tested there and in tests/dem.rs).
//! Criteria: `paper`, `yade_von_mises`, `tau_max` (YADE's `SplitPolyTauMax`: one cut, two
//! pieces).

use super::body::{Body, Motion};
use super::law::{ContactRecord, Material};
use super::vec::{add, cross, dot, sub};
use crate::exact::exact_f64;
use crate::exact::{Point, Precision, rational_to_f64};
use crate::geometry::split::{ContactLoad, Decision, Splitting, check_with, pieces};
use rug::Rational;

/// Crushing parameters of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Crushing {
    /// Check every this many steps.
    pub every: u64,
    /// The criterion, its strengths and the gap left at each cut.
    pub splitting: Splitting,
    /// Pieces smaller than this volume (m^3, exact) are removed.
    pub min_volume: Rational,
}

/// One breakage.
#[derive(Clone, Debug, PartialEq)]
pub struct Breakage {
    /// Step at which it happened.
    pub step: u64,
    /// The parent body.
    pub body: usize,
    /// The new bodies (indices).
    pub pieces: Vec<usize>,
    /// sigma_e and f_t (Pa).
    pub sigma_e: f64,
    /// Strength.
    pub f_t: f64,
    /// Volume removed (pieces below the minimum), m^3.
    pub removed_volume: f64,
    /// Mass removed, kg.
    pub removed_mass: f64,
    /// Kinetic energy carried away by the removed pieces, J.
    pub removed_kinetic: f64,
}

/// A piece created by crushing, as a checkpoint needs it to rebuild the body.
#[derive(Clone, Debug, PartialEq)]
pub struct PieceRecord {
    /// Name.
    pub name: String,
    /// Material index.
    pub material: usize,
    /// Exact world vertices at creation.
    pub vertices: Vec<Point>,
}

/// A body that splits in this check: its breakage record (the pieces' indices are filled in
/// when the scene adds them) and its kept pieces, in order, each a new body and the record a
/// checkpoint rebuilds it from.
#[derive(Clone, Debug)]
pub struct Split {
    /// The record; `pieces` empty until the scene adds the bodies.
    pub breakage: Breakage,
    /// The kept pieces.
    pub pieces: Vec<(Body, PieceRecord)>,
}

/// What one crushing check decides: the splits, in body order; and its record: the bodies
/// checked, the undecided ones (counted as intact), and how close they came to their strengths.
#[derive(Clone, Debug, Default)]
pub struct Check {
    /// The bodies that split.
    pub splits: Vec<Split>,
    /// The check at a glance, for `crushing.csv`.
    pub record: CheckRecord,
}

/// One crushing check at a glance (a row of `crushing.csv`): the bodies checked, undecided and
/// split, and the body closest to its strength.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CheckRecord {
    /// The step of the check.
    pub step: u64,
    /// Bodies checked (active free crushable bodies with contacts).
    pub checked: u64,
    /// Of them, undecided at the precision cap.
    pub undecided: u64,
    /// Of them, split.
    pub splits: u64,
    /// The checked body with the largest sigma_e / f_t, with its sigma_e and f_t (Pa, the
    /// reported f64s: correctly rounded where certified), ranked by the exact quotients of
    /// those f64s (the first body of equal ones); `None` when no body was checked.
    pub closest: Option<(usize, f64, f64)>,
}

/// Whether sigma_e / f_t of `a` exceeds that of `b` (f_t > 0), exactly on the f64s.
fn closer(a: (f64, f64), b: (f64, f64)) -> bool {
    exact_f64(a.0) * exact_f64(b.1) > exact_f64(b.0) * exact_f64(a.1)
}

/// The loads on body `b` in this step: contact points and forces on it, exact.
fn loads_on(contacts: &[ContactRecord], b: usize) -> Vec<ContactLoad> {
    let exact = |v: [f64; 3]| v.map(exact_f64);
    contacts
        .iter()
        .filter(|c| c.pair.0 == b || c.pair.1 == b)
        .map(|c| {
            let f = if c.pair.1 == b {
                c.forces.force
            } else {
                c.forces.force.map(|x| -x)
            };
            ContactLoad {
                point: exact(c.forces.point),
                force: exact(f),
            }
        })
        .collect()
}

/// The crushing check of step `step` (module documentation), at the bodies' states of this step
/// (before the integrator moves them), from this step's contacts: which bodies split and into
/// which pieces. The scene applies it ([`super::scene::Scene`]); nothing here changes a body.
pub fn check(
    bodies: &[Body],
    materials: &[Material],
    contacts: &[ContactRecord],
    precision: Precision,
    c: &Crushing,
    step: u64,
) -> Check {
    let mut out = Check::default();
    out.record.step = step;
    for (b, body) in bodies.iter().enumerate() {
        if !body.active || body.motion != Motion::Free || !materials[body.material].crushable {
            continue;
        }
        let loads = loads_on(contacts, b);
        if loads.is_empty() {
            continue;
        }
        let reference = body.state.pos.map(exact_f64);
        let Ok(a) = check_with(&body.volume, &reference, &loads, &c.splitting, precision) else {
            continue; // a stress beyond the f64 range: no decision (cannot happen for f64 loads)
        };
        out.record.checked += 1;
        let here = (a.sigma_e.f64, a.f_t.f64);
        if out
            .record
            .closest
            .is_none_or(|(_, se, ft)| closer(here, (se, ft)))
        {
            out.record.closest = Some((b, here.0, here.1));
        }
        match a.decision {
            Decision::Intact => continue,
            Decision::Undecided => {
                out.record.undecided += 1;
                continue;
            }
            Decision::Split => out.record.splits += 1,
        }
        let density = materials[body.material].density;
        let mut split = Split {
            breakage: Breakage {
                step,
                body: b,
                pieces: Vec::new(),
                sigma_e: a.sigma_e.f64,
                f_t: a.f_t.f64,
                removed_volume: 0.0,
                removed_mass: 0.0,
                removed_kinetic: 0.0,
            },
            pieces: Vec::new(),
        };
        let (v0, w0, x0) = (body.state.vel, body.state.angvel, body.state.pos);
        // The exact world shape, only for a body that splits (crushable bodies are free).
        let parts = pieces(&body.world_shape(), &a.cuts);
        let mut kept = Rational::new();
        for (k, piece) in parts.into_iter().flatten().enumerate() {
            let name = format!("{}.{k}", body.name);
            let (vol, _) = piece.volume_centroid();
            let made = if vol >= c.min_volume {
                Body::new(&name, &piece, density, body.material, precision).ok()
            } else {
                None
            };
            match made {
                Some(mut nb) => {
                    kept += &vol;
                    nb.state.vel = add(v0, cross(w0, sub(nb.state.pos, x0)));
                    nb.set_angular_velocity(w0);
                    let record = PieceRecord {
                        name,
                        material: body.material,
                        vertices: piece.vertices().to_vec(),
                    };
                    split.pieces.push((nb, record));
                }
                None => {
                    let m = rational_to_f64(&(exact_f64(density) * &vol));
                    let (_, cen) = piece.volume_centroid();
                    let cen = cen.map(|x| rational_to_f64(&x));
                    let vel = add(v0, cross(w0, sub(cen, x0)));
                    split.breakage.removed_kinetic += 0.5 * m * dot(vel, vel);
                }
            }
        }
        // Removed: the pieces below the minimum and the gap's slabs, exactly.
        let removed = Rational::from(&body.volume - &kept);
        split.breakage.removed_volume = rational_to_f64(&removed);
        split.breakage.removed_mass = rational_to_f64(&(exact_f64(density) * &removed));
        out.splits.push(split);
    }
    out
}
