//! Our DEM engine and YADE's Polyhedra module on the same scenes.
//!
//! Each test runs one scene file of `scripts/scenes/` through our engine (the library: parse,
//! then step) and compares it with YADE 2023.02a's run of the same file, checked in under
//! `golden/yade/scenes/` by `scripts/yade/run` (`scripts/yade/scenes.py`; mapping, observed
//! differences and their causes in `golden/yade/README.md`, "Scenes"; figures in
//! `golden/yade/SCENES.md`). Compared: the steps with a contact force (time of first impact,
//! contact durations, bounces), the bodies at YADE's output steps (positions, velocities, angular
//! velocities, rotations since step 0), the contact forces at every step, kinetic energies and
//! the final state. Every tolerance below was chosen from the measured difference (quoted), with
//! a margin, and a reason. `scripts/yade/scenes_report.py` makes the same checks with the same
//! tolerances for the report and for `scripts/yade/run --check`. A missing YADE file fails.

use polyoracle::dem::file::parse_scene;
use polyoracle::dem::vec::{V3, dot, mat_t_vec, norm, quat_matrix, sub};
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The checks, as in scenes_report.py (`checks`). Units: steps, m, m/s, rad/s, rad; `Rel`:
/// relative to our value (to our peak for force series).
#[derive(Clone, Copy, Debug)]
enum Check {
    /// |first step with a contact force, ours - YADE's| (steps).
    FirstContact,
    /// The contact intervals (runs of steps with a contact force): the same number, and the
    /// largest shift of an interval's first or last step (steps).
    Intervals,
    /// Largest |x_ours - x_yade| over YADE's output steps and the free bodies (m).
    Position,
    /// Largest velocity difference (m/s).
    Velocity,
    /// Largest angular velocity difference (rad/s).
    AngularVelocity,
    /// Largest angle between the two rotations since step 0 (rad).
    Rotation,
    /// Largest |sum of |F_n| at a step, ours - YADE's| over all steps / our peak sum.
    ForceSeriesRel,
    /// Largest |F_s ours - F_s YADE| over the contacts both have at a step / our peak sum of
    /// |F_n|.
    ShearRel,
    /// |peak sum of |F_n|, ours - YADE's| / ours.
    PeakForceRel,
    /// |x velocity at the end, ours - YADE's| per free body (m/s).
    FinalVx,
    /// |height at the end, ours - YADE's| per free body (m).
    FinalHeight,
    /// |kinetic energy at the end, ours - YADE's| / ours.
    KineticEndRel,
    /// |KE_end / KE_0 - 1|, each engine (a bound, not a comparison).
    EnergyChange,
    /// Largest |(v_y, v_z)| of a free body at the end, each engine (m/s).
    SidewaysSpeed,
    /// Largest |w| of a free body at the end, each engine (rad/s).
    Spin,
    /// |sum of |F_n| at the end / weight - 1| per free body, each engine.
    SupportRel,
    /// Largest |x|, |y| of a free body over the output steps, each engine (m).
    Drift,
    /// Largest |w| of a free body over the output steps, each engine (rad/s).
    DriftSpin,
    /// |contact steps at the Coulomb cap (|F_s| >= (1 - 1e-9) tan(phi) |F_n|), ours - YADE's|
    /// (a count of (step, contact) pairs).
    CapSteps,
    /// The pairs of bodies that touched: the same set in both, and the largest shift of a pair's
    /// first contact step (steps).
    PairFirsts,
    /// Largest position difference over the output steps up to the given step (m).
    EarlyPosition(u64),
    /// Largest angular velocity difference over the output steps up to the given step (rad/s).
    EarlyAngularVelocity(u64),
    /// Largest |mean height of the free bodies, ours - YADE's| over the output steps (m).
    MeanHeight,
    /// Largest |kinetic energy, ours - YADE's| over the output steps / our largest.
    KineticEnvelopeRel,
    /// Largest |number of contacts, ours - YADE's| over the output steps.
    ContactCount,
    /// Largest |load on the fixed bodies (their contact force along gravity), ours - YADE's|
    /// over the output steps / the weight of the free bodies.
    LoadRel,
    /// |E_lost ours - E_lost YADE| / E_lost ours, E_lost the kinetic + gravity potential energy
    /// lost from step 0 to the end.
    EnergyLostRel,
    /// Largest displacement across gravity of a free body at rest at step 0, over the output
    /// steps, ours (m).
    RestDrift,
    /// The same for YADE, which must be at least the value (its shared shear force).
    RestDriftYadeAtLeast,
    /// Largest |F_s| / (tan(phi) |F_n|) on the contacts of the bodies at rest at step 0, ours.
    RestShear,
    /// The same for YADE, at least the value.
    RestShearYadeAtLeast,
}
use Check::*;

/// Two equal 40 mm cubes head-on at 1 m/s, no gravity, damping or friction
/// (`scripts/scenes/head_on.json`). Their side faces are coplanar: the paper's shell-curve
/// normal is degenerate. Once rounding tilts a cube (the 1e-80 residue of our MPFR normal on the
/// first step, YADE's double rounding), the side faces of P_I come from either cube and the
/// least-squares normal tilts by up to overlap / side, 2.7e-3 rad here, differently in the two
/// engines (golden/yade/README.md, "Scenes"). So sideways velocity and spin are only bounded;
/// along the axis the engines agree to the effect of the tilt on the axial force.
const HEAD_ON: &[(Check, f64)] = &[
    // Both evaluate the same positions with the same order of operations: the same steps.
    // Measured 0 and 0 (contact from step 102 to 133 in both).
    (FirstContact, 1.0),
    (Intervals, 1.0),
    // Measured 6.9e-6: the tilts (up to 2.7e-3 and 1.9e-3 rad) take 1 - cos of the force off
    // the axis, differently.
    (PeakForceRel, 1e-4),
    // The rebound, 0.50005 m/s for each cube in both engines; measured 5.1e-6 m/s.
    (FinalVx, 5e-5),
    // Measured 1.5e-5.
    (KineticEndRel, 1e-4),
    // Both engines gain energy: 2.5e-4 (ours) and 2.4e-4 (YADE) of the kinetic energy; 2.1e-4
    // of ours is the leapfrog's error at omega dt = 0.098 (it shrinks with dt), about 4.5e-5 the
    // sideways and spin energy the tilted normal puts in, which does not shrink with dt (the
    // normal is not the gradient direction of V_I there: the force is not conservative).
    (EnergyChange, 1e-3),
    // Measured 2.1e-3 m/s (ours), 9.8e-4 (YADE): of order (tilt) x (impulse) / mass.
    (SidewaysSpeed, 5e-3),
    // Measured 0.16 rad/s (ours), 0.074 (YADE).
    (Spin, 0.5),
];

/// A 40 mm and a 30 mm cube head-on (`scripts/scenes/head_on_unequal.json`, the cubes of
/// tests/dem.rs): the small cube's face lies inside the large one's, the shell curve is a planar
/// square and the normal exact, nothing breaks the symmetry: the engines agree to rounding.
const HEAD_ON_UNEQUAL: &[(Check, f64)] = &[
    (FirstContact, 1.0),      // measured 0
    (Intervals, 1.0),         // measured 0 (102 to 133)
    (Position, 1e-12),        // m; measured 7.2e-17
    (Velocity, 1e-10),        // m/s; measured 4.0e-14
    (AngularVelocity, 1e-10), // rad/s; measured 9.7e-16 (YADE's rounding; ours 5e-78)
    (PeakForceRel, 1e-10),    // measured 3.5e-15
    (FinalVx, 1e-10),         // m/s; measured 4.0e-14
    (KineticEndRel, 1e-10),   // measured 9.5e-14
    // The leapfrog's error at omega dt = 0.095, the same in both: 7.2e-4.
    (EnergyChange, 2e-3),
    (SidewaysSpeed, 1e-12), // m/s; measured 7e-80 (ours), 1.0e-17 (YADE)
    (Spin, 1e-12),          // rad/s; measured 5e-78, 9.7e-16
];

/// A 40 x 30 x 20 mm brick dropped flat from 1 mm onto a fixed steel plate, gravity, damping
/// 0.2, friction 0.5 (`scripts/scenes/drop.json`): 11 impacts, at rest at the end.
const DROP: &[(Check, f64)] = &[
    (FirstContact, 1.0), // measured 0 (step 799)
    (Intervals, 1.0),    // measured 0 (the same 11 intervals)
    // Measured 2.2e-9 m and 6.7e-6 m/s. The runs agree to 1e-15 m until step 3721, the last
    // step of the 7th impact: the intersection is a slab 2.9e-10 m thin and YADE's volume is
    // 83 % off (its first choice of interior point, the previous contact point, lies outside
    // the slab, and its fallback is ill-conditioned); that force error (2.6e-4 N for one step)
    // changes v by 1e-7 m/s, and the four later impacts amplify it.
    (Position, 1e-7),
    (Velocity, 1e-4),
    (ForceSeriesRel, 1e-3), // measured 9.1e-5, the same cause
    // The peak is the first impact, where everything agrees; measured 3.0e-14.
    (PeakForceRel, 1e-10),
    // Resting height 9.99944e-3 m in both (penetration 0.56 um); measured 1.0e-10 m.
    (FinalHeight, 1e-8),
    // A residual bounce: measured 6.2e-3 (ours), 6.1e-3 (YADE) of the weight.
    (SupportRel, 0.02),
    // A vertical drop stays vertical: measured 1.5e-81 m, 1e-77 rad/s (ours: MPFR residues of
    // the normal), 2.0e-15 m, 5.6e-11 rad/s (YADE's double rounding).
    (Drift, 1e-12),
    (DriftSpin, 1e-9),
];

/// The same brick spinning at 3 rad/s about y (`scripts/scenes/drop_spin.json`): it lands on an
/// edge and rocks, with friction (shear forces, Coulomb cap, rotation), 13 impacts.
const DROP_SPIN: &[(Check, f64)] = &[
    (FirstContact, 1.0),     // measured 0 (step 506)
    (Intervals, 1.0),        // measured 0 (the same 13 intervals)
    (Position, 1e-8),        // m; measured 2.9e-11
    (Velocity, 1e-5),        // m/s; measured 1.8e-7
    (AngularVelocity, 1e-3), // rad/s; measured 1.3e-5 (near rest, from spin 3 rad/s)
    (Rotation, 1e-6),        // rad; measured 1.8e-9
    (ForceSeriesRel, 1e-5),  // measured 2.1e-7
    (ShearRel, 1e-4),        // measured 7.0e-6
    (PeakForceRel, 1e-10),   // measured 5.4e-14
    (FinalHeight, 1e-8),     // m; measured 5.3e-14
    (SupportRel, 0.02),      // measured 7.5e-7 (ours), 8.4e-7 (YADE)
];

/// An oblique collision of two ballast grains with friction (`scripts/scenes/oblique.json`,
/// `scripts/scenes/make_oblique.py`): grain a at 0.5 m/s, grain b at rest with its centroid 10 mm
/// off a's path; no gravity, no damping, k_n 1e9 N/m^3, k_s 1e6 N/m, friction 0.5. Two contact
/// intervals (the spinning grains touch again), 649 of 1117 contact steps at the Coulomb cap,
/// sticking between; separated at the end. The engines agree to rounding, except that YADE
/// misses the first step (its first-step defect).
const OBLIQUE: &[(Check, f64)] = &[
    // Measured 1: at step 114 our V_I is 1.6e-15 m^3 (F_n 8.2e-7 N); YADE's Ig2 made no
    // usable geometry on that first evaluation (the interior-point defect of a new contact,
    // golden/yade/README.md), Law2 dropped the interaction, and step 115 made it again.
    (FirstContact, 1.0),
    (Intervals, 1.0), // measured 1 (114-482, 946-1693; YADE 115-482, 946-1693)
    // The missed step changes the velocities by 8e-11 m/s; the shear is at the cap on the
    // following steps in both, which erases the history. Measured 2.9e-12 m, 1.0e-9 m/s,
    // 1.2e-7 rad/s (spin 18 rad/s), 3.6e-10 rad.
    (Position, 1e-10),
    (Velocity, 1e-7),
    (AngularVelocity, 1e-5),
    (Rotation, 1e-8),
    (ForceSeriesRel, 1e-6), // measured 4.5e-8, the missed step 114
    (ShearRel, 1e-6),       // measured 3.0e-8
    (PeakForceRel, 1e-8),   // measured 7.9e-10
    (KineticEndRel, 1e-8),  // measured 2.8e-10 (3.9 % of the kinetic energy lost to friction)
    (CapSteps, 2.0),        // measured 1 (649 of 1117, YADE 648 of 1116: the missed step)
];

/// A brick sliding at 0.2 m/s on a fixed plate until friction stops it
/// (`scripts/scenes/slide.json`; the control for slide_two: one frictional contact).
const SLIDE: &[(Check, f64)] = &[
    // Placed at its resting overlap: contact from step 1. Measured 0 and 0.
    (FirstContact, 1.0),
    (Intervals, 1.0),
    (Position, 1e-10),       // m; measured 2.5e-13
    (Velocity, 1e-7),        // m/s; measured 1.3e-9
    (AngularVelocity, 1e-6), // rad/s; measured 1.0e-8
    (Rotation, 1e-9),        // rad; measured 3.8e-12
    (ForceSeriesRel, 1e-5),  // measured 6.1e-7
    (ShearRel, 1e-6),        // measured 9.6e-8
    (CapSteps, 2.0),         // measured 0 (1556 of 2000 in both)
    (FinalHeight, 1e-10),    // m; measured 1.2e-13
];

/// The sliding brick of slide.json and a second brick at rest on the same plate 0.1 m away
/// (`scripts/scenes/slide_two.json`). The bricks never touch: in our engine the brick at rest
/// stays put and its contact has no shear; YADE's Law2 keeps one shear force for all contacts
/// (a member of the functor), so the brick at rest inherits the slider's friction force, at the
/// Coulomb cap, and is dragged (golden/yade/README.md, "Scenes"). Our engine is the reference.
const SLIDE_TWO: &[(Check, f64)] = &[
    (FirstContact, 1.0), // measured 0
    (Intervals, 1.0),    // measured 0 (1-2000)
    // Ours: measured 1.3e-89 m and |F_s| / cap 1.8e-82 (MPFR residues of the normal).
    (RestDrift, 1e-12),
    (RestShear, 1e-12),
    // YADE: measured 5.3e-4 m (dragged at up to 0.0184 m/s = mu m g / (k_s dt)) and 1.0 (the
    // slider's shear force, at the cap, from step 2 on).
    (RestDriftYadeAtLeast, 1e-4),
    (RestShearYadeAtLeast, 0.5),
];

/// Box20's floor and its first grain alone (`scripts/scenes/box20_grain0.json`, 5000 steps):
/// the grain lands on a vertex, rocks and bounces (three contact intervals, 1191 of 1988
/// contact steps at the Coulomb cap). One contact at a time: the engines agree to rounding, so
/// the divergence of box20_short is YADE's shared shear force, not chaos (our grain 0 in box20
/// is bit for bit this grain: contacts are independent in our engine).
const BOX20_GRAIN0: &[(Check, f64)] = &[
    (FirstContact, 1.0),     // measured 0 (step 799)
    (Intervals, 1.0),        // measured 0
    (Position, 1e-12),       // m; measured 6.6e-15 (in three YADE heap layouts)
    (Velocity, 1e-10),       // m/s; measured 9.8e-13
    (AngularVelocity, 1e-8), // rad/s; measured 6.1e-11
    (Rotation, 1e-11),       // rad; measured 1.8e-13
    (ForceSeriesRel, 1e-9),  // measured 6.2e-12
    (ShearRel, 1e-9),        // measured 8.5e-12
    (PeakForceRel, 1e-10),   // measured 6.4e-13
    (CapSteps, 2.0),         // measured 0
];

/// The first 2000 steps of box20 (`scripts/scenes/box20_short.json`, from box20.json by
/// derive_scene.py; 5000 steps would take our engine 4.5 min): 20 ballast grains dropped 1 mm
/// onto the steel floor of a box, damping 0.2, friction 0.5. Every grain lands on step 799 and
/// touches only the floor (no grain or wall contact in either engine); about 15 frictional
/// contacts at a time. YADE's Law2 shares one shear force among them, so from step 800 on each
/// contact starts from another grain's shear force: the grains' rotations differ by 0.17 rad/s
/// after 100 steps and 3.8 rad/s after 600 (ours: the same grain alone, box20_grain0, agrees
/// with YADE to 6e-11 rad/s). So only the fall, the first impacts and statistics are compared;
/// the statistics' tolerances measure the effect of YADE's defect (four YADE runs, different
/// heap layouts, which change how the shear leaks: the spread is quoted), not an accuracy.
/// YADE writes contact rows only at its output steps and on the first step of each contact.
const BOX20_SHORT: &[(Check, f64)] = &[
    // The same 20 (floor, grain) pairs, all first on step 799; measured 0.
    (PairFirsts, 1.0),
    // Identical up to the step after the first impacts: 1.2e-16 m (YADE's centroids of the f64
    // vertices), 1.3e-11 to 1.4e-11 rad/s (the first shear forces).
    (EarlyPosition(800), 1e-12),
    (EarlyAngularVelocity(800), 1e-9),
    // Mean height of the grains (25.4 mm at the end); measured 2.8e-4 to 3.1e-4 m.
    (MeanHeight, 1e-3),
    // Measured 0.12 to 0.14 of our peak 0.0242 J.
    (KineticEnvelopeRel, 0.3),
    // Measured 4 to 5 (at the end ours has all 20 grains in the air, YADE 4 or 5 on the floor).
    (ContactCount, 8.0),
    // The floor's load, up to 4.5 times the weight at the first impacts; measured 0.41 to 0.43.
    (LoadRel, 1.0),
    // Ours loses 0.0179 J (damping; friction 1.7e-9 J: our grains stick), YADE 0.36 to 0.46
    // more (its leaked shear forces slide at the cap).
    (EnergyLostRel, 1.0),
];

/// The scenes and their checks, in the order of golden/yade/scenes/index.json.
const SCENES: &[(&str, &[(Check, f64)])] = &[
    ("head_on", HEAD_ON),
    ("head_on_unequal", HEAD_ON_UNEQUAL),
    ("drop", DROP),
    ("drop_spin", DROP_SPIN),
    ("oblique", OBLIQUE),
    ("slide", SLIDE),
    ("slide_two", SLIDE_TWO),
    ("box20_grain0", BOX20_GRAIN0),
    ("box20_short", BOX20_SHORT),
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(p: &Path, how_to_make: &str) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| {
        panic!(
            "{} cannot be read ({e}); it is written by {how_to_make}",
            p.display()
        )
    })
}

/// A body at an output step.
#[derive(Clone, Copy, Debug)]
struct BodyRow {
    pos: V3,
    vel: V3,
    angvel: V3,
    ori: [f64; 4],
    /// The total contact force on the body in that step (for a fixed body the reaction).
    force: V3,
}

/// A contact at a step (volumes and normals are compared in SCENES.md, not asserted).
#[derive(Clone, Copy, Debug)]
struct ContactRow {
    pair: (usize, usize),
    f_n: f64,
    shear: V3,
}

/// One engine's run of a scene.
#[derive(Default)]
struct Run {
    /// At the output steps, per body.
    bodies: BTreeMap<u64, Vec<BodyRow>>,
    /// At every step with a contact force.
    contacts: BTreeMap<u64, Vec<ContactRow>>,
    /// Kinetic energy of the free bodies at the output steps.
    kinetic: BTreeMap<u64, f64>,
    /// Gravity potential of the free bodies at the output steps.
    potential: BTreeMap<u64, f64>,
    /// Masses (kg).
    mass: Vec<f64>,
    /// The contact rows are complete at every step (else, YADE's many-body scenes, only at the
    /// output steps and on the first step of each contact).
    every_step: bool,
}

impl Run {
    fn force_sum(&self, step: u64) -> f64 {
        self.contacts
            .get(&step)
            .map_or(0.0, |c| c.iter().map(|r| r.f_n).sum())
    }
}

/// The scene, its free bodies and our run of it.
fn run_ours(name: &str) -> (Value, Vec<usize>, Run) {
    let path = root().join("scripts/scenes").join(format!("{name}.json"));
    let doc: Value = serde_json::from_str(&read(&path, "hand (a scene file)")).unwrap();
    let mut file = parse_scene(&doc).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let free: Vec<usize> = (0..file.scene.bodies.len())
        .filter(|&i| doc["bodies"][i]["motion"].as_str().unwrap_or("free") == "free")
        .collect();
    let mut run = Run {
        mass: file.scene.bodies.iter().map(|b| b.mass).collect(),
        every_step: true,
        ..Run::default()
    };
    let record = |s: &polyoracle::dem::scene::Scene, run: &mut Run| {
        let rows = s
            .bodies
            .iter()
            .enumerate()
            .map(|(i, b)| BodyRow {
                pos: b.state.pos,
                vel: b.state.vel,
                angvel: b.state.angvel,
                ori: b.state.ori,
                force: s.last_forces.get(i).copied().unwrap_or([0.0; 3]),
            })
            .collect();
        run.bodies.insert(s.step, rows);
        run.kinetic.insert(s.step, s.kinetic_energy());
        run.potential.insert(s.step, s.gravity_potential());
    };
    record(&file.scene, &mut run);
    while file.scene.step < file.steps {
        file.scene.advance().unwrap();
        let s = &file.scene;
        let rows: Vec<ContactRow> = s
            .last_contacts
            .iter()
            .map(|c| ContactRow {
                pair: c.pair,
                f_n: c.forces.f_n,
                shear: c.forces.shear,
            })
            .collect();
        if !rows.is_empty() {
            run.contacts.insert(s.step, rows);
        }
        if s.step % file.output_every == 0 || s.step == file.steps {
            record(s, &mut run);
        }
    }
    (doc, free, run)
}

/// CSV rows as maps from column name to value.
fn csv(p: &Path) -> Vec<BTreeMap<String, f64>> {
    let text = read(p, "scripts/yade/run (scripts/yade/scenes.py)");
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().expect("a header").split(',').collect();
    lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            assert_eq!(v.len(), head.len(), "{}: {l}", p.display());
            head.iter()
                .zip(v)
                .map(|(k, x)| {
                    let x: f64 = x
                        .parse()
                        .unwrap_or_else(|_| panic!("{}: {k} = {x}", p.display()));
                    (k.to_string(), x)
                })
                .collect()
        })
        .collect()
}

fn v3(r: &BTreeMap<String, f64>, k: [&str; 3]) -> V3 {
    k.map(|k| r[k])
}

/// YADE's run of the scene (golden/yade/scenes/), with its kinetic energies computed from its
/// masses and principal inertia (index.json).
fn run_yade(name: &str, free: &[usize], gravity: V3) -> Run {
    let dir = root().join("golden/yade/scenes");
    let index: Value =
        serde_json::from_str(&read(&dir.join("index.json"), "scripts/yade/run")).unwrap();
    assert_eq!(index["format"], "polyoracle-yade-scenes/1");
    let entry = index["scenes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == name)
        .unwrap_or_else(|| panic!("golden/yade/scenes/index.json has no scene {name}"));
    assert!(entry.get("yade_error").is_none(), "{name}: {entry}");
    let bodies = entry["bodies"].as_array().unwrap();
    let mut run = Run {
        mass: bodies.iter().map(|b| b["mass"].as_f64().unwrap()).collect(),
        every_step: entry["contact_rows"].as_str().unwrap_or("every step") == "every step",
        ..Run::default()
    };
    for r in csv(&dir.join(entry["files"]["bodies"].as_str().unwrap())) {
        let row = BodyRow {
            pos: v3(&r, ["x", "y", "z"]),
            vel: v3(&r, ["vx", "vy", "vz"]),
            angvel: v3(&r, ["wx", "wy", "wz"]),
            ori: [r["qw"], r["qx"], r["qy"], r["qz"]],
            force: v3(&r, ["fx", "fy", "fz"]),
        };
        let rows = run.bodies.entry(r["step"] as u64).or_default();
        assert_eq!(
            rows.len(),
            r["body"] as usize,
            "{name}: bodies out of order"
        );
        rows.push(row);
    }
    for (&step, rows) in &run.bodies {
        let (mut ke, mut pe) = (0.0, 0.0);
        for &i in free {
            let b = &rows[i];
            let inertia: Vec<f64> = bodies[i]["inertia"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            let wb = mat_t_vec(&quat_matrix(b.ori), b.angvel);
            ke += 0.5 * run.mass[i] * dot(b.vel, b.vel);
            ke += 0.5 * (0..3).map(|k| inertia[k] * wb[k] * wb[k]).sum::<f64>();
            pe -= run.mass[i] * dot(gravity, b.pos);
        }
        run.kinetic.insert(step, ke);
        run.potential.insert(step, pe);
    }
    for r in csv(&dir.join(entry["files"]["contacts"].as_str().unwrap())) {
        run.contacts
            .entry(r["step"] as u64)
            .or_default()
            .push(ContactRow {
                pair: (r["a"] as usize, r["b"] as usize),
                f_n: r["f_n"],
                shear: v3(&r, ["fsx", "fsy", "fsz"]),
            });
    }
    run
}

/// The scene's gravity (m/s^2; default 0).
fn doc_gravity(doc: &Value) -> V3 {
    doc.get("gravity")
        .and_then(Value::as_array)
        .map_or([0.0; 3], |a| [0, 1, 2].map(|k| a[k].as_f64().unwrap()))
}

fn intervals(steps: impl Iterator<Item = u64>) -> Vec<(u64, u64)> {
    let mut out: Vec<(u64, u64)> = Vec::new();
    for s in steps {
        match out.last_mut() {
            Some(last) if s == last.1 + 1 => last.1 = s,
            _ => out.push((s, s)),
        }
    }
    out
}

fn qmul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

fn qconj(q: [f64; 4]) -> [f64; 4] {
    [q[0], -q[1], -q[2], -q[3]]
}

/// Rotation angle of a unit quaternion, in [0, pi].
fn qangle(q: [f64; 4]) -> f64 {
    2.0 * norm([q[1], q[2], q[3]]).atan2(q[0].abs())
}

/// Evaluates `checks` on the two runs: one line per check, and the failures.
fn evaluate(
    name: &str,
    doc: &Value,
    free: &[usize],
    ours: &Run,
    yade: &Run,
    checks: &[(Check, f64)],
) -> (Vec<String>, Vec<String>) {
    let steps: Vec<u64> = yade.bodies.keys().copied().collect();
    let last = doc["steps"].as_u64().unwrap();
    let every = doc["output"]["every"].as_u64().unwrap_or(100);
    let mut want: BTreeSet<u64> = (0..=last).step_by(every as usize).collect();
    want.insert(last);
    assert_eq!(
        steps,
        want.into_iter().collect::<Vec<_>>(),
        "{name}: YADE's output steps"
    );
    let n = doc["bodies"].as_array().unwrap().len();
    for s in &steps {
        assert_eq!(yade.bodies[s].len(), n, "{name}: step {s}: YADE's bodies");
        assert_eq!(ours.bodies[s].len(), n);
    }
    // YADE's contact rows are complete at every step, or (many bodies) at the output steps
    // (plus the first step of each contact); per-step comparisons use the complete steps.
    let outs: BTreeSet<u64> = steps.iter().copied().collect();
    let complete = |s: &u64| yade.every_step || outs.contains(s);
    let io = intervals(ours.contacts.keys().copied());
    let iy = yade
        .every_step
        .then(|| intervals(yade.contacts.keys().copied()));
    let mut max = [0.0f64; 4]; // position, velocity, angular velocity, rotation
    let mut per_step: BTreeMap<u64, [f64; 4]> = BTreeMap::new();
    for s in &steps {
        let ps = per_step.entry(*s).or_default();
        for &i in free {
            let (o, y) = (ours.bodies[s][i], yade.bodies[s][i]);
            let ro = qmul(o.ori, qconj(ours.bodies[&0][i].ori));
            let ry = qmul(y.ori, qconj(yade.bodies[&0][i].ori));
            let d = [
                norm(sub(o.pos, y.pos)),
                norm(sub(o.vel, y.vel)),
                norm(sub(o.angvel, y.angvel)),
                qangle(qmul(ro, qconj(ry))),
            ];
            for k in 0..4 {
                max[k] = max[k].max(d[k]);
                ps[k] = ps[k].max(d[k]);
            }
        }
    }
    let peak = |r: &Run| {
        r.contacts
            .keys()
            .filter(|s| r.every_step || outs.contains(s))
            .map(|&s| r.force_sum(s))
            .fold(0.0, f64::max)
    };
    let (peak_o, peak_y) = (peak(ours), peak(yade));
    let all: BTreeSet<u64> = ours
        .contacts
        .keys()
        .chain(yade.contacts.keys())
        .filter(|s| complete(s))
        .copied()
        .collect();
    let force_series = all
        .iter()
        .map(|&s| (ours.force_sum(s) - yade.force_sum(s)).abs())
        .fold(0.0, f64::max)
        / peak_o;
    let mut shear = 0.0f64;
    for (s, ys) in &yade.contacts {
        for y in ys {
            if let Some(o) = ours
                .contacts
                .get(s)
                .and_then(|c| c.iter().find(|o| o.pair == y.pair))
            {
                shear = shear.max(norm(sub(o.shear, y.shear)) / peak_o);
            }
        }
    }
    let (ko0, ko1, ky0, ky1) = (
        ours.kinetic[&0],
        ours.kinetic[&last],
        yade.kinetic[&0],
        yade.kinetic[&last],
    );
    let g = norm(doc_gravity(doc));
    // Friction coefficient of a pair: tan(min(phi_a, phi_b)) of the scene's materials.
    let phi: Vec<f64> = doc["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| {
            doc["materials"]
                .as_array()
                .unwrap()
                .iter()
                .find(|m| m["name"] == b["material"])
                .and_then(|m| m["friction"].as_f64())
                .unwrap_or(0.0)
        })
        .collect();
    let mu = |(a, b): (usize, usize)| phi[a].min(phi[b]).tan();
    // A contact at the Coulomb cap (within rounding: the engines' tan may differ by an ulp).
    let at_cap = |r: &ContactRow| norm(r.shear) >= (1.0 - 1e-9) * mu(r.pair) * r.f_n;
    let cap_steps = |r: &Run| {
        r.contacts
            .iter()
            .filter(|(s, _)| r.every_step || outs.contains(s))
            .map(|(_, c)| c.iter().filter(|x| at_cap(x)).count())
            .sum::<usize>() as f64
    };
    let pair_firsts = |r: &Run| {
        let mut f: BTreeMap<(usize, usize), u64> = BTreeMap::new();
        for (&s, c) in &r.contacts {
            for x in c {
                f.entry(x.pair).or_insert(s);
            }
        }
        f
    };
    // The free bodies at rest at step 0: displacement across gravity, shear on their contacts.
    let zero = |v: &Value| {
        v.as_array()
            .is_none_or(|a| a.iter().all(|x| x.as_f64() == Some(0.0)))
    };
    let resting: Vec<usize> = free
        .iter()
        .copied()
        .filter(|&i| {
            zero(&doc["bodies"][i]["velocity"]) && zero(&doc["bodies"][i]["angular_velocity"])
        })
        .collect();
    let across = |d: V3| {
        if g == 0.0 {
            return norm(d);
        }
        let gv = doc_gravity(doc);
        let along = dot(d, gv) / g;
        norm(std::array::from_fn(|k| d[k] - along * gv[k] / g))
    };
    let rest_drift = |r: &Run| {
        steps
            .iter()
            .flat_map(|s| resting.iter().map(move |&i| (s, i)))
            .map(|(s, i)| across(sub(r.bodies[s][i].pos, r.bodies[&0][i].pos)))
            .fold(0.0, f64::max)
    };
    let rest_shear = |r: &Run| {
        r.contacts
            .iter()
            .filter(|(s, _)| r.every_step || outs.contains(s))
            .flat_map(|(_, c)| c.iter())
            .filter(|x| {
                (resting.contains(&x.pair.0) || resting.contains(&x.pair.1)) && mu(x.pair) > 0.0
            })
            .map(|x| norm(x.shear) / (mu(x.pair) * x.f_n))
            .fold(0.0, f64::max)
    };
    // Statistics at the output steps: mean height of the free bodies, kinetic energy, number of
    // contacts, load on the fixed bodies (contact force along gravity) / weight (YADE's masses).
    let fixed: Vec<usize> = (0..n).filter(|i| !free.contains(i)).collect();
    let weight = g * free.iter().map(|&i| yade.mass[i]).sum::<f64>();
    let stats = |r: &Run, s: u64| {
        let b = &r.bodies[&s];
        let gv = doc_gravity(doc);
        [
            free.iter().map(|&i| b[i].pos[2]).sum::<f64>() / free.len() as f64,
            r.kinetic[&s],
            r.contacts.get(&s).map_or(0, Vec::len) as f64,
            fixed.iter().map(|&i| dot(b[i].force, gv)).sum::<f64>() / (g * weight),
        ]
    };
    let stat_diff = |k: usize| {
        steps
            .iter()
            .map(|&s| (stats(ours, s)[k] - stats(yade, s)[k]).abs())
            .fold(0.0, f64::max)
    };
    let ke_peak = steps.iter().map(|s| ours.kinetic[s]).fold(0.0, f64::max);
    let lost = |r: &Run| r.kinetic[&0] + r.potential[&0] - r.kinetic[&last] - r.potential[&last];
    let mut lines = Vec::new();
    let mut failures = Vec::new();
    let mut push = |what: String, diff: Option<f64>, tol: f64, at_least: bool| {
        // at_least: a defect of YADE that the checked-in run must show.
        let ok = diff.is_some_and(|d| if at_least { d >= tol } else { d <= tol });
        let line = format!(
            "{name}: {what}: {} ({} {tol:e}){}",
            diff.map_or("numbers differ".to_string(), |d| format!("{d:e}")),
            if at_least { "at least" } else { "allowed" },
            if ok { "" } else { "  FAILS" }
        );
        if !ok {
            failures.push(line.clone());
        }
        lines.push(line);
    };
    let fin = |r: &Run, i: usize| r.bodies[&last][i];
    for &(check, tol) in checks {
        let at_least = matches!(check, RestDriftYadeAtLeast | RestShearYadeAtLeast);
        let mut add = |what: String, diff: Option<f64>, tol: f64| push(what, diff, tol, at_least);
        match check {
            FirstContact => add(
                format!(
                    "first step with a contact force, ours {:?}, YADE {:?}",
                    io.first().map(|x| x.0),
                    iy.as_ref().and_then(|iy| iy.first()).map(|x| x.0)
                ),
                match (io.first(), iy.as_ref().and_then(|iy| iy.first())) {
                    (Some(a), Some(b)) => Some(a.0.abs_diff(b.0) as f64),
                    _ => None,
                },
                tol,
            ),
            Intervals => add(
                format!(
                    "contact intervals: {} (ours), {:?} (YADE); largest shift of an end",
                    io.len(),
                    iy.as_ref().map(Vec::len)
                ),
                iy.as_ref().filter(|iy| iy.len() == io.len()).map(|iy| {
                    io.iter()
                        .zip(iy)
                        .map(|(a, b)| a.0.abs_diff(b.0).max(a.1.abs_diff(b.1)) as f64)
                        .fold(0.0, f64::max)
                }),
                tol,
            ),
            Position => add("largest position difference (m)".into(), Some(max[0]), tol),
            Velocity => add(
                "largest velocity difference (m/s)".into(),
                Some(max[1]),
                tol,
            ),
            AngularVelocity => add(
                "largest angular velocity difference (rad/s)".into(),
                Some(max[2]),
                tol,
            ),
            Rotation => add(
                "largest rotation difference (rad)".into(),
                Some(max[3]),
                tol,
            ),
            ForceSeriesRel => add(
                "largest difference of sum |F_n| at a step / our peak".into(),
                Some(force_series),
                tol,
            ),
            ShearRel => add(
                "largest shear force difference / our peak sum |F_n|".into(),
                Some(shear),
                tol,
            ),
            PeakForceRel => add(
                format!("peak sum |F_n|, ours {peak_o:e} N, YADE {peak_y:e} N, relative"),
                Some((peak_o - peak_y).abs() / peak_o),
                tol,
            ),
            FinalVx => {
                for &i in free {
                    let (o, y) = (fin(ours, i).vel[0], fin(yade, i).vel[0]);
                    add(
                        format!("x velocity of body {i} at the end, ours {o:e}, YADE {y:e}"),
                        Some((o - y).abs()),
                        tol,
                    );
                }
            }
            FinalHeight => {
                for &i in free {
                    let (o, y) = (fin(ours, i).pos[2], fin(yade, i).pos[2]);
                    add(
                        format!("height of body {i} at the end, ours {o:e}, YADE {y:e}"),
                        Some((o - y).abs()),
                        tol,
                    );
                }
            }
            KineticEndRel => add(
                format!("kinetic energy at the end, ours {ko1:e} J, YADE {ky1:e} J, relative"),
                Some((ko1 - ky1).abs() / ko1),
                tol,
            ),
            EnergyChange => {
                add(
                    "|KE_end / KE_0 - 1|, ours".into(),
                    Some((ko1 / ko0 - 1.0).abs()),
                    tol,
                );
                add(
                    "|KE_end / KE_0 - 1|, YADE".into(),
                    Some((ky1 / ky0 - 1.0).abs()),
                    tol,
                );
            }
            SidewaysSpeed | Spin => {
                for (who, r) in [("ours", ours), ("YADE", yade)] {
                    let v = free
                        .iter()
                        .map(|&i| {
                            let b = fin(r, i);
                            match check {
                                Spin => norm(b.angvel),
                                _ => norm([0.0, b.vel[1], b.vel[2]]),
                            }
                        })
                        .fold(0.0, f64::max);
                    add(format!("largest {check:?} at the end, {who}"), Some(v), tol);
                }
            }
            SupportRel => {
                for &i in free {
                    for (who, r) in [("ours", ours), ("YADE", yade)] {
                        let w = r.mass[i] * g;
                        add(
                            format!("|sum |F_n| at the end / weight of body {i} - 1|, {who}"),
                            Some((r.force_sum(last) / w - 1.0).abs()),
                            tol,
                        );
                    }
                }
            }
            Drift | DriftSpin => {
                for &i in free {
                    for (who, r) in [("ours", ours), ("YADE", yade)] {
                        let v = steps
                            .iter()
                            .map(|s| {
                                let b = r.bodies[s][i];
                                match check {
                                    Drift => b.pos[0].abs().max(b.pos[1].abs()),
                                    _ => norm(b.angvel),
                                }
                            })
                            .fold(0.0, f64::max);
                        add(
                            format!("largest {check:?} of body {i}, {who}"),
                            Some(v),
                            tol,
                        );
                    }
                }
            }
            CapSteps => {
                let (co, cy) = (cap_steps(ours), cap_steps(yade));
                add(
                    format!("contact steps at the Coulomb cap, ours {co}, YADE {cy}"),
                    Some((co - cy).abs()),
                    tol,
                );
            }
            PairFirsts => {
                let (fo, fy) = (pair_firsts(ours), pair_firsts(yade));
                let same = fo.keys().eq(fy.keys());
                add(
                    format!(
                        "pairs that touched, ours {}, YADE {} (same: {same}); largest shift of a first step",
                        fo.len(),
                        fy.len()
                    ),
                    same.then(|| {
                        fo.iter()
                            .map(|(p, &s)| s.abs_diff(fy[p]) as f64)
                            .fold(0.0, f64::max)
                    }),
                    tol,
                );
            }
            EarlyPosition(until) | EarlyAngularVelocity(until) => {
                let k = if matches!(check, EarlyPosition(_)) {
                    0
                } else {
                    2
                };
                let v = per_step
                    .range(..=until)
                    .map(|(_, d)| d[k])
                    .fold(0.0, f64::max);
                add(format!("{check:?}: largest difference"), Some(v), tol);
            }
            MeanHeight => add(
                "largest mean height difference (m)".into(),
                Some(stat_diff(0)),
                tol,
            ),
            KineticEnvelopeRel => add(
                format!("largest kinetic energy difference / our peak {ke_peak:e} J"),
                Some(stat_diff(1) / ke_peak),
                tol,
            ),
            ContactCount => add(
                "largest difference of the number of contacts".into(),
                Some(stat_diff(2)),
                tol,
            ),
            LoadRel => add(
                "largest difference of the load on the fixed bodies / weight".into(),
                Some(stat_diff(3)),
                tol,
            ),
            EnergyLostRel => {
                let (lo, ly) = (lost(ours), lost(yade));
                add(
                    format!("energy lost, ours {lo:e} J, YADE {ly:e} J, relative"),
                    Some((lo - ly).abs() / lo),
                    tol,
                );
            }
            RestDrift | RestDriftYadeAtLeast => {
                let r = if matches!(check, RestDrift) {
                    ours
                } else {
                    yade
                };
                add(
                    format!(
                        "{check:?}: largest displacement across gravity of a body at rest at step 0 (m)"
                    ),
                    Some(rest_drift(r)),
                    tol,
                );
            }
            RestShear | RestShearYadeAtLeast => {
                let r = if matches!(check, RestShear) {
                    ours
                } else {
                    yade
                };
                add(
                    format!(
                        "{check:?}: largest |F_s| / (tan(phi) |F_n|) on the contacts of a body at rest"
                    ),
                    Some(rest_shear(r)),
                    tol,
                );
            }
        }
    }
    (lines, failures)
}

fn compare(name: &str) {
    let checks = SCENES
        .iter()
        .find(|s| s.0 == name)
        .expect("a scene of SCENES")
        .1;
    let (doc, free, ours) = run_ours(name);
    let yade = run_yade(name, &free, doc_gravity(&doc));
    let (lines, failures) = evaluate(name, &doc, &free, &ours, &yade, checks);
    for l in &lines {
        eprintln!("{l}");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn head_on() {
    compare("head_on");
}

#[test]
fn head_on_unequal() {
    compare("head_on_unequal");
}

#[test]
fn drop() {
    compare("drop");
}

#[test]
fn drop_spin() {
    compare("drop_spin");
}

#[test]
fn oblique() {
    compare("oblique");
}

#[test]
fn slide() {
    compare("slide");
}

#[test]
fn slide_two() {
    compare("slide_two");
}

#[test]
fn box20_grain0() {
    compare("box20_grain0");
}

#[test]
fn box20_short() {
    compare("box20_short");
}

/// box20_short and box20_grain0 are box20 (scripts/scenes/derive_scene.py): the same parameters
/// and materials, all its bodies or its floor and first grain.
#[test]
fn derived_scenes_are_box20() {
    let load = |n: &str| -> Value {
        let p = root().join("scripts/scenes").join(format!("{n}.json"));
        serde_json::from_str(&read(&p, "scripts/scenes/derive_scene.py")).unwrap()
    };
    let src = load("box20");
    for (name, bodies) in [("box20_short", None), ("box20_grain0", Some([0usize, 5]))] {
        let d = load(name);
        for k in ["format", "dt", "gravity", "damping", "materials"] {
            assert_eq!(d[k], src[k], "{name}: {k}");
        }
        let want: Vec<Value> = match bodies {
            None => src["bodies"].as_array().unwrap().clone(),
            Some(ix) => ix.iter().map(|&i| src["bodies"][i].clone()).collect(),
        };
        assert_eq!(d["bodies"].as_array().unwrap(), &want, "{name}: bodies");
    }
}

/// The YADE index lists exactly the scenes checked here, in this order.
#[test]
fn every_yade_scene_is_checked() {
    let p = root().join("golden/yade/scenes/index.json");
    let index: Value = serde_json::from_str(&read(&p, "scripts/yade/run")).unwrap();
    let names: Vec<&str> = index["scenes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    let ours: Vec<&str> = SCENES.iter().map(|s| s.0).collect();
    assert_eq!(names, ours);
}
