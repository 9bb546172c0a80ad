//! Number formatting for tick labels and notes: no "-0", no "20.0", no float noise.

/// `s` without trailing zeros after a decimal point (and without a bare trailing point);
/// `"-0"` becomes `"0"`.
fn trim(s: String) -> String {
    let t = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if t == "-0" {
        "0".to_owned()
    } else {
        t.to_owned()
    }
}

/// `v` in scientific notation with at most 3 decimals in the mantissa (`1.5e9`).
fn sci(v: f64) -> String {
    let s = format!("{v:.3e}");
    match s.split_once('e') {
        Some((mantissa, exp)) => format!("{}e{exp}", trim(mantissa.to_owned())),
        None => s,
    }
}

/// `x` with at most 3 decimals and no trailing zeros (scientific from 10⁵ on).
pub(super) fn short(x: f64) -> String {
    if x.abs() >= 1e5 {
        sci(x)
    } else {
        trim(format!("{x:.3}"))
    }
}

/// A tick label for `v` on an axis spanning `span` with at most `max_labels` labels: one
/// decimal more than the label spacing needs, then trailing zeros trimmed.
///
/// Magnitudes of 10⁵ and more are written in scientific notation (`1.5e9`).
pub(super) fn tick(v: f64, span: f64, max_labels: usize) -> String {
    if v.abs() >= 1e5 {
        return sci(v);
    }
    let step = span / f64::from(u32::try_from(max_labels.max(1)).unwrap_or(u32::MAX));
    let decimals = if step.is_finite() && step > 0.0 {
        // Bounded by the clamp, so the cast cannot truncate meaningfully.
        (1.0 - step.log10().floor()).clamp(0.0, 12.0) as usize
    } else {
        3
    };
    trim(format!("{v:.decimals$}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_are_clean() {
        assert_eq!(tick(20.000000001, 140.0, 10), "20");
        assert_eq!(tick(-1e-17, 1.0, 7), "0");
        assert_eq!(tick(0.30000000000000004, 1.0, 7), "0.3");
        assert_eq!(tick(0.05, 0.18, 7), "0.05");
        assert_eq!(tick(-2.0, 9.0, 10), "-2");
        assert_eq!(tick(1.5e9, 2e9, 6), "1.5e9");
        assert_eq!(tick(-2e5, 1e6, 6), "-2e5");
        assert_eq!(short(5.0), "5");
        assert_eq!(short(19.0423), "19.042");
        assert_eq!(short(9.9e7), "9.9e7");
    }
}
