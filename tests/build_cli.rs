//! Small promises of `ekonte check` and `ekonte build`: the summary agrees
//! with the exit code when diagnostics are left out, `--format json` prints
//! one array whatever stage failed, and a `.json` output needs `--emit board`.

mod emit_common;

use emit_common::{ekonte, scratch};
use std::ffi::OsStr;
use std::path::{Path, PathBuf};

/// A storyboard declaring `n` characters of which only the first appears:
/// `n - 1` unused-character warnings (W0101), no error.
fn crowd(dir: &Path, n: usize) -> PathBuf {
    let cast: String = (0..n)
        .map(|i| format!("  c{i}: humanoid(height: 1.6m)\n"))
        .collect();
    let file = dir.join("crowd.ekonte");
    std::fs::write(
        &file,
        format!("cast {{\n{cast}}}\npanel \"A\" 1s {{\n  camera full front\n  c0 at (0m, 0m) facing right\n}}\n"),
    )
    .unwrap();
    file
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn too_many_warnings_are_still_warnings() {
    let dir = scratch("build_cli_warnings");
    let file = crowd(&dir, 230);
    let out = ekonte(&[OsStr::new("check"), file.as_os_str()]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(
        err.contains("warning[W0099]: 29 more warnings not shown"),
        "{err}"
    );
    assert!(!err.contains("error["), "{err}");
    assert!(
        err.contains("crowd.ekonte: ok, 200 warning(s), and more not shown"),
        "{err}"
    );
    // And the build goes ahead.
    let glb = dir.join("crowd.glb");
    let out = ekonte(&[
        OsStr::new("build"),
        file.as_os_str(),
        OsStr::new("-o"),
        glb.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(glb.is_file());
}

#[test]
fn errors_are_shown_before_warnings_are_left_out() {
    let dir = scratch("build_cli_errors");
    // 230 panels after gaps (W0102 each), then one error at the very end:
    // the error is shown, and the summary counts it.
    let gaps: String = (0..230)
        .map(|i| {
            format!(
                "panel \"P{i}\" at {}s for 1s {{\n  a at (0m, 0m)\n}}\n",
                2 * i + 1
            )
        })
        .collect();
    let file = dir.join("bad.ekonte");
    std::fs::write(
        &file,
        format!("cast {{\n  a: humanoid(height: 1.6m)\n}}\n{gaps}panel \"End\" 1s {{\n  nobody at (0m, 0m)\n}}\n"),
    )
    .unwrap();
    let out = ekonte(&[OsStr::new("check"), file.as_os_str()]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("error[E0201]"), "{err}");
    assert!(
        err.contains("warning[W0099]: 31 more warnings not shown"),
        "{err}"
    );
    assert!(
        err.contains("bad.ekonte: 1 error(s), 199 warning(s), and more not shown"),
        "{err}"
    );
}

#[test]
fn errors_left_out_are_an_error() {
    let dir = scratch("build_cli_many_errors");
    let bad: String = (0..230)
        .map(|i| format!("  nobody{i} at (0m, 0m)\n"))
        .collect();
    let file = dir.join("bad.ekonte");
    std::fs::write(
        &file,
        format!(
            "cast {{\n  a: humanoid(height: 1.6m)\n}}\npanel 1s {{\n  a at (0m, 0m)\n{bad}}}\n"
        ),
    )
    .unwrap();
    let out = ekonte(&[OsStr::new("check"), file.as_os_str()]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("error[E0099]: 30 more problems not shown"),
        "{err}"
    );
    assert!(
        err.contains("bad.ekonte: 200 error(s), 0 warning(s), and more not shown"),
        "{err}"
    );
}

/// A storyboard that checks with a warning (an unused character), then is
/// too long to synthesise (E0801).
fn too_long(dir: &Path) -> PathBuf {
    let file = dir.join("long.ekonte");
    std::fs::write(
        &file,
        "fps 240\ncast {\n  a: humanoid(height: 1.7m)\n  b: humanoid(height: 1.7m)\n}\n\
         panel \"Long\" 3000s {\n  camera full front\n  a at (0m, 0m) facing right\n}\n\
         panel \"Longer\" 3000s {\n  a at (1m, 0m)\n}\n",
    )
    .unwrap();
    file
}

/// The codes of the one JSON array `stdout` must hold.
fn json_codes(stdout: &[u8]) -> Vec<String> {
    let text = String::from_utf8_lossy(stdout);
    let all: serde_json::Value = serde_json::from_str(&text).expect("one JSON document");
    all.as_array()
        .expect("an array")
        .iter()
        .map(|d| d["code"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn build_and_sheet_print_one_json_array_when_synthesis_fails_after_check() {
    for (command, extension) in [("build", "glb"), ("sheet", "svg")] {
        let dir = scratch(&format!("build_cli_{command}_json"));
        let file = too_long(&dir);
        let output = dir.join(format!("long.{extension}"));
        let out = ekonte(&[
            OsStr::new(command),
            file.as_os_str(),
            OsStr::new("--format"),
            OsStr::new("json"),
            OsStr::new("-o"),
            output.as_os_str(),
        ]);
        assert_eq!(out.status.code(), Some(1), "{command}: {}", stderr(&out));
        assert_eq!(json_codes(&out.stdout), ["W0101", "E0801"], "{command}");
        assert!(!output.exists(), "{command}");
    }
}

#[test]
fn build_json_prints_an_empty_array_on_success() {
    let dir = scratch("build_cli_json_ok");
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/walk.ekonte");
    let glb = dir.join("walk.glb");
    let out = ekonte(&[
        OsStr::new("build"),
        file.as_os_str(),
        OsStr::new("--format"),
        OsStr::new("json"),
        OsStr::new("-o"),
        glb.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let all: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(all.is_array());
    assert!(glb.is_file());
}

/// Runs `ekonte COMMAND examples/walk.ekonte -o walk.json` in a fresh
/// folder named `name` and checks that it is refused (exit code 2, pointing
/// at `--emit board`) without writing anything; returns the folder and the
/// storyboard.
fn refuses_json_without_emit_board(command: &str, name: &str) -> (PathBuf, PathBuf) {
    let dir = scratch(name);
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/walk.ekonte");
    let json = dir.join("walk.json");
    let out = ekonte(&[
        OsStr::new(command),
        file.as_os_str(),
        OsStr::new("-o"),
        json.as_os_str(),
    ]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{command}: {err}");
    assert!(err.contains("must end in `.glb` or `.gltf`"), "{err}");
    assert!(err.contains("--emit board"), "{err}");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    (dir, file)
}

#[test]
fn a_json_output_needs_emit_board() {
    let (dir, file) = refuses_json_without_emit_board("build", "build_cli_dot_json");
    // With it, the Board is written.
    let json = dir.join("walk.json");
    let out = ekonte(&[
        OsStr::new("build"),
        file.as_os_str(),
        OsStr::new("--emit"),
        OsStr::new("board"),
        OsStr::new("-o"),
        json.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(json.is_file());
}

#[test]
fn watch_refuses_a_json_output_without_emit_board_as_build_does() {
    refuses_json_without_emit_board("watch", "watch_cli_dot_json");
}
