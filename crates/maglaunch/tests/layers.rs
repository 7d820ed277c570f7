//! The crate's layering, checked from its source: every import (`use crate::...`, a path
//! `crate::m::...` in code, `super::...`) of `crates/maglaunch/src` points down the layers of
//! `docs/architecture.md`, and no two files import each other, directly or around a circle.
//!
//! Read from the text, as a reviewer would: a `crate::X` or `super::X` names module `X`. Test
//! modules (`#[cfg(test)]` to the end of the file) and comments are left out: a test may
//! build from any layer. A module's `mod.rs` re-exporting its own files is its facade, not an
//! import, and is not an edge.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The layers, bottom-up: a module may import only modules of a lower layer (and its own
/// files). Two modules of one layer do not import each other.
const LAYERS: &[&[&str]] = &[
    &["numerics", "problems", "wrench", "magnetics", "input"],
    &["frames"],
    &["body"],
    &["models"],
    &["vehicle"],
    &["launch"],
    &["control"],
    &["scenario"],
    &["output"],
    &["batch"],
    &["analysis", "identification"],
];

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The file's code without its test module and comments.
fn code_of(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let code = text.split("#[cfg(test)]").next().unwrap_or("");
    code.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .map(|l| l.split(" // ").next().unwrap_or(l))
        .collect::<Vec<_>>()
        .join("\n")
}

/// `src/launch/phase.rs` -> ["launch", "phase"]; `src/launch/mod.rs` -> ["launch"].
fn module_path(path: &Path) -> Vec<String> {
    let rel = path.strip_prefix(src()).unwrap().with_extension("");
    let mut parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    if parts.last().is_some_and(|p| p == "mod" || p == "lib") {
        parts.pop();
    }
    parts
}

/// The paths that follow `prefix` in `code`, as key lists: `crate::launch::rows::X` ->
/// `[launch, rows, X]`; a brace group expands, nested ones too (`crate::{a::{b::X, Y}, c}`
/// -> `[a, b, X]`, `[a, Y]`, `[c]`); `super::super::x` keeps its second `super`.
fn paths_after(code: &str, prefix: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for (i, _) in code.match_indices(prefix) {
        let before = code[..i].chars().last();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') || code[..i].ends_with("::") {
            // `mycrate::`, or the second `super` of `super::super::` (read with the first);
            // `$crate::` counts (a macro's path into this crate).
            continue;
        }
        expand(&code[i + prefix.len()..], Vec::new(), &mut out);
    }
    out.retain(|p| p.first().is_some_and(|k| !k.is_empty() && k != "self"));
    out
}

/// Expands one path (or brace group) at the start of `rest` under `head` into `out`.
fn expand(rest: &str, head: Vec<String>, out: &mut Vec<Vec<String>>) {
    let rest = rest.trim_start();
    if let Some(group) = rest.strip_prefix('{') {
        // The group's items, split at top-level commas.
        let (mut depth, mut start) = (0usize, 0usize);
        let mut items = Vec::new();
        for (j, c) in group.char_indices() {
            match c {
                '{' => depth += 1,
                '}' if depth == 0 => {
                    items.push(&group[start..j]);
                    break;
                }
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    items.push(&group[start..j]);
                    start = j + 1;
                }
                _ => {}
            }
        }
        for item in items.into_iter().filter(|i| !i.trim().is_empty()) {
            expand(item, head.clone(), out);
        }
        return;
    }
    let ident: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
    let mut path = head;
    path.push(ident.clone());
    match rest[ident.len()..].strip_prefix("::") {
        Some(more) if !ident.is_empty() => expand(more, path, out),
        _ => out.push(path),
    }
}

/// The module a path names: its longest prefix that is a module of the crate (`[launch,
/// rows, Observation]` -> `launch/rows`), from `base` (the crate's root or a `super`).
fn module_of(base: &[String], path: &[String], modules: &BTreeSet<Vec<String>>) -> Vec<String> {
    let mut at = base.to_vec();
    let mut best = at.clone();
    for key in path {
        at.push(key.clone());
        if modules.contains(&at) {
            best = at.clone();
        } else {
            break;
        }
    }
    best
}

/// Each file (by module path) and the module paths it imports.
fn import_graph() -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    let modules: BTreeSet<Vec<String>> = files.iter().map(|f| module_path(f)).collect();
    let mut graph = BTreeMap::new();
    for file in &files {
        let me = module_path(file);
        let is_facade = file.file_name().is_some_and(|n| n == "mod.rs");
        let code = code_of(file);
        let mut targets = BTreeSet::new();
        for path in paths_after(&code, "crate::") {
            targets.insert(module_of(&[], &path, &modules));
        }
        // `super::x` from `a/b.rs` (module `a::b`) starts at `a`; from `a/mod.rs` (module
        // `a`) at the crate root; each further `super` one level up.
        for path in paths_after(&code, "super::") {
            let mut base = me[..me.len().saturating_sub(1)].to_vec();
            let mut rest = &path[..];
            while rest.first().is_some_and(|k| k == "super") {
                base.pop();
                rest = &rest[1..];
            }
            targets.insert(module_of(&base, rest, &modules));
        }
        if is_facade {
            // A facade's own files are re-exported, not imported.
            targets.retain(|t| !(t.len() > me.len() && t.starts_with(&me)));
        }
        targets.retain(|t| *t != me && !t.is_empty() && modules.contains(t));
        graph.insert(me, targets);
    }
    graph
}

#[test]
fn analytic_no_import_points_up_the_layers() {
    let graph = import_graph();
    let mut upward = Vec::new();
    for (from, targets) in &graph {
        let Some(from_top) = from.first() else { continue };
        let from_layer = layer_of(from_top).unwrap_or_else(|| panic!("module {from_top} has no layer"));
        for to in targets {
            let to_top = &to[0];
            if to_top == from_top {
                continue;
            }
            let to_layer = layer_of(to_top).unwrap_or_else(|| panic!("module {to_top} has no layer"));
            if to_layer >= from_layer {
                upward.push(format!("{} -> {}", from.join("/"), to.join("/")));
            }
        }
    }
    // The graph was read: the run loop's files import each other's rows (a parser that found
    // nothing would pass every layer check).
    assert!(
        graph[&vec!["launch".to_owned(), "phase".to_owned()]].contains(&vec!["launch".into(), "rows".into()])
    );
    assert!(upward.is_empty(), "imports up or across the layers:\n{}", upward.join("\n"));
}

#[test]
fn analytic_no_two_files_import_each_other_around_a_circle() {
    let graph = import_graph();
    // Depth-first search for a back edge; the circle is reported whole.
    fn visit(
        node: &Vec<String>,
        graph: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        stack: &mut Vec<Vec<String>>,
        done: &mut BTreeSet<Vec<String>>,
        circles: &mut Vec<String>,
    ) {
        if let Some(at) = stack.iter().position(|n| n == node) {
            let circle: Vec<String> = stack[at..].iter().chain([node]).map(|n| n.join("/")).collect();
            circles.push(circle.join(" -> "));
            return;
        }
        if !done.insert(node.clone()) {
            return;
        }
        stack.push(node.clone());
        for next in graph.get(node).into_iter().flatten() {
            visit(next, graph, stack, done, circles);
        }
        stack.pop();
    }
    let (mut done, mut circles) = (BTreeSet::new(), Vec::new());
    for node in graph.keys() {
        visit(node, &graph, &mut Vec::new(), &mut done, &mut circles);
    }
    assert!(graph.len() > 80, "only {} files read", graph.len());
    assert!(circles.is_empty(), "import circles:\n{}", circles.join("\n"));
}

#[test]
fn analytic_the_reader_finds_the_imports_it_is_shown() {
    let code =
        "use crate::{launch::{rows::A, B}, scenario::C};\nuse super::{rows::X, error::RunError, Item};\n\
                let x = $crate::models::f(); use super::super::output::Y;";
    let crate_paths = paths_after(code, "crate::");
    let tops: BTreeSet<&str> = crate_paths.iter().map(|p| p[0].as_str()).collect();
    assert_eq!(tops, BTreeSet::from(["launch", "models", "scenario"]), "{crate_paths:?}");
    assert!(crate_paths.contains(&vec!["launch".into(), "rows".into(), "A".into()]), "{crate_paths:?}");
    let super_paths = paths_after(code, "super::");
    let firsts: BTreeSet<&str> = super_paths.iter().map(|p| p[0].as_str()).collect();
    assert_eq!(firsts, BTreeSet::from(["Item", "error", "rows", "super"]), "{super_paths:?}");
    // Resolved against the crate's modules: the longest prefix that is one.
    let modules: BTreeSet<Vec<String>> =
        [vec!["launch".to_owned()], vec!["launch".to_owned(), "rows".to_owned()]].into_iter().collect();
    let rows = vec!["launch".to_owned(), "rows".to_owned(), "A".to_owned()];
    assert_eq!(module_of(&[], &rows, &modules), ["launch", "rows"]);
    let facade = vec!["launch".to_owned(), "Simulation".to_owned()];
    assert_eq!(module_of(&[], &facade, &modules), ["launch"]);
}
