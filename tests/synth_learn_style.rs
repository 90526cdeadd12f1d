//! `ekonte library learn-style` on the Bandai Namco walks: the printed style
//! is storyboard text, and applied to the normal walk it comes closer to the
//! tired walk than the unedited normal walk.

mod common;

use std::process::Command;

#[test]
fn learned_tired_style_brings_the_normal_walk_closer() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = data.join("bandai-1");
    let dir = dir.as_path();
    let out = Command::new(env!("CARGO_BIN_EXE_ekonte"))
        .args(["library", "learn-style"])
        .arg(dir)
        .args(["--to", "tired", "--content", "walk", "--check", "walk"])
        .output()
        .expect("run ekonte");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.starts_with("style tired {\n  ic "), "{text}");
    assert!(
        text.contains(" gain ") && text.contains(" offset "),
        "{text}"
    );
    let check = text.lines().last().unwrap_or_default();
    assert!(check.contains("(closer)"), "{check}");
}

/// Learned without the walks (`--holdout`), a style still brings the
/// normal walk closer to the styled walk for at least three of six styles.
#[test]
fn held_out_styles_bring_the_normal_walk_closer() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = data.join("bandai-1");
    let styles = ["tired", "old", "happy", "proud", "sad", "childish"];
    let closer: Vec<&str> = styles
        .iter()
        .copied()
        .filter(|style| {
            let out = Command::new(env!("CARGO_BIN_EXE_ekonte"))
                .args(["library", "learn-style"])
                .arg(&dir)
                .args(["--to", style, "--check", "walk", "--holdout"])
                .output()
                .expect("run ekonte");
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            let text = String::from_utf8_lossy(&out.stdout);
            let check = text.lines().last().unwrap_or_default().to_string();
            eprintln!("{check}");
            check.contains("(closer)")
        })
        .collect();
    assert!(closer.len() >= 3, "closer only for {closer:?}");
}
