//! One writer per output: an output path is claimed for the whole write by an exclusive
//! `flock(2)` on a lock file beside it (`.NAME.lock` in its parent). A second process that
//! claims the same output while the first holds it is refused at once, naming the first's
//! PID; the kernel drops the lock when its holder exits, however it exits (a SIGKILL leaves a
//! lock file nobody holds, which the next writer takes over). Within one process a claim is
//! re-entrant: `paper` publishes its runs inside its own output, and `publish_dir` claims
//! what its caller may already hold.
//!
//! The lock file is removed by its holder on release, so the claim is re-checked after the
//! lock is taken: if the file at the path is no longer the one locked (its holder removed
//! it between our open and our lock), the claim starts again on the new file.

use std::fs::{File, OpenOptions};
use std::io::{self, Read, Seek, Write};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// The lock files this process holds (a claim of one of them again is re-entrant).
static HELD: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn held() -> MutexGuard<'static, Vec<PathBuf>> {
    HELD.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Why an output could not be claimed.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    #[error("output {output} is being written by another maglaunch (process {pid}); wait for it to finish, or choose another --out")]
    Busy { output: String, pid: String },
    #[error("cannot claim output {output} ({lock}): {source}")]
    Io { output: String, lock: String, source: io::Error },
}

/// A claim on an output path, held until dropped.
#[derive(Debug)]
#[must_use = "the output is claimed only while the lock is held"]
pub struct OutputLock {
    /// The locked file, or `None` for a re-entrant claim (the outer claim holds the lock).
    file: Option<File>,
    lock_path: PathBuf,
}

/// The lock file of the output at `target`.
fn lock_path(target: &Path) -> PathBuf {
    let name = target.file_name().map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let parent = target.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    parent.join(format!(".{name}.lock"))
}

/// Claims the output at `target` (a directory or a file; its parent is created).
pub fn claim(target: &Path) -> Result<OutputLock, LockError> {
    let lock_path = lock_path(target);
    let io = |source| LockError::Io {
        output: target.display().to_string(),
        lock: lock_path.display().to_string(),
        source,
    };
    let mut holding = held();
    if holding.contains(&lock_path) {
        return Ok(OutputLock { file: None, lock_path });
    }
    if let Some(parent) = lock_path.parent() {
        std::fs::create_dir_all(parent).map_err(io)?;
    }
    loop {
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&lock_path)
            .map_err(io)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                let mut pid = String::new();
                let _ = file.read_to_string(&mut pid);
                let pid = pid.trim().to_owned();
                let pid = if pid.is_empty() { "unknown".into() } else { pid };
                return Err(LockError::Busy { output: target.display().to_string(), pid });
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(io(e)),
        }
        // Still the file at the path? (Its last holder may have removed it meanwhile.)
        let same = std::fs::metadata(&lock_path)
            .is_ok_and(|m| file.metadata().is_ok_and(|f| f.ino() == m.ino() && f.dev() == m.dev()));
        if !same {
            continue;
        }
        file.set_len(0).map_err(io)?;
        file.rewind().map_err(io)?;
        writeln!(file, "{}", std::process::id()).map_err(io)?;
        holding.push(lock_path.clone());
        return Ok(OutputLock { file: Some(file), lock_path });
    }
}

/// Removes the lock files of every claim this process holds, for an interrupted process
/// about to exit (whose destructors do not run): the kernel drops the locks at exit, and the
/// files must not outlive them. The claims stay held until then.
pub(super) fn remove_lock_files_for_exit() {
    let holding = held();
    for path in holding.iter() {
        let _ = std::fs::remove_file(path);
    }
    // Kept locked: no claim may start after this.
    std::mem::forget(holding);
}

/// Removes the lock file at `path` if no process holds it (a SIGKILLed writer's): taken
/// first, so that a live claim is never touched.
pub(super) fn remove_if_unheld(path: &Path) {
    if held().contains(&path.to_path_buf()) {
        return;
    }
    let Ok(file) = OpenOptions::new().read(true).write(true).open(path) else { return };
    if file.try_lock().is_ok() {
        let _ = std::fs::remove_file(path);
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        let Some(file) = self.file.take() else { return };
        let mut holding = held();
        // Removed while still locked: a claim that opened it meanwhile sees it gone and retries.
        let _ = std::fs::remove_file(&self.lock_path);
        holding.retain(|p| p != &self.lock_path);
        drop(file);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regress_a_claim_is_exclusive_between_processes_reentrant_within_one_and_released() {
        let dir = std::env::temp_dir().join(format!("maglaunch-lock-{}", std::process::id()));
        let target = dir.join("out");
        let outer = claim(&target).unwrap();
        let lock = dir.join(".out.lock");
        assert_eq!(std::fs::read_to_string(&lock).unwrap().trim(), std::process::id().to_string());
        // Another open file description (as another process has) is refused while held.
        let other = File::open(&lock).unwrap();
        assert!(matches!(other.try_lock(), Err(std::fs::TryLockError::WouldBlock)));
        let inner = claim(&target).unwrap();
        assert!(inner.file.is_none(), "a second claim in this process is re-entrant");
        drop(inner);
        assert!(lock.exists(), "the inner claim does not release the outer one");
        drop(outer);
        assert!(!lock.exists(), "released: the lock file is gone");
        assert!(other.try_lock().is_ok(), "and the old file is no longer locked");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn regress_an_unheld_lock_file_is_removed_and_a_held_one_kept() {
        let dir = std::env::temp_dir().join(format!("maglaunch-lock-stale-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let stale = dir.join(".dead.lock");
        std::fs::write(&stale, "4242\n").unwrap();
        remove_if_unheld(&stale);
        assert!(!stale.exists(), "nobody held it: removed");
        let live = dir.join(".live.lock");
        std::fs::write(&live, "4243\n").unwrap();
        let holder = File::open(&live).unwrap();
        holder.try_lock().unwrap();
        remove_if_unheld(&live);
        assert!(live.exists(), "another open file description holds it: kept");
        drop(holder);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
