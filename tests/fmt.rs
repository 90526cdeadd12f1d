//! The formatter keeps meaning and is idempotent: on the examples, on the
//! stdlib, and on layout variations of them generated at random.

use ekonte::check::check_text;
use ekonte::source::FileId;
use proptest::prelude::*;
use std::path::{Path, PathBuf};

/// Every storyboard in `examples/` and `stdlib/`, with its text.
fn corpus() -> Vec<(PathBuf, String)> {
    let mut out = Vec::new();
    for dir in ["examples", "examples/shared", "stdlib"] {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "ekonte"))
            .collect();
        paths.sort();
        for p in paths {
            let text = std::fs::read_to_string(&p).unwrap();
            out.push((p, text));
        }
    }
    out
}

fn format(text: &str) -> String {
    ekonte::fmt::format_source(FileId(0), text).unwrap_or_else(|d| panic!("does not format: {d:?}"))
}

/// The Board as JSON without spans: what a storyboard means.
fn meaning(path: &Path, text: &str) -> serde_json::Value {
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                m.remove("span");
                m.values_mut().for_each(strip);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    let checked = check_text(path, text);
    let board = checked
        .result
        .unwrap_or_else(|d| panic!("{} does not check: {d:?}", path.display()));
    let mut v = serde_json::to_value(&board.value).unwrap();
    strip(&mut v);
    v
}

#[test]
fn examples_and_stdlib_are_formatted() {
    for (path, text) in corpus() {
        assert_eq!(
            format(&text),
            text,
            "{} is not in canonical layout",
            path.display()
        );
    }
}

#[test]
fn formatting_keeps_the_board() {
    for (path, text) in corpus()
        .into_iter()
        .filter(|(p, _)| p.starts_with("examples/") && !p.starts_with("examples/shared"))
    {
        // No indentation, no spaces after commas (outside of strings).
        let squashed: String = text
            .lines()
            .map(|l| {
                let l = l.trim_start();
                if l.contains('"') || l.contains("//") {
                    l.to_string()
                } else {
                    l.replace(", ", ",")
                }
            })
            .map(|l| l + "\n")
            .collect();
        assert_eq!(format(&squashed), text, "{}", path.display());
        assert_eq!(
            meaning(&path, &squashed),
            meaning(&path, &text),
            "{}",
            path.display()
        );
    }
}

/// Applies layout changes that must not change meaning: more spaces or tabs
/// where there is a space, indentation, trailing blanks, more empty lines
/// where there is one.
fn vary_layout(text: &str, choices: &[u8]) -> String {
    let mut out = String::with_capacity(text.len() * 2);
    let mut k = 0;
    let mut next = || {
        let c = choices[k % choices.len()];
        k += 1;
        c
    };
    let mut in_string = false;
    let mut in_comment = false;
    let mut prev = '\n';
    for ch in text.chars() {
        match ch {
            '"' if !in_comment && prev != '\\' => in_string = !in_string,
            '/' if !in_string && prev == '/' => in_comment = true,
            '\n' => {
                in_comment = false;
                if next() % 3 == 0 {
                    out.push_str(" \t");
                }
            }
            _ => {}
        }
        let free = !in_string && !in_comment;
        if free && ch == ' ' && next() % 2 == 0 {
            out.push_str(if next() % 2 == 0 { "  \t" } else { "   " });
        } else if ch == '\n' && prev == '\n' && next() % 2 == 0 {
            out.push('\n');
        }
        out.push(ch);
        if ch == '\n' && next() % 4 == 0 {
            out.push_str("    ");
        }
        prev = ch;
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn layout_does_not_matter(which in 0usize..64, choices in proptest::collection::vec(any::<u8>(), 1..64)) {
        let corpus: Vec<(PathBuf, String)> = corpus().into_iter().filter(|(p, _)| !p.starts_with("examples/shared")).collect();
        let (path, text) = &corpus[which % corpus.len()];
        let varied = vary_layout(text, &choices);
        let formatted = format(&varied);
        prop_assert_eq!(&formatted, text);
        prop_assert_eq!(format(&formatted), formatted.clone());
        if path.starts_with("examples") {
            prop_assert_eq!(meaning(path, &varied), meaning(path, text));
        }
    }
}

#[test]
fn a_canvas_is_written_width_x_height() {
    let text = "canvas 640 x 480px\n\npanel 1s {\n  canvas 1280×720\n}\n";
    let once = format(text);
    assert_eq!(once, "canvas 640x480\n\npanel 1s {\n  canvas 1280x720\n}\n");
    assert_eq!(format(&once), once);
}

#[test]
fn camera_framing_and_moves_round_trip() {
    let text = "cast {\n  aki: humanoid(height: 1.62m)\n  ren: humanoid(height: 1.8m)\n}\n\n\
        panel 3s {\n  camera medium three-quarter on aki, ren locked\n  aki at (-1m, 0m)\n  ren at (1m, 0m)\n\
        \x20 camera pushes in to close-up over 1s from 0.5s ease-in\n  camera pans left 30deg linear\n\
        \x20 camera tilts -5deg over 1s\n  camera dollies to (0m, 1.6m, 4m) over 2s\n  camera dollies out 1m\n\
        \x20 camera trucks right 1m ease-out\n  camera cranes up 0.5m\n  camera zooms in to 85mm from 1s\n\
        \x20 camera orbits 90deg over 3s ease-in-out\n}\n\n\
        panel 1s {\n  camera full side on aki panning\n}\n";
    let once = format(text);
    assert_eq!(once, text, "already canonical");
    let path = Path::new("moves.ekonte");
    let checked = ekonte::check::check_text(path, text);
    let board = checked.result.unwrap_or_else(|d| panic!("{d:?}")).value;
    assert_eq!(board.panels[0].moves.len(), 9);
    assert_eq!(meaning(path, &once), meaning(path, text));
}
