//! Golden diagnostic tests.
//!
//! Every `tests/diagnostics/*.ekonte` is checked with [`check::check_file`]
//! and its diagnostics rendered without colour at 80 columns; the result must
//! equal `tests/diagnostics/NAME.stderr`. Run with `UPDATE_GOLDEN=1` to
//! rewrite the golden files instead.
//!
//! Each case states what it shows in `// Expect:` comment lines listing
//! codes, e.g. `// Expect: E0202 unknown limb`. Every listed code must be
//! reported, and no code that is not listed may be. Files in subfolders (such
//! as `include/`) are helpers for the cases, not cases themselves.

use ekonte::check;
use ekonte::diag::{self, Diagnostic};
use ekonte::source::SourceMap;
use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

/// Where the cases live, relative to the crate root (the working directory
/// of `cargo test`), so rendered paths are the same on every machine.
const CASES: &str = "tests/diagnostics";

/// The issue asks for at least 25 distinct codes; we cover more.
const MIN_DISTINCT_CODES: usize = 30;

/// The cases, sorted by name.
fn cases() -> Vec<PathBuf> {
    let mut cases: Vec<PathBuf> = fs::read_dir(CASES)
        .expect("tests/diagnostics exists")
        .map(|e| e.expect("readable directory entry").path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|e| e == "ekonte"))
        .collect();
    cases.sort();
    cases
}

/// Whether a word looks like a diagnostic code (`E0202`, `W0101`).
fn is_code(word: &str) -> bool {
    let mut chars = word.chars();
    matches!(chars.next(), Some('E' | 'W')) && word.len() == 5 && chars.all(|c| c.is_ascii_digit())
}

/// The codes named in the case's `// Expect:` lines (read as bytes, so a case
/// that is deliberately not UTF-8 still states its expectation).
fn expected_codes(bytes: &[u8]) -> BTreeSet<String> {
    String::from_utf8_lossy(bytes)
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix("// Expect:"))
        .flat_map(|rest| rest.split_whitespace().filter(|w| is_code(w)))
        .map(str::to_string)
        .collect()
}

/// Problems with the spans of the diagnostics, which must lie in their file.
fn span_problems(sources: &SourceMap, diags: &[Diagnostic]) -> Vec<String> {
    let files = sources.files().count() as u32;
    let mut problems = Vec::new();
    for d in diags {
        for l in &d.labels {
            if l.span.file.0 >= files {
                problems.push(format!(
                    "{}: label in unknown file {:?}",
                    d.code, l.span.file
                ));
                continue;
            }
            let text = &sources.get(l.span.file).text;
            let (s, e) = (l.span.start as usize, l.span.end as usize);
            if s > e || e > text.len() || !text.is_char_boundary(s) || !text.is_char_boundary(e) {
                problems.push(format!("{}: span {s}..{e} outside its file", d.code));
            }
        }
    }
    problems
}

/// Checks one case; returns a description of each way it failed.
fn run_case(path: &Path, update: bool) -> Vec<String> {
    let mut failures = Vec::new();
    let bytes = fs::read(path).expect("case is readable");
    let expected = expected_codes(&bytes);
    if expected.is_empty() {
        failures.push("no `// Expect:` line naming a code".to_string());
    }
    let checked = check::check_file(path);
    let diags = checked.diagnostics();
    let found: BTreeSet<String> = diags.iter().map(|d| d.code.to_string()).collect();
    for code in expected.difference(&found) {
        failures.push(format!("expected {code}, which was not reported"));
    }
    for code in found.difference(&expected) {
        failures.push(format!("{code} was reported but is not in `// Expect:`"));
    }
    failures.extend(span_problems(&checked.sources, diags));
    for d in diags {
        if d.labels.is_empty() {
            failures.push(format!("{} has no label pointing into a file", d.code));
        }
    }

    let rendered = diag::render(&checked.sources, diags, false, 80);
    if rendered.contains(env!("CARGO_MANIFEST_DIR")) {
        failures.push("rendered output holds an absolute path".to_string());
    }
    let golden = path.with_extension("stderr");
    if update {
        fs::write(&golden, &rendered).expect("golden file is writable");
    } else {
        match fs::read_to_string(&golden) {
            Ok(want) if want == rendered => {}
            Ok(want) => failures.push(format!(
                "output differs from {}\n{}",
                golden.display(),
                line_diff(&want, &rendered)
            )),
            Err(_) => failures.push(format!(
                "missing {} (run with UPDATE_GOLDEN=1); output was:\n{rendered}",
                golden.display()
            )),
        }
    }
    failures
}

/// A minimal line diff: the lines that differ, `-` wanted, `+` got.
fn line_diff(want: &str, got: &str) -> String {
    let (w, g): (Vec<&str>, Vec<&str>) = (want.lines().collect(), got.lines().collect());
    let mut out = String::new();
    for i in 0..w.len().max(g.len()) {
        let (a, b) = (w.get(i), g.get(i));
        if a != b {
            if let Some(a) = a {
                out.push_str(&format!("{:>4} - {a}\n", i + 1));
            }
            if let Some(b) = b {
                out.push_str(&format!("{:>4} + {b}\n", i + 1));
            }
        }
    }
    out
}

#[test]
fn golden_diagnostics() {
    let update = std::env::var_os("UPDATE_GOLDEN").is_some();
    let cases = cases();
    assert!(!cases.is_empty(), "no cases in {CASES}");
    let mut report = String::new();
    let mut covered = BTreeSet::new();
    for path in &cases {
        covered.extend(expected_codes(&fs::read(path).expect("case is readable")));
        let failures = run_case(path, update);
        if !failures.is_empty() {
            report.push_str(&format!("\n== {}\n", path.display()));
            for f in failures {
                report.push_str(&format!("  {f}\n"));
            }
        }
    }
    assert!(report.is_empty(), "golden diagnostic cases failed:{report}");
    assert!(
        covered.len() >= MIN_DISTINCT_CODES,
        "only {} distinct codes covered ({covered:?}), want at least {MIN_DISTINCT_CODES}",
        covered.len()
    );
}

/// Every golden file belongs to a case, so a renamed case leaves nothing stale.
#[test]
fn no_orphan_goldens() {
    for entry in fs::read_dir(CASES).expect("tests/diagnostics exists") {
        let path = entry.expect("readable directory entry").path();
        if path.extension().is_some_and(|e| e == "stderr") {
            assert!(
                path.with_extension("ekonte").is_file(),
                "{} has no case beside it",
                path.display()
            );
        }
    }
}
