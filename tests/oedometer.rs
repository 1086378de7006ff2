//! `polyoracle oedometer --preset smoke` (src/scenario/oedometer.rs): the whole pipeline runs,
//! its summary is the reviewed one (golden/oedometer/smoke/summary.json; after a deliberate
//! change, regenerate it with `POLYORACLE_UPDATE_GOLDEN=1 cargo test --release --test oedometer`
//! and review the diff), a run interrupted twice and restarted gives the same bytes as an
//! uninterrupted one, and the outputs are checked independently where they can be:
//! - the applied load of every row is the haversine of the configuration (recomputed here with
//!   MPFR's correctly rounded cos),
//! - no grain of the vibration stage has a vertex above the removal height (exact rationals read
//!   from its scene file),
//! - per variant, the logged removed volume is the exact difference of the crushable volumes
//!   of the start and final states (recomputed from the files through the library), also in a
//!   variant that removes fragments (so that it is not 0 against 0),
//! - the plots and pictures exist (PNG signature, SVG root element).
//!
//! Bad configurations exit 2 with the field named.

mod common;
use common::scratch;

use polyoracle::dem::file::{parse_scene, restore_checkpoint};
use polyoracle::dem::scene::Scene;
use polyoracle::exact::num::parse_rational_string;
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

/// Every file under `dir` except the wall times, as (relative path, bytes).
fn tree(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    common::files_under(dir, "timing.json")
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
    let load = &cfg["loading"];
    let (peak, tl, tu) = (
        load["peak_force"].as_f64().unwrap(),
        load["load_time"].as_f64().unwrap(),
        load["unload_time"].as_f64().unwrap(),
    );
    let pi = std::f64::consts::PI;
    let cos = |x: f64| Float::with_val(53, x).cos().to_f64();
    for v in summary["variants"].as_array().unwrap() {
        let name = format!("f0-{}", v["f0"].as_f64().unwrap() / 1e6);
        let vd = dir.join(&name);
        let text = read(&vd.join("series.csv"));
        let mut lines = text.lines();
        let head: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |k: &str| head.iter().position(|h| *h == k).unwrap();
        let (cs, cf, cr) = (col("step"), col("applied_force"), col("removed_volume"));
        let mut last_removed = f64::NAN;
        let mut rows = 0;
        for l in lines {
            let c: Vec<&str> = l.split(',').collect();
            let t = c[cs].parse::<u64>().unwrap() as f64 * dt;
            let f = if t <= tl {
                peak * (1.0 - cos(pi * t / tl)) / 2.0
            } else if t <= tl + tu {
                peak * (1.0 + cos(pi * (t - tl) / tu)) / 2.0
            } else {
                0.0
            };
            assert_eq!(c[cf].parse::<f64>().unwrap(), f, "{name}: row {l}");
            last_removed = c[cr].parse().unwrap();
            rows += 1;
        }
        assert!(rows > 10, "{name}: {rows} rows");
        let start = parse_scene(&json(&vd.join("stage.json"))).unwrap().scene;
        let end = restore_checkpoint(&json(&vd.join("final.json")))
            .unwrap()
            .scene;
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
    }
    for f in ["load_displacement.png", "breakages.png", "removed_mass.png"] {
        assert!(read_bytes(&dir.join(f)).starts_with(b"\x89PNG"), "{f}");
    }
    assert!(read(&dir.join("load_displacement.svg")).contains("<svg"));
}

fn read_bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn smoke_runs_resumes_and_keeps_its_reviewed_summary() {
    let (a, b) = (scratch("whole"), scratch("interrupted"));
    // The uninterrupted run and the first leg of the interrupted one, side by side.
    let whole = start(&a, &[]);
    let leg1 = start(&b, &["--stop-after", "700"]);
    let (code, err) = finish(leg1);
    assert_eq!(code, 3, "{err}");
    // The second leg stops inside a load stage (with the smoke preset of this writing: fall
    // 1256 steps, vibration and settling 529, each load stage 251: 700 + 1400 = 2100 is step 64
    // of the second variant).
    let (code, err) = finish(start(&b, &["--stop-after", "1400"]));
    assert_eq!(code, 3, "{err}");
    let (code, err) = finish(start(&b, &[]));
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
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("golden/oedometer/smoke/summary.json");
    let got = read(&a.join("summary.json"));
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

/// A variant that crushes and removes fragments, so that the mass balance compares something:
/// the smoke preset at f0 = 6 MPa with fragments below 4 cm^3 removed (measured: 10 breakages,
/// 29 cm^3 removed). The removed volume the series logs must be the exact difference of the
/// crushable volumes of the start and final states (recomputed here through the library), and
/// positive; the summary's removed mass the difference of its start and end masses.
#[test]
fn a_variant_that_removes_fragments_balances_its_mass() {
    let dir = scratch("removal");
    let cfg = dir.join("removal.json");
    std::fs::write(
        &cfg,
        r#"{"format": "polyoracle-oedometer/1", "crushing": {"f0": [6e6], "min_volume": 4e-6}}"#,
    )
    .unwrap();
    let out = dir.join("out");
    let (code, err) = finish(start(&out, &["--config", cfg.to_str().unwrap()]));
    assert_eq!(code, 0, "{err}");
    independent_checks(&out);
    let vd = out.join("f0-6");
    let start = parse_scene(&json(&vd.join("stage.json"))).unwrap().scene;
    let end = restore_checkpoint(&json(&vd.join("final.json")))
        .unwrap()
        .scene;
    let removed = crushable_volume(&start) - crushable_volume(&end);
    assert!(
        removed > 0,
        "no fragment was removed: the check compares nothing"
    );
    let summary = json(&out.join("summary.json"));
    let v = &summary["variants"][0];
    assert!(v["breakages"].as_u64().unwrap() >= 2, "{v}");
    let m = &v["mass"];
    let (s, e, r) = (
        m["start"].as_f64().unwrap(),
        m["end"].as_f64().unwrap(),
        m["removed"].as_f64().unwrap(),
    );
    assert!(
        r > 0.0 && ((s - e) - r).abs() <= 4.0 * f64::EPSILON * s,
        "{m}"
    );
    assert_eq!(
        m["removed_volume"].as_f64().unwrap(),
        Float::with_val(53, &removed).to_f64()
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
