//! Why a report could not be written, and i/o errors that name their file.

use std::path::Path;

/// Why the figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Reading the log or writing a panel failed; the message names the file.
    #[error("i/o error: {0}")]
    Io(#[from] std::io::Error),
    /// The log is malformed (missing column, wrong field count, non-numeric value, …).
    #[error("malformed log: {0}")]
    Format(String),
    /// The plotting library failed.
    #[error("plotting failed: {0}")]
    Plot(String),
}

/// An i/o error that names what failed on which file.
pub(crate) fn io_error(e: std::io::Error, what: &str, path: &Path) -> ReportError {
    ReportError::Io(std::io::Error::new(
        e.kind(),
        format!("{what} {}: {e}", path.display()),
    ))
}
