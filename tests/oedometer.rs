//! `polyoracle oedometer` (src/scenario/oedometer.rs).
//!
//! The smoke preset, the README's main job, is run once: its summary is the reviewed one
//! (golden/oedometer/smoke/summary.json; after a deliberate change, regenerate it with
//! `POLYORACLE_UPDATE_GOLDEN=1 cargo test --release --test oedometer` and review the diff), and
//! it shows the physics it is meant to show, recomputed here from its files, not read from its
//! summary: at least 30 grains; the fall and the settling end on the unbalanced-force threshold;
//! at every step outside 5 ms after a breakage the plate's out-of-balance force stays below 2 %
//! of the peak load (the loading is quasi-static; a breakage is a dynamic event: its pieces
//! spring apart and the plate briefly loses support); at the quasi-static moments (the plate
//! within 0.5 % of balance, at least half the peak load, 10 ms after a breakage) the plate's load
//! is carried by the floor, the staves and the grains' weight: the grains' own out-of-balance
//! force is below the settling's threshold ratio (0.05) of it; grains break during loading; the
//! weaker the grains, the further the plate goes down; the summary's largest plate imbalance
//! (breakages included) is the one recomputed here.
//!
//! Its outputs are checked independently where they can be:
//! - the applied load of every row is the haversine of the configuration (recomputed here with
//!   MPFR's correctly rounded cos),
//! - no grain of the vibration stage has a vertex above the removal height (exact rationals read
//!   from its scene file),
//! - per variant, the logged removed volume is the exact difference of the crushable volumes
//!   of the start and final states (recomputed from the files through the library), and in one
//!   variant it is not 0,
//! - the plots and pictures exist (PNG signature, SVG root element).
//!
//! A smaller configuration (scripts/oedometer/quick.json, the pipeline in seconds) checks that a run interrupted
//! twice and restarted gives the same bytes as an uninterrupted one run with two jobs, and that a
//! load stage begun without the `staves_fz` column continues in its own columns. Bad
//! configurations exit 2 with the field named. A load stage file run alone (`--stage`) gives the
//! pipeline's bytes, runs an edited file as edited, and refuses bad stage files naming the field.

mod common;
use common::scratch;

use polyoracle::dem::Scene;
use polyoracle::dem::{parse_scene, restore_checkpoint};
use polyoracle::exact::parse_rational_string;
use rug::{Float, Rational};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Child, Command};

fn start(dir: &Path, extra: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_polyoracle"))
        .args(["oedometer", "--preset", "smoke", "--quiet", "-o"])
        .arg(dir)
        .args(extra)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

fn finish(c: Child) -> (i32, String) {
    let o = c.wait_with_output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn json(p: &Path) -> Value {
    serde_json::from_str(&read(p)).unwrap()
}

/// Every file under `dir` except the wall times, as (relative path, bytes): `timing.json` left
/// out, a stage's `ledger.json` as its step and counts (the same for any number of processes).
fn tree(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut files = common::files_under(dir, &["timing.json"]);
    for (p, bytes) in &mut files {
        if p.file_name().is_some_and(|n| n == "ledger.json") {
            let l: Value = serde_json::from_slice(bytes).unwrap();
            assert_eq!(l["from_step"], 0, "{}: {l}", p.display());
            *bytes = serde_json::json!([l["step"], l["counts"]])
                .to_string()
                .into_bytes();
        }
    }
    files
}

fn crushable_volume(s: &Scene) -> Rational {
    let mut v = Rational::new();
    for b in s
        .bodies
        .iter()
        .filter(|b| b.active && s.materials[b.material].crushable)
    {
        v += &b.volume;
    }
    v
}

fn independent_checks(dir: &Path) {
    let cfg = json(&dir.join("config.json"));
    let summary = json(&dir.join("summary.json"));
    let dt = summary["dt"].as_f64().unwrap();
    // The removal: no free body of the vibration stage has a vertex above the height, exactly.
    let limit = Rational::from_f64(cfg["removal"]["height"].as_f64().unwrap()).unwrap();
    let vib = json(&dir.join("prep/vibrate/stage.json"));
    let mut grains = 0;
    for b in vib["bodies"].as_array().unwrap() {
        if b.get("motion").and_then(Value::as_str).unwrap_or("free") != "free" {
            continue;
        }
        grains += 1;
        for v in b["shape"]["vertices"].as_array().unwrap() {
            let z = parse_rational_string(v[2].as_str().unwrap()).unwrap();
            assert!(
                z <= limit,
                "{}: a vertex at z = {z} above the removal height",
                b["name"]
            );
        }
    }
    assert_eq!(grains, summary["removal"]["kept"].as_u64().unwrap());
    let applied = haversine(&cfg, dt);
    for v in summary["variants"].as_array().unwrap() {
        let name = format!("f0-{}", v["f0"].as_f64().unwrap() / 1e6);
        let vd = dir.join(&name);
        let text = read(&vd.join("series.csv"));
        let mut lines = text.lines();
        let head: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |k: &str| head.iter().position(|h| *h == k).unwrap();
        let (cs, cf, cr) = (col("step"), col("applied_force"), col("removed_volume"));
        let cz = col("plate_z");
        let mut last_removed = f64::NAN;
        let mut rows = 0;
        // (step, applied load of the step after it, plate z after it)
        let mut path: Vec<(u64, f64, f64)> = Vec::new();
        for l in lines {
            let c: Vec<&str> = l.split(',').collect();
            let step = c[cs].parse::<u64>().unwrap();
            let f = applied(step);
            assert_eq!(c[cf].parse::<f64>().unwrap(), f, "{name}: row {l}");
            last_removed = c[cr].parse().unwrap();
            rows += 1;
            path.push((step, f, c[cz].parse().unwrap()));
        }
        assert!(rows > 10, "{name}: {rows} rows");
        energy_checks(&name, v, &path);
        // One line of breakages.csv per breakage, at the steps where the series counts them.
        let breakages = read(&vd.join("breakages.csv"));
        let lines: Vec<&str> = breakages.lines().collect();
        assert!(
            lines[0].starts_with("step,time,body,pieces"),
            "{name}: {}",
            lines[0]
        );
        assert_eq!(
            lines.len() as u64 - 1,
            v["breakages"].as_u64().unwrap(),
            "{name}: breakages.csv"
        );
        let start = parse_scene(&json(&vd.join("stage.json"))).unwrap().scene;
        let end = restore_checkpoint(&json(&vd.join("final.json")))
            .unwrap()
            .scene;
        crushing_checks(
            &name,
            &vd,
            &start,
            &lines[1..],
            v["steps"].as_u64().unwrap(),
        );
        let removed = crushable_volume(&start) - crushable_volume(&end);
        assert!(removed >= 0);
        assert_eq!(
            Float::with_val(53, &removed).to_f64(),
            last_removed,
            "{name}: removed volume"
        );
        for f in ["section.png", "view.png"] {
            assert!(
                read_bytes(&vd.join(f)).starts_with(b"\x89PNG"),
                "{name}/{f}"
            );
        }
        // The snapshots for ParaView: the three of a load stage, in time order.
        let pvd = read(&vd.join("snapshots.pvd"));
        let files: Vec<&str> = pvd
            .lines()
            .filter_map(|l| l.split("file=\"").nth(1)?.split('"').next())
            .collect();
        assert_eq!(
            files,
            ["vtk/start.vtu", "vtk/peak.vtu", "vtk/end.vtu"],
            "{name}: {pvd}"
        );
        for f in ["start", "peak", "end"] {
            let vtu = read(&vd.join(format!("vtk/{f}.vtu")));
            assert!(vtu.contains("Name=\"parent_id\""), "{name}/{f}.vtu");
            assert!(
                vd.join(format!("vtk/{f}_contacts.vtu")).exists(),
                "{name}/{f}"
            );
        }
        assert!(read(&vd.join("contacts.pvd")).contains("vtk/peak_contacts.vtu"));
    }
    for f in ["load_displacement.png", "breakages.png", "removed_mass.png"] {
        assert!(read_bytes(&dir.join(f)).starts_with(b"\x89PNG"), "{f}");
    }
    assert!(read(&dir.join("load_displacement.svg")).contains("<svg"));
}

/// `crushing.csv` against the stage: a row per crushing check (every `every` steps of the
/// scene's crushing), whose `splits` are the breakages of `breakages.csv` at its step; its
/// closest body has sigma_e <= f_t where nothing split, and at least the sigma_e / f_t of every
/// breakage at its step (compared exactly on the f64s).
fn crushing_checks(name: &str, dir: &Path, start: &Scene, breakages: &[&str], steps: u64) {
    let every = start.crushing.as_ref().unwrap().every;
    let text = read(&dir.join("crushing.csv"));
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("step,time,checked,undecided,splits,body,sigma_e,f_t"),
        "{name}"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(
        rows.len() as u64,
        steps / every,
        "{name}: crushing.csv rows"
    );
    let q = |x: &str| Rational::from_f64(x.parse::<f64>().unwrap()).unwrap();
    let mut split_rows = 0;
    for (k, r) in rows.iter().enumerate() {
        let step = (k as u64 + 1) * every;
        assert_eq!(r[0].parse::<u64>().unwrap(), step, "{name}: {r:?}");
        assert_eq!(
            r[1].parse::<f64>().unwrap(),
            step as f64 * start.params.dt,
            "{name}: {r:?}"
        );
        let here: Vec<Vec<&str>> = breakages
            .iter()
            .map(|l| l.split(',').collect::<Vec<_>>())
            .filter(|b| b[0].parse::<u64>().unwrap() == step)
            .collect();
        assert_eq!(r[4].parse::<usize>().unwrap(), here.len(), "{name}: {r:?}");
        if r[5].is_empty() {
            assert_eq!(r[2], "0", "{name}: {r:?}");
            continue;
        }
        let (se, ft) = (q(r[6]), q(r[7]));
        if here.is_empty() {
            assert!(se <= ft, "{name}: nothing split, yet {r:?}");
        }
        for b in &here {
            split_rows += 1;
            assert!(
                q(b[4]) * &ft <= se.clone() * q(b[5]),
                "{name}: breakage {b:?} closer than {r:?}"
            );
        }
    }
    assert_eq!(
        split_rows,
        breakages.len(),
        "{name}: breakages off the checks"
    );
}

/// The summary's energy balance against the plate's path: with a row at every step, the plate's
/// work recomputed from the positions and the recomputed load, sum over steps n -> n + 1 of
/// F(n dt) (z_(n-1) - z_(n+1)) / 2 (the leapfrog's mean velocity of the step times dt; the plate
/// starts at rest, z_(-1) = z_0), agrees with `plate_work` to rounding (measured 2.3e-14 relative
/// at most); the dissipated energies are not negative; the residual of the balance is below
/// 1e-4 of the plate's work (measured 8.3e-6 on the smoke preset, 7e-8 on the paper preset).
fn energy_checks(name: &str, v: &Value, path: &[(u64, f64, f64)]) {
    let every_step = path.windows(2).all(|w| w[1].0 == w[0].0 + 1);
    let mut work = 0.0;
    let mut at = std::collections::BTreeMap::new();
    for n in 0..path.len().saturating_sub(1) {
        let before = if n > 0 { path[n - 1].2 } else { path[0].2 };
        work += path[n].1 * (before - path[n + 1].2) / 2.0;
        at.insert(path[n + 1].0, work);
    }
    for key in ["at_peak", "at_end"] {
        let e = &v["energy"][key];
        let num = |k: &str| {
            e[k].as_f64()
                .unwrap_or_else(|| panic!("{name}: energy.{key}.{k}"))
        };
        let plate = num("plate_work");
        assert!(plate > 0.0, "{name}: energy.{key}.plate_work {plate}");
        for k in ["friction", "damping", "removed_kinetic"] {
            assert!(num(k) >= 0.0, "{name}: energy.{key}.{k} {}", num(k));
        }
        let residual = num("residual");
        assert!(
            residual.abs() < 1e-4 * plate,
            "{name}: energy.{key}: residual {residual} of {plate} J"
        );
        if every_step {
            let step = e["step"].as_u64().unwrap();
            let w = at[&step];
            assert!(
                (w - plate).abs() <= 1e-9 * plate,
                "{name}: energy.{key}: the plate's work from its path is {w} J, the summary says {plate} J"
            );
        }
    }
}

/// The applied load of step n from the configuration, recomputed: the haversine to the peak and
/// back (MPFR's correctly rounded cos).
fn haversine(cfg: &Value, dt: f64) -> impl Fn(u64) -> f64 {
    let load = &cfg["loading"];
    let (peak, tl, tu) = (
        load["peak_force"].as_f64().unwrap(),
        load["load_time"].as_f64().unwrap(),
        load["unload_time"].as_f64().unwrap(),
    );
    let pi = std::f64::consts::PI;
    let cos = |x: f64| Float::with_val(53, x).cos().to_f64();
    move |n| {
        let t = n as f64 * dt;
        if t <= tl {
            peak * (1.0 - cos(pi * t / tl)) / 2.0
        } else if t <= tl + tu {
            peak * (1.0 + cos(pi * (t - tl) / tu)) / 2.0
        } else {
            0.0
        }
    }
}

/// The element of a JSON array whose "name" is `name`.
fn named<'a>(list: &'a Value, name: &str) -> &'a Value {
    list.as_array()
        .unwrap()
        .iter()
        .find(|b| b["name"] == name)
        .unwrap_or_else(|| panic!("no {name:?}"))
}

fn read_bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// scripts/oedometer/quick.json: the smoke preset of an earlier version, the pipeline in
/// seconds (11 grains, loaded in 10 ms: plumbing, not physics), as changes to today's smoke
/// preset.
fn quick_config() -> String {
    read(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/oedometer/quick.json"))
}

fn quick(dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let p = dir.join("quick.json");
    std::fs::write(&p, quick_config()).unwrap();
    p
}

/// A load stage's rows, as (column name -> value) maps.
fn rows(p: &Path) -> Vec<std::collections::BTreeMap<String, f64>> {
    let text = read(p);
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            head.iter()
                .cloned()
                .zip(l.split(',').map(|x| x.parse::<f64>().unwrap()))
                .collect()
        })
        .collect()
}

/// The plate's mass from its vertices in the stage file: a prism over a polygon (shoelace area
/// times thickness, in f64) times the steel's density.
fn plate_mass(stage: &Value) -> f64 {
    let plate = named(&stage["bodies"], "plate");
    let q = |v: &Value| {
        Float::with_val(53, &parse_rational_string(v.as_str().unwrap()).unwrap()).to_f64()
    };
    let v: Vec<[f64; 3]> = plate["shape"]["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| [q(&p[0]), q(&p[1]), q(&p[2])])
        .collect();
    let z0 = v.iter().map(|p| p[2]).fold(f64::INFINITY, f64::min);
    let z1 = v.iter().map(|p| p[2]).fold(f64::NEG_INFINITY, f64::max);
    let low: Vec<&[f64; 3]> = v.iter().filter(|p| p[2] == z0).collect();
    let area: f64 = (0..low.len())
        .map(|i| {
            let (a, b) = (low[i], low[(i + 1) % low.len()]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        .abs()
        / 2.0;
    let steel = named(&stage["materials"], "steel");
    area * (z1 - z0) * steel["density"].as_f64().unwrap()
}

/// The physics the smoke preset must show (this file's documentation), from its files.
fn shows_the_physics(dir: &Path) {
    let cfg = json(&dir.join("config.json"));
    let summary = json(&dir.join("summary.json"));
    let grains = summary["sample"]["grains"].as_u64().unwrap();
    assert!(grains >= 30, "{grains} grains");
    for stage in ["fall", "vibrate"] {
        let r: Vec<_> = rows_of_prep(&dir.join("prep").join(stage).join("series.csv"));
        let last = r.last().unwrap();
        let threshold = if stage == "fall" {
            &cfg["fall"]
        } else {
            &cfg["settle"]
        };
        let t = threshold["unbalanced"].as_f64().unwrap();
        assert!(
            last.1 < t,
            "{stage}: ended at unbalanced ratio {} (threshold {t})",
            last.1
        );
        let max_time = threshold["max_time"].as_f64().unwrap();
        assert!(last.0 < max_time, "{stage}: ended at its time limit");
    }
    let peak = cfg["loading"]["peak_force"].as_f64().unwrap();
    let tl = cfg["loading"]["load_time"].as_f64().unwrap();
    let dt = summary["dt"].as_f64().unwrap();
    let applied = haversine(&cfg, dt);
    let g = 9.81 * cfg["settle"]["gravity_factor"].as_f64().unwrap();
    let density = cfg["materials"]["ballast"]["density"].as_f64().unwrap();
    let unbalanced = cfg["settle"]["unbalanced"].as_f64().unwrap();
    let mut peak_displacements = Vec::new();
    let mut broke_while_loading = false;
    for v in summary["variants"].as_array().unwrap() {
        let name = format!("f0-{}", v["f0"].as_f64().unwrap() / 1e6);
        let vd = dir.join(&name);
        let stage = json(&vd.join("stage.json"));
        let plate_weight = plate_mass(&stage) * g;
        let r = rows(&vd.join("series.csv"));
        assert_eq!(
            r.len() as u64,
            v["steps"].as_u64().unwrap() + 1,
            "{name}: a row at every step"
        );
        let peak_step = (tl / dt).round() as u64;
        // A breakage's transient: 5 ms (the summary's definition).
        let after = (0.005 / dt).round() as u64;
        let (mut quasi_static, mut last_breakage, mut worst) = (0, None, 0.0_f64);
        let mut missed_without_staves = 0;
        for (prev, row) in r.iter().zip(&r[1..]) {
            let n = row["step"] as u64;
            if row["breakages"] != prev["breakages"] {
                last_breakage = Some(n);
            }
            let calm = last_breakage.is_none_or(|b| n >= b + after);
            // The grains' assembly takes longer to come back to rest: 10 ms.
            let settled = last_breakage.is_none_or(|b| n >= b + 2 * after);
            // The plate during the step that ended at row n: contact force, load F((n-1) dt)
            // downwards, weight.
            let plate = row["plate_fz"] - applied(n - 1) - plate_weight;
            worst = worst.max(plate.abs() / peak);
            assert!(
                !calm || plate.abs() < 0.02 * peak,
                "{name}: step {n}: the plate's out-of-balance force {plate} N is not below 2 % of the peak load"
            );
            // The grains: weight minus what they push on the plate, the floor and the staves,
            // at the quasi-static moments, against the settling's unbalanced-force threshold.
            let grains = -density * row["volume"] * g
                - (row["plate_fz"] + row["floor_fz"] + row["staves_fz"]);
            if settled && applied(n - 1) >= 0.5 * peak && plate.abs() < 0.005 * peak {
                quasi_static += 1;
                // Without the staves' friction the balance would miss (the check sees it).
                if (grains + row["staves_fz"]).abs() >= unbalanced * row["plate_fz"] {
                    missed_without_staves += 1;
                }
                assert!(
                    grains.abs() < unbalanced * row["plate_fz"],
                    "{name}: step {n}: the grains' out-of-balance force {grains} N against a plate load of {} N",
                    row["plate_fz"]
                );
            }
            if n <= peak_step && row["breakages"] > 0.0 {
                broke_while_loading = true;
            }
        }
        assert!(
            quasi_static > r.len() / 4,
            "{name}: {quasi_static} quasi-static rows of {}",
            r.len()
        );
        assert!(
            missed_without_staves > quasi_static / 2,
            "{name}: the balance holds without the staves in {} of {quasi_static} rows: it checks little",
            quasi_static - missed_without_staves
        );
        // The summary's measure over every step, breakages included, is the one recomputed here.
        let said = v["quasi_static"]["max_plate_imbalance"].as_f64().unwrap();
        assert!(
            (said - worst).abs() <= 1e-9 * worst,
            "{name}: summary {said}, recomputed {worst}"
        );
        peak_displacements.push(
            r.iter()
                .map(|x| x["displacement"])
                .fold(f64::NEG_INFINITY, f64::max),
        );
    }
    assert!(broke_while_loading, "no grain broke during loading");
    // Variants in increasing f0: the plate goes down less.
    for w in peak_displacements.windows(2) {
        assert!(
            w[0] >= w[1],
            "peak displacements not ordered by strength: {peak_displacements:?}"
        );
    }
}

/// A preparation stage's rows as (time, unbalanced ratio or NaN when there is none).
fn rows_of_prep(p: &Path) -> Vec<(f64, f64)> {
    let text = read(p);
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (ct, cu) = (
        head.iter().position(|h| *h == "time").unwrap(),
        head.iter().position(|h| *h == "unbalanced").unwrap(),
    );
    lines
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            // (no unbalanced ratio while there is no contact)
            (c[ct].parse().unwrap(), c[cu].parse().unwrap_or(f64::NAN))
        })
        .collect()
}

#[test]
fn smoke_shows_the_physics_and_keeps_its_reviewed_summary() {
    let dir = scratch("smoke");
    let (code, err) = finish(start(&dir, &[]));
    assert_eq!(code, 0, "{err}");
    independent_checks(&dir);
    shows_the_physics(&dir);
    // Fragments were removed somewhere, so that the mass balance compares something.
    let summary = json(&dir.join("summary.json"));
    let removed: Vec<f64> = summary["variants"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["mass"]["removed"].as_f64().unwrap())
        .collect();
    assert!(
        removed.iter().any(|&r| r > 0.0),
        "no fragment removed: {removed:?}"
    );
    for v in summary["variants"].as_array().unwrap() {
        let m = &v["mass"];
        let (s, e, r) = (
            m["start"].as_f64().unwrap(),
            m["end"].as_f64().unwrap(),
            m["removed"].as_f64().unwrap(),
        );
        assert!(((s - e) - r).abs() <= 4.0 * f64::EPSILON * s, "{m}");
    }
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("golden/oedometer/smoke/summary.json");
    let got = read(&dir.join("summary.json"));
    if std::env::var_os("POLYORACLE_UPDATE_GOLDEN").is_some() {
        std::fs::create_dir_all(golden.parent().unwrap()).unwrap();
        std::fs::write(&golden, &got).unwrap();
    }
    assert_eq!(
        got,
        read(&golden),
        "the smoke summary changed: review, then regenerate (see this file's documentation)"
    );
}

#[test]
fn a_run_interrupted_twice_gives_the_bytes_of_an_uninterrupted_one() {
    let (a, b) = (scratch("whole"), scratch("interrupted"));
    let (qa, qb) = (quick(&a.join("cfg")), quick(&b.join("cfg")));
    let (a, b) = (a.join("out"), b.join("out"));
    let with = |q: &Path, extra: &[&str]| -> Vec<String> {
        let mut v = vec!["--config".to_string(), q.display().to_string()];
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let run = |dir: &Path, v: Vec<String>| {
        let refs: Vec<&str> = v.iter().map(String::as_str).collect();
        start(dir, &refs)
    };
    // The uninterrupted run (two variants at a time) and the first leg of the interrupted one
    // (one at a time: a step budget runs them in turn), side by side.
    let whole = run(&a, with(&qa, &["--jobs", "2"]));
    // With this configuration: fall 1256 steps, vibration and settling 529, each load stage 251:
    // the first leg stops in the fall, the second at step 64 of the second variant.
    let (code, err) = finish(run(&b, with(&qb, &["--stop-after", "700"])));
    assert_eq!(code, 3, "{err}");
    let (code, err) = finish(run(&b, with(&qb, &["--stop-after", "1400"])));
    assert_eq!(code, 3, "{err}");
    let (code, err) = finish(run(&b, with(&qb, &[])));
    assert_eq!(code, 0, "{err}");
    let (code, err) = finish(whole);
    assert_eq!(code, 0, "{err}");
    let (ta, tb) = (tree(&a), tree(&b));
    assert_eq!(
        ta.iter().map(|x| &x.0).collect::<Vec<_>>(),
        tb.iter().map(|x| &x.0).collect::<Vec<_>>()
    );
    for ((p, x), (_, y)) in ta.iter().zip(&tb) {
        assert!(x == y, "{}: differs after the interruptions", p.display());
    }
    independent_checks(&a);
}

/// A load stage whose series was begun without the `staves_fz` column (an earlier version)
/// continues in its own columns; a series of any other columns is refused, naming the file.
#[test]
fn a_load_stage_begun_without_staves_fz_continues_in_its_columns() {
    let d = scratch("columns");
    let q = quick(&d.join("cfg"));
    let out = d.join("out");
    let q = q.to_str().unwrap();
    // Into the first variant's load stage (fall 1256, vibration and settling 529): step 115.
    let (code, err) = finish(start(
        &out,
        &["--config", q, "--stop-after", "1900", "--jobs", "1"],
    ));
    assert_eq!(code, 3, "{err}");
    let csv = out.join("f0-12.5/series.csv");
    let text = read(&csv);
    let cut: String = text
        .lines()
        .map(|l| format!("{}\n", l.rsplit_once(',').unwrap().0))
        .collect();
    assert!(cut.starts_with("step,time,"), "{cut}");
    std::fs::write(&csv, &cut).unwrap();
    let (code, err) = finish(start(&out, &["--config", q, "--f0", "12.5"]));
    assert_eq!(code, 0, "{err}");
    let head = cut.lines().next().unwrap();
    for l in read(&csv).lines() {
        assert_eq!(
            l.split(',').count(),
            head.split(',').count(),
            "{l}: not in the stage's own columns"
        );
    }
    let summary = json(&out.join("summary.json"));
    assert!(
        summary["variants"][0]["quasi_static"]["at_peak"].is_null(),
        "{summary}"
    );
    // Other columns: refused, naming the series.
    let (code, err) = finish(start(
        &out,
        &["--config", q, "--f0", "15", "--stop-after", "100"],
    ));
    assert_eq!(code, 3, "{err}");
    let csv = out.join("f0-15/series.csv");
    std::fs::write(&csv, "step,time,something\n0,0e0,1\n").unwrap();
    let (code, err) = finish(start(&out, &["--config", q, "--f0", "15"]));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("f0-15/series.csv") && err.contains("another version"),
        "{err}"
    );
}

#[test]
fn bad_configurations_exit_2_naming_the_field() {
    let d = scratch("bad");
    let cases = [
        (
            r#"{"fall": {"unbalancd": 0.1}}"#,
            "fall.unbalancd: unknown key",
        ),
        (
            r#"{"loading": {"peak_force": "big"}}"#,
            "loading.peak_force: expected a number",
        ),
        (r#"{"crushing": {"f0": []}}"#, "crushing.f0"),
        (r#"[1]"#, "expected a JSON object"),
    ];
    for (i, (text, want)) in cases.iter().enumerate() {
        let f = d.join(format!("c{i}.json"));
        std::fs::write(&f, text).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_polyoracle"))
            .args(["oedometer", "--preset", "smoke", "--quiet", "--config"])
            .arg(&f)
            .arg("-o")
            .arg(d.join(format!("out{i}")))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{text}: {err}");
        assert!(err.contains(want), "{text}: {err}");
        assert!(!d.join(format!("out{i}")).exists(), "{text}: wrote output");
    }
    let out = Command::new(env!("CARGO_BIN_EXE_polyoracle"))
        .args(["oedometer", "--preset", "huge", "-o"])
        .arg(d.join("x"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = Command::new(env!("CARGO_BIN_EXE_polyoracle"))
        .args(["oedometer", "--f0", "500,abc", "-o"])
        .arg(d.join("y"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--f0"));
}

fn stage_command(file: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_polyoracle"))
        .args(["oedometer", "--quiet", "--stage"])
        .arg(file)
        .arg("-o")
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

/// `oedometer --stage FILE`: the pipeline's own load stage file, run alone (stopped once and
/// continued), gives the pipeline's files byte for byte (the VTK files but for their title line,
/// the stage's name) and its summary record; the same file edited (no friction) is run as
/// edited; bad stage files exit 2 naming the field, with nothing written.
#[test]
fn a_load_stage_file_run_alone_gives_the_pipelines_bytes() {
    let d = scratch("stage");
    let q = quick(&d.join("cfg"));
    let pipeline = d.join("pipeline");
    let (code, err) = finish(start(
        &pipeline,
        &[
            "--config",
            q.to_str().unwrap(),
            "--f0",
            "12.5",
            "--jobs",
            "1",
        ],
    ));
    assert_eq!(code, 0, "{err}");
    let variant = pipeline.join("f0-12.5");
    let file = variant.join("stage.json");
    let alone = d.join("alone");
    let o = stage_command(&file, &alone, &["--stop-after", "100"]);
    assert_eq!(o.status.code(), Some(3), "{o:?}");
    let o = stage_command(&file, &alone, &[]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let mine = common::files_under(&variant, &["ledger.json", "section.png", "view.png"]);
    let theirs = common::files_under(&alone, &[]);
    for (p, bytes) in &mine {
        let (_, other) = theirs
            .iter()
            .find(|(q, _)| q == p)
            .unwrap_or_else(|| panic!("{}: not written by --stage", p.display()));
        if p.extension().is_some_and(|e| e == "vtk" || e == "vtu") {
            // Line 2 (legacy) or the title comment (XML) names the stage; the rest is the same.
            let cut = |b: &[u8]| {
                let t = String::from_utf8(b.to_vec()).unwrap();
                t.lines()
                    .filter(|l| !l.contains("f0-12.5"))
                    .collect::<Vec<_>>()
                    .join("\n")
            };
            assert_eq!(cut(bytes), cut(other), "{}", p.display());
        } else {
            assert!(
                bytes == other,
                "{}: differs from the pipeline's",
                p.display()
            );
        }
    }
    let ledger = |dir: &Path| {
        let l = json(&dir.join("ledger.json"));
        (l["step"].clone(), l["counts"].clone())
    };
    assert_eq!(ledger(&variant), ledger(&alone));
    let summary = json(&alone.join("summary.json"));
    assert_eq!(summary["format"], "polyoracle-oedometer-stage/1");
    assert_eq!(summary["name"], json(&file)["name"]);
    assert_eq!(summary["dt"], json(&pipeline.join("summary.json"))["dt"]);
    assert_eq!(
        summary["variant"],
        json(&pipeline.join("summary.json"))["variants"][0]
    );
    for png in ["load_displacement.png", "section.png", "view.png"] {
        let b = read_bytes(&alone.join(png));
        assert!(b.starts_with(b"\x89PNG"), "{png}");
    }
    // The same packing without friction: the stage as edited, not the pipeline's.
    let mut doc = json(&file);
    for m in doc["materials"].as_array_mut().unwrap() {
        m["friction"] = serde_json::json!(0.0);
    }
    let edited = d.join("frictionless.json");
    std::fs::write(&edited, doc.to_string()).unwrap();
    let free = d.join("frictionless");
    let o = stage_command(&edited, &free, &[]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let s = json(&free.join("summary.json"));
    assert_eq!(s["variant"]["steps"], summary["variant"]["steps"]);
    assert_ne!(
        s["variant"]["peak_displacement"],
        summary["variant"]["peak_displacement"]
    );
    let stage = json(&free.join("stage.json"));
    assert_eq!(stage["materials"][1]["friction"], 0.0);
    // Into a directory that holds another stage, or the pipeline's run: refused.
    let o = stage_command(&edited, &alone, &[]);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("another configuration"));
    let o = stage_command(&file, &pipeline, &[]);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("a run of the pipeline"));
    // Bad stage files.
    let base = json(&file);
    type Edit = fn(&mut Value);
    let cases: [(&str, Edit, &str); 7] = [
        (
            "no-record",
            |v| {
                v.as_object_mut().unwrap().remove("oedometer");
            },
            "oedometer: missing",
        ),
        (
            "shape",
            |v| v["oedometer"]["shape"] = "square".into(),
            "oedometer.shape: expected \"haversine\"",
        ),
        (
            "peak",
            |v| v["oedometer"]["peak_force"] = (-1.0).into(),
            "oedometer.peak_force: expected a positive number",
        ),
        (
            "plate",
            |v| v["oedometer"]["plate"] = "lid".into(),
            "oedometer.plate: no body \"lid\"",
        ),
        (
            "every",
            |v| v["oedometer"]["output_every"] = 7.into(),
            "oedometer.output_every",
        ),
        (
            "extra",
            |v| v["oedometer"]["speed"] = 1.into(),
            "oedometer.speed: unknown key",
        ),
        ("scene", |v| v["dt"] = "fast".into(), "dt"),
    ];
    for (name, edit, want) in cases {
        let mut v = base.clone();
        edit(&mut v);
        let f = d.join(format!("bad-{name}.json"));
        std::fs::write(&f, v.to_string()).unwrap();
        let out = d.join(format!("bad-{name}"));
        let o = stage_command(&f, &out, &[]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(want) && err.contains("bad-"), "{name}: {err}");
        assert!(!out.exists(), "{name}: wrote output");
    }
    let o = stage_command(&file, &d.join("x"), &["--f0", "5"]);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
}
