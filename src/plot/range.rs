//! Axis ranges that are never empty, NaN or dominated by a transient.

/// Values beyond this magnitude are treated like non-finite ones (a diverged run).
const MAX_MAGNITUDE: f64 = 1e12;

/// Whether `v` can be plotted: finite and not beyond ±10¹².
pub(super) fn usable(v: f64) -> bool {
    v.is_finite() && v.abs() <= MAX_MAGNITUDE
}

/// The extent of the usable values added so far.
#[derive(Debug, Clone, Copy)]
pub(super) struct Extent {
    lo: f64,
    hi: f64,
}

impl Default for Extent {
    fn default() -> Self {
        Self { lo: f64::INFINITY, hi: f64::NEG_INFINITY }
    }
}

impl Extent {
    /// Adds `v` if it is [`usable`].
    pub(super) fn add(&mut self, v: f64) {
        if usable(v) {
            self.lo = self.lo.min(v);
            self.hi = self.hi.max(v);
        }
    }

    /// Nothing usable was added.
    pub(super) fn is_empty(&self) -> bool {
        self.lo > self.hi
    }

    /// `(min, max)`, if not empty.
    pub(super) fn bounds(&self) -> Option<(f64, f64)> {
        (!self.is_empty()).then_some((self.lo, self.hi))
    }

    /// `max − min` (0 when empty).
    pub(super) fn span(&self) -> f64 {
        self.bounds().map_or(0.0, |(lo, hi)| hi - lo)
    }

    /// The largest magnitude (0 when empty).
    pub(super) fn abs_max(&self) -> f64 {
        self.bounds().map_or(0.0, |(lo, hi)| lo.abs().max(hi.abs()))
    }

    /// The bounds widened by `frac` of the span on each side; a constant (or empty) extent
    /// gets ±10 % of its value, or ±1 around 0.
    pub(super) fn padded(&self, frac: f64) -> (f64, f64) {
        let Some((lo, hi)) = self.bounds() else {
            return (-1.0, 1.0);
        };
        let span = hi - lo;
        let scale = lo.abs().max(hi.abs());
        if span <= 1e-12 * scale.max(1.0) {
            let pad = if scale == 0.0 { 1.0 } else { 0.1 * scale };
            return (lo - pad, hi + pad);
        }
        (lo - frac * span, hi + frac * span)
    }
}

/// Axis limits and whether they cut off part of the data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Limits {
    /// Lower limit.
    pub(super) lo: f64,
    /// Upper limit.
    pub(super) hi: f64,
    /// Some data lies outside `[lo, hi]` on purpose (an initial transient).
    pub(super) clipped: bool,
}

/// Limits from all the data (padded by 5 %) unless its span exceeds `ratio` times the span
/// of the data after the settling time (taken as at least `floor`): then the settled extent,
/// widened by half of that span on each side, and `clipped` is set.
pub(super) fn robust_limits(all: &Extent, settled: &Extent, floor: f64, ratio: f64) -> Limits {
    let settled_span = settled.span().max(floor);
    if let Some((lo, hi)) = settled.bounds()
        && all.span() > ratio * settled_span
    {
        let pad = 0.5 * settled_span;
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        let half = half.max(0.5 * floor);
        return Limits { lo: mid - half - pad, hi: mid + half + pad, clipped: true };
    }
    let (lo, hi) = all.padded(0.05);
    Limits { lo, hi, clipped: false }
}

/// How long a transient is allowed to last, s.
const SETTLE_S: f64 = 5.0;

/// The time after which a run counts as settled: 5 s after the start, or a quarter of the
/// time span if that is shorter.
pub(super) fn settle_time(t0: f64, t1: f64) -> f64 {
    t0 + SETTLE_S.min(0.25 * (t1 - t0))
}

/// Widens one of the two ranges about its centre so that both axes get the same data units
/// per pixel on a plotting area of `px` pixels.
pub(super) fn equal_aspect(
    x: (f64, f64),
    y: (f64, f64),
    px: (u32, u32),
) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (f64::from(px.0.max(1)), f64::from(px.1.max(1)));
    let per_px = ((x.1 - x.0) / w).max((y.1 - y.0) / h);
    let widen = |(lo, hi): (f64, f64), n: f64| {
        let (mid, half) = (0.5 * (lo + hi), 0.5 * per_px * n);
        (mid - half, mid + half)
    };
    (widen(x, w), widen(y, h))
}

/// The time span of usable `t` values, widened to ±0.5 s around a single instant.
pub(super) fn time_range(t: &Extent) -> Option<(f64, f64)> {
    let (lo, hi) = t.bounds()?;
    Some(if hi > lo { (lo, hi) } else { (lo - 0.5, hi + 0.5) })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn extent(v: &[f64]) -> Extent {
        let mut e = Extent::default();
        v.iter().for_each(|&x| e.add(x));
        e
    }

    #[test]
    fn non_finite_and_huge_values_are_skipped() {
        let e = extent(&[f64::NAN, 1.0, f64::INFINITY, -2.0, 1e300]);
        assert_eq!(e.bounds(), Some((-2.0, 1.0)));
        assert!(extent(&[f64::NAN]).is_empty());
    }

    #[test]
    fn degenerate_extents_get_a_real_range() {
        assert_eq!(extent(&[]).padded(0.05), (-1.0, 1.0));
        assert_eq!(extent(&[0.0, 0.0]).padded(0.05), (-1.0, 1.0));
        let (lo, hi) = extent(&[2.0]).padded(0.05);
        assert!(lo < 2.0 && hi > 2.0);
    }

    #[test]
    fn a_large_transient_is_clipped() {
        let all = extent(&[-20.0, 20.0]);
        let settled = extent(&[-0.1, 0.1]);
        let l = robust_limits(&all, &settled, 0.1, 20.0);
        assert!(l.clipped);
        assert!((l.hi - 0.2).abs() < 1e-12 && (l.lo + 0.2).abs() < 1e-12);
        let small = extent(&[-0.45, 0.45]);
        assert!(!robust_limits(&small, &extent(&[-0.02, 0.02]), 0.1, 20.0).clipped);
    }

    #[test]
    fn equal_aspect_gives_equal_units_per_pixel() {
        let (x, y) = equal_aspect((0.0, 5.0), (3.0, 8.0), (1000, 500));
        assert!(((x.1 - x.0) / 1000.0 - (y.1 - y.0) / 500.0).abs() < 1e-12);
        assert_eq!(y, (3.0, 8.0));
        assert!((x.0 + 2.5).abs() < 1e-12);
    }
}
