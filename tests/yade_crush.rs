//! The simulated crushing test against YADE: one ballast grain compressed
//! between two steel plates until it breaks (`scripts/crushing/crush_vm.json`, YADE's von Mises
//! criterion), run by our engine here and by YADE 2023.02a's PolyhedraSplitter in
//! `golden/yade/crush/` (`scripts/yade/crush.py`, written and checked by `scripts/yade/run`).
//! Compared: the step of the breakage, the load on the driven plate before it, the pieces'
//! volumes. Frictionless, so that YADE's shared Law2 shear force (golden/yade/README.md) plays no
//! part; with friction (crush_vm_friction, docs only) the two engines break at different loads. Every tolerance is the measured difference (quoted) with a margin, and a reason;
//! docs/crushing/README.md discusses the differences.

mod common;

use common::{arr, golden, num, read_json};
use std::path::PathBuf;
use std::process::Command;

/// The driven plate's index in the scene.
const PLATE: usize = 1;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "polyoracle-yade-crush-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Rows of a CSV file with a header, as (header, rows of fields).
fn csv(p: &std::path::Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let mut lines = text.lines();
    let head = lines
        .next()
        .expect("a header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (head, rows)
}

fn col(head: &[String], name: &str) -> usize {
    head.iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn a_grain_crushed_between_plates_breaks_as_in_yade() {
    let scene = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scripts/crushing/crush_vm.json");
    let out = scratch("vm");
    let o = Command::new(env!("CARGO_BIN_EXE_polyoracle"))
        .args(["run", scene.to_str().unwrap(), "--quiet", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let yade = read_json(&golden("yade/crush/crush_vm.json"), "scripts/yade/run");
    let yb = arr(&yade["breakages"], "breakages");
    let (bh, brows) = csv(&out.join("breakages.csv"));
    assert!(!brows.is_empty(), "our grain never broke");
    assert!(!yb.is_empty(), "YADE's grain never broke");
    // The first breakage on the same check (measured: both at step 5200).
    let our_step: u64 = brows[0][col(&bh, "step")].parse().unwrap();
    let yade_step = num(&yb[0]["step"], "breakages[0].step") as u64;
    assert_eq!(
        our_step, yade_step,
        "first breakage: ours at step {our_step}, YADE's at {yade_step}"
    );

    // The pieces: four, with the same volumes up to YADE's gap (2e-8 m slabs, about 2e-6 of the
    // volume) and its f64 planes (measured: TOLERANCE_PIECES below).
    let mut ours: Vec<f64> = brows[0][col(&bh, "piece_volumes")]
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    ours.sort_by(f64::total_cmp);
    let mut theirs: Vec<f64> = arr(&yb[0]["pieces"], "pieces")
        .iter()
        .map(|v| num(v, "pieces"))
        .collect();
    theirs.sort_by(f64::total_cmp);
    assert_eq!(
        ours.len(),
        theirs.len(),
        "pieces: {ours:?} vs YADE's {theirs:?}"
    );
    let worst = ours
        .iter()
        .zip(&theirs)
        .map(|(a, b)| ((a - b) / a).abs())
        .fold(0.0, f64::max);
    eprintln!("pieces: ours {ours:?}, YADE's {theirs:?}: largest relative difference {worst:e}");
    assert!(
        worst <= TOLERANCE_PIECES,
        "piece volumes differ by {worst:e}"
    );

    // The load on the plate at every output step before the breakage, relative to the load at
    // the last one (measured: TOLERANCE_LOAD below).
    let (h, rows) = csv(&out.join("bodies.csv"));
    let ours: Vec<(u64, f64)> = rows
        .iter()
        .filter(|r| r[col(&h, "body")] == PLATE.to_string())
        .map(|r| {
            (
                r[col(&h, "step")].parse().unwrap(),
                r[col(&h, "fz")].parse().unwrap(),
            )
        })
        .collect();
    let (yh, yrows) = csv(&golden("yade/crush/crush_vm.csv"));
    let theirs: Vec<(u64, f64)> = yrows
        .iter()
        .map(|r| {
            (
                r[col(&yh, "step")].parse().unwrap(),
                r[col(&yh, "fz")].parse().unwrap(),
            )
        })
        .collect();
    let before: Vec<(f64, f64)> = ours
        .iter()
        .filter(|(s, _)| *s < our_step)
        .map(|(s, f)| {
            let y = theirs
                .iter()
                .find(|(t, _)| t == s)
                .unwrap_or_else(|| panic!("YADE has no row for step {s}"));
            (*f, y.1)
        })
        .collect();
    let peak = before.last().expect("rows before the breakage").0;
    let worst = before
        .iter()
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / peak;
    eprintln!(
        "load before the breakage: ours {peak} N at the last row; largest difference {worst:e} of it"
    );
    assert!(
        worst <= TOLERANCE_LOAD,
        "plate loads differ by {worst:e} of the peak"
    );
}

/// Measured 3.5e-4. Not rounding: the load is nearly uniaxial (sigma_III along the plates'
/// normal, sigma_I and sigma_II both near zero), so e_I, and with it both planes (e_I +- e_III),
/// turns with the small lateral stresses, where the two engines' contact points differ (YADE's
/// volumes and centroids are f64 constructions); YADE's 2e-8 m gaps take only ~2e-6. Margin x3.
const TOLERANCE_PIECES: f64 = 1e-3;
/// Measured 2.3e-5 of the last load before the breakage (27 kN), over 280 rows. Margin x4.
const TOLERANCE_LOAD: f64 = 1e-4;
