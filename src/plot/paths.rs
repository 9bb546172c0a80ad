//! The x–y plane (the paper's Fig. 2): the reference and each run's output path.

use std::path::Path;

use plotters::chart::ChartBuilder;
use plotters::coord::Shift;
use plotters::element::Circle;
use plotters::prelude::{BLACK, DashedLineSeries, DrawingArea, DrawingBackend, LineSeries, WHITE};
use plotters::style::Color;

use super::clip::{Rect, clip_polyline};
use super::font::FAMILY;
use super::header::{self, Header};
use super::legend::{Entry, Swatch};
use super::range::{Extent, equal_aspect, usable};
use super::render::{DrawFail, Figure, write_png_and_svg};
use super::style::{self, AXIS_SIZE, LINE_WIDTH, REFERENCE, TICK_SIZE};
use super::PlotError;
use crate::sim::Trajectory;

/// Draws the x–y plane (Fig. 2) into `<out_base>.png` and `<out_base>.svg`: the `reference`
/// path (grey, dashed) and, for each run, its output path `y = y_r + e` (the output `h(x)`),
/// with the start points marked by circles, at an equal aspect ratio (the same metres per
/// pixel on both axes); axes "x [m]" and "y [m]", and a legend with the run names.
///
/// Non-finite rows are skipped (the path breaks there).
///
/// # Errors
///
/// [`PlotError::NoData`] if `runs` is empty or no run has a finite output point;
/// [`PlotError::Io`], [`PlotError::Font`] or [`PlotError::Draw`] if the files cannot be
/// written.
pub fn plot_paths(
    out_base: &Path,
    title: &str,
    reference: &[[f64; 2]],
    runs: &[(&str, &Trajectory)],
) -> Result<(), PlotError> {
    let no_data = |what: &str| PlotError::NoData { path: out_base.to_path_buf(), what: what.into() };
    if runs.is_empty() {
        return Err(no_data("no runs"));
    }
    let outputs: Vec<Vec<(f64, f64)>> = runs
        .iter()
        .map(|(_, tr)| tr.yr.iter().zip(&tr.e).map(|(r, e)| (r[0] + e[0], r[1] + e[1])).collect())
        .collect();
    let reference: Vec<(f64, f64)> = reference.iter().map(|p| (p[0], p[1])).collect();
    let (mut x, mut y) = (Extent::default(), Extent::default());
    for &(px, py) in outputs.iter().flatten().chain(&reference).filter(|p| is_usable(**p)) {
        x.add(px);
        y.add(py);
    }
    if !outputs.iter().flatten().any(|p| is_usable(*p)) {
        return Err(no_data("no finite output point in any run"));
    }
    let figure = Paths {
        title,
        names: runs.iter().map(|(n, _)| *n).collect(),
        reference,
        outputs,
        x,
        y,
    };
    write_png_and_svg(out_base, &figure)
}

fn is_usable(p: (f64, f64)) -> bool {
    usable(p.0) && usable(p.1)
}

fn first_usable(pts: &[(f64, f64)]) -> Option<(f64, f64)> {
    pts.iter().copied().find(|p| is_usable(*p))
}

struct Paths<'a> {
    title: &'a str,
    names: Vec<&'a str>,
    reference: Vec<(f64, f64)>,
    outputs: Vec<Vec<(f64, f64)>>,
    x: Extent,
    y: Extent,
}

fn chart_builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
) -> ChartBuilder<'a, 'b, DB> {
    let mut builder = ChartBuilder::on(area);
    builder.margin(10).margin_right(30).x_label_area_size(60).y_label_area_size(85);
    builder
}

impl Figure for Paths<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawFail> {
        root.fill(&WHITE)?;
        let has_reference = first_usable(&self.reference).is_some();
        let mut entries = Vec::new();
        if has_reference {
            entries.push(Entry { label: "reference".into(), swatch: Swatch::Dashed(REFERENCE) });
        }
        for (i, name) in self.names.iter().enumerate() {
            entries.push(Entry { label: (*name).into(), swatch: Swatch::Line(style::run_color(i)) });
        }
        entries.push(Entry { label: "start".into(), swatch: Swatch::Marker(BLACK) });
        let body = header::draw(root, &Header { title: self.title, notes: &[], legend: &entries })?;

        // Same metres per pixel on both axes: measure the plotting area, then widen a range.
        let (x0, x1) = self.x.bounds().unwrap_or((-1.0, 1.0));
        let (y0, y1) = self.y.bounds().unwrap_or((-1.0, 1.0));
        let pad = 0.05 * (x1 - x0).max(y1 - y0);
        let pad = if pad > 0.0 { pad } else { 0.5 };
        let (xr, yr) = ((x0 - pad, x1 + pad), (y0 - pad, y1 + pad));
        let px = chart_builder(&body)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?
            .plotting_area()
            .dim_in_pixel();
        let (xr, yr) = equal_aspect(xr, yr, px);
        let mut chart = chart_builder(&body).build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
        chart
            .configure_mesh()
            .x_labels(usize::try_from(px.0 / 90).unwrap_or(10).max(3))
            .y_labels(usize::try_from(px.1 / 90).unwrap_or(10).max(3))
            .bold_line_style(style::GRID_BOLD)
            .light_line_style(style::GRID_LIGHT)
            .label_style((FAMILY, TICK_SIZE))
            .axis_desc_style((FAMILY, AXIS_SIZE))
            .x_desc("x [m]")
            .y_desc("y [m]")
            .draw()?;
        let rect = Rect { x0: xr.0, x1: xr.1, y0: yr.0, y1: yr.1 };

        for piece in clip_polyline(&self.reference, &rect) {
            chart.draw_series(DashedLineSeries::new(
                piece,
                10,
                6,
                REFERENCE.stroke_width(LINE_WIDTH),
            ))?;
        }
        for (i, pts) in self.outputs.iter().enumerate() {
            let color = style::run_color(i);
            for piece in clip_polyline(pts, &rect) {
                chart.draw_series(LineSeries::new(piece, color.stroke_width(LINE_WIDTH)))?;
            }
        }
        // Start points on top of the lines.
        if let Some(p) = first_usable(&self.reference) {
            chart.draw_series(std::iter::once(Circle::new(p, 7, REFERENCE.stroke_width(2))))?;
        }
        for (i, pts) in self.outputs.iter().enumerate() {
            if let Some(p) = first_usable(pts) {
                let color = style::run_color(i);
                chart.draw_series([
                    Circle::new(p, 6, color.filled()),
                    Circle::new(p, 6, BLACK.stroke_width(1)),
                ])?;
            }
        }
        Ok(())
    }
}
