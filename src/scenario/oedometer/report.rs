//! The report over the finished variants: the load-displacement chart (with YADE's runs when
//! present), breakages and removed mass against the load, cross-sections and 3D views.

use super::super::config::Config;
use super::drivers::LOAD_HEAD;
use super::{
    OedometerError, Res, io, is_grain, read_json, read_rows, restore, root_of, variant_name,
};
use crate::dem::file::parse_scene;
use crate::dem::scene::Scene;
use crate::fs::write_atomically;
use crate::geometry::ConvexPolyhedron;
use rug::Rational;
use std::path::{Path, PathBuf};

/// A row of a series CSV: its numeric cells by column.
type Row = std::collections::BTreeMap<String, f64>;

/// One variant's finished load stage in `out`, by f0.
fn finished_variants(cfg: &Config, out: &Path) -> Vec<(f64, String, PathBuf)> {
    cfg.f0
        .iter()
        .map(|&f0| (f0, variant_name(f0), out.join(variant_name(f0))))
        .filter(|(_, _, d)| d.join("final.json").exists())
        .collect()
}

/// The scenes of a variant's three snapshots: start of loading, peak, after unloading.
fn snapshots(dir: &Path) -> Res<Vec<(String, Scene)>> {
    let start = parse_scene(&read_json(&dir.join("stage.json"))?).map_err(OedometerError::Scene)?;
    Ok(vec![
        ("start of loading".to_string(), start.scene),
        (
            "peak load".to_string(),
            restore(&dir.join("peak.json"))?.scene,
        ),
        (
            "after unloading".to_string(),
            restore(&dir.join("final.json"))?.scene,
        ),
    ])
}

fn pictures(dir: &Path, label: &str) -> Res<()> {
    use crate::report::plot::png_atomically;
    use crate::report::render::{Drawn, Panel, section_png, view_png};
    let snaps = snapshots(dir)?;
    let shapes: Vec<Vec<(usize, bool, bool, ConvexPolyhedron)>> = snaps
        .iter()
        .map(|(_, s)| {
            s.bodies
                .iter()
                .enumerate()
                .filter(|(_, b)| b.active)
                .map(|(i, b)| {
                    let grain = is_grain(b);
                    (root_of(s, i), !grain, grain, b.world_shape())
                })
                .collect()
        })
        .collect();
    let panels = |grains_only: bool| -> Vec<Panel> {
        snaps
            .iter()
            .zip(&shapes)
            .map(|((title, _), sh)| Panel {
                title: format!("{label}: {title}"),
                bodies: sh
                    .iter()
                    .filter(|(_, _, grain, _)| *grain || !grains_only)
                    .map(|(c, pale, _, shape)| Drawn {
                        shape,
                        colour: *c,
                        pale: *pale,
                    })
                    .collect(),
            })
            .collect()
    };
    let fail = OedometerError::Failed;
    let p = dir.join("section.png");
    png_atomically(&p, |q| {
        section_png(q, &panels(false), &Rational::new(), 1800)
    })
    .map_err(fail)?;
    let p = dir.join("view.png");
    png_atomically(&p, |q| view_png(q, &panels(true), [1.0, -1.6, 0.9], 1800)).map_err(fail)?;
    Ok(())
}

const DISPLACEMENT_MM: &str = "plate displacement (mm)";
const LOAD_KN: &str = "applied load (kN)";

/// The points `(x * xs, y * ys)` of the series rows that have both columns.
fn points(rows: &[Row], x: &str, xs: f64, y: &str, ys: f64) -> Vec<(f64, f64)> {
    rows.iter()
        .filter_map(|r| Some((r.get(x)? * xs, r.get(y)? * ys)))
        .collect()
}

/// The load-displacement curve of a stage's series: (displacement in mm, applied load in kN).
fn load_displacement(rows: &[Row]) -> Vec<(f64, f64)> {
    points(rows, "displacement", 1e3, "applied_force", 1e-3)
}

/// The report of one load stage run from its file into `out` ([`super::run_load_stage`]):
/// `load_displacement.png` (its applied load against the plate's displacement), `section.png`
/// and `view.png` at its three snapshots, titled with the stage's `name`.
pub fn stage_report(out: &Path, name: &str) -> Res<()> {
    use crate::report::plot::{line_chart, png_atomically};
    let rows = read_rows(&out.join("series.csv"))?;
    let title = format!("oedometer stage {name}: load against displacement");
    let series = [(name.to_string(), load_displacement(&rows))];
    png_atomically(&out.join("load_displacement.png"), |q| {
        line_chart(q, &title, DISPLACEMENT_MM, LOAD_KN, &series)
    })
    .map_err(OedometerError::Failed)?;
    pictures(out, name)
}

/// The report over the finished variants in `out` (and YADE's runs in `out/yade/<variant>.csv`):
/// `load_displacement.csv` (all rows, with variant and engine columns), `load_displacement.png`
/// and `.svg` (applied load against plate displacement), `breakages.png` and `removed_mass.png`
/// (against the applied load), and per variant `section.png` (vertical cross-section y = 0,
/// exact sections rounded) and `view.png` (the grains in 3D) at the three snapshots.
pub fn report(cfg: &Config, out: &Path) -> Res<()> {
    use crate::report::plot::{line_chart, png_atomically};
    let variants = finished_variants(cfg, out);
    if variants.is_empty() {
        return Err(OedometerError::Failed(format!(
            "{}: no finished load stage to report",
            out.display()
        )));
    }
    let mut csv = format!("variant,engine,{LOAD_HEAD}");
    let (mut ld, mut br, mut rm) = (Vec::new(), Vec::new(), Vec::new());
    let density = cfg.ballast.density;
    for (f0, name, dir) in &variants {
        let mpa = f0 / 1e6;
        for (engine, path) in [
            ("polyoracle", dir.join("series.csv")),
            ("yade", out.join("yade").join(format!("{name}.csv"))),
        ] {
            if !path.exists() {
                continue;
            }
            let text = std::fs::read_to_string(&path).map_err(io(&path))?;
            for line in text.lines().skip(1) {
                csv.push_str(&format!("{name},{engine},{line}\n"));
            }
            let rows = read_rows(&path)?;
            let label = format!("{engine}, f0 = {mpa} MPa");
            ld.push((label.clone(), load_displacement(&rows)));
            let against_load = |y: &str, ys: f64| points(&rows, "applied_force", 1e-3, y, ys);
            br.push((label.clone(), against_load("breakages", 1.0)));
            rm.push((label, against_load("removed_volume", density * 1e3)));
        }
        pictures(dir, &format!("{} {name}", cfg.name))?;
    }
    let p = out.join("load_displacement.csv");
    write_atomically(&p, &csv).map_err(io(&p))?;
    let charts = [
        (
            "load_displacement.png",
            "load against displacement",
            DISPLACEMENT_MM,
            LOAD_KN,
            &ld,
        ),
        (
            "load_displacement.svg",
            "load against displacement",
            DISPLACEMENT_MM,
            LOAD_KN,
            &ld,
        ),
        (
            "breakages.png",
            "breakages against load",
            LOAD_KN,
            "breakages (cumulative)",
            &br,
        ),
        (
            "removed_mass.png",
            "mass removed (fragments below min_volume) against load",
            LOAD_KN,
            "removed mass (g)",
            &rm,
        ),
    ];
    for (file, what, x, y, series) in charts {
        let title = format!("oedometer {}: {what}", cfg.name);
        png_atomically(&out.join(file), |q| line_chart(q, &title, x, y, series))
            .map_err(OedometerError::Failed)?;
    }
    Ok(())
}
