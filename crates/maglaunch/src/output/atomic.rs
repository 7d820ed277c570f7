//! Atomic file writing: write to a temporary file beside the target, flush and sync, then
//! rename over the target. A crash or interrupt leaves the old file or none, never half a file.
//!
//! The temporaries being written (these files, and `publish_dir`'s staging directories) are
//! tracked, so that a signal handler can remove them before the process exits
//! ([`abandon_unfinished_writes`]): an interrupted command leaves no `.NAME.tmp` or
//! `.NAME.partial` behind.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// Temporary files and staging directories being written by this process.
static UNFINISHED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// The list of unfinished writes, locked: a rename that publishes one happens under it.
pub(crate) fn unfinished() -> MutexGuard<'static, Vec<PathBuf>> {
    UNFINISHED.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Removes every unfinished temporary file and staging directory, and blocks any further
/// write from being published (the lock is kept): for a signal handler (SIGINT, SIGTERM)
/// just before the process exits, so that every output is left as it was. A publish is
/// atomic with respect to this: its target is replaced whole or untouched. Returns how many
/// were removed.
pub fn abandon_unfinished_writes() -> usize {
    let guard = unfinished();
    let removed = guard
        .iter()
        .filter(
            |p| if p.is_dir() { std::fs::remove_dir_all(p).is_ok() } else { std::fs::remove_file(p).is_ok() },
        )
        .count();
    // Kept locked until the process exits: nothing may be published after this.
    std::mem::forget(guard);
    removed
}

/// Writes `value` to `path` as pretty JSON with a final newline, atomically.
pub fn write_json_atomically(path: &Path, value: &impl serde::Serialize) -> io::Result<()> {
    write_atomically(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value)?;
        w.write_all(b"\n")
    })
}

/// Writes `path` through `fill`, atomically.
pub fn write_atomically(path: &Path, fill: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> io::Result<()> {
    let file_name = path.file_name().ok_or_else(|| io::Error::other("output path has no file name"))?;
    let tmp = path.with_file_name(format!(".{}.tmp{}", file_name.to_string_lossy(), std::process::id()));
    unfinished().push(tmp.clone());
    let result = (|| {
        let mut w = BufWriter::new(File::create(&tmp)?);
        fill(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        let mut tracked = unfinished();
        std::fs::rename(&tmp, path)?;
        tracked.retain(|p| p != &tmp);
        Ok(())
    })();
    let mut tracked = unfinished();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    tracked.retain(|p| p != &tmp);
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regress_failed_write_leaves_no_file_behind() {
        let dir = std::env::temp_dir().join(format!("maglaunch-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("out.csv");
        let err = write_atomically(&target, |w| {
            w.write_all(b"half a row")?;
            Err(io::Error::other("interrupted"))
        });
        assert!(err.is_err());
        assert!(!target.exists());
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "temporary file removed");
        write_atomically(&target, |w| w.write_all(b"ok")).unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "ok");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
