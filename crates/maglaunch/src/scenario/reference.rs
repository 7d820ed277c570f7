//! The scenario reference, from one source: the configuration types. Everything a user reads
//! about a scenario's keys is generated here, so that it cannot drift from what the parser
//! accepts:
//!
//! - the keys, their types, which are required, their defaults and their meanings: the types'
//!   serde attributes and doc comments, read through `schemars` (`#[derive(JsonSchema)]`);
//! - the unit of every numeric key: [`units`](super::units) (what batch tables are labelled
//!   with too);
//! - the allowed range of every key: the validator's own checks, recorded while it validates
//!   every preset ([`ScenarioConfig::checked_ranges`]), so the reference prints exactly the
//!   text a refused value is answered with;
//! - an example value of every key: the presets' files, as written.
//!
//! Products: [`schema`] (JSON Schema 2020-12, `maglaunch schema`; a scenario whose first line is
//! `#:schema PATH` gets completion and checking in editors that read TOML schemas, such as
//! Taplo's), [`Reference::markdown`] (`docs/scenarios.md`), [`Reference::field`] (the comments
//! of `maglaunch show` and `init`, the missing keys' messages).
//!
//! Paths are the scenario's dotted keys with `*` for an array's index
//! (`motor.thrust_profile.*.thrust_n`).

use super::presets::PRESETS;
use super::schema::{
    array_of_tables, description_of, examples, kind_of, leaves, pattern_of, structural, table_of,
};
use super::{units, Config, Scenario};
use serde_json::{Map, Value};
use std::collections::{BTreeMap, BTreeSet};
use std::sync::OnceLock;

/// One key that holds a value (not a table).
#[derive(Debug, Clone, PartialEq)]
pub struct FieldDoc {
    /// Dotted path, `*` for an array index.
    pub path: String,
    /// What the value is, in the scenario's words (`number`, `one of "pd", "lqr"`, ...).
    pub kind: String,
    /// The declared unit (`"1"` dimensionless), if the key is a quantity.
    pub unit: Option<&'static str>,
    /// The default, as TOML, when the key may be left out.
    pub default: Option<String>,
    /// What the validator allows (each distinct text its checks give), if it checks the key.
    pub allowed: Vec<String>,
    /// The meaning (the field's doc comment).
    pub description: String,
    /// Must be given whenever its table is (no default).
    pub required: bool,
    /// A value a preset gives, as TOML, and the preset.
    pub example: Option<(String, &'static str)>,
}

/// One table (a section, a sub-table, an array of tables' element).
#[derive(Debug, Clone, PartialEq)]
pub struct TableDoc {
    pub path: String,
    pub description: String,
    /// Must be given whenever its parent is.
    pub required: bool,
}

/// The reference of both scenario kinds.
#[derive(Debug)]
pub struct Reference {
    schema: Value,
    /// The launch scenario's keys, then the free flight's own (`free_flight.*`).
    pub fields: Vec<FieldDoc>,
    pub tables: Vec<TableDoc>,
}

/// The top-level sections in the order a scenario file gives them (the rest follow sorted).
const SECTION_ORDER: &[&str] = &[
    "name",
    "description",
    "cart",
    "levitation_file",
    "levitation",
    "motor",
    "aero",
    "stator",
    "stabiliser",
    "track",
    "initial",
    "simulation",
    "solver",
    "uav",
    "landing",
    "free_flight",
    "wind",
    "envelope",
    "montecarlo",
    "sweep",
];

/// The reference, built once per process (it validates every preset).
pub fn reference() -> &'static Reference {
    static REFERENCE: OnceLock<Reference> = OnceLock::new();
    REFERENCE.get_or_init(Reference::build)
}

/// The JSON Schema of a scenario file (either kind), annotated with units and ranges.
pub fn schema() -> &'static Value {
    &reference().schema
}

/// A JSON value as TOML text (scalars and arrays of scalars; `None` for a table).
fn toml_text(value: &Value) -> Option<String> {
    Some(match value {
        Value::Null | Value::Object(_) => return None,
        Value::Array(items) => {
            let parts: Option<Vec<String>> = items.iter().map(toml_text).collect();
            format!("[{}]", parts?.join(", "))
        }
        Value::Number(n) => match n.as_f64() {
            Some(f) if n.is_f64() => toml_float(f),
            _ => n.to_string(),
        },
        Value::String(s) => toml::Value::String(s.clone()).to_string(),
        Value::Bool(b) => b.to_string(),
    })
}

/// A float as TOML writes it (`1.0`, not `1`).
fn toml_float(f: f64) -> String {
    toml::Value::Float(f).to_string()
}

/// What the walk over a schema collects.
#[derive(Default)]
struct Collected {
    fields: Vec<FieldDoc>,
    tables: Vec<TableDoc>,
}

/// What the walk knows from outside the schema.
struct Context {
    ranges: BTreeMap<String, BTreeSet<String>>,
    examples: BTreeMap<String, (String, &'static str)>,
}

impl Context {
    fn build() -> Self {
        let mut ranges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for preset in PRESETS {
            if let Ok(scenario) = Scenario::load(preset.name, &[]) {
                let checked = match &scenario.config {
                    Config::Launch(c) => c.checked_ranges(),
                    Config::FreeFlight(c) => c.checked_ranges(),
                };
                for (path, allowed) in checked {
                    ranges.entry(pattern_of(&path)).or_default().insert(allowed);
                }
            }
        }
        // One check's texts for several presets (or elements) differ in the values they
        // quote (`(here 12000 ...)`, the previous segment's end): one text, `...` where they do.
        for texts in ranges.values_mut() {
            *texts = merged_variants(texts);
        }
        Self { ranges, examples: examples().clone() }
    }
}

impl Reference {
    fn build() -> Self {
        let (launch, free) = structural().clone();
        let context = Context::build();
        let mut collected = Collected::default();
        let mut launch = launch;
        let mut free = free;
        walk(&mut launch, "", true, None, &context, &mut collected);
        allow_levitation_file(&mut launch);
        let mut free_only = Collected::default();
        walk(&mut free, "", true, None, &context, &mut free_only);
        let known: BTreeSet<String> = collected.fields.iter().map(|f| f.path.clone()).collect();
        collected.fields.extend(free_only.fields.into_iter().filter(|f| !known.contains(&f.path)));
        let known: BTreeSet<String> = collected.tables.iter().map(|t| t.path.clone()).collect();
        collected.tables.extend(free_only.tables.into_iter().filter(|t| !known.contains(&t.path)));
        let schema = serde_json::json!({
            "$schema": "https://json-schema.org/draft/2020-12/schema",
            "title": "maglaunch scenario",
            "description": "A maglaunch scenario file: a launch (a cart, possibly carrying a UAV or \
                catching one) or a free flight (a `[free_flight]` table). Generated by `maglaunch \
                schema` from the configuration types; docs/scenarios.md is the same reference as text.",
            "oneOf": [launch, free],
        });
        Self { schema, fields: collected.fields, tables: collected.tables }
    }

    /// The key at `path` (indices allowed: `motor.thrust_profile.2.thrust_n`).
    pub fn field(&self, path: &str) -> Option<&FieldDoc> {
        let pattern = pattern_of(path);
        self.fields.iter().find(|f| f.path == pattern)
    }

    /// The table at `path`.
    pub fn table(&self, path: &str) -> Option<&TableDoc> {
        let pattern = pattern_of(path);
        self.tables.iter().find(|t| t.path == pattern)
    }
}

/// Walks a table's schema: a [`TableDoc`] for it, a [`FieldDoc`] for each leaf, and the leaf's
/// node annotated (`x-unit`, `x-allowed`, the unit and range appended to its description).
fn walk(
    node: &mut Value,
    path: &str,
    required: bool,
    inherited_default: Option<&Value>,
    context: &Context,
    out: &mut Collected,
) {
    let own_default = node.get("default").cloned();
    let default = own_default.as_ref().or(inherited_default).cloned();
    if let Some((props, required_keys)) = table_of(node) {
        if !path.is_empty() {
            out.tables.push(TableDoc { path: path.to_owned(), description: description_of(node), required });
        }
        let at = |k: &str| if path.is_empty() { k.to_owned() } else { format!("{path}.{k}") };
        for key in ordered(props.keys(), path.is_empty()) {
            let child_default = default.as_ref().and_then(|d| d.get(&key)).cloned();
            let child_required = required_keys.contains(&key) && child_default.is_none();
            if let Some(child) = table_node_mut(node).and_then(|p| p.get_mut(&key)) {
                walk(child, &at(&key), child_required, child_default.as_ref(), context, out);
            }
        }
        return;
    }
    if array_of_tables(node).is_some() {
        out.tables.push(TableDoc { path: path.to_owned(), description: description_of(node), required });
        let item_path = format!("{path}.*");
        if let Some(items) = items_node_mut(node) {
            let mut items_clone = items.clone();
            walk(&mut items_clone, &item_path, true, None, context, out);
            *items = items_clone;
        }
        return;
    }
    let field = FieldDoc {
        path: path.to_owned(),
        kind: kind_of(node),
        unit: units::unit_of_key(path).filter(|u| !u.is_empty()),
        default: default.as_ref().and_then(toml_text),
        // An array's checks are made element by element (`rates_deg_s[2]`).
        allowed: context
            .ranges
            .get(path)
            .or_else(|| context.ranges.get(&format!("{path}.*")))
            .map(|s| s.iter().cloned().collect())
            .unwrap_or_default(),
        description: description_of(node),
        required,
        example: context.examples.get(path).cloned(),
    };
    annotate(node, &field);
    out.fields.push(field);
}

/// In a file as an editor sees it, `[levitation]` may come from `levitation_file` (the parser
/// checks the keys after the merge, so its own schema requires the table).
fn allow_levitation_file(launch: &mut Value) {
    let Some(map) = launch.as_object_mut() else { return };
    if let Some(required) = map.get_mut("required").and_then(Value::as_array_mut) {
        required.retain(|k| k != "levitation");
    }
    map.insert(
        "anyOf".into(),
        serde_json::json!([{ "required": ["levitation"] }, { "required": ["levitation_file"] }]),
    );
}

/// Top-level keys in the file's order; others sorted.
fn ordered<'a>(keys: impl Iterator<Item = &'a String>, top: bool) -> Vec<String> {
    let mut keys: Vec<String> = keys.cloned().collect();
    if top {
        let rank = |k: &String| SECTION_ORDER.iter().position(|s| s == k).unwrap_or(SECTION_ORDER.len());
        keys.sort_by(|a, b| rank(a).cmp(&rank(b)).then(a.cmp(b)));
    }
    keys
}

/// The `properties` map of a table's node (through an `Option`'s `anyOf`).
fn table_node_mut(node: &mut Value) -> Option<&mut Map<String, Value>> {
    if node.get("properties").is_some() {
        return node.get_mut("properties")?.as_object_mut();
    }
    let alternatives = node.get_mut("anyOf")?.as_array_mut()?;
    let inner = alternatives.iter_mut().find(|a| a.get("properties").is_some())?;
    inner.get_mut("properties")?.as_object_mut()
}

fn items_node_mut(node: &mut Value) -> Option<&mut Value> {
    if node.get("items").is_some() {
        return node.get_mut("items");
    }
    let alternatives = node.get_mut("anyOf")?.as_array_mut()?;
    alternatives.iter_mut().find(|a| a.get("items").is_some())?.get_mut("items")
}

/// The unit and the allowed range on the leaf's node, for editors that show a key's
/// description (and `x-` keys for tools that read them).
fn annotate(node: &mut Value, field: &FieldDoc) {
    let Some(map) = node.as_object_mut() else { return };
    let mut description = field.description.clone();
    if let Some(unit) = field.unit {
        map.insert("x-unit".into(), unit.into());
        description.push_str(&format!("\n\nUnit: {unit}."));
    }
    if !field.allowed.is_empty() {
        map.insert("x-allowed".into(), field.allowed.join("; ").into());
        description.push_str(&format!("\n\nAllowed: {}.", field.allowed.join("; ")));
    }
    if !description.is_empty() {
        map.insert("description".into(), description.trim().into());
    }
}

impl Reference {
    /// The reference as Markdown (`docs/scenarios.md`): every section, its tables and keys.
    pub fn markdown(&self) -> String {
        let mut out = String::from(MARKDOWN_HEAD);
        let top: Vec<String> = {
            let mut seen = Vec::new();
            for f in &self.fields {
                let first = f.path.split('.').next().unwrap_or_default().to_owned();
                if !seen.contains(&first) {
                    seen.push(first);
                }
            }
            seen
        };
        for section in &top {
            out.push_str(&self.section_markdown(section));
        }
        out
    }

    fn section_markdown(&self, section: &str) -> String {
        let mut out = String::new();
        let in_section = |p: &str| p == section || p.starts_with(&format!("{section}."));
        match self.table(section) {
            Some(t) => {
                let need = if t.required { "required" } else { "optional" };
                out.push_str(&format!("\n## `[{section}]` ({need})\n\n"));
                if !t.description.is_empty() {
                    out.push_str(&format!("{}\n\n", t.description));
                }
            }
            None => out.push_str(&format!("\n## `{section}`\n\n")),
        }
        for t in self.tables.iter().filter(|t| in_section(&t.path) && t.path != section) {
            if !t.description.is_empty() {
                out.push_str(&format!("- table **`{}`**: {}\n", t.path, first_sentence(&t.description)));
            }
        }
        for f in self.fields.iter().filter(|f| in_section(&f.path)) {
            out.push_str(&field_markdown(f));
        }
        out
    }
}

fn first_sentence(text: &str) -> &str {
    let para = text.split("\n\n").next().unwrap_or_default();
    match para.find(". ") {
        Some(i) => &para[..=i],
        None => para,
    }
}

fn field_markdown(f: &FieldDoc) -> String {
    let mut facts = vec![f.kind.clone()];
    if let Some(u) = f.unit {
        facts.push(if u == "1" { "dimensionless".to_owned() } else { format!("in {u}") });
    }
    match (&f.default, f.required) {
        (_, true) => facts.push("**required**".into()),
        (Some(d), false) => facts.push(format!("default `{d}`")),
        (None, false) => facts.push("optional".into()),
    }
    let mut line = format!("- **`{}`**: {}.", f.path, facts.join(", "));
    if !f.description.is_empty() {
        line.push_str(&format!(" {}", f.description.replace("\n\n", " ")));
    }
    if !f.allowed.is_empty() {
        line.push_str(&format!(" Allowed: {}.", f.allowed.join("; ")));
    }
    if let Some((value, preset)) = &f.example {
        line.push_str(&format!(" Example: `{value}` ({preset})."));
    }
    line.push('\n');
    line
}

const MARKDOWN_HEAD: &str = "<!-- Generated by `maglaunch schema --markdown` from the configuration types; \
do not edit (a test fails when it is stale: `BLESS=1 cargo test -p maglaunch --test reference`). -->

# Scenario reference

Every key a scenario file may hold: its type, unit, default (or **required**), meaning, the range \
the validator allows, and a value one of the presets gives. The same reference is the JSON Schema \
`maglaunch schema` prints: save it as `maglaunch.schema.json` and start a scenario with \
`#:schema ./maglaunch.schema.json` for completion and checking in editors that read TOML \
schemas (Taplo, Even Better TOML). `maglaunch show PRESET_OR_FILE` prints a resolved scenario \
with these comments; `maglaunch init NAME --from PRESET` writes a starter.

Units are in the key names (`gap_m`, `thrust_n`); angles are the only values in degrees. Points \
on the cart are `{ x_m, y_m, height_m }` from the cart's reference point (the geometric centre at \
support-bottom level): x forward along the track, y right, height up. Paths with `*` are arrays \
of tables (`[[motor.thrust_profile]]`). The provenance tags in the shipped scenarios' comments \
(`[P]`, `[F]`, `[E]`, `[D]`) are explained in [parameters.md](parameters.md).

A file is a **launch** (a cart, possibly with a UAV on it, or catching one: `[landing]`) or a \
**free flight** (the UAV alone: `[free_flight]`, `[uav]`, `[wind]`, `[simulation]`, `[solver]`).
";

/// A resolved scenario as TOML with every key commented from the reference: above each key
/// its meaning, unit and allowed range; after it the comment the source file gave the key
/// (its provenance tag, in the shipped scenarios). `source` is the file's text, if any.
pub fn commented_toml(resolved: &toml::Table, source: Option<&str>) -> String {
    let comments = source.map(file_comments).unwrap_or_default();
    let writer = Writer { reference: reference(), comments };
    let mut out = String::new();
    writer.table(&mut out, resolved, "", "");
    out
}

struct Writer {
    reference: &'static Reference,
    comments: BTreeMap<String, String>,
}

impl Writer {
    /// The table's own keys, then its tables as `[header]`, then its arrays of tables.
    /// `path` has the array indices (for the reference and the file's comments), `header`
    /// not (TOML's headers name an array's last element by the array's name).
    fn table(&self, out: &mut String, table: &toml::Table, path: &str, header: &str) {
        let join = |p: &str, k: &str| if p.is_empty() { k.to_owned() } else { format!("{p}.{k}") };
        let is_tables = |v: &toml::Value| {
            v.as_array().is_some_and(|a| !a.is_empty() && a.iter().all(toml::Value::is_table))
        };
        let keys = ordered(table.keys(), path.is_empty());
        for key in keys.iter().filter(|k| !table[k.as_str()].is_table() && !is_tables(&table[k.as_str()])) {
            self.leaf(out, key, &table[key.as_str()], &join(path, key));
        }
        for key in keys.iter().filter(|k| table[k.as_str()].is_table()) {
            let (sub, sub_header) = (join(path, key), join(header, key));
            out.push('\n');
            self.describe_table(out, &sub);
            out.push_str(&format!("[{sub_header}]{}\n", self.trailing(&sub)));
            self.table(out, table[key.as_str()].as_table().expect("a table"), &sub, &sub_header);
        }
        for key in keys.iter().filter(|k| is_tables(&table[k.as_str()])) {
            let (sub, sub_header) = (join(path, key), join(header, key));
            for (i, item) in table[key.as_str()].as_array().expect("an array").iter().enumerate() {
                let element = format!("{sub}.{i}");
                out.push('\n');
                if i == 0 {
                    self.describe_table(out, &sub);
                }
                out.push_str(&format!("[[{sub_header}]]{}\n", self.trailing(&element)));
                self.table(out, item.as_table().expect("a table"), &element, &sub_header);
            }
        }
    }

    fn describe_table(&self, out: &mut String, path: &str) {
        if let Some(t) = self.reference.table(path).filter(|t| !t.description.is_empty()) {
            push_comment(out, first_sentence(&t.description));
        }
    }

    fn leaf(&self, out: &mut String, key: &str, value: &toml::Value, path: &str) {
        if let Some(f) = self.reference.field(path) {
            let mut text = first_sentence(&f.description).to_owned();
            if let Some(unit) = f.unit.filter(|u| *u != "1") {
                text.push_str(&format!(" [{unit}]"));
            }
            if !f.allowed.is_empty() {
                text.push_str(&format!(" Allowed: {}.", f.allowed.join("; ")));
            }
            push_comment(out, &text);
        } else {
            // An empty array of tables.
            self.describe_table(out, path);
        }
        out.push_str(&format!("{key} = {value}{}\n", self.trailing(path)));
    }

    /// The source file's comment of the key at `path`, as a trailing comment.
    fn trailing(&self, path: &str) -> String {
        self.comments.get(path).map(|c| format!("  # {c}")).unwrap_or_default()
    }
}

/// `text` as `# ` lines of at most 100 characters.
fn push_comment(out: &mut String, text: &str) {
    let mut line = String::from("#");
    for word in text.split_whitespace() {
        if line.len() + 1 + word.len() > 100 && line.len() > 1 {
            out.push_str(&line);
            out.push('\n');
            line = String::from("#");
        }
        line.push(' ');
        line.push_str(word);
    }
    if line.len() > 1 {
        out.push_str(&line);
        out.push('\n');
    }
}

/// The trailing comments of a TOML file's one-line keys and headers, by path (array-of-tables
/// elements by index): `mass_kg = 1.408  # [D] ...` -> `cart.mass_kg: [D] ...`.
pub fn file_comments(text: &str) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let mut table = String::new();
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut depth = 0i32;
    for line in text.lines() {
        let (code, comment) = split_comment(line);
        let code = code.trim();
        let opens = code.matches(['[', '{']).count() as i32 - code.matches([']', '}']).count() as i32;
        if depth == 0 {
            if let Some(name) = code.strip_prefix("[[").and_then(|c| c.strip_suffix("]]")) {
                let name = name.trim().to_owned();
                let n = counts.entry(name.clone()).and_modify(|n| *n += 1).or_insert(0);
                table = format!("{name}.{n}");
                if let Some(c) = comment {
                    out.insert(table.clone(), c);
                }
                continue;
            }
            if let Some(name) = code.strip_prefix('[').and_then(|c| c.strip_suffix(']')) {
                table = name.trim().to_owned();
                if let Some(c) = comment {
                    out.insert(table.clone(), c);
                }
                continue;
            }
            if let (Some((key, _)), Some(c)) = (code.split_once('='), comment) {
                let key = key.trim();
                let path = if table.is_empty() { key.to_owned() } else { format!("{table}.{key}") };
                out.insert(path, c);
            }
        }
        depth = (depth + opens).max(0);
    }
    out
}

/// A line's code and its comment (a `#` outside a string).
fn split_comment(line: &str) -> (&str, Option<String>) {
    let mut quote: Option<char> = None;
    for (i, ch) in line.char_indices() {
        match (quote, ch) {
            (None, '"' | '\'') => quote = Some(ch),
            (Some(q), c) if c == q => quote = None,
            (None, '#') => {
                let comment = line[i + 1..].trim();
                return (&line[..i], (!comment.is_empty()).then(|| comment.to_owned()));
            }
            _ => {}
        }
    }
    (line, None)
}

/// Every key of a resolved scenario that holds a value, as a path ([`leaves`]).
pub fn key_paths(resolved: &toml::Table) -> Vec<String> {
    leaves(resolved).into_iter().map(|(path, _)| path).collect()
}

/// Texts that differ only in their numbers, as one text with `...` where the numbers differ.
fn merged_variants(texts: &BTreeSet<String>) -> BTreeSet<String> {
    let mut groups: BTreeMap<Vec<String>, Vec<Vec<String>>> = BTreeMap::new();
    for text in texts {
        let (skeleton, numbers) = split_numbers(text);
        groups.entry(skeleton).or_default().push(numbers);
    }
    groups
        .into_iter()
        .map(|(skeleton, variants)| {
            let mut out = String::new();
            for (i, part) in skeleton.iter().enumerate() {
                out.push_str(part);
                if let Some(first) = variants[0].get(i) {
                    let same = variants.iter().all(|v| v.get(i) == Some(first));
                    out.push_str(if same { first } else { "..." });
                }
            }
            out
        })
        .collect()
}

/// A text's parts between its numbers, and its numbers (`"> 1 (here 2)"` -> `["> ", " (here ",
/// ")"]`, `["1", "2"]`).
fn split_numbers(text: &str) -> (Vec<String>, Vec<String>) {
    let (mut parts, mut numbers, mut current, mut number) =
        (Vec::new(), Vec::new(), String::new(), String::new());
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let starts = c.is_ascii_digit() && (i == 0 || !chars[i - 1].is_alphanumeric() && chars[i - 1] != '_');
        if starts {
            while i < chars.len()
                && (chars[i].is_ascii_digit()
                    || chars[i] == '.' && chars.get(i + 1).is_some_and(char::is_ascii_digit)
                    || chars[i] == 'e' && chars.get(i + 1).is_some_and(|n| n.is_ascii_digit() || *n == '-'))
            {
                number.push(chars[i]);
                if chars[i] == 'e' && chars.get(i + 1) == Some(&'-') {
                    i += 1;
                    number.push('-');
                }
                i += 1;
            }
            parts.push(std::mem::take(&mut current));
            numbers.push(std::mem::take(&mut number));
            continue;
        }
        current.push(c);
        i += 1;
    }
    parts.push(current);
    (parts, numbers)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_texts_that_differ_in_their_numbers_merge_into_one() {
        let texts: BTreeSet<String> =
            ["finite and > 0 (ends increasing)", "finite and > 1 (ends increasing)", "in [1e-3, 1e5] kg"]
                .map(String::from)
                .into();
        let merged: Vec<String> = merged_variants(&texts).into_iter().collect();
        assert_eq!(merged, ["finite and > ... (ends increasing)", "in [1e-3, 1e5] kg"]);
        let (parts, numbers) = split_numbers("t_end_s * rate <= 1000000 rows (here 12000.5)");
        assert_eq!(numbers, ["1000000", "12000.5"]);
        assert_eq!(parts, ["t_end_s * rate <= ", " rows (here ", ")"]);
    }
}
