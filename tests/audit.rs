//! `polyoracle audit`: a state written from our own engine audits clean; planted errors (a volume
//! off by 1 %, a deleted contact, a ghost contact, a flipped normal) are each caught and named in
//! report.json with exit status 1; the worst contacts reproduce with `polyoracle eval`; bodies
//! given by local vertices and a pose (any non-zero quaternion scale) audit exactly as the same
//! bodies in world coordinates; bad input exits 2 naming the field and writes nothing.

mod common;
use common::{bin, scratch};

use polyoracle::audit::engine_state_text;
use polyoracle::dem::parse_scene;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::Output;
use std::sync::OnceLock;

/// Five ballast grains in a row, 40 mm apart (neighbours overlap), one far away, on two fixed
/// plates that overlap each other (a pair of fixed bodies: not computed by engines).
fn scene() -> Value {
    let grain = |seed: u64, x: &str| {
        json!({"name": format!("g{seed}"), "material": "ballast",
               "shape": {"grain": {"seed": seed, "params": {"grading": ["3/80", "1/20"]}},
                         "offset": [x, 0, "3/100"]}})
    };
    let mut bodies = vec![
        json!({"name": "plate1", "material": "steel", "motion": "fixed",
               "shape": {"box": [["-1/10", "-1/10", "-1/50"], ["1/10", "1/10", "1/1000"]]}}),
        json!({"name": "plate2", "material": "steel", "motion": "fixed",
               "shape": {"box": [["9/100", "-1/10", "-1/50"], ["3/10", "1/10", "1/1000"]]}}),
    ];
    for (k, x) in ["0", "1/25", "2/25", "3/25", "4/25"].iter().enumerate() {
        bodies.push(grain(k as u64 + 1, x));
    }
    bodies.push(grain(9, "1"));
    json!({"format": "polyoracle-scene/1", "name": "audit_row", "dt": 1e-6, "steps": 1,
           "gravity": [0, 0, -9.81],
           "materials": [{"name": "ballast", "density": 2600, "k_n": 1e9},
                         {"name": "steel", "density": 7800, "k_n": 1e10}],
           "bodies": bodies})
}

/// The state of our engine for [`scene`] (computed once).
fn clean_state() -> &'static Value {
    static STATE: OnceLock<Value> = OnceLock::new();
    STATE.get_or_init(|| {
        let file = parse_scene(&scene()).unwrap();
        let text = engine_state_text(&file.scene).unwrap();
        serde_json::from_str(&text).unwrap()
    })
}

fn write_state(dir: &Path, state: &Value) -> PathBuf {
    let p = dir.join("state.json");
    std::fs::write(&p, serde_json::to_string(state).unwrap()).unwrap();
    p
}

fn audit(state: &Path, report: &Path, extra: &[&str]) -> Output {
    let mut c = bin();
    c.args([
        "audit",
        state.to_str().unwrap(),
        "-o",
        report.to_str().unwrap(),
        "--quiet",
    ]);
    c.args(extra);
    c.output().unwrap()
}

fn report(dir: &Path) -> Value {
    let text = std::fs::read_to_string(dir.join("report.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn contacts(s: &Value) -> &Vec<Value> {
    s["contacts"].as_array().unwrap()
}

fn pair(c: &Value) -> (Value, Value) {
    (c["pair"][0].clone(), c["pair"][1].clone())
}

fn named(list: &Value, p: &(Value, Value)) -> bool {
    list.as_array()
        .unwrap()
        .iter()
        .any(|m| (m["a"].clone(), m["b"].clone()) == *p)
}

fn exceeded(r: &Value) -> Vec<String> {
    r["verdict"]["exceeded"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["check"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn our_engine_audits_clean_and_deterministically() {
    let s = clean_state();
    let n = contacts(s).len();
    assert!(n >= 3, "the scene should have several contacts, has {n}");
    let dir = scratch("clean");
    let state = write_state(&dir, s);
    let o = audit(&state, &dir.join("r1"), &[]);
    common::assert_exit(&o, 0);
    let r = report(&dir.join("r1"));
    assert_eq!(r["verdict"]["pass"], true);
    let c = &r["counts"];
    assert_eq!(c["matched"], n);
    assert_eq!(c["engine_contacts"], n);
    assert_eq!(c["missed"], 0);
    assert_eq!(c["ghost"], 0);
    assert_eq!(c["flipped_normals"], 0);
    assert!(c["skipped_fixed_pairs"].as_u64().unwrap() >= 1, "{c}");
    // Our engine writes correctly rounded values: volume and force within an ulp or two.
    for q in ["volume_rel", "normal_force_rel"] {
        let max = r["all"]["quantities"][q]["max"].as_f64().unwrap();
        assert!(max <= 4.0 * f64::EPSILON, "{q}: {max}");
    }
    // The same bytes again.
    assert_eq!(audit(&state, &dir.join("r2"), &[]).status.code(), Some(0));
    for f in ["report.json", "report.md", "contacts.csv", "worst/01.json"] {
        assert_eq!(
            std::fs::read(dir.join("r1").join(f)).unwrap(),
            std::fs::read(dir.join("r2").join(f)).unwrap(),
            "{f}"
        );
    }
    // contacts.csv: a header and one row per matched contact.
    let csv = std::fs::read_to_string(dir.join("r1/contacts.csv")).unwrap();
    assert_eq!(csv.lines().count(), n + 1);
    assert!(csv.lines().skip(1).all(|l| l.starts_with("matched,")));
}

#[test]
fn a_volume_off_by_one_percent_is_caught_and_reproduced() {
    let mut s = clean_state().clone();
    let k = 1;
    let v = s["contacts"][k]["volume"].as_f64().unwrap();
    s["contacts"][k]["volume"] = json!(v * 1.01);
    let planted = pair(&s["contacts"][k]);
    let dir = scratch("volume");
    let o = audit(&write_state(&dir, &s), &dir.join("r"), &[]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.contains("threshold exceeded: volume_rel"), "{err}");
    let r = report(&dir.join("r"));
    assert_eq!(exceeded(&r), ["volume_rel"]);
    assert_eq!(r["all"]["quantities"]["volume_rel"]["above_limit"], 1);
    let w = &r["worst"][0];
    assert_eq!((w["a"].clone(), w["b"].clone()), planted);
    assert_eq!(w["worst_quantity"], "volume_rel");
    let e = w["errors"]["volume_rel"].as_f64().unwrap();
    assert!((e - 0.01).abs() < 1e-12, "{e}");
    // The worst contact as a case: `polyoracle eval` gives our volume, the one the engine wrote
    // before the plant.
    let o = bin()
        .args(["eval", dir.join("r/worst/01.json").to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let res: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(res["results"][0]["status"], "overlap");
    assert_eq!(res["results"][0]["intersection"]["volume"]["f64"], json!(v));
    assert_eq!(w["exact"]["volume"], json!(v));
    // A thresholds file that allows 2 %: pass.
    let t = dir.join("t.json");
    std::fs::write(
        &t,
        r#"{"format": "polyoracle-audit-thresholds/1", "volume_rel": 0.02}"#,
    )
    .unwrap();
    let o = audit(
        &dir.join("state.json"),
        &dir.join("r2"),
        &["--thresholds", t.to_str().unwrap()],
    );
    common::assert_exit(&o, 0);
}

#[test]
fn a_deleted_contact_is_missed() {
    let mut s = clean_state().clone();
    let removed = s["contacts"].as_array_mut().unwrap().remove(0);
    let dir = scratch("missed");
    let o = audit(&write_state(&dir, &s), &dir.join("r"), &[]);
    assert_eq!(o.status.code(), Some(1));
    let r = report(&dir.join("r"));
    assert_eq!(exceeded(&r), ["missed"]);
    assert_eq!(r["counts"]["missed"], 1);
    assert_eq!(r["counts"]["ghost"], 0);
    assert!(named(&r["missed"]["listed"], &pair(&removed)));
    assert_eq!(
        r["missed"]["listed"][0]["exact"]["volume"],
        removed["volume"]
    );
    assert_eq!(r["worst"][0]["kind"], "missed");
}

#[test]
fn a_contact_between_separated_grains_is_a_ghost() {
    let mut s = clean_state().clone();
    // Grain "g9" (body 7) is 1 m away from every other body.
    let mut ghost = s["contacts"][0].clone();
    ghost["pair"] = json!([2, 7]);
    s["contacts"].as_array_mut().unwrap().push(ghost.clone());
    let dir = scratch("ghost");
    let o = audit(&write_state(&dir, &s), &dir.join("r"), &[]);
    assert_eq!(o.status.code(), Some(1));
    let r = report(&dir.join("r"));
    assert_eq!(exceeded(&r), ["ghost"]);
    assert_eq!(r["counts"]["ghost"], 1);
    assert!(named(&r["ghost"]["listed"], &pair(&ghost)));
    assert_eq!(r["ghost"]["listed"][0]["exact_outcome"], "separated");
    // Its case file says so too.
    let o = bin()
        .args(["eval", dir.join("r/worst/01.json").to_str().unwrap()])
        .output()
        .unwrap();
    let res: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(res["results"][0]["status"], "separated");
}

#[test]
fn a_flipped_normal_is_caught_and_named() {
    let mut s = clean_state().clone();
    let k = contacts(&s).len() - 1;
    let n: Vec<f64> = s["contacts"][k]["normal"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| -x.as_f64().unwrap())
        .collect();
    s["contacts"][k]["normal"] = json!(n);
    let planted = pair(&s["contacts"][k]);
    let dir = scratch("flipped");
    let o = audit(&write_state(&dir, &s), &dir.join("r"), &[]);
    assert_eq!(o.status.code(), Some(1));
    let r = report(&dir.join("r"));
    let ex = exceeded(&r);
    assert!(ex.contains(&"flipped_normals".to_string()), "{ex:?}");
    assert_eq!(r["counts"]["flipped_normals"], 1);
    assert!(named(&r["flipped_normals"]["listed"], &planted));
    let angle = r["flipped_normals"]["listed"][0]["errors"]["normal_angle_deg"]
        .as_f64()
        .unwrap();
    assert!(angle > 179.999, "{angle}");
    // The force was written as a magnitude: flipping the normal alone leaves it right.
    assert!(!ex.contains(&"normal_force_rel".to_string()), "{ex:?}");
}

/// The same bodies as exact world vertices, and with their quaternions scaled by exactly 3
/// (exact normalisation R(q)/|q|^2): the same report, value for value.
#[test]
fn local_vertices_and_pose_are_applied_exactly() {
    let s = clean_state();
    let file = parse_scene(&scene()).unwrap();
    let mut world = s.clone();
    let mut scaled = s.clone();
    for (i, b) in file.scene.bodies.iter().enumerate() {
        let w = &mut world["bodies"][i];
        let o = w.as_object_mut().unwrap();
        o.remove("local_vertices");
        o.remove("position");
        o.remove("orientation");
        o.insert(
            "vertices".into(),
            polyoracle::audit::vertices_json(&b.world_shape()),
        );
        // 3 q exactly, as "p/q" strings (3.0 * x in f64 would round).
        let q: Vec<String> = s["bodies"][i]["orientation"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| {
                let r = rug::Rational::from_f64(x.as_f64().unwrap()).unwrap() * 3u32;
                format!("{}/{}", r.numer(), r.denom())
            })
            .collect();
        scaled["bodies"][i]["orientation"] = json!(q);
    }
    let dir = scratch("pose");
    let mut reports = Vec::new();
    for (name, st) in [("local", s), ("world", &world), ("scaled", &scaled)] {
        let d = dir.join(name);
        std::fs::create_dir_all(&d).unwrap();
        let o = audit(&write_state(&d, st), &d.join("r"), &[]);
        assert_eq!(o.status.code(), Some(0), "{name}");
        let mut r = report(&d.join("r"));
        r["state"]["file"] = Value::Null;
        for w in r["worst"].as_array_mut().unwrap() {
            w["case_file"] = Value::Null;
        }
        reports.push(r);
    }
    assert_eq!(reports[0], reports[1]);
    assert_eq!(reports[0], reports[2]);
}

#[test]
fn flags_are_passed_through_and_grouped() {
    let mut s = clean_state().clone();
    for (k, c) in s["contacts"].as_array_mut().unwrap().iter_mut().enumerate() {
        c["flags"] = json!({"new": k == 0});
    }
    let v = s["contacts"][0]["volume"].as_f64().unwrap();
    s["contacts"][0]["volume"] = json!(v * 1.5);
    let dir = scratch("flags");
    let o = audit(&write_state(&dir, &s), &dir.join("r"), &["--by", "new"]);
    assert_eq!(o.status.code(), Some(1));
    let r = report(&dir.join("r"));
    let g = &r["by"]["groups"];
    assert_eq!(g["true"]["matched"], 1);
    assert_eq!(g["true"]["quantities"]["volume_rel"]["above_limit"], 1);
    assert_eq!(g["false"]["quantities"]["volume_rel"]["above_limit"], 0);
    assert_eq!(r["worst"][0]["engine"]["flags"], json!({"new": true}));
    let md = std::fs::read_to_string(dir.join("r/report.md")).unwrap();
    assert!(md.contains("`new` = true"), "{md}");
}

#[test]
fn bad_input_exits_2_naming_the_field_and_writes_nothing() {
    let s = clean_state();
    let dir = scratch("bad");
    let mut cases: Vec<(Value, &str)> = Vec::new();
    let mut unknown = s.clone();
    unknown["contacts"][0]["pair"][1] = json!(99);
    cases.push((unknown, "contact #0: field pair[1]: no body with id 99"));
    let mut flat = s.clone();
    flat["bodies"][3] = json!({"id": 3, "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]});
    cases.push((flat, "body 3: field vertices: fewer than 4"));
    let mut nan = s.clone();
    nan["contacts"][1]["point"][2] = json!("x");
    cases.push((nan, "field point[2]"));
    let mut zero_q = s.clone();
    zero_q["bodies"][2]["orientation"] = json!([0, 0, 0, 0]);
    cases.push((zero_q, "body 2: field orientation"));
    let mut twice = s.clone();
    let c0 = twice["contacts"][0].clone();
    let mut rev = c0.clone();
    rev["pair"] = json!([c0["pair"][1], c0["pair"][0]]);
    twice["contacts"].as_array_mut().unwrap().push(rev);
    cases.push((twice, "one contact per pair"));
    let mut convention = s.clone();
    convention
        .as_object_mut()
        .unwrap()
        .shift_remove("normal_from");
    cases.push((convention, "header: field normal_from"));
    for (k, (st, expect)) in cases.iter().enumerate() {
        let d = dir.join(format!("case{k}"));
        std::fs::create_dir_all(&d).unwrap();
        let o = audit(&write_state(&d, st), &d.join("r"), &[]);
        assert_eq!(o.status.code(), Some(2), "{expect}");
        let err = String::from_utf8(o.stderr).unwrap();
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(expect), "{err} lacks {expect}");
        assert!(!d.join("r").exists(), "{expect}: a report was written");
    }
    // Contacts before bodies cannot be streamed.
    let d = dir.join("order");
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("state.json");
    std::fs::write(
        &p,
        r#"{"format": "polyoracle-state/1", "normal_from": "a_to_b", "contacts": [], "bodies": []}"#,
    )
    .unwrap();
    let o = audit(&p, &d.join("r"), &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8(o.stderr)
            .unwrap()
            .contains("must come after")
    );
    // A bad thresholds file.
    let t = d.join("t.json");
    std::fs::write(
        &t,
        r#"{"format": "polyoracle-audit-thresholds/1", "volume": 0.1}"#,
    )
    .unwrap();
    let ok = write_state(&d, s);
    let o = audit(&ok, &d.join("r"), &["--thresholds", t.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8(o.stderr)
            .unwrap()
            .contains("field volume: unknown key")
    );
    assert!(!d.join("r").exists());
}

/// Engine values at the ends of the f64 range (a volume of 1.7e308, a force of -1.7e308, a
/// point at 1e308, a denormal normal): the audit reports them, and no output holds inf or NaN.
#[test]
fn extreme_engine_values_give_finite_reports() {
    let mut s = clean_state().clone();
    s["contacts"][0]["volume"] = json!(1.7e308);
    s["contacts"][1]["normal_force"] = json!(-1.7e308);
    s["contacts"][1]["point"] = json!([1e308, -1e308, 1e308]);
    s["contacts"][2]["normal"] = json!([5e-324, 0, 0]);
    s["contacts"][2]["volume"] = json!(5e-324);
    let dir = scratch("extreme");
    let o = audit(&write_state(&dir, &s), &dir.join("r"), &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    common::assert_no_non_finite(&dir.join("r"));
}

/// Each threshold is tested where it bites: a planted error of 0.9 times the default limit
/// passes, one of 1.1 times fails naming that check, for the volume (V (1 + r)), the contact
/// point (moved by r d along x, d = (6 V_s / pi)^(1/3) with V_s the smaller grain's exact
/// volume), the normal (turned by r degrees) and the normal force (k_n V (1 + r)); and each count
/// passes at its limit and fails one above it (a deleted contact against `missed` 1 and 0, a
/// flipped normal against `flipped_normals` 1 and 0). The clean state's own errors are a few ulps.
#[test]
fn planted_errors_just_below_each_threshold_pass_and_just_above_fail() {
    let clean = clean_state();
    let file = parse_scene(&scene()).unwrap();
    let k = 1;
    let c = &clean["contacts"][k];
    let ids: Vec<Value> = clean["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["id"].clone())
        .collect();
    let volume_of = |id: &Value| {
        let i = ids
            .iter()
            .position(|x| x == id)
            .expect("a body of the pair");
        file.scene.bodies[i].volume.to_f64()
    };
    let v_s = volume_of(&c["pair"][0]).min(volume_of(&c["pair"][1]));
    let d = (6.0 * v_s / std::f64::consts::PI).cbrt();
    let f64s = |v: &Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let n = f64s(&c["normal"]);
    // A unit vector perpendicular to n.
    let e = if n[0].abs() < 0.5 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let t = [
        n[1] * e[2] - n[2] * e[1],
        n[2] * e[0] - n[0] * e[2],
        n[0] * e[1] - n[1] * e[0],
    ];
    let tn = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
    let dir = scratch("near-threshold");
    let run = |name: &str, s: &Value, thresholds: Option<&str>| -> (Option<i32>, Vec<String>) {
        let d = dir.join(name);
        std::fs::create_dir_all(&d).unwrap();
        let mut extra = Vec::new();
        if let Some(t) = thresholds {
            let p = d.join("t.json");
            std::fs::write(&p, t).unwrap();
            extra = vec!["--thresholds".to_string(), p.to_str().unwrap().to_string()];
        }
        let extra: Vec<&str> = extra.iter().map(String::as_str).collect();
        let o = audit(&write_state(&d, s), &d.join("r"), &extra);
        (o.status.code(), exceeded(&report(&d.join("r"))))
    };
    type Plant<'a> = Box<dyn Fn(&mut Value, f64) + 'a>;
    let plants: [(&str, f64, Plant); 4] = [
        (
            "volume_rel",
            1e-6,
            Box::new(|s, r| {
                let v = s["contacts"][k]["volume"].as_f64().unwrap();
                s["contacts"][k]["volume"] = json!(v * (1.0 + r));
            }),
        ),
        (
            "point_rel",
            1e-6,
            Box::new(|s, r| {
                let p = f64s(&s["contacts"][k]["point"]);
                s["contacts"][k]["point"] = json!([p[0] + r * d, p[1], p[2]]);
            }),
        ),
        (
            "normal_angle_deg",
            1e-4,
            Box::new(|s, r| {
                let a = r.to_radians();
                let turned: Vec<f64> = (0..3)
                    .map(|i| n[i] * a.cos() + t[i] / tn * a.sin())
                    .collect();
                s["contacts"][k]["normal"] = json!(turned);
            }),
        ),
        (
            "normal_force_rel",
            1e-6,
            Box::new(|s, r| {
                let f = s["contacts"][k]["normal_force"].as_f64().unwrap();
                s["contacts"][k]["normal_force"] = json!(f * (1.0 + r));
            }),
        ),
    ];
    for (check, limit, plant) in &plants {
        for (factor, fails) in [(0.9, false), (1.1, true)] {
            let mut s = clean.clone();
            plant(&mut s, factor * limit);
            let (code, exceeded) = run(&format!("{check}-{factor}"), &s, None);
            if fails {
                assert_eq!(code, Some(1), "{check} at {factor} x its limit passed");
                assert_eq!(exceeded, [check.to_string()], "{check} at {factor} x");
            } else {
                assert_eq!(
                    code,
                    Some(0),
                    "{check} at {factor} x its limit failed: {exceeded:?}"
                );
            }
        }
    }
    let counts: [(&str, Plant); 2] = [
        (
            "missed",
            Box::new(|s, _| {
                s["contacts"].as_array_mut().unwrap().remove(k);
            }),
        ),
        (
            "flipped_normals",
            Box::new(|s, _| {
                let flipped: Vec<f64> = f64s(&s["contacts"][k]["normal"])
                    .iter()
                    .map(|x| -x)
                    .collect();
                s["contacts"][k]["normal"] = json!(flipped);
            }),
        ),
    ];
    for (check, plant) in &counts {
        let mut s = clean.clone();
        plant(&mut s, 0.0);
        for (allowed, fails) in [(1, false), (0, true)] {
            // (A flipped normal is also 180 degrees off: the angle check is disabled here.)
            let t = format!(
                r#"{{"format": "polyoracle-audit-thresholds/1", "{check}": {allowed}, "normal_angle_deg": null}}"#
            );
            let (code, exceeded) = run(&format!("{check}-{allowed}"), &s, Some(&t));
            assert_eq!(
                code,
                Some(if fails { 1 } else { 0 }),
                "{check} = 1 against {allowed}"
            );
            assert_eq!(
                exceeded.contains(&check.to_string()),
                fails,
                "{check}: {exceeded:?}"
            );
        }
    }
}

#[test]
fn a_crushed_parent_is_left_out_of_our_state() {
    // A crushed grain's parent stays in the scene, inactive; its pieces take its place. Written
    // into the state, it would overlap its neighbours with no contact reported: "missed".
    let mut file = parse_scene(&scene()).unwrap();
    let parent = 3;
    file.scene.bodies[parent].active = false;
    let text = engine_state_text(&file.scene).unwrap();
    let s: Value = serde_json::from_str(&text).unwrap();
    let ids: Vec<u64> = s["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["id"].as_u64().unwrap())
        .collect();
    let expected: Vec<u64> = (0..file.scene.bodies.len() as u64)
        .filter(|&i| i != parent as u64)
        .collect();
    assert_eq!(ids, expected);
    assert!(
        contacts(&s)
            .iter()
            .all(|c| c["pair"][0] != parent && c["pair"][1] != parent),
        "a contact of the inactive body"
    );
    // The full state has contacts of the parent: leaving it out is what keeps the audit clean.
    assert!(
        contacts(clean_state())
            .iter()
            .any(|c| c["pair"][0] == parent || c["pair"][1] == parent)
    );
    let dir = scratch("crushed-parent");
    let state = write_state(&dir, &s);
    let o = audit(&state, &dir.join("r"), &[]);
    common::assert_exit(&o, 0);
    let r = report(&dir.join("r"));
    assert_eq!(
        (
            r["counts"]["missed"].as_u64(),
            r["counts"]["ghost"].as_u64()
        ),
        (Some(0), Some(0))
    );
}

#[test]
fn contact_cases_pick_each_category_once_and_evaluate() {
    let dir = scratch("contact-cases");
    let mut s = clean_state().clone();
    // Name one grain as a piece of a crushed grain (PARENT.K) and one as a second generation.
    s["bodies"][4]["name"] = json!("g3.1");
    s["bodies"][5]["name"] = json!("g4.0.2");
    let state = write_state(&dir, &s);
    let cases = dir.join("cases.json");
    let run = |extra: &[&str]| {
        let mut c = bin();
        c.args([
            "contact-cases",
            state.to_str().unwrap(),
            "-o",
            cases.to_str().unwrap(),
            "--quiet",
        ]);
        c.args(extra);
        c.output().unwrap()
    };
    let selection = [
        "--smallest",
        "1",
        "--most-faces",
        "1",
        "--ill-conditioned",
        "1",
        "--pieces",
        "9",
        "--prefix",
        "t",
    ];
    let o = run(&selection);
    common::assert_exit(&o, 0);
    let text = std::fs::read_to_string(&cases).unwrap();
    let f: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(f["format"], "polyoracle-cases/1");
    let list = f["cases"].as_array().unwrap();
    let ids: Vec<&str> = list.iter().map(|c| c["id"].as_str().unwrap()).collect();
    assert_eq!(
        &ids[..3],
        [
            "t-smallest-001",
            "t-most_faces-001",
            "t-ill_conditioned-001"
        ]
    );
    // Every pair once; the pieces' cases are exactly the overlaps of bodies 4 and 5 not taken
    // before, deepest generation (body 5) first.
    let notes: Vec<&str> = list.iter().map(|c| c["note"].as_str().unwrap()).collect();
    let mut pairs: Vec<&str> = notes.iter().map(|n| n.split(';').next().unwrap()).collect();
    pairs.sort();
    pairs.dedup();
    assert_eq!(pairs.len(), list.len());
    let pieces: Vec<&&str> = notes.iter().filter(|n| n.contains("; pieces #")).collect();
    assert!(!pieces.is_empty());
    assert!(
        pieces
            .iter()
            .all(|n| n.contains("g3.1") || n.contains("g4.0.2")),
        "{pieces:?}"
    );
    assert!(pieces[0].contains("piece generation 2"), "{}", pieces[0]);
    // The overlaps of the smallest volume come first: the first case's volume is no larger than
    // any other's, by the exact contact that `eval` computes.
    let out = dir.join("results.json");
    let o = bin()
        .args(["eval", cases.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    common::assert_exit(&o, 0);
    let r: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let volumes: Vec<f64> = r["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["intersection"]["volume"]["f64"].as_f64().unwrap())
        .collect();
    assert_eq!(volumes.len(), list.len());
    assert!(
        volumes.iter().all(|&v| v > 0.0 && v >= volumes[0]),
        "{volumes:?}"
    );
    // The same bytes again; bad input names the file and exits 2, writing nothing.
    assert_eq!(run(&selection).status.code(), Some(0));
    assert_eq!(std::fs::read_to_string(&cases).unwrap(), text);
    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        "{\"format\": \"polyoracle-state/1\", \"bodies\": [{\"id\": 1}]}",
    )
    .unwrap();
    let o = bin()
        .args([
            "contact-cases",
            bad.to_str().unwrap(),
            "-o",
            dir.join("none.json").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bad.json"));
    assert!(!dir.join("none.json").exists());
}

/// golden/cases/paper_peak.json is what `state-at` and `contact-cases` write from the committed
/// state of the paper's test at its peak load (golden/oedometer/paper/peak.json), byte for byte.
#[test]
fn the_paper_peak_cases_are_regenerated_from_the_committed_peak() {
    let dir = scratch("paper-peak");
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("golden");
    let state = dir.join("peak-state.json");
    let o = bin()
        .args(["state-at"])
        .arg(golden.join("oedometer/paper/peak.json"))
        .arg("-o")
        .arg(&state)
        .output()
        .unwrap();
    common::assert_exit(&o, 0);
    let cases = dir.join("paper_peak.json");
    let o = bin()
        .args(["contact-cases", "--prefix", "paper-peak", "--quiet", "-o"])
        .arg(&cases)
        .arg(&state)
        .output()
        .unwrap();
    common::assert_exit(&o, 0);
    let fresh = std::fs::read(&cases).unwrap();
    let committed = std::fs::read(golden.join("cases/paper_peak.json")).unwrap();
    assert!(
        fresh == committed,
        "golden/cases/paper_peak.json is not what contact-cases writes from golden/oedometer/paper/peak.json"
    );
    // At least 200 cases, every category filled.
    let f: Value = serde_json::from_slice(&fresh).unwrap();
    let ids: Vec<&str> = f["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    assert!(ids.len() >= 200, "{} cases", ids.len());
    for category in ["smallest", "most_faces", "ill_conditioned", "pieces"] {
        let n = ids
            .iter()
            .filter(|i| i.starts_with(&format!("paper-peak-{category}-")))
            .count();
        assert!(n >= 50, "{category}: {n} cases");
    }
}
