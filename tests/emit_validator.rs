//! Every example (and the edge cases of `tests/emit_golden`) built to `.glb`
//! and to `.gltf` + `.bin` passes the Khronos glTF-Validator with no errors,
//! warnings or infos.
//!
//! The validator runs under node from the npm prefix in
//! `EKONTE_GLTF_VALIDATOR_DIR` (default `target/node`, where `.ci/run`
//! installs it). When node or the package is missing the test skips with a
//! message, unless `EKONTE_REQUIRE_VALIDATOR=1` (set by `.ci/run`), when it
//! fails.

mod emit_common;

use emit_common::{build, edge_cases, examples, scratch, stem};
use std::path::PathBuf;
use std::process::Command;

fn validator_dir() -> PathBuf {
    std::env::var_os("EKONTE_GLTF_VALIDATOR_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/node"))
}

fn required() -> bool {
    std::env::var("EKONTE_REQUIRE_VALIDATOR").is_ok_and(|v| v == "1")
}

/// Skips (or fails, when the validator is required) with `why`.
fn absent(why: &str) {
    assert!(!required(), "EKONTE_REQUIRE_VALIDATOR=1 but {why}");
    eprintln!("skipping the glTF-Validator test: {why} (npm install --no-save --prefix target/node gltf-validator)");
}

#[test]
fn every_example_passes_the_khronos_validator() {
    let dir = scratch("emit_validator");
    let mut files = Vec::new();
    for file in examples().into_iter().chain(edge_cases()) {
        for ext in ["glb", "gltf"] {
            let out = dir.join(format!("{}.{ext}", stem(&file)));
            build(&file, &["-o", out.to_str().unwrap()]);
            files.push(out);
        }
    }
    let script = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/validate_gltf.mjs");
    let run = Command::new("node")
        .arg(&script)
        .arg(validator_dir())
        .args(&files)
        .output();
    let out = match run {
        Ok(out) => out,
        Err(e) => return absent(&format!("node cannot be run ({e})")),
    };
    if out.status.code() == Some(3) {
        return absent(&format!(
            "gltf-validator is not installed under {}",
            validator_dir().display()
        ));
    }
    assert!(
        out.status.success(),
        "validator failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let reports: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(reports.len(), files.len(), "one report per file:\n{text}");
    for r in &reports {
        eprintln!(
            "{}: {} errors, {} warnings, {} infos, {} hints",
            r["file"], r["errors"], r["warnings"], r["infos"], r["hints"]
        );
        for key in ["errors", "warnings", "infos"] {
            assert_eq!(r[key], 0, "{}: {key}: {}", r["file"], r["messages"]);
        }
    }
}
