//! `ekonte check` looks into the library folder a storyboard names and
//! reports what `build` reports about its entries (issue 15: check said ok
//! where build warned or failed): damaged clips (W0530), entries that are
//! not regular files (W0531), `labels.txt` naming missing clips (W0532) or
//! not being a file (W0533), and a library with no usable clip (E0534),
//! with the same messages, and the same exit code.
//!
//! The libraries are made of the stdlib's clips, so no `../shared` is needed.

#[path = "hostile_common/mod.rs"]
mod hostile_common;

use hostile_common::{ekonte, Run};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A scratch folder with `scene.ekonte` naming `library "lib"`.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("check-library-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("lib")).unwrap();
    std::fs::write(
        dir.join("scene.ekonte"),
        "library \"lib\"\ncast {\n  a: humanoid(height: 1.7m)\n}\npanel 1s {\n  a walks to (1m, 0m)\n}\n",
    )
    .unwrap();
    dir
}

fn stdlib_clip(part: &str) -> &'static str {
    ekonte::stdlib::MOTIONS
        .iter()
        .find(|(name, _)| name.contains(part))
        .map(|(_, text)| *text)
        .expect("a stdlib clip")
}

/// The library diagnostics' header lines of a run (`warning[W0530]: …`).
fn library_headers(run: &Run) -> BTreeSet<String> {
    run.stderr
        .lines()
        .map(str::trim)
        .filter(|l| {
            ["W0530", "W0531", "W0532", "W0533", "E0534"]
                .iter()
                .any(|c| l.contains(&format!("[{c}]:")))
        })
        .map(str::to_string)
        .collect()
}

/// Damages a library: a truncated clip, NaN, a frame time of 0, no hips,
/// a dangling link, a folder and a FIFO named `.bvh`, labels of a missing clip.
fn damage(dir: &Path) {
    let lib = dir.join("lib");
    let text = stdlib_clip("_idle_normal_");
    std::fs::write(lib.join("truncated.bvh"), &text[..text.len() / 2]).unwrap();
    std::fs::write(lib.join("nan.bvh"), text.replacen(" 0.925 ", " NaN ", 1)).unwrap();
    std::fs::write(
        lib.join("frame-time.bvh"),
        text.replace("Frame Time: 0.033333333", "Frame Time: 0"),
    )
    .unwrap();
    std::fs::write(lib.join("no-hips.bvh"), text.replace("pelvis", "middle")).unwrap();
    std::os::unix::fs::symlink("gone.bvh", lib.join("dangling.bvh")).unwrap();
    std::fs::create_dir(lib.join("folder.bvh")).unwrap();
    assert!(Command::new("mkfifo")
        .arg(lib.join("fifo.bvh"))
        .status()
        .unwrap()
        .success());
    std::fs::write(
        lib.join("labels.txt"),
        "walk.bvh walk normal\nmissing.bvh walk tired\n",
    )
    .unwrap();
}

#[test]
fn check_reports_what_build_reports_about_a_damaged_library() {
    let dir = scratch("damaged");
    std::fs::write(dir.join("lib/walk.bvh"), stdlib_clip("_walk_normal_")).unwrap();
    damage(&dir);
    let check = ekonte(&dir, &["check", "scene.ekonte"]);
    assert_eq!(
        check.code,
        Some(0),
        "after {:?}: {}",
        check.took,
        check.stderr
    );
    let found = library_headers(&check);
    for code in ["W0530", "W0531", "W0532"] {
        assert!(
            found.iter().any(|h| h.contains(code)),
            "{code} not reported by check:\n{}",
            check.stderr
        );
    }
    // Four damaged clips, three entries that are not files, one label.
    assert_eq!(found.len(), 8, "{found:#?}");
    assert!(
        check.stderr.contains("truncated.bvh:"),
        "points into the clip"
    );
    let build = ekonte(&dir, &["build", "scene.ekonte", "-o", "out.glb"]);
    assert_eq!(build.code, Some(0), "{}", build.stderr);
    assert_eq!(found, library_headers(&build), "check and build agree");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn check_fails_as_build_does_on_a_library_with_no_usable_clip() {
    let dir = scratch("unusable");
    damage(&dir);
    let check = ekonte(&dir, &["check", "scene.ekonte"]);
    assert_eq!(check.code, Some(1), "{}", check.stderr);
    let found = library_headers(&check);
    assert!(
        found.iter().any(|h| h.starts_with("error[E0534]")),
        "{found:#?}"
    );
    let build = ekonte(&dir, &["build", "scene.ekonte", "-o", "out.glb"]);
    assert_eq!(build.code, Some(1), "{}", build.stderr);
    assert_eq!(found, library_headers(&build), "check and build agree");
    // An empty folder, and labels.txt that is a folder.
    let dir = scratch("empty");
    std::fs::create_dir(dir.join("lib/labels.txt")).unwrap();
    let check = ekonte(&dir, &["check", "scene.ekonte"]);
    assert_eq!(check.code, Some(1), "{}", check.stderr);
    let build = ekonte(&dir, &["build", "scene.ekonte", "-o", "out.glb"]);
    assert_eq!(library_headers(&check), library_headers(&build));
    assert!(check.stderr.contains("[W0533]"), "{}", check.stderr);
    assert!(check.stderr.contains("[E0534]"), "{}", check.stderr);
    let _ = std::fs::remove_dir_all(&dir);
}
