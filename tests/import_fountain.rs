//! `ekonte import` on the screenplays of `tests/import/`: the syntax
//! guide's elements one by one (`syntax_guide.fountain`) and a short script
//! with every element of Fountain 1.1 (`every_element.fountain`).
//!
//! Each is imported by the command, compared with its golden storyboard
//! (`tests/import/NAME.ekonte`; regenerate with `UPDATE_GOLDEN=1 cargo test
//! --test import_fountain`), passed by `ekonte check`, and its dialogue
//! counted: one `say` per dialogue block with words, in the Board too, and
//! every spoken line (listed here by hand, from reading the script) in one.
//! Bad scripts get their codes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/import")
}

fn ekonte(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ekonte"))
        .args(args)
        .output()
        .unwrap()
}

/// Imports `name.fountain` into a temporary folder, checks it with
/// `ekonte check` and compares it with the golden; returns the storyboard.
fn import_and_check(name: &str) -> String {
    let tmp = tempfile::tempdir().unwrap();
    let script = dir().join(format!("{name}.fountain"));
    let out = tmp.path().join(format!("{name}.ekonte"));
    let o = ekonte(&[
        "import".as_ref(),
        script.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "import {name} failed:\n{stderr}");
    assert!(stderr.contains("wrote "), "{stderr}");
    let text = std::fs::read_to_string(&out).unwrap();
    let o = ekonte(&["check".as_ref(), out.as_os_str()]);
    let check = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success(),
        "check of the import of {name}:\n{check}\n{text}"
    );
    assert!(
        !check.contains("warning"),
        "the import checks clean:\n{check}"
    );
    let o = ekonte(&["fmt".as_ref(), "--check".as_ref(), out.as_os_str()]);
    assert!(o.status.success(), "the import is in the canonical layout");
    let golden = dir().join(format!("{name}.ekonte"));
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&golden, &text).unwrap();
    }
    let want = std::fs::read_to_string(&golden)
        .unwrap_or_else(|_| panic!("no golden {}: run with UPDATE_GOLDEN=1", golden.display()));
    assert_eq!(text, want, "the import of {name} differs from its golden");
    text
}

/// The `say` statements of a storyboard: speaker and text.
fn says(board_text: &str) -> Vec<(String, String)> {
    board_text
        .lines()
        .filter_map(|l| {
            let rest = l.trim().strip_prefix("say ")?;
            let (who, text) = rest.split_once(' ')?;
            Some((
                who.to_string(),
                text.trim_matches('"').replace("\\\"", "\""),
            ))
        })
        .collect()
}

/// How many dialogue lines the Board of `text` holds.
fn board_lines(text: &str) -> usize {
    let checked = ekonte::check::check_text(Path::new("imported.ekonte"), text);
    let board = checked.result.expect("checks").value;
    board.panels.iter().map(|p| p.dialogue.len()).sum()
}

/// Every `phrase` is in exactly one `say`, in order, by `who`.
fn assert_spoken(says: &[(String, String)], lines: &[(&str, &str)]) {
    assert_eq!(
        says.len(),
        lines.len(),
        "one say per dialogue block: {says:#?}"
    );
    for ((who, text), (want_who, phrase)) in says.iter().zip(lines) {
        assert_eq!(who, want_who, "speaker of {text:?}");
        assert!(text.contains(phrase), "{text:?} should hold {phrase:?}");
    }
}

#[test]
fn the_syntax_guide_imports_with_every_dialogue_line() {
    let text = import_and_check("syntax_guide");
    let says = says(&text);
    assert_spoken(
        &says,
        &[
            ("sam", "I'll take the stairs."),
            ("sam", "You take the lift."),
            ("r2d2", "Beep."),
            ("mrs_hale", "A mixed-case name"),
            ("noor", "Wait for me! Please."),
            ("sam", "Left."),
            ("noor", "Right."),
            ("priya", "And the second one, still Priya."),
            (
                "hugo",
                "This is italic, bold, both and underlined, with a *literal* star.",
            ),
        ],
    );
    assert_eq!(board_lines(&text), says.len());
    // The elements that are not dialogue, where the guide puts them.
    for want in [
        "panel \"1 INT. KITCHEN - MORNING\"",
        "panel \"12A EXT. ROOFTOP GARDEN - DUSK\"",
        "panel \"3 I/E. DELIVERY VAN - MOVING\"",
        "panel \"4 inside the dream, everything is blue\"",
        "direction \"...and an ellipsis is not a heading.\"",
        "direction \"Anything that is not another element is action. It can run over several lines, which stay together as one paragraph.\"",
        "direction \"THE CLOCK STRIKES TWELVE.\"",
        "direction \"SUDDENLY the lights go out.",
        "direction \"CUT TO:\"",
        "direction \"DISSOLVE TO BLACK\"",
        "direction \"INTERMISSION\"",
        "direction \"Row, row, row your boat,\"",
        "// NOOR (shouting) (quieter)",
        "// NOOR at the same time as the line before (dual dialogue)",
        "// Note: which song? ask the composer",
        "// Note: A note on two lines.",
        "// # Scene Heading",
        "// = A heading starts with",
        "title \"The Syntax Guide, Element by Element\"",
        "// Author: ekonte's tests",
        "sam: humanoid // SAM",
        "mrs_hale: humanoid // Mrs. Hale",
    ] {
        assert!(text.contains(want), "{want:?} not in:\n{text}");
    }
    for absent in ["NOT EVEN THIS CUE", "or its line", "Nothing in here"] {
        assert!(!text.contains(absent), "boneyard {absent:?} imported");
    }
}

#[test]
fn a_screenplay_with_every_element_imports_with_every_dialogue_line() {
    let text = import_and_check("every_element");
    let says = says(&text);
    assert_spoken(
        &says,
        &[
            ("juno", "Of course. Of course it is."),
            ("theo", "Is that the last one?"),
            ("theo", "Tell me that wasn't the eleven-forty."),
            ("juno", "It was. You missed it by that much. So did I."),
            ("brick", "Hey!"),
            ("steel", "Hey!"),
            (
                "juno",
                "Midnight, and the platform sleeps, the last train gone",
            ),
            ("theo", "You sing?"),
            ("theo", "Which is *never*."),
            ("mcgrath", "the night bus leaves in five minutes."),
            ("theo", "Five more minutes."),
            ("elodie", "Merci d'avoir voyagé avec nous."),
        ],
    );
    assert_eq!(board_lines(&text), says.len());
    for want in [
        "title \"The Last Train\"",
        "// Contact: mia@example.com +1 555 0100",
        "panel \"1 EXT. TRAIN PLATFORM - NIGHT\"",
        "panel \"Close on Theo\"",
        "direction \"Rain. The departure board flickers: CANCELLED. A lone bench under a dripping roof.\"",
        "direction \"BANG. A door slams somewhere below.\"",
        "direction \"CUT TO:\"",
        "direction \"FADE TO:\"",
        "direction \"THE END\"",
        "// THEO (CONT'D)",
        "// McGRATH (V.O.)",
        "// THEO (whispering)",
        "// Note: she knows it by heart",
        "elodie: humanoid // ÉLODIE",
        "// ## The long night",
    ] {
        assert!(text.contains(want), "{want:?} not in:\n{text}");
    }
    assert!(!text.contains("never liked trains"), "boneyard imported");
    // The durations follow the dialogue: the panel with Theo's long line is
    // longer than the floor of 2 s.
    assert!(!text.contains("panel \"Close on Theo\" 2s"), "{text}");
}

#[test]
fn the_output_is_the_default_name_and_is_never_the_script_or_an_existing_file() {
    let tmp = tempfile::tempdir().unwrap();
    let script = tmp.path().join("short.fountain");
    std::fs::write(&script, "INT. ROOM - DAY\n\nANA\nHello.\n").unwrap();
    let o = ekonte(&["import".as_ref(), script.as_os_str()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let board = tmp.path().join("short.ekonte");
    assert!(board.is_file(), "written beside the script");
    // Again: the storyboard exists and may have been edited.
    let o = ekonte(&["import".as_ref(), script.as_os_str()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("E0884"));
    let o = ekonte(&["import".as_ref(), script.as_os_str(), "--force".as_ref()]);
    assert!(o.status.success());
    // The script itself, even with --force.
    let o = ekonte(&[
        "import".as_ref(),
        script.as_os_str(),
        "-o".as_ref(),
        script.as_os_str(),
        "--force".as_ref(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("E0901"));
    assert_eq!(
        std::fs::read_to_string(&script).unwrap(),
        "INT. ROOM - DAY\n\nANA\nHello.\n"
    );
    // `-o -` prints it.
    let o = ekonte(&[
        "import".as_ref(),
        script.as_os_str(),
        "-o".as_ref(),
        "-".as_ref(),
    ]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("say ana \"Hello.\""));
}

/// Imports `bytes` as a script; returns the exit code and stderr.
fn import_bytes(bytes: &[u8]) -> (Option<i32>, String, bool) {
    let tmp = tempfile::tempdir().unwrap();
    let script = tmp.path().join("bad.fountain");
    std::fs::write(&script, bytes).unwrap();
    let o = ekonte(&["import".as_ref(), script.as_os_str()]);
    let written = tmp.path().join("bad.ekonte").exists();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        written,
    )
}

#[test]
fn bad_scripts_get_codes_and_nothing_is_written() {
    let (code, err, written) = import_bytes(b"INT. ROOM\n\nANA\nHi \xff there.\n");
    assert_eq!((code, written), (Some(1), false), "{err}");
    assert!(
        err.contains("E0881") && err.contains("bad.fountain:4:"),
        "{err}"
    );
    let (code, err, written) = import_bytes(b"");
    assert_eq!((code, written), (Some(1), false), "{err}");
    assert!(err.contains("E0882"), "{err}");
    let (code, err, written) = import_bytes(b"/* all of it\n\nINT. ROOM - DAY\n");
    assert_eq!((code, written), (Some(1), false), "{err}");
    assert!(err.contains("E0882") && err.contains("W0881"), "{err}");
    let (code, err, written) = import_bytes(b"# Only a section\n\n= and a synopsis\n");
    assert_eq!((code, written), (Some(1), false), "{err}");
    assert!(err.contains("E0882"), "{err}");
    // Unclosed note and a name with no Latin letter: warnings, imported.
    let (code, err, written) = import_bytes("李\n你好。\n\nA cup [[falls.\n".as_bytes());
    assert_eq!((code, written), (Some(0), true), "{err}");
    assert!(err.contains("W0880") && err.contains("W0882"), "{err}");
    // Unreadable: a folder, and a missing file.
    let tmp = tempfile::tempdir().unwrap();
    let o = ekonte(&["import".as_ref(), tmp.path().as_os_str()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("E0880"));
    let missing = tmp.path().join("missing.fountain");
    let o = ekonte(&["import".as_ref(), missing.as_os_str()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("E0880"));
}

#[test]
fn hostile_scripts_import_to_storyboards_that_check() {
    // Quotes, backslashes, control characters, keywords as names, braces and
    // comment markers in the text, a cue that is only punctuation.
    let script = "INT. \"QUOTED\" \\ ROOM {x} // not a comment\n\nPANEL\nSay \"hi\" \\ and }{ // here\u{7}.\n\nCAST (V.O.)\nA\tB\n\n@!!!\nWho?\n\n[[panel: \"odd\" \\ name]]\n";
    let (code, err, written) = import_bytes(script.as_bytes());
    assert_eq!((code, written), (Some(0), true), "{err}");
}
