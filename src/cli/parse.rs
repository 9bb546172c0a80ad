//! Parsing of command-line vectors such as `--state 2.5,6,-0.5236,0,0`.

use crate::Error;

/// Parses exactly `n` comma-separated finite numbers for the argument `what`.
pub fn parse_vector(what: &str, text: &str, n: usize) -> Result<Vec<f64>, Error> {
    let bad = |reason: String| Error::InvalidArgument {
        what: what.to_string(),
        reason,
    };
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != n {
        return Err(bad(format!(
            "expected {n} comma-separated numbers, got {} in {:?}",
            parts.len(),
            crate::cli::shorten(text)
        )));
    }
    parts
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let v: f64 = p.parse().map_err(|_| {
                bad(format!(
                    "entry {} ({:?}) is not a number",
                    i + 1,
                    crate::cli::shorten(p)
                ))
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(bad(format!(
                    "entry {} ({}) is not finite",
                    i + 1,
                    crate::cli::shorten(p)
                )))
            }
        })
        .collect()
}

/// Parses comma-separated finite numbers for the argument `what` (any count).
pub fn parse_list(what: &str, text: &str) -> Result<Vec<f64>, Error> {
    let n = text.split(',').count();
    parse_vector(what, text, n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_and_rejects() {
        assert_eq!(
            parse_vector("s", "1, -2.5,3e-1", 3).unwrap(),
            vec![1.0, -2.5, 0.3]
        );
        for (text, needle) in [
            ("1,2", "expected 3"),
            ("1,x,3", "entry 2"),
            ("1,2,inf", "not finite"),
            ("1,NaN,3", "not finite"),
        ] {
            let msg = parse_vector("s", text, 3).unwrap_err().to_string();
            assert!(msg.contains(needle), "{text}: {msg}");
        }
        // A 50 000-entry list is not echoed back whole.
        let long = vec!["1"; 50_000].join(",");
        let msg = parse_vector("--state", &long, 5).unwrap_err().to_string();
        assert!(
            msg.contains("expected 5") && msg.contains("got 50000"),
            "{msg}"
        );
        assert!(msg.len() < 200, "{} characters: {msg}", msg.len());
    }
}
