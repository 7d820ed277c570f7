//! Records the git commit the library is built from (`MAGLAUNCH_COMMIT`, for the provenance
//! of every output directory); `unknown` outside a git checkout. Runs `git` only, no network.
//!
//! `git status` refreshes the index's stat cache and rewrites `.git/index` when it finds it
//! stale (always, right after a clone). The index is watched, so that rewrite would rerun this
//! script, and rebuild the crate, on the next cargo command: `--no-optional-locks` asks git not
//! to write it (`tests/rebuild/run.sh` checks that two builds in a row compile nothing).
fn main() {
    let commit = std::process::Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown".to_owned());
    let dirty = std::process::Command::new("git")
        .args(["--no-optional-locks", "status", "--porcelain", "--untracked-files=no"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .is_some_and(|o| !o.stdout.is_empty());
    let suffix = if dirty { "-dirty" } else { "" };
    println!("cargo:rustc-env=MAGLAUNCH_COMMIT={commit}{suffix}");
    for p in ["../../.git/HEAD", "../../.git/index", "../../.git/refs/heads"] {
        println!("cargo:rerun-if-changed={p}");
    }
}
