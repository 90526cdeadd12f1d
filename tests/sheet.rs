//! `ekonte sheet`: the storyboard sheet of every example matches its golden
//! file in `tests/sheet/` (`UPDATE_GOLDEN=1 cargo test --test sheet`
//! rewrites them), is well-formed XML, and escapes what it quotes.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The sheet of the storyboard at `path`, through the library.
fn sheet_of(path: &Path) -> String {
    let checked = ekonte::check::check_file(path);
    let board = checked.result.expect("the storyboard checks").value;
    let anim = ekonte::pipeline::animate(&board).expect("synthesises");
    ekonte::sheet::sheet(&board, &anim)
}

fn sheet_of_text(text: &str) -> String {
    let checked = ekonte::check::check_text(Path::new("t.ekonte"), text);
    let board = checked.result.expect("the storyboard checks").value;
    let anim = ekonte::pipeline::animate(&board).expect("synthesises");
    ekonte::sheet::sheet(&board, &anim)
}

fn examples() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join("examples"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ekonte"))
        .collect();
    v.sort();
    assert!(!v.is_empty());
    v
}

fn golden(example: &Path) -> PathBuf {
    let name = example.file_stem().unwrap().to_string_lossy().into_owned();
    root().join("tests/sheet").join(format!("{name}.svg"))
}

#[test]
fn every_example_matches_its_golden_sheet() {
    let update = std::env::var_os("UPDATE_GOLDEN").is_some();
    let mut mismatched = Vec::new();
    for example in examples() {
        let svg = sheet_of(&example);
        let path = golden(&example);
        if update {
            std::fs::write(&path, &svg).unwrap();
            continue;
        }
        let want = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{}: {e} (run with UPDATE_GOLDEN=1)", path.display()));
        if want != svg {
            mismatched.push(path.display().to_string());
        }
    }
    assert!(
        mismatched.is_empty(),
        "sheets differ from {mismatched:?}; rerun with UPDATE_GOLDEN=1 if the change is intended"
    );
}

#[test]
fn sheets_are_well_formed_with_a_row_per_panel_and_deterministic() {
    for example in examples() {
        let svg = sheet_of(&example);
        assert_eq!(svg, sheet_of(&example), "{}", example.display());
        let doc = roxmltree::Document::parse(&svg)
            .unwrap_or_else(|e| panic!("{}: {e}", example.display()));
        let checked = ekonte::check::check_file(&example);
        let panels = checked.result.unwrap().value.panels.len();
        let rows = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("panel"))
            .count();
        assert_eq!(rows, panels, "{}", example.display());
        // Each row has a drawing, a camera view and a side view; the views
        // show the cast as lines.
        let views = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("camera"))
            .count();
        assert_eq!(views, panels);
        assert!(doc.descendants().any(|n| n.has_tag_name("line")
            && n.attribute("stroke").is_some_and(|s| s.starts_with("#c0"))));
    }
}

#[test]
fn dialogue_and_names_are_escaped() {
    let svg = sheet_of_text(
        "title \"<b>&amp;\"\ncast {\n  a: humanoid(height: 1.7m)\n}\n\
         panel \"</text><script>\" 1s {\n  camera full front\n  a at (0m, 0m)\n  \
         say a \"1 < 2 & \\\"3\\\" > 0\"\n  direction \"<svg onload='x'>\"\n}\n",
    );
    let doc = roxmltree::Document::parse(&svg).expect("well-formed");
    assert!(!svg.contains("<script>") && !svg.contains("<b>") && !svg.contains("<svg onload"));
    let texts: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .collect();
    assert!(texts.iter().any(|t| t.contains("<b>&amp;")), "{texts:?}");
    assert!(texts.iter().any(|t| t.contains("</text><script>")));
    assert!(texts.iter().any(|t| t.contains("1 < 2 & \"3\" > 0")));
    assert!(texts.iter().any(|t| t.contains("<svg onload='x'>")));
}

#[test]
fn the_command_writes_the_same_sheet() {
    let example = root().join("examples/walk.ekonte");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("sheet-walk.svg");
    let _ = std::fs::remove_file(&out);
    let status = Command::new(env!("CARGO_BIN_EXE_ekonte"))
        .args([
            "sheet",
            example.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ])
        .status()
        .unwrap();
    assert!(status.success());
    assert_eq!(std::fs::read_to_string(&out).unwrap(), sheet_of(&example));
}

#[test]
fn a_broken_storyboard_exits_1_and_writes_nothing() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("sheet-broken");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("bad.ekonte"), "panel 1s {\n  nobody waves\n}\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_ekonte"))
        .args(["sheet", "bad.ekonte", "-o", "bad.svg"])
        .current_dir(&dir)
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(!dir.join("bad.svg").exists());
}
