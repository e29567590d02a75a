//! Output directories: one writer at a time (an advisory lock held while a run or a sweep
//! writes, released when the process ends, even by a crash), and no stale outputs of an earlier
//! run left beside new ones.

use std::fs::File;
use std::path::{Path, PathBuf};

/// The lock file's name inside an output directory.
const LOCK: &str = ".flotilla.lock";

/// Why a directory could not be taken.
#[derive(Debug, thiserror::Error)]
pub enum OutDirError {
    /// Another process holds the directory's lock.
    #[error("{}: in use by another flotilla process (it holds {LOCK}); wait for it or choose another --out", .0.display())]
    Busy(PathBuf),
    /// The path names something that is not a directory (an existing file).
    #[error("{}: not a directory (--out must name a directory, new or existing)", .0.display())]
    NotADirectory(PathBuf),
    /// The directory or its lock file could not be created or locked.
    #[error("cannot lock {}: {}", .0.display(), .1)]
    Io(PathBuf, std::io::Error),
}

/// An output directory held by this process until dropped.
#[derive(Debug)]
pub struct Held {
    _lock: File,
}

/// Creates `dir` if needed and takes its lock; a second writer gets [`OutDirError::Busy`].
pub fn hold(dir: &Path) -> Result<Held, OutDirError> {
    let io = |e| OutDirError::Io(dir.to_path_buf(), e);
    if dir.exists() && !dir.is_dir() {
        return Err(OutDirError::NotADirectory(dir.to_path_buf()));
    }
    std::fs::create_dir_all(dir).map_err(io)?;
    let f = File::create(dir.join(LOCK)).map_err(io)?;
    match f.try_lock() {
        Ok(()) => Ok(Held { _lock: f }),
        Err(std::fs::TryLockError::WouldBlock) => Err(OutDirError::Busy(dir.to_path_buf())),
        Err(std::fs::TryLockError::Error(e)) => Err(io(e)),
    }
}

/// Removes the files of `dir` whose names `ours` accepts (only plain files directly in it):
/// what an earlier run wrote there, so nothing stale sits beside the new outputs.
pub fn clear(dir: &Path, ours: impl Fn(&str) -> bool) -> std::io::Result<()> {
    for e in std::fs::read_dir(dir)? {
        let e = e?;
        let name = e.file_name();
        if e.file_type()?.is_file() && name.to_str().is_some_and(&ours) {
            std::fs::remove_file(e.path())?;
        }
    }
    Ok(())
}
