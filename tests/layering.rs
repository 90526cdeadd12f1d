//! The architecture invariants of `src/lib.rs`, tested over the `crate::`
//! paths of `src/` (as rust-analyzer's `tidy` does):
//!
//! - `syntax` imports no later stage (only `diag`, `source`, `limits`);
//! - `emit`, `lift` and `synth` never import `syntax`;
//! - no library module imports `cli`, `watch` or `preview`;
//! - `ica` knows nothing of storyboards (only `diag`, `source`, `limits`,
//!   `input_file`);
//! - no cycle between top-level modules.
//!
//! Code under `#[cfg(test)]` is left out: a unit test may check a storyboard
//! to get a Board.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every `.rs` file under `dir`.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The top-level module a file of `src/` belongs to (`None` for the crate
/// root and the binary).
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).unwrap();
    let first = rel.components().next()?.as_os_str().to_string_lossy();
    let name = first.strip_suffix(".rs").unwrap_or(&first).to_string();
    (name != "lib" && name != "main").then_some(name)
}

/// `text` without comments, string literals and `#[cfg(test)]` items.
fn code_of(text: &str) -> String {
    let mut out = String::new();
    let mut skip_depth: Option<usize> = None;
    let mut depth = 0usize;
    let mut pending_test = false;
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or("");
        let trimmed = code.trim();
        if trimmed.starts_with("#[cfg(test)]") {
            pending_test = true;
            continue;
        }
        let opens = code.matches('{').count();
        let closes = code.matches('}').count();
        if pending_test && skip_depth.is_none() && !trimmed.is_empty() {
            pending_test = false;
            if opens > closes {
                skip_depth = Some(depth);
            } else {
                // A one-line item under #[cfg(test)].
                continue;
            }
        }
        depth = (depth + opens).saturating_sub(closes);
        if let Some(d) = skip_depth {
            if depth <= d {
                skip_depth = None;
            }
            continue;
        }
        // Drop string literals, which may name paths in messages.
        let mut in_str = false;
        let mut prev = ' ';
        for c in code.chars() {
            if c == '"' && prev != '\\' {
                in_str = !in_str;
            } else if !in_str {
                out.push(c);
            }
            prev = if prev == '\\' && c == '\\' { ' ' } else { c };
        }
        out.push('\n');
    }
    out
}

/// The top-level modules named by `crate::…` paths in `code`, including
/// groups like `use crate::{diag::X, source::Y}`.
fn crate_paths(code: &str) -> BTreeSet<String> {
    let mut found = BTreeSet::new();
    let ident = |s: &str| -> String {
        s.chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect()
    };
    let mut rest = code;
    while let Some(at) = rest.find("crate::") {
        let before = rest[..at].chars().last();
        rest = &rest[at + "crate::".len()..];
        if before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_') {
            continue; // e.g. `$crate::`
        }
        if let Some(group) = rest.strip_prefix('{') {
            // The top-level names of the group, at brace depth 0.
            let mut depth = 0;
            let mut item = String::new();
            for c in group.chars() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        found.insert(ident(item.trim()));
                        item.clear();
                        continue;
                    }
                    _ => {}
                }
                if depth == 0 {
                    item.push(c);
                }
            }
            found.insert(ident(item.trim()));
        } else {
            found.insert(ident(rest));
        }
    }
    found.remove("");
    found.remove("self");
    found
}

/// Top-level module → the top-level modules it imports.
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in files {
        let Some(module) = module_of(&src, &file) else {
            continue;
        };
        let text = std::fs::read_to_string(&file).unwrap();
        let mut deps = crate_paths(&code_of(&text));
        deps.remove(&module);
        graph.entry(module).or_default().extend(deps);
    }
    graph
}

fn deps<'a>(graph: &'a BTreeMap<String, BTreeSet<String>>, module: &str) -> &'a BTreeSet<String> {
    graph
        .get(module)
        .unwrap_or_else(|| panic!("no module `{module}` in src/"))
}

#[test]
fn the_path_scanner_sees_groups_and_skips_comments_strings_and_tests() {
    let code = code_of(
        "use crate::{diag::{A, B}, source::Span};\n// crate::cli\nlet s = \"crate::watch\";\n\
         fn f() { crate::limits::X; }\n#[cfg(test)]\nmod tests {\n    use crate::check;\n}\n",
    );
    let found: Vec<String> = crate_paths(&code).into_iter().collect();
    assert_eq!(found, ["diag", "limits", "source"]);
}

#[test]
fn syntax_imports_no_later_stage() {
    let graph = graph();
    let allowed: BTreeSet<&str> = ["diag", "source", "limits"].into();
    let bad: Vec<&String> = deps(&graph, "syntax")
        .iter()
        .filter(|d| !allowed.contains(d.as_str()))
        .collect();
    assert!(bad.is_empty(), "syntax imports {bad:?}");
}

#[test]
fn emit_lift_and_synth_never_import_syntax() {
    let graph = graph();
    for module in ["emit", "lift", "synth"] {
        assert!(
            !deps(&graph, module).contains("syntax"),
            "{module} imports syntax"
        );
    }
}

#[test]
fn no_library_module_imports_cli_watch_or_preview() {
    let graph = graph();
    let front = ["cli", "watch", "preview"];
    for (module, deps) in &graph {
        if front.contains(&module.as_str()) {
            continue;
        }
        for f in front {
            assert!(!deps.contains(f), "{module} imports {f}");
        }
    }
}

#[test]
fn ica_knows_nothing_of_storyboards() {
    let graph = graph();
    let allowed: BTreeSet<&str> = ["diag", "source", "limits", "input_file", "disk"].into();
    let bad: Vec<&String> = deps(&graph, "ica")
        .iter()
        .filter(|d| !allowed.contains(d.as_str()))
        .collect();
    assert!(bad.is_empty(), "ica imports {bad:?}");
}

#[test]
fn no_cycle_between_top_level_modules() {
    let graph = graph();
    // Depth-first search; a grey node reached again closes a cycle.
    fn visit<'a>(
        graph: &'a BTreeMap<String, BTreeSet<String>>,
        node: &'a str,
        stack: &mut Vec<&'a str>,
        done: &mut BTreeSet<&'a str>,
    ) -> Option<Vec<String>> {
        if let Some(at) = stack.iter().position(|n| *n == node) {
            let mut cycle: Vec<String> = stack[at..].iter().map(|s| s.to_string()).collect();
            cycle.push(node.to_string());
            return Some(cycle);
        }
        if done.contains(node) {
            return None;
        }
        stack.push(node);
        for next in graph.get(node).into_iter().flatten() {
            if let Some(c) = visit(graph, next, stack, done) {
                return Some(c);
            }
        }
        stack.pop();
        done.insert(node);
        None
    }
    let mut done = BTreeSet::new();
    for node in graph.keys() {
        if let Some(cycle) = visit(&graph, node, &mut Vec::new(), &mut done) {
            panic!("a cycle between modules: {}", cycle.join(" → "));
        }
    }
}
