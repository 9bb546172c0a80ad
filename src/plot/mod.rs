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

/// What the paper's figures draw of one run: time, the reference and the error of the first
/// two outputs, and `θ̂` (six parameters, the paper's WMR).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    /// `t_k`, s.
    pub t: Vec<f64>,
    /// `y_r(t_k)` of the first two outputs.
    pub yr: Vec<[f64; 2]>,
    /// `e(t_k)` of the first two outputs.
    pub e: Vec<[f64; 2]>,
    /// `θ̂` used at `t_k` (the first six parameters; zeros past a model's own).
    pub theta_hat: Vec<[f64; 6]>,
}

impl Trace {
    /// The trace of a run (its `yr_*`, `e_*` and `theta_hat*` columns).
    pub fn of(run: &crate::runner::Run) -> Self {
        let l = &run.layout;
        let [_, yr, e, _, th, _, _] = l.starts();
        let two =
            |r: &[f64], at: usize| [0, 1].map(|j| if j < l.outputs { r[at + j] } else { f64::NAN });
        Self {
            t: run.rows().map(|r| r[0]).collect(),
            yr: run.rows().map(|r| two(r, yr)).collect(),
            e: run.rows().map(|r| two(r, e)).collect(),
            theta_hat: run
                .rows()
                .map(|r| std::array::from_fn(|i| if i < l.parameters { r[th + i] } else { 0.0 }))
                .collect(),
        }
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// No rows.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

/// The size of every figure, in pixels (width, height), for both the PNG and the SVG.
pub const FIGURE_SIZE: (u32, u32) = (1200, 800);
