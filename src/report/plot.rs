//! PNG plots (plotters, bitmap backend; text through the system's fonts via fontconfig, e.g.
//! Debian's `fonts-dejavu-core`). Drawing errors come back as messages naming the file; nothing
//! here panics on bad data (non-finite values are left out and counted in the caption).

use super::grain_stats::{GrainSet, QUANTITIES, Quantity};
use plotters::prelude::*;
use std::path::Path;

/// Draws a picture through `draw` into a temporary file beside `path` (with `path`'s extension,
/// which the encoder needs; `.png` if none), then renames it onto `path`: an existing picture is replaced only by a
/// complete one, and a failed drawing leaves nothing behind.
pub fn png_atomically(
    path: &Path,
    draw: impl FnOnce(&Path) -> Result<(), String>,
) -> Result<(), String> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("png");
    let at = |e: std::io::Error| format!("{}: {e}", path.display());
    let (tmp, file) = crate::fs::TempFile::create(path, Some(ext)).map_err(at)?;
    drop(file);
    draw(tmp.path())?;
    tmp.commit().map_err(at)
}

/// Colours of the sets, in order: the pictures' palette ([`super::render::PALETTE`]) in the
/// charts' order.
const COLOURS: [RGBColor; 6] = {
    use super::render::PALETTE as P;
    [P[0], P[3], P[2], P[4], P[1], P[5]]
};

/// The legend mark of a set drawn as bars of `colour`.
fn swatch(colour: RGBColor, (x, y): (i32, i32)) -> Rectangle<(i32, i32)> {
    Rectangle::new([(x, y - 6), (x + 16, y + 6)], colour.mix(0.6).filled())
}

/// The legend of `chart`'s labelled series at `position`, in the one style of these charts.
fn draw_legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    font_size: u32,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", font_size))
        .position(position)
        .draw()
        .map_err(|e| e.to_string())
}

/// Bins of one quantity over all sets: (edges, per set the fraction of its grains in each bin).
fn bins(q: &Quantity, sets: &[GrainSet]) -> Option<(Vec<f64>, Vec<Vec<f64>>)> {
    let all: Vec<f64> = sets
        .iter()
        .flat_map(|s| s.stats.iter().map(q.get))
        .filter(|x| x.is_finite())
        .collect();
    let lo = all.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = all.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !lo.is_finite() {
        return None;
    }
    let edges: Vec<f64> = if q.integer {
        ((lo as i64)..=(hi as i64 + 1))
            .map(|k| k as f64 - 0.5)
            .collect()
    } else {
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            (lo - 0.5, lo + 0.5)
        };
        let n = 24;
        (0..=n)
            .map(|k| lo + (hi - lo) * k as f64 / n as f64)
            .collect()
    };
    let nb = edges.len() - 1;
    let fractions = sets
        .iter()
        .map(|s| {
            let mut c = vec![0.0; nb];
            let vals: Vec<f64> = s
                .stats
                .iter()
                .map(q.get)
                .filter(|x| x.is_finite())
                .collect();
            for x in &vals {
                let k = edges.partition_point(|e| e <= x).clamp(1, nb) - 1;
                c[k] += 1.0;
            }
            let n = vals.len().max(1) as f64;
            c.iter().map(|x| x / n).collect()
        })
        .collect();
    Some((edges, fractions))
}

/// The top of a histogram's fraction axis: the largest fraction and 15 % room above it.
fn fraction_axis_top(fractions: &[Vec<f64>]) -> f64 {
    fractions
        .iter()
        .flatten()
        .copied()
        .fold(0.0, f64::max)
        .max(1e-9)
        * 1.15
}

/// A white PNG picture of `size` pixels at `path` under `title`: the area below the title.
fn titled_png<'a>(
    path: &'a Path,
    size: (u32, u32),
    title: &str,
) -> Result<DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>, String> {
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    root.titled(title, ("sans-serif", 26))
        .map_err(|e| e.to_string())
}

/// One PNG with a histogram panel per quantity of `QUANTITIES`, the sets overlaid
/// (translucent bars, one colour per set, fractions of each set's grains).
pub fn grain_histograms(path: &Path, title: &str, sets: &[GrainSet]) -> Result<(), String> {
    let at = |e: String| format!("{}: {e}", path.display());
    let root = titled_png(path, (1600, 1000), title).map_err(at)?;
    let panels = root.split_evenly((2, 4));
    for (i, (q, area)) in QUANTITIES.iter().zip(panels.iter()).enumerate() {
        let Some((edges, fractions)) = bins(q, sets) else {
            continue;
        };
        let ymax = fraction_axis_top(&fractions);
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(edges[0]..edges[edges.len() - 1], 0.0..ymax)
            .map_err(|e| at(e.to_string()))?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_desc(q.label)
            .y_desc("fraction of grains")
            .x_labels(6)
            .y_labels(5)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| at(e.to_string()))?;
        for (k, (set, f)) in sets.iter().zip(&fractions).enumerate() {
            let colour = COLOURS[k % COLOURS.len()];
            let series = chart
                .draw_series(f.iter().enumerate().map(|(b, &y)| {
                    Rectangle::new(
                        [(edges[b], 0.0), (edges[b + 1], y)],
                        colour.mix(0.45).filled(),
                    )
                }))
                .map_err(|e| at(e.to_string()))?;
            if i == 0 {
                series
                    .label(format!("{} (n = {})", set.label, set.stats.len()))
                    .legend(move |p| swatch(colour, p));
            }
        }
        if i == 0 {
            draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 14).map_err(at)?;
        }
    }
    root.present().map_err(|e| at(e.to_string()))
}

/// A line chart of labelled series of (x, y) points, one colour each; non-finite points are left
/// out. PNG, or SVG when `path` ends in `.svg`.
pub fn line_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<(), String> {
    let at = |e: String| format!("{}: {e}", path.display());
    if path.extension().is_some_and(|e| e == "svg") {
        let root = SVGBackend::new(path, (1000, 650)).into_drawing_area();
        draw_lines(root, title, x_label, y_label, series).map_err(at)
    } else {
        let root = BitMapBackend::new(path, (1000, 650)).into_drawing_area();
        draw_lines(root, title, x_label, y_label, series).map_err(at)
    }
}

fn draw_lines<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<(), String> {
    let at = |e: String| e;
    let pts = || {
        series
            .iter()
            .flat_map(|s| s.1.iter())
            .filter(|p| p.0.is_finite() && p.1.is_finite())
    };
    let (x0, x1) = pts().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p.0), a.1.max(p.0))
    });
    let (y0, y1) = pts().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p.1), a.1.max(p.1))
    });
    if !x0.is_finite() {
        return Err(at("nothing to plot".into()));
    }
    let pad = |lo: f64, hi: f64| {
        let d = if hi > lo {
            (hi - lo) * 0.05
        } else {
            lo.abs().max(1.0) * 0.05
        };
        (lo - d, hi + d)
    };
    let ((x0, x1), (y0, y1)) = (pad(x0, x1), pad(y0, y1));
    root.fill(&WHITE).map_err(|e| at(e.to_string()))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| at(e.to_string()))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| at(e.to_string()))?;
    for (k, (label, p)) in series.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let style = ShapeStyle::from(&colour).stroke_width(if k == 0 { 3 } else { 2 });
        chart
            .draw_series(LineSeries::new(
                p.iter()
                    .copied()
                    .filter(|p| p.0.is_finite() && p.1.is_finite()),
                style,
            ))
            .map_err(|e| at(e.to_string()))?
            .label(label.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3))
            });
    }
    draw_legend(&mut chart, SeriesLabelPosition::MiddleRight, 14)?;
    root.present().map_err(|e| at(e.to_string()))
}

/// Reads `column` against `x` from a CSV file with a header row, keeping the rows where every
/// `(column, value)` filter matches (values compared as text). Errors name the file and column.
pub fn csv_series(
    path: &Path,
    x: &str,
    column: &str,
    filters: &[(String, String)],
) -> Result<Vec<(f64, f64)>, String> {
    let at = |m: String| format!("{}: {m}", path.display());
    let text = std::fs::read_to_string(path).map_err(|e| at(format!("cannot read: {e}")))?;
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let idx = |c: &str| {
        head.iter()
            .position(|h| *h == c)
            .ok_or_else(|| at(format!("no column {c:?} (columns: {})", head.join(", "))))
    };
    let (ix, iy) = (idx(x)?, idx(column)?);
    let fs: Vec<(usize, &str)> = filters
        .iter()
        .map(|(c, v)| idx(c).map(|i| (i, v.as_str())))
        .collect::<Result<_, _>>()?;
    let mut out = Vec::new();
    for (n, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        if fs.iter().any(|&(i, v)| cells.get(i) != Some(&v)) {
            continue;
        }
        let num = |i: usize| {
            cells
                .get(i)
                .and_then(|c| c.parse::<f64>().ok())
                .ok_or_else(|| {
                    at(format!(
                        "row {}: column {:?} is not a number",
                        n + 2,
                        head[i]
                    ))
                })
        };
        out.push((num(ix)?, num(iy)?));
    }
    Ok(out)
}

/// One panel of [`log_histograms`]: counts in log-scale bins (`bins_per_decade` per decade from
/// 10^`lowest_exponent`), per series `(label, bins, count, values below the bins or zero)`.
#[derive(Clone, Debug)]
pub struct HistogramPanel {
    /// Panel title (the quantity).
    pub title: String,
    /// 10^this is the lower edge of bin 0.
    pub lowest_exponent: i32,
    /// Bins per decade.
    pub bins_per_decade: i32,
    /// (label, bin counts, total count, count of zeros and values below bin 0).
    pub series: Vec<(String, Vec<u64>, u64, u64)>,
    /// A limit drawn as a vertical line.
    pub limit: Option<f64>,
}

/// One PNG of log-scale histograms (x: log10 of the value; y: fraction of each series' values),
/// series overlaid in translucent colours, a red line at each panel's limit; values that are 0
/// or below the bins are counted in the legend, not drawn.
pub fn log_histograms(path: &Path, title: &str, panels: &[HistogramPanel]) -> Result<(), String> {
    let at = |e: String| format!("{}: {e}", path.display());
    let root = titled_png(path, (1800, 1000), title).map_err(at)?;
    let areas = root.split_evenly((2, 3));
    for (p, area) in panels.iter().zip(areas.iter()) {
        let bpd = f64::from(p.bins_per_decade.max(1));
        let x_of = |k: usize| f64::from(p.lowest_exponent) + k as f64 / bpd;
        let used: Vec<usize> = p
            .series
            .iter()
            .flat_map(|s| {
                s.1.iter()
                    .enumerate()
                    .filter(|(_, n)| **n > 0)
                    .map(|(k, _)| k)
            })
            .collect();
        let (lo, hi) = match (used.iter().min(), used.iter().max()) {
            (Some(&a), Some(&b)) => ((x_of(a) - 1.0).floor(), (x_of(b + 1) + 1.0).ceil()),
            _ => (-17.0, 1.0),
        };
        let (lo, hi) = match p.limit.filter(|l| *l > 0.0).map(f64::log10) {
            Some(l) => (lo.min(l.floor() - 1.0), hi.max(l.ceil() + 1.0)),
            None => (lo, hi),
        };
        let fractions: Vec<Vec<f64>> = p
            .series
            .iter()
            .map(|s| {
                let n = s.2.max(1) as f64;
                s.1.iter().map(|&c| c as f64 / n).collect()
            })
            .collect();
        let ymax = fraction_axis_top(&fractions);
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d(lo..hi, 0.0..ymax)
            .map_err(|e| at(e.to_string()))?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_desc("log10(value)")
            .y_desc("fraction")
            .x_labels(8)
            .y_labels(5)
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(|e| at(e.to_string()))?;
        for (k, (s, f)) in p.series.iter().zip(&fractions).enumerate() {
            let colour = COLOURS[k % COLOURS.len()];
            chart
                .draw_series(
                    f.iter()
                        .enumerate()
                        .filter(|(_, y)| **y > 0.0)
                        .map(|(b, &y)| {
                            Rectangle::new(
                                [(x_of(b), 0.0), (x_of(b + 1), y)],
                                colour.mix(0.5).filled(),
                            )
                        }),
                )
                .map_err(|e| at(e.to_string()))?
                .label(format!("{} (n = {}, 0 or tiny: {})", s.0, s.2, s.3))
                .legend(move |p| swatch(colour, p));
        }
        if let Some(l) = p.limit.filter(|l| *l > 0.0) {
            let x = l.log10();
            chart
                .draw_series(LineSeries::new(
                    vec![(x, 0.0), (x, ymax)],
                    RED.stroke_width(2),
                ))
                .map_err(|e| at(e.to_string()))?
                .label(format!("limit {l:e}"))
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], RED.stroke_width(2)));
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 13).map_err(at)?;
    }
    root.present().map_err(|e| at(e.to_string()))
}
