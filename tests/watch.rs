//! `ekonte watch` end to end: the real binary watching real files in a
//! temporary folder, edited the ways editors save them.
//!
//! Unix only: the watcher is stopped with SIGINT, as Ctrl-C would.
#![cfg(unix)]

use std::fs;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How long any one condition may take to come true on a loaded machine;
/// conditions are polled, so passing runs take far less.
const PATIENCE: Duration = Duration::from_secs(15);

const CAST: &str = "cast {\n  aki: humanoid(height: 1.62m)\n}\n";

const SKETCH: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" width="400" height="500">
  <g id="aki">
    <polyline id="spine" points="200,280 215,170 225,140"/>
    <polyline id="leg.l" points="200,280 198,370 196,460"/>
  </g>
</svg>
"#;

/// A storyboard with this title that includes the cast and uses the sketch.
fn storyboard(title: &str) -> String {
    format!(
        "title \"{title}\"\nfps 30\ninclude \"shared/cast.ekonte\"\n\n\
         panel \"One\" 1s {{\n  camera full front\n  aki at (0m, 0m) facing right\n}}\n\n\
         panel \"Two\" 1s {{\n  aki sketch \"panels/aki.svg#aki\"\n}}\n"
    )
}

/// A fresh folder holding the storyboard, its include and its sketch.
fn project(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("watch-{name}"));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(dir.join("shared")).unwrap();
    fs::create_dir_all(dir.join("panels")).unwrap();
    fs::write(dir.join("scene.ekonte"), storyboard("v0")).unwrap();
    fs::write(dir.join("shared/cast.ekonte"), CAST).unwrap();
    fs::write(dir.join("panels/aki.svg"), SKETCH).unwrap();
    dir
}

/// A running `ekonte watch`, its stderr collected as it comes.
struct Watcher {
    child: Child,
    stderr: Arc<Mutex<String>>,
}

impl Watcher {
    fn start(dir: &Path) -> Watcher {
        Watcher::start_to(dir, "out.json")
    }

    /// Watching with `-o OUTPUT`, the feature-space cache kept in `dir`.
    fn start_to(dir: &Path, output: &str) -> Watcher {
        let board = output.ends_with(".json");
        let emit: &[&str] = if board { &["--emit", "board"] } else { &[] };
        let mut child = Command::new(env!("CARGO_BIN_EXE_ekonte"))
            .args(["watch", "scene.ekonte", "-o", output])
            .args(emit)
            .current_dir(dir)
            .env("EKONTE_CACHE_DIR", dir.join("cache"))
            .env("NO_COLOR", "1")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("ekonte starts");
        let stderr = Arc::new(Mutex::new(String::new()));
        let pipe = child.stderr.take().unwrap();
        let sink = stderr.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(pipe).lines().map_while(Result::ok) {
                let mut s = sink.lock().unwrap();
                s.push_str(&line);
                s.push('\n');
            }
        });
        Watcher { child, stderr }
    }

    fn log(&self) -> String {
        self.stderr.lock().unwrap().clone()
    }

    /// Number of successful compilations reported so far.
    fn compiled(&self) -> usize {
        self.log()
            .lines()
            .filter(|l| l.starts_with("compiled in ") && l.contains(" ms → out."))
            .count()
    }

    /// Number of failed compilations reported so far.
    fn failed(&self) -> usize {
        self.log().matches("not compiled").count()
    }

    /// Waits until no rebuild happens for a while; the number of them.
    fn settle(&self) -> usize {
        loop {
            let n = self.compiled() + self.failed();
            std::thread::sleep(5 * ekonte::watch::DEBOUNCE);
            if self.compiled() + self.failed() == n {
                return self.compiled();
            }
        }
    }

    /// Polls `condition` until it holds; panics with the log if it never does.
    fn wait_for(&self, what: &str, mut condition: impl FnMut() -> bool) {
        let start = Instant::now();
        while !condition() {
            if start.elapsed() > PATIENCE {
                panic!("timed out waiting for {what}; stderr:\n{}", self.log());
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// Sends SIGINT (Ctrl-C) and waits for the exit.
    fn interrupt(&mut self) -> ExitStatus {
        let pid = self.child.id().to_string();
        let sent = Command::new("kill").args(["-INT", &pid]).status().unwrap();
        assert!(sent.success());
        let start = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return status;
            }
            assert!(start.elapsed() < PATIENCE, "ekonte watch ignored Ctrl-C");
            std::thread::sleep(Duration::from_millis(10));
        }
    }
}

impl Drop for Watcher {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_default()
}

/// Waits until the output has a new compilation holding `needle`.
fn expect_output(w: &Watcher, out: &Path, before: usize, needle: &str) {
    w.wait_for(&format!("an output with {needle}"), || {
        w.compiled() > before && read(out).contains(needle)
    });
}

#[test]
fn watch_recompiles_on_every_kind_of_save() {
    let dir = project("saves");
    let scene = dir.join("scene.ekonte");
    let out = dir.join("out.json");
    let mut w = Watcher::start(&dir);
    expect_output(&w, &out, 0, "\"title\": \"v0\"");

    // Truncate and write in place.
    let n = w.compiled();
    fs::write(&scene, storyboard("v1")).unwrap();
    expect_output(&w, &out, n, "\"title\": \"v1\"");

    // Write a temporary file and rename it over the storyboard.
    let n = w.compiled();
    let tmp = dir.join(".scene.ekonte.swp");
    fs::write(&tmp, storyboard("v2")).unwrap();
    fs::rename(&tmp, &scene).unwrap();
    expect_output(&w, &out, n, "\"title\": \"v2\"");

    // An error: reported, the last good output kept.
    let good = fs::read(&out).unwrap();
    let f = w.failed();
    fs::write(&scene, storyboard("v3").replace("aki at", "kai at")).unwrap();
    w.wait_for("a diagnostic", || w.failed() > f);
    assert!(w.log().contains("E0201"), "{}", w.log());
    assert_eq!(fs::read(&out).unwrap(), good);

    // Fixed.
    let n = w.compiled();
    fs::write(&scene, storyboard("v3")).unwrap();
    expect_output(&w, &out, n, "\"title\": \"v3\"");

    // An included file edited.
    let n = w.compiled();
    fs::write(
        dir.join("shared/cast.ekonte"),
        CAST.replace("1.62m", "1.75m"),
    )
    .unwrap();
    expect_output(&w, &out, n, "\"height\": 1.75");
    // The rebuild names the file that changed, then its compile time.
    assert!(
        w.log()
            .contains("changed: shared/cast.ekonte\ncompiled in "),
        "{}",
        w.log()
    );

    // A sketch edited.
    let n = w.compiled();
    fs::write(
        dir.join("panels/aki.svg"),
        SKETCH.replace("225,140", "227,141"),
    )
    .unwrap();
    expect_output(&w, &out, n, "227.0");

    // A sketch deleted, then recreated.
    let good = fs::read(&out).unwrap();
    let f = w.failed();
    fs::remove_file(dir.join("panels/aki.svg")).unwrap();
    w.wait_for("the missing sketch reported", || w.failed() > f);
    assert!(w.log().contains("E0104"), "{}", w.log());
    assert_eq!(fs::read(&out).unwrap(), good);
    let n = w.compiled();
    fs::write(dir.join("panels/aki.svg"), SKETCH).unwrap();
    expect_output(&w, &out, n, "aki.svg");

    // A burst of saves ends with the last one.
    let n = w.compiled();
    for i in 0..20 {
        fs::write(&scene, storyboard(&format!("burst {i}"))).unwrap();
    }
    expect_output(&w, &out, n, "\"title\": \"burst 19\"");

    let status = w.interrupt();
    assert!(status.success(), "exit {status:?}; stderr:\n{}", w.log());
}

#[test]
fn watch_is_idle_without_changes() {
    let dir = project("idle");
    let out = dir.join("out.json");
    let w = Watcher::start(&dir);
    expect_output(&w, &out, 0, "\"title\": \"v0\"");
    // Writing the output and reading the inputs must not trigger a rebuild
    // (that would loop forever); changes to files nobody read neither.
    fs::write(dir.join("shared/notes.txt"), "unrelated").unwrap();
    fs::write(dir.join("other.ekonte"), storyboard("other")).unwrap();
    std::thread::sleep(5 * ekonte::watch::DEBOUNCE);
    assert_eq!(w.compiled(), 1, "{}", w.log());
    assert_eq!(w.failed(), 0, "{}", w.log());
}

#[test]
fn watch_rebuilds_when_the_motion_library_changes() {
    let dir = project("library");
    fs::create_dir_all(dir.join("motions")).unwrap();
    let text = storyboard("v0").replace("fps 30\n", "fps 30\nlibrary \"motions\"\n");
    fs::write(dir.join("scene.ekonte"), text).unwrap();
    let out = dir.join("out.json");
    let w = Watcher::start(&dir);
    expect_output(&w, &out, 0, "\"kind\": \"folder\"");
    let n = w.compiled();
    // Not read by the library: other files, subfolders (a cache is written
    // there during a build; it must not start the next one).
    fs::write(dir.join("motions/notes.txt"), "unrelated").unwrap();
    fs::create_dir_all(dir.join("motions/old")).unwrap();
    fs::write(dir.join("motions/old/walk.bvh"), "HIERARCHY\n").unwrap();
    std::thread::sleep(5 * ekonte::watch::DEBOUNCE);
    assert_eq!(w.compiled(), n, "{}", w.log());
    fs::write(dir.join("motions/walk.bvh"), "HIERARCHY\n").unwrap();
    w.wait_for("a rebuild after a new clip", || w.compiled() > n);
    let n = w.compiled();
    fs::write(dir.join("motions/labels.txt"), "walk walk normal\n").unwrap();
    w.wait_for("a rebuild after new labels", || w.compiled() > n);
}

#[test]
fn watch_notices_a_missing_library_created() {
    let dir = project("missing-library");
    let text = storyboard("v0").replace("fps 30\n", "fps 30\nlibrary \"motions\"\n");
    fs::write(dir.join("scene.ekonte"), text).unwrap();
    let out = dir.join("out.json");
    let w = Watcher::start(&dir);
    w.wait_for("the missing library reported", || w.failed() > 0);
    assert!(w.log().contains("E0106"), "{}", w.log());
    fs::create_dir(dir.join("motions")).unwrap();
    expect_output(&w, &out, 0, "\"kind\": \"folder\"");
}

#[test]
fn watch_follows_a_folder_removed_and_recreated() {
    let dir = project("folder");
    let out = dir.join("out.json");
    let panels = dir.join("panels");
    let w = Watcher::start(&dir);
    expect_output(&w, &out, 0, "\"title\": \"v0\"");

    // Removed for a while: the loss is reported, the return noticed.
    let f = w.failed();
    fs::remove_dir_all(&panels).unwrap();
    w.wait_for("the missing sketch reported", || w.failed() > f);
    let n = w.compiled();
    fs::create_dir(&panels).unwrap();
    fs::write(panels.join("aki.svg"), SKETCH).unwrap();
    w.wait_for("a rebuild with the sketch back", || w.compiled() > n);

    // Replaced at once, as a checkout or a copy does.
    let n = w.compiled();
    fs::remove_dir_all(&panels).unwrap();
    fs::create_dir(&panels).unwrap();
    fs::write(panels.join("aki.svg"), SKETCH).unwrap();
    w.wait_for("a rebuild after the replacement", || w.compiled() > n);

    // Replaced by a rename, as some tools do: a new folder moved over it.
    let n = w.compiled();
    let fresh = dir.join("panels.new");
    fs::create_dir(&fresh).unwrap();
    fs::write(fresh.join("aki.svg"), SKETCH.replace("225,140", "229,139")).unwrap();
    fs::rename(&panels, dir.join("panels.old")).unwrap();
    fs::rename(&fresh, &panels).unwrap();
    expect_output(&w, &out, n, "229.0");
    // Changes in the old folder, under its new name, are not inputs. (The
    // renames may have come in two batches: let their rebuilds finish.)
    let n = w.settle();
    fs::write(dir.join("panels.old/aki.svg"), "stale").unwrap();
    std::thread::sleep(5 * ekonte::watch::DEBOUNCE);
    assert_eq!(w.compiled(), n, "{}", w.log());

    // The new folder is watched, not the dead one.
    let f = w.failed();
    fs::remove_file(panels.join("aki.svg")).unwrap();
    w.wait_for("the sketch removed again", || w.failed() > f);
}

#[test]
fn watch_notices_a_missing_include_created() {
    let dir = project("missing");
    let out = dir.join("out.json");
    let cast = dir.join("shared/cast.ekonte");
    fs::remove_file(&cast).unwrap();
    let w = Watcher::start(&dir);
    w.wait_for("the missing include reported", || w.failed() > 0);
    assert!(w.log().contains("E0101"), "{}", w.log());
    assert!(!out.exists(), "nothing is written on failure");

    // Created: compiled at last.
    fs::write(&cast, CAST).unwrap();
    expect_output(&w, &out, 0, "\"title\": \"v0\"");

    // Another include, in a folder that does not exist yet either.
    let n = w.compiled();
    let f = w.failed();
    let scene = storyboard("v1").replace(
        "include \"shared/cast.ekonte\"\n",
        "include \"shared/cast.ekonte\"\ninclude \"more/deeper/extra.ekonte\"\n",
    );
    fs::write(dir.join("scene.ekonte"), scene).unwrap();
    w.wait_for("the second missing include reported", || w.failed() > f);
    fs::create_dir_all(dir.join("more/deeper")).unwrap();
    fs::write(dir.join("more/deeper/extra.ekonte"), "// nothing yet\n").unwrap();
    expect_output(&w, &out, n, "\"title\": \"v1\"");
}

#[test]
fn watch_notices_a_missing_sketch_created_by_rename() {
    let dir = project("missing-sketch");
    let out = dir.join("out.json");
    let sketch = dir.join("panels/aki.svg");
    fs::remove_file(&sketch).unwrap();
    let w = Watcher::start(&dir);
    w.wait_for("the missing sketch reported", || w.failed() > 0);
    assert!(w.log().contains("E0104"), "{}", w.log());
    // Saved the way many editors do: a temporary file renamed into place.
    let tmp = dir.join("panels/.aki.svg.tmp");
    fs::write(&tmp, SKETCH).unwrap();
    fs::rename(&tmp, &sketch).unwrap();
    expect_output(&w, &out, 0, "aki.svg");
}

#[test]
fn watch_rebuilds_the_animation_when_a_broken_clip_is_removed() {
    let dir = project("clips");
    let motions = dir.join("motions");
    fs::create_dir_all(&motions).unwrap();
    for (name, text) in ekonte::stdlib::MOTIONS {
        if name.contains("_walk_") || name.contains("_idle_") {
            fs::write(motions.join(name), text).unwrap();
        }
    }
    fs::write(motions.join("broken.bvh"), "HIERARCHY\n").unwrap();
    let text = storyboard("v0").replace("fps 30\n", "fps 30\nlibrary \"motions\"\n");
    fs::write(dir.join("scene.ekonte"), text).unwrap();
    let out = dir.join("out.glb");
    let w = Watcher::start_to(&dir, "out.glb");
    // The broken clip is skipped with a warning; the others animate.
    w.wait_for("the broken clip reported and the rest built", || {
        w.compiled() > 0 && out.is_file() && w.log().contains("W0530")
    });
    // The clip removed: the library is read again.
    let n = w.compiled();
    fs::remove_file(motions.join("broken.bvh")).unwrap();
    w.wait_for("a rebuild without the broken clip", || w.compiled() > n);
    assert!(
        w.log().contains("changed: motions/broken.bvh"),
        "{}",
        w.log()
    );
    // A clip edited after a good build rebuilds too.
    let n = w.compiled();
    let walk = ekonte::stdlib::MOTIONS
        .iter()
        .find(|(name, _)| name.contains("_walk_"))
        .unwrap();
    fs::write(motions.join(walk.0), walk.1).unwrap();
    w.wait_for("a rebuild after a clip was saved", || w.compiled() > n);
}

#[test]
fn watch_keeps_a_good_output_over_a_transient_empty_save() {
    let dir = project("truncated");
    let out = dir.join("out.json");
    let w = Watcher::start(&dir);
    expect_output(&w, &out, 0, "\"title\": \"v0\"");
    // An editor that truncates, then writes 300 ms later.
    let (n, f) = (w.compiled(), w.failed());
    fs::write(dir.join("scene.ekonte"), "").unwrap();
    w.wait_for("the empty save reported", || {
        w.compiled() > n || w.failed() > f
    });
    assert!(read(&out).contains("\"title\": \"v0\""), "{}", w.log());
    assert!(w.log().contains("W0103"), "{}", w.log());
    std::thread::sleep(Duration::from_millis(300));
    fs::write(dir.join("scene.ekonte"), storyboard("v1")).unwrap();
    expect_output(&w, &out, n, "\"title\": \"v1\"");
}

#[test]
fn watch_follows_edits_to_the_target_of_a_symlinked_storyboard() {
    let dir = project("symlinked");
    let real = dir.join("real");
    fs::create_dir_all(&real).unwrap();
    fs::rename(dir.join("scene.ekonte"), real.join("scene.ekonte")).unwrap();
    // The include is relative to the link's folder, where it is read from.
    std::os::unix::fs::symlink(real.join("scene.ekonte"), dir.join("scene.ekonte")).unwrap();
    let out = dir.join("out.json");
    let w = Watcher::start(&dir);
    expect_output(&w, &out, 0, "\"title\": \"v0\"");
    let n = w.compiled();
    fs::write(real.join("scene.ekonte"), storyboard("v1")).unwrap();
    expect_output(&w, &out, n, "\"title\": \"v1\"");
}

#[test]
fn watch_compiles_the_new_folder_when_the_one_it_started_in_is_replaced() {
    let dir = project("replaced");
    let w = Watcher::start(&dir);
    expect_output(&w, &dir.join("out.json"), 0, "\"title\": \"v0\"");
    // A fresh copy renamed over the folder, as a checkout or a sync does.
    let fresh = project("replaced-fresh");
    fs::write(fresh.join("scene.ekonte"), storyboard("v1")).unwrap();
    let old = dir.with_file_name("watch-replaced-old");
    let _ = fs::remove_dir_all(&old);
    fs::rename(&dir, &old).unwrap();
    fs::rename(&fresh, &dir).unwrap();
    // Touch the new storyboard once the folder is in place, in case the
    // rename of the folder itself went unseen.
    std::thread::sleep(Duration::from_millis(300));
    fs::write(dir.join("scene.ekonte"), storyboard("v2")).unwrap();
    w.wait_for("the new folder compiled", || {
        read(&dir.join("out.json")).contains("\"title\": \"v2\"")
    });
}
