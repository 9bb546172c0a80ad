//! The x–y plane (the paper's Fig. 2): the reference and each run's output path.

use std::path::Path;

use plotters::chart::ChartBuilder;
use plotters::coord::Shift;
use plotters::element::Circle;
use plotters::prelude::{BLACK, DrawingArea, DrawingBackend, WHITE};
use plotters::style::Color;

use super::PlotError;
use super::Trace;
use super::header::{self, Header};
use super::legend::{Entry, Swatch};
use super::mesh::draw_mesh;
use super::numfmt::short;
use super::range::{Extent, TRIM_QUANTILE, equal_aspect, quantile_extent, tame, usable};
use super::render::{DrawFail, Figure, Target, write_png_and_svg};
use super::series::draw_line;
use super::style::{self, LINE_WIDTH, REFERENCE};

/// Draws the x–y plane (Fig. 2) into `<out_base>.png` and `<out_base>.svg`: the `reference`
/// path (grey, dashed) and, for each run, its output path `y = y_r + e` (the output `h(x)`),
/// with the start points marked by circles, at an equal aspect ratio (the same metres per
/// pixel on both axes); axes "x \[m\]" and "y \[m\]", and a legend with the run names.
///
/// Non-finite rows are skipped (the path breaks there). If the points span more than 20 times
/// as much as the reference and the runs that did not blow up (their 0.5 %–99.5 % quantiles),
/// the plot shows the latter, clips the rest at the frame and says so under the title.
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
    runs: &[(&str, &Trace)],
) -> Result<(), PlotError> {
    let no_data = |what: &str| PlotError::NoData {
        path: out_base.to_path_buf(),
        what: what.into(),
    };
    if runs.is_empty() {
        return Err(no_data("no runs"));
    }
    let outputs: Vec<Vec<(f64, f64)>> = runs
        .iter()
        .map(|(_, tr)| {
            tr.yr
                .iter()
                .zip(&tr.e)
                .map(|(r, e)| (r[0] + e[0], r[1] + e[1]))
                .collect()
        })
        .collect();
    let reference: Vec<(f64, f64)> = reference.iter().map(|p| (p[0], p[1])).collect();
    if !outputs.iter().flatten().any(|p| is_usable(*p)) {
        return Err(no_data("no finite output point in any run"));
    }
    let (bounds, note) = plot_bounds(&reference, &outputs);
    let figure = Paths {
        title,
        names: runs.iter().map(|(n, _)| *n).collect(),
        reference,
        outputs,
        bounds,
        note,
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
    /// The data area to show, `(x, y)`, before the equal-aspect widening.
    bounds: (Extent, Extent),
    /// Why some points are off-scale, if they are.
    note: Option<String>,
}

/// The outputs are cut to their core when all the points span more than this many times as
/// much.
const CLIP_RATIO: f64 = 20.0;

/// The area to show: all usable points, unless they span more than 20 times as much as the
/// core; then the core, with a note. The core is the reference and, per run, the extent
/// between the 0.5 % and 99.5 % quantiles of its points on each axis, leaving out runs that
/// span over 20 times as much as the reference (or, without one, the tamest run).
fn plot_bounds(
    reference: &[(f64, f64)],
    outputs: &[Vec<(f64, f64)>],
) -> ((Extent, Extent), Option<String>) {
    let extent2 = |pts: &[(f64, f64)], trim: bool| {
        let usable_pts = || pts.iter().filter(|p| is_usable(**p));
        if trim {
            let q = |axis: fn(&(f64, f64)) -> f64| {
                quantile_extent(usable_pts().map(axis).collect(), TRIM_QUANTILE)
            };
            (q(|p| p.0), q(|p| p.1))
        } else {
            let (mut x, mut y) = (Extent::default(), Extent::default());
            for p in usable_pts() {
                x.add(p.0);
                y.add(p.1);
            }
            (x, y)
        }
    };
    let span2 = |(x, y): &(Extent, Extent)| (!x.is_empty()).then(|| x.span().max(y.span()));
    let union2 = |a: (Extent, Extent), b: &(Extent, Extent)| (a.0.union(&b.0), a.1.union(&b.1));

    let reference_extent = extent2(reference, false);
    let all = outputs
        .iter()
        .map(|o| extent2(o, false))
        .fold(reference_extent, |a, b| union2(a, &b));
    let cores: Vec<(Extent, Extent)> = outputs.iter().map(|o| extent2(o, true)).collect();
    let spans: Vec<Option<f64>> = cores.iter().map(span2).collect();
    let mask = match span2(&reference_extent).filter(|s| *s > 0.0) {
        // The reference sets the scale.
        Some(scale) => spans
            .iter()
            .map(|s| s.is_some_and(|s| s <= CLIP_RATIO * scale))
            .collect(),
        None => tame(&spans, 0.0, CLIP_RATIO),
    };
    let core = cores
        .iter()
        .zip(mask)
        .filter(|(_, tame)| *tame)
        .fold(reference_extent, |a, (b, _)| union2(a, b));
    let (all_span, core_span) = (span2(&all).unwrap_or(0.0), span2(&core).unwrap_or(0.0));
    if core_span > 0.0 && all_span > CLIP_RATIO * core_span {
        let note = format!(
            "some output points are off-scale (up to |x| = {} m, |y| = {} m)",
            short(all.0.abs_max()),
            short(all.1.abs_max())
        );
        return (core, Some(note));
    }
    (all, None)
}

fn chart_builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
) -> ChartBuilder<'a, 'b, DB> {
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(10)
        .margin_right(30)
        .x_label_area_size(60)
        .y_label_area_size(85);
    builder
}

impl Figure for Paths<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> Result<(), DrawFail> {
        root.fill(&WHITE)?;
        let has_reference = first_usable(&self.reference).is_some();
        let mut entries = Vec::new();
        if has_reference {
            entries.push(Entry {
                label: "reference".into(),
                swatch: Swatch::Dashed(REFERENCE),
            });
        }
        for (i, name) in self.names.iter().enumerate() {
            entries.push(Entry {
                label: (*name).into(),
                swatch: Swatch::Line(style::run_color(i)),
            });
        }
        entries.push(Entry {
            label: "start".into(),
            swatch: Swatch::Marker(BLACK),
        });
        let notes: Vec<String> = self.note.iter().cloned().collect();
        let body = header::draw(
            root,
            &Header {
                title: self.title,
                notes: &notes,
                legend: &entries,
            },
        )?;

        // Same metres per pixel on both axes: measure the plotting area, then widen a range.
        let (x0, x1) = self.bounds.0.bounds().unwrap_or((-1.0, 1.0));
        let (y0, y1) = self.bounds.1.bounds().unwrap_or((-1.0, 1.0));
        let pad = 0.05 * (x1 - x0).max(y1 - y0);
        let pad = if pad > 0.0 { pad } else { 0.5 };
        let (xr, yr) = ((x0 - pad, x1 + pad), (y0 - pad, y1 + pad));
        let px = chart_builder(&body)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?
            .plotting_area()
            .dim_in_pixel();
        let (xr, yr) = equal_aspect(xr, yr, px);
        let mut chart = chart_builder(&body).build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
        let labels = |n: u32| usize::try_from(n / 90).unwrap_or(10).max(3);
        draw_mesh(
            &mut chart,
            (labels(px.0), labels(px.1)),
            (Some("x [m]"), Some("y [m]")),
        )?;
        for (i, pts) in self.outputs.iter().enumerate() {
            draw_line(
                &mut chart,
                target,
                pts,
                style::run_color(i).stroke_width(LINE_WIDTH),
                false,
            )?;
        }
        // The reference on top of the runs (dashed, so they show through), then the starts.
        draw_line(
            &mut chart,
            target,
            &self.reference,
            REFERENCE.stroke_width(LINE_WIDTH),
            true,
        )?;
        let inside = |p: &(f64, f64)| (xr.0..=xr.1).contains(&p.0) && (yr.0..=yr.1).contains(&p.1);
        if let Some(p) = first_usable(&self.reference).filter(inside) {
            chart.draw_series(std::iter::once(Circle::new(
                p,
                7,
                REFERENCE.stroke_width(2),
            )))?;
        }
        for (i, pts) in self.outputs.iter().enumerate() {
            if let Some(p) = first_usable(pts).filter(inside) {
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
