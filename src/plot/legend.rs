//! A legend drawn in its own strip (never over the data), in centred rows.

use plotters::coord::Shift;
use plotters::element::{Circle, PathElement, Text};
use plotters::prelude::{BLACK, DrawingArea, DrawingBackend, IntoFont, RGBColor};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, TextStyle};

use super::font::FAMILY;
use super::render::DrawFail;
use super::style::{LEGEND_SIZE, LINE_WIDTH};

/// How an entry's sample looks.
#[derive(Debug, Clone, Copy)]
pub(super) enum Swatch {
    /// A solid line.
    Line(RGBColor),
    /// A dashed line.
    Dashed(RGBColor),
    /// A hollow circle.
    Marker(RGBColor),
}

/// One legend entry.
#[derive(Debug, Clone)]
pub(super) struct Entry {
    /// The label.
    pub(super) label: String,
    /// The sample.
    pub(super) swatch: Swatch,
}

/// The width of a sample, px.
const SWATCH_W: i32 = 40;
/// Between a sample and its label, px.
const SWATCH_GAP: i32 = 8;
/// Between entries, px.
const ENTRY_GAP: i32 = 34;
/// The height of one legend row, px.
pub(super) const ROW_H: i32 = 30;

fn text_style() -> TextStyle<'static> {
    (FAMILY, LEGEND_SIZE)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center))
}

/// Rows of `(entry index, x offset in the row)` and each row's width, no wider than `width`
/// (an entry wider than that gets a row of its own).
pub(super) type Rows = Vec<(Vec<(usize, i32)>, i32)>;

/// Lays out `entries` in rows at most `width` pixels wide.
pub(super) fn layout<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    width: i32,
) -> Result<Rows, DrawFail> {
    let style = text_style();
    let mut rows: Rows = Vec::new();
    let mut row: Vec<(usize, i32)> = Vec::new();
    let mut x = 0;
    for (i, entry) in entries.iter().enumerate() {
        let (tw, _) = area.estimate_text_size(&entry.label, &style)?;
        let w = SWATCH_W + SWATCH_GAP + i32::try_from(tw).unwrap_or(i32::MAX / 4);
        if !row.is_empty() && x + ENTRY_GAP + w > width {
            rows.push((std::mem::take(&mut row), x));
            x = 0;
        }
        let start = if row.is_empty() { 0 } else { x + ENTRY_GAP };
        row.push((i, start));
        x = start + w;
    }
    if !row.is_empty() {
        rows.push((row, x));
    }
    Ok(rows)
}

/// Draws the rows (from [`layout`]) centred in `area`, starting at pixel row `top`.
pub(super) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    rows: &Rows,
    top: i32,
) -> Result<(), DrawFail> {
    let (w, _) = area.dim_in_pixel();
    let w = i32::try_from(w).unwrap_or(i32::MAX);
    let style = text_style();
    for (r, (row, row_w)) in rows.iter().enumerate() {
        let y = top + i32::try_from(r).unwrap_or(0) * ROW_H + ROW_H / 2;
        let x0 = ((w - row_w) / 2).max(0);
        for &(i, dx) in row {
            let entry = &entries[i];
            let x = x0 + dx;
            match entry.swatch {
                Swatch::Line(c) => area.draw(&PathElement::new(
                    vec![(x, y), (x + SWATCH_W, y)],
                    c.stroke_width(LINE_WIDTH + 1),
                ))?,
                Swatch::Dashed(c) => {
                    for k in 0..3 {
                        let a = x + k * 15;
                        area.draw(&PathElement::new(
                            vec![(a, y), (a + 10, y)],
                            c.stroke_width(LINE_WIDTH + 1),
                        ))?;
                    }
                }
                Swatch::Marker(c) => {
                    area.draw(&Circle::new((x + SWATCH_W / 2, y), 6, c.stroke_width(2)))?;
                }
            }
            area.draw(&Text::new(
                entry.label.clone(),
                (x + SWATCH_W + SWATCH_GAP, y),
                &style,
            ))?;
        }
    }
    Ok(())
}
