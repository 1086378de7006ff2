//! The certified lazy contact equals the exact path, in every classification and every f64 bit,
//! on a seeded stream of adversarial pairs (src/geometry/lazy_check.rs); and the filters decide
//! most pairs (a filter that silently stopped working would pass equality by deciding nothing).

mod common;
use common::bin;

use polyoracle::exact::Precision;
use polyoracle::geometry::lazy_check::check_range;

#[test]
fn certified_contact_equals_the_exact_path_on_5000_pairs() {
    let n = std::env::var("POLYORACLE_CHECK_PAIRS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5000u64);
    let c = check_range(1, 0, n, Precision(256), |_| {});
    eprintln!("{c:?}");
    assert!(c.mismatches.is_empty(), "{:#?}", c.mismatches);
    assert_eq!(c.pairs, n);
    // Health: the filters decide most random pairs (the others are built to be near-degenerate),
    // and the stream reaches the adversarial cases.
    assert!(
        c.random[1] * 10 >= c.random[0] * 8,
        "random pairs decided: {c:?}"
    );
    assert!(
        c.overlap * 4 >= n && c.empty * 20 >= n && c.separation * 20 >= n,
        "{c:?}"
    );
    assert!(c.exact[1] > 0 && c.undecided_sign > 0, "{c:?}");
    assert!(c.tiny_overlaps > 0 && c.extreme_scale > 0, "{c:?}");
}

/// Every golden contact case at the identity pose: what the certified path certifies is what
/// `eval` wrote into golden/exact/contact.json (volume, contact point and normal f64s), and every
/// claim agrees with the exact path (lazy_check).
#[test]
fn certified_contact_matches_eval_on_every_golden_case() {
    use polyoracle::exact::Point;
    use polyoracle::geometry::ConvexPolyhedron;
    use polyoracle::geometry::lazy_check::{Kind, Pair, check_pair};
    use polyoracle::geometry::{Lazy, Posed, lazy_contact};
    use polyoracle::geometry::{LocalEnclosure, WorldEnclosure};
    use polyoracle::io::{Op, parse_cases};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("golden");
    let cases =
        parse_cases(&std::fs::read_to_string(root.join("cases/contact.json")).unwrap()).unwrap();
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("exact/contact.json")).unwrap())
            .unwrap();
    let by_id: std::collections::HashMap<&str, &serde_json::Value> = results["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| (r["id"].as_str().unwrap(), r))
        .collect();
    let (q, t) = ([1.0, 0.0, 0.0, 0.0], [0.0; 3]);
    let (mut cases_seen, mut certified) = (0, 0);
    for case in &cases {
        let Op::Contact { a, b, .. } = &case.op else {
            continue;
        };
        let hull = |v: &[[rug::Rational; 3]]| {
            ConvexPolyhedron::from_points(&v.iter().map(Point::from_rationals).collect::<Vec<_>>())
        };
        let (Ok(a), Ok(b)) = (hull(a), hull(b)) else {
            continue;
        };
        cases_seen += 1;
        let (la, lb) = (LocalEnclosure::of(&a), LocalEnclosure::of(&b));
        let (Some(wa), Some(wb)) = (
            WorldEnclosure::new(&la, q, t),
            WorldEnclosure::new(&lb, q, t),
        ) else {
            continue; // coordinates beyond the f64 range: no enclosure, the exact path only
        };
        let pa = Posed {
            shape: &a,
            local: &la,
            world: &wa,
            q,
            t,
        };
        let pb = Posed {
            shape: &b,
            local: &lb,
            world: &wb,
            q,
            t,
        };
        let r = by_id[case.id.as_str()];
        match lazy_contact(&pa, &pb, 1e9).0 {
            Lazy::Overlap(o) => {
                certified += 1;
                let f = |v: &serde_json::Value| v.as_f64().unwrap().to_bits();
                assert_eq!(
                    o.volume.to_bits(),
                    f(&r["intersection"]["volume"]["f64"]),
                    "{}",
                    case.id
                );
                for k in 0..3 {
                    assert_eq!(
                        o.point[k].to_bits(),
                        f(&r["contact_point"]["f64"][k]),
                        "{}",
                        case.id
                    );
                    assert_eq!(
                        o.normal[k].to_bits(),
                        f(&r["normal"]["f64"][k]),
                        "{}",
                        case.id
                    );
                }
            }
            Lazy::Empty => {
                certified += 1;
                assert_eq!(r["status"], "separated", "{}", case.id);
            }
            Lazy::Undecided(_) => {}
        }
        let pair = Pair {
            shapes: [a, b],
            q: [q, q],
            t: [t, t],
            kind: Kind::Given,
            extreme: false,
        };
        let c = check_pair(&pair, 1e9, Precision(256), &case.id);
        assert!(c.mismatches.is_empty(), "{:?}", c.mismatches);
    }
    eprintln!("{certified} of {cases_seen} golden contact cases certified");
    assert!(
        cases_seen >= 370 && certified * 3 >= cases_seen,
        "{certified} of {cases_seen}"
    );
}

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!(
        "polyoracle-certified-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Every file under `dir` but the filter counts and the ledger (which say how pairs were
/// resolved), as bytes.
fn outputs(dir: &std::path::Path) -> Vec<(std::path::PathBuf, Vec<u8>)> {
    common::files_under(dir, &["filter_counts.json", "ledger.json"])
}

fn run(scene: &std::path::Path, out: &std::path::Path, exact_only: bool, extra: &[&str]) {
    let mut c = bin();
    c.args(["run", scene.to_str().unwrap(), "--quiet", "-o"])
        .arg(out)
        .args(extra);
    if exact_only {
        c.env(polyoracle::geometry::EXACT_ONLY_VAR, "1");
    } else {
        c.env_remove(polyoracle::geometry::EXACT_ONLY_VAR);
    }
    let o = c.output().unwrap();
    common::assert_exit(&o, common::run_exit_status(extra));
}

/// The switch that turns the certified path off reproduces every output byte: the packed box
/// (grain-grain and grain-wall contacts), and a crushing test through its breakage (pieces).
#[test]
fn turning_the_certified_path_off_changes_no_output() {
    let dir = scratch("switch");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut scene: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root.join("scripts/scenes/box100-packed.json")).unwrap(),
    )
    .unwrap();
    scene["steps"] = 12.into();
    scene["output"] = serde_json::json!({"every": 4, "checkpoint_every": 12});
    let file = dir.join("box.json");
    std::fs::write(&file, scene.to_string()).unwrap();
    run(&file, &dir.join("certified"), false, &[]);
    run(&file, &dir.join("exact"), true, &[]);
    assert_eq!(outputs(&dir.join("certified")), outputs(&dir.join("exact")));
    let counts: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("certified/filter_counts.json")).unwrap(),
    )
    .unwrap();
    assert!(
        counts["counts"]["overlap_double_double"].as_u64().unwrap() > 500,
        "{counts}"
    );
    // Crushing: to just before the breakage, then on both ways.
    let crush = root.join("scripts/crushing/crush_vm.json");
    let (a, b) = (dir.join("crush-certified"), dir.join("crush-exact"));
    run(&crush, &a, false, &["--stop-after", "5500"]);
    std::fs::create_dir_all(&b).unwrap();
    for (rel, bytes) in outputs(&a) {
        std::fs::create_dir_all(b.join(&rel).parent().unwrap()).unwrap();
        std::fs::write(b.join(rel), bytes).unwrap();
    }
    run(&crush, &a, false, &["--resume"]);
    run(&crush, &b, true, &["--resume"]);
    assert_eq!(outputs(&a), outputs(&b));
    let breakages = std::fs::read_to_string(a.join("breakages.csv")).unwrap();
    assert_eq!(breakages.lines().count(), 2, "{breakages}");
}
