//! Publication of an output directory as one unit: it is written into a temporary sibling
//! and renamed into place when complete, so an interrupted run leaves the old directory or
//! none, never half of one. A non-empty target is replaced only when the caller says so
//! (`--force`); what a killed writer left is cleaned up by the next writer of the same
//! directory. One writer at a time: [`check_target`] claims the output
//! ([`lock`](super::lock)) and the claim is held through the publication. An output path that
//! is a symbolic link is written where the link points (the link stays).

use super::atomic::unfinished;
use super::lock::{claim, LockError, OutputLock};
use std::io;
use std::path::{Path, PathBuf};

/// Why an output directory could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("output directory {0} is not empty; pass --force to replace it")]
    NotEmpty(String),
    #[error("output path {0} is not a directory that can be written as a whole: give a new or existing directory by name")]
    NotADirectory(String),
    #[error("writing {path}: {source}")]
    Io { path: String, source: io::Error },
    #[error(transparent)]
    Busy(#[from] LockError),
    #[error("output path {0} is a symbolic link to nothing: make its target, or give another path")]
    DanglingLink(String),
}

fn io_err(path: &Path) -> impl FnOnce(io::Error) -> OutputError + '_ {
    move |source| OutputError::Io { path: path.display().to_string(), source }
}

/// The path an output at `path` is written to: the target of a symbolic link, else `path`.
pub fn resolve_link(path: &Path) -> Result<PathBuf, OutputError> {
    if !std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink()) {
        return Ok(path.to_path_buf());
    }
    std::fs::canonicalize(path).map_err(|_| OutputError::DanglingLink(path.display().to_string()))
}

/// Claims `dir` for this process ([`claim`]) and checks that it may be written: absent,
/// empty, or replaced by request. The claim lasts as long as the returned lock: hold it until
/// the output is published.
/// The default output directory of a command: `out/STEM` for the scenario as it is, and
/// `out/STEM-DIGEST` when the command changes it (`--set`, a grid, a bracket...): the first 8
/// hex digits of the SHA-256 of `inputs` in order. Two variants of one preset never share a
/// directory, and the same command finds its own again.
pub fn default_dir(stem: &str, inputs: &[String]) -> PathBuf {
    use sha2::{Digest, Sha256};
    if inputs.is_empty() {
        return Path::new("out").join(stem);
    }
    let mut hash = Sha256::new();
    for input in inputs {
        hash.update(input.as_bytes());
        hash.update([0]);
    }
    let digest: String = hash.finalize().iter().take(4).map(|b| format!("{b:02x}")).collect();
    Path::new("out").join(format!("{stem}-{digest}"))
}

pub fn check_target(dir: &Path, force: bool) -> Result<OutputLock, OutputError> {
    let dir = &resolve_link(dir)?;
    let lock = claim(dir)?;
    check_writable(dir, force)?;
    Ok(lock)
}

fn check_writable(dir: &Path, force: bool) -> Result<(), OutputError> {
    if dir.exists() && !dir.is_dir() || dir.file_name().is_none() {
        return Err(OutputError::NotADirectory(dir.display().to_string()));
    }
    let occupied = std::fs::read_dir(dir).is_ok_and(|mut d| d.next().is_some());
    if occupied && !force {
        return Err(OutputError::NotEmpty(dir.display().to_string()));
    }
    Ok(())
}

/// Writes a directory as one unit: `fill` writes into a temporary sibling, which then
/// replaces `dir`. Returns the paths of the files written (under `dir`). An interrupted
/// process ([`abandon_unfinished_writes`](super::abandon_unfinished_writes)) leaves `dir` as it was.
pub fn publish_dir(
    dir: &Path,
    force: bool,
    fill: impl FnOnce(&Path) -> io::Result<()>,
) -> Result<Vec<PathBuf>, OutputError> {
    let shown = dir;
    let dir = &resolve_link(dir)?;
    let _claim = claim(dir)?;
    let name = dir.file_name().map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let parent = dir.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    recover_from_killed_writers(dir, parent, &name);
    check_writable(dir, force)?;
    let staging = parent.join(format!(".{name}.partial{}", std::process::id()));
    {
        // The parent and the staging directory made and tracked under one lock: made outside
        // it, either could bring back an enclosing output's staging directory that an
        // interrupt had just removed (`paper` publishes each run inside its own).
        let mut tracked = unfinished();
        std::fs::create_dir_all(parent).map_err(io_err(parent))?;
        let _ = std::fs::remove_dir_all(&staging);
        std::fs::create_dir(&staging).map_err(io_err(&staging))?;
        tracked.push(staging.clone());
    }
    let published = stage_and_publish(dir, &staging, parent, &name, fill);
    let mut tracked = unfinished();
    if published.is_err() {
        let _ = std::fs::remove_dir_all(&staging);
    }
    tracked.retain(|p| p != &staging);
    Ok(published?.into_iter().map(|f| shown.join(f)).collect())
}

/// Adds files to the existing directory `dir` (a merge beside its shards) as one unit:
/// `fill` writes them into a staging directory inside `dir`, and only once all are written
/// (a full disk fails here, adding nothing) are they renamed into `dir`, replacing files of
/// the same names. Claims `dir` meanwhile. Returns the paths of the files added.
pub fn publish_into(
    dir: &Path,
    fill: impl FnOnce(&Path) -> io::Result<()>,
) -> Result<Vec<PathBuf>, OutputError> {
    let shown = dir;
    let dir = &resolve_link(dir)?;
    let _claim = claim(dir)?;
    let staging = dir.join(format!(".publish.partial{}", std::process::id()));
    {
        let mut tracked = unfinished();
        let _ = std::fs::remove_dir_all(&staging);
        std::fs::create_dir(&staging).map_err(io_err(&staging))?;
        tracked.push(staging.clone());
    }
    let moved = (|| -> Result<Vec<PathBuf>, OutputError> {
        fill(&staging).map_err(io_err(dir))?;
        let files = list_files(&staging).map_err(io_err(&staging))?;
        let _tracked = unfinished();
        for entry in std::fs::read_dir(&staging).map_err(io_err(&staging))? {
            let entry = entry.map_err(io_err(&staging))?;
            let target = dir.join(entry.file_name());
            if target.is_dir() {
                std::fs::remove_dir_all(&target).map_err(io_err(&target))?;
            }
            std::fs::rename(entry.path(), &target).map_err(io_err(&target))?;
        }
        Ok(files)
    })();
    let mut tracked = unfinished();
    let _ = std::fs::remove_dir_all(&staging);
    tracked.retain(|p| p != &staging);
    Ok(moved?.into_iter().map(|f| shown.join(f)).collect())
}

/// What a process killed without a chance to clean up (SIGKILL, power loss) left beside `dir`:
/// its staging directory `.NAME.partialPID` is removed, and its `.NAME.oldPID` (the previous
/// `dir`, moved aside just before the new one was renamed in) is put back if `dir` is
/// missing, else removed. Only for processes that are no longer running (Linux `/proc`;
/// elsewhere nothing is touched, as liveness cannot be told).
fn recover_from_killed_writers(dir: &Path, parent: &Path, name: &str) {
    let Ok(entries) = std::fs::read_dir(parent) else { return };
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let Some(rest) = file.strip_prefix(&format!(".{name}.")) else {
            remove_others_garbage(&entry.path(), &file);
            continue;
        };
        let (kind, pid) = rest.split_at(rest.find(|c: char| c.is_ascii_digit()).unwrap_or(rest.len()));
        let Ok(pid) = pid.parse::<u32>() else { continue };
        if pid == std::process::id() || !writer_is_gone(pid) {
            continue;
        }
        let path = entry.path();
        match kind {
            "partial" | "abandoned" => {
                let _ = std::fs::remove_dir_all(&path);
            }
            "old" if !dir.exists() => {
                let _ = std::fs::rename(&path, dir);
            }
            "old" => {
                let _ = std::fs::remove_dir_all(&path);
            }
            _ => {}
        }
    }
}

/// What dead writers of *other* outputs left in the same parent and nobody can use: a
/// staging directory `.OTHER.partialPID` or `.OTHER.abandonedPID` of a process that is gone,
/// and a lock file `.OTHER.lock` that nobody holds (taken, then removed: a claim that opened it
/// meanwhile sees it gone and starts again). A moved-aside `.OTHER.oldPID` is left to the next
/// writer of OTHER, which knows whether to put it back.
fn remove_others_garbage(path: &Path, file: &str) {
    if let Some(stem) = file.strip_prefix('.').and_then(|f| f.strip_suffix(".lock")) {
        if !stem.is_empty() {
            super::lock::remove_if_unheld(path);
        }
        return;
    }
    let Some((_, tail)) = file.rsplit_once('.') else { return };
    for kind in ["partial", "abandoned"] {
        let pid = tail.strip_prefix(kind).and_then(|p| p.parse::<u32>().ok());
        if pid.is_some_and(|p| p != std::process::id() && file.starts_with('.') && writer_is_gone(p)) {
            let _ = std::fs::remove_dir_all(path);
        }
    }
}

/// Whether process `pid` has certainly ended (absent, or a zombie not yet reaped).
fn writer_is_gone(pid: u32) -> bool {
    let proc_fs = Path::new("/proc");
    if !proc_fs.join("self").exists() {
        return false;
    }
    match std::fs::read_to_string(proc_fs.join(pid.to_string()).join("stat")) {
        // `pid (comm) S ...`: the state follows the last `)`.
        Ok(stat) => stat
            .rsplit_once(')')
            .is_some_and(|(_, rest)| matches!(rest.trim_start().chars().next(), Some('Z' | 'X'))),
        Err(_) => true,
    }
}

/// Fills `staging` and renames it to `dir`; the rename under the lock of the unfinished
/// writes, so that an interruption sees it either before or after.
fn stage_and_publish(
    dir: &Path,
    staging: &Path,
    parent: &Path,
    name: &str,
    fill: impl FnOnce(&Path) -> io::Result<()>,
) -> Result<Vec<PathBuf>, OutputError> {
    fill(staging).map_err(io_err(dir))?;
    let files = list_files(staging).map_err(io_err(staging))?;
    let mut tracked = unfinished();
    replace_dir(dir, staging, parent, name)?;
    tracked.retain(|p| p != staging);
    Ok(files)
}

/// Renames `staging` to `dir`, moving an existing `dir` aside first and deleting it after.
fn replace_dir(dir: &Path, staging: &Path, parent: &Path, name: &str) -> Result<(), OutputError> {
    let old = parent.join(format!(".{name}.old{}", std::process::id()));
    let had_old = dir.exists();
    if had_old {
        std::fs::rename(dir, &old).map_err(io_err(dir))?;
    }
    std::fs::rename(staging, dir).map_err(io_err(dir))?;
    if had_old {
        std::fs::remove_dir_all(&old).map_err(io_err(&old))?;
    }
    Ok(())
}

/// Relative paths of the files under `root`, sorted.
fn list_files(root: &Path) -> io::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut stack = vec![PathBuf::new()];
    while let Some(rel) = stack.pop() {
        for entry in std::fs::read_dir(root.join(&rel))? {
            let entry = entry?;
            let path = rel.join(entry.file_name());
            if entry.file_type()?.is_dir() {
                stack.push(path);
            } else {
                out.push(path);
            }
        }
    }
    out.sort();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regress_what_a_killed_writer_left_is_cleaned_or_restored() {
        if !Path::new("/proc/self").exists() {
            eprintln!("SKIPPED: no /proc to tell whether a process is running");
            return;
        }
        let root = std::env::temp_dir().join(format!("maglaunch-killed-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        // A writer killed between its two renames: `run` moved aside, the new one staged.
        let dead = 4_000_000_000u32; // above any pid_max: never a running process
        std::fs::create_dir_all(root.join(format!(".run.old{dead}"))).unwrap();
        std::fs::write(root.join(format!(".run.old{dead}/summary.json")), "old").unwrap();
        std::fs::create_dir_all(root.join(format!(".run.partial{dead}"))).unwrap();
        // A writer killed while it removed its staging directory on an interrupt.
        std::fs::create_dir_all(root.join(format!(".run.abandoned{dead}/fig"))).unwrap();
        // A live writer's staging (pid 1 runs on every Linux) is not touched.
        std::fs::create_dir_all(root.join(".run.partial1")).unwrap();
        let dir = root.join("run");
        // The old output is back, so without --force the directory is refused as full...
        assert!(publish_dir(&dir, false, |_| Ok(())).is_err());
        assert_eq!(std::fs::read_to_string(dir.join("summary.json")).unwrap(), "old");
        assert!(!root.join(format!(".run.partial{dead}")).exists());
        assert!(!root.join(format!(".run.abandoned{dead}")).exists());
        assert!(root.join(".run.partial1").exists());
        // ...and replaced with it.
        publish_dir(&dir, true, |d| std::fs::write(d.join("summary.json"), "new")).unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("summary.json")).unwrap(), "new");
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn regress_publish_refuses_a_full_directory_and_replaces_it_on_force() {
        let root = std::env::temp_dir().join(format!("maglaunch-publish-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let dir = root.join("run");
        let write = |name: &'static str| move |d: &Path| std::fs::write(d.join(name), name);
        publish_dir(&dir, false, write("a.txt")).unwrap();
        assert!(matches!(publish_dir(&dir, false, write("b.txt")), Err(OutputError::NotEmpty(_))));
        assert!(dir.join("a.txt").exists(), "refused: the old directory is untouched");
        let files = publish_dir(&dir, true, write("b.txt")).unwrap();
        assert_eq!(files, vec![dir.join("b.txt")]);
        assert!(!dir.join("a.txt").exists(), "replaced as a whole");
        let failed = publish_dir(&dir, true, |d| {
            std::fs::write(d.join("half.csv"), "t_s\n1")?;
            Err(io::Error::other("interrupted"))
        });
        assert!(failed.is_err());
        assert!(
            dir.join("b.txt").exists() && !dir.join("half.csv").exists(),
            "a failed write changes nothing"
        );
        assert_eq!(std::fs::read_dir(&root).unwrap().count(), 1, "no staging directory left behind");
        let file = root.join("a-file");
        std::fs::write(&file, "keep me").unwrap();
        assert!(matches!(publish_dir(&file, true, write("c.txt")), Err(OutputError::NotADirectory(_))));
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me", "a file is never replaced");
        assert!(matches!(check_target(Path::new(".."), true), Err(OutputError::NotADirectory(_))));
        std::fs::remove_dir_all(&root).unwrap();
    }
}
