//! `--set path=value` overrides, applied to the parsed TOML table before it is typed, so that
//! every field of a scenario can be changed from the command line and is validated as if it
//! had been in the file.
//!
//! `path` is dotted (`cart.mass_kg`, `solver.rtol`, `initial.velocity_m_s.0` for an array
//! element). `value` is a TOML value (`1.5`, `true`, `"dopri5"`, `[1, 2, 3]`); a bare word that
//! is not valid TOML is taken as a string (`solver.method=dopri5`). A table value is set key by
//! key into a table already there (`cart.com={x_m = 0.01}` keeps the file's `height_m`).

use super::error::ScenarioError;
use toml::{Table, Value};

/// The path an assignment `path=value` sets (the whole text if it has no `=`), trimmed.
pub fn override_path(assignment: &str) -> &str {
    assignment.split_once('=').map_or(assignment, |(path, _)| path).trim()
}

/// Sets one `path=value` in `table`; missing intermediate tables are created.
pub fn apply_override(table: &mut Table, assignment: &str) -> Result<(), ScenarioError> {
    let bad = |reason: String| ScenarioError::Override { assignment: assignment.to_owned(), reason };
    let (path, raw) = assignment.split_once('=').ok_or_else(|| bad("expected path=value".into()))?;
    apply_override_value(table, path, parse_value(raw.trim())).map_err(|e| match e {
        ScenarioError::Override { reason, .. } => bad(reason),
        other => other,
    })
}

/// Sets the typed `value` at `path` in `table` (no text involved); missing intermediate
/// tables are created.
pub fn apply_override_value(table: &mut Table, path: &str, value: Value) -> Result<(), ScenarioError> {
    let bad = |reason: String| ScenarioError::Override { assignment: format!("{path}={value}"), reason };
    // Counted before splitting: a path of 60,000 keys is refused without a 60,000-deep table.
    let depth = path.trim().split('.').take(MAX_PATH_KEYS + 1).count();
    if depth > MAX_PATH_KEYS {
        return Err(bad(format!("the path has more than {MAX_PATH_KEYS} keys (a scenario's deepest has 5)")));
    }
    let keys: Vec<&str> = path.trim().split('.').collect();
    if keys.iter().any(|k| k.is_empty()) {
        return Err(bad("the path has an empty key".into()));
    }
    let mut root = Value::Table(std::mem::take(table));
    let result = set_path(&mut root, &keys, value.clone());
    if let Value::Table(t) = root {
        *table = t;
    }
    result.map_err(bad)
}

/// Most keys a path may have (the scenario's deepest paths have 5).
pub const MAX_PATH_KEYS: usize = 32;

/// Walks `keys` from `node` (a loop, not a recursion): a key indexes a table, a number an
/// array element.
fn set_path(mut node: &mut Value, keys: &[&str], value: Value) -> Result<(), String> {
    for (k, key) in keys.iter().enumerate() {
        let last = k + 1 == keys.len();
        node = match node {
            Value::Table(t) if last => {
                match t.get_mut(*key) {
                    Some(existing) => merge(existing, value),
                    None => {
                        t.insert((*key).to_owned(), value);
                    }
                }
                return Ok(());
            }
            Value::Table(t) => t.entry((*key).to_owned()).or_insert_with(|| Value::Table(Table::new())),
            Value::Array(a) => {
                let i = array_index(key)?;
                let len = a.len();
                let slot =
                    a.get_mut(i).ok_or_else(|| format!("index {i} is past the array's {len} elements"))?;
                if last {
                    *slot = value;
                    return Ok(());
                }
                slot
            }
            other => return Err(format!("`{key}` goes inside a {}, which has no fields", other.type_str())),
        };
    }
    Err("the path has no keys".into())
}

/// Sets `value` over `existing`: a table into a table key by key (`--set cart.com={x_m =
/// 0.01}` changes `x_m` and keeps the file's `height_m`: a set changes what it names, never
/// what it leaves out), anything else in its place (an array is replaced whole).
fn merge(existing: &mut Value, value: Value) {
    match (existing, value) {
        (Value::Table(old), Value::Table(new)) => {
            for (key, v) in new {
                match old.get_mut(&key) {
                    Some(e) => merge(e, v),
                    None => {
                        old.insert(key, v);
                    }
                }
            }
        }
        (existing, value) => *existing = value,
    }
}

/// The array element a path key names: a number written as the scenario's paths write it
/// (`0`, `12`), so that one element has one spelling (`00` and `+0` would name `0` under
/// another path, and slip past the checks that an input is set or varied only once).
pub(crate) fn array_index(key: &str) -> Result<usize, String> {
    match key.parse::<usize>() {
        Ok(i) if i.to_string() == key => Ok(i),
        Ok(i) => Err(format!("`{key}` indexes an array: write it as {i}")),
        Err(_) => Err(format!("`{key}` indexes an array: use a number")),
    }
}

/// A `--set` value: any TOML value (`1.5`, `true`, `[0.0, 1.0]`, `{ ... }`); anything else is
/// a bare string (`dopri5`).
pub(crate) fn parse_value(raw: &str) -> Value {
    match format!("v = {raw}").parse::<Table>() {
        Ok(mut t) => t.remove("v").unwrap_or_else(|| Value::String(raw.to_owned())),
        Err(_) => Value::String(raw.to_owned()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regress_override_sets_nested_numbers_and_bare_strings() {
        let mut t: Table = "[cart]\nmass_kg = 1.0\n[solver]\nmethod = \"dop853\"".parse().unwrap();
        apply_override(&mut t, "cart.mass_kg=2.5").unwrap();
        apply_override(&mut t, "solver.method=dopri5").unwrap();
        assert_eq!(t["cart"]["mass_kg"].as_float(), Some(2.5));
        assert_eq!(t["solver"]["method"].as_str(), Some("dopri5"));
        assert!(apply_override(&mut t, "cart.mass_kg").is_err());
        assert!(apply_override(&mut t, "cart.mass_kg.x=1").is_err());
        let mut t: Table = "[initial]\nvelocity_m_s = [0.0, 0.0, 0.0]".parse().unwrap();
        apply_override(&mut t, "initial.velocity_m_s.2=0.5").unwrap();
        assert_eq!(t["initial"]["velocity_m_s"][2].as_float(), Some(0.5));
        assert!(apply_override(&mut t, "initial.velocity_m_s.7=1").is_err());
    }
}
