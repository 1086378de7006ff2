//! `polyoracle place` (src/scenario/placement.rs): the sequential random placement is
//! byte-reproducible from the seed; no two placed grains overlap or touch and none touches the
//! container (checked here independently: the exact `contact` over all pairs, and every vertex
//! strictly inside the cylinder in exact rationals); the staves are make_scene.py's; a cylinder
//! too small skips grains and says so; bad arguments exit 2 with one line naming the argument.

use polyoracle::dem::parse_scene;
use polyoracle::exact::{Point, Precision};
use polyoracle::exact::{parse_json_number, parse_rational_string};
use polyoracle::{ContactOutcome, ConvexPolyhedron, contact};
use rug::Rational;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("polyoracle-place-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_polyoracle"))
        .args(args)
        .output()
        .unwrap()
}

fn library(dir: &Path, count: u32) -> PathBuf {
    let lib = dir.join("lib.json");
    let out = run(&[
        "grains",
        "--count",
        &count.to_string(),
        "--seed",
        "5",
        "--quiet",
        "-o",
        lib.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    lib
}

fn place(lib: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "place",
        "--library",
        lib.to_str().unwrap(),
        "--quiet",
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    run(&args)
}

fn exact(v: &Value) -> Rational {
    match v {
        Value::String(s) => parse_rational_string(s).unwrap(),
        Value::Number(n) => parse_json_number(&n.to_string()).unwrap(),
        _ => panic!("not a number: {v}"),
    }
}

/// A body's exact world vertices (shape vertices plus offset).
fn world_vertices(body: &Value) -> Vec<[Rational; 3]> {
    let shape = &body["shape"];
    let off: [Rational; 3] = match shape.get("offset") {
        Some(o) => std::array::from_fn(|k| exact(&o[k])),
        None => Default::default(),
    };
    shape["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| std::array::from_fn(|k| exact(&p[k]) + &off[k]))
        .collect()
}

fn hull(v: &[[Rational; 3]]) -> ConvexPolyhedron {
    ConvexPolyhedron::from_points(&v.iter().map(Point::from_rationals).collect::<Vec<_>>()).unwrap()
}

#[test]
fn placement_is_reproducible_without_contact_and_inside_the_cylinder() {
    let dir = scratch("ok");
    let lib = library(&dir, 8);
    let (a, b) = (dir.join("a.json"), dir.join("b.json"));
    let args = [
        "--count",
        "8",
        "--seed",
        "11",
        "--diameter",
        "0.2",
        "--height",
        "0.12",
    ];
    for out in [&a, &b] {
        let o = place(&lib, out, &args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let text = std::fs::read_to_string(&a).unwrap();
    assert_eq!(
        text,
        std::fs::read_to_string(&b).unwrap(),
        "not reproducible"
    );
    let doc: Value = serde_json::from_str(&text).unwrap();
    parse_scene(&doc).expect("the engine reads the scene");
    assert_eq!(doc["gravity"], serde_json::json!([0, 0, -49.05]));
    let bodies = doc["bodies"].as_array().unwrap();
    let (container, grains): (Vec<&Value>, Vec<&Value>) =
        bodies.iter().partition(|b| b["material"] == "steel");
    assert_eq!(container.len(), 25, "floor and 24 staves");
    assert!(
        grains.len() >= 6,
        "only {} of 8 grains placed",
        grains.len()
    );
    assert_eq!(doc["placement"]["placed"], grains.len());
    // Every vertex strictly inside the open cylinder, exactly.
    let r = Rational::from_f64(0.2 / 2.0).unwrap();
    let top = Rational::from_f64(0.12).unwrap();
    let shapes: Vec<ConvexPolyhedron> = grains
        .iter()
        .map(|g| {
            let v = world_vertices(g);
            for [x, y, z] in &v {
                assert!(Rational::from(x * x) + Rational::from(y * y) < Rational::from(&r * &r));
                assert!(*z > 0 && *z < top);
            }
            hull(&v)
        })
        .collect();
    // No contact at all: every pair of grains, and every grain with every container body.
    let walls: Vec<ConvexPolyhedron> = container.iter().map(|b| hull(&world_vertices(b))).collect();
    let separated = |p: &ConvexPolyhedron, q: &ConvexPolyhedron| {
        matches!(
            contact(p, q, None, Precision::default()).unwrap().outcome,
            ContactOutcome::Separated(_)
        )
    };
    for (i, p) in shapes.iter().enumerate() {
        for q in &shapes[i + 1..] {
            assert!(separated(p, q), "grains in contact");
        }
        for w in &walls {
            assert!(separated(p, w), "a grain touches the container");
        }
    }
    // The staves are exactly make_scene.py's (its `cylinder`, the same f64 inputs).
    let script = "import json, sys; sys.path.insert(0, 'scripts/scenes'); import make_scene; \
                  print(json.dumps(make_scene.cylinder(0.2, 24, 0.12)))";
    let py = Command::new("python3")
        .args(["-c", script])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("python3");
    assert!(
        py.status.success(),
        "{}",
        String::from_utf8_lossy(&py.stderr)
    );
    let theirs: Value = serde_json::from_slice(&py.stdout).unwrap();
    let theirs = theirs.as_array().unwrap();
    assert_eq!(theirs.len(), container.len());
    for (t, o) in theirs.iter().zip(&container) {
        assert_eq!(t["name"], o["name"]);
        assert_eq!(world_vertices(t), world_vertices(o), "{}", t["name"]);
    }
}

#[test]
fn a_small_cylinder_skips_grains_and_says_so() {
    let dir = scratch("small");
    let lib = library(&dir, 6);
    let out = dir.join("s.json");
    let args = [
        "--count",
        "6",
        "--diameter",
        "0.09",
        "--height",
        "0.06",
        "--max-tries",
        "30",
    ];
    let o = place(&lib, &out, &args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let said = String::from_utf8_lossy(&o.stdout);
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let skipped = doc["placement"]["skipped"].as_array().unwrap().len();
    assert!(skipped > 0, "nothing skipped: {said}");
    assert!(said.contains(&format!("{skipped} skipped")), "{said}");
    assert_eq!(
        doc["placement"]["placed"].as_u64().unwrap() as usize + skipped,
        6
    );
}

#[test]
fn bad_arguments_exit_2_with_one_line_naming_the_argument() {
    let dir = scratch("bad");
    let lib = library(&dir, 2);
    let out = dir.join("never.json");
    let missing = dir.join("missing.json");
    let cases: [(&Path, &[&str], &str); 7] = [
        (&missing, &["--count", "1"], "--library"),
        (&lib, &["--count", "3"], "--count"),
        (&lib, &["--count", "0"], "--count"),
        (&lib, &["--count", "1", "--diameter", "0"], "--diameter"),
        (&lib, &["--count", "1", "--height", "-1"], "--height"),
        (&lib, &["--count", "1", "--floor", "-0.5"], "--floor"),
        (&lib, &["--count", "1", "--max-tries", "0"], "--max-tries"),
    ];
    for (l, args, name) in cases {
        let o = place(l, &out, args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(name), "{args:?}: {err}");
        assert!(!out.exists());
    }
}
