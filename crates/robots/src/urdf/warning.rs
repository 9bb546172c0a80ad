//! Warnings of the URDF reader and builders: what a file holds that pfaff ignores, defaults or
//! uses as given although it is suspicious (`docs/urdf.md`, "What the reader warns about").

use std::fmt;

use serde::{Serialize, Serializer};

/// The same kind of warning more often than this in one file is printed once, with the count.
pub const REPEAT_LIMIT: usize = 3;

/// At most this many line numbers are listed in a condensed warning.
const LINES_SHOWN: usize = 8;

/// One warning about a URDF file: something ignored, defaulted, or used as given although it is
/// not what a real body or the URDF format allows.
///
/// `Display` is one line, `FILE:LINE: message` (the command line prints it after
/// `pfaff: warning: `); a warning that stands for several of the same kind (more than
/// [`REPEAT_LIMIT`] in one file) adds ` (and N more like it, at lines …)`. It serializes as that
/// line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UrdfWarning {
    /// The file's path, or `URDF text`.
    pub source: String,
    /// The 1-based line of the element concerned (of the first one, when condensed).
    pub line: usize,
    /// What was found and what was done about it.
    pub message: String,
    /// The kind of quirk: warnings of the same kind are condensed together.
    pub kind: String,
    /// The lines of the further warnings of this kind that this one stands for (empty: one).
    pub more_lines: Vec<usize>,
}

impl UrdfWarning {
    /// A single warning.
    pub(crate) fn new(
        source: &str,
        line: usize,
        kind: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        // One line whatever the file holds: a quoted fragment of it may span lines.
        let message: String = message
            .into()
            .chars()
            .map(|c| if c.is_control() { ' ' } else { c })
            .collect();
        Self {
            source: source.to_owned(),
            line,
            message,
            kind: kind.into(),
            more_lines: Vec::new(),
        }
    }

    /// How many warnings this one stands for.
    pub fn count(&self) -> usize {
        1 + self.more_lines.len()
    }
}

impl fmt::Display for UrdfWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.source, self.line, self.message)?;
        if !self.more_lines.is_empty() {
            let shown: Vec<String> = self
                .more_lines
                .iter()
                .take(LINES_SHOWN)
                .map(usize::to_string)
                .collect();
            let ellipsis = if self.more_lines.len() > LINES_SHOWN {
                ", …"
            } else {
                ""
            };
            write!(
                f,
                " (and {} more like it, at lines {}{ellipsis})",
                self.more_lines.len(),
                shown.join(", ")
            )?;
        }
        Ok(())
    }
}

impl Serialize for UrdfWarning {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

/// Condenses `warnings`: the kinds that occur more than [`REPEAT_LIMIT`] times become one
/// warning (the first, with the others' lines); the result is in line order.
pub(crate) fn condense(warnings: Vec<UrdfWarning>) -> Vec<UrdfWarning> {
    let count = |kind: &str| -> usize {
        warnings
            .iter()
            .filter(|w| w.kind == kind)
            .map(UrdfWarning::count)
            .sum()
    };
    let mut out: Vec<UrdfWarning> = Vec::new();
    for w in &warnings {
        if count(&w.kind) <= REPEAT_LIMIT {
            out.push(w.clone());
            continue;
        }
        match out.iter_mut().find(|o| o.kind == w.kind) {
            Some(first) => {
                first.more_lines.push(w.line);
                first.more_lines.extend(&w.more_lines);
            }
            None => out.push(w.clone()),
        }
    }
    out.sort_by_key(|w| w.line);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_line_each_and_repeats_condensed_with_their_count() {
        let w = |line, kind: &str| UrdfWarning::new("r.urdf", line, kind, format!("{kind} here"));
        let single = w(7, "a");
        assert_eq!(single.to_string(), "r.urdf:7: a here");
        // Three of a kind stay apart; five of a kind become one line with the count.
        let mut list = vec![w(1, "a"), w(2, "b"), w(3, "a"), w(4, "a")];
        list.extend((10..15).map(|l| w(l, "c")));
        let out = condense(list);
        let text: Vec<String> = out.iter().map(ToString::to_string).collect();
        assert_eq!(
            text,
            [
                "r.urdf:1: a here",
                "r.urdf:2: b here",
                "r.urdf:3: a here",
                "r.urdf:4: a here",
                "r.urdf:10: c here (and 4 more like it, at lines 11, 12, 13, 14)",
            ]
        );
        assert_eq!(out[4].count(), 5);
        // Condensing again changes nothing; adding one more "a" condenses the four.
        assert_eq!(condense(out.clone()), out);
        let mut more = out;
        more.push(w(20, "a"));
        let again = condense(more);
        assert_eq!(
            again[0].to_string(),
            "r.urdf:1: a here (and 3 more like it, at lines 3, 4, 20)"
        );
        assert_eq!(
            serde_json::to_string(&again[0]).unwrap(),
            "\"r.urdf:1: a here (and 3 more like it, at lines 3, 4, 20)\""
        );
    }
}
