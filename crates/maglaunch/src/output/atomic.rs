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
    let removed = guard.iter().filter(|p| remove_abandoned(p)).count();
    // The outputs' claims end with the process; their lock files go now (no destructor runs).
    super::lock::remove_lock_files_for_exit();
    // Kept locked until the process exits: nothing may be published after this.
    std::mem::forget(guard);
    removed
}

/// Removes an abandoned temporary file or staging directory; whether it is gone.
///
/// Other threads may still be writing into a staging directory, and not every file there is
/// tracked (a figure's own temporary file is not): one created between `remove_dir_all`'s
/// listing and its last `rmdir` makes that fail, and the directory was left behind. So a
/// staging directory `.NAME.partialPID` is first renamed to `.NAME.abandonedPID`: a file
/// created by its old path after that fails, and nothing more can appear in it. (A process
/// killed between the two steps leaves `.NAME.abandonedPID`, which the next publish of
/// `NAME` removes as it does a dead writer's staging directory.)
fn remove_abandoned(path: &Path) -> bool {
    if !path.is_dir() {
        return std::fs::remove_file(path).is_ok();
    }
    let aside = path.file_name().and_then(|n| n.to_str()).and_then(|n| {
        let at = n.rfind(".partial")?;
        Some(path.with_file_name(format!("{}.abandoned{}", &n[..at], &n[at + ".partial".len()..])))
    });
    let target = match aside {
        Some(aside) if std::fs::rename(path, &aside).is_ok() => aside,
        _ => path.to_path_buf(),
    };
    // Without the rename (a directory not named as a staging one), try until it is gone.
    (0..100).any(|_| std::fs::remove_dir_all(&target).is_ok() || !target.exists())
}

/// Creates the directory `path` (and its parents) in an output being written, under the lock
/// of the unfinished writes. A directory made without it could bring back an output's
/// staging directory that an interrupt had just removed (its parent), left behind empty; with
/// it, an interrupted process stops here until it exits.
pub fn create_output_dir(path: &Path) -> io::Result<()> {
    let _tracked = unfinished();
    std::fs::create_dir_all(path)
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
    let result = (|| {
        // Created and tracked under one lock: an interrupt sees the file tracked, or stops
        // this thread before it exists.
        let created = {
            let mut tracked = unfinished();
            let file = File::create(&tmp)?;
            tracked.push(tmp.clone());
            file
        };
        let mut w = BufWriter::new(created);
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

    /// A staging directory that another thread keeps writing files into (as a figure's
    /// writer does, untracked) is still removed whole, and stays removed.
    #[test]
    fn regress_an_abandoned_staging_directory_is_removed_while_written_into() {
        let root = std::env::temp_dir().join(format!("maglaunch-abandon-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let staging = root.join(".paper.partial123");
        std::fs::create_dir_all(&staging).unwrap();
        for i in 0..200 {
            std::fs::write(staging.join(format!("run{i}.csv")), "t_s\n0").unwrap();
        }
        let stop = std::sync::atomic::AtomicBool::new(false);
        let (removed, created) = std::thread::scope(|s| {
            let writer = s.spawn(|| {
                let mut created = 0;
                for i in 0.. {
                    if stop.load(std::sync::atomic::Ordering::Relaxed) {
                        break;
                    }
                    created +=
                        usize::from(std::fs::write(staging.join(format!(".fig{i}.tmp.png")), "png").is_ok());
                }
                created
            });
            // The writer is writing before the removal starts.
            while std::fs::read_dir(&staging).map_or(0, |d| d.count()) < 210 {
                std::thread::yield_now();
            }
            let removed = remove_abandoned(&staging);
            stop.store(true, std::sync::atomic::Ordering::Relaxed);
            (removed, writer.join().unwrap())
        });
        assert!(created >= 10, "the writer wrote {created} files");
        assert!(removed, "reported as removed");
        let left: Vec<_> = std::fs::read_dir(&root).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert!(left.is_empty(), "left beside it: {left:?}");
        std::fs::remove_dir_all(&root).unwrap();
    }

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
