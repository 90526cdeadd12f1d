//! `ekonte build` writes nothing when compilation fails or the output is
//! unusable, keeps `--emit board`, and replaces outputs atomically.

mod emit_common;

use emit_common::{ekonte, scratch};
use std::ffi::OsStr;

#[test]
fn nothing_is_written_when_the_storyboard_has_errors() {
    let dir = scratch("emit_cli_errors");
    let file = dir.join("bad.ekonte");
    std::fs::write(
        &file,
        "cast {\n  a: humanoid(height: 1.7m)\n}\npanel 1s {\n  b walks to (1m, 0m)\n  say a \"hi\"\n}\n",
    )
    .unwrap();
    let out = ekonte(&[
        OsStr::new("build"),
        file.as_os_str(),
        OsStr::new("--bvh"),
        dir.join("bad.bvh").as_os_str(),
        OsStr::new("--vtt"),
        dir.join("bad.vtt").as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, vec![OsStr::new("bad.ekonte").to_owned()]);
}

#[test]
fn an_output_that_is_not_gltf_is_a_usage_error() {
    let dir = scratch("emit_cli_usage");
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/walk.ekonte");
    let out = ekonte(&[
        OsStr::new("build"),
        file.as_os_str(),
        OsStr::new("-o"),
        dir.join("walk.txt").as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains(".glb"));
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
}

#[test]
fn emit_board_still_writes_the_board_and_outputs_are_replaced() {
    let dir = scratch("emit_cli_board");
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/walk.ekonte");
    let json = dir.join("walk.json");
    std::fs::write(&json, "stale").unwrap();
    let out = ekonte(&[
        OsStr::new("build"),
        file.as_os_str(),
        OsStr::new("--emit"),
        OsStr::new("board"),
        OsStr::new("-o"),
        json.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let board: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(board["fps"], 30);
    // Only the output itself is left: no temporary file beside it.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
}
