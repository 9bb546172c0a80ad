//! Random mutations of real input files for the fuzz targets
//! (`crates/robots/tests/it/fuzz_urdf.rs`, and `tests/it/fuzz_inputs.rs` of the facade, which
//! includes this file by path).
//!
//! A mutation works on the bytes of the text (the result is read back as lossy UTF-8) and
//! mimics the ways a hand-edited file goes wrong: a span deleted or duplicated, a number
//! replaced by `NaN`, `inf`, `-1`, `1e308`, nothing..., the file truncated, two XML tags or two
//! lines swapped, a line deleted or duplicated, a quoted value replaced, a fragment inserted.

use proptest::prelude::*;

/// Replacement texts for a number: non-finite, negative, huge, tiny, empty, not a number.
pub(crate) const BAD_NUMBERS: [&str; 20] = [
    "NaN",
    "nan",
    "inf",
    "-inf",
    "Infinity",
    "-1",
    "0",
    "-0",
    "1e308",
    "-1e308",
    "1e999",
    "1e-320",
    "",
    " ",
    "abc",
    "0x10",
    "1 2",
    "1,5",
    "99999999999999999999999",
    "+",
];

/// Fragments inserted at a random place (XML, TOML and xacro pieces).
pub(crate) const FRAGMENTS: [&str; 16] = [
    "<",
    ">",
    "</robot>",
    "<link name=\"x\"/>",
    "<joint name=\"j\" type=\"fixed\"/>",
    "<xacro:property name=\"p\" value=\"1\"/>",
    "${p}",
    "$(arg a)",
    "&amp;",
    "&bogus;",
    "<![CDATA[",
    "<!--",
    "\"",
    "=",
    "[",
    "\n[reference]\n",
];

/// A place in the text, taken modulo the number of places of the kind the mutation needs.
pub(crate) type Index = u64;

/// One mutation; indices are taken modulo the number of places of that kind in the text.
#[derive(Debug, Clone)]
pub(crate) enum Mutation {
    /// Delete `len` bytes from `at`.
    Delete(Index, usize),
    /// Insert a copy of `len` bytes from `at` right after them.
    Duplicate(Index, usize),
    /// Replace the `which`-th number with `BAD_NUMBERS[with]`.
    Number(Index, usize),
    /// Keep only the bytes before `at`.
    Truncate(Index),
    /// Swap two `<...>` tags.
    SwapTags(Index, Index),
    /// Swap two lines.
    SwapLines(Index, Index),
    /// Delete a line.
    DeleteLine(Index),
    /// Duplicate a line.
    DuplicateLine(Index),
    /// Replace the inside of the `which`-th `"..."` with the text given.
    Quoted(Index, String),
    /// Insert `FRAGMENTS[k]` at `at`.
    Insert(Index, usize),
}

/// Any one mutation.
pub(crate) fn mutation() -> impl Strategy<Value = Mutation> {
    let i = any::<u64>;
    prop_oneof![
        1 => (i(), 1usize..64).prop_map(|(a, n)| Mutation::Delete(a, n)),
        1 => (i(), 1usize..256).prop_map(|(a, n)| Mutation::Duplicate(a, n)),
        3 => (i(), 0..BAD_NUMBERS.len()).prop_map(|(a, k)| Mutation::Number(a, k)),
        1 => i().prop_map(Mutation::Truncate),
        1 => (i(), i()).prop_map(|(a, b)| Mutation::SwapTags(a, b)),
        1 => (i(), i()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        1 => i().prop_map(Mutation::DeleteLine),
        1 => i().prop_map(Mutation::DuplicateLine),
        1 => (i(), "[a-z_0-9 .${}()-]{0,12}").prop_map(|(a, s)| Mutation::Quoted(a, s)),
        1 => (i(), 0..FRAGMENTS.len()).prop_map(|(a, k)| Mutation::Insert(a, k)),
    ]
}

/// One to six mutations in a row.
pub(crate) fn mutations() -> impl Strategy<Value = Vec<Mutation>> {
    proptest::collection::vec(mutation(), 1..7)
}

/// Byte spans `[start, end)` of the numbers in `b`.
fn numbers(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            || (matches!(b[i], b'-' | b'+' | b'.')
                && b.get(i + 1).is_some_and(|c| c.is_ascii_digit()));
        let after_word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if starts && !after_word {
            let start = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || b"+-.eE".contains(&b[i])) {
                i += 1;
            }
            out.push((start, i));
        } else {
            i += 1;
        }
    }
    out
}

/// Byte spans of `<...>` tags.
fn tags(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while let Some(s) = b[i..].iter().position(|&c| c == b'<').map(|p| p + i) {
        match b[s..].iter().position(|&c| c == b'>') {
            Some(e) => {
                out.push((s, s + e + 1));
                i = s + e + 1;
            }
            None => break,
        }
    }
    out
}

/// Byte spans of lines, newline included.
fn lines(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, &c) in b.iter().enumerate() {
        if c == b'\n' {
            out.push((start, i + 1));
            start = i + 1;
        }
    }
    if start < b.len() {
        out.push((start, b.len()));
    }
    out
}

/// Byte spans of the insides of `"..."`.
fn quoted(b: &[u8]) -> Vec<(usize, usize)> {
    let q: Vec<usize> = (0..b.len()).filter(|&i| b[i] == b'"').collect();
    q.chunks_exact(2).map(|p| (p[0] + 1, p[1])).collect()
}

/// `b` with span `x` and the later, disjoint span `y` swapped.
fn swap(b: &[u8], x: (usize, usize), y: (usize, usize)) -> Vec<u8> {
    let (x, y) = if x.0 <= y.0 { (x, y) } else { (y, x) };
    if x.1 > y.0 {
        return b.to_vec();
    }
    [
        &b[..x.0],
        &b[y.0..y.1],
        &b[x.1..y.0],
        &b[x.0..x.1],
        &b[y.1..],
    ]
    .concat()
}

fn splice(b: &[u8], span: (usize, usize), with: &[u8]) -> Vec<u8> {
    [&b[..span.0], with, &b[span.1..]].concat()
}

/// `i` modulo `len` (`len > 0`).
fn modulo(i: Index, len: usize) -> usize {
    (i % len as u64) as usize
}

fn pick(spans: &[(usize, usize)], i: &Index) -> Option<(usize, usize)> {
    (!spans.is_empty()).then(|| spans[modulo(*i, spans.len())])
}

/// A byte offset in `0..=len`.
fn offset(len: usize, i: &Index) -> usize {
    modulo(*i, len + 1)
}

/// Applies one mutation to `b`.
pub(crate) fn apply_one(b: &[u8], m: &Mutation) -> Vec<u8> {
    let n = b.len();
    match m {
        Mutation::Delete(at, len) => {
            let s = offset(n, at);
            splice(b, (s, (s + len).min(n)), b"")
        }
        Mutation::Duplicate(at, len) => {
            let s = offset(n, at);
            let e = (s + len).min(n);
            let copy = b[s..e].to_vec();
            splice(b, (e, e), &copy)
        }
        Mutation::Number(which, k) => match pick(&numbers(b), which) {
            Some(span) => splice(b, span, BAD_NUMBERS[*k].as_bytes()),
            None => b.to_vec(),
        },
        Mutation::Truncate(at) => b[..offset(n, at)].to_vec(),
        Mutation::SwapTags(x, y) => {
            let t = tags(b);
            match (pick(&t, x), pick(&t, y)) {
                (Some(x), Some(y)) => swap(b, x, y),
                _ => b.to_vec(),
            }
        }
        Mutation::SwapLines(x, y) => {
            let l = lines(b);
            match (pick(&l, x), pick(&l, y)) {
                (Some(x), Some(y)) => swap(b, x, y),
                _ => b.to_vec(),
            }
        }
        Mutation::DeleteLine(which) => match pick(&lines(b), which) {
            Some(span) => splice(b, span, b""),
            None => b.to_vec(),
        },
        Mutation::DuplicateLine(which) => match pick(&lines(b), which) {
            Some(span) => splice(b, (span.1, span.1), &b[span.0..span.1]),
            None => b.to_vec(),
        },
        Mutation::Quoted(which, text) => match pick(&quoted(b), which) {
            Some(span) => splice(b, span, text.as_bytes()),
            None => b.to_vec(),
        },
        Mutation::Insert(at, k) => {
            let s = offset(n, at);
            splice(b, (s, s), FRAGMENTS[*k].as_bytes())
        }
    }
}

/// `text` with the mutations applied in order, as lossy UTF-8.
pub(crate) fn apply(text: &str, ms: &[Mutation]) -> String {
    let out = ms
        .iter()
        .fold(text.as_bytes().to_vec(), |b, m| apply_one(&b, m));
    String::from_utf8_lossy(&out).into_owned()
}

#[test]
fn mutations_do_what_they_say() {
    let t = "<a x=\"1.5\"/>\n<b y=\"-2\"/>\n";
    let zero: Index = 0;
    assert_eq!(
        apply(t, &[Mutation::Number(zero, 0)]),
        "<a x=\"NaN\"/>\n<b y=\"-2\"/>\n"
    );
    assert_eq!(
        apply(t, &[Mutation::SwapTags(zero, 1)]),
        "<b y=\"-2\"/>\n<a x=\"1.5\"/>\n"
    );
    assert_eq!(apply(t, &[Mutation::DeleteLine(zero)]), "<b y=\"-2\"/>\n");
    assert_eq!(apply(t, &[Mutation::Truncate(zero)]), "");
    assert_eq!(
        apply(t, &[Mutation::Quoted(zero, "${p}".into())]),
        "<a x=\"${p}\"/>\n<b y=\"-2\"/>\n"
    );
    assert_eq!(numbers(b"x1 -2 a5 .5e3"), vec![(3, 5), (9, 13)]);
}
