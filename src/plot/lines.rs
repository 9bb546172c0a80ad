//! A generic figure of stacked panels of line series (used by the mobile-manipulator run):
//! each panel has its axes' names and series `(name, points, dashed)`.

use std::path::Path;

use plotters::chart::ChartBuilder;
use plotters::coord::Shift;
use plotters::prelude::{BLACK, DrawingArea, DrawingBackend, LineSeries, PathElement, WHITE};
use plotters::style::{Color, IntoFont};

use super::PlotError;
use super::render::{DrawFail, Figure, Target, write_png_and_svg};
use super::style::{self, REFERENCE};

/// One series: its name, its points, and whether it is a reference (grey, dashed).
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label.
    pub name: String,
    /// `(x, y)` points; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// Draw as a reference: grey and dashed.
    pub reference: bool,
}

/// One panel of a [`plot_panels`] figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Caption above the panel.
    pub caption: String,
    /// X axis description.
    pub x_label: String,
    /// Y axis description.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
    /// The same range on both axes (paths in a plane).
    pub equal_aspect: bool,
}

struct Panels<'a> {
    title: &'a str,
    panels: &'a [Panel],
}

fn extent(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let pts = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|(x, y)| x.is_finite() && y.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 > x1 {
        return ((0.0, 1.0), (0.0, 1.0));
    }
    let pad = |a: f64, b: f64| {
        let d = ((b - a) * 0.05).max(1e-6);
        (a - d, b + d)
    };
    let (mut xr, mut yr) = (pad(x0, x1), pad(y0, y1));
    if panel.equal_aspect {
        let (dx, dy) = (xr.1 - xr.0, yr.1 - yr.0);
        if dx > dy {
            let c = 0.5 * (yr.0 + yr.1);
            yr = (c - 0.5 * dx, c + 0.5 * dx);
        } else {
            let c = 0.5 * (xr.0 + xr.1);
            xr = (c - 0.5 * dy, c + 0.5 * dy);
        }
    }
    (xr, yr)
}

impl Figure for Panels<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        _target: Target,
    ) -> Result<(), DrawFail> {
        root.fill(&WHITE)?;
        let root = root.titled(self.title, ("sans-serif", style::TITLE_SIZE).into_font())?;
        let cols = if self.panels.len() > 3 { 2 } else { 1 };
        let rows = self.panels.len().div_ceil(cols);
        let areas = root.split_evenly((rows, cols));
        for (panel, area) in self.panels.iter().zip(areas) {
            let ((x0, x1), (y0, y1)) = extent(panel);
            let mut chart = ChartBuilder::on(&area)
                .caption(&panel.caption, ("sans-serif", style::CAPTION_SIZE))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(x0..x1, y0..y1)?;
            chart
                .configure_mesh()
                .x_desc(&panel.x_label)
                .y_desc(&panel.y_label)
                .label_style(("sans-serif", style::TICK_SIZE))
                .axis_desc_style(("sans-serif", style::AXIS_SIZE))
                .draw()?;
            let mut run = 0;
            for s in &panel.series {
                let color = if s.reference {
                    REFERENCE
                } else {
                    run += 1;
                    style::run_color(run - 1)
                };
                let pts = s
                    .points
                    .iter()
                    .copied()
                    .filter(|(x, y)| x.is_finite() && y.is_finite());
                let stroke = color.stroke_width(2);
                if s.reference {
                    // Dashes: every other short run of points.
                    let all: Vec<(f64, f64)> = pts.collect();
                    for (i, chunk) in all.chunks(6).enumerate() {
                        if i % 2 == 0 {
                            chart.draw_series(LineSeries::new(chunk.to_vec(), stroke))?;
                        }
                    }
                    chart
                        .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
                        .label(s.name.clone())
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], stroke));
                } else {
                    chart
                        .draw_series(LineSeries::new(pts, stroke))?
                        .label(s.name.clone())
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], stroke));
                }
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", style::LEGEND_SIZE))
                .draw()?;
        }
        Ok(())
    }
}

/// Draws `panels` under `title` into `<out_base>.png` and `<out_base>.svg`.
///
/// # Errors
///
/// [`PlotError::NoData`] if no panel has a finite point; [`PlotError::Io`],
/// [`PlotError::Font`] or [`PlotError::Draw`] if the files cannot be written.
pub fn plot_panels(out_base: &Path, title: &str, panels: &[Panel]) -> Result<(), PlotError> {
    let any = panels
        .iter()
        .flat_map(|p| p.series.iter().flat_map(|s| s.points.iter()))
        .any(|(x, y)| x.is_finite() && y.is_finite());
    if !any {
        return Err(PlotError::NoData {
            path: out_base.to_path_buf(),
            what: "no finite point in any panel".into(),
        });
    }
    write_png_and_svg(out_base, &Panels { title, panels })
}
