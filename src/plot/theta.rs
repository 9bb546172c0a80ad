//! The parameter estimates `θ̂ᵢ(t)/θᵢ`, one panel per parameter.

use std::path::Path;

use plotters::chart::ChartBuilder;
use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, DrawingBackend, WHITE};
use plotters::style::Color;

use super::PlotError;
use super::Trace;
use super::font::FAMILY;
use super::header::{self, Header};
use super::legend::{Entry, Swatch};
use super::mesh::draw_mesh;
use super::numfmt::short;
use super::range::{Extent, Limits, RunExtent, panel_limits, settle_time, time_range, usable};
use super::render::{DrawFail, Figure, Target, write_png_and_svg};
use super::series::draw_line;
use super::style::{self, CAPTION_SIZE, LINE_WIDTH, REFERENCE};

/// A normalised panel's range is cut to the settled data when all the data spans more than
/// this many times as much (the settled span counted as at least 1).
const CLIP_RATIO: f64 = 20.0;

const SUBSCRIPTS: [&str; 6] = ["₁", "₂", "₃", "₄", "₅", "₆"];

/// Draws the estimates into `<out_base>.png` and `<out_base>.svg`: six panels (2 rows × 3),
/// panel `i` showing `θ̂ᵢ(t)/θᵢ` for every run with a dashed line at 1 (the true value), and a
/// legend with the run names. A parameter whose true value is 0 or not finite is plotted
/// unnormalised (its caption says so).
///
/// A normalised panel covers all the data and 1, unless the data spans more than 20 times
/// as much as after the settling time (5 s, or a quarter of a shorter run; between each run's
/// 0.5 % and 99.5 % quantiles, leaving out runs that blew up, with 1, and counted as at least
/// 1): then the range is set from the settled data, the rest is clipped at the frame and a
/// note under the title says so.
/// Non-finite rows are skipped.
///
/// # Errors
///
/// [`PlotError::NoData`] if `runs` is empty or no row has a finite time and estimate;
/// [`PlotError::Io`], [`PlotError::Font`] or [`PlotError::Draw`] if the files cannot be
/// written.
pub fn plot_theta_hat(
    out_base: &Path,
    title: &str,
    runs: &[(&str, &Trace)],
    theta_true: &[f64; 6],
) -> Result<(), PlotError> {
    let no_data = |what: &str| PlotError::NoData {
        path: out_base.to_path_buf(),
        what: what.into(),
    };
    if runs.is_empty() {
        return Err(no_data("no runs"));
    }
    let scale = theta_true.map(|th| (usable(th) && th != 0.0).then_some(th));
    let series: [Vec<Vec<(f64, f64)>>; 6] = std::array::from_fn(|i| {
        runs.iter()
            .map(|(_, tr)| {
                let th = scale[i].unwrap_or(1.0);
                tr.t.iter()
                    .zip(&tr.theta_hat)
                    .map(|(&t, h)| (t, h[i] / th))
                    .collect()
            })
            .collect()
    });
    let mut t = Extent::default();
    for &(ti, v) in series.iter().flatten().flatten() {
        if usable(ti) && usable(v) {
            t.add(ti);
        }
    }
    let Some((t0, t1)) = time_range(&t) else {
        return Err(no_data("no row with a finite time and estimate"));
    };
    let t_settle = settle_time(t0, t1);
    let mut clipped = Vec::new();
    let limits: [Limits; 6] = std::array::from_fn(|i| {
        let per_run: Vec<RunExtent> = series[i]
            .iter()
            .map(|pts| RunExtent::of(pts, t_settle, false))
            .collect();
        if scale[i].is_none() {
            let all = per_run
                .iter()
                .fold(Extent::default(), |acc, r| acc.union(&r.all));
            let (lo, hi) = all.padded(0.05);
            return Limits {
                lo,
                hi,
                clipped: false,
            };
        }
        let (limits, _) = panel_limits(&per_run, Some(1.0), 1.0, CLIP_RATIO);
        if limits.clipped {
            clipped.push(format!("θ{}", SUBSCRIPTS[i]));
        }
        limits
    });
    let notes = if clipped.is_empty() {
        Vec::new()
    } else {
        vec![format!(
            "{}: y-range from the data at t ≥ {} s; values outside it are off-scale",
            clipped.join(", "),
            short(t_settle)
        )]
    };
    let captions = std::array::from_fn(|i| {
        let s = SUBSCRIPTS[i];
        match scale[i] {
            Some(_) => format!("θ{s}: estimate / true value"),
            None => format!(
                "θ{s}: estimate (true value {}: not normalised)",
                theta_true[i]
            ),
        }
    });
    let figure = Theta {
        title,
        names: runs.iter().map(|(n, _)| *n).collect(),
        series,
        captions,
        normalised: scale.map(|s| s.is_some()),
        t: (t0, t1),
        limits,
        notes,
    };
    write_png_and_svg(out_base, &figure)
}

struct Theta<'a> {
    title: &'a str,
    names: Vec<&'a str>,
    /// Per parameter, one `(t, θ̂ᵢ/θᵢ)` polyline per run.
    series: [Vec<Vec<(f64, f64)>>; 6],
    captions: [String; 6],
    normalised: [bool; 6],
    t: (f64, f64),
    limits: [Limits; 6],
    notes: Vec<String>,
}

impl Figure for Theta<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> Result<(), DrawFail> {
        root.fill(&WHITE)?;
        let mut entries: Vec<Entry> = self
            .names
            .iter()
            .enumerate()
            .map(|(i, n)| Entry {
                label: (*n).into(),
                swatch: Swatch::Line(style::run_color(i)),
            })
            .collect();
        entries.push(Entry {
            label: "true value (= 1)".into(),
            swatch: Swatch::Dashed(REFERENCE),
        });
        let body = header::draw(
            root,
            &Header {
                title: self.title,
                notes: &self.notes,
                legend: &entries,
            },
        )?;
        let (t0, t1) = self.t;
        for (i, panel) in body.split_evenly((2, 3)).iter().enumerate() {
            let Limits { lo, hi, .. } = self.limits[i];
            let bottom = i >= 3;
            let mut chart = ChartBuilder::on(panel)
                .caption(&self.captions[i], (FAMILY, CAPTION_SIZE))
                .margin(8)
                .margin_right(20)
                .x_label_area_size(if bottom { 56 } else { 32 })
                .y_label_area_size(62)
                .build_cartesian_2d(t0..t1, lo..hi)?;
            draw_mesh(&mut chart, (6, 6), (bottom.then_some("t [s]"), None))?;
            for (r, pts) in self.series[i].iter().enumerate() {
                draw_line(
                    &mut chart,
                    target,
                    pts,
                    style::run_color(r).stroke_width(LINE_WIDTH),
                    false,
                )?;
            }
            // The true value on top (dashed, so the runs show through).
            if self.normalised[i] {
                let one = [(t0, 1.0), (t1, 1.0)];
                draw_line(
                    &mut chart,
                    target,
                    &one,
                    REFERENCE.stroke_width(LINE_WIDTH),
                    true,
                )?;
            }
        }
        Ok(())
    }
}
