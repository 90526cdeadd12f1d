//! Shared helpers of the emit tests: the examples, running the binary, a
//! scratch folder.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Every `examples/*.ekonte`, sorted.
pub fn examples() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ekonte"))
        .collect();
    out.sort();
    assert!(out.len() >= 3, "the examples are there");
    out
}

/// The edge-case storyboards of `tests/emit_golden` besides the examples:
/// unusual cameras, gaps, one-frame panels, no panels at all.
pub fn edge_cases() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/emit_golden");
    vec![dir.join("cameras.ekonte"), dir.join("no_panels.ekonte")]
}

/// A fresh, empty scratch folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `ekonte ARGS…`.
pub fn ekonte(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ekonte"))
        .args(args)
        .output()
        .unwrap()
}

/// Runs `ekonte build FILE EXTRA…` and requires success.
pub fn build(file: &Path, extra: &[&str]) {
    let mut args: Vec<&std::ffi::OsStr> = vec!["build".as_ref(), file.as_os_str()];
    args.extend(extra.iter().map(|s| std::ffi::OsStr::new(*s)));
    let out = ekonte(&args);
    assert!(
        out.status.success(),
        "ekonte build {} {extra:?}: {}",
        file.display(),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The checked Board of a storyboard file.
pub fn board(file: &Path) -> ekonte::board::Board {
    ekonte::check::check_file(file)
        .result
        .unwrap_or_else(|d| panic!("{}: {d:?}", file.display()))
        .value
}

/// The file stem as a `String`.
pub fn stem(file: &Path) -> String {
    file.file_stem().unwrap().to_string_lossy().into_owned()
}
