//! WebVTT output against a golden file checked by hand: cue times (a
//! panel's time shared among its lines), voice spans, escaping.

mod emit_common;

use emit_common::{build, scratch};
use std::path::Path;

#[test]
fn subtitles_match_the_golden_file() {
    let golden_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/emit_golden");
    let dir = scratch("emit_vtt");
    let out = dir.join("subtitles.vtt");
    build(
        &golden_dir.join("subtitles.ekonte"),
        &[
            "-o",
            dir.join("s.glb").to_str().unwrap(),
            "--vtt",
            out.to_str().unwrap(),
        ],
    );
    let got = std::fs::read_to_string(&out).unwrap();
    let want = std::fs::read_to_string(golden_dir.join("subtitles.vtt")).unwrap();
    assert_eq!(got, want);
}

#[test]
fn a_storyboard_without_dialogue_gives_an_empty_track() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/walk-styles.ekonte");
    let board = emit_common::board(&file);
    assert_eq!(ekonte::emit::vtt::vtt(&board), "WEBVTT\n");
}
