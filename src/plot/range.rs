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
        Self {
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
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

    /// The extent of both.
    pub(super) fn union(&self, other: &Self) -> Self {
        Self {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
        }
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

/// The extent from the `q` to the `1 − q` quantile of the usable `values` (empty if none):
/// a few extreme samples, e.g. of a run that blew up, do not set it.
pub(super) fn quantile_extent(mut values: Vec<f64>, q: f64) -> Extent {
    values.retain(|v| usable(*v));
    if values.is_empty() {
        return Extent::default();
    }
    values.sort_by(f64::total_cmp);
    let last = values.len() - 1;
    // In [0, last] for q in [0, 1]; the cast of a non-negative rounded value is exact.
    let at = |p: f64| values[((p.clamp(0.0, 1.0) * last as f64).round() as usize).min(last)];
    Extent {
        lo: at(q),
        hi: at(1.0 - q),
    }
}

/// The quantile trimmed off each end by [`robust_limits`]' settled extent.
pub(super) const TRIM_QUANTILE: f64 = 0.005;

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
/// of the `settled` data (the data after the settling time, 0.5 to 99.5 % quantiles, see
/// [`quantile_extent`]; its span taken as at least `floor`): then the settled extent,
/// widened by half of that span on each side, and `clipped` is set.
pub(super) fn robust_limits(all: &Extent, settled: &Extent, floor: f64, ratio: f64) -> Limits {
    let settled_span = settled.span().max(floor);
    if let Some((lo, hi)) = settled.bounds()
        && all.span() > ratio * settled_span
    {
        let pad = 0.5 * settled_span;
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        let half = half.max(0.5 * floor);
        return Limits {
            lo: mid - half - pad,
            hi: mid + half + pad,
            clipped: true,
        };
    }
    let (lo, hi) = all.padded(0.05);
    Limits {
        lo,
        hi,
        clipped: false,
    }
}

/// Which of several extents (given by their spans, `None` when empty) are tame: within
/// `ratio` times the smallest span (each taken as at least `floor`). A run that blew up is
/// not tame next to one that did not. With no positive span, all non-empty ones are tame.
pub(super) fn tame(spans: &[Option<f64>], floor: f64, ratio: f64) -> Vec<bool> {
    let scale = spans
        .iter()
        .flatten()
        .map(|s| s.max(floor))
        .filter(|s| *s > 0.0)
        .fold(f64::INFINITY, f64::min);
    spans
        .iter()
        .map(|s| s.is_some_and(|s| !scale.is_finite() || s <= ratio * scale))
        .collect()
}

/// One run's values on one axis.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct RunExtent {
    /// All usable values.
    pub(super) all: Extent,
    /// The values at `t ≥` the settling time, between the 0.5 % and 99.5 % quantiles.
    pub(super) settled: Extent,
}

impl RunExtent {
    /// The extents of the usable `(t, v)` points; `symmetric` counts `−v` too.
    pub(super) fn of(points: &[(f64, f64)], t_settle: f64, symmetric: bool) -> Self {
        let (mut all, mut settled) = (Extent::default(), Vec::new());
        for &(t, v) in points.iter().filter(|(t, v)| usable(*t) && usable(*v)) {
            all.add(v);
            if t >= t_settle {
                settled.push(v);
            }
            if symmetric {
                all.add(-v);
                if t >= t_settle {
                    settled.push(-v);
                }
            }
        }
        Self {
            all,
            settled: quantile_extent(settled, TRIM_QUANTILE),
        }
    }
}

/// Limits for one panel of several runs, and the extent of all their data: the
/// [`robust_limits`] of all the data (and `include`) against the settled data of the
/// [`tame`] runs (a run with nothing settled counts with all its data).
pub(super) fn panel_limits(
    runs: &[RunExtent],
    include: Option<f64>,
    floor: f64,
    ratio: f64,
) -> (Limits, Extent) {
    let mut all = runs
        .iter()
        .fold(Extent::default(), |acc, r| acc.union(&r.all));
    let candidates: Vec<Extent> = runs
        .iter()
        .map(|r| {
            if r.settled.is_empty() {
                r.all
            } else {
                r.settled
            }
        })
        .collect();
    let spans: Vec<Option<f64>> = candidates
        .iter()
        .map(|e| (!e.is_empty()).then(|| e.span()))
        .collect();
    let mut settled = candidates
        .iter()
        .zip(tame(&spans, floor, ratio))
        .filter(|(_, tame)| *tame)
        .fold(Extent::default(), |acc, (e, _)| acc.union(e));
    if let Some(v) = include {
        all.add(v);
        settled.add(v);
    }
    (robust_limits(&all, &settled, floor, ratio), all)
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
    Some(if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, hi + 0.5)
    })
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
    fn quantiles_ignore_a_few_outliers() {
        let mut v: Vec<f64> = (0..1000).map(|i| f64::from(i) / 1000.0).collect();
        v.extend([1e9, 2e9, f64::NAN]);
        let e = quantile_extent(v, 0.005);
        let (lo, hi) = e.bounds().unwrap();
        assert!(lo < 0.01 && hi < 1.0, "{lo} {hi}");
        assert!(quantile_extent(vec![f64::NAN], 0.005).is_empty());
    }

    #[test]
    fn a_run_that_blew_up_is_not_tame() {
        assert_eq!(
            tame(&[Some(0.02), Some(1e6), None, Some(0.3)], 0.1, 20.0),
            [true, false, false, true]
        );
        assert_eq!(tame(&[Some(0.0), Some(0.0)], 0.0, 20.0), [true, true]);
        let good = RunExtent::of(&[(0.0, 0.4), (10.0, 0.01), (20.0, -0.01)], 5.0, true);
        let bad = RunExtent::of(&[(0.0, 0.4), (10.0, 1e6), (20.0, -1e6)], 5.0, true);
        let (limits, all) = panel_limits(&[good, bad], None, 0.1, 20.0);
        assert!(limits.clipped && limits.hi < 1.0, "{limits:?}");
        assert_eq!(all.abs_max(), 1e6);
    }

    #[test]
    fn equal_aspect_gives_equal_units_per_pixel() {
        let (x, y) = equal_aspect((0.0, 5.0), (3.0, 8.0), (1000, 500));
        assert!(((x.1 - x.0) / 1000.0 - (y.1 - y.0) / 500.0).abs() < 1e-12);
        assert_eq!(y, (3.0, 8.0));
        assert!((x.0 + 2.5).abs() < 1e-12);
    }
}
