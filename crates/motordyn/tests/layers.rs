//! The library's module graph flows one way: config → solve → model → analysis → run → output and
//! plot → measured → sweep → study. Every `crate::` path in a module must point to a module of a
//! lower layer, or of its own layer without a cycle; `scripts/check-layers.sh` runs this test.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The layers, lowest first. A module may use modules of lower layers, and modules of its own
/// layer as long as no cycle forms.
const LAYERS: &[&[&str]] = &[
    &["error", "progress"],
    &["config"],
    &["solve"],
    &["model"],
    &["analysis"],
    &["run", "modal", "transient", "dynamics"],
    &["output", "plot"],
    &["measured"],
    &["sweep", "convergence"],
    &["study"],
    &["reference"],
];

fn layer_of(top: &str) -> usize {
    LAYERS
        .iter()
        .position(|l| l.contains(&top))
        .unwrap_or_else(|| panic!("module `{top}` is in no layer of tests/layers.rs"))
}

/// Module path of a source file: `model/bearing.rs` → `model::bearing`, `study/mod.rs` → `study`.
fn module_of(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if parts.last().map(String::as_str) == Some("mod") {
        parts.pop();
    }
    parts.join("::")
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

/// The modules that `text` names through `crate::` or `super::` paths, resolved to the longest
/// known module path.
fn references(module: &str, text: &str, known: &BTreeSet<String>) -> BTreeSet<String> {
    let mut found = BTreeSet::new();
    let parent: Vec<&str> = module.split("::").collect();
    for (prefix, base) in [
        ("crate::", Vec::new()),
        ("super::", parent[..parent.len().saturating_sub(1)].to_vec()),
    ] {
        let mut rest = text;
        while let Some(i) = rest.find(prefix) {
            let before = rest[..i].chars().last();
            rest = &rest[i + prefix.len()..];
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
                continue;
            }
            let path: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
                .collect();
            let mut segments: Vec<String> = base.iter().map(|s| s.to_string()).collect();
            segments.extend(
                path.split("::")
                    .filter(|s| !s.is_empty())
                    .map(str::to_string),
            );
            // The longest prefix of the path that is a module.
            for n in (1..=segments.len()).rev() {
                let candidate = segments[..n].join("::");
                if known.contains(&candidate) {
                    found.insert(candidate);
                    break;
                }
            }
        }
    }
    found.remove(module);
    found
}

/// A cycle in `graph`, if there is one, as the list of its modules.
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(node.to_string(), 1);
        stack.push(node.to_string());
        for next in graph.get(node).into_iter().flatten() {
            match state.get(next.as_str()).copied().unwrap_or(0) {
                1 => {
                    let start = stack.iter().position(|s| s == next).unwrap();
                    let mut cycle = stack[start..].to_vec();
                    cycle.push(next.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(next, graph, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(node.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for node in graph.keys() {
        if state.get(node.as_str()).copied().unwrap_or(0) == 0 {
            if let Some(c) = visit(node, graph, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn imports_flow_down_the_layers_without_cycles() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let modules: BTreeMap<String, String> = files
        .iter()
        .filter(|f| !f.ends_with("lib.rs"))
        .map(|f| (module_of(&src, f), std::fs::read_to_string(f).unwrap()))
        .collect();
    let known: BTreeSet<String> = modules.keys().cloned().collect();
    assert!(known.len() > 20, "{known:?}");

    let mut problems = Vec::new();
    let mut top_graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut sibling_graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (module, text) in &modules {
        if text.contains("crate::{") {
            problems.push(format!(
                "{module}: `use crate::{{…}}` hides the modules it uses; use one line per module"
            ));
        }
        // A root re-export (`crate::RunResult`) would hide its module from this check.
        for (i, _) in text.match_indices("crate::") {
            let next = text[i + "crate::".len()..].chars().next();
            if next.is_some_and(char::is_uppercase) {
                let line = text[..i].lines().count();
                problems.push(format!(
                    "{module}, line {line}: a `crate::` path through a root re-export; name the module"
                ));
            }
        }
        let top = module.split("::").next().unwrap();
        for used in references(module, text, &known) {
            let used_top = used.split("::").next().unwrap();
            if used_top != top {
                if layer_of(used_top) > layer_of(top) {
                    problems.push(format!("{module} uses {used}: an upward arrow"));
                }
                top_graph
                    .entry(top.into())
                    .or_default()
                    .insert(used_top.into());
            } else {
                // Inside one folder: siblings must not form a cycle (the folder's own mod.rs,
                // which declares and re-exports them, is left out).
                let own_parent = module.rsplit_once("::").map(|(p, _)| p);
                let used_parent = used.rsplit_once("::").map(|(p, _)| p);
                if own_parent.is_some() && own_parent == used_parent {
                    sibling_graph
                        .entry(module.clone())
                        .or_default()
                        .insert(used);
                }
            }
        }
    }
    if let Some(cycle) = find_cycle(&top_graph) {
        problems.push(format!("a cycle between modules: {}", cycle.join(" → ")));
    }
    if let Some(cycle) = find_cycle(&sibling_graph) {
        problems.push(format!("a cycle inside a folder: {}", cycle.join(" → ")));
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_check_sees_an_upward_arrow_and_a_cycle() {
    let known: BTreeSet<String> = ["config", "model", "model::bearing", "study", "study::plots"]
        .map(String::from)
        .into();
    let refs = references(
        "model::bearing",
        "use crate::study::plots::x; super::x",
        &known,
    );
    assert!(
        refs.contains("study::plots") && refs.contains("model"),
        "{refs:?}"
    );
    assert!(layer_of("study") > layer_of("model"));
    let graph: BTreeMap<String, BTreeSet<String>> = [
        ("a".to_string(), BTreeSet::from(["b".to_string()])),
        ("b".to_string(), BTreeSet::from(["a".to_string()])),
    ]
    .into();
    assert!(find_cycle(&graph).is_some());
}
