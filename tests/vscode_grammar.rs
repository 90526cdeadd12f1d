//! The VS Code extension's TextMate grammar tokenises every example, the
//! shared files and the stdlib without an unmatched token, in the engine VS
//! Code uses (vscode-textmate on vscode-oniguruma, run by node from
//! `editors/vscode/test/grammar.cjs`). Needs `EKONTE_VSCODE_NODE_MODULES`
//! (the `node_modules` holding both; `.ci/run` installs them and sets
//! `EKONTE_REQUIRE_VSCODE`, so CI fails instead of skipping).

use std::path::{Path, PathBuf};
use std::process::Command;

fn ekonte_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            ekonte_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "ekonte") {
            out.push(path);
        }
    }
}

#[test]
fn the_grammar_matches_every_token_of_the_examples_and_the_stdlib() {
    let Some(modules) = std::env::var_os("EKONTE_VSCODE_NODE_MODULES") else {
        assert!(
            std::env::var_os("EKONTE_REQUIRE_VSCODE").is_none(),
            "EKONTE_REQUIRE_VSCODE is set but EKONTE_VSCODE_NODE_MODULES is not"
        );
        eprintln!("skipped: set EKONTE_VSCODE_NODE_MODULES to a node_modules with vscode-textmate and vscode-oniguruma (.ci/run does)");
        return;
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    ekonte_files(&root.join("examples"), &mut files);
    ekonte_files(&root.join("stdlib"), &mut files);
    files.sort();
    assert!(files.len() >= 8, "{files:?}");
    let out = Command::new("node")
        .arg(root.join("editors/vscode/test/grammar.cjs"))
        .arg(&modules)
        .args(&files)
        .output()
        .expect("node runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains(&format!("{} files", files.len())) && stdout.contains(" 0 unmatched"),
        "{stdout}"
    );
}

#[test]
fn the_grammar_test_fails_on_text_the_grammar_does_not_know() {
    let Some(modules) = std::env::var_os("EKONTE_VSCODE_NODE_MODULES") else {
        eprintln!("skipped: EKONTE_VSCODE_NODE_MODULES is not set");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.ekonte");
    std::fs::write(&bad, "panel \"x\" 2s {\n  aki walks ~\n}\n").unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = Command::new("node")
        .arg(root.join("editors/vscode/test/grammar.cjs"))
        .arg(&modules)
        .arg(&bad)
        .output()
        .expect("node runs");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("unmatched \" ~\""));
}
