//! Pictures of bodies for people: a shaded 3D view and a planar cross-section, PNG.
//!
//! - **3D view** ([`view_png`]): orthographic projection along a view direction; each body's
//!   front faces (outward normal towards the viewer: for a convex body exactly the visible ones,
//!   so a body never hides part of itself wrongly) filled with its colour, Lambert-shaded, edges
//!   drawn. Bodies are painted back to front by the depth of their vertex mean: between bodies
//!   this painter's order is an approximation (interpenetrating or interlocked bodies can be drawn
//!   in the wrong order where they overlap on screen), acceptable for a picture.
//! - **Cross-section** ([`section_png`]): every body cut by a vertical plane; the section polygon
//!   is the exact face that [`ConvexPolyhedron::clip`] creates on the plane, rounded to f64 into a
//!   `geo_types::Polygon`, drawn in the plane's 2D coordinates.
//!
//! The inputs are f64 roundings of exact shapes; nothing here feeds a golden file.

use crate::exact::{Plane, rational_to_f64};
use crate::geometry::ConvexPolyhedron;
use geo_types::{Coord, LineString, Polygon as GeoPolygon};
use plotters::prelude::*;
use rug::Rational;
use std::path::Path;

/// A body to draw: its exact world shape and a colour index.
pub struct Drawn<'a> {
    /// The shape.
    pub shape: &'a ConvexPolyhedron,
    /// Index into the palette (e.g. the body's index, or its parent's for pieces).
    pub colour: usize,
    /// Drawn pale (e.g. plates and walls).
    pub pale: bool,
}

/// One picture panel: a title and the bodies.
pub struct Panel<'a> {
    /// Caption of the panel.
    pub title: String,
    /// The bodies.
    pub bodies: Vec<Drawn<'a>>,
}

/// The palette of the pictures (and, reordered, of the charts).
pub(super) const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(127, 127, 127),
];

fn colour(d: &Drawn, shade: f64) -> RGBColor {
    let c = if d.pale {
        RGBColor(200, 200, 205)
    } else {
        PALETTE[d.colour % PALETTE.len()]
    };
    let f = |x: u8| ((x as f64) * shade).round().clamp(0.0, 255.0) as u8;
    RGBColor(f(c.0), f(c.1), f(c.2))
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

/// A face as f64 corners and its outward unit normal.
type FaceF64 = (Vec<[f64; 3]>, [f64; 3]);

/// The faces as f64 corners and outward normals (f64 of the exact plane's coefficients).
fn faces_f64(p: &ConvexPolyhedron) -> Vec<FaceF64> {
    let v: Vec<[f64; 3]> = p.vertices().iter().map(|x| x.to_f64()).collect();
    p.faces()
        .iter()
        .map(|f| {
            let k = f.plane.coefficients();
            let scale = f.plane.normal_bits().saturating_sub(60);
            let n = [0, 1, 2].map(|i| (k[i].clone() >> scale).to_f64());
            (f.corners.iter().map(|&i| v[i]).collect(), unit(n))
        })
        .collect()
}

/// Shaded 3D views, one panel each side by side, seen from `eye` (a direction towards the
/// viewer, e.g. [1, -1.6, 0.9]) with z up; all panels share one scale so they compare.
pub fn view_png(path: &Path, panels: &[Panel], eye: [f64; 3], width: u32) -> Result<(), String> {
    let at = |e: String| format!("{}: {e}", path.display());
    let w = unit(eye);
    let up = [0.0, 0.0, 1.0];
    let right = unit(cross(up, w));
    let upv = cross(w, right);
    let light = unit([0.4, -0.5, 1.0]);
    let faces: Vec<Vec<(usize, Vec<FaceF64>)>> = panels
        .iter()
        .map(|p| {
            p.bodies
                .iter()
                .enumerate()
                .map(|(i, d)| (i, faces_f64(d.shape)))
                .collect()
        })
        .collect();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for panel in &faces {
        for (_, fs) in panel {
            for (c, _) in fs {
                for x in c {
                    let s = [dot(*x, right), dot(*x, upv)];
                    for k in 0..2 {
                        lo[k] = lo[k].min(s[k]);
                        hi[k] = hi[k].max(s[k]);
                    }
                }
            }
        }
    }
    if !(lo[0].is_finite() && lo[1].is_finite()) {
        return Err(at("nothing to draw".into()));
    }
    let n = panels.len().max(1) as u32;
    let panel_w = width / n;
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]) * 1.08;
    let panel_h = panel_w;
    let root = BitMapBackend::new(path, (panel_w * n, panel_h + 30)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| at(e.to_string()))?;
    let areas = root.split_evenly((1, n as usize));
    let mid = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
    for ((area, panel), fs) in areas.iter().zip(panels).zip(&faces) {
        area.titled(&panel.title, ("sans-serif", 22))
            .map_err(|e| at(e.to_string()))?;
        let px = |x: [f64; 3]| -> (i32, i32) {
            let s = [dot(x, right) - mid[0], dot(x, upv) - mid[1]];
            (
                (panel_w as f64 * (0.5 + s[0] / span)).round() as i32,
                (30.0 + panel_h as f64 * (0.5 - s[1] / span)).round() as i32,
            )
        };
        let mut order: Vec<(f64, usize)> = fs
            .iter()
            .map(|(i, f)| {
                let (mut s, mut k) = (0.0f64, 0.0f64);
                for (c, _) in f {
                    for x in c {
                        s += dot(*x, w);
                        k += 1.0;
                    }
                }
                (s / k.max(1.0), *i)
            })
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (_, i) in order {
            let d = &panel.bodies[i];
            for (c, nrm) in &fs[i].1 {
                if dot(*nrm, w) <= 0.0 {
                    continue;
                }
                let shade = 0.45 + 0.55 * dot(*nrm, light).max(0.0);
                let pts: Vec<(i32, i32)> = c.iter().map(|x| px(*x)).collect();
                area.draw(&Polygon::new(pts.clone(), colour(d, shade).filled()))
                    .map_err(|e| at(e.to_string()))?;
                let mut ring = pts;
                ring.push(ring[0]);
                area.draw(&PathElement::new(ring, BLACK.mix(0.6)))
                    .map_err(|e| at(e.to_string()))?;
            }
        }
    }
    root.present().map_err(|e| at(e.to_string()))
}

/// The section of `p` by the plane `a . x = c` (a exact, c exact), as the exact face the clip
/// creates there, rounded to f64 and expressed in the 2D coordinates (x . u, x . v); `None` when
/// the plane misses the interior.
pub fn section(
    p: &ConvexPolyhedron,
    normal: [i64; 3],
    offset: &Rational,
    u: [f64; 3],
    v: [f64; 3],
) -> Option<GeoPolygon<f64>> {
    let plane = Plane::from_rationals(&[
        Rational::from(normal[0]),
        Rational::from(normal[1]),
        Rational::from(normal[2]),
        Rational::from(-offset),
    ])?;
    let (below, _) = p.clip(&plane);
    let below = below?;
    let face = below.faces().iter().find(|f| f.plane == plane)?;
    let ring: Vec<Coord<f64>> = face
        .corners
        .iter()
        .map(|&i| {
            let x = below.vertices()[i].to_f64();
            Coord {
                x: dot(x, u),
                y: dot(x, v),
            }
        })
        .collect();
    Some(GeoPolygon::new(LineString::from(ring), vec![]))
}

/// Cross-sections by the vertical plane y = `y` (exact), one panel each, drawn in (x, z) with a
/// shared scale.
pub fn section_png(path: &Path, panels: &[Panel], y: &Rational, width: u32) -> Result<(), String> {
    let at = |e: String| format!("{}: {e}", path.display());
    let (u, v) = ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]);
    let polys: Vec<Vec<(usize, GeoPolygon<f64>)>> = panels
        .iter()
        .map(|p| {
            p.bodies
                .iter()
                .enumerate()
                .filter_map(|(i, d)| section(d.shape, [0, 1, 0], y, u, v).map(|s| (i, s)))
                .collect()
        })
        .collect();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for (_, s) in polys.iter().flatten() {
        for c in s.exterior().coords() {
            lo = [lo[0].min(c.x), lo[1].min(c.y)];
            hi = [hi[0].max(c.x), hi[1].max(c.y)];
        }
    }
    if !lo[0].is_finite() {
        return Err(at(format!(
            "the plane y = {} cuts no body",
            rational_to_f64(y)
        )));
    }
    let n = panels.len().max(1) as u32;
    let panel_w = width / n;
    let aspect = (hi[1] - lo[1]) / (hi[0] - lo[0]).max(f64::MIN_POSITIVE);
    let panel_h = ((panel_w as f64) * aspect.clamp(0.2, 3.0)).round() as u32 + 40;
    let root = BitMapBackend::new(path, (panel_w * n, panel_h + 30)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| at(e.to_string()))?;
    let areas = root.split_evenly((1, n as usize));
    let sx = (panel_w as f64 - 40.0) / (hi[0] - lo[0]).max(f64::MIN_POSITIVE);
    let sy = (panel_h as f64 - 40.0) / (hi[1] - lo[1]).max(f64::MIN_POSITIVE);
    let s = sx.min(sy);
    for ((area, panel), ps) in areas.iter().zip(panels).zip(&polys) {
        area.titled(&panel.title, ("sans-serif", 22))
            .map_err(|e| at(e.to_string()))?;
        let px = |c: &Coord<f64>| -> (i32, i32) {
            (
                (20.0 + (c.x - lo[0]) * s).round() as i32,
                (30.0 + panel_h as f64 - 20.0 - (c.y - lo[1]) * s).round() as i32,
            )
        };
        for (i, poly) in ps {
            let d = &panel.bodies[*i];
            let pts: Vec<(i32, i32)> = poly.exterior().coords().map(px).collect();
            area.draw(&Polygon::new(pts.clone(), colour(d, 1.0).filled()))
                .map_err(|e| at(e.to_string()))?;
            area.draw(&PathElement::new(pts, BLACK.mix(0.7)))
                .map_err(|e| at(e.to_string()))?;
        }
    }
    root.present().map_err(|e| at(e.to_string()))
}
