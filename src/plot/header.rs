//! The strip above the plots: title, notes and legend.

use plotters::coord::Shift;
use plotters::element::Text;
use plotters::prelude::{BLACK, DrawingArea, DrawingBackend, IntoFont, RGBColor};
use plotters::style::Color;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::font::FAMILY;
use super::legend::{self, Entry, ROW_H};
use super::render::DrawFail;
use super::style::{NOTE_SIZE, TITLE_SIZE};

/// What goes above the plots.
#[derive(Debug)]
pub(super) struct Header<'a> {
    /// The figure title.
    pub(super) title: &'a str,
    /// Smaller lines under the title (e.g. how a range was chosen).
    pub(super) notes: &'a [String],
    /// The legend, shared by all panels.
    pub(super) legend: &'a [Entry],
}

const TOP_PAD: i32 = 12;
const TITLE_H: i32 = 40;
const NOTE_H: i32 = 24;
const BOTTOM_PAD: i32 = 6;

fn to_i32(n: usize) -> i32 {
    i32::try_from(n).unwrap_or(i32::MAX / 64)
}

/// Draws the header at the top of `root` and returns the area below it.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    header: &Header<'_>,
) -> Result<DrawingArea<DB, Shift>, DrawFail> {
    let (w, _) = root.dim_in_pixel();
    let w = i32::try_from(w).unwrap_or(i32::MAX);
    let rows = legend::layout(root, header.legend, w - 40)?;
    let notes_h = to_i32(header.notes.len()) * NOTE_H;
    let height = TOP_PAD + TITLE_H + notes_h + to_i32(rows.len()) * ROW_H + BOTTOM_PAD;
    let (head, body) = root.split_vertically(height);
    let centred = Pos::new(HPos::Center, VPos::Top);
    let title = (FAMILY, TITLE_SIZE).into_font().color(&BLACK).pos(centred);
    head.draw(&Text::new(
        header.title.to_owned(),
        (w / 2, TOP_PAD),
        &title,
    ))?;
    let note = (FAMILY, NOTE_SIZE)
        .into_font()
        .color(&RGBColor(70, 70, 70).to_rgba())
        .pos(centred);
    for (i, text) in header.notes.iter().enumerate() {
        let y = TOP_PAD + TITLE_H + to_i32(i) * NOTE_H;
        head.draw(&Text::new(text.clone(), (w / 2, y), &note))?;
    }
    legend::draw(&head, header.legend, &rows, TOP_PAD + TITLE_H + notes_h)?;
    Ok(body)
}
