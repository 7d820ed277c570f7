//! The configuration types' JSON Schema, bare (their serde attributes and doc comments, read
//! through `schemars`), and how to read its nodes: what the parser checks a file's keys
//! against ([`super::typing`]) and what [`super::reference`] annotates with units and ranges.
//! Also the presets' values as written (examples of each key).

use super::config::{FreeFlightConfig, ModelSections, ScenarioConfig};
use super::presets::PRESETS;
use serde_json::{Map, Value};
use std::collections::BTreeMap;
use std::sync::OnceLock;

/// The bare schemas (types and doc comments only) of the two kinds: what the parser checks a
/// file's keys against ([`super::typing`]). Built without the presets, which are parsed with it.
pub fn structural() -> &'static (Value, Value) {
    static STRUCTURAL: OnceLock<(Value, Value)> = OnceLock::new();
    STRUCTURAL.get_or_init(|| (launch_schema(), schema_of::<FreeFlightConfig>()))
}

fn schema_of<T: schemars::JsonSchema>() -> Value {
    let mut settings = schemars::generate::SchemaSettings::draft2020_12();
    // Every key its own node: units and ranges differ between two uses of one type.
    settings.inline_subschemas = true;
    let schema = settings.into_generator().into_root_schema_for::<T>();
    let mut value = schema.to_value();
    if let Some(map) = value.as_object_mut() {
        map.remove("$schema");
        map.remove("title");
    }
    value
}

/// The launch scenario's schema: its struct's keys with the model list's sections beside
/// them (they are top-level keys of the file, typed apart).
fn launch_schema() -> Value {
    let mut launch = schema_of::<ScenarioConfig>();
    let sections = schema_of::<ModelSections>();
    if let (Some(props), Some(extra)) = (
        launch.get_mut("properties").and_then(Value::as_object_mut),
        sections.get("properties").and_then(Value::as_object),
    ) {
        props.extend(extra.clone());
    }
    launch
}

/// A node with `null` allowed beside its value (an `Option`): the value's schema.
pub fn without_null(node: &Value) -> Value {
    let Some(map) = node.as_object() else { return node.clone() };
    if let Some(alternatives) = map.get("anyOf").and_then(Value::as_array) {
        let real: Vec<&Value> =
            alternatives.iter().filter(|a| a.get("type") != Some(&"null".into())).collect();
        if real.len() == 1 && alternatives.len() == 2 {
            let mut inner = real[0].clone();
            if let (Some(d), Some(obj)) = (map.get("description"), inner.as_object_mut()) {
                obj.entry("description").or_insert(d.clone());
            }
            return inner;
        }
    }
    let mut out = map.clone();
    if let Some(types) = map.get("type").and_then(Value::as_array) {
        let real: Vec<&Value> = types.iter().filter(|t| *t != "null").collect();
        if real.len() == 1 {
            out.insert("type".into(), real[0].clone());
        }
    }
    Value::Object(out)
}

/// The properties and required keys of a table's node, if it is one.
pub fn table_of(node: &Value) -> Option<(Map<String, Value>, Vec<String>)> {
    let node = without_null(node);
    let props = node.get("properties")?.as_object()?.clone();
    let required = node
        .get("required")
        .and_then(Value::as_array)
        .map(|r| r.iter().filter_map(|k| k.as_str().map(str::to_owned)).collect())
        .unwrap_or_default();
    Some((props, required))
}

/// The element schema of an array of tables, if `node` is one.
pub fn array_of_tables(node: &Value) -> Option<Value> {
    let node = without_null(node);
    let items = node.get("items")?;
    table_of(items).map(|_| items.clone())
}

pub fn description_of(node: &Value) -> String {
    let text = node.get("description").and_then(Value::as_str).unwrap_or_default();
    // Doc comments wrap at the source's width: one paragraph per blank line.
    text.split("\n\n")
        .map(|p| p.split_whitespace().collect::<Vec<_>>().join(" "))
        .collect::<Vec<_>>()
        .join("\n\n")
}

/// What a leaf's value is, in the scenario's words.
pub fn kind_of(node: &Value) -> String {
    let node = without_null(node);
    let names = |values: &[Value]| values.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(", ");
    if let Some(e) = node.get("enum").and_then(Value::as_array) {
        return format!("one of {}", names(e));
    }
    if let Some(alts) = node.get("oneOf").and_then(Value::as_array) {
        let consts: Vec<Value> = alts.iter().filter_map(|a| a.get("const").cloned()).collect();
        if consts.len() == alts.len() {
            return format!("one of {}", names(&consts));
        }
    }
    match node.get("type").and_then(Value::as_str) {
        Some("number") => "number".into(),
        Some("integer") => "whole number".into(),
        Some("string") => "string".into(),
        Some("boolean") => "true or false".into(),
        Some("array") => {
            let item = node.get("items").map(kind_of).unwrap_or_else(|| "value".into());
            match (node.get("minItems"), node.get("maxItems")) {
                (Some(a), Some(b)) if a == b => format!("array of {a} ({item})"),
                _ => format!("array ({item})"),
            }
        }
        _ => "any value".into(),
    }
}

/// A path with its array indices (`.3`, `[3]`) written as `*`.
pub fn pattern_of(path: &str) -> String {
    let path = path.replace('[', ".").replace(']', "");
    path.split('.')
        .map(|part| if part.parse::<usize>().is_ok() { "*" } else { part })
        .collect::<Vec<_>>()
        .join(".")
}

/// The first value each key is given in a preset's file, as TOML, and the preset.
pub fn examples() -> &'static BTreeMap<String, (String, &'static str)> {
    static EXAMPLES: OnceLock<BTreeMap<String, (String, &'static str)>> = OnceLock::new();
    EXAMPLES.get_or_init(|| {
        let mut out = BTreeMap::new();
        for preset in PRESETS {
            let Ok(table) = preset.toml.parse::<toml::Table>() else { continue };
            for (path, value) in leaves(&table) {
                out.entry(pattern_of(&path)).or_insert_with(|| (value.to_string(), preset.name));
            }
        }
        out
    })
}

/// Every key of a table that holds a value, with its path (an array of tables' elements by
/// index: `motor.thrust_profile.0.thrust_n`; an array of numbers is one key), in order.
pub fn leaves(table: &toml::Table) -> Vec<(String, &toml::Value)> {
    fn walk<'a>(value: &'a toml::Value, path: &str, out: &mut Vec<(String, &'a toml::Value)>) {
        let at = |k: &str| if path.is_empty() { k.to_owned() } else { format!("{path}.{k}") };
        match value {
            toml::Value::Table(t) => t.iter().for_each(|(k, v)| walk(v, &at(k), out)),
            toml::Value::Array(a) if !a.is_empty() && a.iter().all(toml::Value::is_table) => {
                a.iter().enumerate().for_each(|(i, v)| walk(v, &at(&i.to_string()), out))
            }
            leaf => out.push((path.to_owned(), leaf)),
        }
    }
    let mut out = Vec::new();
    for (k, v) in table {
        walk(v, k, &mut out);
    }
    out
}
