//! The stages' drivers: what changes with time before each step (gravity, the ballast's
//! friction, the plate's load), when a stage is over, and its `series.csv` rows; the
//! unbalanced-force ratio and the haversine load.

use super::super::config::SettleConfig;
use super::is_grain;
use super::{BALLAST, steps_for};
use crate::dem::body::Motion;
use crate::dem::scene::Scene;
use crate::dem::vec::{add, norm, scale};
use crate::exact::rational_to_f64;
use rug::{Float, Rational};

/// cos, correctly rounded (MPFR at 53 bits).
pub(super) fn cos_cr(x: f64) -> f64 {
    Float::with_val(53, x).cos().to_f64()
}

/// sin, correctly rounded (MPFR at 53 bits).
pub(super) fn sin_cr(x: f64) -> f64 {
    Float::with_val(53, x).sin().to_f64()
}

/// The plate's load at time t (module documentation), N, positive downwards.
pub fn load_at(t: f64, peak: f64, load_time: f64, unload_time: f64) -> f64 {
    use std::f64::consts::PI;
    if t <= load_time {
        peak * (1.0 - cos_cr(PI * t / load_time)) / 2.0
    } else if t <= load_time + unload_time {
        peak * (1.0 + cos_cr(PI * (t - load_time) / unload_time)) / 2.0
    } else {
        0.0
    }
}

/// The unbalanced-force ratio of the last step (YADE's `unbalancedForce`): the mean over free
/// bodies without blocked degrees of freedom of |contact force + external force + m g|, divided
/// by the mean over contacts of |contact force|; `None` without contacts.
pub fn unbalanced(scene: &Scene) -> Option<f64> {
    if scene.last_contacts.is_empty() {
        return None;
    }
    let g = scene.params.gravity;
    let (mut sum, mut n) = (0.0, 0u64);
    for (i, b) in scene.bodies.iter().enumerate() {
        if !is_grain(b) {
            continue;
        }
        let f = add(
            add(scene.last_forces[i], b.external_force),
            scale(b.mass, g),
        );
        sum += norm(f);
        n += 1;
    }
    let contact: f64 = scene
        .last_contacts
        .iter()
        .map(|c| norm(c.forces.force))
        .fold(0.0, |a, b| a + b);
    let mean_c = contact / scene.last_contacts.len() as f64;
    (n > 0 && mean_c > 0.0).then(|| (sum / n as f64) / mean_c)
}

/// What a stage driver does around each step.
pub(super) trait StageDriver {
    /// The phase at `step` (steps done), for progress and CSV rows.
    fn phase(&self, step: u64) -> String;
    /// Sets what changes with time before the step from `scene.step` to `scene.step + 1`.
    fn before(&self, scene: &mut Scene);
    /// After a step: is the stage over?
    fn done(&self, scene: &Scene) -> bool;
    /// At most this many steps.
    fn max_steps(&self) -> u64;
    /// A snapshot name at this step (after it), if any.
    fn snapshot(&self, _step: u64) -> Option<&'static str> {
        None
    }
    /// The CSV header (ends in a newline).
    fn head(&self) -> &'static str;
    /// The CSV row of the scene's state (ends in a newline).
    fn row(&self, scene: &Scene) -> String;
}

const PREP_HEAD: &str =
    "step,time,phase,kinetic,unbalanced,contacts,max_z,gravity_x,gravity_y,gravity_z\n";

fn prep_row(scene: &Scene, phase: &str) -> String {
    let max_z = scene
        .bodies
        .iter()
        .filter(|b| b.active && b.motion == Motion::Free)
        .map(|b| b.state.pos[2])
        .fold(f64::NEG_INFINITY, f64::max);
    let g = scene.params.gravity;
    format!(
        "{},{:e},{phase},{:e},{},{},{:e},{:e},{:e},{:e}\n",
        scene.step,
        scene.time,
        scene.kinetic_energy(),
        unbalanced(scene).map_or("".into(), |u| format!("{u:e}")),
        scene.last_contacts.len(),
        max_z,
        g[0],
        g[1],
        g[2]
    )
}

/// When a settling phase is over, in steps from its start: on an unbalanced-force ratio below
/// `threshold` after at least `min` steps, at the latest after `max`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Settling {
    pub(super) min: u64,
    pub(super) max: u64,
    pub(super) threshold: f64,
}

impl Settling {
    /// The settling of a phase's configuration in steps of `dt`.
    pub(super) fn of(c: &SettleConfig, dt: f64) -> Settling {
        Settling {
            min: steps_for(c.min_time, dt),
            max: steps_for(c.max_time, dt),
            threshold: c.unbalanced,
        }
    }

    /// Is the phase begun at step `from` over?
    fn over(&self, scene: &Scene, from: u64) -> bool {
        let s = scene.step;
        s >= from + self.max
            || (s >= from + self.min && unbalanced(scene).is_some_and(|u| u < self.threshold))
    }
}

pub(super) struct Fall {
    pub(super) gravity: f64,
    pub(super) friction: f64,
    pub(super) settling: Settling,
}

impl StageDriver for Fall {
    fn phase(&self, _: u64) -> String {
        "fall".into()
    }
    fn before(&self, scene: &mut Scene) {
        scene.params.gravity = [0.0, 0.0, -self.gravity];
        scene.materials[BALLAST].friction = self.friction;
    }
    fn done(&self, scene: &Scene) -> bool {
        self.settling.over(scene, 0)
    }
    fn max_steps(&self) -> u64 {
        self.settling.max
    }
    fn head(&self) -> &'static str {
        PREP_HEAD
    }
    fn row(&self, scene: &Scene) -> String {
        prep_row(scene, "fall")
    }
}

pub(super) struct Vibrate {
    pub(super) interval: u64,
    pub(super) intervals: u64,
    pub(super) acceleration: f64,
    pub(super) vertical: f64,
    pub(super) settle_gravity: f64,
    pub(super) settling: Settling,
}

impl Vibrate {
    /// The steps of the vibration, before the settling.
    pub(super) fn vibration_steps(&self) -> u64 {
        self.interval * self.intervals
    }
}

impl StageDriver for Vibrate {
    fn phase(&self, step: u64) -> String {
        let k = step / self.interval;
        if k < self.intervals {
            format!("vibration {}/{}", k + 1, self.intervals)
        } else {
            "settling".into()
        }
    }
    fn before(&self, scene: &mut Scene) {
        let k = scene.step / self.interval;
        scene.params.gravity = if k < self.intervals {
            let (x, y) = [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)][(k % 4) as usize];
            [x * self.acceleration, y * self.acceleration, -self.vertical]
        } else {
            [0.0, 0.0, -self.settle_gravity]
        };
    }
    fn done(&self, scene: &Scene) -> bool {
        self.settling.over(scene, self.vibration_steps())
    }
    fn max_steps(&self) -> u64 {
        self.vibration_steps() + self.settling.max
    }
    fn head(&self) -> &'static str {
        PREP_HEAD
    }
    fn row(&self, scene: &Scene) -> String {
        let phase = self.phase(scene.step.saturating_sub(1));
        prep_row(scene, &phase)
    }
}

/// Columns of a load stage's `series.csv` (YADE's runs of the same stage write the same ones,
/// without `floor_fz` and `staves_fz`).
pub const LOAD_HEAD: &str = "step,time,applied_force,plate_z,displacement,plate_fz,floor_fz,bodies,volume,breakages,removed_volume,staves_fz\n";

/// The columns of a load stage begun by a version before `staves_fz`: such a stage continues in
/// its own columns, so that a long run resumes across versions.
pub(super) const LOAD_HEAD_WITHOUT_STAVES: &str = "step,time,applied_force,plate_z,displacement,plate_fz,floor_fz,bodies,volume,breakages,removed_volume\n";

pub(super) struct Load {
    pub(super) plate: usize,
    pub(super) floor: usize,
    /// The staves, whose total contact force is a column, unless the stage's series was begun
    /// without it (`None`).
    pub(super) staves: Option<Vec<usize>>,
    pub(super) plate_z0: f64,
    pub(super) volume0: Rational,
    pub(super) peak: f64,
    pub(super) load_time: f64,
    pub(super) unload_time: f64,
    pub(super) steps: u64,
    pub(super) peak_step: u64,
    pub(super) dt: f64,
}

impl Load {
    pub(super) fn force(&self, step: u64) -> f64 {
        load_at(
            step as f64 * self.dt,
            self.peak,
            self.load_time,
            self.unload_time,
        )
    }
}

/// The exact total volume of the active crushable bodies.
pub(super) fn crushable_volume(scene: &Scene) -> Rational {
    let mut v = Rational::new();
    for b in scene
        .bodies
        .iter()
        .filter(|b| b.active && scene.materials[b.material].crushable)
    {
        v += &b.volume;
    }
    v
}

impl StageDriver for Load {
    fn phase(&self, step: u64) -> String {
        if step < self.peak_step {
            "loading".into()
        } else {
            "unloading".into()
        }
    }
    fn before(&self, scene: &mut Scene) {
        let f = self.force(scene.step);
        scene.bodies[self.plate].external_force = [0.0, 0.0, -f];
    }
    fn done(&self, scene: &Scene) -> bool {
        scene.step >= self.steps
    }
    fn max_steps(&self) -> u64 {
        self.steps
    }
    fn snapshot(&self, step: u64) -> Option<&'static str> {
        if step == self.peak_step {
            Some("peak")
        } else if step == self.steps {
            Some("end")
        } else {
            None
        }
    }
    fn head(&self) -> &'static str {
        if self.staves.is_some() {
            LOAD_HEAD
        } else {
            LOAD_HEAD_WITHOUT_STAVES
        }
    }
    fn row(&self, scene: &Scene) -> String {
        let z = scene.bodies[self.plate].state.pos[2];
        let v = crushable_volume(scene);
        let removed = Rational::from(&self.volume0 - &v);
        let bodies = scene
            .bodies
            .iter()
            .filter(|b| b.active && scene.materials[b.material].crushable)
            .count();
        let staves = self.staves.as_ref().map_or(String::new(), |s| {
            let f: f64 = s.iter().map(|&i| scene.last_forces[i][2]).sum();
            format!(",{f:e}")
        });
        format!(
            "{},{:e},{:e},{:e},{:e},{:e},{:e},{},{:e},{},{:e}{}\n",
            scene.step,
            scene.time,
            self.force(scene.step),
            z,
            self.plate_z0 - z,
            scene.last_forces[self.plate][2],
            scene.last_forces[self.floor][2],
            bodies,
            rational_to_f64(&v),
            scene.breakages.len(),
            rational_to_f64(&removed),
            staves
        )
    }
}
