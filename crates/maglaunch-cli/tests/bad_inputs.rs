//! The bad-input corpus: one case per fault class (`tests/bad-inputs/NAME.toml`), each run as
//! a user runs it, its exit code and message compared with the snapshot `NAME.snap` beside it.
//!
//! A case file holds `fault` (what it guards against), `args` (the command line; `{dir}` is the
//! case's own temporary directory, the working directory, and `{repo}` the repository),
//! optional `setup` (command lines run first; a line starting `@link TARGET PATH` makes a
//! symbolic link, `@mkdir PATH` a directory, `@write PATH TEXT` a file, `@remove PATH`
//! deletes one, `@lock PATH` holds an exclusive lock on a file saying PID 4242 (as another
//! writer of an output would) until the case ends, `@flip PATH OFFSET`
//! inverts one bit of a file's byte (an offset from the end if negative), so that a case can
//! damage what an earlier command wrote) and optional `[files]` written into `{dir}` first. A file's text may be `@bytes:HEX ...` (raw bytes) or `@preset:NAME` followed by
//! `@set:PATH=VALUE` lines (the preset's TOML with those values set; a VALUE of
//! `@repeat:N:ELEMENT` is an array of N such elements).
//!
//! `BLESS=1 cargo test -p maglaunch-cli --test bad_inputs` rewrites the snapshots; review
//! them with `git diff` before committing.

use std::path::{Path, PathBuf};
use std::process::Command;

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad-inputs")
}

fn repo_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

struct Case {
    name: String,
    fault: String,
    setup: Vec<Vec<String>>,
    args: Vec<String>,
    files: Vec<(String, String)>,
}

fn strings(v: &toml::Value) -> Vec<String> {
    v.as_array().unwrap().iter().map(|s| s.as_str().unwrap().to_owned()).collect()
}

fn read_case(path: &Path) -> Case {
    let t: toml::Table = std::fs::read_to_string(path).unwrap().parse().unwrap();
    Case {
        name: path.file_stem().unwrap().to_string_lossy().into_owned(),
        fault: t["fault"].as_str().unwrap().to_owned(),
        setup: t.get("setup").map_or(Vec::new(), |s| s.as_array().unwrap().iter().map(strings).collect()),
        args: strings(&t["args"]),
        files: t.get("files").map_or(Vec::new(), |f| {
            f.as_table().unwrap().iter().map(|(k, v)| (k.clone(), v.as_str().unwrap().to_owned())).collect()
        }),
    }
}

/// The bytes of a `[files]` entry (see the module docs).
fn file_bytes(text: &str) -> Vec<u8> {
    if let Some(hex) = text.strip_prefix("@bytes:") {
        return hex.split_whitespace().map(|b| u8::from_str_radix(b, 16).unwrap()).collect();
    }
    let Some(rest) = text.strip_prefix("@preset:") else { return text.as_bytes().to_vec() };
    let mut lines = rest.lines();
    let name = lines.next().unwrap().trim();
    let preset = maglaunch::scenario::presets::find(name).unwrap();
    let mut table: toml::Table = preset.toml.parse().unwrap();
    for line in lines {
        let assignment = line.strip_prefix("@set:").expect("@set:PATH=VALUE lines after @preset");
        maglaunch::scenario::apply_override(&mut table, &repeated(assignment)).unwrap();
    }
    toml::to_string(&table).unwrap().into_bytes()
}

/// `PATH=@repeat:N:ELEMENT` as `PATH=[ELEMENT, ELEMENT, ...]` (N of them): a huge array
/// without a huge file in the repository.
fn repeated(assignment: &str) -> String {
    let Some((path, spec)) = assignment.split_once("=@repeat:") else { return assignment.to_owned() };
    let (n, element) = spec.split_once(':').unwrap();
    format!("{path}=[{}]", vec![element; n.parse().unwrap()].join(", "))
}

/// Runs the case in a fresh directory; returns the snapshot text (exit code and stderr, the
/// directories replaced by their placeholders).
fn run_case(case: &Case) -> String {
    let dir = std::env::temp_dir().join(format!("maglaunch-bad-{}-{}", case.name, std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let dir = dir.canonicalize().unwrap();
    let repo = repo_dir();
    let fill = |a: &String| {
        a.replace("{dir}", &dir.display().to_string()).replace("{repo}", &repo.display().to_string())
    };
    for (name, text) in &case.files {
        let path = dir.join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, file_bytes(text)).unwrap();
    }
    let maglaunch = || {
        let mut c = Command::new(env!("CARGO_BIN_EXE_maglaunch"));
        c.current_dir(&dir).env("NO_COLOR", "1");
        c
    };
    let mut held_locks = Vec::new();
    for setup in &case.setup {
        let filled: Vec<String> = setup.iter().map(fill).collect();
        match filled.iter().map(String::as_str).collect::<Vec<_>>()[..] {
            ["@link", target, path] => {
                let _ = std::fs::remove_file(path); // replaces what a command wrote there
                std::os::unix::fs::symlink(target, path).unwrap()
            }
            ["@mkdir", path] => std::fs::create_dir_all(path).unwrap(),
            ["@write", path, text] => std::fs::write(path, text).unwrap(),
            ["@remove", path] => std::fs::remove_file(path).unwrap(),
            ["@lock", path] => {
                std::fs::write(path, "4242\n").unwrap();
                let file = std::fs::File::open(path).unwrap();
                file.try_lock().unwrap();
                held_locks.push(file);
            }
            ["@flip", path, offset] => {
                let mut bytes = std::fs::read(path).unwrap();
                let offset: i64 = offset.parse().unwrap();
                let at =
                    if offset < 0 { bytes.len() - offset.unsigned_abs() as usize } else { offset as usize };
                bytes[at] ^= 0x01;
                std::fs::write(path, bytes).unwrap();
            }
            _ => {
                let o = maglaunch().args(&filled).output().unwrap();
                assert!(o.status.code().is_some_and(|c| c <= 1), "{}: setup {setup:?} failed", case.name);
            }
        }
    }
    let o = maglaunch().args(case.args.iter().map(fill)).output().unwrap();
    drop(held_locks);
    // The thread cap depends on the machine's cores: its numbers become placeholders.
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let cap = format!("must be 1 to {} (4 per core of the {cores} here)", 4 * cores);
    let stderr = String::from_utf8_lossy(&o.stderr)
        .replace(&cap, "must be 1 to {4 x cores} (4 per core of the {cores} here)")
        .replace(&dir.display().to_string(), "{dir}")
        .replace(&repo.display().to_string(), "{repo}");
    let _ = std::fs::remove_dir_all(&dir);
    format!("exit: {:?}\n{}", o.status.code(), stderr.trim_end())
}

#[test]
fn regress_every_bad_input_gets_its_message_and_exit_code() {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(corpus_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 60, "the corpus holds {} cases, fewer than the 60 it promises", paths.len());
    let bless = std::env::var_os("BLESS").is_some();
    let mut failures = Vec::new();
    for path in &paths {
        let case = read_case(path);
        let got = run_case(&case);
        // The standard, whatever the snapshot says: bad input exits 2, never panics, and says why.
        if !got.starts_with("exit: Some(2)\nerror: ") || got.contains("panicked") {
            failures.push(format!("{} ({}): not a clean refusal:\n{got}", case.name, case.fault));
            continue;
        }
        let snap = path.with_extension("snap");
        if bless {
            std::fs::write(&snap, format!("{got}\n")).unwrap();
            continue;
        }
        match std::fs::read_to_string(&snap) {
            Ok(want) if want.trim_end() == got => {}
            Ok(want) => failures
                .push(format!("{} ({}):\n--- snapshot\n{want}\n--- now\n{got}", case.name, case.fault)),
            Err(_) => {
                failures.push(format!("{}: no snapshot {} (run with BLESS=1)", case.name, snap.display()))
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases differ:\n\n{}",
        failures.len(),
        paths.len(),
        failures.join("\n\n")
    );
}
