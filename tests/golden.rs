//! Golden files: `golden/exact` is what the code produces for `golden/cases`, every produced
//! polyhedron passes `validate()`, and `golden/exact` agrees with the CGAL oracle's `golden/cgal`
//! value for value (exact strings, f64 bits, face loops up to rotation).
//!
//! `golden/cgal` is regenerated from the CGAL program by `scripts/test` before this test runs,
//! which fails if it differs from what is checked in. A missing CGAL file fails this test: the
//! comparison is never skipped.

use polyoracle::exact::Precision;
use polyoracle::io::{compute, evaluate_all, parse_cases, results_text};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("golden")
}

fn case_files() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(golden_dir().join("cases"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    v.sort();
    v
}

fn read_json(p: &Path) -> Value {
    let text = std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn there_are_at_least_200_cases_outside_the_benchmarks() {
    let mut n = 0;
    for f in case_files() {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        if name == "bench.json" || name == "demo.json" {
            continue;
        }
        let cases = parse_cases(&std::fs::read_to_string(&f).unwrap()).unwrap();
        n += cases.len();
    }
    assert!(n >= 200, "only {n} golden cases");
}

#[test]
fn exact_results_are_what_the_code_produces_and_validate() {
    for f in case_files() {
        let cases = parse_cases(&std::fs::read_to_string(&f).unwrap()).unwrap();
        for c in &cases {
            if let Ok(pieces) = compute(c) {
                for (key, p) in pieces {
                    if let Some(p) = p {
                        p.validate()
                            .unwrap_or_else(|e| panic!("{} {}: {key}: {e}", f.display(), c.id));
                    }
                }
            }
        }
        let results: Vec<Value> = evaluate_all(&cases, Precision::default())
            .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let expected = golden_dir().join("exact").join(f.file_name().unwrap());
        let on_disk = std::fs::read_to_string(&expected)
            .unwrap_or_else(|e| panic!("{}: {e} (run `polyoracle golden`)", expected.display()));
        assert!(
            on_disk == results_text(&results),
            "{} is stale: run `cargo run --release -- golden` and review the diff",
            expected.display()
        );
    }
}

fn f64_bits(v: &Value) -> u64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("not a number: {v}"))
        .to_bits()
}

/// Compares two JSON values where numbers must be equal as f64 bit patterns.
fn same_numbers(a: &Value, b: &Value, at: &str) {
    match (a, b) {
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}: lengths differ");
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                same_numbers(p, q, &format!("{at}[{i}]"));
            }
        }
        (Value::Number(_), Value::Number(_)) => {
            assert_eq!(f64_bits(a), f64_bits(b), "{at}: {a} vs {b}")
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

/// A face's loop rotated to start at its smallest index.
fn canonical_loop(l: &Value) -> Vec<u64> {
    let mut v: Vec<u64> = l
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap())
        .collect();
    if let Some(k) = (0..v.len()).min_by_key(|&i| v[i]) {
        v.rotate_left(k);
    }
    v
}

fn compare_block(ours: &Value, cgal: &Value, at: &str) {
    if ours.is_null() || cgal.is_null() {
        assert_eq!(
            ours.is_null(),
            cgal.is_null(),
            "{at}: one piece is empty, the other not"
        );
        return;
    }
    for key in ["vertices"] {
        let (a, b) = (ours[key].as_array().unwrap(), cgal[key].as_array().unwrap());
        assert_eq!(a.len(), b.len(), "{at}: vertex counts differ");
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            assert_eq!(x["exact"], y["exact"], "{at}: vertex {i}");
            same_numbers(&x["f64"], &y["f64"], &format!("{at}: vertex {i} f64"));
        }
    }
    let faces = |v: &Value| -> BTreeMap<Vec<u64>, (Value, Value)> {
        v["faces"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| {
                let origin = f.get("origin").cloned().unwrap_or(Value::Null);
                (canonical_loop(&f["loop"]), (f["plane"].clone(), origin))
            })
            .collect()
    };
    assert_eq!(faces(ours), faces(cgal), "{at}: faces differ");
    // Contact intersections carry no inertia.
    let keys: &[&str] = if ours.get("inertia").is_some() {
        &["volume", "centroid", "inertia"]
    } else {
        &["volume", "centroid"]
    };
    for &key in keys {
        assert_eq!(ours[key]["exact"], cgal[key]["exact"], "{at}: {key} exact");
        same_numbers(
            &ours[key]["f64"],
            &cgal[key]["f64"],
            &format!("{at}: {key} f64"),
        );
    }
}

/// Compares values holding `{"exact", "f64"}` points: exact strings equal, f64 bits equal.
fn compare_points(a: &Value, b: &Value, at: &str) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) if x.contains_key("exact") => {
            assert_eq!(x["exact"], y["exact"], "{at}: exact");
            same_numbers(&x["f64"], &y["f64"], &format!("{at}: f64"));
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(x.len(), y.len(), "{at}: keys differ");
            for (k, v) in x {
                compare_points(v, &y[k], &format!("{at}.{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}: lengths differ");
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                compare_points(p, q, &format!("{at}[{i}]"));
            }
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

#[test]
fn exact_results_agree_with_cgal() {
    let mut compared = 0;
    for f in case_files() {
        let name = f.file_name().unwrap();
        let ours = read_json(&golden_dir().join("exact").join(name));
        let cgal_path = golden_dir().join("cgal").join(name);
        assert!(
            cgal_path.exists(),
            "{} missing: run scripts/cgal/run",
            cgal_path.display()
        );
        let cgal = read_json(&cgal_path);
        assert_eq!(cgal["format"], "polyoracle-results/1");
        let (a, b) = (
            ours["results"].as_array().unwrap(),
            cgal["results"].as_array().unwrap(),
        );
        assert_eq!(
            a.len(),
            b.len(),
            "{}: result counts differ",
            name.to_string_lossy()
        );
        for (x, y) in a.iter().zip(b) {
            let at = format!("{} {}", name.to_string_lossy(), x["id"]);
            assert_eq!(x["id"], y["id"], "{at}: ids differ");
            assert_eq!(x["op"], y["op"], "{at}: ops differ");
            assert_eq!(x["status"], y["status"], "{at}: statuses differ");
            for key in ["polyhedron", "below", "above", "intersection"] {
                assert_eq!(
                    x.get(key).is_some(),
                    y.get(key).is_some(),
                    "{at}: {key} present in one only"
                );
                if let (Some(p), Some(q)) = (x.get(key), y.get(key)) {
                    compare_block(p, q, &format!("{at} {key}"));
                }
            }
            // Split: the four pieces (CGAL's two levels of clips, scripts/cgal/split_cases.py).
            assert_eq!(
                x.get("pieces").is_some(),
                y.get("pieces").is_some(),
                "{at}: pieces present in one only"
            );
            if let (Some(p), Some(q)) = (x.get("pieces"), y.get("pieces")) {
                let (p, q) = (p.as_array().unwrap(), q.as_array().unwrap());
                assert!(p.len() == 4 || p.len() == 2, "{at}: pieces");
                assert_eq!(q.len(), p.len(), "{at}: CGAL pieces");
                for (k, (a, b)) in p.iter().zip(q).enumerate() {
                    compare_block(a, b, &format!("{at} pieces[{k}]"));
                }
            }
            // Contact: the touching set and the contact point.
            for key in ["touching", "contact_point"] {
                assert_eq!(
                    x.get(key).is_some(),
                    y.get(key).is_some(),
                    "{at}: {key} present in one only"
                );
                if let (Some(p), Some(q)) = (x.get(key), y.get(key)) {
                    compare_points(p, q, &format!("{at} {key}"));
                }
            }
            compared += 1;
        }
    }
    assert!(compared >= 200, "only {compared} cases compared with CGAL");
}

/// The Voronoi cells of every nucleus of a set tile the box: for each complete set in
/// `golden/cases/voronoi.json` (cases whose note says `tile set NAME of N`), the exact cell volumes
/// of `golden/exact/voronoi.json` sum to the box volume exactly.
#[test]
fn voronoi_cells_of_a_set_tile_the_box() {
    use rug::Rational;
    use std::collections::HashMap;
    let cases = read_json(&golden_dir().join("cases/voronoi.json"));
    let results = read_json(&golden_dir().join("exact/voronoi.json"));
    let volume_of: HashMap<&str, &str> = results["results"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["status"] == "ok")
        .map(|r| {
            (
                r["id"].as_str().unwrap(),
                r["polyhedron"]["volume"]["exact"].as_str().unwrap(),
            )
        })
        .collect();
    let number = |v: &Value| -> Rational {
        match v {
            Value::String(s) => polyoracle::exact::parse_rational_string(s).unwrap(),
            other => polyoracle::exact::parse_json_number(&other.to_string()).unwrap(),
        }
    };
    // set name -> (declared size, box volume, cases seen, volume sum)
    let mut sets: HashMap<String, (usize, Rational, usize, Rational)> = HashMap::new();
    for c in cases["cases"].as_array().unwrap() {
        let note = c["note"].as_str().unwrap_or("");
        let Some(rest) = note.split("tile set ").nth(1) else {
            continue;
        };
        let mut words = rest.split_whitespace();
        let name = words.next().unwrap().to_string();
        assert_eq!(words.next(), Some("of"), "{note}");
        let n: usize = words
            .next()
            .unwrap()
            .trim_end_matches([',', ';', '.', ':'])
            .parse()
            .unwrap();
        let bx = &c["box"];
        let mut box_volume = Rational::from(1);
        for k in 0..3 {
            box_volume *= number(&bx[1][k]) - number(&bx[0][k]);
        }
        let id = c["id"].as_str().unwrap();
        let v = volume_of
            .get(id)
            .map(|s| polyoracle::exact::parse_rational_string(s).unwrap())
            .unwrap_or_default();
        let e = sets
            .entry(name)
            .or_insert((n, box_volume.clone(), 0, Rational::new()));
        assert_eq!(e.1, box_volume, "{id}: one set, one box");
        e.2 += 1;
        e.3 += v;
    }
    assert!(
        sets.len() >= 3,
        "only {} complete tile sets in voronoi.json",
        sets.len()
    );
    for (name, (n, box_volume, seen, sum)) in &sets {
        assert_eq!(seen, n, "tile set {name}: {seen} of {n} cells present");
        assert_eq!(
            sum, box_volume,
            "tile set {name}: cell volumes do not sum to the box volume"
        );
    }
}

/// The golden grains against what follows from the generator's definition (src/geometry/grain.rs)
/// without running it: graded sieve sizes lie in the interval, exactly, and within 2^-31 relative
/// of the drawn target; the residual centroid is within half an ulp of the translation applied;
/// the sieve widths are ascending with the size in the middle; a grain of one nucleus is the whole
/// 5 x 5 x 5 volume: a cube of 8 vertices and 6 faces whose volume is 125 times the product of the
/// per-axis scales and the cube of the size factor.
#[test]
fn golden_grains_keep_the_generator_contract() {
    use rug::Rational;
    let q = |v: &Value| -> Rational {
        polyoracle::exact::parse_rational_string(v.as_str().unwrap()).unwrap()
    };
    let num = |v: &Value| -> Rational {
        match v {
            Value::String(_) => q(v),
            _ => polyoracle::exact::parse_json_number(&v.to_string()).unwrap(),
        }
    };
    let cases = read_json(&golden_dir().join("cases/grain.json"));
    let results = read_json(&golden_dir().join("exact/grain.json"));
    let cases = cases["cases"].as_array().unwrap();
    let results = results["results"].as_array().unwrap();
    assert!(results.len() >= 50, "only {} grain cases", results.len());
    let (mut graded, mut cubes) = (0, 0);
    for (c, r) in cases.iter().zip(results) {
        let id = c["id"].as_str().unwrap();
        assert_eq!(r["id"], c["id"]);
        assert_eq!(r["status"], "ok", "{id}");
        let p = &r["polyhedron"];
        let g = &r["generator"];
        let params = c.get("params").cloned().unwrap_or(Value::Null);
        let t = q(&g["size_factor"]["exact"]);
        let size = q(&g["sieve"]["size"]["exact"]);
        let w: Vec<Rational> = g["sieve"]["widths"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| q(&x["exact"]))
            .collect();
        assert!(w[0] <= w[1] && w[1] <= w[2] && w[1] == size, "{id}: widths");
        if let Some(gr) = params.get("grading") {
            let (lo, hi) = (num(&gr[0]), num(&gr[1]));
            assert!(
                lo <= size && size <= hi,
                "{id}: sieve size outside the grading"
            );
            let d = q(&g["target_sieve_size"]["exact"]);
            let rel = Rational::from(&size - &d).abs() / &d;
            assert!(
                rel <= Rational::from((1, 1u64 << 31)),
                "{id}: far from the target"
            );
            graded += 1;
        } else {
            assert!(g["target_sieve_size"].is_null(), "{id}");
            assert_eq!(t, 1, "{id}: size factor without grading");
        }
        for k in 0..3 {
            let x = g["offset"][k].as_f64().unwrap().abs();
            let half_ulp = Rational::from_f64(x.next_up() - x).unwrap() / 2u32;
            let ck = q(&p["centroid"]["exact"][k]);
            assert!(
                ck.abs() <= half_ulp,
                "{id}: centroid[{k}] not within half an ulp"
            );
        }
        let single = params.get("max_nuclei").and_then(Value::as_u64) == Some(1)
            || params.get("max_rejections").and_then(Value::as_u64) == Some(0);
        if single {
            let scale: Rational = match params.get("scale") {
                Some(s) => (0..3).map(|k| num(&s[k])).product(),
                None => Rational::from(1),
            };
            let want = Rational::from(125) * scale * Rational::from(&t * &t) * &t;
            assert_eq!(
                q(&p["volume"]["exact"]),
                want,
                "{id}: volume of the whole box"
            );
            assert_eq!(p["vertices"].as_array().unwrap().len(), 8, "{id}");
            assert_eq!(p["faces"].as_array().unwrap().len(), 6, "{id}");
            cubes += 1;
        }
    }
    assert!(
        graded >= 35 && cubes >= 3,
        "graded {graded}, single-nucleus {cubes}"
    );
}

fn exact_rational(v: &Value) -> rug::Rational {
    polyoracle::exact::parse_rational_string(v.as_str().unwrap()).unwrap()
}

/// The golden splits against what follows from the definitions without the eigen-solver: the
/// decision (and, for `tau_max`, the test that split: the note's "mode:") is the one
/// `scripts/gen_cases.py --check` derived exactly (the note's "expect:"), the reported values
/// are certified, the directions are eigenvectors of the exact stress, the planes contain the
/// rounded centroid and have the normals of the definition, each cut's bounding planes lie
/// gap/2 (1 +- 2^-52) from it along its unit normal, the pieces' exact volumes and first moments
/// plus those of the removed slabs sum exactly to the grain's, and CGAL's pieces (two levels of
/// clips by the recorded planes) are the same blocks.
#[test]
fn golden_splits_add_up_and_agree_with_cgal() {
    use polyoracle::ConvexPolyhedron;
    use polyoracle::exact::{Plane, Point};
    use polyoracle::io::Op;
    use rug::{Integer, Rational};
    let text = std::fs::read_to_string(golden_dir().join("cases/split.json")).unwrap();
    let cases = parse_cases(&text).unwrap();
    let raw = read_json(&golden_dir().join("cases/split.json"));
    let results = read_json(&golden_dir().join("exact/split.json"));
    let cgal = read_json(&golden_dir().join("cgal/split.json"));
    let results = results["results"].as_array().unwrap();
    let cgal = cgal["results"].as_array().unwrap();
    assert!(cases.len() >= 200, "only {} split cases", cases.len());
    assert_eq!(results.len(), cases.len());
    assert_eq!(cgal.len(), cases.len());
    let plane_of = |v: &Value| {
        let k: [Integer; 4] = std::array::from_fn(|i| v[i].as_str().unwrap().parse().unwrap());
        Plane::from_integers(k).unwrap()
    };
    let coefficients = |p: &Plane| p.coefficients().clone().map(Rational::from);
    let volume = |p: &Option<ConvexPolyhedron>| {
        p.as_ref()
            .map_or((Rational::new(), Default::default()), |p| {
                let (v, c) = p.volume_centroid();
                let m: [Rational; 3] = std::array::from_fn(|i| Rational::from(&v * &c[i]));
                (v, m)
            })
    };
    let (mut split, mut intact, mut repeated, mut gapped) = (0, 0, 0, 0);
    let (mut tau, mut shear, mut normal) = (0, 0, 0);
    for ((case, r), (rc, cg)) in cases
        .iter()
        .zip(results)
        .zip(raw["cases"].as_array().unwrap().iter().zip(cgal))
    {
        let id = case.id.as_str();
        assert_eq!(r["id"], id);
        assert_eq!(cg["id"], id);
        let note = rc["note"].as_str().unwrap();
        let expect = note.rsplit("expect: ").next().unwrap();
        let mode = note
            .split("; mode: ")
            .nth(1)
            .map(|m| m.split(';').next().unwrap());
        let Op::Split {
            vertices,
            splitting,
            ..
        } = &case.op
        else {
            panic!("{id}: not a split case")
        };
        let tau_max = splitting.criterion == polyoracle::geometry::split::Criterion::TauMax;
        if expect == "degenerate" {
            assert_eq!(r["status"], "degenerate", "{id}");
            continue;
        }
        assert_eq!(r["status"], "ok", "{id}");
        assert_eq!(r["split"], expect == "split", "{id}: decision");
        let mut reported = vec!["sigma_e"];
        if tau_max {
            tau += 1;
            reported.extend(["sigma_n", "f_n"]);
            assert_eq!(
                r["f_t"].is_null(),
                splitting.shear_strength.is_none(),
                "{id}"
            );
            assert_eq!(
                r["mode"].as_str(),
                mode.map(|m| m.split('-').next().unwrap()),
                "{id}: mode"
            );
            match mode {
                Some("shear") => shear += 1,
                Some(_) => normal += 1,
                None => {}
            }
        } else {
            assert!(mode.is_none() && r.get("mode").is_none(), "{id}");
        }
        if !r["f_t"].is_null() {
            reported.push("f_t");
        }
        for key in reported {
            assert_eq!(r[key]["correctly_rounded"], true, "{id}: {key}");
        }
        if r["principal"]["repeated"] != "none" {
            repeated += 1;
        }
        // The directions are unit eigenvectors of the exact stress (to f64 accuracy).
        let stress: Vec<Vec<f64>> = (0..3)
            .map(|i| {
                (0..3)
                    .map(|j| r["stress"]["f64"][i][j].as_f64().unwrap())
                    .collect()
            })
            .collect();
        let values: Vec<f64> = (0..3)
            .map(|k| r["principal"]["values"][k].as_f64().unwrap())
            .collect();
        let dirs: Vec<[f64; 3]> = (0..3)
            .map(|k| std::array::from_fn(|i| r["principal"]["directions"][k][i].as_f64().unwrap()))
            .collect();
        let big = values.iter().fold(0f64, |a, x| a.max(x.abs()));
        for (d, l) in dirs.iter().zip(&values) {
            for i in 0..3 {
                let sd: f64 = (0..3).map(|j| stress[i][j] * d[j]).sum();
                assert!(
                    (sd - l * d[i]).abs() <= 1e-12 * big,
                    "{id}: not an eigenvector"
                );
            }
        }
        let pts: Vec<Point> = vertices.iter().map(Point::from_rationals).collect();
        let grain = ConvexPolyhedron::from_points(&pts).unwrap();
        let (v, c) = grain.volume_centroid();
        assert_eq!(exact_rational(&r["grain"]["volume"]["exact"]), v, "{id}");
        // The planes pass through the correctly rounded f64 of the exact centroid and have the
        // normals of the definition.
        let centre = Point::from_rationals(
            &c.clone()
                .map(|x| rug::Rational::from_f64(polyoracle::exact::rational_to_f64(&x)).unwrap()),
        );
        let planes: Vec<Plane> = r["planes"]
            .as_array()
            .unwrap()
            .iter()
            .map(plane_of)
            .collect();
        let sum: [f64; 3] = std::array::from_fn(|i| dirs[0][i] + dirs[2][i]);
        let diff: [f64; 3] = std::array::from_fn(|i| dirs[0][i] - dirs[2][i]);
        let want: Vec<[f64; 3]> = match (tau_max, mode) {
            (false, _) => vec![sum, diff],
            (true, None) => vec![],
            (true, Some("shear")) => vec![sum],
            (true, Some("normal-I")) => vec![dirs[0]],
            (true, Some(_)) => vec![dirs[2]],
        };
        assert_eq!(planes.len(), want.len(), "{id}: planes");
        let len = |n: &[f64; 3]| n.iter().map(|x| x * x).sum::<f64>().sqrt();
        for (plane, w) in planes.iter().zip(&want) {
            assert_eq!(
                plane.value(&centre),
                0,
                "{id}: a plane misses the rounded centroid"
            );
            let n: [f64; 3] = std::array::from_fn(|i| plane.coefficients()[i].to_f64());
            let cos = (0..3).map(|i| n[i] * w[i]).sum::<f64>() / (len(&n) * len(w));
            assert!(
                cos > 1.0 - 1e-14,
                "{id}: a normal at cos {cos} to the definition's"
            );
        }
        // The bounding planes of each cut: parallel, gap/2 (1 +- 2^-52) from it along its unit
        // normal, on the documented sides.
        let gap = exact_rational(&r["gap"]["exact"]);
        assert_eq!(gap, splitting.gap, "{id}: gap");
        let cut_planes = r["cut_planes"].as_array().unwrap();
        assert_eq!(cut_planes.len(), planes.len(), "{id}: cut_planes");
        let mut cuts = Vec::new();
        for (plane, pair) in planes.iter().zip(cut_planes) {
            let (below, above) = (plane_of(&pair[0]), plane_of(&pair[1]));
            let kp = coefficients(plane);
            let nn: Rational = (0..3).map(|i| Rational::from(&kp[i] * &kp[i])).sum();
            let half = Rational::from(&gap / 2u32);
            for (b, sign) in [(&below, 1), (&above, -1)] {
                let kb = coefficients(b);
                let i = (0..3).find(|&i| kp[i] != 0).unwrap();
                let scale = Rational::from(&kb[i] / &kp[i]);
                assert!(scale > 0, "{id}: a bounding plane is reversed");
                for i in 0..3 {
                    assert_eq!(Rational::from(&kb[i] / &scale), kp[i], "{id}: not parallel");
                }
                let off = (Rational::from(&kb[3] / &scale) - &kp[3]) * sign;
                let want = Rational::from(&half * &half);
                let dist2 = Rational::from(&off * &off) / &nn;
                let tol = Rational::from((1, Integer::from(1) << 51u32));
                assert!(off >= 0, "{id}: a bounding plane on the wrong side");
                assert!(
                    Rational::from(&dist2 - &want).abs() <= want * tol,
                    "{id}: a bounding plane not gap/2 from the cut"
                );
            }
            cuts.push((below, above));
        }
        let Some(pieces) = r.get("pieces") else {
            assert_eq!(r["split"], false, "{id}");
            assert!(cg.get("pieces").is_none(), "{id}");
            intact += 1;
            continue;
        };
        let pieces = pieces.as_array().unwrap();
        assert_eq!(pieces.len(), 1 << cuts.len(), "{id}: pieces");
        let mut vs = Rational::new();
        let mut ms: [Rational; 3] = Default::default();
        for (k, p) in pieces.iter().enumerate() {
            if gap == 0 {
                assert!(
                    !p.is_null(),
                    "{id}: piece {k} is empty (the planes cut through the centroid)"
                );
            }
            if p.is_null() {
                continue;
            }
            let pv = exact_rational(&p["volume"]["exact"]);
            for (i, m) in ms.iter_mut().enumerate() {
                *m += Rational::from(&pv * &exact_rational(&p["centroid"]["exact"][i]));
            }
            vs += pv;
            compare_block(p, &cg["pieces"][k], &format!("split.json {id} pieces[{k}]"));
        }
        for (k, p) in cg["pieces"].as_array().unwrap().iter().enumerate() {
            assert_eq!(p.is_null(), pieces[k].is_null(), "{id}: CGAL piece {k}");
        }
        // Pieces + the slabs between the bounding planes (inclusion-exclusion for two cuts) =
        // the grain, exactly; without a gap the slabs are flat.
        let slab =
            |p: &ConvexPolyhedron, (b, a): &(Plane, Plane)| p.clip(b).1.and_then(|q| q.clip(a).0);
        let mut slabs = vec![(1, slab(&grain, &cuts[0]))];
        if cuts.len() == 2 {
            let s1 = slabs[0].1.clone();
            slabs.push((1, slab(&grain, &cuts[1])));
            slabs.push((-1, s1.as_ref().and_then(|s| slab(s, &cuts[1]))));
        }
        for (sign, s) in &slabs {
            let (sv, sm) = volume(s);
            if *sign > 0 {
                vs += sv;
                for i in 0..3 {
                    ms[i] += &sm[i];
                }
            } else {
                vs -= sv;
                for i in 0..3 {
                    ms[i] -= &sm[i];
                }
            }
        }
        if gap == 0 {
            assert!(
                slabs.iter().all(|(_, s)| s.is_none()),
                "{id}: a slab without a gap"
            );
        } else {
            gapped += 1;
        }
        assert_eq!(
            vs, v,
            "{id}: pieces and slabs do not make up the grain's volume"
        );
        for i in 0..3 {
            assert_eq!(ms[i], Rational::from(&v * &c[i]), "{id}: first moment {i}");
        }
        split += 1;
    }
    assert!(
        split >= 100 && intact >= 60 && repeated >= 40,
        "split {split}, intact {intact}, repeated {repeated}"
    );
    assert!(
        tau >= 60 && shear >= 15 && normal >= 20 && gapped >= 60,
        "tau_max {tau} (shear {shear}, normal {normal}), with a gap {gapped}"
    );
}
