//! The embedded font, registered with plotters once per process.

use std::sync::OnceLock;

use plotters::style::{FontStyle, register_font};

/// DejaVu Sans (see `assets/DejaVuSans-LICENSE.txt`).
const DEJAVU_SANS: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/assets/DejaVuSans.ttf"
));

/// The font family every text of the figures uses.
pub(super) const FAMILY: &str = "sans-serif";

static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();

/// Registers the embedded font as [`FAMILY`] (only the first call does the work); the error
/// is the reason it failed.
pub(super) fn ensure_registered() -> Result<(), String> {
    REGISTERED
        .get_or_init(|| {
            register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS)
                .map_err(|_| "the embedded DejaVu Sans is not a valid font".to_owned())
        })
        .clone()
}
