//! TOML -> typed configuration, with every error at its field path and in the user's terms.
//!
//! serde alone would (a) report a wrong type with no field and in Rust's words (`expected
//! struct PointConfig`, `expected f64`), (b) read a table given as an array positionally
//! (`cart.com = [0.1]` sets `x_m` and silently defaults the rest) and (c) drop the extra
//! elements of a fixed-length array. Here (a) every error carries its path
//! (`serde_path_to_error`) and its words are the scenario's (`a table`, `a number`), and the
//! typed result is written back to TOML and compared with what was given, so that (b) and (c)
//! are refused, every such place at once.
//!
//! Also here, because they guard the parser itself: the size of an input file and the
//! nesting depth of its arrays and tables (the TOML parser recurses, so a file of 100,000
//! `[` would overflow the stack).

use super::config::{FreeFlightConfig, ModelSections, ScenarioConfig};
use super::{schema, Config};
use serde::de::DeserializeOwned;
use toml::{Table, Value};

/// Deepest nesting of arrays and inline tables accepted (real scenarios nest 3 deep).
pub const MAX_NESTING: usize = 32;

/// The kind of scenario a table describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Launch,
    FreeFlight,
}

impl Kind {
    pub fn of(config: &Config) -> Self {
        match config {
            Config::Launch(_) => Self::Launch,
            Config::FreeFlight(_) => Self::FreeFlight,
        }
    }
}

/// Types `value` as a configuration of `kind`, refusing shapes serde would misread; the error
/// lists every problem, each with its path. Returns the configuration and its
/// [`resolved_table`] (what the shape check compared against).
pub fn typed(value: &Value, kind: Kind) -> Result<(Config, Table), String> {
    // serde stops at the first problem; on any, the keys are checked against the types'
    // schema for every missing and unknown one at once (a valid file never pays for the
    // schema: it is built on the first refusal).
    let config = typed_fields(value, kind).map_err(|first| {
        let mut keys = key_problems(value, kind);
        // serde's own error beside them, unless it is one of the keys' (a type error is not).
        if !keys.is_empty() && !first.contains("unknown field") && !first.contains("missing field") {
            keys.push(first.clone());
        }
        if keys.is_empty() {
            first
        } else {
            listed(&keys)
        }
    })?;
    let resolved = resolved_table(&config)?;
    let mut problems = Vec::new();
    shape_problems(value, &Value::Table(resolved.clone()), "", &mut problems);
    if problems.is_empty() {
        Ok((config, resolved))
    } else {
        Err(problems.join("; "))
    }
}

/// A configuration as a TOML table with every default written out.
pub fn resolved_table(config: &Config) -> Result<Table, String> {
    match config {
        Config::Launch(c) => {
            let mut table = Table::try_from(c.as_ref()).map_err(|e| e.to_string())?;
            table.extend(Table::try_from(&c.model_sections).map_err(|e| e.to_string())?);
            Ok(table)
        }
        Config::FreeFlight(c) => Table::try_from(c.as_ref()).map_err(|e| e.to_string()),
    }
}

/// Types `value` field by field (the first error, with its path), without the shape check:
/// for values set by path on a configuration that passed [`typed`] (a batch's runs), where a
/// scalar replaces a scalar.
pub fn typed_fields(value: &Value, kind: Kind) -> Result<Config, String> {
    Ok(match kind {
        Kind::Launch => Config::Launch(Box::new(typed_launch(value)?)),
        Kind::FreeFlight => Config::FreeFlight(Box::new(typed_as::<FreeFlightConfig>(value)?)),
    })
}

/// A launch scenario: the model list's sections ([`ModelSections::NAMES`]) typed apart from the
/// rest, each part refusing keys it does not know.
fn typed_launch(value: &Value) -> Result<ScenarioConfig, String> {
    let Some(table) = value.as_table() else { return typed_as::<ScenarioConfig>(value) };
    let (sections, rest): (Table, Table) =
        table.clone().into_iter().partition(|(key, _)| ModelSections::NAMES.contains(&key.as_str()));
    let mut config = typed_as::<ScenarioConfig>(&Value::Table(rest))?;
    config.model_sections = typed_as::<ModelSections>(&Value::Table(sections))?;
    Ok(config)
}

fn typed_as<T: DeserializeOwned>(value: &Value) -> Result<T, String> {
    serde_path_to_error::deserialize(value.clone()).map_err(|e| {
        let path = e.path().to_string();
        let message = in_user_terms(e.inner().message());
        if path == "." || path.is_empty() {
            message
        } else {
            format!("{path}: {message}")
        }
    })
}

/// Every key that is missing (required, no default) or unknown, anywhere in the file, from
/// the types' schema: one round, not one serde error per attempt. A missing table is
/// reported as its required keys; each missing key with its unit and a preset's value.
pub fn key_problems(value: &Value, kind: Kind) -> Vec<String> {
    let (launch, free) = schema::structural();
    let node = match kind {
        Kind::Launch => launch,
        Kind::FreeFlight => free,
    };
    let mut out = Vec::new();
    let json = serde_json::to_value(value).unwrap_or_default();
    check_keys(node, &json, "", &mut out);
    out
}

fn check_keys(node: &serde_json::Value, given: &serde_json::Value, path: &str, out: &mut Vec<String>) {
    let at = |k: &str| if path.is_empty() { k.to_owned() } else { format!("{path}.{k}") };
    if let (Some((props, required)), Some(table)) = (schema::table_of(node), given.as_object()) {
        let closed = schema::without_null(node).get("additionalProperties") == Some(&false.into());
        for (key, sub) in table {
            match props.get(key) {
                Some(child) => check_keys(child, sub, &at(key), out),
                None if closed => out.push(unknown_key(&at(key), key, &props)),
                None => {}
            }
        }
        for key in required.iter().filter(|k| !table.contains_key(*k)) {
            if let Some(child) = props.get(key) {
                missing_keys(child, &at(key), out);
            }
        }
    } else if let (Some(item), Some(items)) = (schema::array_of_tables(node), given.as_array()) {
        for (i, sub) in items.iter().enumerate() {
            check_keys(&item, sub, &at(&i.to_string()), out);
        }
    }
}

/// A missing key: itself if it holds a value, its required keys if it is a table (itself if
/// it has none).
fn missing_keys(node: &serde_json::Value, path: &str, out: &mut Vec<String>) {
    if let Some((props, required)) = schema::table_of(node) {
        if required.is_empty() {
            let keys: Vec<&str> = props.keys().map(String::as_str).collect();
            out.push(format!(
                "{path}: missing table (its keys {} have defaults: `{{}}` takes them)",
                keys.join(", ")
            ));
        }
        for key in &required {
            if let Some(child) = props.get(key) {
                missing_keys(child, &format!("{path}.{key}"), out);
            }
        }
        return;
    }
    let pattern = schema::pattern_of(path);
    let mut what = schema::kind_of(node);
    if let Some(unit) = super::units::unit_of_key(&pattern).filter(|u| !u.is_empty() && *u != "1") {
        what.push_str(&format!(" in {unit}"));
    }
    if let Some((value, preset)) = schema::examples().get(&pattern) {
        what.push_str(&format!(", e.g. {value} as in {preset}"));
    }
    out.push(format!("{path}: missing (required: {what})"));
}

fn unknown_key(path: &str, key: &str, props: &serde_json::Map<String, serde_json::Value>) -> String {
    let closest = props
        .keys()
        .map(|k| (strsim::jaro_winkler(key, k), k))
        .filter(|(score, _)| *score > 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, k)| format!("did you mean `{k}`? "))
        .unwrap_or_default();
    let keys: Vec<&str> = props.keys().map(String::as_str).collect();
    format!("{path}: unknown key ({closest}allowed here: {})", keys.join(", "))
}

/// Problems as one message: inline if one, a list if several.
fn listed(problems: &[String]) -> String {
    match problems {
        [one] => one.clone(),
        many => format!(
            "{} problems:\n{}",
            many.len(),
            many.iter().map(|p| format!("  - {p}")).collect::<Vec<_>>().join("\n")
        ),
    }
}

/// Where the given TOML has a shape serde accepted but did not mean: an array where a table
/// belongs, or a fixed-length array with extra elements.
fn shape_problems(given: &Value, canonical: &Value, path: &str, out: &mut Vec<String>) {
    let at = |k: &str| if path.is_empty() { k.to_owned() } else { format!("{path}.{k}") };
    match (given, canonical) {
        (Value::Table(g), Value::Table(c)) => {
            for (k, gv) in g {
                if let Some(cv) = c.get(k) {
                    shape_problems(gv, cv, &at(k), out);
                }
            }
        }
        (Value::Array(_), Value::Table(c)) => {
            let keys: Vec<&str> = c.keys().map(String::as_str).collect();
            out.push(format!("{path}: expected a table (with keys {}), found an array", keys.join(", ")));
        }
        (Value::Array(g), Value::Array(c)) if g.len() != c.len() => {
            out.push(format!("{path}: expected {} elements, found {}", c.len(), g.len()));
        }
        (Value::Array(g), Value::Array(c)) => {
            for (i, (gv, cv)) in g.iter().zip(c).enumerate() {
                shape_problems(gv, cv, &at(&i.to_string()), out);
            }
        }
        _ => {}
    }
}

/// serde's message in the scenario's words: no Rust type names, quoted values shortened.
pub fn in_user_terms(message: &str) -> String {
    let mut s = message.to_owned();
    for (rust, ours) in [
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
        ("expected usize", "expected a whole number >= 0"),
        ("expected u64", "expected a whole number >= 0"),
        ("expected u32", "expected a whole number >= 0"),
        ("expected i64", "expected a whole number"),
        ("invalid type: map", "invalid type: table"),
        ("invalid type: sequence", "invalid type: array"),
        ("expected a sequence", "expected an array"),
        ("expected a map", "expected a table"),
    ] {
        s = s.replace(rust, ours);
    }
    // `expected struct FooConfig` and `expected enum Bar`: say what the file must hold.
    for (marker, ours) in
        [("expected struct ", "expected a table"), ("expected enum ", "expected one of its names")]
    {
        while let Some(at) = s.find(marker) {
            let end = s[at + marker.len()..]
                .find(|c: char| !c.is_alphanumeric() && c != '_')
                .map_or(s.len(), |e| at + marker.len() + e);
            s.replace_range(at..end, ours);
        }
    }
    shorten_quoted(&s, 60)
}

/// Quoted values (`"..."`, `` `...` ``) longer than `max` characters cut to their start.
fn shorten_quoted(s: &str, max: usize) -> String {
    let mut out = String::with_capacity(s.len().min(400));
    let mut quote: Option<(char, usize)> = None;
    for ch in s.chars() {
        match quote {
            Some((q, _)) if ch == q => {
                quote = None;
                out.push(ch);
            }
            Some((q, n)) => {
                if n < max {
                    out.push(ch);
                } else if n == max {
                    out.push_str("...");
                }
                quote = Some((q, n + 1));
            }
            None => {
                if ch == '"' || ch == '`' {
                    quote = Some((ch, 0));
                }
                out.push(ch);
            }
        }
    }
    out
}

/// The line where arrays and inline tables first nest deeper than [`MAX_NESTING`], if they
/// do (strings and comments skipped; table headers `[a.b]` and `[[a]]` do not nest).
pub fn too_deep(text: &str) -> Option<usize> {
    let mut depth = 0usize;
    let mut line = 1;
    let mut chars = text.chars().peekable();
    let mut at_line_start = true;
    while let Some(ch) = chars.next() {
        match ch {
            '\n' => {
                line += 1;
                at_line_start = true;
                continue;
            }
            '#' => {
                while chars.peek().is_some_and(|&c| c != '\n') {
                    chars.next();
                }
            }
            '"' | '\'' => {
                let triple = chars.clone().take(2).all(|c| c == ch);
                if triple {
                    chars.next();
                    chars.next();
                }
                let mut run = 0;
                while let Some(c) = chars.next() {
                    if c == '\n' {
                        line += 1;
                    }
                    if ch == '"' && c == '\\' {
                        chars.next();
                        run = 0;
                        continue;
                    }
                    run = if c == ch { run + 1 } else { 0 };
                    if (triple && run == 3) || (!triple && run == 1) {
                        break;
                    }
                }
            }
            '[' | '{' if !(at_line_start && ch == '[' && depth == 0) => {
                depth += 1;
                if depth > MAX_NESTING {
                    return Some(line);
                }
            }
            '[' => {
                // A table header: skip to its end of line.
                while chars.peek().is_some_and(|&c| c != '\n') {
                    chars.next();
                }
            }
            ']' | '}' => depth = depth.saturating_sub(1),
            _ => {}
        }
        if !ch.is_whitespace() {
            at_line_start = false;
        }
    }
    None
}

/// Reads the file at `path` as UTF-8 text, at most [`SCENARIO`](crate::input::SCENARIO)'s
/// bytes; a larger file (or an endless one such as `/dev/zero`) is refused without reading
/// the rest. The error is the reason alone (callers name the file).
pub fn read_limited(path: &std::path::Path) -> Result<String, String> {
    crate::input::read_text(path, crate::input::SCENARIO).map_err(|e| e.reason)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_nesting_counts_arrays_not_headers_or_strings() {
        assert_eq!(too_deep("[cart]\n[[motor.thrust_profile]]\nx = [[1, 2], [3]]\n"), None);
        assert_eq!(too_deep("s = \"[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[\"\n"), None);
        assert_eq!(too_deep("# [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[\n"), None);
        let deep = format!("a = 1\nx = {}1{}\n", "[".repeat(40), "]".repeat(40));
        assert_eq!(too_deep(&deep), Some(2));
        let tables = format!("x = {}1{}\n", "{ a = ".repeat(40), "}".repeat(40));
        assert_eq!(too_deep(&tables), Some(1));
    }

    #[test]
    fn regress_rust_type_names_become_the_scenario_terms() {
        let m = in_user_terms("invalid type: string \"x\", expected struct PointConfig");
        assert_eq!(m, "invalid type: string \"x\", expected a table");
        assert_eq!(
            in_user_terms("invalid type: map, expected f64"),
            "invalid type: table, expected a number"
        );
        let long = format!("invalid type: string \"{}\", expected f64", "y".repeat(500));
        assert!(in_user_terms(&long).len() < 120);
    }
}
