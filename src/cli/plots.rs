//! The picture commands: `plot` (columns of CSV files as lines in one PNG) and `picture`
//! (scene states as shaded 3D views or exact cross-sections).

use super::failure::{Failure, OrFailure, Status};
use super::scene::read_scene_file;
use super::{labels_for, per_file};
use clap::Args;
use polyoracle::dem::Motion;
use polyoracle::exact::parse_decimal_exact;
use polyoracle::report::{Drawn, Panel, section_png, view_png};
use polyoracle::report::{csv_series, line_chart, png_atomically};
use std::path::PathBuf;

/// Plot columns of CSV files (e.g. a run's bodies.csv beside YADE's) as lines in one PNG.
///
/// Example: `polyoracle plot out/bodies.csv golden/yade/scenes/drop.csv --x time --y z
/// --where body=1 --labels polyoracle,YADE -o drop-z.png`. With `--x-scale 1e3 --x-label
/// "displacement (mm)"` a column in metres is drawn in millimetres (the scales multiply the
/// values as read, in f64: a picture, not an output to compare).
#[derive(Args)]
pub struct Plot {
    /// CSV files with a header row, one series each.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Column for the horizontal axis.
    #[arg(long, default_value = "time")]
    x: String,
    /// Column to plot.
    #[arg(long)]
    y: String,
    /// Keep only rows with COLUMN=VALUE (repeatable).
    #[arg(long = "where", value_name = "COLUMN=VALUE")]
    filters: Vec<String>,
    /// Comma-separated labels, one per file (default: the file names).
    #[arg(long)]
    labels: Option<String>,
    /// Chart title (default: the y column).
    #[arg(long)]
    title: Option<String>,
    /// Multiply the x values by F before drawing (e.g. 1e3 for metres drawn in millimetres).
    #[arg(
        long,
        value_name = "F",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    x_scale: f64,
    /// Multiply the y values by F before drawing.
    #[arg(
        long,
        value_name = "F",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    y_scale: f64,
    /// Label of the horizontal axis (default: the x column).
    #[arg(long, value_name = "TEXT")]
    x_label: Option<String>,
    /// Label of the vertical axis (default: the y column).
    #[arg(long, value_name = "TEXT")]
    y_label: Option<String>,
    /// Output PNG.
    #[arg(short, long)]
    output: PathBuf,
}

impl Plot {
    pub fn run(self) -> Result<Status, Failure> {
        let filters: Vec<(String, String)> = self
            .filters
            .iter()
            .map(|f| {
                f.split_once('=')
                    .map(|(a, b)| (a.to_string(), b.to_string()))
                    .ok_or_else(|| {
                        Failure::input(format!("--where: expected COLUMN=VALUE, got {f:?}"))
                    })
            })
            .collect::<Result<_, _>>()?;
        for (flag, f) in [("--x-scale", self.x_scale), ("--y-scale", self.y_scale)] {
            if !f.is_finite() || f == 0.0 {
                return Err(Failure::input(format!(
                    "{flag}: expected a finite nonzero number, got {f}"
                )));
            }
        }
        let labels = labels_for(&self.files, self.labels)?;
        let (x, y) = (&self.x, &self.y);
        let mut series = Vec::new();
        for (f, label) in self.files.iter().zip(labels) {
            let points = csv_series(f, x, y, &filters).or_input()?;
            let scaled = points
                .into_iter()
                .map(|(a, b)| (a * self.x_scale, b * self.y_scale))
                .collect();
            series.push((label, scaled));
        }
        let title = self.title.unwrap_or_else(|| y.clone());
        let x_label = self.x_label.as_deref().unwrap_or(x);
        let y_label = self.y_label.as_deref().unwrap_or(y);
        png_atomically(&self.output, |p| {
            line_chart(p, &title, x_label, y_label, &series)
        })
        .or_failed()?;
        say!("plot written to {}", self.output.display());
        Ok(Status::Done)
    }
}

/// Pictures of scene states (a scene file, or a run's checkpoint.json / final.json), one
/// panel per file: a shaded 3D view, or with --section Y the cross-section by the plane y = Y.
///
/// Free bodies are coloured by index, fixed and prescribed ones pale. Example:
/// `polyoracle picture scene.json out/final.json --titles before,after -o crush.png`.
#[derive(Args)]
pub struct Picture {
    /// Scene files or checkpoints.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Comma-separated panel titles (default: the file names).
    #[arg(long)]
    titles: Option<String>,
    /// Direction towards the viewer, X,Y,Z (z is up).
    #[arg(long, default_value = "1,-1.6,0.9", value_name = "X,Y,Z")]
    eye: String,
    /// Draw the cross-section by the plane y = Y (exact decimal) instead of the 3D view.
    #[arg(long, value_name = "Y")]
    section: Option<String>,
    /// Leave out fixed and prescribed bodies (plates, walls).
    #[arg(long)]
    free_only: bool,
    /// Picture width in pixels.
    #[arg(long, default_value_t = 1600)]
    width: u32,
    /// Output PNG.
    #[arg(short, long)]
    output: PathBuf,
}

impl Picture {
    pub fn run(self) -> Result<Status, Failure> {
        let titles = per_file(&self.files, self.titles, "--titles", "titles", |f| {
            f.display().to_string()
        })?;
        let eye: Vec<f64> = self
            .eye
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .or_input_at("--eye")?;
        let eye: [f64; 3] = eye
            .try_into()
            .ok()
            .filter(|e: &[f64; 3]| e.iter().all(|x| x.is_finite()) && e.iter().any(|x| *x != 0.0))
            .ok_or_else(|| Failure::input("--eye: expected three finite numbers, not all zero"))?;
        let scenes = self
            .files
            .iter()
            .map(|f| read_scene_file(f, false).map(|f| f.scene))
            .collect::<Result<Vec<_>, _>>()?;
        let free_only = self.free_only;
        let shapes: Vec<Vec<_>> = scenes
            .iter()
            .map(|s| {
                s.bodies
                    .iter()
                    .enumerate()
                    .filter(|(_, b)| b.active && !(free_only && b.motion != Motion::Free))
                    .map(|(i, b)| (i, b.motion != Motion::Free, b.world_shape()))
                    .collect()
            })
            .collect();
        let panels: Vec<Panel> = shapes
            .iter()
            .zip(titles)
            .map(|(s, title)| Panel {
                title,
                bodies: s
                    .iter()
                    .map(|(i, pale, shape)| Drawn {
                        shape,
                        colour: *i,
                        pale: *pale,
                    })
                    .collect(),
            })
            .collect();
        let (output, width) = (&self.output, self.width);
        match self.section {
            Some(y) => {
                let y = parse_decimal_exact(&y).or_input_at("--section")?;
                png_atomically(output, |p| section_png(p, &panels, &y, width))
            }
            None => png_atomically(output, |p| view_png(p, &panels, eye, width)),
        }
        .or_failed()?;
        eprintln!("picture written to {}", output.display());
        Ok(Status::Done)
    }
}
