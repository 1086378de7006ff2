//! Hostile input: every probe below once panicked, wrote a non-finite number, wrote outside the
//! output directory, replaced a non-file, left a temporary file, or cost minutes for a few bytes.
//! Each must now give one line naming the case, field or body and a documented exit status,
//! leave nothing half-written, and write no `inf` or `NaN`.

mod common;

use common::{bin, scratch};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::Output;

/// Runs the command; the exit status and the one stderr line, which must name `names`.
fn fails(args: &[&str], code: i32, names: &str) -> Output {
    let out = bin().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "{args:?}: stderr {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: not one line: {err}"
    );
    assert!(
        err.contains(names),
        "{args:?}: {err:?} does not name {names:?}"
    );
    out
}

/// An edit of a JSON document.
type Edit = fn(&mut Value);

fn write(dir: &Path, name: &str, v: &Value) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, v.to_string()).unwrap();
    p
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// No `.NAME.tmpPID` file left under `dir`.
fn no_temporary(dir: &Path) {
    for (rel, _) in common::files_under(dir, &[]) {
        assert!(
            !rel.to_string_lossy().contains(".tmp"),
            "left behind: {}",
            rel.display()
        );
    }
}

fn cube() -> Value {
    json!([
        [0, 0, 0],
        [0, 0, 1],
        [0, 1, 0],
        [0, 1, 1],
        [1, 0, 0],
        [1, 0, 1],
        [1, 1, 0],
        [1, 1, 1]
    ])
}

fn cases(list: Value) -> Value {
    json!({"format": "polyoracle-cases/1", "cases": list})
}

/// Two 40 mm cubes meeting head on (scripts/scenes/head_on.json), `steps` long.
fn head_on(steps: u64) -> Value {
    json!({"format": "polyoracle-scene/1", "name": "head_on", "dt": 1e-5, "steps": steps,
        "gravity": [0, 0, 0], "damping": 0, "output": {"every": 10, "checkpoint_every": 10},
        "materials": [{"name": "ballast", "density": 2600, "k_n": 1e10, "k_s": 0, "friction": 0}],
        "bodies": [
            {"name": "a", "material": "ballast",
             "shape": {"box": [["-1/50", "-1/50", "-1/50"], ["1/50", "1/50", "1/50"]]},
             "velocity": [0.5, 0, 0]},
            {"name": "b", "material": "ballast",
             "shape": {"box": [["-1/50", "-1/50", "-1/50"], ["1/50", "1/50", "1/50"]],
                       "offset": ["41/1000", 0, 0]},
             "velocity": [-0.5, 0, 0]}]})
}

#[test]
fn case_files_out_of_range_or_repeating_a_key_are_refused() {
    let d = scratch("hostile-cases");
    let split = |strength: Value| {
        cases(
            json!([{"id": "s1", "op": "split", "vertices": cube(), "strength": strength,
            "contacts": [{"point": ["1", "1/2", "1/2"], "force": [-1e6, 0, 0]},
                         {"point": ["0", "1/2", "1/2"], "force": [1e6, 0, 0]}]}]),
        )
    };
    for (strength, names) in [
        (json!({"alpha": -1e300}), "case s1: field strength.alpha"),
        (json!({"alpha": 1e8}), "case s1: field strength.alpha"),
        (json!({"f0": "1e400"}), "case s1: field strength.f0"),
        (json!({"r0": "1e-400"}), "case s1: field strength.r0"),
    ] {
        let f = write(&d, "split.json", &split(strength));
        fails(&["eval", s(&f)], 2, names);
    }
    // A repeated key, even "op", is an error naming its path.
    let f = d.join("dup.json");
    std::fs::write(
        &f,
        r#"{"format": "polyoracle-cases/1", "cases": [{"id": "c", "op": "clip", "op": "hull", "points": []}]}"#,
    )
    .unwrap();
    fails(&["eval", s(&f)], 2, "cases[0].op: duplicate key");
    // Grain parameters whose cost or size is unbounded.
    for (params, names) in [
        (json!({"max_nuclei": 4294967295u64}), "max_nuclei"),
        (json!({"max_rejections": 4000000000u64}), "max_rejections"),
        (json!({"grading": ["1e400", "1e400"]}), "grading"),
        (json!({"l_min": "1/10000000000", "max_nuclei": 100}), ""),
    ] {
        let f = write(
            &d,
            "g.json",
            &cases(json!([{"id": "g", "op": "grain", "seed": 1, "params": params}])),
        );
        if names.is_empty() {
            // A tiny l_min is cheap (the grid bounds the distance test) and valid.
            let out = bin().args(["eval", s(&f)]).output().unwrap();
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
        } else {
            fails(&["eval", s(&f)], 2, names);
        }
    }
    // Control characters in a quoted id come out escaped, on one line.
    let f = write(
        &d,
        "ctl.json",
        &cases(json!([{"id": "a\nb\u{1b}[31m", "op": "nope"}])),
    );
    let out = fails(&["eval", s(&f)], 2, "a\\nb\\u{1b}[31m");
    assert!(!out.stderr.contains(&0x1b));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn grains_arguments_out_of_range_name_their_option() {
    let d = scratch("hostile-grains");
    let o = d.join("g.json");
    fails(
        &[
            "grains",
            "--count",
            "2",
            "--grading",
            "1e400:1e400",
            "-o",
            s(&o),
        ],
        2,
        "--grading",
    );
    fails(
        &[
            "grains",
            "--count",
            "2",
            "--aspect",
            "1e-400:1:1",
            "-o",
            s(&o),
        ],
        2,
        "--aspect",
    );
    fails(
        &["grains", "--count", "2", "--l-min", "9", "-o", s(&o)],
        2,
        "--l-min",
    );
    // (clap's own message: two lines, naming the option)
    let r = bin()
        .args(["grains", "--count", "-1", "-o", s(&o)])
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("'-1' for '--count"));
    assert!(!o.exists());
    no_temporary(&d);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_state_that_would_become_non_finite_stops_with_exit_4_and_writes_none() {
    let d = scratch("hostile-finite");
    let mut dt = head_on(20);
    dt["dt"] = json!(1e308);
    let mut force = head_on(20);
    force["bodies"][1]["force"] = json!([1e308, 0, 0]);
    for (name, scene, names) in [
        ("dt", dt, "step 2: the time is not finite"),
        ("force", force, "step 1: body b: position is not finite"),
    ] {
        let f = write(&d, &format!("{name}.json"), &scene);
        let out = d.join(name);
        fails(&["run", s(&f), "--quiet", "-o", s(&out)], 4, names);
        common::assert_no_non_finite(&out);
        no_temporary(&out);
    }
    // A stiffness whose series product overflows f64 (2e154^2): the exact series value, finite
    // forces, or a clean stop; never a panic, never inf.
    let mut kn = head_on(100);
    kn["materials"][0]["k_n"] = json!(2e154);
    kn["bodies"][1]["shape"]["offset"] = json!(["39/1000", 0, 0]);
    let f = write(&d, "kn.json", &kn);
    let out = d.join("kn");
    let r = bin()
        .args(["run", s(&f), "--quiet", "-o", s(&out)])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(matches!(r.status.code(), Some(0 | 4)), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    common::assert_no_non_finite(&out);
    let _ = std::fs::remove_dir_all(&d);
}

/// A tetrahedron and a small cube inside its box but not touching it: separated, with a hint.
fn near_miss(steps: u64) -> Value {
    let mut v = head_on(steps);
    v["bodies"][0]["shape"] =
        json!({"vertices": [[0, 0, 0], ["1/25", 0, 0], [0, "1/25", 0], [0, 0, "1/25"]]});
    v["bodies"][0]["velocity"] = json!([0, 0, 0]);
    v["bodies"][1]["shape"] =
        json!({"box": [["3/100", "3/100", "3/100"], ["7/200", "7/200", "7/200"]]});
    v["bodies"][1]["velocity"] = json!([0, 0, 0]);
    v
}

#[test]
fn hostile_checkpoints_are_refused_with_their_field() {
    let d = scratch("hostile-ckpt");
    let f = write(&d, "near_miss.json", &near_miss(100));
    let out = d.join("run");
    let r = bin()
        .args(["run", s(&f), "--quiet", "--stop-after", "30", "-o", s(&out)])
        .output()
        .unwrap();
    common::assert_exit(&r, 3);
    let ckpt = out.join("checkpoint.json");
    let good: Value = serde_json::from_str(&std::fs::read_to_string(&ckpt).unwrap()).unwrap();
    assert!(
        !good["hints"].as_array().unwrap().is_empty(),
        "the test needs a hint"
    );
    let edits: Vec<(Edit, &str)> = vec![
        (
            |c| c["hints"][0]["hint"] = json!({"kind": "face_a", "face": 999}),
            "hints[0].hint",
        ),
        (
            |c| c["bodies"][0]["ori"] = json!([0, 0, 0, 0]),
            "bodies[0].ori",
        ),
        (|c| c["step"] = json!(100000), "field step"),
        (|c| c["step"] = json!(-1), "field step"),
        (|c| c["undecided"] = json!(-3), "field undecided"),
        (|c| c["extra"] = json!(1), "field extra: unknown key"),
        (
            |c| {
                c["breakages"] = json!([{"step": 1, "body": 7, "pieces": [9], "sigma_e": 1,
            "f_t": 1, "removed_volume": 0, "removed_mass": 0, "removed_kinetic": 0}])
            },
            "breakages[0]",
        ),
    ];
    for (edit, names) in edits {
        let mut c = good.clone();
        edit(&mut c);
        std::fs::write(&ckpt, c.to_string()).unwrap();
        fails(
            &["run", s(&f), "--quiet", "--resume", "-o", s(&out)],
            2,
            names,
        );
        let at = write(&d, "bad-ckpt.json", &c);
        let scene = d.join("at.json");
        fails(&["scene-at", s(&at), "-o", s(&scene)], 2, names);
        assert!(!scene.exists());
    }
    // Truncated.
    let text = good.to_string();
    std::fs::write(&ckpt, &text[..text.len() / 2]).unwrap();
    fails(
        &["run", s(&f), "--quiet", "--resume", "-o", s(&out)],
        2,
        "truncated or not JSON",
    );
    // Another scene's.
    std::fs::write(&ckpt, good.to_string()).unwrap();
    let other = write(&d, "other.json", &near_miss(200));
    fails(
        &["run", s(&other), "--quiet", "--resume", "-o", s(&out)],
        2,
        "another scene",
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn scenes_are_strict_and_their_outputs_stay_in_the_directory() {
    let d = scratch("hostile-scene");
    let edits: Vec<(Edit, &str)> = vec![
        (|v| v["name"] = json!("../../escaped"), "field name"),
        (|v| v["name"] = json!("/tmp/x"), "field name"),
        (
            |v| v["materials"][0]["k_n"] = json!(-1),
            "materials[0].k_n: must be positive",
        ),
        (|v| v["materials"][0]["k_s"] = json!(-1), "materials[0].k_s"),
        (
            |v| v["bodies"][0]["colour"] = json!("red"),
            "bodies[0].colour: unknown key",
        ),
        (
            |v| v["bodies"][0]["shape"] = json!({"grain": {"seed": 1, "params": {"max_nucle": 5}}}),
            "bodies[0].shape.grain.params.max_nucle: unknown key",
        ),
        (
            |v| {
                v["bodies"][0]["shape"] =
                    json!({"grain": {"seed": 1, "params": {"max_nuclei": 4294967295u64}}})
            },
            "max_nuclei",
        ),
        (
            |v| v["crushing"] = json!({"alpha": 1e300}),
            "crushing.alpha",
        ),
        (|v| v["stepz"] = json!(3), "field stepz: unknown key"),
    ];
    for (edit, names) in edits {
        let mut v = head_on(10);
        edit(&mut v);
        let f = write(&d, "s.json", &v);
        let out = d.join("out");
        fails(&["run", s(&f), "--quiet", "-o", s(&out)], 2, names);
        assert!(!out.exists(), "{names}: wrote {}", out.display());
    }
    assert!(!d.parent().unwrap().join("escaped_00000000.vtk").exists());
    // A directory holding a run is refused unless asked to resume or start over.
    let f = write(&d, "s.json", &head_on(10));
    let out = d.join("out");
    let ok = |extra: &[&str]| {
        let mut a = vec!["run", s(&f), "--quiet", "-o", s(&out)];
        a.extend_from_slice(extra);
        let r = bin().args(&a).output().unwrap();
        assert!(
            r.status.success(),
            "{extra:?}: {}",
            String::from_utf8_lossy(&r.stderr)
        );
    };
    ok(&[]);
    fails(
        &["run", s(&f), "--quiet", "-o", s(&out)],
        2,
        "holds a run already",
    );
    for stale in ["head_on_99999999.vtk", "head_on_99999999.vtu"] {
        std::fs::write(out.join("vtk").join(stale), "stale").unwrap();
    }
    ok(&["--overwrite"]);
    for stale in ["head_on_99999999.vtk", "head_on_99999999.vtu"] {
        assert!(!out.join("vtk").join(stale).exists(), "{stale}");
    }
    assert!(
        !std::fs::read_to_string(out.join("snapshots.pvd"))
            .unwrap()
            .contains("99999999")
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn only_regular_files_are_replaced() {
    let d = scratch("hostile-targets");
    let f = write(
        &d,
        "c.json",
        &cases(json!([{"id": "h", "op": "hull", "points": cube()}])),
    );
    let target = d.join("target.json");
    std::fs::write(&target, "keep").unwrap();
    let link = d.join("link.json");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink(&target, &link).unwrap();
    fails(&["eval", s(&f), "-o", s(&link)], 1, "not a regular file");
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep");
    let fifo = d.join("fifo");
    let _ = std::fs::remove_file(&fifo);
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    fails(&["eval", s(&f), "-o", s(&fifo)], 1, "not a regular file");
    assert!(
        !std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_file()
    );
    fails(&["eval", s(&f), "-o", s(&d)], 1, "not a regular file");
    std::fs::remove_file(&fifo).unwrap(); // (reading it would block)
    no_temporary(&d);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn oedometer_configurations_are_checked_before_anything_is_written() {
    let d = scratch("hostile-oedometer");
    for (over, names) in [
        (
            json!({"materials": {"ballast": {"friction": 2}}}),
            "materials.ballast.friction",
        ),
        (
            json!({"placement": {"staves": 1000000000u64}}),
            "placement.staves",
        ),
        (json!({"crushing": {"alpha": 1e9}}), "crushing.alpha"),
        (
            json!({"grains": {"grading_mm": [1e300, 1e301]}}),
            "grains.grading_mm",
        ),
        (json!({"grains": {"l_min": 1e-300}}), "grains.l_min"),
        (json!({"grains": {"count": 1000000000u64}}), "grains.count"),
    ] {
        let f = write(&d, "over.json", &over);
        let out = d.join("out");
        fails(
            &["oedometer", "--config", s(&f), "--quiet", "-o", s(&out)],
            2,
            names,
        );
        assert!(!out.exists(), "{names}: wrote {}", out.display());
    }
    let f = d.join("dup.json");
    std::fs::write(&f, r#"{"g": 9.81, "g": 1}"#).unwrap();
    fails(
        &[
            "oedometer",
            "--config",
            s(&f),
            "--quiet",
            "-o",
            s(&d.join("out")),
        ],
        2,
        "g: duplicate key",
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn an_interrupted_run_removes_its_temporary_files_and_says_how_to_resume() {
    let d = scratch("hostile-sigint");
    // Long enough to be interrupted while running (each step writes a checkpoint).
    let mut v = head_on(10_000_000);
    v["output"] = json!({"every": 1, "checkpoint_every": 1});
    let f = write(&d, "long.json", &v);
    let out = d.join("out");
    let child = bin()
        .args(["run", s(&f), "--quiet", "-o", s(&out)])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the first checkpoint, then interrupt.
    let t0 = std::time::Instant::now();
    while !out.join("checkpoint.json").exists() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    std::thread::sleep(std::time::Duration::from_millis(200));
    let killed = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let r = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(130), "{err}");
    assert!(err.starts_with("interrupted: "), "{err}");
    assert!(err.contains("--resume"), "{err}");
    no_temporary(&out);
    // What was kept resumes.
    let ck: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("checkpoint.json")).unwrap())
            .unwrap();
    assert!(ck["step"].as_u64().unwrap() > 0);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn grain_statistics_beyond_f64_are_left_out_and_counted() {
    let d = scratch("hostile-stats");
    let scaled = |k: f64| {
        json!(
            cube()
                .as_array()
                .unwrap()
                .iter()
                .map(|v| {
                    json!(
                        v.as_array()
                            .unwrap()
                            .iter()
                            .map(|x| x.as_f64().unwrap() * k)
                            .collect::<Vec<_>>()
                    )
                })
                .collect::<Vec<_>>()
        )
    };
    let doc = json!({"format": "polyoracle-grain-vertices/1", "grains": [
        {"index": 0, "vertices": scaled(1e300)},
        {"index": 1, "vertices": scaled(1e-300)},
        {"index": 2, "vertices": scaled(0.04)}]});
    let f = write(&d, "v.json", &doc);
    let out = d.join("stats");
    let r = bin()
        .args(["grain-stats", s(&f), "-o", s(&out)])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let stats: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("stats.json")).unwrap()).unwrap();
    assert_eq!(stats["sets"][0]["beyond_f64"], 1);
    assert_eq!(stats["sets"][0]["count"], 3);
    // The tiny cube's axis ratios come from an exact rescaled copy: a cube's are 1.
    assert_eq!(stats["sets"][0]["quantities"]["elongation"]["min"], 1.0);
    assert!(
        std::fs::read_to_string(out.join("stats.md"))
            .unwrap()
            .contains("1 beyond f64, left out")
    );
    let md = String::from_utf8_lossy(&r.stdout);
    assert!(!md.contains("inf") && !md.contains("NaN"), "{md}");
    std::fs::remove_file(out.join("histograms.png")).unwrap(); // (binary)
    common::assert_no_non_finite(&out);
    let _ = std::fs::remove_dir_all(&d);
}
