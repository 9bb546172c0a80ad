//! Data lines: clipped to the plotting area, thinned to whole-pixel steps, then drawn.
//!
//! plotters' bitmap backend fills a wide polyline as one outline polygon, which leaves holes
//! wherever the line zigzags (noisy data); in the PNG each segment is therefore drawn on its
//! own. Thinning keeps that cheap and the SVG small.

use plotters::element::PathElement;
use plotters::prelude::{DashedLineSeries, DrawingBackend, LineSeries};
use plotters::style::ShapeStyle;

use super::clip::{Rect, clip_polyline};
use super::mesh::Chart;
use super::render::{DrawFail, Target};

/// Points closer than this to the last kept one (in pixels) are dropped.
const MIN_STEP_PX: f64 = 2.0;

/// `points` without those closer than `min_px` pixels to the previously kept one (the last
/// point is always kept); `scale` is pixels per data unit on each axis.
pub(super) fn thin(points: &[(f64, f64)], scale: (f64, f64), min_px: f64) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(points.len().min(4096));
    let last = points.len().saturating_sub(1);
    for (i, &p) in points.iter().enumerate() {
        let keep = out.last().is_none_or(|q| {
            let (dx, dy) = ((p.0 - q.0) * scale.0, (p.1 - q.1) * scale.1);
            i == last || dx.hypot(dy) >= min_px
        });
        if keep {
            out.push(p);
        }
    }
    out
}

/// Draws the polyline through `points` on `chart`: broken at unusable points, clipped to the
/// chart's ranges, thinned, solid or dashed (dashes are for straight or smooth lines).
pub(super) fn draw_line<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    target: Target,
    points: &[(f64, f64)],
    style: ShapeStyle,
    dashed: bool,
) -> Result<(), DrawFail> {
    let (xr, yr) = (chart.x_range(), chart.y_range());
    let rect = Rect {
        x0: xr.start,
        x1: xr.end,
        y0: yr.start,
        y1: yr.end,
    };
    let (w, h) = chart.plotting_area().dim_in_pixel();
    let scale = (
        f64::from(w) / (xr.end - xr.start),
        f64::from(h) / (yr.end - yr.start),
    );
    for piece in clip_polyline(points, &rect) {
        let piece = thin(&piece, scale, MIN_STEP_PX);
        if dashed {
            chart.draw_series(DashedLineSeries::new(piece, 10, 6, style))?;
        } else if target == Target::Png && style.stroke_width > 1 {
            let segments = piece
                .windows(2)
                .map(|w| PathElement::new(w.to_vec(), style));
            chart.draw_series(segments)?;
        } else {
            chart.draw_series(LineSeries::new(piece, style))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dense_points_are_thinned_but_ends_and_spikes_kept() {
        let mut pts: Vec<(f64, f64)> = (0..1000).map(|i| (f64::from(i) * 0.001, 0.0)).collect();
        pts[500].1 = 10.0;
        let out = thin(&pts, (100.0, 100.0), 2.0);
        assert!(out.len() < 200, "{}", out.len());
        assert_eq!(out.first(), pts.first());
        assert_eq!(out.last(), pts.last());
        assert!(out.contains(&(0.5, 10.0)));
    }
}
