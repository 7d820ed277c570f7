//! Property-based robustness of the `maglaunch` binary: mutated shipped scenarios, `--set`
//! values and command lines, mutated `[montecarlo]` tables, damaged `--list` files and
//! `--grid` specs, damaged shard files for `merge`, each run as a user runs it (a child
//! process with its own output directory). For every case the property is the standard's:
//!
//! - the exit code is 0, 1 or 2 (never a panic, an abort, a signal or a hang);
//! - exit 2 comes with a message naming a field the case changed (or, for a file that is not
//!   TOML, the line of the fault);
//! - exit 0 and 1 leave only finite numbers in `timeseries.csv` and no `null` in `summary.json`
//!   except at the keys that are documented to be null when undefined;
//! - a merge of damaged shards never succeeds (exit 0 there is a silent wrong answer);
//! - the case ends within [`CASE_TIMEOUT`] (a hang detector, not a speed test).
//!
//! `fuzz_mutated_inputs` runs `FUZZ_CASES` cases (default 48) from a fixed seed, so a failure
//! reproduces; set `FUZZ_SEED` for other cases. For a longer run on a release build:
//! `FUZZ_CASES=3000 cargo test --release -p maglaunch-cli --test fuzz -- --nocapture`.
//! `fuzz_census` (ignored) prints the outcome counts of `FUZZ_CASES` cases without asserting,
//! for any binary (`FUZZ_BIN=path`), which is how before/after counts are taken:
//! `FUZZ_BIN=/tmp/old/maglaunch FUZZ_CASES=2000 cargo test --release -p maglaunch-cli --test fuzz fuzz_census -- --ignored --nocapture`.

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use toml::{Table, Value};

/// Longest a case may take before it counts as a hang (debug builds on a loaded 2-core
/// machine included); the slowest accepted input (a 2e6-step run) takes a fraction of it.
const CASE_TIMEOUT: Duration = Duration::from_secs(120);

/// Keys of `summary.json` and `fit.json` whose value is `null` by rule (undefined, not
/// failed; each documented where it is defined).
const NULLABLE_SUMMARY_KEYS: &[&str] = &[
    "lateral",
    "ended_by",
    "separation",
    "uav_metrics",
    "detail",
    "failure",
    "reason",
    "mean_accel_m_s2",
    "two_term",
    "runs_z",
];

fn scenario_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// The shipped scenarios, as parsed tables (the seeds every mutation starts from).
fn seeds() -> Vec<(String, Table)> {
    let mut v: Vec<_> = std::fs::read_dir(scenario_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| {
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read_to_string(&p).unwrap().parse::<Table>().unwrap())
        })
        .collect();
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

/// Every path of a table: tables, leaves and array elements (`a.b`, `a.c.0`).
fn paths(v: &Value, prefix: &str, out: &mut Vec<String>) {
    let join = |k: &str| if prefix.is_empty() { k.to_owned() } else { format!("{prefix}.{k}") };
    match v {
        Value::Table(t) => {
            for (k, c) in t {
                out.push(join(k));
                paths(c, &join(k), out);
            }
        }
        Value::Array(a) => {
            for (i, c) in a.iter().enumerate().take(4) {
                out.push(join(&i.to_string()));
                paths(c, &join(&i.to_string()), out);
            }
        }
        _ => {}
    }
}

/// What replaces a value.
#[derive(Debug, Clone)]
enum NewValue {
    /// A number from the list of troublemakers.
    Special(usize),
    /// The old number times 10^k.
    Scaled(i32),
    /// The old number times 0.2 * 1.6^k (0.2 to 5.4): mostly still valid, so that the
    /// combinations that validate and then run are explored too.
    Nudged(i32),
    Negated,
    /// A value of another type.
    WrongType(usize),
    /// An array of this many numbers.
    LongArray(usize),
    /// Nested arrays this deep (raw text).
    Deep(usize),
}

const SPECIALS: &[&str] = &[
    "0.0",
    "-0.0",
    "-1.0",
    "1e-300",
    "5e-324",
    "1e-9",
    "1e9",
    "1e300",
    "-1e300",
    "1.7976931348623157e308",
    "nan",
    "inf",
    "-inf",
    "9223372036854775807",
    "0",
];

const WRONG_TYPES: &[&str] =
    &["\"x\"", "true", "[]", "[0.1]", "{}", "{ x_m = 1.0 }", "\"\"", "\"/dev/zero\""];

#[derive(Debug, Clone)]
enum Mutation {
    Delete(usize),
    Set { path: usize, value: NewValue, by_override: bool },
}

/// The whole file is not a scenario.
#[derive(Debug, Clone)]
enum Garbage {
    None,
    Truncate(usize),
    Bytes(Vec<u8>),
}

/// What the case runs.
#[derive(Debug, Clone)]
enum Verb {
    Run,
    Validate,
    /// `envelope` with these flags (indices into the lists below).
    Envelope {
        points: usize,
        tol: usize,
        bracket: usize,
    },
    /// `fit levitation --scenario THE_CASE`.
    Fit,
    /// `plot` of the case's own run.
    Plot,
    /// `mc` of the shipped Monte Carlo with its `[montecarlo]` table mutated (the mutations
    /// go there only; 3 runs of 0.3 s, so that an accepted table runs at once).
    Mc,
    /// `sweep` over a damaged `--list` file and a damaged `--grid` (indices below).
    Sweep {
        list: usize,
        grid: usize,
    },
    /// `merge` of a Monte Carlo's two shards with one damage done to them (index below).
    Merge {
        damage: usize,
        at: usize,
    },
}

/// `--list` files, each damaged in its own way (the first is whole).
const LISTS: &[&str] = &[
    "cart.mass_kg,cart.com.x_m\n1.4,0.0\n1.5,0.001\n",
    "cart.mass_kg,cart.mass_kg\n1.4,1.5\n",
    "cart.mass_kg\n1.4\nheavy\n",
    "cart.mass_kg\n",
    "",
    "cart.mass_kg,cart.com.x_m\n1.4\n",
    "cart.mass_kgg\n1.4\n",
    "cart.mass_kg\nnan\n",
    "cart.mass_kg\n1e308\n",
    "track.on_contact\npenalty\n7\n",
    "levitation.field.map_file\n/dev/zero\n",
    "\u{0}\u{ff}garbage,\n\n",
    "cart.mass_kg,\n1.4,\n",
];

/// `--grid` specs (`none`: no grid), each damaged in its own way (the first is whole).
const GRIDS: &[&str] = &[
    "none",
    "cart.com.x_m=0:0.002:2",
    "cart.com.x_m=0:0.002:0",
    "cart.com.x_m=0:0.002:2.5",
    "cart.com.x_m=nan:1:2",
    "cart.com.x_m=0:0.002:99999999999",
    "cart.mass_kg=1.3:1.5:2",
    "track.on_contact=0:1:2",
    "cart.com.x_m",
    "=0:1:2",
    "cart..x=0:1:2",
];

/// Damage done to the shards a merge reads (the first: none).
const DAMAGES: &[&str] = &[
    "none",
    "flip",
    "truncate",
    "empty digest",
    "no digest",
    "garbage",
    "duplicate",
    "expect +1",
    "expect 0",
];

const POINTS: &[&str] = &["3", "0", "1", "2", "18446744073709551615", "100000000000", "-1"];
const TOLS: &[&str] = &["none", "1e-300", "0", "-1e-3", "nan", "inf", "1e-3"];
const BRACKETS: &[(&str, &str)] =
    &[("0", "0.3"), ("0.3", "0"), ("nan", "1"), ("-1e308", "1e308"), ("0", "0"), ("1e-300", "2e-300")];

#[derive(Debug, Clone)]
struct Case {
    seed: usize,
    mutations: Vec<Mutation>,
    garbage: Garbage,
    verb: Verb,
}

fn verb() -> impl Strategy<Value = Verb> {
    prop_oneof![
        12 => Just(Verb::Run),
        2 => Just(Verb::Validate),
        2 => (0..POINTS.len(), 0..TOLS.len(), 0..BRACKETS.len())
            .prop_map(|(points, tol, bracket)| Verb::Envelope { points, tol, bracket }),
        1 => Just(Verb::Fit),
        1 => Just(Verb::Plot),
        2 => Just(Verb::Mc),
        2 => (0..LISTS.len(), 0..GRIDS.len()).prop_map(|(list, grid)| Verb::Sweep { list, grid }),
        2 => (0..DAMAGES.len(), any::<usize>()).prop_map(|(damage, at)| Verb::Merge { damage, at }),
    ]
}

fn new_value() -> impl Strategy<Value = NewValue> {
    prop_oneof![
        4 => (0..SPECIALS.len()).prop_map(NewValue::Special),
        4 => (-12i32..=12).prop_map(NewValue::Scaled),
        6 => (0i32..=7).prop_map(NewValue::Nudged),
        1 => Just(NewValue::Negated),
        3 => (0..WRONG_TYPES.len()).prop_map(NewValue::WrongType),
        1 => prop_oneof![Just(5usize), Just(100_000)].prop_map(NewValue::LongArray),
        1 => prop_oneof![Just(3usize), Just(200), Just(20_000)].prop_map(NewValue::Deep),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        1 => any::<usize>().prop_map(Mutation::Delete),
        5 => (any::<usize>(), new_value(), any::<bool>())
            .prop_map(|(path, value, by_override)| Mutation::Set { path, value, by_override }),
    ]
}

fn case() -> impl Strategy<Value = Case> {
    let garbage = prop_oneof![
        30 => Just(Garbage::None),
        1 => any::<usize>().prop_map(Garbage::Truncate),
        1 => proptest::collection::vec(any::<u8>(), 0..200).prop_map(Garbage::Bytes),
    ];
    (0..10usize, proptest::collection::vec(mutation(), 1..4), garbage, verb())
        .prop_map(|(seed, mutations, garbage, verb)| Case { seed, mutations, garbage, verb })
}

/// The case made concrete: the scenario text, the overrides, and the paths it touched.
struct Prepared {
    text: Vec<u8>,
    overrides: Vec<String>,
    touched: Vec<String>,
}

fn value_text(old: &Value, v: &NewValue) -> String {
    let number = match old {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    };
    let float = |f: f64| {
        let s = format!("{f:?}");
        if f.is_nan() {
            "nan".into()
        } else if f.is_infinite() {
            if f > 0.0 {
                "inf".into()
            } else {
                "-inf".into()
            }
        } else {
            s
        }
    };
    match v {
        NewValue::Special(i) => SPECIALS[*i].to_owned(),
        NewValue::Scaled(k) => float(number.unwrap_or(1.0) * 10f64.powi(*k)),
        NewValue::Negated => float(-number.unwrap_or(1.0)),
        NewValue::Nudged(k) => float(number.unwrap_or(1.0) * 0.2 * 1.6f64.powi(*k)),
        NewValue::WrongType(i) => WRONG_TYPES[*i].to_owned(),
        NewValue::LongArray(n) => format!("[{}]", vec!["0.5"; *n].join(", ")),
        NewValue::Deep(n) => format!("{}1.0{}", "[".repeat(*n), "]".repeat(*n)),
    }
}

fn lookup<'a>(root: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.').try_fold(root, |v, k| match v {
        Value::Table(t) => t.get(k),
        Value::Array(a) => a.get(k.parse::<usize>().ok()?),
        _ => None,
    })
}

/// Replaces (or with `None` deletes) the value at `path`.
fn put(root: &mut Value, path: &str, new: Option<Value>) {
    let (parent, last) = path.rsplit_once('.').map_or(("", path), |(p, l)| (p, l));
    let mut node = root;
    for k in parent.split('.').filter(|k| !k.is_empty()) {
        node = match node {
            Value::Table(t) => t.get_mut(k).unwrap(),
            Value::Array(a) => &mut a[k.parse::<usize>().unwrap()],
            _ => return,
        };
    }
    match (node, new) {
        (Value::Table(t), Some(v)) => {
            t.insert(last.to_owned(), v);
        }
        (Value::Table(t), None) => {
            t.remove(last);
        }
        (Value::Array(a), Some(v)) => a[last.parse::<usize>().unwrap()] = v,
        (Value::Array(a), None) => {
            a.remove(last.parse::<usize>().unwrap());
        }
        _ => {}
    }
}

fn prepare(case: &Case, seeds: &[(String, Table)]) -> Prepared {
    let batch = matches!(case.verb, Verb::Mc | Verb::Sweep { .. } | Verb::Merge { .. });
    let seed = match case.verb {
        Verb::Mc | Verb::Merge { .. } => {
            seeds.iter().position(|(n, _)| n == "mc-takeoff-dispersions").unwrap()
        }
        Verb::Sweep { .. } => seeds.iter().position(|(n, _)| n == "paper-longitudinal").unwrap(),
        _ => case.seed % seeds.len(),
    };
    let mut root = Value::Table(seeds[seed].1.clone());
    if batch {
        // Short, few runs: a table that is accepted runs at once.
        if lookup(&root, "montecarlo").is_some() {
            put(&mut root, "montecarlo.runs", Some(Value::Integer(3)));
        }
        put(&mut root, "simulation.t_end_s", Some(Value::Float(0.3)));
    }
    let mut overrides = Vec::new();
    let mut touched = Vec::new();
    let mut raw = Vec::new();
    let mutations: &[Mutation] = match case.verb {
        Verb::Sweep { .. } | Verb::Merge { .. } => &[],
        _ => &case.mutations,
    };
    for m in mutations {
        let mut all = Vec::new();
        paths(&root, "", &mut all);
        if matches!(case.verb, Verb::Mc) {
            // The [montecarlo] table's dispersions and seed (its run count stays 3).
            all.retain(|p| p.starts_with("montecarlo.") && p != "montecarlo.runs");
        }
        if all.is_empty() {
            break;
        }
        match m {
            Mutation::Delete(i) => {
                let p = all[i % all.len()].clone();
                put(&mut root, &p, None);
                touched.push(p);
            }
            Mutation::Set { path, value, by_override } => {
                let p = all[path % all.len()].clone();
                let text = value_text(lookup(&root, &p).unwrap(), value);
                // A command-line argument is at most 128 KiB (Linux): longer values go in the file.
                if *by_override && text.len() < 100_000 {
                    overrides.push(format!("{p}={text}"));
                } else {
                    let marker = format!("@@RAW{}@@", raw.len());
                    put(&mut root, &p, Some(Value::String(marker.clone())));
                    raw.push((format!("\"{marker}\""), text));
                }
                touched.push(p);
            }
        }
    }
    let mut text = toml::to_string(&root).unwrap();
    for (marker, value) in raw {
        text = text.replace(&marker, &value);
    }
    let text = match &case.garbage {
        _ if batch => text.into_bytes(),
        Garbage::None => text.into_bytes(),
        Garbage::Truncate(at) => {
            let mut b = text.into_bytes();
            b.truncate(at % (b.len() + 1));
            // The cut may leave a shorter number (`atol = 1e-1` of `1e-10`) or drop keys:
            // the key on the last line, and the keys cut away, are the case's too.
            touched.extend(cut_keys(&String::from_utf8_lossy(&b)));
            b
        }
        Garbage::Bytes(b) => b.clone(),
    };
    Prepared { text, overrides, touched }
}

/// The keys a truncation touched: the key of the last line it left (its value possibly cut)
/// and the last table header's name (whose later keys it dropped).
fn cut_keys(text: &str) -> Vec<String> {
    let last = text.lines().last().unwrap_or("");
    let header =
        text.lines().rev().find_map(|l| l.trim().strip_prefix('[').map(|h| h.trim_matches(['[', ']'])));
    let key = last.split_once('=').map(|(k, _)| k.trim().trim_matches('"').to_owned());
    key.into_iter().chain(header.map(str::to_owned)).collect()
}

#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
enum Outcome {
    Completed,
    FailureEvent,
    RefusedNamingField,
    /// Ran, and stopped on a numerical failure with its time, state and the model it is
    /// traced to.
    NumericalFailureNamingModel,
    // The defects:
    RefusedNamingNoField,
    /// A merge of damaged shards that succeeded: a silent wrong answer.
    MergedDamage,
    NonFiniteOutput(String),
    Crash(String),
    Hang,
}

impl Outcome {
    fn is_defect(&self) -> bool {
        matches!(
            self,
            Self::RefusedNamingNoField
                | Self::MergedDamage
                | Self::NonFiniteOutput(_)
                | Self::Crash(_)
                | Self::Hang
        )
    }

    fn class(&self) -> &'static str {
        match self {
            Self::Completed => "exit 0",
            Self::FailureEvent => "exit 1 (failure event)",
            Self::RefusedNamingField => "exit 2, naming a field",
            Self::NumericalFailureNamingModel => "exit 2, numerical failure naming its time and model",
            Self::RefusedNamingNoField => "DEFECT exit 2 naming no field it changed",
            Self::MergedDamage => "DEFECT damaged shards merged with exit 0",
            Self::NonFiniteOutput(_) => "DEFECT non-finite or null output",
            Self::Crash(_) => "DEFECT panic, abort or other exit code",
            Self::Hang => "DEFECT no end within the timeout",
        }
    }
}

struct Finished {
    code: Option<i32>,
    stderr: String,
    elapsed: Duration,
}

fn run_child(bin: &Path, args: &[String], dir: &Path) -> Option<Finished> {
    let err_path = dir.join("stderr.txt");
    let err = std::fs::File::create(&err_path).unwrap();
    let start = Instant::now();
    let mut child = Command::new(bin)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(err)
        .spawn()
        .unwrap();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let stderr = String::from_utf8_lossy(&std::fs::read(&err_path).unwrap()).into_owned();
            let code = status.code();
            #[cfg(unix)]
            let code = code.or_else(|| {
                use std::os::unix::process::ExitStatusExt;
                status.signal().map(|s| 128 + s)
            });
            return Some(Finished { code, stderr, elapsed: start.elapsed() });
        }
        if start.elapsed() > CASE_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// The command line of a case (the scenario file is `case.toml` in the case's directory).
fn command_line(case: &Case, p: &Prepared) -> Vec<String> {
    let mut args: Vec<String> = match &case.verb {
        Verb::Run | Verb::Plot => vec!["run".into(), "case.toml".into(), "--out".into(), "out".into()],
        Verb::Mc => ["mc", "case.toml", "--threads", "1", "--out", "out"].map(String::from).to_vec(),
        Verb::Sweep { grid, .. } => {
            let mut a: Vec<String> =
                ["sweep", "case.toml", "--list", "list.csv", "--threads", "1", "--out", "out"]
                    .map(String::from)
                    .to_vec();
            if GRIDS[*grid] != "none" {
                a.extend(["--grid".into(), GRIDS[*grid].into()]);
            }
            a
        }
        Verb::Merge { damage, .. } => {
            let expect = match DAMAGES[*damage] {
                "expect +1" => "4",
                "expect 0" => "0",
                _ => "3",
            };
            ["merge", "shards", "--expect", expect, "--out", "out"].map(String::from).to_vec()
        }
        Verb::Validate => vec!["validate".into(), "case.toml".into()],
        Verb::Envelope { points, tol, bracket } => {
            let (lo, hi) = BRACKETS[*bracket];
            let mut a: Vec<String> = ["envelope", "case.toml", "--param", "cart.com.x_m", "--out", "out"]
                .map(String::from)
                .to_vec();
            a.extend(["--lo".into(), lo.into(), "--hi".into(), hi.into(), "--points".into()]);
            a.push(POINTS[*points].into());
            if TOLS[*tol] != "none" {
                a.extend(["--tol".into(), TOLS[*tol].into()]);
            }
            a
        }
        Verb::Fit => {
            let data = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../reference/synthetic-levitation/measurements.csv");
            ["fit", "levitation"]
                .map(String::from)
                .into_iter()
                .chain([
                    data.display().to_string(),
                    "--scenario".into(),
                    "case.toml".into(),
                    "--out".into(),
                    "out".into(),
                ])
                .collect()
        }
    };
    if matches!(case.verb, Verb::Fit | Verb::Merge { .. }) {
        return args; // `fit` and `merge` take no overrides
    }
    for o in &p.overrides {
        args.push("--set".into());
        args.push(o.clone());
    }
    args
}

fn names_a_touched_field(stderr: &str, touched: &[String]) -> bool {
    // A flag the case set (`tol = `) is named literally; a scenario path by any of its keys.
    if touched.iter().any(|t| t.contains(' ') && stderr.contains(t.as_str())) {
        return true;
    }
    let keys = touched
        .iter()
        .filter(|t| !t.contains(' '))
        .flat_map(|p| p.split('.'))
        .filter(|k| k.parse::<usize>().is_err() && k.len() > 1);
    // A file that is not TOML is located by line; a missing key and a bad flag are named by
    // serde's and clap's own messages, and by the key check's (`PATH: missing (required: ...)`,
    // `PATH: missing table`: a truncation drops keys the case did not touch).
    let located = stderr.contains("line ")
        || stderr.contains("UTF-8")
        || stderr.contains("missing field `")
        || stderr.contains(": missing (required: ")
        || stderr.contains(": missing table (")
        || stderr.contains("Usage: maglaunch");
    located || keys.into_iter().any(|k| stderr.contains(k))
}

/// The first non-finite number in the outputs of `dir`, if any.
fn non_finite_output(dir: &Path) -> Option<String> {
    let Ok(entries) = std::fs::read_dir(dir) else { return None };
    for e in entries.flatten() {
        let path = e.path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if path.is_dir() {
            if let Some(f) = non_finite_output(&path) {
                return Some(f);
            }
        } else if name.ends_with(".csv") {
            let text = std::fs::read_to_string(&path).unwrap_or_default();
            for (i, line) in text.lines().enumerate().skip(1) {
                if line.split(',').any(|c| {
                    let c = c.trim().to_ascii_lowercase();
                    c.contains("nan") || c.contains("inf")
                }) {
                    return Some(format!("{name} line {}: {}", i + 1, &line[..line.len().min(200)]));
                }
            }
        } else if name.ends_with(".json") {
            let text = std::fs::read_to_string(&path).unwrap_or_default();
            let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) else {
                return Some(format!("{name} is not JSON"));
            };
            if let Some(k) = null_key(&v, "") {
                return Some(format!("{name}: {k} is null"));
            }
        }
    }
    None
}

fn null_key(v: &serde_json::Value, at: &str) -> Option<String> {
    match v {
        serde_json::Value::Object(m) => m.iter().find_map(|(k, c)| {
            if c.is_null() {
                (!NULLABLE_SUMMARY_KEYS.contains(&k.as_str()) && at != "provenance")
                    .then(|| format!("{at}.{k}"))
            } else {
                null_key(c, &format!("{at}.{k}"))
            }
        }),
        serde_json::Value::Array(a) => a.iter().find_map(|c| null_key(c, &format!("{at}[]"))),
        _ => None,
    }
}

/// Two valid shards of a 3-run Monte Carlo, made once per test process (a plan and its
/// shards, with the binary under test).
fn pristine_shards() -> &'static Path {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("maglaunch-fuzz-shards-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let run = |args: &[&str]| {
            let o = Command::new(binary()).args(args).output().unwrap();
            assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        };
        let d = dir.to_str().unwrap();
        run(&[
            "mc",
            "plan",
            "mc-takeoff-dispersions",
            "--shards",
            "2",
            "--set",
            "montecarlo.runs=3",
            "--set",
            "simulation.t_end_s=0.3",
            "--out",
            d,
        ]);
        let scenario = dir.join("scenario.toml");
        for i in 0..2 {
            run(&["mc", scenario.to_str().unwrap(), "--shard", &format!("{i}/2"), "--out", d]);
        }
        dir
    })
}

/// Copies the pristine shards to `to` and does `damage` to them (`at` picks where).
fn damaged_shards(to: &Path, damage: &str, at: usize) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(pristine_shards()).unwrap().flatten() {
        if e.path().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
    let shard = to.join(format!("shard-000{}-of-0002.parquet", at % 2));
    let digest = to.join(format!("shard-000{}-of-0002.parquet.sha256", at % 2));
    let mut bytes = std::fs::read(&shard).unwrap();
    match damage {
        "flip" => {
            let i = at % bytes.len();
            bytes[i] ^= 1 << (at % 8);
        }
        "truncate" => bytes.truncate(at % bytes.len()),
        "empty digest" => std::fs::write(&digest, "").unwrap(),
        "no digest" => {
            let _ = std::fs::remove_file(&digest); // (an older binary writes none)
        }
        "garbage" => {
            bytes = (0..200).map(|i| (at.wrapping_mul(31).wrapping_add(i * 7) % 251) as u8).collect()
        }
        "duplicate" => {
            std::fs::copy(&shard, to.join("shard-0002-of-0003.parquet")).unwrap();
            let _ = std::fs::copy(&digest, to.join("shard-0002-of-0003.parquet.sha256"));
        }
        _ => {}
    }
    std::fs::write(&shard, bytes).unwrap();
}

fn binary() -> PathBuf {
    std::env::var_os("FUZZ_BIN").map(PathBuf::from).unwrap_or_else(|| env!("CARGO_BIN_EXE_maglaunch").into())
}

/// Runs one case in a fresh directory and classifies what happened.
fn outcome(case: &Case, seeds: &[(String, Table)], index: usize) -> (Outcome, String, Duration) {
    let dir = std::env::temp_dir().join(format!("maglaunch-fuzz-{}-{index}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut p = prepare(case, seeds);
    if matches!(case.verb, Verb::Envelope { .. }) {
        p.touched.extend(["cart.com.x_m", "lo = ", "hi = ", "tol = ", "points = "].map(String::from));
    }
    if matches!(case.verb, Verb::Envelope { .. } | Verb::Fit) {
        p.touched.push("free flight".into()); // they need a launch scenario
    }
    std::fs::write(dir.join("case.toml"), &p.text).unwrap();
    match case.verb {
        Verb::Sweep { list, grid } => {
            std::fs::write(dir.join("list.csv"), LISTS[list]).unwrap();
            // A damaged list or grid is named by its flag, its file or the path it gives.
            p.touched.extend(["list".into(), "--grid".into(), "sweep".into()]);
            p.touched.extend(GRIDS[grid].split('=').next().map(String::from));
            p.touched.extend(LISTS[list].lines().next().unwrap_or("").split(',').map(String::from));
        }
        Verb::Merge { damage, at } => {
            damaged_shards(&dir.join("shards"), DAMAGES[damage], at);
            p.touched.extend(["shard-".into(), "expect".into()]);
        }
        _ => {}
    }
    let args = command_line(case, &p);
    let bin = binary();
    let shown = format!("maglaunch {}", args.join(" "));
    let Some(mut done) = run_child(&bin, &args, &dir) else {
        let _ = std::fs::remove_dir_all(&dir);
        return (Outcome::Hang, shown, CASE_TIMEOUT);
    };
    if matches!(case.verb, Verb::Plot) && matches!(done.code, Some(0 | 1)) {
        let plot_args = vec!["plot".to_owned(), "out".to_owned(), "-o".to_owned(), "figures".to_owned()];
        match run_child(&bin, &plot_args, &dir) {
            Some(p) => {
                done = Finished { elapsed: done.elapsed + p.elapsed, ..p };
            }
            None => {
                let _ = std::fs::remove_dir_all(&dir);
                return (Outcome::Hang, shown, CASE_TIMEOUT);
            }
        }
    }
    let damaged = matches!(case.verb, Verb::Merge { damage, .. } if DAMAGES[damage] != "none");
    let result = match done.code {
        Some(0) if damaged => Outcome::MergedDamage,
        Some(0 | 1) => match non_finite_output(&dir.join("out")) {
            Some(what) => Outcome::NonFiniteOutput(what),
            None if done.code == Some(0) => Outcome::Completed,
            None => Outcome::FailureEvent,
        },
        Some(2) if names_a_touched_field(&done.stderr, &p.touched) => Outcome::RefusedNamingField,
        Some(2) if done.stderr.contains("numerical failure") && done.stderr.contains("; model `") => {
            Outcome::NumericalFailureNamingModel
        }
        Some(2) => Outcome::RefusedNamingNoField,
        other => Outcome::Crash(format!("{other:?}")),
    };
    let detail = format!("{shown}\n  touched {:?}\n  stderr: {}", p.touched, done.stderr.trim());
    let _ = std::fs::remove_dir_all(&dir);
    (result, detail, done.elapsed)
}

fn cases() -> usize {
    std::env::var("FUZZ_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(48)
}

fn runner() -> TestRunner {
    let seed: u64 = std::env::var("FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(20261217);
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    let config = Config { cases: cases() as u32, failure_persistence: None, ..Config::default() };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &key))
}

#[test]
fn fuzz_mutated_inputs() {
    let seeds = seeds();
    let mut runner = runner();
    let counter = std::sync::atomic::AtomicUsize::new(0);
    let result = runner.run(&case(), |case| {
        let index = counter.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let (o, detail, _) = outcome(&case, &seeds, index);
        prop_assert!(!o.is_defect(), "{o:?}: {detail}");
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    // The property held on every case; a run that tried none would prove nothing.
    assert!(counter.load(std::sync::atomic::Ordering::Relaxed) >= cases());
}

/// A defect's kind and its message with the numbers and quoted values taken out, so that
/// cases differing only in a value count as one kind.
fn signature(o: &Outcome, detail: &str) -> String {
    let what = match o {
        Outcome::NonFiniteOutput(w) | Outcome::Crash(w) => w.as_str(),
        _ => "",
    };
    let stderr = detail.split("stderr: ").nth(1).unwrap_or("");
    let stderr = format!("{what} {stderr}");
    let mut s = String::new();
    let mut quoted = false;
    for ch in stderr.chars() {
        match ch {
            '`' | '"' => {
                quoted = !quoted;
                s.push('~');
            }
            _ if quoted => {}
            '0'..='9' => {
                if !s.ends_with('#') {
                    s.push('#')
                }
            }
            _ => s.push(ch),
        }
        if s.len() > 110 {
            break;
        }
    }
    format!("{}: {s}", o.class())
}

/// Outcome counts of `FUZZ_CASES` cases (no assertion): the before/after census.
#[test]
#[ignore]
fn fuzz_census() {
    let seeds = seeds();
    let mut runner = runner();
    let strategy = case();
    let mut counts: BTreeMap<&'static str, usize> = BTreeMap::new();
    let mut examples: BTreeMap<String, String> = BTreeMap::new();
    let mut slow = 0;
    for index in 0..cases() {
        let case = strategy.new_tree(&mut runner).unwrap().current();
        let (o, detail, elapsed) = outcome(&case, &seeds, index);
        *counts.entry(o.class()).or_default() += 1;
        if elapsed > Duration::from_secs(10) {
            slow += 1;
            println!("slow ({:.1} s): {detail}", elapsed.as_secs_f64());
        }
        if o.is_defect() {
            examples.entry(signature(&o, &detail)).or_insert(detail);
        }
    }
    println!("\n{} cases with {}", cases(), binary().display());
    for (class, n) in &counts {
        println!("  {n:6}  {class}");
    }
    println!("  ({slow} took over 10 s)\n\nOne example of each distinct defect:");
    for (k, d) in &examples {
        println!("- {k}\n  {}\n", d.replace('\n', "\n  "));
    }
}
