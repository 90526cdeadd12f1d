//! Every example checks clean, and `ekonte check` agrees from the command line.

use std::process::Command;

#[test]
fn every_example_checks_clean() {
    let mut n = 0;
    for entry in std::fs::read_dir("examples").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "ekonte") {
            continue;
        }
        n += 1;
        let checked = ekonte::check::check_file(&path);
        let rendered = ekonte::diag::render(&checked.sources, checked.diagnostics(), false, 100);
        assert!(
            checked.diagnostics().is_empty(),
            "{}:\n{rendered}",
            path.display()
        );
        let board = checked.result.unwrap().value;
        assert!(!board.panels.is_empty());
        let status = Command::new(env!("CARGO_BIN_EXE_ekonte"))
            .args(["check", "--format", "json"])
            .arg(&path)
            .output()
            .unwrap();
        assert_eq!(status.status.code(), Some(0), "{}", path.display());
        assert_eq!(String::from_utf8_lossy(&status.stdout).trim(), "[]");
    }
    assert!(n >= 3, "at least three examples");
}

#[test]
fn an_example_has_two_characters_and_an_include() {
    let board = ekonte::check::check_file(std::path::Path::new("examples/dialogue.ekonte"))
        .result
        .unwrap()
        .value;
    assert_eq!(board.cast.len(), 2);
    assert!(board
        .inputs
        .iter()
        .any(|p| p.ends_with("shared/duo.ekonte")));
    let with_both = board.panels.iter().any(|p| {
        let mut who: Vec<usize> = p
            .actions
            .iter()
            .map(|a| a.character)
            .chain(p.figures.iter().map(|f| f.character))
            .collect();
        who.sort();
        who.dedup();
        who.len() == 2
    });
    assert!(with_both, "a panel with both characters acting");
}

#[test]
fn the_stdlib_humanoid_has_every_part() {
    let h = ekonte::stdlib::humanoid();
    for j in [
        "pelvis",
        "spine",
        "chest",
        "neck",
        "head",
        "shoulder.l",
        "upper_arm.l",
        "forearm.l",
        "hand.l",
        "thigh.r",
        "shin.r",
        "foot.r",
        "toe.r",
    ] {
        assert!(h.joint(j).is_some(), "{j}");
    }
    let rest = h.rest_positions(1.0);
    let top = rest.iter().map(|p| p[1]).fold(f64::MIN, f64::max);
    let bottom = rest.iter().map(|p| p[1]).fold(f64::MAX, f64::min);
    assert!(
        (top - 1.0).abs() < 1e-9,
        "the rest pose is one height tall: {top}"
    );
    assert!(bottom.abs() < 0.01, "the feet are on the floor: {bottom}");
    let knee = h.joint("shin.l").unwrap();
    assert_eq!(h.joints[knee].limits[0].0, 0.0, "knees bend one way");
}

#[test]
fn every_example_builds_without_a_warning() {
    // Lifting and synthesis warnings (a drawing turned from its stated
    // facing, a bone drawn too long) come only with `build`.
    let out = std::env::temp_dir().join(format!("ekonte-examples-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    for entry in std::fs::read_dir("examples").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "ekonte") {
            continue;
        }
        let glb = out.join(path.file_stem().unwrap()).with_extension("glb");
        let built = Command::new(env!("CARGO_BIN_EXE_ekonte"))
            .args(["build", "--format", "json", "-o"])
            .arg(&glb)
            .arg(&path)
            .output()
            .unwrap();
        assert_eq!(built.status.code(), Some(0), "{}", path.display());
        assert_eq!(
            String::from_utf8_lossy(&built.stdout).trim(),
            "[]",
            "{}",
            path.display()
        );
    }
    std::fs::remove_dir_all(&out).unwrap();
}
