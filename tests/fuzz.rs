//! Structure-aware mutation fuzzing of every input reader and of `eval` on every op: seeded,
//! portable, in-process. Each target starts from valid documents (golden cases, scene files, a
//! checkpoint and an engine state made here, configuration overrides, thresholds) and applies 1
//! to 4 mutations per execution: numbers replaced by extremes (0, -0, subnormals, 1e308, 2^64,
//! 1e400), values of another type, keys removed, unknown or repeated, enum strings swapped,
//! arrays emptied, grown or cut, subtrees copied elsewhere, and the text cut short or a byte
//! changed. An execution passes when it returns (Ok or Err) without panicking; the slowest one
//! is reported, so an input that costs minutes shows.
//!
//! `POLYORACLE_FUZZ_EXECS` executions per target (default 1500, the short run of `cargo test`;
//! `scripts/fuzz` runs a long campaign); `POLYORACLE_FUZZ_SEED` the seed (default 1). Every
//! input that once failed is kept in `tests/fuzz/regressions/TARGET-*.json` and replayed first.

mod common;

use polyoracle::exact::Precision;
use polyoracle::exact::Xoshiro256StarStar;
use serde_json::{Value, json};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The last panic's message (the hook keeps it instead of printing it).
static PANIC: Mutex<Option<String>> = Mutex::new(None);

fn quiet_panics() {
    std::panic::set_hook(Box::new(|info| {
        *PANIC.lock().unwrap_or_else(|e| e.into_inner()) = Some(info.to_string());
    }));
}

fn execs() -> u64 {
    std::env::var("POLYORACLE_FUZZ_EXECS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1500)
}

fn seed() -> u64 {
    std::env::var("POLYORACLE_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1)
}

struct Rng(Xoshiro256StarStar);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        (self.0.next_u64() % n.max(1) as u64) as usize
    }
    fn chance(&mut self, one_in: usize) -> bool {
        self.below(one_in) == 0
    }
}

const EXTREME_NUMBERS: [&str; 16] = [
    "0",
    "-0.0",
    "1",
    "-1",
    "5e-324",
    "2.2250738585072014e-308",
    "1e-300",
    "1e308",
    "-1.7976931348623157e308",
    "1e400",
    "-1e400",
    "18446744073709551616",
    "4294967296",
    "123456789012345678901234567890",
    "0.1",
    "3",
];

const NASTY_STRINGS: [&str; 14] = [
    "",
    "../../x",
    "/dev/full",
    "1/0",
    "0/0",
    "-1/3",
    "1e400",
    "NaN",
    "inf",
    "\u{1b}[31m\n",
    "p/q",
    "99999999999999999999999999999/7",
    "face_a",
    "tau_max",
];

/// Strings that mean something somewhere (ops, kinds, criteria, motions, formats, keys).
const ENUM_STRINGS: [&str; 24] = [
    "hull",
    "clip",
    "halfspaces",
    "mass",
    "voronoi_cell",
    "contact",
    "split",
    "grain",
    "paper",
    "yade_von_mises",
    "tau_max",
    "free",
    "fixed",
    "prescribed",
    "face_a",
    "face_b",
    "edges",
    "pair",
    "a",
    "b",
    "xyzXYZ",
    "polyoracle-scene/1",
    "polyoracle-checkpoint/1",
    "polyoracle-cases/1",
];

fn extreme(r: &mut Rng) -> Value {
    let t = EXTREME_NUMBERS[r.below(EXTREME_NUMBERS.len())];
    polyoracle::fs::parse_json(t).unwrap_or(Value::Null)
}

fn random_value(r: &mut Rng) -> Value {
    match r.below(8) {
        0 => Value::Null,
        1 => json!(r.chance(2)),
        2 => extreme(r),
        3 => json!(NASTY_STRINGS[r.below(NASTY_STRINGS.len())]),
        4 => json!(ENUM_STRINGS[r.below(ENUM_STRINGS.len())]),
        5 => json!([]),
        6 => json!({}),
        _ => json!([extreme(r), extreme(r), extreme(r)]),
    }
}

/// Every node of `v`, as paths of indices (object entries by position).
fn paths(v: &Value, here: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
    out.push(here.clone());
    let children: Vec<&Value> = match v {
        Value::Array(a) => a.iter().collect(),
        Value::Object(o) => o.values().collect(),
        _ => return,
    };
    for (i, c) in children.into_iter().enumerate() {
        here.push(i);
        paths(c, here, out);
        here.pop();
    }
}

fn at_mut<'a>(v: &'a mut Value, path: &[usize]) -> &'a mut Value {
    let mut v = v;
    for &i in path {
        v = match v {
            Value::Array(a) => &mut a[i],
            Value::Object(o) => o.values_mut().nth(i).expect("a path of this tree"),
            _ => unreachable!("a path of this tree"),
        };
    }
    v
}

/// One structural mutation of `doc`.
fn mutate(doc: &mut Value, r: &mut Rng) {
    let mut all = Vec::new();
    paths(doc, &mut Vec::new(), &mut all);
    let path = all[r.below(all.len())].clone();
    let donor = {
        let p = &all[r.below(all.len())];
        at_mut(&mut doc.clone(), p).clone()
    };
    let node = at_mut(doc, &path);
    match r.below(9) {
        0 | 1 => {
            if node.is_number() || r.chance(3) {
                *node = extreme(r);
            } else {
                *node = random_value(r);
            }
        }
        2 => match node {
            Value::Object(o) if !o.is_empty() => {
                let k = o.keys().nth(r.below(o.len())).cloned().expect("non-empty");
                o.shift_remove(&k);
            }
            Value::Array(a) if !a.is_empty() => {
                let i = r.below(a.len());
                a.remove(i);
            }
            other => *other = random_value(r),
        },
        3 => match node {
            Value::Object(o) => {
                let keys = [
                    "extra", "name", "op", "params", "steps", "k_n", "hint", "ori",
                ];
                o.insert(keys[r.below(keys.len())].into(), random_value(r));
            }
            Value::Array(a) if !a.is_empty() => {
                let i = r.below(a.len());
                let x = a[i].clone();
                a.push(x);
            }
            other => *other = json!([other.clone(), other.clone()]),
        },
        4 => {
            if node.is_string() {
                *node = json!(ENUM_STRINGS[r.below(ENUM_STRINGS.len())]);
            } else {
                *node = json!(NASTY_STRINGS[r.below(NASTY_STRINGS.len())]);
            }
        }
        5 => {
            if let Value::Array(a) = node {
                let keep = r.below(a.len() + 1);
                a.truncate(keep);
            } else {
                *node = json!([]);
            }
        }
        6 => *node = donor,
        7 => {
            if let Value::Array(a) = node {
                for _ in 0..r.below(40) {
                    a.push(extreme(r));
                }
            } else {
                *node = Value::Null;
            }
        }
        _ => {
            if let Value::Array(a) = node {
                for x in a.iter_mut() {
                    if x.is_number() {
                        *x = extreme(r);
                    }
                }
            } else {
                *node = extreme(r);
            }
        }
    }
}

/// The largest char boundary of `s` at or below `i`.
fn char_boundary(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// The text of one execution: 1 to 4 mutations of a seed, then perhaps a textual one.
fn input(seeds: &[Value], r: &mut Rng) -> String {
    let mut doc = seeds[r.below(seeds.len())].clone();
    // Half the inputs get one mutation (most stay valid, so the readers' later checks and the
    // evaluation are reached), the others up to four.
    let n = if r.chance(2) { 1 } else { 1 + r.below(4) };
    for _ in 0..n {
        mutate(&mut doc, r);
    }
    let mut text = doc.to_string();
    match r.below(12) {
        0 if !text.is_empty() => {
            let cut = r.below(text.len());
            text.truncate(char_boundary(&text, cut));
        }
        1 => {
            // A repeated key at the top.
            if let Some(rest) = text.strip_prefix('{') {
                text = format!("{{\"format\": 1, \"format\": 2, {rest}");
            }
        }
        2 if !text.is_empty() => {
            let i = char_boundary(&text, r.below(text.len()));
            let c = ['{', '}', '[', ']', ',', ':', '"', '0', '-', 'e'][r.below(10)];
            text.insert(i, c);
        }
        _ => {}
    }
    text
}

fn regressions(target: &str) -> Vec<(PathBuf, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz/regressions");
    let mut out: Vec<(PathBuf, String)> = std::fs::read_dir(&dir)
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with(&format!("{target}-")))
        })
        .map(|p| {
            let t = std::fs::read_to_string(&p).unwrap();
            (p, t)
        })
        .collect();
    out.sort();
    out
}

/// Runs the campaign of `target`: regressions first, then `execs()` mutated inputs. Fails on
/// the first panic, saving the input under target/fuzz-crashes/.
/// `run` returns whether the reader accepted the input (counted: the share of valid inputs
/// shows how deep the campaign reaches).
fn campaign(target: &str, seeds: &[Value], mut run: impl FnMut(&str) -> bool) {
    quiet_panics();
    let mut accepted = 0u64;
    let mut one = |text: &str, what: &str| {
        let t = Instant::now();
        let result = catch_unwind(AssertUnwindSafe(|| run(text)));
        let spent = t.elapsed();
        if matches!(result, Ok(true)) {
            accepted += 1;
        }
        if result.is_err() {
            let msg = PANIC.lock().unwrap().take().unwrap_or_default();
            let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-crashes");
            std::fs::create_dir_all(&dir).unwrap();
            let p = dir.join(format!("{target}-{}.json", seed()));
            std::fs::write(&p, text).unwrap();
            drop(std::panic::take_hook()); // (the default hook again: this panic is printed)
            panic!(
                "{target}: {what} panicked ({msg}); input saved to {}",
                p.display()
            );
        }
        spent
    };
    let replayed = regressions(target);
    for (p, text) in &replayed {
        one(text, &p.display().to_string());
    }
    let mut r = Rng(Xoshiro256StarStar::seed_from_u64(
        seed()
            ^ target
                .bytes()
                .fold(0u64, |h, b| h.wrapping_mul(31).wrapping_add(u64::from(b))),
    ));
    let n = execs();
    let started = Instant::now();
    let mut slowest = (Duration::ZERO, String::new());
    for k in 0..n {
        let text = input(seeds, &mut r);
        let spent = one(&text, &format!("execution {k} (seed {})", seed()));
        if spent > slowest.0 {
            slowest = (spent, text.chars().take(200).collect());
        }
    }
    let secs = started.elapsed().as_secs_f64();
    println!(
        "fuzz {target}: {n} executions in {secs:.1} s ({:.0}/s), {accepted} accepted by the reader, {} regressions replayed, 0 panics; slowest {:.3} s: {}",
        n as f64 / secs.max(1e-9),
        replayed.len(),
        slowest.0.as_secs_f64(),
        slowest.1
    );
}

fn golden_cases() -> Vec<Value> {
    let mut seeds = Vec::new();
    for f in [
        "hull",
        "clip",
        "halfspaces",
        "mass",
        "voronoi",
        "contact",
        "split",
        "grain",
    ] {
        let doc = common::read_json(
            &common::golden(&format!("cases/{f}.json")),
            "python3 scripts/gen_cases.py",
        );
        let mut cases = doc["cases"].as_array().unwrap().clone();
        cases.sort_by_key(|c| c.to_string().len());
        for c in cases.into_iter().take(4) {
            seeds.push(json!({"format": "polyoracle-cases/1", "cases": [c]}));
        }
    }
    seeds
}

fn scene_seeds() -> Vec<Value> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    [
        "scripts/scenes/head_on.json",
        "scripts/scenes/drop_spin.json",
        "scripts/crushing/crush_vm.json",
    ]
    .iter()
    .map(|p| common::read_json(&root.join(p), "the repository"))
    .collect()
}

#[test]
fn fuzz_case_files_and_eval() {
    let seeds = golden_cases();
    campaign("cases", &seeds, |text| {
        let Ok(cases) = polyoracle::io::parse_cases(text) else {
            return false;
        };
        for c in &cases {
            let _ = polyoracle::io::evaluate(c, Precision(64));
        }
        true
    });
}

#[test]
fn fuzz_scene_files() {
    campaign("scene", &scene_seeds(), |text| {
        polyoracle::fs::parse_json(text).is_ok_and(|v| polyoracle::dem::parse_scene(&v).is_ok())
    });
}

#[test]
fn fuzz_checkpoints() {
    // Checkpoints of the scene seeds after a few steps (contacts, hints, a crushing record).
    let seeds: Vec<Value> = scene_seeds()
        .iter()
        .map(|doc| {
            let file = polyoracle::dem::parse_scene(doc).unwrap();
            let mut scene = file.scene.clone();
            for _ in 0..5 {
                scene.advance().unwrap();
            }
            polyoracle::dem::checkpoint_json(&file, &scene)
        })
        .collect();
    campaign("checkpoint", &seeds, |text| {
        let Ok(Ok(f)) =
            polyoracle::fs::parse_json(text).map(|v| polyoracle::dem::restore_checkpoint(&v))
        else {
            return false;
        };
        // A restored state must step without panicking (or stop with an error).
        let mut s = f.scene;
        let _ = s.advance();
        true
    });
}

#[test]
fn fuzz_engine_states() {
    let seeds: Vec<Value> = scene_seeds()
        .iter()
        .map(|doc| {
            let file = polyoracle::dem::parse_scene(doc).unwrap();
            let text = polyoracle::audit::engine_state_text(&file.scene).unwrap();
            serde_json::from_str(&text).unwrap()
        })
        .collect();
    let dir = common::scratch("fuzz-state");
    let path = dir.join("state.json");
    campaign("state", &seeds, |text| {
        std::fs::write(&path, text).unwrap();
        polyoracle::audit::read_state(&path, &mut |_| {}).is_ok()
    });
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn fuzz_configurations_and_thresholds() {
    let seeds = vec![
        json!({"grains": {"count": 14, "seed": 3, "grading_mm": [37.5, 50.0], "l_min": 1.0},
               "materials": {"ballast": {"friction": 0.5, "k_n": 1e10}},
               "crushing": {"f0": [4e8], "alpha": 1.0, "criterion": "paper"},
               "placement": {"staves": 12, "max_tries": 100}, "vibration": {"cycles": 1}}),
        json!({"fall": {"unbalanced": 0.05, "max_time": 1.0}, "loading": {"peak_force": 1.5e6},
               "output": {"every": 100}, "dt_safety": 0.5, "damping": 0.2}),
    ];
    campaign("config", &seeds, |text| {
        let Ok(Ok((_, cfg))) = polyoracle::fs::parse_json(text)
            .map(|v| polyoracle::scenario::oedometer::resolve("smoke", Some(("fuzz", &v)), None))
        else {
            return false;
        };
        cfg.grain_params().check().is_ok()
    });
    let seeds = vec![
        json!({"format": "polyoracle-audit-thresholds/1", "volume_rel": 0.01,
        "point_rel": 1e-3, "normal_angle_deg": 1.0, "normal_force_rel": 0.01, "missed": 0,
        "ghost": null, "flipped_normals": 0, "check_above_relative_volume": 1e-6}),
    ];
    campaign("thresholds", &seeds, |text| {
        polyoracle::audit::parse_thresholds(text, "fuzz").is_ok()
    });
}
