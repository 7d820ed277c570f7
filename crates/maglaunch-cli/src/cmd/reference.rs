//! The scenario reference on the command line: `schema` (the JSON Schema, or the reference
//! as Markdown), `show` (a resolved scenario with every key commented) and `init` (a
//! commented starter scenario). All three read `maglaunch::scenario::reference`, the one
//! source, built from the configuration types.

use crate::Outcome;
use anyhow::Context;
use maglaunch::output::write_atomically;
use maglaunch::scenario::presets;
use maglaunch::scenario::reference::{commented_toml, reference, schema};
use maglaunch::scenario::Scenario;
use std::path::{Path, PathBuf};

/// The name `init` gives the schema it writes beside the scenario (what `#:schema` names).
const SCHEMA_FILE: &str = "maglaunch.schema.json";

/// `maglaunch schema`'s arguments.
#[derive(clap::Args)]
pub struct SchemaArgs {
    /// Print the reference as Markdown (docs/scenarios.md) instead of the JSON Schema.
    #[arg(long)]
    pub markdown: bool,
    /// Write to this file (atomically) instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// `maglaunch show`'s arguments.
#[derive(clap::Args)]
pub struct ShowArgs {
    /// Preset name (see `maglaunch presets`) or path to a scenario TOML file.
    pub scenario: String,
    /// Override a scenario field before showing it, e.g. --set cart.mass_kg=1.5 (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub overrides: Vec<String>,
}

/// `maglaunch init`'s arguments.
#[derive(clap::Args)]
pub struct InitArgs {
    /// The new scenario's name: writes NAME.toml (and maglaunch.schema.json) in --dir.
    pub name: String,
    /// The preset (or scenario file) the starter copies, every key written out and commented.
    #[arg(long, value_name = "PRESET_OR_FILE", default_value = "paper-takeoff-calm")]
    pub from: String,
    /// The directory to write into.
    #[arg(long, value_name = "DIR", default_value = ".")]
    pub dir: PathBuf,
    /// Replace an existing NAME.toml.
    #[arg(long)]
    pub force: bool,
}

pub fn execute_schema(a: &SchemaArgs) -> anyhow::Result<Outcome> {
    let text = if a.markdown {
        reference().markdown()
    } else {
        format!("{}\n", serde_json::to_string_pretty(schema())?)
    };
    match &a.out {
        Some(path) => {
            write_atomically(path, |w| w.write_all(text.as_bytes()))
                .with_context(|| format!("writing {}", path.display()))?;
            eprintln!("wrote {}", path.display());
        }
        None => print!("{text}"),
    }
    Ok(Outcome::Ok)
}

pub fn execute_show(a: &ShowArgs) -> anyhow::Result<Outcome> {
    let loaded = Scenario::load(&a.scenario, &a.overrides)?;
    let resolved: toml::Table = loaded.resolved_toml()?.parse()?;
    let source = source_text(&a.scenario);
    println!("# {}: resolved (every default written out), each key with its reference", loaded.origin);
    println!("# (docs/scenarios.md); trailing comments are the source file's.");
    print!("{}", commented_toml(&resolved, source.as_deref()));
    Ok(Outcome::Ok)
}

/// The text of a preset or scenario file, for its own comments.
fn source_text(preset_or_path: &str) -> Option<String> {
    match presets::find(preset_or_path) {
        Some(p) => Some(p.toml.to_owned()),
        None => std::fs::read_to_string(preset_or_path).ok(),
    }
}

pub fn execute_init(a: &InitArgs) -> anyhow::Result<Outcome> {
    let name = a.name.strip_suffix(".toml").unwrap_or(&a.name);
    let from = Scenario::load(&a.from, &[])?;
    let renamed = format!("name={}", toml::Value::String(name.to_owned()));
    let description = format!("description={}", toml::Value::String(format!("started from {}", from.origin)));
    // The name is checked as every scenario's is (one line, no path separator).
    let scenario = Scenario::load(&a.from, &[renamed, description])?;
    let resolved: toml::Table = scenario.resolved_toml()?.parse()?;
    let path = a.dir.join(format!("{name}.toml"));
    if path.exists() && !a.force {
        anyhow::bail!("{} exists; --force replaces it", path.display());
    }
    let body = commented_toml(&resolved, source_text(&a.from).as_deref());
    let text = format!(
        "#:schema ./{SCHEMA_FILE}\n# {name}: a scenario started from {} by `maglaunch init`. Every key is written\n\
         # out and commented; docs/scenarios.md is the whole reference. Check it with\n\
         # `maglaunch validate {name}.toml`, run it with `maglaunch run {name}.toml`.\n\n{body}",
        from.origin
    );
    write_file(&path, &text)?;
    let schema_path = a.dir.join(SCHEMA_FILE);
    write_file(&schema_path, &format!("{}\n", serde_json::to_string_pretty(schema())?))?;
    println!("wrote {} (from {}) and {}", path.display(), from.origin, schema_path.display());
    println!("next: maglaunch validate {0}; maglaunch run {0}", path.display());
    Ok(Outcome::Ok)
}

fn write_file(path: &Path, text: &str) -> anyhow::Result<()> {
    write_atomically(path, |w| w.write_all(text.as_bytes()))
        .with_context(|| format!("writing {}", path.display()))
}
