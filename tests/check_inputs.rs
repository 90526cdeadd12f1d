//! The paths a check reports as its inputs: what it read, and on failure
//! also what it looked for and did not find (for `ekonte watch`).

use std::path::{Path, PathBuf};

fn has(inputs: &[PathBuf], end: &str) -> bool {
    inputs.iter().any(|p| p.ends_with(end))
}

#[test]
fn missing_files_are_inputs_of_a_failed_check() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("check-inputs");
    std::fs::create_dir_all(&dir).unwrap();
    let text = "include \"shared/gone.ekonte\"\nlibrary \"no-motions\"\n\
                cast {\n  aki: humanoid(height: 1.62m)\n}\n\
                panel \"One\" 1s {\n  aki sketch \"panels/gone.svg#aki\"\n}\n";
    let checked = ekonte::check::check_text(&dir.join("scene.ekonte"), text);
    assert!(checked.result.is_err());
    let codes: Vec<&str> = checked.diagnostics().iter().map(|d| d.code).collect();
    for code in ["E0101", "E0106", "E0104"] {
        assert!(codes.contains(&code), "{codes:?}");
    }
    for end in [
        "scene.ekonte",
        "shared/gone.ekonte",
        "no-motions",
        "panels/gone.svg",
    ] {
        assert!(has(&checked.inputs, end), "{end} in {:?}", checked.inputs);
    }
}

#[test]
fn a_successful_check_reports_the_boards_inputs() {
    let checked = ekonte::check::check_file(Path::new("tests/sketch/inkscape.ekonte"));
    let board = &checked.result.as_ref().expect("checks").value;
    assert_eq!(checked.inputs, board.inputs);
    assert!(has(&checked.inputs, "tests/sketch/inkscape.svg"));
}

#[test]
fn a_missing_storyboard_is_its_own_input() {
    let checked = ekonte::check::check_file(Path::new("tests/no-such-board.ekonte"));
    assert!(checked.result.is_err());
    assert_eq!(
        checked.inputs,
        vec![PathBuf::from("tests/no-such-board.ekonte")]
    );
}
