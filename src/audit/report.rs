//! The audit report: `report.json` (`polyoracle-audit/1`), `report.md`, `histograms.png` and
//! `worst/NN.json`, one `polyoracle-cases/1` file per worst contact that `polyoracle eval`
//! reproduces. Every file is written atomically.

use super::cases::contact_case;
use super::state::{ForcesOn, NormalFrom, State, id_text};
use super::{
    BINS_PER_DECADE, Distribution, Group, LOWEST_EXPONENT, Measured, QUANTITIES, Summary,
    Thresholds, Top,
};
use crate::fs::write_atomically;
use crate::io::cases::case_file_text;
use crate::report::plot::{HistogramPanel, log_histograms};
use serde_json::{Map, Number, Value, json};
use std::fmt::Write as _;
use std::path::Path;

/// The format tag of `report.json`.
pub const REPORT_FORMAT: &str = "polyoracle-audit/1";

fn num(x: f64) -> Value {
    Number::from_f64(if x == 0.0 { 0.0 } else { x }).map_or(Value::Null, Value::Number)
}

fn opt(x: Option<f64>) -> Value {
    x.map_or(Value::Null, num)
}

fn vec3(v: [f64; 3]) -> Value {
    Value::Array(v.iter().map(|&x| num(x)).collect())
}

fn thresholds_json(t: &Thresholds) -> Value {
    let mut o = Map::new();
    for (k, q) in QUANTITIES.iter().enumerate() {
        o.insert(q.0.into(), opt(t.max[k]));
    }
    o.insert("missed".into(), json!(t.missed));
    o.insert("ghost".into(), json!(t.ghost));
    o.insert("flipped_normals".into(), json!(t.flipped_normals));
    o.insert(
        "check_above_relative_volume".into(),
        num(t.check_above_relative_volume),
    );
    Value::Object(o)
}

fn dist_json(d: &Distribution) -> Value {
    let bins: Vec<Value> = d
        .bins
        .iter()
        .enumerate()
        .filter(|(_, n)| **n > 0)
        .map(|(k, n)| json!([num(Distribution::edge(k)), n]))
        .collect();
    json!({
        "count": d.count,
        "zeros": d.zeros,
        "min": if d.count > 0 { num(d.min) } else { Value::Null },
        "mean": if d.count > 0 { num(d.sum / d.count as f64) } else { Value::Null },
        "p50_at_most": opt(d.quantile_bound(0.5)),
        "p90_at_most": opt(d.quantile_bound(0.9)),
        "p99_at_most": opt(d.quantile_bound(0.99)),
        "max": if d.count > 0 { num(d.max) } else { Value::Null },
        "histogram": {"lowest_exponent": LOWEST_EXPONENT, "bins_per_decade": BINS_PER_DECADE,
                      "below_lowest": d.below, "above_highest": d.above,
                      "beyond_f64": d.beyond_f64,
                      "bins_lower_edge_count": bins},
    })
}

fn group_json(g: &Group, t: &Thresholds) -> Value {
    let mut q = Map::new();
    for (k, (key, what)) in QUANTITIES.iter().enumerate() {
        let mut d = dist_json(&g.dists[k]);
        d["description"] = json!(what);
        d["limit"] = opt(t.max[k]);
        d["above_limit"] = json!(g.exceeding[k]);
        q.insert((*key).into(), d);
    }
    json!({"matched": g.matched, "ghost": g.ghost, "flipped_normals": g.flipped_normals,
           "quantities": q})
}

/// One audited contact as JSON (engine values as written in the state, in its conventions).
pub fn measured_json(state: &State, m: &Measured) -> Value {
    let (a, b) = m.pair;
    let mut o = Map::new();
    o.insert("kind".into(), json!(m.kind.label()));
    o.insert("a".into(), state.bodies[a].id.clone());
    o.insert("b".into(), state.bodies[b].id.clone());
    o.insert("exact_outcome".into(), json!(m.outcome));
    o.insert(
        "exact".into(),
        json!({"volume": opt(m.volume), "point": m.point.map_or(Value::Null, vec3),
               "normal_a_to_b": m.normal.map_or(Value::Null, vec3),
               "normal_status": m.normal_status,
               "k_n": m.k_n.as_ref().map_or(Value::Null, |k| num(crate::exact::rational_to_f64(k)))}),
    );
    if let Some(c) = &m.engine {
        let force = match c.normal_force {
            None => Value::Null,
            Some(super::state::EngineForce::Scalar(x)) => num(x),
            Some(super::state::EngineForce::Vector(v)) => vec3(v),
        };
        let flags: Value = c
            .flags
            .as_deref()
            .and_then(|f| serde_json::from_str(f).ok())
            .unwrap_or(Value::Null);
        o.insert(
            "engine".into(),
            json!({"contact": c.ordinal, "volume": num(c.volume), "point": vec3(c.point),
                   "normal": vec3(c.normal), "normal_force": force,
                   "shear_force": c.shear_force.map_or(Value::Null, vec3),
                   "k_n": opt(c.k_n), "flags": flags}),
        );
    }
    o.insert(
        "relative_volume".into(),
        err_json(m, 4, Some(m.relative_volume)),
    );
    let mut e = Map::new();
    for (k, q) in QUANTITIES.iter().enumerate() {
        e.insert(q.0.into(), err_json(m, k, m.errors[k]));
    }
    o.insert("errors".into(), Value::Object(e));
    o.insert("flipped_normal".into(), json!(m.flipped));
    o.insert("checked".into(), json!(m.checked));
    o.insert("severity".into(), num(m.severity));
    o.insert("worst_quantity".into(), json!(m.worst_quantity));
    Value::Object(o)
}

fn listed(state: &State, t: &Top, count: u64) -> Value {
    let items: Vec<Value> = t
        .items
        .iter()
        .map(|(_, m)| measured_json(state, m))
        .collect();
    json!({"count": count, "listed": items})
}

/// The conventions of the state, for the report.
fn conventions(state: &State) -> (&'static str, &'static str) {
    (
        match state.header.normal_from {
            NormalFrom::AToB => "a_to_b",
            NormalFrom::BToA => "b_to_a",
        },
        match state.header.forces_on {
            ForcesOn::A => "a",
            ForcesOn::B => "b",
        },
    )
}

/// What an audit report is made of.
#[derive(Clone, Copy)]
pub struct Audited<'a> {
    /// The audited state file's name, as the report shows it.
    pub state_file: &'a str,
    /// The audited state.
    pub state: &'a State,
    /// The error thresholds the report compares against.
    pub thresholds: &'a Thresholds,
    /// What the audit measured.
    pub summary: &'a Summary,
    /// The state's per-contact flag the statistics are grouped by (`--by`), if any.
    pub by: Option<&'a str>,
    /// The MPFR precision of the exact recomputation, in bits.
    pub precision_bits: u32,
}

/// `report.json`.
pub fn report_json(a: &Audited) -> Value {
    let (state_file, state, t, s, by) = (a.state_file, a.state, a.thresholds, a.summary, a.by);
    let precision_bits = a.precision_bits;
    let (nf, fo) = conventions(state);
    let h = &state.header;
    let exceeded: Vec<Value> = s
        .exceeded(t)
        .iter()
        .map(|(c, l, o, n)| json!({"check": c, "limit": num(*l), "observed": num(*o), "contacts": n}))
        .collect();
    let c = &s.counts;
    let worst: Vec<Value> = s
        .worst
        .items
        .iter()
        .enumerate()
        .map(|(k, (_, m))| {
            let mut v = measured_json(state, m);
            v["rank"] = json!(k + 1);
            v["case_file"] = json!(format!("worst/{:02}.json", k + 1));
            v
        })
        .collect();
    let by_json = match by {
        None => Value::Null,
        Some(flag) => {
            let groups: Map<String, Value> = s
                .groups
                .iter()
                .map(|(k, g)| (k.clone(), group_json(g, t)))
                .collect();
            json!({"flag": flag, "groups": groups})
        }
    };
    json!({
        "format": REPORT_FORMAT,
        "state": {"file": state_file, "engine": h.engine, "step": h.step, "time": h.time,
                  "units": h.units, "normal_from": nf, "forces_on": fo},
        "precision_bits": precision_bits,
        "thresholds": thresholds_json(t),
        "verdict": {"pass": exceeded.is_empty(), "exceeded": exceeded},
        "counts": {"bodies": c.bodies, "engine_contacts": c.engine_contacts,
                   "candidate_pairs": c.candidate_pairs, "skipped_fixed_pairs": c.skipped_fixed_pairs,
                   "pairs_evaluated": c.pairs_evaluated, "exact_overlaps": c.exact_overlaps,
                   "exact_touching": c.exact_touching, "matched": c.matched, "missed": c.missed,
                   "missed_checked": c.missed_checked, "ghost": c.ghost,
                   "flipped_normals": c.flipped_normals, "normal_undetermined": c.normal_undetermined,
                   "below_floor": c.below_floor, "force_unchecked": c.force_unchecked},
        "all": group_json(&s.all, t),
        "missed_relative_volume": dist_json(&s.missed_volume),
        "by": by_json,
        "missed": listed(state, &s.missed, c.missed),
        "ghost": listed(state, &s.ghost, c.ghost),
        "flipped_normals": listed(state, &s.flipped, c.flipped_normals),
        "worst": worst,
    })
}

/// Value `k` of `m` ([`Measured::beyond_f64`]) as JSON: beyond the f64 range, the number with
/// its true exponent.
fn err_json(m: &Measured, k: usize, x: Option<f64>) -> Value {
    match m.beyond_f64.iter().find(|(i, _)| *i == k) {
        Some((_, t)) => t.parse::<Number>().map_or(Value::Null, Value::Number),
        None => opt(x),
    }
}

/// Value `k` of `m` for a table: [`e3`], or its decimal beyond the f64 range.
fn err_md(m: &Measured, k: usize, x: Option<f64>) -> String {
    match m.beyond_f64.iter().find(|(i, _)| *i == k) {
        Some((_, t)) => t.clone(),
        None => e3(x),
    }
}

fn e3(x: Option<f64>) -> String {
    match x {
        None => "-".into(),
        Some(0.0) => "0".into(),
        Some(x) => format!("{x:.3e}"),
    }
}

fn quantity_table(out: &mut String, g: &Group, t: &Thresholds) {
    out.push_str(
        "| quantity | contacts | exact 0 | min | median <= | p90 <= | p99 <= | max | limit | above limit |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for (k, (key, _)) in QUANTITIES.iter().enumerate() {
        let d = &g.dists[k];
        let some = |x: f64| (d.count > 0).then_some(x);
        let _ = writeln!(
            out,
            "| `{key}` | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            d.count,
            d.zeros,
            e3(some(d.min)),
            e3(d.quantile_bound(0.5)),
            e3(d.quantile_bound(0.9)),
            e3(d.quantile_bound(0.99)),
            e3(some(d.max)),
            e3(t.max[k]),
            g.exceeding[k]
        );
    }
}

fn pair_text(state: &State, m: &Measured) -> String {
    format!(
        "{}, {}",
        id_text(&state.bodies[m.pair.0].id),
        id_text(&state.bodies[m.pair.1].id)
    )
}

fn flags_text(m: &Measured) -> String {
    m.engine
        .as_ref()
        .and_then(|c| c.flags.as_deref())
        .map_or(String::new(), |f| format!("`{f}`"))
}

/// `report.md`.
pub fn markdown(a: &Audited) -> String {
    let (state_file, state, t, s, by) = (a.state_file, a.state, a.thresholds, a.summary, a.by);
    let h = &state.header;
    let c = &s.counts;
    let mut out = String::new();
    let engine = match &h.engine {
        Value::Object(o) => format!(
            "{} {}",
            o.get("name").map_or(String::from("engine"), id_text),
            o.get("version").map_or(String::new(), id_text)
        ),
        Value::String(x) => x.clone(),
        _ => "engine".into(),
    };
    let _ = writeln!(
        out,
        "# Audit of {} at step {} (t = {})\n",
        engine.trim(),
        id_text(&h.step),
        id_text(&h.time)
    );
    let exceeded = s.exceeded(t);
    let _ = writeln!(
        out,
        "State `{state_file}`: {} bodies, {} contacts reported. Every pair whose boxes touch was recomputed exactly by polyoracle.\n",
        c.bodies, c.engine_contacts
    );
    if exceeded.is_empty() {
        out.push_str("**Verdict: pass** (no threshold exceeded).\n\n");
    } else {
        out.push_str("**Verdict: fail.** Exceeded:\n\n");
        for (check, limit, observed, n) in &exceeded {
            let _ = writeln!(
                out,
                "- {}",
                super::exceeded_text(check, *limit, *observed, *n)
            );
        }
        out.push('\n');
    }
    out.push_str("| pairs | count |\n|---|---:|\n");
    for (what, n) in [
        ("broad-phase candidates (boxes touch)", c.candidate_pairs),
        (
            "skipped: two fixed bodies, not reported",
            c.skipped_fixed_pairs,
        ),
        ("evaluated exactly", c.pairs_evaluated),
        ("exact overlaps (V > 0)", c.exact_overlaps),
        ("exactly touching (V = 0)", c.exact_touching),
        ("**matched**: exact overlap, reported", c.matched),
        ("**missed**: exact overlap, not reported", c.missed),
        (
            "**ghost**: reported, exactly separated or touching",
            c.ghost,
        ),
        ("**flipped normals** (matched)", c.flipped_normals),
        (
            "matched, exact normal undetermined (angle not checked)",
            c.normal_undetermined,
        ),
        (
            "matched, V / V_s at or below the floor (not checked)",
            c.below_floor,
        ),
        (
            "matched, normal force not checkable (no force or k_n)",
            c.force_unchecked,
        ),
    ] {
        let _ = writeln!(out, "| {what} | {n} |");
    }
    out.push_str("\n## Errors of the matched contacts\n\n");
    quantity_table(&mut out, &s.all, t);
    out.push_str(
        "\nQuantiles are upper bounds: the upper edge of the histogram bin (10 per decade) holding them.\n",
    );
    if let Some(flag) = by {
        let _ = writeln!(out, "\n## By `flags.{flag}`\n");
        for (k, g) in &s.groups {
            let _ = writeln!(
                out,
                "### `{flag}` = {k}: {} matched, {} ghost, {} flipped normals\n",
                g.matched, g.ghost, g.flipped_normals
            );
            quantity_table(&mut out, g, t);
            out.push('\n');
        }
    }
    out.push_str("\n![histograms](histograms.png)\n");
    let table = |out: &mut String, title: &str, top: &Top, count: u64, engine_volume: bool| {
        let _ = writeln!(out, "\n## {title}: {count}\n");
        if top.items.is_empty() {
            return;
        }
        out.push_str(if engine_volume {
            "| bodies | engine V | exact outcome | engine V / V_s | flags |\n|---|---:|---|---:|---|\n"
        } else {
            "| bodies | exact V | V / V_s | checked |\n|---|---:|---:|---|\n"
        });
        for (_, m) in top.items.iter().take(20) {
            if engine_volume {
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | {} | {} |",
                    pair_text(state, m),
                    e3(m.engine.as_ref().map(|c| c.volume)),
                    m.outcome,
                    e3(Some(m.relative_volume)),
                    flags_text(m)
                );
            } else {
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | {} |",
                    pair_text(state, m),
                    e3(m.volume),
                    e3(Some(m.relative_volume)),
                    m.checked
                );
            }
        }
        if count > 20 {
            let _ = writeln!(
                out,
                "\n(the largest 20; report.json lists up to {}, contacts.csv all)",
                super::LISTED
            );
        }
    };
    table(
        &mut out,
        "Missed contacts (exact overlap, the engine reports none)",
        &s.missed,
        c.missed,
        false,
    );
    if c.missed > 0 {
        let d = &s.missed_volume;
        let _ = writeln!(
            out,
            "\nV / V_s of the missed contacts: min {}, median <= {}, max {}.",
            e3(Some(d.min)),
            e3(d.quantile_bound(0.5)),
            e3(Some(d.max))
        );
    }
    table(
        &mut out,
        "Ghost contacts (reported; exactly separated or only touching)",
        &s.ghost,
        c.ghost,
        true,
    );
    let _ = writeln!(out, "\n## Flipped normals: {}\n", c.flipped_normals);
    if !s.flipped.items.is_empty() {
        out.push_str("| bodies | angle (deg) | flags |\n|---|---:|---|\n");
        for (_, m) in s.flipped.items.iter().take(20) {
            let _ = writeln!(
                out,
                "| {} | {} | {} |",
                pair_text(state, m),
                e3(m.errors[2]),
                flags_text(m)
            );
        }
    }
    let _ = writeln!(
        out,
        "\n## The worst {} contacts\n\nBy severity: the largest error / limit (a missed or ghost contact counts as a relative volume error of 1). Each is a case file: `polyoracle eval worst/NN.json` recomputes it.\n",
        s.worst.items.len()
    );
    if !s.worst.items.is_empty() {
        out.push_str("| # | bodies | kind | worst | severity | engine V | exact V | volume_rel | point_rel | angle (deg) | force_rel | flags |\n|---:|---|---|---|---:|---:|---:|---:|---:|---:|---:|---|\n");
        for (k, (_, m)) in s.worst.items.iter().enumerate() {
            let _ = writeln!(
                out,
                "| [{:02}](worst/{:02}.json) | {} | {} | `{}` | {} | {} | {} | {} | {} | {} | {} | {} |",
                k + 1,
                k + 1,
                pair_text(state, m),
                m.kind.label(),
                m.worst_quantity,
                if m.severity.is_finite() {
                    format!("{:.3e}", m.severity)
                } else {
                    "unbounded".into()
                },
                e3(m.engine.as_ref().map(|c| c.volume)),
                e3(m.volume),
                err_md(m, 0, m.errors[0]),
                err_md(m, 1, m.errors[1]),
                err_md(m, 2, m.errors[2]),
                err_md(m, 3, m.errors[3]),
                flags_text(m)
            );
        }
    }
    out.push_str(
        "\n## Definitions\n\nV exact intersection volume, V_s the volume of the smaller grain, d = (6 V_s / pi)^(1/3). `volume_rel` = |V_e - V| / V; `point_rel` = |p_e - p| / d; `normal_angle_deg` the angle between the engine's normal (from a to b) and the exact shell-curve normal; `normal_force_rel` = |F_e - k_n V| / (k_n V). A normal is flipped above 90 degrees. Full definitions: `src/audit/mod.rs`, format: golden/README.md (\"Audit\").\n",
    );
    out
}

/// The case file reproducing one audited contact: A and B as exact world vertices, k_n when
/// known, the engine's values and our errors under `audit` (ignored by the case reader).
pub fn case_file(state_file: &str, state: &State, rank: usize, m: &Measured) -> String {
    let (a, b) = m.pair;
    let note = format!(
        "polyoracle audit of {state_file}: {} contact of bodies {} (a) and {} (b); worst: {}",
        m.kind.label(),
        id_text(&state.bodies[a].id),
        id_text(&state.bodies[b].id),
        m.worst_quantity
    );
    let mut case = contact_case(
        format!("audit-{rank:02}"),
        note,
        m.k_n.as_ref(),
        state,
        m.pair,
    );
    case.insert("audit".into(), measured_json(state, m));
    case_file_text(&[Value::Object(case).to_string()])
}

fn panel(
    title: String,
    pick: impl Fn(&Group) -> &Distribution,
    s: &Summary,
    by: Option<&str>,
    limit: Option<f64>,
) -> HistogramPanel {
    let mut series = Vec::new();
    let groups: Vec<(&String, &Group)> = s.groups.iter().collect();
    if groups.is_empty() {
        let d = pick(&s.all);
        series.push((
            "all".to_string(),
            d.bins.clone(),
            d.count,
            d.zeros + d.below,
        ));
    } else {
        for (k, g) in groups.iter().take(4) {
            let d = pick(g);
            let label = format!("{} = {k}", by.unwrap_or("group"));
            series.push((label, d.bins.clone(), d.count, d.zeros + d.below));
        }
    }
    HistogramPanel {
        title,
        lowest_exponent: LOWEST_EXPONENT,
        bins_per_decade: BINS_PER_DECADE,
        series,
        limit,
    }
}

/// Writes report.json, report.md, histograms.png and worst/NN.json into `dir` (which exists),
/// removing worst files of an earlier run beyond the current count.
pub fn write_report(dir: &Path, a: &Audited) -> Result<(), String> {
    let (state_file, state, t, s, by) = (a.state_file, a.state, a.thresholds, a.summary, a.by);
    let io = |p: &Path, e: std::io::Error| format!("{}: {e}", p.display());
    let worst = dir.join("worst");
    std::fs::create_dir_all(&worst).map_err(|e| io(&worst, e))?;
    for (k, (_, m)) in s.worst.items.iter().enumerate() {
        let p = worst.join(format!("{:02}.json", k + 1));
        write_atomically(&p, &case_file(state_file, state, k + 1, m)).map_err(|e| io(&p, e))?;
    }
    for k in s.worst.items.len() + 1..=super::WORST {
        let p = worst.join(format!("{k:02}.json"));
        if p.exists() {
            std::fs::remove_file(&p).map_err(|e| io(&p, e))?;
        }
    }
    let j = report_json(a);
    let p = dir.join("report.json");
    let text = serde_json::to_string_pretty(&j).expect("JSON") + "\n";
    write_atomically(&p, &text).map_err(|e| io(&p, e))?;
    let p = dir.join("report.md");
    write_atomically(&p, &markdown(a)).map_err(|e| io(&p, e))?;
    let mut panels: Vec<HistogramPanel> = (0..4)
        .map(|k| {
            panel(
                QUANTITIES[k].1.to_string(),
                |g: &Group| &g.dists[k],
                s,
                by,
                t.max[k],
            )
        })
        .collect();
    let d = &s.missed_volume;
    panels.push(HistogramPanel {
        title: "missed contacts: V / V_s".into(),
        lowest_exponent: LOWEST_EXPONENT,
        bins_per_decade: BINS_PER_DECADE,
        series: vec![("missed".into(), d.bins.clone(), d.count, d.zeros + d.below)],
        limit: None,
    });
    let png = dir.join("histograms.png");
    let title = format!(
        "Audit of {}: errors of matched contacts",
        state
            .header
            .engine
            .get("name")
            .map_or_else(|| id_text(&state.header.engine), id_text)
    );
    log_histograms(&png, &title, &panels)?;
    Ok(())
}
