//! Figures of a simulated experiment (spec S-6), each written as `<out_base>.png` and
//! `<out_base>.svg` ([`FIGURE_SIZE`] pixels):
//!
//! * [`plot_paths`]: the x–y plane, the reference and each run's output `y = y_r + e` (the
//!   paper's Fig. 2), at an equal aspect ratio;
//! * [`plot_errors`]: the tracking errors `e₁(t)` and `e₂(t)` in two stacked panels (Fig. 3);
//! * [`plot_theta_hat`]: the estimates `θ̂ᵢ(t)/θᵢ` in six panels (1 = the true value);
//! * [`plot_panels`]: any stacked panels of line series (the mobile manipulator's figures).
//!
//! Text is drawn with an embedded DejaVu Sans, registered once as plotters' `"sans-serif"`,
//! so no system fonts are needed. Rows that are not finite (a diverged run) are skipped and the
//! lines break there; values beyond ±10¹² count as diverged too. Lines are clipped to the
//! plotting area, so an off-scale transient ends at the frame.
//!
//! The PNG text renderer (plotters with `ab_glyph`) does no shaping: combining marks such as
//! the hat of `θ̂` land on the next character, so prefer titles without them (the SVG is fine).

mod clip;
mod error;
mod errors;
mod font;
mod header;
mod legend;
mod lines;
mod mesh;
mod numfmt;
mod paths;
mod range;
mod render;
mod series;
mod style;
mod theta;

pub use error::PlotError;
pub use errors::plot_errors;
pub use lines::{Panel, Series, plot_panels};
pub use paths::plot_paths;
pub use theta::plot_theta_hat;

/// The size of every figure, in pixels (width, height), for both the PNG and the SVG.
pub const FIGURE_SIZE: (u32, u32) = (1200, 800);
