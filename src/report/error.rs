//! Why a report could not be written, and i/o errors that name their file.

use std::path::{Path, PathBuf};

/// Why the figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Reading the log or writing a panel failed; the message names the file.
    #[error("i/o error: {0}")]
    Io(#[from] std::io::Error),
    /// Writing an output failed: the command's fault is the disk, not its input (exit 1).
    #[error("cannot write {}: {source}", path.display())]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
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

/// A failure to write the output `path`.
pub(crate) fn write_error(path: &Path) -> impl FnOnce(std::io::Error) -> ReportError + '_ {
    move |source| ReportError::Write {
        path: path.to_path_buf(),
        source,
    }
}

impl From<crate::runlog::LogError> for ReportError {
    fn from(e: crate::runlog::LogError) -> Self {
        match e {
            crate::runlog::LogError::Io(e) => ReportError::Io(e),
            crate::runlog::LogError::Format(m) => ReportError::Format(m),
        }
    }
}

impl ReportError {
    /// An output could not be written (exit 1); every other report error is about the input.
    pub fn is_write(&self) -> bool {
        matches!(self, ReportError::Write { .. })
    }
}
