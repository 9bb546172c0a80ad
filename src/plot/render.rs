//! Drawing one figure on both backends and writing `<base>.png` and `<base>.svg`.

use std::ffi::OsString;
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::drawing::DrawingAreaErrorKind;
use plotters::prelude::{BitMapBackend, DrawingArea, DrawingBackend, IntoDrawingArea, SVGBackend};

use super::{FIGURE_SIZE, PlotError, font};

/// A drawing failure, as text (each backend has its own error type).
#[derive(Debug)]
pub(super) struct DrawFail(pub(super) String);

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for DrawFail {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        Self(e.to_string())
    }
}

/// Which file is being drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Target {
    /// The bitmap: wide polylines are drawn segment by segment (see [`super::series`]).
    Png,
    /// The vector file.
    Svg,
}

/// A figure that can be drawn on any backend.
pub(super) trait Figure {
    /// Draws the whole figure on `root` (of [`FIGURE_SIZE`]).
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> Result<(), DrawFail>;
}

/// `<base>.<ext>`: the extension is appended, not substituted.
fn with_ext(base: &Path, ext: &str) -> PathBuf {
    let mut s = OsString::from(base.as_os_str());
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

/// Draws `fig` into `<out_base>.png` and `<out_base>.svg`, creating the directory if needed.
pub(super) fn write_png_and_svg(out_base: &Path, fig: &impl Figure) -> Result<(), PlotError> {
    let png = with_ext(out_base, "png");
    let svg = with_ext(out_base, "svg");
    font::ensure_registered().map_err(|reason| PlotError::Font {
        path: png.clone(),
        reason,
    })?;
    if let Some(dir) = png.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| PlotError::Io {
            path: png.clone(),
            source,
        })?;
    }
    let draw_err = |path: &Path| {
        let path = path.to_path_buf();
        move |e: DrawFail| PlotError::Draw { path, reason: e.0 }
    };
    // Each file is drawn under a temporary name beside it and renamed into place
    // (`crate::runner::render_file_atomically`): a failed or interrupted figure never leaves
    // a truncated file under its name.
    let rename_err = |path: &Path| {
        let path = path.to_path_buf();
        move |source: std::io::Error| PlotError::Io { path, source }
    };
    crate::runner::render_file_atomically(
        &png,
        |tmp| {
            let root = BitMapBackend::new(tmp, FIGURE_SIZE).into_drawing_area();
            fig.draw(&root, Target::Png).map_err(draw_err(&png))?;
            root.present().map_err(|e| draw_err(&png)(e.into()))
        },
        rename_err(&png),
    )?;
    crate::runner::render_file_atomically(
        &svg,
        |tmp| {
            let root = SVGBackend::new(tmp, FIGURE_SIZE).into_drawing_area();
            fig.draw(&root, Target::Svg).map_err(draw_err(&svg))?;
            root.present().map_err(|e| draw_err(&svg)(e.into()))
        },
        rename_err(&svg),
    )?;
    Ok(())
}
