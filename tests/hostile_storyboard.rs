//! Hostile storyboards and sketches through the real binary (issue 15,
//! defects 4 and 15): floods of diagnostics stay linear and capped, a
//! symbolic-link loop is named as one, and full-width look-alikes of ASCII
//! characters get a help that says which character to type.

#[path = "hostile_common/mod.rs"]
mod hostile_common;

use hostile_common::ekonte;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

/// A fresh scratch folder, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("hostile-storyboard-{name}"));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.0.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// `ekonte check FILE` in `dir`: exit code, stderr and wall time.
fn check(dir: &Path, file: &str) -> (Option<i32>, String, Duration) {
    let run = ekonte(dir, &["check", file]);
    (run.code, run.stderr, run.took)
}

const CAST: &str = "cast {\n  a: humanoid(height: 1.7m)\n}\n";

#[test]
fn a_flood_of_unknown_characters_is_linear_and_capped() {
    // Defect 4: 200,000 lines naming an unknown character took 194 s, each
    // one asking every diagnostic so far whether its line was unreadable.
    let s = Scratch::new("flood");
    let text = format!("{CAST}panel 1s {{\n{}}}\n", "  zed idles\n".repeat(200_000));
    s.write("flood.ekonte", &text);
    let (code, stderr, took) = check(&s.0, "flood.ekonte");
    assert_eq!(code, Some(1));
    assert!(stderr.contains("error[E0201]"), "{}", &stderr[..500]);
    assert!(stderr.matches("error[E0201]").count() <= 200);
    assert!(stderr.contains("error[E0099]"));
    assert!(took < Duration::from_secs(30), "took {took:?}");
}

#[cfg(unix)]
#[test]
fn a_sketch_that_is_a_symlink_loop_is_named_as_one() {
    // Defect 15: it was "sketch not found".
    let s = Scratch::new("loop");
    std::os::unix::fs::symlink("loop.svg", s.0.join("loop.svg")).unwrap();
    s.write(
        "scene.ekonte",
        &format!("{CAST}panel 1s {{\n  a sketch \"loop.svg#a\"\n}}\n"),
    );
    let (code, stderr, _) = check(&s.0, "scene.ekonte");
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains("symbolic link loop"), "{stderr}");
    assert!(!stderr.contains("not found"), "{stderr}");
}

#[cfg(unix)]
#[test]
fn a_sketch_or_include_that_is_a_fifo_does_not_block() {
    let s = Scratch::new("fifo");
    for name in ["pipe.svg", "pipe.ekonte"] {
        let made = Command::new("mkfifo").arg(s.0.join(name)).status().unwrap();
        assert!(made.success());
    }
    s.write(
        "scene.ekonte",
        &format!("include \"pipe.ekonte\"\n{CAST}panel 1s {{\n  a sketch \"pipe.svg#a\"\n}}\n"),
    );
    let (code, stderr, took) = check(&s.0, "scene.ekonte");
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains("FIFO"), "{stderr}");
    assert!(took < Duration::from_secs(10), "took {took:?}");
}

#[test]
fn full_width_characters_get_a_help_naming_the_ascii_one() {
    // Defect 15: `：` and `１` got "names are written with ASCII letters…".
    let s = Scratch::new("full-width");
    s.write(
        "colon.ekonte",
        "cast {\n  a\u{ff1a} humanoid(height: 1.7m)\n}\n",
    );
    let (code, stderr, _) = check(&s.0, "colon.ekonte");
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains("full-width colon"), "{stderr}");
    assert!(stderr.contains("write the ASCII `:`"), "{stderr}");
    s.write(
        "digit.ekonte",
        "cast {\n  a: humanoid(height: \u{ff11}.7m)\n}\n",
    );
    let (code, stderr, _) = check(&s.0, "digit.ekonte");
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains("full-width digit"), "{stderr}");
    assert!(stderr.contains("write the ASCII `1`"), "{stderr}");
}
