//! The grid, axes and tick labels shared by every panel.

use plotters::chart::ChartContext;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::{Cartesian2d, DrawingBackend};

use super::font::FAMILY;
use super::numfmt;
use super::render::DrawFail;
use super::style::{AXIS_SIZE, GRID_BOLD, GRID_LIGHT, TICK_SIZE};

/// A chart with `f64` axes.
pub(super) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws the grid (one minor line between major ones), the axes, at most `labels = (x, y)`
/// clean tick labels and the optional axis descriptions `(x, y)`.
pub(super) fn draw_mesh<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    labels: (usize, usize),
    desc: (Option<&str>, Option<&str>),
) -> Result<(), DrawFail> {
    let (xr, yr) = (chart.x_range(), chart.y_range());
    let fx = move |v: &f64| numfmt::tick(*v, xr.end - xr.start, labels.0);
    let fy = move |v: &f64| numfmt::tick(*v, yr.end - yr.start, labels.1);
    let mut mesh = chart.configure_mesh();
    mesh.x_labels(labels.0)
        .y_labels(labels.1)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .bold_line_style(GRID_BOLD)
        .light_line_style(GRID_LIGHT)
        .max_light_lines(1)
        .label_style((FAMILY, TICK_SIZE))
        .axis_desc_style((FAMILY, AXIS_SIZE));
    if let Some(d) = desc.0 {
        mesh.x_desc(d);
    }
    if let Some(d) = desc.1 {
        mesh.y_desc(d);
    }
    mesh.draw()?;
    Ok(())
}
