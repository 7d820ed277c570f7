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
    &["numerics", "problems", "wrench", "magnetics"],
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

/// The identifiers that follow `prefix` in `code` (`crate::launch::x` -> `launch`), including
/// those inside a brace group (`super::{a::X, Y}` -> `a`, `Y`).
fn names_after(code: &str, prefix: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let ident = |s: &str| s.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect::<String>();
    for (i, _) in code.match_indices(prefix) {
        let before = code[..i].chars().last();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue; // `mycrate::`, `$crate::` counts (a macro's path into this crate)
        }
        let rest = &code[i + prefix.len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let inner = &group[..group.find('}').unwrap_or(group.len())];
            // `a::X` names module `a`; a bare `Item` the module the prefix is (its facade).
            for item in inner.split(',') {
                out.insert(ident(item.trim()));
            }
        } else {
            out.insert(ident(rest));
        }
    }
    out.retain(|s| !s.is_empty() && s != "self");
    out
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
        for top in names_after(&code, "crate::") {
            targets.insert(vec![top]);
        }
        // `super::x` from `a/b.rs` is `a/x` (or `a/mod.rs` itself for an item defined there).
        let parent: Vec<String> = me[..me.len().saturating_sub(1)].to_vec();
        for name in names_after(&code, "super::") {
            let mut sibling = parent.clone();
            sibling.push(name);
            targets.insert(if modules.contains(&sibling) { sibling } else { parent.clone() });
        }
        if is_facade {
            // A facade's own files are re-exported, not imported.
            targets.retain(|t| !(t.len() > me.len() && t.starts_with(&me)));
        }
        targets.retain(|t| *t != me && modules.contains(t));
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
    let code = "use crate::launch::{A, B};\nuse super::{rows::X, error::RunError, Item};\nlet x = $crate::models::f();";
    let crate_names: Vec<String> = names_after(code, "crate::").into_iter().collect();
    assert_eq!(crate_names, ["launch", "models"]);
    let super_names: Vec<String> = names_after(code, "super::").into_iter().collect();
    assert_eq!(super_names, ["Item", "error", "rows"]);
}
