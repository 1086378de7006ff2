//! Running a scene (`polyoracle run`): a stage of the one step loop ([`super::stage`]) whose
//! driver changes nothing, with its tables, checkpoints and resumption.
//!
//! Output directory (formats in golden/README.md, "Scenes"):
//! - `series.csv`: one row per output step: step, time, kinetic energy, gravity potential, the
//!   accumulated works (contacts, gravity, external, damping), friction dissipation, the energy
//!   balance (kinetic - works, constant up to the rotation scheme and rounding), number of
//!   contacts, largest intersection volume, sum of normal forces;
//! - `bodies.csv`: per output step and body: position, velocity, angular velocity, quaternion,
//!   total contact force (for fixed and prescribed bodies the reaction: the load on a plate);
//! - `contacts.csv`: per output step and contact: pair, V_I, contact point, normal, F_n, F_s;
//! - `breakages.csv`: every breakage (crushing): step, parent body, new bodies, sigma_e, f_t,
//!   the parent's volume and the new bodies' volumes (space-separated; correctly rounded from
//!   the exact volumes), removed volume and mass;
//! - `crushing.csv` (scenes with crushing): one row per crushing check: the bodies checked,
//!   undecided and split, and the body closest to its strength (the largest sigma_e / f_t) with
//!   its sigma_e and f_t;
//! - `vtk/NAME_STEP.vtk`: legacy VTK PolyData of every body's exact world shape rounded to f64
//!   (one polygon per face; cell data: body id, velocity, grain stress tensor);
//! - `vtk/NAME_STEP.vtu` and `vtk/NAME_STEP_contacts.vtu`: the same state as VTK XML, one
//!   polyhedron per body with its arrays, and the contact network ([`super::vtk`]);
//!   `snapshots.pvd` and `contacts.pvd` list them with their times for ParaView;
//! - `checkpoint.json` (every `checkpoint_every` steps and at the end) and `final.json` (the
//!   final checkpoint), written atomically. `--resume` continues from `checkpoint.json`: the CSV
//!   rows after its step are dropped and the run goes on; the result is bit-identical to an
//!   uninterrupted run (tested);
//! - `filter_counts.json`: how the certified lazy contact ([`crate::geometry::lazy`]) resolved
//!   the pairs of the steps this process ran: proved separated by the hint, proved empty,
//!   certified overlaps per precision level, and pairs left to the exact path (health counters:
//!   they change with the filters, never the other outputs);
//! - `ledger.json` (with every checkpoint and at the end, [`super::stage::Ledger`]): the wall
//!   time and the same counters of every step up to the checkpoint's, summed over the processes
//!   that ran them (a resumed run's ledger counts the whole run).

use super::file::{SceneFile, restore_checkpoint};
use super::scene::{Scene, StepError};
use super::stage::{Driver, Stage};
use crate::error::InputError;
use crate::fs::write_atomically;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Why a run stopped.
#[derive(Debug)]
pub enum RunError {
    /// Bad input: the output directory holds a run already, or the checkpoint to resume from is
    /// not JSON.
    Input(String),
    /// The checkpoint to resume from is refused: the file and why (the
    /// [`source`](std::error::Error::source)).
    Checkpoint(PathBuf, InputError),
    /// A step failed: the run's label (`scene NAME`, `stage fall`) and why (the source). After a
    /// non-finite state ([`StepError::NonFinite`]) the last checkpoint is the last good state.
    Step(String, StepError),
    /// Writing failed.
    Io(PathBuf, std::io::Error),
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Input(m) => f.write_str(m),
            RunError::Checkpoint(p, e) => write!(f, "{}: {e}", p.display()),
            RunError::Step(label, e) => write!(f, "{label}: {e}"),
            RunError::Io(p, e) => write!(f, "{}: {e}", p.display()),
        }
    }
}

impl std::error::Error for RunError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            RunError::Input(_) => None,
            RunError::Checkpoint(_, e) => Some(e),
            RunError::Step(_, e) => Some(e),
            RunError::Io(_, e) => Some(e),
        }
    }
}

const SERIES_HEAD: &str = "step,time,kinetic,gravity_potential,contact_work,gravity_work,external_work,damping_work,friction_work,balance,contacts,max_volume,sum_normal_force,bodies,breakages,removed_mass,removed_kinetic\n";
const BODIES_HEAD: &str = "step,time,body,x,y,z,vx,vy,vz,wx,wy,wz,qw,qx,qy,qz,fx,fy,fz\n";
const CONTACTS_HEAD: &str = "step,time,a,b,volume,px,py,pz,nx,ny,nz,f_n,fsx,fsy,fsz\n";

fn series_row(scene: &Scene) -> String {
    let e = &scene.energy;
    let ke = scene.kinetic_energy();
    let balance =
        ke + e.removed_kinetic - e.contact_work - e.gravity_work - e.external_work - e.damping_work;
    let maxv = scene
        .last_contacts
        .iter()
        .map(|c| c.forces.volume)
        .fold(0.0, f64::max);
    let fsum = scene
        .last_contacts
        .iter()
        .map(|c| c.forces.f_n)
        .fold(0.0, |a, b| a + b);
    format!(
        "{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{},{:e},{:e},{},{},{:e},{:e}\n",
        scene.step,
        scene.time,
        ke,
        scene.gravity_potential(),
        e.contact_work,
        e.gravity_work,
        e.external_work,
        e.damping_work,
        e.friction,
        balance,
        scene.last_contacts.len(),
        maxv,
        fsum,
        scene.bodies.iter().filter(|b| b.active).count(),
        scene.breakages.len(),
        scene.removed_mass,
        e.removed_kinetic
    )
}

fn bodies_rows(scene: &Scene) -> String {
    let mut s = String::new();
    for (i, b) in scene.bodies.iter().enumerate().filter(|(_, b)| b.active) {
        let st = &b.state;
        let _ = writeln!(
            s,
            "{},{:e},{i},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            scene.step,
            scene.time,
            st.pos[0],
            st.pos[1],
            st.pos[2],
            st.vel[0],
            st.vel[1],
            st.vel[2],
            st.angvel[0],
            st.angvel[1],
            st.angvel[2],
            st.ori[0],
            st.ori[1],
            st.ori[2],
            st.ori[3],
            scene.last_forces[i][0],
            scene.last_forces[i][1],
            scene.last_forces[i][2]
        );
    }
    s
}

fn contacts_rows(scene: &Scene) -> String {
    let mut s = String::new();
    for c in &scene.last_contacts {
        let f = &c.forces;
        let _ = writeln!(
            s,
            "{},{:e},{},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            scene.step,
            scene.time,
            c.pair.0,
            c.pair.1,
            f.volume,
            f.point[0],
            f.point[1],
            f.point[2],
            f.normal[0],
            f.normal[1],
            f.normal[2],
            f.f_n,
            f.shear[0],
            f.shear[1],
            f.shear[2]
        );
    }
    s
}

/// How a run treats its output directory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    /// A new run: the directory must not hold a run (its outputs are never mixed with another's).
    New,
    /// Continue the run in the directory from its `checkpoint.json`.
    Resume,
    /// A new run that first removes the outputs of the run the directory holds (only the files
    /// a run writes: the CSV files, checkpoints, `filter_counts.json`, `ledger.json` and
    /// `vtk/*.vtk`).
    Overwrite,
}

/// The files a run writes directly in its output directory.
const RUN_FILES: [&str; 9] = [
    "series.csv",
    "bodies.csv",
    "contacts.csv",
    "breakages.csv",
    "crushing.csv",
    "checkpoint.json",
    "final.json",
    "filter_counts.json",
    "ledger.json",
];

/// Removes a previous run's outputs from `out` (the files of [`RUN_FILES`], the collections and
/// `vtk/*.vtk`, `vtk/*.vtu`).
fn remove_run_outputs(out: &Path) -> std::io::Result<()> {
    for f in RUN_FILES.iter().chain(&["snapshots.pvd", "contacts.pvd"]) {
        match std::fs::remove_file(out.join(f)) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(e),
            _ => {}
        }
    }
    if let Ok(entries) = std::fs::read_dir(out.join("vtk")) {
        for e in entries {
            let p = e?.path();
            if p.extension().is_some_and(|x| x == "vtk" || x == "vtu") && p.is_file() {
                std::fs::remove_file(&p)?;
            }
        }
    }
    Ok(())
}

/// The driver of a plain run: nothing changes with time; the series, bodies and contacts rows
/// (and a snapshot) every `output_every` steps and at the end.
struct Plain {
    steps: u64,
}

impl Driver for Plain {
    fn done(&self, scene: &Scene) -> bool {
        scene.step >= self.steps
    }
    fn tables(&self) -> Vec<(&'static str, &'static str)> {
        vec![
            ("series.csv", SERIES_HEAD),
            ("bodies.csv", BODIES_HEAD),
            ("contacts.csv", CONTACTS_HEAD),
        ]
    }
    fn rows(&self, scene: &Scene) -> Vec<String> {
        vec![series_row(scene), bodies_rows(scene), contacts_rows(scene)]
    }
}

/// Runs `file` into `out` (or resumes from `out/checkpoint.json`, [`Start`]), calling
/// `progress(step, steps, time)` after every step. `stop_after`: stop at that step as if
/// interrupted (after writing a checkpoint there; no `final.json`), for testing resumption; at
/// or after the last step the run ends as usual.
pub fn run(
    file: SceneFile,
    out: &Path,
    start: Start,
    stop_after: Option<u64>,
    mut progress: impl FnMut(u64, u64, f64),
) -> Result<Scene, RunError> {
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |e| RunError::Io(p.clone(), e)
    };
    let resume = start == Start::Resume;
    if !resume {
        let held = ["series.csv", "checkpoint.json", "final.json"]
            .into_iter()
            .find(|f| out.join(f).exists());
        match (held, start) {
            (Some(f), Start::New) => {
                return Err(RunError::Input(format!(
                    "{}: holds a run already ({f}): continue it with --resume, start over with --overwrite, or use another directory",
                    out.display()
                )));
            }
            (Some(_), _) => remove_run_outputs(out).map_err(io(out))?,
            (None, _) => {}
        }
    }
    let mut file = file;
    if resume {
        let ckpt = out.join("checkpoint.json");
        let text = std::fs::read_to_string(&ckpt).map_err(io(&ckpt))?;
        let doc: serde_json::Value = crate::fs::parse_json(&text)
            .map_err(|e| RunError::Input(format!("{}: {e}", ckpt.display())))?;
        file = restore_checkpoint(&doc).map_err(|e| RunError::Checkpoint(ckpt.clone(), e))?;
    }
    let driver = Plain { steps: file.steps };
    let stage = Stage {
        label: format!("scene {}", file.name),
        title: &file.name,
        dir: out,
        file: &file,
        driver: &driver,
        breakages: true,
        output_snapshots: true,
        snapshot_checkpoints: false,
        keep_checkpoint: true,
        stop_at: stop_after,
    };
    let mut scene = file.scene.clone();
    let opened = stage.open(&scene, resume)?;
    stage.run(&mut scene, &opened, &mut |s: &Scene| {
        progress(s.step, file.steps, s.time)
    })?;
    write_filter_counts(&scene, out)?;
    Ok(scene)
}

/// Writes `filter_counts.json`: how the certified path resolved the pairs of the steps this
/// process ran (format `polyoracle-filter-counts/1`, golden/README.md).
pub fn write_filter_counts(scene: &Scene, out: &Path) -> Result<(), RunError> {
    let path = out.join("filter_counts.json");
    let doc = serde_json::json!({
        "format": "polyoracle-filter-counts/1",
        "certified": scene.certified,
        "step": scene.step,
        "counts": scene.filter_counts.to_json(),
    });
    let text = serde_json::to_string_pretty(&doc).expect("JSON") + "\n";
    write_atomically(&path, &text).map_err(|e| RunError::Io(path.clone(), e))
}
