//! Golden diagnostics of broken sketches: every `tests/sketch/*.ekonte` with
//! an `// Expect:` line is checked and its diagnostics rendered without
//! colour at 80 columns; the result must equal `NAME.stderr` beside it
//! (`UPDATE_GOLDEN=1` rewrites them). The listed codes, and only they, must
//! be reported, and labels in the SVG must show the SVG's text.

use ekonte::check;
use ekonte::diag;
use std::collections::BTreeSet;
use std::fs;
use std::path::PathBuf;

fn cases() -> Vec<(PathBuf, BTreeSet<String>)> {
    let mut out: Vec<(PathBuf, BTreeSet<String>)> = fs::read_dir("tests/sketch")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ekonte"))
        .filter_map(|p| {
            let text = fs::read_to_string(&p).unwrap();
            let codes: BTreeSet<String> = text
                .lines()
                .filter_map(|l| l.trim().strip_prefix("// Expect:"))
                .flat_map(|r| {
                    r.split_whitespace()
                        .filter(|w| w.len() == 5 && w.starts_with(['E', 'W']))
                })
                .map(str::to_string)
                .collect();
            (!codes.is_empty()).then_some((p, codes))
        })
        .collect();
    out.sort();
    out
}

#[test]
fn golden_sketch_diagnostics() {
    let update = std::env::var_os("UPDATE_GOLDEN").is_some();
    let cases = cases();
    assert!(cases.len() >= 5, "the cases are missing");
    let mut failures = Vec::new();
    for (path, expected) in cases {
        let checked = check::check_file(&path);
        let diags = checked.diagnostics();
        let found: BTreeSet<String> = diags.iter().map(|d| d.code.to_string()).collect();
        if found != expected {
            failures.push(format!(
                "{}: expected {expected:?}, found {found:?}",
                path.display()
            ));
        }
        let svg_labels = diags
            .iter()
            .flat_map(|d| &d.labels)
            .filter(|l| {
                checked
                    .sources
                    .get(l.span.file)
                    .path
                    .extension()
                    .is_some_and(|e| e == "svg")
            })
            .count();
        if svg_labels == 0 && !path.ends_with("no_group.ekonte") {
            failures.push(format!("{}: no label points into the SVG", path.display()));
        }
        let rendered = diag::render(&checked.sources, diags, false, 80);
        let golden = path.with_extension("stderr");
        if update {
            fs::write(&golden, &rendered).unwrap();
        } else if fs::read_to_string(&golden).ok().as_deref() != Some(rendered.as_str()) {
            failures.push(format!(
                "{} differs from {}:\n{rendered}",
                path.display(),
                golden.display()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
