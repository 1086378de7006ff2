//! The DEM engine: energy behaviour of a collision as dt shrinks, bit-identical reruns, exact
//! resumption from a checkpoint, a grain coming to rest on a plate, and bad scenes.

mod common;
use common::{bin, scratch};
use polyoracle::dem::Scene;
use polyoracle::dem::parse_scene;
use serde_json::{Value, json};

/// Cubes of side 40 mm and 30 mm approaching head-on at 1 m/s on a common axis, no gravity,
/// damping or friction. (The smaller one's face lies inside the larger one's: the shell curve is a
/// planar square and the normal exact; equal aligned cubes would share side planes, a degenerate
/// shell curve with a fallback normal.)
fn head_on(dt: f64, steps: u64) -> Value {
    json!({"format": "polyoracle-scene/1", "name": "head_on", "dt": dt, "steps": steps,
        "gravity": [0, 0, 0], "damping": 0,
        "materials": [{"name": "m", "density": 2600, "k_n": 1e10}],
        "bodies": [
            {"name": "a", "material": "m", "shape": {"box": [["-1/50", "-1/50", "-1/50"], ["1/50", "1/50", "1/50"]]}, "velocity": [0.5, 0, 0]},
            {"name": "b", "material": "m", "shape": {"box": [["-3/200", "-3/200", "-3/200"], ["3/200", "3/200", "3/200"]], "offset": ["36/1000", 0, 0]}, "velocity": [-0.5, 0, 0]}]})
}

fn run_to_end(doc: &Value) -> Scene {
    let mut s = parse_scene(doc).unwrap();
    for _ in 0..s.steps {
        s.scene.advance().unwrap();
    }
    s.scene
}

/// Without damping and friction the collision of two cubes (face to face, B's face inside A's, so
/// V_I = A delta: a linear spring k = k_n A with the pair's k_n) is elastic: the kinetic energy
/// after separation equals the one before up to the integration error. Its bound, derived in
/// `tests/analytic.rs` (`face_on_cubes_are_a_linear_spring`): the relative exit velocity is within
/// a factor [cos(w' dt/2), 1/cos(w' dt/2)] of the entry one (w' the leapfrog's frequency of
/// w = sqrt(k/m*)), so the kinetic energy changes by at most tan^2(w' dt/2) of itself: second
/// order in dt, checked at every dt. The bookkeeping identity (kinetic - works) holds to
/// rounding at every dt.
#[test]
fn collision_energy_error_shrinks_with_dt() {
    let ke0 = parse_scene(&head_on(1e-5, 0))
        .unwrap()
        .scene
        .kinetic_energy();
    let mut errors = Vec::new();
    for k in 0..4 {
        let dt = 4e-5 / f64::from(1 << k);
        let steps = (6e-3 / dt) as u64;
        let s = run_to_end(&head_on(dt, steps));
        assert!(s.last_contacts.is_empty(), "still in contact at dt {dt}");
        let ke = s.kinetic_energy();
        let balance = ke - s.energy.contact_work;
        assert!(
            (balance - ke0).abs() <= 1e-12 * ke0,
            "bookkeeping at dt {dt}: {balance}"
        );
        // The cubes bounced: velocities reversed.
        assert!(s.bodies[0].state.vel[0] < 0.0 && s.bodies[1].state.vel[0] > 0.0);
        let (ma, mb) = (s.bodies[0].mass, s.bodies[1].mass);
        let w = (1e10 / 2.0 * 9e-4 / (ma * mb / (ma + mb))).sqrt();
        let wd = 2.0 * (w * dt / 2.0).asin() / dt;
        let bound = (wd * dt / 2.0).tan().powi(2) + 1e-12;
        let error = (ke - ke0).abs() / ke0;
        assert!(
            error <= bound,
            "dt {dt}: relative energy error {error} above tan^2(w' dt/2) = {bound}"
        );
        errors.push(error);
    }
    eprintln!("relative energy errors {errors:?}");
}

/// An oblique, rotating, frictional collision of two grains with gravity and damping: two runs
/// give the same bits; a run interrupted at a checkpoint and resumed gives the same bits as the
/// uninterrupted one (through the CLI, as a user would).
#[test]
fn reruns_and_resumption_are_bit_identical() {
    let scene = json!({"format": "polyoracle-scene/1", "name": "oblique", "dt": 2e-6, "steps": 160,
        "gravity": [0, 0, -9.81], "damping": 0.2, "output": {"every": 10, "checkpoint_every": 50},
        "materials": [{"name": "m", "density": 2600, "k_n": 1e9, "k_s": 1e6, "friction": 0.5}],
        "bodies": [
            {"name": "a", "material": "m", "shape": {"grain": {"seed": 3, "params": {"grading": ["3/80", "1/20"]}}},
             "velocity": [0.3, 0.05, 0], "angular_velocity": [1, -2, 3]},
            {"name": "b", "material": "m", "shape": {"grain": {"seed": 4, "params": {"grading": ["3/80", "1/20"]}}, "offset": ["37/1000", "1/200", 0]},
             "velocity": [-0.3, 0, 0.02], "angular_velocity": [0, 4, -1]}]});
    let dir = scratch("resume");
    let file = dir.join("scene.json");
    std::fs::write(&file, scene.to_string()).unwrap();
    let go = |out: &str, extra: &[&str]| {
        let o = bin()
            .args(["run", file.to_str().unwrap(), "--quiet", "-o"])
            .arg(dir.join(out))
            .args(extra)
            .output()
            .unwrap();
        common::assert_exit(&o, common::run_exit_status(extra));
    };
    go("one", &[]);
    go("two", &[]);
    go("cut", &["--stop-after", "100"]);
    assert!(!dir.join("cut/final.json").exists());
    go("cut", &["--resume"]);
    // The same cut, resumed without the ledger (as a run begun by a version that wrote none).
    go("bare", &["--stop-after", "100"]);
    std::fs::remove_file(dir.join("bare/ledger.json")).unwrap();
    go("bare", &["--resume"]);
    // A stop at the last step is no stop: the run ends as usual, final.json and exit status 0.
    let o = bin()
        .args([
            "run",
            file.to_str().unwrap(),
            "--quiet",
            "--stop-after",
            "160",
            "-o",
        ])
        .arg(dir.join("end"))
        .output()
        .unwrap();
    common::assert_exit(&o, 0);
    let read = |p: &str| std::fs::read_to_string(dir.join(p)).unwrap();
    assert_eq!(read("end/final.json"), read("one/final.json"));
    let contacts = read("one/contacts.csv");
    assert!(
        contacts.lines().count() > 5,
        "the grains never touched:\n{contacts}"
    );
    for f in ["final.json", "series.csv", "bodies.csv", "contacts.csv"] {
        assert_eq!(
            read(&format!("one/{f}")),
            read(&format!("two/{f}")),
            "rerun differs: {f}"
        );
        assert_eq!(
            read(&format!("one/{f}")),
            read(&format!("cut/{f}")),
            "resumed run differs: {f}"
        );
    }
    // The ledger: the counters of every step kept, whatever the number of processes; a resumed
    // run without one counts from its checkpoint.
    let ledger = |run: &str| -> Value {
        serde_json::from_str(&read(&format!("{run}/ledger.json"))).unwrap()
    };
    let process_counts = |run: &str| -> Value {
        serde_json::from_str::<Value>(&read(&format!("{run}/filter_counts.json"))).unwrap()["counts"].clone()
    };
    let (one, cut, bare) = (ledger("one"), ledger("cut"), ledger("bare"));
    assert_eq!(one["format"], "polyoracle-ledger/1");
    assert_eq!(
        (one["step"].as_u64(), one["from_step"].as_u64()),
        (Some(160), Some(0))
    );
    assert_eq!(one["processes"], 1);
    assert_eq!(one["counts"], process_counts("one"));
    assert!(
        one["counts"]["overlap_double_double"].as_u64().unwrap() > 0,
        "{one}"
    );
    assert_eq!(
        (cut["step"].as_u64(), cut["from_step"].as_u64()),
        (Some(160), Some(0))
    );
    assert_eq!(cut["processes"], 2);
    assert_eq!(
        cut["counts"], one["counts"],
        "the two processes' counts do not add up to one run's"
    );
    assert_ne!(
        process_counts("cut"),
        one["counts"],
        "the second process ran all the steps"
    );
    assert!(cut["wall_seconds"].as_f64().unwrap() > 0.0);
    assert_eq!(
        (bare["step"].as_u64(), bare["from_step"].as_u64()),
        (Some(160), Some(100))
    );
    assert_eq!(bare["processes"], 1);
    assert_eq!(bare["counts"], process_counts("bare"));
    let shear_seen = contacts.lines().skip(1).any(|l| {
        let c: Vec<f64> = l.split(',').skip(12).map(|x| x.parse().unwrap()).collect();
        c.iter().any(|x| *x != 0.0)
    });
    assert!(shear_seen, "no shear force in a frictional collision");
    assert!(dir.join("one/vtk/oblique_00000160.vtk").exists());
    // The snapshots (legacy, XML, contact network) and the ParaView collections too.
    let mut snapshots: Vec<String> = std::fs::read_dir(dir.join("one/vtk"))
        .unwrap()
        .map(|e| format!("vtk/{}", e.unwrap().file_name().to_string_lossy()))
        .collect();
    snapshots.sort();
    for ext in ["vtk", "vtu", "_contacts.vtu"] {
        assert!(
            snapshots.iter().filter(|f| f.ends_with(ext)).count() >= 2,
            "no {ext} snapshots: {snapshots:?}"
        );
    }
    snapshots.extend(["snapshots.pvd".to_string(), "contacts.pvd".to_string()]);
    for f in &snapshots {
        let one = std::fs::read(dir.join("one").join(f)).unwrap();
        assert_eq!(
            one,
            std::fs::read(dir.join("two").join(f)).unwrap(),
            "rerun differs: {f}"
        );
        assert_eq!(
            one,
            std::fs::read(dir.join("cut").join(f)).unwrap(),
            "resumed run differs: {f}"
        );
    }
    let pvd = read("cut/snapshots.pvd");
    assert_eq!(
        pvd.matches("<DataSet ").count(),
        snapshots
            .iter()
            .filter(|f| f.ends_with(".vtu") && !f.ends_with("_contacts.vtu"))
            .count(),
        "{pvd}"
    );
    // The final state as a new scene: the same world shapes, exactly, and it runs.
    let at = dir.join("at.json");
    let o = bin()
        .args([
            "scene-at",
            dir.join("one/final.json").to_str().unwrap(),
            "--steps",
            "3",
            "-o",
        ])
        .arg(&at)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let final_doc: Value = serde_json::from_str(&read("one/final.json")).unwrap();
    let before = polyoracle::dem::restore_checkpoint(&final_doc).unwrap();
    let after = parse_scene(&serde_json::from_str(&std::fs::read_to_string(&at).unwrap()).unwrap())
        .unwrap();
    for (a, b) in before.scene.bodies.iter().zip(&after.scene.bodies) {
        assert_eq!(a.world_shape(), b.world_shape(), "{}", a.name);
        assert_eq!(a.state.vel, b.state.vel);
    }
    go_scene(&at, &dir.join("at-out"));
}

fn go_scene(scene: &std::path::Path, out: &std::path::Path) {
    let o = bin()
        .args(["run", scene.to_str().unwrap(), "--quiet", "-o"])
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// A spinning brick dropped onto a fixed steel plate with YADE's default damping (0.2) comes to
/// rest on it: small velocity, in contact, flat on its largest face, its weight carried by the
/// contact forces. The support's bound follows from the residual motion: lying flat, the brick
/// on the plate is a linear spring k = k_n A (the pair's k_n, A = 40 x 30 mm), so the net
/// vertical force m a_z of a residual oscillation is at most m w v_amp (w = sqrt(k/m), v_amp the
/// largest |v_z| over the last 4 ms, several periods), and local damping scales the acceleration
/// by at most 1 + d: |F_z - W| <= m w v_amp (1 + d) / (1 - d), plus the rocking the same way from
/// the angular velocity (|w_x|, |w_y| times the half-width, as a vertical speed).
#[test]
fn a_brick_dropped_on_a_plate_comes_to_rest() {
    let doc = json!({"format": "polyoracle-scene/1", "name": "drop", "dt": 2e-5, "steps": 5000,
        "gravity": [0, 0, -9.81], "damping": 0.2,
        "materials": [{"name": "ballast", "density": 2600, "k_n": 1e9, "k_s": 1e6, "friction": 0.5},
                      {"name": "steel", "density": 7800, "k_n": 1e10, "k_s": 1e7, "friction": 0.5}],
        "bodies": [
            {"name": "plate", "material": "steel", "motion": "fixed", "shape": {"box": [["-1/10", "-1/10", "-1/50"], ["1/10", "1/10", 0]]}},
            {"name": "brick", "material": "ballast", "shape": {"box": [["-1/50", "-3/200", "-1/100"], ["1/50", "3/200", "1/100"]], "offset": [0, 0, "3/100"]},
             "angular_velocity": [0, 3, 0]}]});
    let mut file = parse_scene(&doc).unwrap();
    // Lift the body so that its lowest vertex is 1 mm above the plate.
    let low = file.scene.bodies[1]
        .world_shape()
        .vertices()
        .iter()
        .map(|v| v.to_f64()[2])
        .fold(f64::INFINITY, f64::min);
    file.scene.bodies[1].state.pos[2] += 1e-3 - low;
    let mut s = file.scene;
    let mut touched = false;
    let mut v_amp = 0.0f64;
    for step in 0..file.steps {
        s.advance().unwrap();
        touched |= !s.last_contacts.is_empty();
        if step + 200 >= file.steps {
            let st = &s.bodies[1].state;
            let rocking = st.angvel[0].abs().max(st.angvel[1].abs()) * 0.02;
            v_amp = v_amp.max(st.vel[2].abs() + rocking);
        }
    }
    assert!(touched);
    let g = &s.bodies[1];
    let speed = polyoracle::dem::vec::norm(g.state.vel);
    assert!(!s.last_contacts.is_empty(), "not in contact with the plate");
    assert!(speed < 0.02, "still moving at {speed} m/s");
    // Flat on its 40 x 30 mm face: the lowest vertices are the four of that face.
    let zs: Vec<f64> = g
        .world_shape()
        .vertices()
        .iter()
        .map(|v| v.to_f64()[2])
        .collect();
    let low = zs.iter().copied().fold(f64::INFINITY, f64::min);
    let high = zs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert!(
        zs.iter().filter(|&&z| z - low < 1e-3).count() == 4 && (high - low - 0.02).abs() < 1e-4,
        "not lying flat on its largest face: {zs:?}"
    );
    let fz: f64 = s.last_contacts.iter().map(|c| c.forces.force[2]).sum();
    let weight = g.mass * 9.81;
    let k_n = 1e9 * 1e10 / (1e9 + 1e10);
    let w = (k_n * 0.04 * 0.03 / g.mass).sqrt();
    let d = 0.2;
    let bound = g.mass * w * v_amp * (1.0 + d) / (1.0 - d);
    eprintln!("support {fz} N, weight {weight} N, residual speed {v_amp} m/s, bound {bound} N");
    assert!(
        (fz.abs() - weight).abs() <= bound,
        "support {fz} N vs weight {weight} N: off by more than {bound} N"
    );
}

#[test]
fn bad_scenes_exit_2_naming_the_field() {
    let dir = scratch("bad");
    let mut base = head_on(1e-5, 10);
    let cases: Vec<(Value, &str)> = vec![
        (
            {
                let mut v = base.clone();
                v["dt"] = json!(-1);
                v
            },
            "field dt",
        ),
        (
            {
                let mut v = base.clone();
                v["bodies"][1]["material"] = json!("steel");
                v
            },
            "field bodies[1].material",
        ),
        (
            {
                let mut v = base.clone();
                v["materials"][0]["k_n"] = json!("x");
                v
            },
            "field materials[0].k_n",
        ),
        (
            {
                let mut v = base.clone();
                v["bodies"][0]["shape"] = json!({"vertices": [[0,0,0],[1,0,0],[0,1,0]]});
                v
            },
            "field bodies[0].shape",
        ),
        (
            {
                let mut v = base.clone();
                v["bodies"][0]["blocked"] = json!("xq");
                v
            },
            "field bodies[0].blocked",
        ),
        (
            {
                let mut v = base.clone();
                v["format"] = json!("nope");
                v
            },
            "field format",
        ),
    ];
    base["name"] = json!("unused");
    for (doc, want) in cases {
        let f = dir.join("s.json");
        std::fs::write(&f, doc.to_string()).unwrap();
        let o = bin()
            .args(["run", f.to_str().unwrap(), "--quiet", "-o"])
            .arg(dir.join("out"))
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{want}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(want) && err.lines().count() == 1,
            "{want}: {err}"
        );
    }
}

/// `"dt": {"auto": s}` is s sqrt(m / (k_n pi r_eq^2)) for the stiffest pair (analytic for one
/// cube against a steel floor).
#[test]
fn automatic_time_step_follows_its_formula() {
    let doc = json!({"format": "polyoracle-scene/1", "name": "dt", "dt": {"auto": 0.1}, "steps": 0,
        "materials": [{"name": "b", "density": 2000, "k_n": 1e9}, {"name": "s", "density": 7800, "k_n": 1e10}],
        "bodies": [
            {"name": "floor", "material": "s", "motion": "fixed", "shape": {"box": [[-1, -1, -1], [1, 1, 0]]}},
            {"name": "cube", "material": "b", "shape": {"box": [[0, 0, 0], ["1/10", "1/10", "1/10"]]}}]});
    let dt = parse_scene(&doc).unwrap().scene.params.dt;
    let (m, v, k) = (2.0, 1e-3, 1e9 * 1e10 / 1.1e10);
    let r = (3.0 * v / (4.0 * std::f64::consts::PI)).cbrt();
    let want = 0.1 * (m / (k * std::f64::consts::PI * r * r)).sqrt();
    assert!((dt - want).abs() < 1e-12 * want, "{dt} vs {want}");
    let mut bad = doc.clone();
    bad["dt"] = json!({"auto": 2});
    assert!(
        parse_scene(&bad)
            .unwrap_err()
            .to_string()
            .contains("field dt.auto")
    );
}

/// Separating-plane hints survive motion: a grain spinning fast beside another (separated, so
/// the hint is used every step) reorders its canonical vertices all the time; the hint is kept
/// in local indices, so every step's hint names the same feature (a stale world index would name
/// no edge and stop the run: found in a 100-grain settling run at step 2012).
#[test]
fn hints_follow_spinning_bodies() {
    let doc = json!({"format": "polyoracle-scene/1", "name": "spin", "dt": 1e-4, "steps": 300,
        "gravity": [0, 0, 0], "damping": 0,
        "materials": [{"name": "m", "density": 2600, "k_n": 1e9}],
        "bodies": [
            {"name": "a", "material": "m", "shape": {"grain": {"seed": 8, "params": {"grading": ["3/80", "1/20"]}}},
             "angular_velocity": [40, 25, -30]},
            {"name": "b", "material": "m", "shape": {"grain": {"seed": 9, "params": {"grading": ["3/80", "1/20"]}}, "offset": ["11/200", 0, 0]},
             "angular_velocity": [-20, 35, 10]}]});
    let mut file = parse_scene(&doc).unwrap();
    let mut hinted = 0;
    for _ in 0..file.steps {
        file.scene.advance().unwrap();
        for (&(i, j), h) in &file.scene.hints {
            // The stored hint is a valid candidate of the local shapes.
            let (a, b) = (&file.scene.bodies[i].local, &file.scene.bodies[j].local);
            let ok = match h {
                polyoracle::geometry::Candidate::FaceA(f) => *f < a.faces().len(),
                polyoracle::geometry::Candidate::FaceB(f) => *f < b.faces().len(),
                polyoracle::geometry::Candidate::Edges { a: ea, b: eb } => {
                    polyoracle::geometry::edges(a).contains(ea)
                        && polyoracle::geometry::edges(b).contains(eb)
                }
            };
            assert!(ok, "hint {h:?} is not a candidate of the local shapes");
            hinted += 1;
        }
    }
    assert!(
        hinted >= 100,
        "the pair was rarely a separated broad-phase candidate: {hinted}"
    );
}

/// A grain compressed between two steel plates (the bottom fixed, the top driven down) breaks:
/// the pieces of the first breakage carry exactly the parent's volume (plus what was removed
/// below 1 cm^3), the bookkeeping balance still holds, and the run resumes bit for bit across
/// the breakage.
/// A grain between two steel plates, the bottom fixed, the top driven down at 0.5 m/s, with the
/// given `crushing` object.
fn crush_scene(steps: u64, crushing: Value) -> Value {
    let grain = json!({"grain": {"seed": 5, "params": {"grading": ["3/80", "1/20"]}}});
    let probe = json!({"format": "polyoracle-scene/1", "name": "probe", "dt": 1e-5, "steps": 0,
        "materials": [{"name": "b", "density": 2600, "k_n": 1e10}],
        "bodies": [{"name": "g", "material": "b", "shape": grain.clone()}]});
    let g = parse_scene(&probe).unwrap().scene.bodies[0].world_shape();
    let z: Vec<f64> = g.vertices().iter().map(|v| v.to_f64()[2]).collect();
    let lo = z.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = z.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    json!({"format": "polyoracle-scene/1", "name": "crush", "dt": 1e-5, "steps": steps,
        "gravity": [0, 0, 0], "damping": 0.2, "output": {"every": 50, "checkpoint_every": 1000},
        "crushing": crushing,
        "materials": [{"name": "ballast", "density": 2600, "k_n": 1e11, "k_s": 1e7, "friction": 0.5, "crushable": true},
                      {"name": "steel", "density": 7800, "k_n": 1e12, "k_s": 1e8, "friction": 0.5}],
        "bodies": [
            {"name": "bottom", "material": "steel", "motion": "fixed", "shape": {"box": [[-0.1, -0.1, lo - 0.02], [0.1, 0.1, lo - 1e-4]]}},
            {"name": "top", "material": "steel", "motion": "prescribed", "velocity": [0, 0, -0.5], "shape": {"box": [[-0.1, -0.1, hi + 5e-4], [0.1, 0.1, hi + 0.02]]}},
            {"name": "grain", "material": "ballast", "shape": grain.clone()}]})
}

#[test]
fn a_grain_crushed_between_plates_breaks_conserving_mass() {
    let scene = |steps: u64| crush_scene(steps, json!({"every": 10, "f0": 5e6}));
    let mut s = parse_scene(&scene(2500)).unwrap().scene;
    let (v0, _) = s.bodies[2].world_shape().volume_centroid();
    while s.breakages.is_empty() && s.step < 2500 {
        s.advance().unwrap();
    }
    let b = s.breakages.first().expect("the grain never broke").clone();
    eprintln!("broke at step {}: {b:?}", b.step);
    assert_eq!(b.body, 2);
    assert!(b.pieces.len() >= 2 && b.sigma_e > b.f_t, "{b:?}");
    assert!(!s.bodies[2].active);
    let vol: rug::Rational = b
        .pieces
        .iter()
        .map(|&p| s.bodies[p].volume.clone())
        .fold(rug::Rational::new(), |a, x| a + x);
    if b.removed_volume == 0.0 {
        assert_eq!(vol, v0, "the pieces' volumes do not sum to the parent's");
    } else {
        let total = polyoracle::exact::rational_to_f64(&vol) + b.removed_volume;
        let v = polyoracle::exact::rational_to_f64(&v0);
        assert!((total - v).abs() <= 1e-12 * v);
    }
    let e = s.energy;
    let balance = s.kinetic_energy() + e.removed_kinetic
        - e.contact_work
        - e.gravity_work
        - e.external_work
        - e.damping_work;
    assert!(balance.abs() < 1e-9, "balance {balance}");
    // Resume across the breakage: bit-identical.
    let dir = scratch("crush");
    let f = dir.join("crush.json");
    std::fs::write(&f, scene(b.step + 60).to_string()).unwrap();
    let run = |out: &str, extra: &[&str]| {
        let o = bin()
            .args(["run", f.to_str().unwrap(), "--quiet", "-o"])
            .arg(dir.join(out))
            .args(extra)
            .output()
            .unwrap();
        common::assert_exit(&o, common::run_exit_status(extra));
    };
    run("one", &[]);
    run("cut", &["--stop-after", &(b.step + 20).to_string()]);
    run("cut", &["--resume"]);
    for name in [
        "final.json",
        "series.csv",
        "bodies.csv",
        "breakages.csv",
        "crushing.csv",
    ] {
        let a = std::fs::read_to_string(dir.join("one").join(name)).unwrap();
        assert_eq!(
            a,
            std::fs::read_to_string(dir.join("cut").join(name)).unwrap(),
            "{name}"
        );
    }
    assert!(
        std::fs::read_to_string(dir.join("one/breakages.csv"))
            .unwrap()
            .lines()
            .count()
            >= 2
    );
    // The state after the breakage as a new scene: the pieces are bodies, the parent is gone,
    // and every shape is the exact world shape of the run's body.
    let at = dir.join("at.json");
    let o = bin()
        .args(["scene-at"])
        .arg(dir.join("one/final.json"))
        .arg("-o")
        .arg(&at)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let end = polyoracle::dem::restore_checkpoint(
        &serde_json::from_str(&std::fs::read_to_string(dir.join("one/final.json")).unwrap())
            .unwrap(),
    )
    .unwrap()
    .scene;
    let new = parse_scene(&serde_json::from_str(&std::fs::read_to_string(&at).unwrap()).unwrap())
        .unwrap()
        .scene;
    let active: Vec<&polyoracle::dem::Body> = end.bodies.iter().filter(|b| b.active).collect();
    assert_eq!(new.bodies.len(), active.len());
    assert!(active.len() > 3, "no pieces among the bodies");
    for (n, b) in new.bodies.iter().zip(&active) {
        assert_eq!(n.name, b.name);
        assert_eq!(n.material, b.material);
        assert_eq!(n.motion, b.motion);
        assert_eq!(
            n.world_shape().vertices(),
            b.world_shape().vertices(),
            "{}",
            n.name
        );
    }
    assert!(new.bodies.iter().any(|b| b.name.contains('.')));
}

/// YADE's SplitPolyTauMax inside the engine (normal test, no shear strength), with YADE's gap:
/// the grain breaks into two pieces, and what the gap removed is logged exactly: the kept
/// pieces' exact volumes plus the logged volume give the parent's.
#[test]
fn tau_max_splits_in_two_and_logs_the_gap() {
    let mut s = parse_scene(&crush_scene(
        2500,
        json!({"every": 10, "criterion": "tau_max", "f0": 2e6}),
    ))
    .unwrap()
    .scene;
    let v0 = s.bodies[2].volume.clone();
    while s.breakages.is_empty() && s.step < 2500 {
        s.advance().unwrap();
    }
    let b = s.breakages.first().expect("the grain never broke").clone();
    assert_eq!(b.pieces.len(), 2, "{b:?}");
    let kept: rug::Rational = b
        .pieces
        .iter()
        .map(|&p| s.bodies[p].volume.clone())
        .fold(rug::Rational::new(), |a, x| a + x);
    let removed = rug::Rational::from(&v0 - &kept);
    assert!(removed > 0, "a 2e-8 m gap removes a slab");
    assert_eq!(
        polyoracle::exact::rational_to_f64(&removed),
        b.removed_volume,
        "the logged volume is the exact difference, rounded once"
    );
    // The slab is about gap x the cut's area: far below a thousandth of the grain.
    assert!(b.removed_volume < 1e-3 * polyoracle::exact::rational_to_f64(&v0));
    // Bad crushing parameters are named.
    for (c, field) in [
        (json!({"criterion": "tau_max", "gap": -1}), "crushing.gap"),
        (
            json!({"criterion": "paper", "shear_f0": 1e6}),
            "crushing.shear_f0",
        ),
        (
            json!({"criterion": "tau_max", "shear_r0": 1}),
            "crushing.shear_r0",
        ),
        (json!({"criterion": "max"}), "crushing.criterion"),
    ] {
        let e = match parse_scene(&crush_scene(1, c)) {
            Ok(_) => panic!("{field}: accepted"),
            Err(e) => e.to_string(),
        };
        assert!(e.contains(field), "{e}");
    }
}
