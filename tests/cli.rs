//! The command line: bad input gives one line naming case and field, exit status 2, and leaves
//! any existing output file untouched; good input gives results on stdout or in the file.

mod common;
use common::bin;
use std::path::PathBuf;
use std::process::Output;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("polyoracle-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().unwrap()
}

const HEAD: &str = r#"{"format": "polyoracle-cases/1", "cases": ["#;

#[test]
fn bad_inputs_exit_2_with_one_line_and_write_nothing() {
    let dir = scratch("bad");
    let out = dir.join("out.json");
    std::fs::write(&out, "previous content").unwrap();
    let bad = [
        (
            format!("{HEAD}{{\"id\": \"c1\", \"op\": \"hull\", \"points\": [[0, 0]]}}]}}"),
            "case c1: field points[0]",
        ),
        (
            format!("{HEAD}{{\"id\": \"c2\", \"op\": \"clip\", \"vertices\": []}}]}}"),
            "case c2: field plane: missing",
        ),
        (
            format!("{HEAD}{{\"id\": \"c3\", \"op\": \"hull\", \"points\": [[0, 0, 1e999]]}}]}}"),
            "case c3: field points[0][2]: number",
        ),
        (
            format!(
                "{HEAD}{{\"id\": \"c4\", \"op\": \"halfspaces\", \"planes\": [[1, 0, 0, \"x\"]]}}]}}"
            ),
            "case c4: field planes[0][3]",
        ),
        (
            format!(
                "{HEAD}{{\"id\": \"c5\", \"op\": \"clip\", \"vertices\": [], \"plane\": [0, 0, 0, 1]}}]}}"
            ),
            "case c5: field plane",
        ),
        (
            "{\"format\": \"polyoracle-cases/1\", \"cases\": [".to_string(),
            "malformed JSON",
        ),
    ];
    for (i, (text, expect)) in bad.iter().enumerate() {
        let input = dir.join(format!("bad{i}.json"));
        std::fs::write(&input, text).unwrap();
        let o = run(&["eval", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{text}");
        let err = String::from_utf8(o.stderr).unwrap();
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(expect), "{err} lacks {expect}");
        assert!(o.stdout.is_empty());
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "previous content");
    }
    let missing = run(&["eval", dir.join("nope.json").to_str().unwrap()]);
    assert_eq!(missing.status.code(), Some(2));
}

#[test]
fn eval_writes_results_to_stdout_and_file() {
    let dir = scratch("good");
    let input = dir.join("cases.json");
    std::fs::write(
        &input,
        format!("{HEAD}{{\"id\": \"t\", \"op\": \"mass\", \"vertices\": [[0,0,0],[1,0,0],[0,1,0],[0,0,1]]}}, {{\"id\": \"f\", \"op\": \"hull\", \"points\": [[0,0,0],[1,0,0],[0,1,0]]}}, {{\"id\": \"big\", \"op\": \"hull\", \"points\": [[0,0,0],[1e300,0,0],[0,1e300,0],[0,0,1e300]]}}]}}"),
    )
    .unwrap();
    let o = run(&["eval", input.to_str().unwrap()]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["format"], "polyoracle-results/1");
    assert_eq!(v["results"][0]["polyhedron"]["volume"]["exact"], "1/6");
    assert_eq!(v["results"][1]["status"], "degenerate");
    // The volume 1e900/6 has no f64: status error with a message, no block.
    assert_eq!(v["results"][2]["status"], "error");
    assert!(
        v["results"][2]["error"]
            .as_str()
            .unwrap()
            .contains("overflows")
    );
    assert!(v["results"][2].get("polyhedron").is_none());
    let out = dir.join("r.json");
    let o = run(&["eval", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(o.status.success() && o.stdout.is_empty());
    assert_eq!(
        std::fs::read(&out).unwrap(),
        run(&["eval", input.to_str().unwrap()]).stdout
    );
    // No temporary file is left behind.
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 2, "{left:?}");
}

/// Every subcommand `polyoracle --help` lists has `--help` (ending with the exit statuses) and
/// `--version`.
#[test]
fn every_subcommand_has_help() {
    let top = String::from_utf8(run(&["--help"]).stdout).unwrap();
    let subs: Vec<&str> = top
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|s| *s != "help")
        .collect();
    assert!(subs.len() >= 14, "{top}");
    for sub in subs {
        let o = run(&[sub, "--help"]);
        assert!(o.status.success(), "{sub} --help");
        let help = String::from_utf8(o.stdout).unwrap();
        assert!(help.contains("Usage"), "{sub}");
        assert!(
            help.contains("Exit status: 0 done") && help.contains("130 interrupted"),
            "{sub} --help does not list the exit statuses"
        );
        let o = run(&[sub, "--version"]);
        assert!(o.status.success(), "{sub} --version");
        let v = String::from_utf8(o.stdout).unwrap();
        assert!(
            v.starts_with(&format!("polyoracle-{sub} ")),
            "{sub} --version: {v}"
        );
    }
}

#[test]
fn golden_check_reports_a_stale_file() {
    let dir = scratch("golden");
    std::fs::create_dir_all(dir.join("cases")).unwrap();
    std::fs::write(
        dir.join("cases/a.json"),
        format!("{HEAD}{{\"id\": \"t\", \"op\": \"hull\", \"points\": [[0,0,0],[1,0,0],[0,1,0],[0,0,1]]}}]}}"),
    )
    .unwrap();
    let d = dir.to_str().unwrap();
    assert_eq!(
        run(&["golden", "--dir", d, "--check"]).status.code(),
        Some(1)
    );
    let o = run(&["golden", "--dir", d]);
    assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).contains("new"));
    let o = run(&["golden", "--dir", d, "--check"]);
    assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).contains("unchanged"));
    std::fs::write(dir.join("exact/a.json"), "{}").unwrap();
    assert_eq!(
        run(&["golden", "--dir", d, "--check"]).status.code(),
        Some(1)
    );
}

#[test]
fn grain_and_voronoi_ops_through_the_cli() {
    let dir = scratch("grain");
    let input = dir.join("cases.json");
    std::fs::write(
        &input,
        format!("{HEAD}{{\"id\": \"g\", \"op\": \"grain\", \"seed\": 3, \"params\": {{\"l_min\": \"3/2\", \"max_rejections\": 100}}}}, {{\"id\": \"v\", \"op\": \"voronoi_cell\", \"nuclei\": [[1,1,1],[1,1,1]], \"index\": 1, \"box\": [[0,0,0],[2,2,2]]}}]}}"),
    )
    .unwrap();
    let o = run(&["eval", input.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["results"][0]["status"], "ok");
    assert!(v["results"][0]["generator"]["nuclei"].as_u64().unwrap() > 1);
    // Centred up to the rounding of the translation (half an ulp of a coordinate of order 1).
    for c in v["results"][0]["polyhedron"]["centroid"]["f64"]
        .as_array()
        .unwrap()
    {
        assert!(c.as_f64().unwrap().abs() < 1e-15, "{c}");
    }
    assert_eq!(v["results"][1]["status"], "error");
    assert_eq!(
        v["results"][1]["error"],
        "nuclei 1 and 0 coincide: the cell is undefined"
    );
    for (text, expect) in [
        (
            format!("{HEAD}{{\"id\": \"g\", \"op\": \"grain\", \"seed\": -1}}]}}"),
            "case g: field seed",
        ),
        (
            format!(
                "{HEAD}{{\"id\": \"g\", \"op\": \"grain\", \"seed\": 1, \"params\": {{\"l_min\": 0}}}}]}}"
            ),
            "case g: field params.l_min",
        ),
        (
            format!(
                "{HEAD}{{\"id\": \"v\", \"op\": \"voronoi_cell\", \"nuclei\": [[0,0,0]], \"index\": 1, \"box\": [[0,0,0],[1,1,1]]}}]}}"
            ),
            "case v: field index",
        ),
        (
            format!(
                "{HEAD}{{\"id\": \"v\", \"op\": \"voronoi_cell\", \"nuclei\": [[0,0,0]], \"index\": 0, \"box\": [[0,0,0],[1,0,1]]}}]}}"
            ),
            "case v: field box[1][1]",
        ),
    ] {
        std::fs::write(&input, &text).unwrap();
        let o = run(&["eval", input.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{text}");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(expect),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
}

/// `grains`: the library is reproducible byte for byte, grain i is the `grain` op with seed
/// SplitMix64(seed) output i and the header's parameters, `--stats` writes its files, and bad
/// arguments exit 2 naming the option without touching an existing file.
#[test]
fn grains_library_is_reproducible_and_matches_the_grain_op() {
    use serde_json::Value;
    let dir = scratch("grains");
    let lib = dir.join("lib.json");
    let args = |out: &std::path::Path| {
        vec![
            "grains".to_string(),
            "--count".into(),
            "3".into(),
            "--seed".into(),
            "11".into(),
            "--aspect".into(),
            "1:0.8:0.6".into(),
            "--quiet".into(),
            "--stats".into(),
            "-o".into(),
            out.display().to_string(),
        ]
    };
    let o = bin().args(args(&lib)).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let again = dir.join("again.json");
    let o = bin().args(args(&again)).output().unwrap();
    assert!(o.status.success());
    let text = std::fs::read_to_string(&lib).unwrap();
    assert_eq!(
        text,
        std::fs::read_to_string(&again).unwrap(),
        "not reproducible"
    );
    for f in ["stats.md", "stats.json", "histograms.png"] {
        assert!(dir.join("lib.stats").join(f).exists(), "{f} missing");
    }
    let doc: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(doc["format"], "polyoracle-grains/1");
    let params = &doc["library"]["params"];
    assert_eq!(params["grading"], serde_json::json!(["3/80", "1/20"]));
    assert_eq!(params["scale"], serde_json::json!(["1/1", "4/5", "3/5"]));
    let grains = doc["grains"].as_array().unwrap();
    assert_eq!(grains.len(), 3);
    // Grain 1 again through the grain op.
    let g = &grains[1];
    let case = serde_json::json!({"format": "polyoracle-cases/1", "cases": [
        {"id": "again", "op": "grain", "seed": g["seed"], "params": params}]});
    let cases = dir.join("case.json");
    std::fs::write(&cases, case.to_string()).unwrap();
    let o = run(&["eval", cases.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(r["results"][0]["polyhedron"], g["polyhedron"]);
    assert_eq!(r["results"][0]["generator"], g["generator"]);
    // Bad arguments.
    std::fs::write(&lib, "previous").unwrap();
    for (bad, what) in [
        (&["--grading", "50:37.5"][..], "--grading"),
        (&["--grading", "abc"], "--grading"),
        (&["--aspect", "1:0:1"], "--aspect"),
        (&["--aspect", "1:1"], "--aspect"),
        (&["--l-min=-1"], "--l-min"),
    ] {
        let o = bin()
            .args([
                "grains",
                "--count",
                "2",
                "--quiet",
                "-o",
                lib.to_str().unwrap(),
            ])
            .args(bad)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{bad:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(what) && err.lines().count() == 1,
            "{bad:?}: {err}"
        );
    }
    assert_eq!(std::fs::read_to_string(&lib).unwrap(), "previous");
}

/// `grain-stats` reads a vertex file (another generator's f64 grains) and names the grain and
/// field of a bad one.
#[test]
fn grain_stats_reads_vertex_files_and_names_bad_grains() {
    let dir = scratch("gstats");
    let good = dir.join("v.json");
    std::fs::write(
        &good,
        r#"{"format": "polyoracle-grain-vertices/1", "grains": [
            {"index": 0, "vertices": [[0,0,0],[0.01,0,0],[0,0.02,0],[0,0,0.03],[0.01,0.02,0.03]]}]}"#,
    )
    .unwrap();
    let out = dir.join("out");
    let o = run(&[
        "grain-stats",
        good.to_str().unwrap(),
        "--labels",
        "box",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("box (n = 1)"));
    assert!(out.join("histograms.png").exists());
    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        r#"{"format": "polyoracle-grain-vertices/1", "grains": [
            {"vertices": [[0,0,0],[1,0,0],[0,1,0],[0,0,1]]},
            {"vertices": [[0,0,0],[1,0,0],[0,1,0],[1,1,0]]}]}"#,
    )
    .unwrap();
    let o = run(&[
        "grain-stats",
        bad.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("grain 1: field vertices") && err.contains("flat"),
        "{err}"
    );
}

#[test]
fn picture_draws_scenes_and_refuses_bad_arguments() {
    let dir = scratch("picture");
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/scenes/drop.json");
    for (extra, name) in [
        (vec![], "view.png"),
        (vec!["--section", "0"], "section.png"),
    ] {
        let png = dir.join(name);
        let mut args = vec!["picture", scene, scene, "--titles", "a,b", "-o"];
        args.push(png.to_str().unwrap());
        args.extend(extra);
        let o = run(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let bytes = std::fs::read(&png).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{name} is not a PNG");
    }
    // Bad arguments: exit 2, one line naming the option; an existing picture is kept.
    let keep = dir.join("view.png");
    let before = std::fs::read(&keep).unwrap();
    for (args, field) in [
        (vec!["--eye", "0,0,0"], "--eye"),
        (vec!["--titles", "only-one"], "--titles"),
        (vec!["--section", "abc"], "--section"),
    ] {
        let mut all = vec!["picture", scene, scene, "-o", keep.to_str().unwrap()];
        all.extend(args);
        let o = run(&all);
        assert_eq!(o.status.code(), Some(2), "{field}");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(field),
            "{field}"
        );
    }
    // A plane that cuts nothing: exit 1, and the old picture is still there, whole.
    let o = run(&[
        "picture",
        scene,
        "--section",
        "5",
        "-o",
        keep.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(std::fs::read(&keep).unwrap(), before);
}

/// `plot`: columns of CSV files in one PNG, scaled and labelled; bad arguments exit 2 with one
/// line naming the option, file or column, and an existing picture is kept whole.
#[test]
fn plot_draws_columns_and_refuses_bad_arguments() {
    let dir = scratch("plot");
    let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
    std::fs::write(
        &a,
        "step,displacement,applied_force\n0,0,0\n1,0.001,2e5\n2,0.004,1e6\n",
    )
    .unwrap();
    std::fs::write(&b, "step,displacement,applied_force\n0,0,0\n1,0.003,4e5\n").unwrap();
    let png = dir.join("load.png");
    let (sa, sb, sp) = (
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        png.to_str().unwrap(),
    );
    let base = [
        "plot",
        sa,
        sb,
        "--x",
        "displacement",
        "--y",
        "applied_force",
        "-o",
        sp,
    ];
    let o = run(&base);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let plain = std::fs::read(&png).unwrap();
    assert_eq!(&plain[1..4], b"PNG");
    let mut scaled_args = base.to_vec();
    scaled_args.extend([
        "--x-scale",
        "1e3",
        "--y-scale",
        "1e-3",
        "--x-label",
        "displacement (mm)",
        "--y-label",
        "applied load (kN)",
        "--labels",
        "first,second",
        "--title",
        "load",
    ]);
    let o = run(&scaled_args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let scaled = std::fs::read(&png).unwrap();
    assert_eq!(&scaled[1..4], b"PNG");
    assert_ne!(scaled, plain, "the scales and labels changed nothing");
    std::fs::write(
        dir.join("c.csv"),
        "step,displacement,applied_force\n0,0,x\n",
    )
    .unwrap();
    let sc = dir.join("c.csv");
    for (extra, files, field) in [
        (vec!["--x-scale", "0"], vec![sa], "--x-scale"),
        (vec!["--y-scale", "nan"], vec![sa], "--y-scale"),
        (vec!["--y-scale", "inf"], vec![sa], "--y-scale"),
        (vec!["--labels", "one"], vec![sa, sb], "--labels"),
        (vec!["--where", "step"], vec![sa], "--where"),
        (vec!["--where", "nope=1"], vec![sa], "no column \"nope\""),
        (
            vec![],
            vec![sc.to_str().unwrap()],
            "row 2: column \"applied_force\"",
        ),
    ] {
        let mut all = vec!["plot"];
        all.extend(files);
        all.extend(["--x", "displacement", "--y", "applied_force", "-o", sp]);
        all.extend(extra);
        let o = run(&all);
        assert_eq!(o.status.code(), Some(2), "{field}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(field), "{err} lacks {field}");
        assert_eq!(
            std::fs::read(&png).unwrap(),
            scaled,
            "{field}: the picture changed"
        );
    }
    // A negative scale is a scale: the plot is drawn mirrored.
    let mut mirrored = base.to_vec();
    mirrored.extend(["--y-scale", "-1"]);
    assert!(run(&mirrored).status.success());
}

/// Off a terminal (stderr is a pipe here) a run writes plain progress lines at the interval of
/// `POLYORACLE_PROGRESS_SECONDS`, with the stage, the count, the rate and the ETA, and a last
/// line; `--quiet` and an interval of 0 write none; the result files are the same bytes.
#[test]
fn progress_lines_in_a_log() {
    let dir = scratch("progress");
    let scene = dir.join("scene.json");
    std::fs::write(
        &scene,
        r#"{"format": "polyoracle-scene/1", "name": "fall", "dt": 1e-4, "steps": 3000,
            "gravity": [0, 0, -9.81],
            "materials": [{"name": "m", "density": 2600, "k_n": 1e9}],
            "bodies": [{"name": "b", "material": "m", "shape": {"box": [[0, 0, 0], [1, 1, 1]]}}]}"#,
    )
    .unwrap();
    let go = |out: &str, seconds: &str, quiet: bool| {
        let mut c = bin();
        c.env("POLYORACLE_PROGRESS_SECONDS", seconds)
            .args(["run", scene.to_str().unwrap(), "-o"])
            .arg(dir.join(out));
        if quiet {
            c.arg("--quiet");
        }
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stderr).unwrap()
    };
    let log = go("logged", "0.001", false);
    let lines: Vec<&str> = log
        .lines()
        .filter(|l| l.starts_with("progress: "))
        .collect();
    assert!(lines.len() >= 2, "{log}");
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("progress: run fall: step ")
                && l.contains("/3000 (")
                && l.contains("t = ")
                && l.contains(" elapsed")),
        "{log}"
    );
    assert!(
        lines
            .last()
            .unwrap()
            .starts_with("progress: run fall: done, step 3000/3000 in "),
        "{log}"
    );
    for (out, seconds, quiet) in [("quiet", "0.001", true), ("off", "0", false)] {
        let log = go(out, seconds, quiet);
        assert!(!log.contains("progress: "), "{out}: {log}");
        assert_eq!(
            std::fs::read(dir.join(out).join("series.csv")).unwrap(),
            std::fs::read(dir.join("logged/series.csv")).unwrap()
        );
    }
}
