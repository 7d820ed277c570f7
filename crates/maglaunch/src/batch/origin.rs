//! What a Monte Carlo table was made from, recorded in its metadata so that a shard proves
//! which batch it belongs to: the resolved scenario every run starts from (its sections that
//! change a run; `[montecarlo]`, `[sweep]` and `[envelope]` do not), the `[montecarlo]` table
//! (runs, seed, dispersions), the rows' sample rate and the program's version. The `--set`
//! overrides are not recorded: their effect is in the resolved scenario, so a plan's shards
//! (which run its resolved `scenario.toml` without overrides) match an unsharded run with
//! them bit for bit (the provenance records the overrides).
//!
//! [`first_difference`] names the first entry two origins differ in, and for the scenario
//! and the Monte Carlo table the first field (`cart.mass_kg: 1.408 in a, 1.5 in b`), so that
//! a merge can refuse a foreign shard saying why.

use super::montecarlo::MonteCarlo;
use super::{Base, BatchOptions};

/// The metadata keys of an origin, each with the text of its value.
pub const SCENARIO_KEY: &str = "maglaunch.origin.scenario";
pub const MONTECARLO_KEY: &str = "maglaunch.origin.montecarlo";
pub const SAMPLE_RATE_KEY: &str = "maglaunch.origin.sample_rate_hz";
pub const VERSION_KEY: &str = "maglaunch.origin.version";
/// A sweep's runs: the SHA-256 of every run's inputs (its grids and list, as runs).
pub const INPUTS_KEY: &str = "maglaunch.origin.inputs_sha256";

/// The keys two blocks of one batch must agree on (a sweep has no `montecarlo`, a Monte
/// Carlo no `inputs_sha256`: absent in both, they agree).
pub const COMPARED: [&str; 5] = [SCENARIO_KEY, MONTECARLO_KEY, INPUTS_KEY, SAMPLE_RATE_KEY, VERSION_KEY];

/// Sections of a scenario that do not change a run (what a batch does with it, not the run).
const NOT_OF_A_RUN: [&str; 3] = ["montecarlo", "sweep", "envelope"];

/// The program's version as an origin records it: the package version and the commit.
pub fn program_version() -> String {
    format!("{} ({})", env!("CARGO_PKG_VERSION"), env!("MAGLAUNCH_COMMIT"))
}

/// The resolved scenario as an origin records it (without the sections of no run).
fn scenario_entry(base: &Base) -> (String, String) {
    let mut scenario = base.table().clone();
    for key in NOT_OF_A_RUN {
        scenario.remove(key);
    }
    (SCENARIO_KEY.to_owned(), toml::to_string(&scenario).unwrap_or_else(|e| format!("unwritable: {e}")))
}

/// The origin of a Monte Carlo's table over `base` with `opts`, as metadata entries.
pub fn of(base: &Base, mc: &MonteCarlo, opts: &BatchOptions) -> Vec<(String, String)> {
    let montecarlo = toml::to_string(&mc.config).unwrap_or_else(|e| format!("unwritable: {e}"));
    vec![
        scenario_entry(base),
        (MONTECARLO_KEY.to_owned(), montecarlo),
        (SAMPLE_RATE_KEY.to_owned(), format!("{:?}", opts.sample_rate_hz)),
        (VERSION_KEY.to_owned(), program_version()),
    ]
}

/// The origin of a sweep's table: the scenario, its runs' inputs, the sample rate, the version.
pub fn of_inputs(base: &Base, inputs: &[super::RunInputs], opts: &BatchOptions) -> Vec<(String, String)> {
    use sha2::{Digest, Sha256};
    let mut h = Sha256::new();
    for run in inputs {
        h.update(run.index.to_le_bytes());
        for (path, value) in &run.values {
            h.update(format!("{path}={}\n", value.to_text()).as_bytes());
        }
    }
    let digest: String = h.finalize().iter().map(|b| format!("{b:02x}")).collect();
    vec![
        scenario_entry(base),
        (INPUTS_KEY.to_owned(), digest),
        (SAMPLE_RATE_KEY.to_owned(), format!("{:?}", opts.sample_rate_hz)),
        (VERSION_KEY.to_owned(), program_version()),
    ]
}

/// Where origins `here` and `there` (metadata entries of the tables named `here_name` and
/// `there_name`: a whole table's metadata will do, only the [`COMPARED`] keys are read)
/// first differ, in words; `None` if they agree.
pub fn first_difference(
    here: &[(String, String)],
    there: &[(String, String)],
    here_name: &str,
    there_name: &str,
) -> Option<String> {
    let get = |m: &[(String, String)], k: &str| m.iter().find(|(key, _)| key == k).map(|(_, v)| v.clone());
    COMPARED.iter().find_map(|key| {
        let (a, b) = (get(here, key), get(there, key));
        if a == b {
            return None;
        }
        let name = key.trim_start_matches("maglaunch.origin.");
        // A value as a message shows it: a scenario or a table is named, never printed whole.
        let shown = |v: &Option<String>| match v {
            None => "absent".to_owned(),
            Some(v) if v.len() > 60 || v.contains('\n') => "present".to_owned(),
            Some(v) => v.clone(),
        };
        Some(match (*key, &a, &b) {
            (SCENARIO_KEY | MONTECARLO_KEY, Some(a), Some(b)) => {
                let prefix = if *key == MONTECARLO_KEY { "montecarlo." } else { "" };
                match (a.parse::<toml::Table>(), b.parse::<toml::Table>()) {
                    (Ok(ta), Ok(tb)) => {
                        let (path, va, vb) = table_difference(&ta, &tb, prefix)
                            .unwrap_or_else(|| (name.to_owned(), "?".into(), "?".into()));
                        format!("the {name} differs at {path}: {va} in {here_name}, {vb} in {there_name}")
                    }
                    _ => format!("the {name} differs (unreadable)"),
                }
            }
            _ => format!(
                "the {} differs: {} in {here_name}, {} in {there_name}",
                label(key),
                shown(&a),
                shown(&b)
            ),
        })
    })
}

/// An origin entry as messages name it.
fn label(key: &str) -> &'static str {
    match key {
        SAMPLE_RATE_KEY => "sample rate (Hz)",
        VERSION_KEY => "program version",
        SCENARIO_KEY => "scenario",
        MONTECARLO_KEY => "montecarlo",
        INPUTS_KEY => "runs' inputs (their SHA-256)",
        _ => "origin",
    }
}

/// The first path (in key order) where two tables differ, with both values as text.
fn table_difference(a: &toml::Table, b: &toml::Table, prefix: &str) -> Option<(String, String, String)> {
    let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter().find_map(|k| {
        let path = format!("{prefix}{k}");
        value_difference(a.get(k), b.get(k), &path)
    })
}

fn value_difference(
    a: Option<&toml::Value>,
    b: Option<&toml::Value>,
    path: &str,
) -> Option<(String, String, String)> {
    use toml::Value;
    let shown = |v: Option<&Value>| v.map_or_else(|| "absent".to_owned(), |v| v.to_string());
    match (a, b) {
        (Some(Value::Table(ta)), Some(Value::Table(tb))) => table_difference(ta, tb, &format!("{path}.")),
        (Some(Value::Array(xa)), Some(Value::Array(xb))) if xa.len() == xb.len() => xa
            .iter()
            .zip(xb)
            .enumerate()
            .find_map(|(i, (x, y))| value_difference(Some(x), Some(y), &format!("{path}.{i}"))),
        (a, b) if a == b => None,
        (a, b) => Some((path.to_owned(), shown(a), shown(b))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn origin(scenario: &str, mc: &str, rate: &str) -> Vec<(String, String)> {
        vec![
            (SCENARIO_KEY.into(), scenario.into()),
            (MONTECARLO_KEY.into(), mc.into()),
            (SAMPLE_RATE_KEY.into(), rate.into()),
            (VERSION_KEY.into(), "1".into()),
        ]
    }

    #[test]
    fn analytic_the_first_differing_field_is_named() {
        let a = origin(
            "[cart]\nmass_kg = 1.408\n[motor]\nthrust_profile = [{ until_s = 1.0, thrust_n = 20.0 }]\n",
            "runs = 4\nseed = 1\n",
            "100.0",
        );
        assert_eq!(first_difference(&a, &a, "a", "b"), None);
        let mass = origin(
            "[cart]\nmass_kg = 1.5\n[motor]\nthrust_profile = [{ until_s = 1.0, thrust_n = 20.0 }]\n",
            "runs = 4\nseed = 1\n",
            "100.0",
        );
        assert_eq!(
            first_difference(&a, &mass, "a", "b").unwrap(),
            "the scenario differs at cart.mass_kg: 1.408 in a, 1.5 in b"
        );
        let thrust = origin(
            "[cart]\nmass_kg = 1.408\n[motor]\nthrust_profile = [{ until_s = 1.0, thrust_n = 25.0 }]\n",
            "runs = 4\nseed = 1\n",
            "100.0",
        );
        assert_eq!(
            first_difference(&a, &thrust, "a", "b").unwrap(),
            "the scenario differs at motor.thrust_profile.0.thrust_n: 20.0 in a, 25.0 in b"
        );
        let seed = origin(&a[0].1, "runs = 4\nseed = 2\n", "100.0");
        assert_eq!(
            first_difference(&a, &seed, "a", "b").unwrap(),
            "the montecarlo differs at montecarlo.seed: 1 in a, 2 in b"
        );
        let rate = origin(&a[0].1, &a[1].1, "50.0");
        assert_eq!(
            first_difference(&a, &rate, "a", "b").unwrap(),
            "the sample rate (Hz) differs: 100.0 in a, 50.0 in b"
        );
        assert!(first_difference(&a, &a[..2], "a", "b").unwrap().contains("absent"));
    }
}
