//! The error type of the plotting functions.

use std::path::PathBuf;

/// Why a figure could not be written. Every variant names the file (or, for
/// [`PlotError::NoData`], the output base path) it concerns.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// There is nothing to plot: no runs, or no finite row in any of them.
    #[error("{}: nothing to plot: {what}", path.display())]
    NoData {
        /// The output base path (without extension).
        path: PathBuf,
        /// What was missing.
        what: String,
    },
    /// The embedded font could not be registered with plotters.
    #[error("{}: cannot register the embedded font: {reason}", path.display())]
    Font {
        /// The file that was about to be drawn.
        path: PathBuf,
        /// What failed.
        reason: String,
    },
    /// The output directory could not be created.
    #[error("{}: cannot create the output directory: {source}", path.display())]
    Io {
        /// The file that was about to be written.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// Drawing, encoding or writing failed (the backend's message).
    #[error("{}: drawing failed: {reason}", path.display())]
    Draw {
        /// The file being drawn.
        path: PathBuf,
        /// The backend's message.
        reason: String,
    },
}
