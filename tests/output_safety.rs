//! What `ekonte build`, `check`, `sheet` and `fmt` do with a hostile or
//! clumsy file system: an output that is an input or another output, a
//! device or a FIFO as an output or a source, a write that fails half-way,
//! temporary files of a killed run, permissions, and a full stdout.
#![cfg(unix)]

mod emit_common;

use emit_common::scratch;
use std::ffi::OsStr;
use std::os::unix::fs::{FileTypeExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// A copy of `examples/` in a fresh scratch folder.
fn examples_copy(name: &str) -> PathBuf {
    let dir = scratch(name);
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    copy_dir(&src, &dir);
    dir
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &to.join(e.file_name()));
        } else {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// `ekonte ARGS…` run in `dir`, killed (and the test failed) after 60 s.
fn run_in(dir: &Path, args: &[&str]) -> Output {
    run_with(dir, args, Stdio::piped())
}

fn run_with(dir: &Path, args: &[&str], stdout: Stdio) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ekonte"))
        .args(args.iter().map(OsStr::new))
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(60) {
            child.kill().unwrap();
            panic!("ekonte {args:?} hung");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Every file in `dir` (not below), with its bytes.
fn contents(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap();
            (p, bytes)
        })
        .collect();
    out.sort();
    out
}

fn mkfifo(path: &Path) {
    let ok = Command::new("mkfifo").arg(path).status().unwrap().success();
    assert!(ok, "mkfifo {}", path.display());
}

#[test]
fn outputs_that_are_inputs_of_the_compile_are_refused() {
    let dir = examples_copy("safety_inputs");
    let cases: [&[&str]; 6] = [
        &["build", "dialogue.ekonte", "--vtt", "dialogue.ekonte"],
        &["build", "ballet.ekonte", "--bvh", "./ballet.ekonte"],
        &[
            "build",
            "dialogue.ekonte",
            "--emit",
            "board",
            "-o",
            "dialogue.ekonte",
        ],
        &["build", "dialogue.ekonte", "--vtt", "shared/duo.ekonte"],
        &["build", "ballet.ekonte", "--bvh", "panels/arabesque.svg"],
        &["sheet", "ballet.ekonte", "-o", "panels/../ballet.ekonte"],
    ];
    let before = (
        contents(&dir),
        contents(&dir.join("shared")),
        contents(&dir.join("panels")),
    );
    for args in cases {
        let out = run_in(&dir, args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("error[E0901]") && err.contains("an input"),
            "{args:?}: {err}"
        );
        let after = (
            contents(&dir),
            contents(&dir.join("shared")),
            contents(&dir.join("panels")),
        );
        assert!(before == after, "{args:?} wrote something");
    }
}

#[test]
fn outputs_that_are_each_other_are_refused() {
    let dir = examples_copy("safety_collide");
    let before = contents(&dir);
    for args in [
        ["build", "walk.ekonte", "-o", "x.glb", "--bvh", "x.glb"],
        ["build", "walk.ekonte", "-o", "x.gltf", "--bvh", "x.bin"],
        ["build", "walk.ekonte", "-o", "x.glb", "--vtt", "./x.glb"],
    ] {
        let out = run_in(&dir, &args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("error[E0902]"), "{args:?}: {err}");
        assert!(contents(&dir) == before, "{args:?} wrote something");
    }
}

#[test]
fn devices_fifos_and_folders_are_not_outputs() {
    let dir = examples_copy("safety_devices");
    mkfifo(&dir.join("pipe.vtt"));
    let made = Command::new("mknod")
        .args(["null.bvh", "c", "1", "3"])
        .current_dir(&dir)
        .status()
        .unwrap()
        .success();
    std::fs::create_dir(dir.join("folder.json")).unwrap();
    let mut cases = vec![
        vec!["build", "walk.ekonte", "-o", "w.glb", "--vtt", "pipe.vtt"],
        vec!["build", "walk.ekonte", "--emit", "board", "-o", "pipe.vtt"],
        vec![
            "build",
            "walk.ekonte",
            "--emit",
            "board",
            "-o",
            "folder.json",
        ],
        vec!["sheet", "walk.ekonte", "-o", "pipe.vtt"],
    ];
    if made {
        // As root: a copy of /dev/null.
        cases.push(vec!["build", "walk.ekonte", "--bvh", "null.bvh"]);
    }
    for args in cases {
        let out = run_in(&dir, &args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("error[E0903]"), "{args:?}: {err}");
        assert!(!dir.join("w.glb").exists(), "{args:?} wrote the glTF");
    }
    let kind = |n: &str| std::fs::symlink_metadata(dir.join(n)).unwrap().file_type();
    assert!(kind("pipe.vtt").is_fifo());
    assert!(kind("folder.json").is_dir());
    if made {
        assert!(kind("null.bvh").is_char_device());
    }
}

#[test]
fn a_failed_write_replaces_no_output() {
    let dir = examples_copy("safety_set");
    std::fs::write(dir.join("walk.glb"), "old glb").unwrap();
    let out = run_in(
        &dir,
        &[
            "build",
            "walk.ekonte",
            "-o",
            "walk.glb",
            "--vtt",
            "no/such/folder/walk.vtt",
        ],
    );
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("error[E0904]"), "{err}");
    assert_eq!(std::fs::read(dir.join("walk.glb")).unwrap(), b"old glb");
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}

#[test]
fn temporary_files_of_a_killed_run_are_removed() {
    let dir = examples_copy("safety_stale");
    let stale = dir.join(format!("{}walk.glb.k1ll3d.tmp", ekonte::disk::TEMP_PREFIX));
    std::fs::write(&stale, vec![0u8; 4096]).unwrap();
    let long_ago = std::time::SystemTime::now() - Duration::from_secs(3600);
    std::fs::File::options()
        .write(true)
        .open(&stale)
        .unwrap()
        .set_modified(long_ago)
        .unwrap();
    let out = run_in(&dir, &["build", "walk.ekonte", "-o", "walk.glb"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(dir.join("walk.glb").is_file());
    assert!(!stale.exists(), "the stale temporary file is still there");
}

#[test]
fn replaced_outputs_keep_their_permissions() {
    let dir = examples_copy("safety_mode");
    for (name, mode) in [("walk.vtt", 0o444), ("walk.board.json", 0o640)] {
        let path = dir.join(name);
        std::fs::write(&path, "old").unwrap();
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(mode)).unwrap();
    }
    let out = run_in(
        &dir,
        &[
            "build",
            "walk.ekonte",
            "--emit",
            "board",
            "-o",
            "walk.board.json",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let out = run_in(
        &dir,
        &[
            "build",
            "walk.ekonte",
            "-o",
            "walk.glb",
            "--vtt",
            "walk.vtt",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    for (name, mode) in [("walk.vtt", 0o444), ("walk.board.json", 0o640)] {
        let m = std::fs::metadata(dir.join(name)).unwrap();
        assert_ne!(
            std::fs::read(dir.join(name)).unwrap(),
            b"old",
            "{name} replaced"
        );
        assert_eq!(m.permissions().mode() & 0o777, mode, "{name}");
    }
}

#[test]
fn a_symlink_at_the_old_temporary_name_is_not_followed() {
    // The old writer opened `.NAME.PID.tmp` with O_TRUNC, following links.
    let dir = scratch("safety_symlink");
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "precious").unwrap();
    let out = dir.join("out.txt");
    let planted = dir.join(format!(".out.txt.{}.tmp", std::process::id()));
    std::os::unix::fs::symlink(&victim, &planted).unwrap();
    ekonte::disk::write_file(&out, b"output").unwrap();
    assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
    assert_eq!(std::fs::read(&out).unwrap(), b"output");
    assert!(std::fs::symlink_metadata(&planted)
        .unwrap()
        .file_type()
        .is_symlink());
}

fn dev_full() -> Stdio {
    Stdio::from(
        std::fs::File::options()
            .write(true)
            .open("/dev/full")
            .unwrap(),
    )
}

#[test]
fn a_full_stdout_or_stderr_is_exit_2_not_a_panic() {
    let dir = examples_copy("safety_full");
    for args in [
        vec!["check", "--format", "json", "walk.ekonte"],
        vec!["build", "walk.ekonte", "--emit", "board", "-o", "-"],
        vec!["build", "walk.ekonte", "-o", "-"],
        vec![
            "build",
            "walk.ekonte",
            "--format",
            "json",
            "--emit",
            "board",
            "-o",
            "b.json",
        ],
        vec!["sheet", "walk.ekonte", "-o", "-"],
    ] {
        let out = run_with(&dir, &args, dev_full());
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("cannot write to stdout"), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    // stderr full: `check` prints its report there.
    let out = Command::new(env!("CARGO_BIN_EXE_ekonte"))
        .args(["check", "walk.ekonte"])
        .current_dir(&dir)
        .stderr(dev_full())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn a_fifo_as_an_include_or_a_sketch_is_refused_not_waited_for() {
    let dir = scratch("safety_fifo");
    mkfifo(&dir.join("shared.ekonte"));
    mkfifo(&dir.join("pose.svg"));
    std::fs::write(
        dir.join("scene.ekonte"),
        "include \"shared.ekonte\"\ncast {\n  mika: humanoid(height: 1.65m)\n}\n\
         panel \"A\" 1s {\n  camera full front\n  mika at (0m, 0m) facing right\n  mika sketch \"pose.svg#mika\"\n}\n",
    )
    .unwrap();
    let out = run_in(&dir, &["check", "scene.ekonte"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("error[E0101]") && err.contains("named pipe"),
        "{err}"
    );
    assert!(err.contains("error[E0701]"), "{err}");
    // The main file was already refused: still so, with the reason.
    let out = run_in(&dir, &["check", "shared.ekonte"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("named pipe"), "{}", stderr(&out));
}

#[test]
fn library_dot_works_beside_a_storyboard_named_by_its_bare_name() {
    let dir = scratch("safety_library_dot");
    std::fs::write(
        dir.join("scene.ekonte"),
        "library \".\"\ncast {\n  mika: humanoid(height: 1.65m)\n}\n\
         panel \"A\" 1s {\n  camera full front\n  mika at (0m, 0m) facing right\n}\n",
    )
    .unwrap();
    // A clip in the folder: check looks into it as build does (E0534 for none).
    let (_, walk) = ekonte::stdlib::MOTIONS
        .iter()
        .find(|(name, _)| name.contains("_walk_normal_"))
        .unwrap();
    std::fs::write(dir.join("walk.bvh"), walk).unwrap();
    let out = run_in(&dir, &["check", "scene.ekonte"]);
    let err = stderr(&out);
    assert!(!err.contains("E0106"), "{err}");
    assert_eq!(out.status.code(), Some(0), "{err}");
}
