//! Scenes: bodies, materials and parameters; the time step; checkpoints.
//!
//! A step (fixed order, so bit-reproducible):
//! 1. for every active body (crushed parents, inactive, take no part) a certified f64 enclosure
//!    of its exact world vertices (fixed bodies once; [`crate::geometry::enclosure`]), its box
//!    (contains the exact shape), the candidate pairs of the broad phase (never misses a
//!    touching pair);
//! 2. per candidate pair (i < j, not both fixed or prescribed), in order: if the previous step's
//!    separating candidate is *proved* by the enclosures to separate strictly, the pair is
//!    separated with that candidate (exactly what the exact search, which tries the hint first,
//!    returns); otherwise the certified lazy contact ([`crate::geometry::lazy`]): a certified
//!    overlap gives the law its correctly rounded V_I, k_n V_I, point and normal, a pair proved
//!    empty its separating candidate (the exact search's, with the hint first); only what it
//!    cannot prove gets the exact world shapes of the two bodies (formed once per step, only for
//!    bodies that need them) and the exact contact with that hint. An overlap goes through the
//!    law ([`super::law`]), anything else forgets the pair's shear (the contact ended) and keeps
//!    the separating plane as the next hint. The outputs are the exact path's either way
//!    (`POLYORACLE_EXACT_ONLY` turns the certified path off; `tests/certified.rs`);
//! 3. forces and torques summed per body in pair order, the body's external force added
//!    (gravity enters the integrator as an acceleration, as in YADE);
//! 4. every `crushing.every` steps, the crushing check ([`super::crush`]);
//! 5. the integrator ([`super::integrator`]) moves free bodies; prescribed bodies move with their
//!    velocities; time advances by dt.

use super::body::{Body, Motion};
use super::crush::{Breakage, Crushing, PieceRecord};
use super::integrator::{Energy, integrate_body, move_prescribed};
use super::law::{
    ContactState, Kinematics, Material, NormalLoad, PairProps, apply_law, pair_props,
};
use super::vec::{V3, add, cross, sub};
use crate::exact::rational_to_f64;
use crate::geometry::ConvexPolyhedron;
use crate::geometry::broad_phase::{Aabb, candidate_pairs};
use crate::geometry::contact::{
    Candidate, ContactError, ContactOutcome, IndexMaps, Towards, contact,
};
use crate::geometry::enclosure::{LocalEnclosure, WorldEnclosure, hint_separates};
use crate::geometry::lazy::{
    FilterCounts, Lazy, Posed, certified_enabled, lazy_contact, lazy_separation, plain_baseline,
};
use crate::geometry::plain::{PlainShape, plain_contact};
use std::collections::BTreeMap;

pub use super::law::ContactRecord;
pub use super::params::Params;

/// A simulation.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Bodies.
    pub bodies: Vec<Body>,
    /// Materials.
    pub materials: Vec<Material>,
    /// Parameters.
    pub params: Params,
    /// Steps done.
    pub step: u64,
    /// Simulated time, s (step * dt accumulated in f64).
    pub time: f64,
    /// Shear state of every overlapping pair.
    pub contacts: BTreeMap<(usize, usize), ContactState>,
    /// Separating plane of the last step per non-overlapping candidate pair (search hints), in
    /// the bodies' local vertex and face indices (world indices change with the canonical
    /// ordering as a body moves; the local ones do not).
    pub hints: BTreeMap<(usize, usize), Candidate>,
    /// Energy bookkeeping.
    pub energy: Energy,
    /// The contacts of the last step.
    pub last_contacts: Vec<ContactRecord>,
    /// The total contact force on every body in the last step (N; for fixed and prescribed
    /// bodies the reaction, e.g. the load on a plate).
    pub last_forces: Vec<V3>,
    /// Crushing parameters (none: grains never break).
    pub crushing: Option<Crushing>,
    /// Breakages so far.
    pub breakages: Vec<Breakage>,
    /// The bodies created by crushing, in creation order (checkpoints rebuild them).
    pub pieces: Vec<PieceRecord>,
    /// Mass removed with pieces below the minimum volume, kg.
    pub removed_mass: f64,
    /// Crushing checks that stayed undecided at the precision cap (counted as intact).
    pub undecided: u64,
    /// The last crushing check (none before the first of this process: a checkpoint does not
    /// keep it).
    pub last_check: Option<super::crush::CheckRecord>,
    /// How the certified path resolved the pairs since this scene was made or read.
    pub filter_counts: FilterCounts,
    /// Whether the certified lazy contact runs (`certified_enabled`); otherwise every pair the
    /// hint filter leaves goes to the exact path.
    pub certified: bool,
    /// The benchmark baseline ([`crate::geometry::lazy::PLAIN_BASELINE_VAR`]): every pair by the
    /// uncertified plain-f64 contact, local shapes rounded once per body.
    plain: Option<Vec<PlainShape>>,
    fixed_shapes: Vec<Option<WorldShape>>,
    /// Per body: the enclosures of its local shape, and for a fixed body its world enclosure.
    filters: Vec<(LocalEnclosure, Option<WorldEnclosure>)>,
}

/// An exact world shape with the maps between local and world vertex and face indices.
#[derive(Clone, Debug)]
struct WorldShape {
    shape: ConvexPolyhedron,
    maps: IndexMaps,
}

impl WorldShape {
    fn of(b: &Body) -> WorldShape {
        let (shape, vmap, fmap) = b.world_shape_mapped();
        WorldShape {
            shape,
            maps: IndexMaps::new(vmap, fmap),
        }
    }
}

/// The certified enclosure of a body's world vertices at its state; an error when the state
/// is not finite or the orientation is zero (which [`Scene::advance`] never leaves behind, and
/// the file readers refuse).
fn world_enclosure(
    b: &Body,
    local: &LocalEnclosure,
    step: u64,
) -> Result<WorldEnclosure, StepError> {
    WorldEnclosure::new(local, b.state.ori, b.state.pos).ok_or_else(|| {
        StepError::NonFinite(format!(
            "step {step}: body {}: position or orientation",
            b.name
        ))
    })
}

/// A body's local enclosure, and for a fixed body its world enclosure (none when its state
/// cannot be enclosed: the first step then reports it).
fn filter_of(b: &Body) -> (LocalEnclosure, Option<WorldEnclosure>) {
    let local = LocalEnclosure::of(&b.local);
    let world = (b.motion == Motion::Fixed)
        .then(|| world_enclosure(b, &local, 0).ok())
        .flatten();
    (local, world)
}

/// What the pairs of one step add up to.
struct Accumulated {
    forces: Vec<V3>,
    torques: Vec<V3>,
    contacts: BTreeMap<(usize, usize), ContactState>,
    records: Vec<ContactRecord>,
    friction: f64,
}

/// What the law reads of the step: the bodies, last step's shear states, dt.
struct LawInput<'a> {
    bodies: &'a [Body],
    old: &'a BTreeMap<(usize, usize), ContactState>,
    dt: f64,
}

/// The law on an overlap of bodies `(i, j)` with V_I and k_n V_I (`load`), the contact point and
/// the normal: forces and torques summed, the shear state and the record kept.
fn law_step(
    input: &LawInput,
    acc: &mut Accumulated,
    (i, j): (usize, usize),
    props: &PairProps,
    (load, point, normal): (NormalLoad, V3, V3),
) {
    let LawInput { bodies, old, dt } = *input;
    let kin = |k: usize| {
        let s = &bodies[k].state;
        Kinematics {
            pos: s.pos,
            vel: s.vel,
            angvel: s.angvel,
        }
    };
    let (f, state) = apply_law(
        props,
        load,
        point,
        normal,
        &kin(i),
        &kin(j),
        old.get(&(i, j)),
        dt,
    );
    acc.friction += f.friction_dissipation;
    acc.forces[j] = add(acc.forces[j], f.force);
    acc.forces[i] = sub(acc.forces[i], f.force);
    let arm_j = sub(f.point, bodies[j].state.pos);
    let arm_i = sub(f.point, bodies[i].state.pos);
    acc.torques[j] = add(acc.torques[j], cross(arm_j, f.force));
    acc.torques[i] = sub(acc.torques[i], cross(arm_i, f.force));
    acc.contacts.insert((i, j), state);
    acc.records.push(ContactRecord {
        pair: (i, j),
        forces: f,
    });
}

/// Why a step failed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum StepError {
    /// An internal inconsistency of the exact contact: a bug, reported, not a panic. The step,
    /// the two bodies (by name) and the contact's error, the [`source`](std::error::Error::source).
    Contact {
        /// The step that failed.
        step: u64,
        /// The first body's name.
        a: String,
        /// The second body's name.
        b: String,
        /// Why the contact failed.
        source: ContactError,
    },
    /// A quantity of the state became non-finite (or an orientation zero): the step, the body
    /// and the quantity. The inputs' numbers are beyond what f64 dynamics carries (a time step
    /// or a force near f64::MAX, a stiffness whose forces overflow); the state is not written.
    NonFinite(String),
}

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepError::Contact { step, a, b, source } => {
                let (ContactError::InvalidHint(what) | ContactError::Internal(what)) = source;
                write!(f, "step {step}: contact of {a} and {b}: {what}")
            }
            StepError::NonFinite(m) => write!(
                f,
                "{m} is not finite (the inputs' numbers are beyond f64 dynamics)"
            ),
        }
    }
}

impl std::error::Error for StepError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            StepError::Contact { source, .. } => Some(source),
            StepError::NonFinite(_) => None,
        }
    }
}

impl Scene {
    /// A scene at step 0.
    pub fn new(bodies: Vec<Body>, materials: Vec<Material>, params: Params) -> Scene {
        let n_bodies = bodies.len();
        let fixed_shapes = bodies
            .iter()
            .map(|b| (b.motion == Motion::Fixed).then(|| WorldShape::of(b)))
            .collect();
        let filters = bodies.iter().map(filter_of).collect();
        Scene {
            bodies,
            materials,
            params,
            step: 0,
            time: 0.0,
            contacts: BTreeMap::new(),
            hints: BTreeMap::new(),
            energy: Energy::default(),
            last_contacts: Vec::new(),
            last_forces: vec![[0.0; 3]; n_bodies],
            crushing: None,
            breakages: Vec::new(),
            pieces: Vec::new(),
            removed_mass: 0.0,
            undecided: 0,
            last_check: None,
            filter_counts: FilterCounts::default(),
            certified: certified_enabled(),
            plain: plain_baseline().then(Vec::new),
            fixed_shapes,
            filters,
        }
    }

    fn props(&self, i: usize, j: usize) -> PairProps {
        pair_props(
            &self.materials[self.bodies[i].material],
            &self.materials[self.bodies[j].material],
        )
    }

    /// One time step (module documentation).
    pub fn advance(&mut self) -> Result<(), StepError> {
        let n = self.bodies.len();
        // Inactive bodies (crushed parents) take no part: no enclosure, no box, no shape.
        let active: Vec<usize> = (0..n).filter(|&i| self.bodies[i].active).collect();
        // Certified enclosures of the world vertices of every moving body (fixed ones cached);
        // their boxes contain the exact shapes, so the broad phase still never misses a touching
        // pair (it may add pairs whose exact boxes are disjoint: those are separated).
        let moving_enc: Vec<Option<WorldEnclosure>> = (0..n)
            .map(|i| {
                (self.bodies[i].active && self.filters[i].1.is_none())
                    .then(|| world_enclosure(&self.bodies[i], &self.filters[i].0, self.step))
                    .transpose()
            })
            .collect::<Result<_, _>>()?;
        let enc: Vec<&WorldEnclosure> = active
            .iter()
            .map(|&i| {
                self.filters[i]
                    .1
                    .as_ref()
                    .or(moving_enc[i].as_ref())
                    .expect("computed above")
            })
            .collect();
        let boxes: Vec<Aabb> = enc.iter().map(|e| e.aabb).collect();
        // Exact world shapes, formed only for bodies of a pair the filter cannot decide.
        let mut moving: Vec<Option<WorldShape>> = vec![None; n];
        // The friction dissipation starts from the running total and adds each contact's in
        // pair order (the same sums as adding to the total directly).
        let mut acc = Accumulated {
            forces: vec![[0.0; 3]; n],
            torques: vec![[0.0; 3]; n],
            contacts: BTreeMap::new(),
            records: Vec::new(),
            friction: self.energy.friction,
        };
        let mut hints = BTreeMap::new();
        let dt = self.params.dt;
        let law = LawInput {
            bodies: &self.bodies,
            old: &self.contacts,
            dt,
        };
        for (a, b) in candidate_pairs(&boxes) {
            let (i, j) = (active[a], active[b]);
            let (mi, mj) = (self.bodies[i].motion, self.bodies[j].motion);
            if mi != Motion::Free && mj != Motion::Free {
                continue;
            }
            // The filter: last step's separating candidate proved to separate strictly is what
            // the exact search would return first (src/geometry/enclosure.rs), hint kept.
            if let Some(h) = self.hints.get(&(i, j)) {
                if hint_separates(&self.filters[i].0, enc[a], &self.filters[j].0, enc[b], h) {
                    self.filter_counts.hint += 1;
                    hints.insert((i, j), h.clone());
                    continue;
                }
            }
            let props = self.props(i, j);
            if let Some(plain) = &mut self.plain {
                // The benchmark baseline: plain f64, no certificate, no hints.
                while plain.len() < self.bodies.len() {
                    plain.push(PlainShape::of(&self.bodies[plain.len()].local));
                }
                let (bi, bj) = (&self.bodies[i].state, &self.bodies[j].state);
                let posed = |k: usize, s: &super::body::State| {
                    let n = s.ori.iter().map(|x| x * x).sum::<f64>().sqrt();
                    plain[k].posed(&super::vec::quat_matrix(s.ori.map(|c| c / n)), s.pos)
                };
                let (wa, wb) = (posed(i, bi), posed(j, bj));
                if let Some((v, point, n)) = plain_contact(&wa, &wb) {
                    let towards = sub(bj.pos, bi.pos);
                    let n = if super::vec::dot(n, towards) < 0.0 {
                        n.map(|x| -x)
                    } else {
                        n
                    };
                    let load = NormalLoad {
                        volume: v,
                        f_n: props.k_n * v,
                    };
                    law_step(&law, &mut acc, (i, j), &props, (load, point, n));
                }
                continue;
            }
            // The certified lazy contact (src/geometry/lazy/): an overlap's outputs are the
            // exact path's bits; anything it cannot prove goes to the exact path.
            if self.certified {
                let (bi, li, ei) = (&self.bodies[i], &self.filters[i].0, enc[a]);
                let (bj, lj, ej) = (&self.bodies[j], &self.filters[j].0, enc[b]);
                let pa = Posed {
                    shape: &bi.local,
                    local: li,
                    world: ei,
                    q: bi.state.ori,
                    t: bi.state.pos,
                };
                let pb = Posed {
                    shape: &bj.local,
                    local: lj,
                    world: ej,
                    q: bj.state.ori,
                    t: bj.state.pos,
                };
                let (lazy, level) = lazy_contact(&pa, &pb, props.k_n);
                self.filter_counts.count(&lazy, level);
                if lazy == Lazy::Empty {
                    if let Some(c) = lazy_separation(&pa, &pb, self.hints.get(&(i, j))) {
                        self.filter_counts.separation += 1;
                        hints.insert((i, j), c);
                        continue;
                    }
                    self.filter_counts.exact_separation += 1;
                }
                if let Lazy::Overlap(o) = lazy {
                    let load = NormalLoad {
                        volume: o.volume,
                        f_n: o.f_n,
                    };
                    law_step(&law, &mut acc, (i, j), &props, (load, o.point, o.normal));
                    continue;
                }
            }
            for k in [i, j] {
                if self.fixed_shapes[k].is_none() && moving[k].is_none() {
                    moving[k] = Some(WorldShape::of(&self.bodies[k]));
                }
            }
            let shape = |k: usize| {
                self.fixed_shapes[k]
                    .as_ref()
                    .or(moving[k].as_ref())
                    .expect("formed above")
            };
            let (wi, wj) = (shape(i), shape(j));
            let shapes = [&wi.shape, &wj.shape];
            // The hint, from local to this step's world indices.
            let hint = self
                .hints
                .get(&(i, j))
                .map(|h| h.mapped(&wi.maps, &wj.maps, Towards::World));
            let to_local = |c: &Candidate| c.mapped(&wi.maps, &wj.maps, Towards::Local);
            // A hint that names no candidate (only possible from an edited or foreign
            // checkpoint: motions keep the combinatorics) is dropped, not fatal.
            let c = match contact(shapes[0], shapes[1], hint, self.params.precision) {
                Err(ContactError::InvalidHint(_)) => {
                    contact(shapes[0], shapes[1], None, self.params.precision)
                }
                other => other,
            }
            .map_err(|source| StepError::Contact {
                step: self.step,
                a: self.bodies[i].name.clone(),
                b: self.bodies[j].name.clone(),
                source,
            })?;
            match c.outcome {
                ContactOutcome::Separated(p) => {
                    hints.insert((i, j), to_local(&p.candidate));
                }
                ContactOutcome::Touching { plane, .. } => {
                    hints.insert((i, j), to_local(&plane.candidate));
                }
                ContactOutcome::Overlap(o) => {
                    let point = o.contact_point.clone().map(|x| rational_to_f64(&x));
                    let load = NormalLoad::exact(&props, &o.volume);
                    law_step(&law, &mut acc, (i, j), &props, (load, point, o.normal_f64));
                }
            }
        }
        let Accumulated {
            mut forces,
            mut torques,
            contacts,
            records,
            friction,
        } = acc;
        self.energy.friction = friction;
        self.contacts = contacts;
        self.hints = hints;
        self.last_contacts = records;
        // (before crushing, which takes the contact forces exactly)
        if let Some(what) = self.non_finite_contact() {
            return Err(StepError::NonFinite(format!(
                "step {}: {what}",
                self.step + 1
            )));
        }
        let check = self
            .crushing
            .as_ref()
            .filter(|c| (self.step + 1) % c.every == 0)
            .map(|c| {
                super::crush::check(
                    &self.bodies,
                    &self.materials,
                    &self.last_contacts,
                    self.params.precision,
                    c,
                    self.step + 1,
                )
            });
        if let Some(check) = check {
            self.apply(check);
        }
        forces.resize(self.bodies.len(), [0.0; 3]);
        torques.resize(self.bodies.len(), [0.0; 3]);
        for (i, b) in self.bodies.iter_mut().enumerate().take(n) {
            if !b.active {
                continue;
            }
            match b.motion {
                Motion::Fixed => {}
                Motion::Prescribed => move_prescribed(b, dt),
                Motion::Free => {
                    let f = add(forces[i], b.external_force);
                    integrate_body(b, f, torques[i], &self.params, &mut self.energy);
                }
            }
        }
        self.last_forces = forces;
        self.step += 1;
        self.time += dt;
        // (the contact records were checked before crushing)
        match self.non_finite_state() {
            Some(what) => Err(StepError::NonFinite(format!("step {}: {what}", self.step))),
            None => Ok(()),
        }
    }

    /// The first quantity of the state that is not finite (or an orientation that is zero),
    /// named: what a step must never write. Checks the time, every active body's position,
    /// velocity, angular velocity, orientation and net contact force, the energies, and every
    /// contact's record.
    pub fn non_finite(&self) -> Option<String> {
        self.non_finite_state()
            .or_else(|| self.non_finite_contact())
    }

    /// [`Scene::non_finite`] without the contact records.
    fn non_finite_state(&self) -> Option<String> {
        let bad3 = |v: &V3| v.iter().any(|x| !x.is_finite());
        if !self.time.is_finite() {
            return Some("the time".into());
        }
        for (i, b) in self.bodies.iter().enumerate().filter(|(_, b)| b.active) {
            let s = &b.state;
            let zero = s.ori.iter().all(|x| *x == 0.0);
            let what = if bad3(&s.pos) {
                "position"
            } else if bad3(&s.vel) {
                "velocity"
            } else if bad3(&s.angvel) {
                "angular velocity"
            } else if s.ori.iter().any(|x| !x.is_finite()) || zero {
                "orientation"
            } else if self.last_forces.get(i).is_some_and(bad3) {
                "net contact force"
            } else {
                continue;
            };
            return Some(format!("body {}: {what}", b.name));
        }
        let e = &self.energy;
        for (x, what) in [
            (e.contact_work, "the contact work"),
            (e.gravity_work, "the gravity work"),
            (e.external_work, "the external work"),
            (e.damping_work, "the damping work"),
            (e.friction, "the friction dissipation"),
            (e.removed_kinetic, "the removed kinetic energy"),
            (self.removed_mass, "the removed mass"),
            (self.kinetic_energy(), "the kinetic energy"),
            (self.gravity_potential(), "the gravity potential"),
        ] {
            if !x.is_finite() {
                return Some(what.into());
            }
        }
        None
    }

    /// The first contact record of the last step with a quantity that is not finite, named.
    fn non_finite_contact(&self) -> Option<String> {
        let bad3 = |v: &V3| v.iter().any(|x| !x.is_finite());
        self.last_contacts.iter().find_map(|c| {
            let f = &c.forces;
            let bad = !(f.volume.is_finite() && f.f_n.is_finite())
                || [f.point, f.normal, f.shear, f.force].iter().any(bad3);
            bad.then(|| {
                format!(
                    "contact of {} and {}: force",
                    self.bodies[c.pair.0].name, self.bodies[c.pair.1].name
                )
            })
        })
    }

    /// Applies a crushing check: per split, in order, its kept pieces become new bodies, the
    /// parent is deactivated and its contact states and hints are dropped, and the removed mass
    /// and kinetic energy are logged.
    fn apply(&mut self, check: super::crush::Check) {
        self.undecided += check.record.undecided;
        self.last_check = Some(check.record);
        for split in check.splits {
            let mut record = split.breakage;
            for (body, piece) in split.pieces {
                self.pieces.push(piece);
                record.pieces.push(self.add_body(body));
            }
            let b = record.body;
            self.bodies[b].active = false;
            self.contacts.retain(|p, _| p.0 != b && p.1 != b);
            self.hints.retain(|p, _| p.0 != b && p.1 != b);
            self.removed_mass += record.removed_mass;
            self.energy.removed_kinetic += record.removed_kinetic;
            self.breakages.push(record);
        }
    }

    /// Appends a body (a piece made by crushing); its index.
    pub fn add_body(&mut self, b: Body) -> usize {
        self.fixed_shapes
            .push((b.motion == Motion::Fixed).then(|| WorldShape::of(&b)));
        self.filters.push(filter_of(&b));
        self.last_forces.push([0.0; 3]);
        self.bodies.push(b);
        self.bodies.len() - 1
    }

    /// Kinetic energy (translation + rotation) of the free bodies, J (prescribed bodies move as
    /// imposed: their energy, and the work of whatever drives them, are not in the balance).
    pub fn kinetic_energy(&self) -> f64 {
        self.bodies
            .iter()
            .filter(|b| b.active && b.motion == Motion::Free)
            .map(super::integrator::kinetic)
            .fold(0.0, |a, b| a + b)
    }

    /// Potential energy of gravity, -m g . x summed over free bodies, J.
    pub fn gravity_potential(&self) -> f64 {
        self.bodies
            .iter()
            .filter(|b| b.active && b.motion == Motion::Free)
            .map(|b| -b.mass * super::vec::dot(self.params.gravity, b.state.pos))
            .fold(0.0, |a, b| a + b)
    }
}
