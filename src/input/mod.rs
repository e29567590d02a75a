//! Reading the files a user names (world files, sweep specs, suite files, run logs, a resumed
//! sweep's results): one reader with one set of checks, made before anything is opened or
//! read, so that no input can hang the process or fill its memory. A path must name a regular
//! file (after links): a FIFO would block `open` forever, `/dev/zero` would never end. Its size
//! must be at most the limit of its kind, checked on the metadata and again while reading (a
//! file that grows while it is read). Text files must be UTF-8. The TOML files among them are
//! then read by [`strict`], the one strict loader of worlds, sweep specs and suites.

pub mod strict;

use std::io::Read;
use std::path::Path;

use thiserror::Error;

/// Largest text file read: a world, spec or suite file (the bundled ones are ≤ 10 KB).
pub const TEXT_MAX_BYTES: u64 = 16 << 20;

/// Largest table read back: a run's `log.csv` or a sweep's `results.csv` (a 20-vehicle chain
/// run logged at 20 Hz for an hour is ~200 MB).
pub const TABLE_MAX_BYTES: u64 = 2 << 30;

/// Why a named file could not be read; the message names the file.
#[derive(Debug, Error)]
pub enum InputError {
    /// It does not exist or cannot be opened or read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file's path as given.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A directory, FIFO, socket or device.
    #[error("{path}: not a regular file ({kind})")]
    NotAFile {
        /// The file's path as given.
        path: String,
        /// What it is instead (`a directory`, `a FIFO`, `a socket`, `a device`).
        kind: &'static str,
    },
    /// Larger than the limit of its kind.
    #[error("{path}: {size} bytes is more than the {limit} bytes a {what} may have")]
    TooLarge {
        /// The file's path as given.
        path: String,
        /// What kind of file it was read as (`world file`, ...), naming its limit.
        what: &'static str,
        /// The file's size (bytes).
        size: u64,
        /// The largest size a file of this kind may have (bytes).
        limit: u64,
    },
    /// Not UTF-8 text.
    #[error("{path}: not UTF-8 text")]
    NotText {
        /// The file's path as given.
        path: String,
    },
}

impl InputError {
    /// The reason alone, without the path (for messages that name the file themselves).
    pub fn reason(&self) -> String {
        match self {
            InputError::Io { source, .. } => source.to_string(),
            InputError::NotAFile { kind, .. } => format!("not a regular file ({kind})"),
            InputError::TooLarge {
                what, size, limit, ..
            } => format!("{size} bytes is more than the {limit} bytes a {what} may have"),
            InputError::NotText { .. } => "not UTF-8 text".into(),
        }
    }
}

/// What a non-regular file is, for the message.
fn kind_of(t: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_dir() {
        "a directory"
    } else if t.is_fifo() {
        "a FIFO"
    } else if t.is_socket() {
        "a socket"
    } else if t.is_char_device() || t.is_block_device() {
        "a device"
    } else {
        "not a file"
    }
}

/// The bytes of the regular file `path`, at most `limit` of them; `what` names its kind in
/// the message (`world file`, `run log`).
pub fn read_bytes(path: &Path, what: &'static str, limit: u64) -> Result<Vec<u8>, InputError> {
    let name = || path.display().to_string();
    let io = |source| InputError::Io {
        path: name(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(InputError::NotAFile {
            path: name(),
            kind: kind_of(meta.file_type()),
        });
    }
    let too_large = |size| InputError::TooLarge {
        path: name(),
        what,
        size,
        limit,
    };
    if meta.len() > limit {
        return Err(too_large(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(limit + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// The UTF-8 text of the regular file `path` (at most [`TEXT_MAX_BYTES`]).
///
/// ```
/// use flotilla::input::{read_text, InputError};
///
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
/// assert!(read_text(path.as_ref(), "world file")?.contains("[simulation]"));
/// let e = read_text("/dev/zero".as_ref(), "world file").unwrap_err();
/// assert!(matches!(e, InputError::NotAFile { kind: "a device", .. }));
/// assert_eq!(e.to_string(), "/dev/zero: not a regular file (a device)");
/// # Ok::<(), InputError>(())
/// ```
pub fn read_text(path: &Path, what: &'static str) -> Result<String, InputError> {
    let bytes = read_bytes(path, what, TEXT_MAX_BYTES)?;
    String::from_utf8(bytes).map_err(|_| InputError::NotText {
        path: path.display().to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_directories_and_fifos_are_refused_before_they_are_opened() {
        for (p, kind) in [("/dev/zero", "a device"), ("/", "a directory")] {
            let e = read_text(p.as_ref(), "world file").unwrap_err();
            assert!(
                matches!(e, InputError::NotAFile { kind: k, .. } if k == kind),
                "{e}"
            );
        }
        let dir = std::env::temp_dir().join(format!("flotilla-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("fifo");
        let _ = std::fs::remove_file(&fifo);
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            let e = read_text(&fifo, "world file").unwrap_err();
            assert_eq!(e.reason(), "not a regular file (a FIFO)");
        }
        let big = dir.join("big.toml");
        std::fs::write(&big, vec![b'#'; 101]).unwrap();
        let e = read_bytes(&big, "world file", 100).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "{}: 101 bytes is more than the 100 bytes a world file may have",
                big.display()
            )
        );
        std::fs::write(&big, [0xff, 0xfe]).unwrap();
        assert!(matches!(
            read_text(&big, "world file"),
            Err(InputError::NotText { .. })
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
