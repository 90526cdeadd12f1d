//! Hostile and damaged motion libraries through the real binary (issue 15,
//! defects 3, 4, 8 and 15): a bad clip is a warning naming its file and
//! line and the other clips are used; entries that are not regular files
//! are skipped with a word and never read; a library with no usable clip is
//! an error; memory and diagnostics stay bounded.
//!
//! The libraries are made of the stdlib's clips, so no `../shared` is needed.

#[path = "hostile_common/mod.rs"]
mod hostile_common;

use hostile_common::{ekonte, Run};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

/// A fresh scratch folder for one test, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("hostile-library-{name}"));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("lib")).unwrap();
        let scratch = Scratch(dir);
        scratch.write(
            "scene.ekonte",
            "library \"lib\"\ncast {\n  a: humanoid(height: 1.7m)\n}\npanel 1s {\n  a walks to (1m, 0m)\n}\n",
        );
        scratch
    }

    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    fn write(&self, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
        let path = self.path(name);
        std::fs::write(&path, bytes).unwrap();
        path
    }

    /// Copies the stdlib clip whose name contains `part` into `lib/NAME`.
    fn clip(&self, part: &str, name: &str) {
        self.write(&format!("lib/{name}"), stdlib_clip(part));
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The text of the stdlib clip whose name contains `part`.
fn stdlib_clip(part: &str) -> &'static str {
    ekonte::stdlib::MOTIONS
        .iter()
        .find(|(name, _)| name.contains(part))
        .map(|(_, text)| *text)
        .expect("a stdlib clip")
}

/// Builds the scratch's storyboard to a glb.
fn build(s: &Scratch) -> Run {
    ekonte(&s.0, &["build", "scene.ekonte", "-o", "out.glb"])
}

/// The rendered diagnostics of `run` whose header contains `needle`.
fn count(run: &Run, needle: &str) -> usize {
    run.stderr.matches(needle).count()
}

fn mkfifo(path: &Path) {
    assert!(Command::new("mkfifo").arg(path).status().unwrap().success());
}

#[test]
fn a_long_frame_time_is_refused_before_resampling() {
    // Defect 3: `Frame Time: 10` is in range, but a 1,080-frame clip would
    // resample to 323,701 frames (and 100,000 frames to 29.8 GB).
    let s = Scratch::new("frame-time");
    s.clip("_walk_normal_", "walk.bvh");
    let text = stdlib_clip("_idle_normal_");
    let (head, motion) = text.split_once("MOTION\n").unwrap();
    let frames: Vec<&str> = motion.lines().skip(2).filter(|l| !l.is_empty()).collect();
    let many = frames.repeat(9);
    s.write(
        "lib/slow.bvh",
        format!(
            "{head}MOTION\nFrames: {}\nFrame Time: 10\n{}\n",
            many.len(),
            many.join("\n")
        ),
    );
    let run = build(&s);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stderr.contains("warning[W0530]"), "{}", run.stderr);
    assert!(run.stderr.contains("(E0541)"), "{}", run.stderr);
    assert!(run.stderr.contains("slow.bvh:129:1"), "{}", run.stderr);
    assert!(run.took < Duration::from_secs(30), "took {:?}", run.took);
}

#[test]
fn bad_clips_and_special_entries_are_warnings_and_the_rest_is_used() {
    // Defect 8: each of these failed the whole build, or was skipped silently.
    let s = Scratch::new("bad-clips");
    s.clip("_walk_normal_", "walk.bvh");
    let text = stdlib_clip("_idle_normal_");
    s.write("lib/truncated.bvh", &text[..text.len() / 2]);
    s.write("lib/nan.bvh", text.replacen(" 0.925 ", " NaN ", 1));
    s.write(
        "lib/frame-time.bvh",
        text.replace("Frame Time: 0.033333333", "Frame Time: 0"),
    );
    s.write("lib/no-hips.bvh", text.replace("pelvis", "middle"));
    // Defect 15: a BOM is accepted, as in a storyboard.
    s.write("lib/bom.bvh", format!("\u{feff}{text}"));
    std::os::unix::fs::symlink("/dev/zero", s.path("lib/zero.bvh")).unwrap();
    std::os::unix::fs::symlink("gone.bvh", s.path("lib/dangling.bvh")).unwrap();
    std::fs::create_dir(s.path("lib/folder.bvh")).unwrap();
    mkfifo(&s.path("lib/fifo.bvh"));
    s.write(
        "lib/labels.txt",
        "walk.bvh walk normal\nmissing.bvh walk tired\n",
    );
    let run = build(&s);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    for (name, line) in [
        ("truncated.bvh", ":1"),
        ("nan.bvh", ":130:"),
        ("frame-time.bvh", ":129:"),
        ("no-hips.bvh", ":2:"),
    ] {
        let warned = run
            .stderr
            .split("warning[")
            .find(|w| w.contains(&format!("`lib/{name}` is skipped")))
            .unwrap_or_else(|| panic!("no warning for {name}:\n{}", run.stderr));
        assert!(warned.starts_with("W0530]"), "{warned}");
        assert!(
            warned.contains(&format!("lib/{name}{line}")),
            "{name} at its line: {warned}"
        );
    }
    assert!(!run.stderr.contains("bom.bvh"), "{}", run.stderr);
    assert_eq!(count(&run, "warning[W0531]"), 4, "{}", run.stderr);
    for name in ["zero.bvh", "dangling.bvh", "folder.bvh", "fifo.bvh"] {
        assert!(
            run.stderr.contains(&format!("lib/{name}` is skipped")),
            "{name}"
        );
    }
    assert!(run.stderr.contains("warning[W0532]"), "{}", run.stderr);
    assert!(run.stderr.contains("`missing`"), "{}", run.stderr);
    assert!(s.path("out.glb").is_file());
}

#[test]
fn a_library_with_no_usable_clip_is_an_error() {
    let s = Scratch::new("none-usable");
    let text = stdlib_clip("_idle_normal_");
    s.write("lib/truncated.bvh", &text[..text.len() / 3]);
    mkfifo(&s.path("lib/fifo.bvh"));
    let run = build(&s);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(run.stderr.contains("error[E0534]"), "{}", run.stderr);
    assert!(run.stderr.contains("warning[W0530]"), "{}", run.stderr);
    assert!(run.stderr.contains("warning[W0531]"), "{}", run.stderr);
    assert!(!s.path("out.glb").exists());
}

#[test]
fn labels_txt_that_is_a_fifo_or_a_folder_is_ignored_with_a_warning() {
    for kind in ["fifo", "folder"] {
        let s = Scratch::new(&format!("labels-{kind}"));
        s.clip("_walk_normal_", "walk.bvh");
        let labels = s.path("lib/labels.txt");
        match kind {
            "fifo" => mkfifo(&labels),
            _ => std::fs::create_dir(&labels).unwrap(),
        }
        let run = build(&s);
        assert_eq!(run.code, Some(0), "{kind}: {}", run.stderr);
        assert!(
            run.stderr.contains("warning[W0533]"),
            "{kind}: {}",
            run.stderr
        );
    }
}

#[test]
fn thirty_thousand_duplicate_labels_are_capped_and_fast() {
    // Defect 4: 30,000 duplicates took 78 s and printed every E0536.
    let s = Scratch::new("labels-flood");
    s.clip("_walk_normal_", "walk.bvh");
    s.write("lib/labels.txt", "walk.bvh walk normal\n".repeat(30_000));
    let run = build(&s);
    assert_eq!(run.code, Some(1), "{}", &run.stderr[..2000]);
    let shown = count(&run, "error[E0536]");
    assert!((1..200).contains(&shown), "{shown} E0536 shown");
    assert!(run.stderr.contains("error[E0099]"));
    assert!(run.took < Duration::from_secs(20), "took {:?}", run.took);
}

#[test]
fn check_refuses_an_animation_build_would_refuse() {
    // Defect 15: `check` said ok where `build` failed with E0801.
    let s = Scratch::new("too-large");
    s.write(
        "big.ekonte",
        "fps 240\ncast {\n  a: humanoid(height: 1.7m)\n}\npanel 3300s {\n  a idles\n}\n",
    );
    let run = ekonte(&s.0, &["check", "big.ekonte"]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(run.stderr.contains("error[E0801]"), "{}", run.stderr);
}
