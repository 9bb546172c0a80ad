//! Colours and text sizes shared by the figures.

use plotters::style::RGBColor;

/// The reference path and the true-value lines.
pub(super) const REFERENCE: RGBColor = RGBColor(90, 90, 90);
/// Major grid lines.
pub(super) const GRID_BOLD: RGBColor = RGBColor(205, 205, 205);
/// Minor grid lines.
pub(super) const GRID_LIGHT: RGBColor = RGBColor(238, 238, 238);

/// One colour per run, cycled (the "tab10" palette).
const RUNS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
];

/// The colour of run `i`.
pub(super) fn run_color(i: usize) -> RGBColor {
    RUNS[i % RUNS.len()]
}

/// Text sizes, in pixels.
pub(super) const TITLE_SIZE: f64 = 28.0;
/// Notes under the title.
pub(super) const NOTE_SIZE: f64 = 17.0;
/// Legend labels.
pub(super) const LEGEND_SIZE: f64 = 18.0;
/// Tick labels.
pub(super) const TICK_SIZE: f64 = 16.0;
/// Axis descriptions ("x [m]").
pub(super) const AXIS_SIZE: f64 = 19.0;
/// Panel captions.
pub(super) const CAPTION_SIZE: f64 = 19.0;

/// Line width of the data series and reference lines, in pixels.
pub(super) const LINE_WIDTH: u32 = 2;
