//! Polylines clipped to the plotting area (plotters does not clip) and broken at unusable
//! points.

use super::range::usable;

/// An axis-aligned rectangle in data coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Rect {
    /// Left edge.
    pub(super) x0: f64,
    /// Right edge.
    pub(super) x1: f64,
    /// Bottom edge.
    pub(super) y0: f64,
    /// Top edge.
    pub(super) y1: f64,
}

impl Rect {
    /// Whether `p` lies inside or on the edge.
    fn contains(&self, p: (f64, f64)) -> bool {
        (self.x0..=self.x1).contains(&p.0) && (self.y0..=self.y1).contains(&p.1)
    }
}

/// The parameter interval `[t0, t1] ⊆ [0, 1]` of the segment `a → b` inside `r`
/// (Liang–Barsky), or `None`.
fn clip_segment(a: (f64, f64), b: (f64, f64), r: &Rect) -> Option<(f64, f64)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-dx, a.0 - r.x0),
        (dx, r.x1 - a.0),
        (-dy, a.1 - r.y0),
        (dy, r.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                if t > t1 {
                    return None;
                }
                t0 = t0.max(t);
            } else {
                if t < t0 {
                    return None;
                }
                t1 = t1.min(t);
            }
        }
    }
    Some((t0, t1))
}

fn lerp(a: (f64, f64), b: (f64, f64), t: f64) -> (f64, f64) {
    if t == 0.0 {
        a
    } else if t == 1.0 {
        b
    } else {
        (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
    }
}

/// The parts of the polyline through `points` that lie inside `rect`, each with at least two
/// points. A point with a non-finite (or absurdly large) coordinate breaks the line; segments
/// leaving `rect` end at its edge.
pub(super) fn clip_polyline(points: &[(f64, f64)], rect: &Rect) -> Vec<Vec<(f64, f64)>> {
    let mut pieces = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut flush = |cur: &mut Vec<(f64, f64)>| {
        if cur.len() >= 2 {
            pieces.push(std::mem::take(cur));
        } else {
            cur.clear();
        }
    };
    let mut prev: Option<(f64, f64)> = None;
    for &p in points {
        if !(usable(p.0) && usable(p.1)) {
            flush(&mut cur);
            prev = None;
            continue;
        }
        match prev {
            None => {
                if rect.contains(p) {
                    cur.push(p);
                }
            }
            Some(a) => match clip_segment(a, p, rect) {
                None => flush(&mut cur),
                Some((t0, t1)) => {
                    if t0 > 0.0 || cur.is_empty() {
                        flush(&mut cur);
                        cur.push(lerp(a, p, t0));
                    }
                    cur.push(lerp(a, p, t1));
                    if t1 < 1.0 {
                        flush(&mut cur);
                    }
                }
            },
        }
        prev = Some(p);
    }
    flush(&mut cur);
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: Rect = Rect {
        x0: 0.0,
        x1: 10.0,
        y0: -1.0,
        y1: 1.0,
    };

    #[test]
    fn inside_is_kept_whole() {
        let pts = [(0.0, 0.0), (1.0, 0.5), (2.0, -0.5)];
        assert_eq!(clip_polyline(&pts, &R), vec![pts.to_vec()]);
    }

    #[test]
    fn off_scale_start_enters_at_the_edge() {
        let pts = [(0.0, 20.0), (1.0, 0.0), (2.0, 0.0)];
        let out = clip_polyline(&pts, &R);
        assert_eq!(out.len(), 1);
        assert_eq!(out[0][0].1, 1.0);
        assert!((out[0][0].0 - 0.95).abs() < 1e-12);
        assert_eq!(out[0][2], (2.0, 0.0));
    }

    #[test]
    fn excursion_splits_the_line() {
        let pts = [(0.0, 0.0), (1.0, 3.0), (2.0, 0.0)];
        let out = clip_polyline(&pts, &R);
        assert_eq!(out.len(), 2);
        assert_eq!(out[0].last().map(|p| p.1), Some(1.0));
        assert_eq!(out[1][0].1, 1.0);
    }

    #[test]
    fn non_finite_points_break_the_line() {
        let pts = [
            (0.0, 0.0),
            (1.0, 0.1),
            (2.0, f64::NAN),
            (3.0, 0.0),
            (4.0, f64::INFINITY),
        ];
        let out = clip_polyline(&pts, &R);
        assert_eq!(out, vec![vec![(0.0, 0.0), (1.0, 0.1)]]);
    }
}
