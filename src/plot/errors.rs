//! The tracking errors `e₁(t)`, `e₂(t)` (the paper's Fig. 3).

use std::path::Path;

use plotters::chart::ChartBuilder;
use plotters::coord::Shift;
use plotters::prelude::{BLACK, DrawingArea, DrawingBackend, WHITE};
use plotters::style::Color;

use super::PlotError;
use super::Trace;
use super::header::{self, Header};
use super::legend::{Entry, Swatch};
use super::mesh::draw_mesh;
use super::numfmt::short;
use super::range::{Extent, Limits, RunExtent, panel_limits, settle_time, time_range, usable};
use super::render::{DrawFail, Figure, Target, write_png_and_svg};
use super::series::draw_line;
use super::style::{self, LINE_WIDTH};

/// The y-range is cut to the settled data when all the data spans more than this many times
/// as much.
const CLIP_RATIO: f64 = 20.0;
/// Settled errors count as at least ±5 cm for that comparison, m.
const FLOOR_M: f64 = 0.05;

/// Draws the tracking errors (Fig. 3) into `<out_base>.png` and `<out_base>.svg`: two stacked
/// panels, `e₁(t)` and `e₂(t)`, with every run on each ("t \[s\]", "e1 \[m\]", "e2 \[m\]") and a
/// legend with the run names.
///
/// Each panel's y-range is symmetric about 0 and covers all the data, unless an initial
/// transient (or a run that blew up) would dwarf the rest: more than 20 times the span of the
/// settled data, i.e. after the first 5 s (or the first quarter of a shorter run), between
/// each run's 0.5 % and 99.5 % quantiles, leaving out runs whose settled span is over 20 times
/// the smallest one, and taken as at least ±5 cm. Then the range is set from that settled
/// data, the rest runs off-scale (clipped at the frame), and a note under the title says so.
/// Non-finite rows are skipped.
///
/// # Errors
///
/// [`PlotError::NoData`] if `runs` is empty or no row has a finite time and error;
/// [`PlotError::Io`], [`PlotError::Font`] or [`PlotError::Draw`] if the files cannot be
/// written.
pub fn plot_errors(out_base: &Path, title: &str, runs: &[(&str, &Trace)]) -> Result<(), PlotError> {
    let no_data = |what: &str| PlotError::NoData {
        path: out_base.to_path_buf(),
        what: what.into(),
    };
    if runs.is_empty() {
        return Err(no_data("no runs"));
    }
    let series: [Vec<Vec<(f64, f64)>>; 2] = [0, 1].map(|k| {
        runs.iter()
            .map(|(_, tr)| tr.t.iter().zip(&tr.e).map(|(&t, e)| (t, e[k])).collect())
            .collect()
    });
    let mut t = Extent::default();
    for (ti, v) in series.iter().flatten().flatten() {
        if usable(*ti) && usable(*v) {
            t.add(*ti);
        }
    }
    let Some((t0, t1)) = time_range(&t) else {
        return Err(no_data("no row with a finite time and error"));
    };
    let t_settle = settle_time(t0, t1);
    let mut notes = Vec::new();
    let limits = [0, 1].map(|k| {
        let per_run: Vec<RunExtent> = series[k]
            .iter()
            .map(|pts| RunExtent::of(pts, t_settle, true))
            .collect();
        let (limits, all) = panel_limits(&per_run, None, 2.0 * FLOOR_M, CLIP_RATIO);
        if limits.clipped {
            notes.push(format!(
                "e{k1}: y-range from the data at t ≥ {} s; larger values \
                 (|e{k1}| up to {} m) are off-scale",
                short(t_settle),
                short(all.abs_max()),
                k1 = k + 1,
            ));
        }
        limits
    });
    let figure = Errors {
        title,
        names: runs.iter().map(|(n, _)| *n).collect(),
        series,
        t: (t0, t1),
        limits,
        notes,
    };
    write_png_and_svg(out_base, &figure)
}

struct Errors<'a> {
    title: &'a str,
    names: Vec<&'a str>,
    /// `[e₁, e₂]`, each one `(t, eₖ)` polyline per run.
    series: [Vec<Vec<(f64, f64)>>; 2],
    t: (f64, f64),
    limits: [Limits; 2],
    notes: Vec<String>,
}

impl Figure for Errors<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> Result<(), DrawFail> {
        root.fill(&WHITE)?;
        let entries: Vec<Entry> = self
            .names
            .iter()
            .enumerate()
            .map(|(i, n)| Entry {
                label: (*n).into(),
                swatch: Swatch::Line(style::run_color(i)),
            })
            .collect();
        let body = header::draw(
            root,
            &Header {
                title: self.title,
                notes: &self.notes,
                legend: &entries,
            },
        )?;
        let panels = body.split_evenly((2, 1));
        for (k, panel) in panels.iter().enumerate() {
            let Limits { lo, hi, .. } = self.limits[k];
            let (t0, t1) = self.t;
            let bottom = k == 1;
            let mut chart = ChartBuilder::on(panel)
                .margin(10)
                .margin_right(30)
                .x_label_area_size(if bottom { 60 } else { 36 })
                .y_label_area_size(85)
                .build_cartesian_2d(t0..t1, lo..hi)?;
            let y_desc = format!("e{} [m]", k + 1);
            let x_desc = bottom.then_some("t [s]");
            draw_mesh(&mut chart, (10, 7), (x_desc, Some(&y_desc)))?;
            draw_line(
                &mut chart,
                target,
                &[(t0, 0.0), (t1, 0.0)],
                BLACK.mix(0.5).stroke_width(1),
                false,
            )?;
            for (i, pts) in self.series[k].iter().enumerate() {
                draw_line(
                    &mut chart,
                    target,
                    pts,
                    style::run_color(i).stroke_width(LINE_WIDTH),
                    false,
                )?;
            }
        }
        Ok(())
    }
}
