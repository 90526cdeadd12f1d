//! Hostile and broken input through the real binary.
//!
//! Every input must be refused with exit code 1 (not 101, a panic; not 2, a
//! usage error), a diagnostic with a code on stderr, within a wall-clock
//! limit, and without writing anything: `build -o OUT` must leave no `OUT`
//! (and no temporary file beside it).

use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The longest any run may take before it counts as a hang.
const LIMIT: Duration = Duration::from_secs(20);

/// A fresh scratch folder for one test, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir =
            std::env::temp_dir().join(format!("ekonte-bad-input-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("can create a scratch folder");
        Scratch(dir)
    }

    fn write(&self, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
        let path = self.0.join(name);
        fs::write(&path, bytes).expect("can write a scratch file");
        path
    }

    /// The names of the files in the folder, sorted.
    fn listing(&self) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(&self.0)
            .expect("scratch folder exists")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// What a run of the binary did.
struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

/// Runs `ekonte ARGS…`, killing it and failing the test if it takes longer
/// than [`LIMIT`].
fn ekonte(args: &[&std::ffi::OsStr]) -> Run {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ekonte"))
        .args(args)
        .env("NO_COLOR", "1")
        .env("COLUMNS", "80")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    // Drain the pipes on threads so a chatty child cannot block on them.
    let mut out = child.stdout.take().expect("piped stdout");
    let mut err = child.stderr.take().expect("piped stderr");
    let out = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = out.read_to_end(&mut s);
        s
    });
    let err = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = err.read_to_end(&mut s);
        s
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("can wait for the child") {
            break status;
        }
        if start.elapsed() > LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("`ekonte {args:?}` ran longer than {LIMIT:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    Run {
        code: status.code(),
        stdout: String::from_utf8_lossy(&out.join().expect("stdout reader")).into_owned(),
        stderr: String::from_utf8_lossy(&err.join().expect("stderr reader")).into_owned(),
    }
}

/// Whether `text` holds a rendered diagnostic with `code` (`error[E0002]`).
fn has_code(text: &str, code: &str) -> bool {
    text.contains(&format!("error[{code}]"))
}

/// Checks and builds `input` (a file in `scratch`): both must exit 1 with
/// `code` reported, and the build must write nothing.
fn refused(scratch: &Scratch, input: &Path, code: &str) {
    let before = scratch.listing();

    let check = ekonte(&["check".as_ref(), input.as_os_str()]);
    assert_eq!(
        check.code,
        Some(1),
        "check of {} should exit 1; stderr:\n{}",
        input.display(),
        check.stderr
    );
    assert!(
        has_code(&check.stderr, code),
        "check of {} should report {code}; stderr:\n{}",
        input.display(),
        check.stderr
    );

    let out = scratch.0.join("out.board.json");
    let build = ekonte(&[
        "build".as_ref(),
        input.as_os_str(),
        "--emit".as_ref(),
        "board".as_ref(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(
        build.code,
        Some(1),
        "build of {} should exit 1; stderr:\n{}",
        input.display(),
        build.stderr
    );
    assert!(
        has_code(&build.stderr, code),
        "build of {} should report {code}; stderr:\n{}",
        input.display(),
        build.stderr
    );
    assert!(build.stdout.is_empty(), "build printed to stdout");
    assert!(
        !out.exists(),
        "build wrote {} despite errors",
        out.display()
    );
    assert_eq!(scratch.listing(), before, "build left files behind");

    let json = ekonte(&[
        "check".as_ref(),
        "--format".as_ref(),
        "json".as_ref(),
        input.as_os_str(),
    ]);
    assert_eq!(json.code, Some(1), "check --format json should exit 1");
    assert!(
        json.stdout.contains(&format!("\"code\": \"{code}\"")),
        "JSON output should hold {code}:\n{}",
        json.stdout
    );
}

/// A small storyboard that builds, to be broken in different ways.
const GOOD: &str = "\
title \"Crossing\"
fps 30

cast {
  mika: humanoid(height: 1.65m)
}

panel \"Enter\" 2s {
  camera full front
  mika at (-2m, 0m) facing right
}
";

/// The control: a good storyboard checks and builds, so the refusals below
/// are about the input and not a broken binary.
#[test]
fn good_input_builds() {
    let s = Scratch::new("good");
    let input = s.write("good.ekonte", GOOD);
    let check = ekonte(&["check".as_ref(), input.as_os_str()]);
    assert_eq!(check.code, Some(0), "stderr:\n{}", check.stderr);
    let out = s.0.join("good.board.json");
    let build = ekonte(&[
        "build".as_ref(),
        input.as_os_str(),
        "--emit".as_ref(),
        "board".as_ref(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(build.code, Some(0), "stderr:\n{}", build.stderr);
    assert!(out.is_file(), "build wrote no board");
}

#[test]
fn binary_garbage() {
    let s = Scratch::new("garbage");
    // Bytes from a fixed linear congruential generator: reproducible noise.
    let mut x: u32 = 0x2545_f491;
    let bytes: Vec<u8> = (0..64 * 1024)
        .map(|_| {
            x = x.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (x >> 24) as u8
        })
        .collect();
    let input = s.write("garbage.ekonte", bytes);
    refused(&s, &input, "E0002");
}

#[test]
fn invalid_utf8() {
    let s = Scratch::new("utf8");
    let input = s.write("latin1.ekonte", b"title \"Caf\xe9\"\nfps 30\n");
    refused(&s, &input, "E0002");
}

#[test]
fn nul_bytes() {
    let s = Scratch::new("nul");
    let input = s.write(
        "nul.ekonte",
        GOOD.replace("fps 30", "fps 3\u{0}0\u{0}\u{0}"),
    );
    refused(&s, &input, "E0003");
}

#[test]
fn ten_megabyte_line() {
    let s = Scratch::new("huge-line");
    let mut text = String::from("title \"");
    text.push_str(&"x".repeat(10 * 1024 * 1024));
    text.push_str("\"\n");
    let input = s.write("huge.ekonte", text);
    refused(&s, &input, "E0001");
    // The reader stops past the limit: no size it did not see is claimed.
    let check = ekonte(&["check".as_ref(), input.as_os_str()]);
    assert!(!check.stderr.contains("8388609"), "{}", check.stderr);
}

#[test]
fn deeply_nested_braces() {
    let s = Scratch::new("nesting");
    let text = format!("panel 1s {}{}\n", "{".repeat(100_000), "}".repeat(100_000));
    let input = s.write("nested.ekonte", text);
    refused(&s, &input, "E0005");
    // Unbalanced too: only opening braces.
    let input = s.write("open.ekonte", "{".repeat(100_000));
    refused(&s, &input, "E0005");
}

#[test]
fn unterminated_strings() {
    let s = Scratch::new("strings");
    let input = s.write(
        "strings.ekonte",
        GOOD.replace("\"Crossing\"", "\"Crossing")
            .replace("\"Enter\"", "\"Enter"),
    );
    refused(&s, &input, "E0004");
    let input = s.write("eof.ekonte", "title \"no end");
    refused(&s, &input, "E0004");
}

#[test]
fn number_too_large() {
    let s = Scratch::new("huge-number");
    let input = s.write("huge.ekonte", GOOD.replace("1.65m", "1e999999m"));
    refused(&s, &input, "E0008");
    let input = s.write(
        "long.ekonte",
        GOOD.replace("2s", &format!("{}s", "9".repeat(400))),
    );
    refused(&s, &input, "E0008");
}

#[test]
fn nan_where_a_number_goes() {
    let s = Scratch::new("nan");
    let input = s.write("nan.ekonte", GOOD.replace("fps 30", "fps NaN"));
    refused(&s, &input, "E0012");
    let input = s.write("nan-point.ekonte", GOOD.replace("(-2m, 0m)", "(NaN, inf)"));
    refused(&s, &input, "E0012");
}

#[test]
fn include_of_a_missing_file() {
    let s = Scratch::new("include-missing");
    let input = s.write(
        "main.ekonte",
        format!("include \"no-such-file.ekonte\"\n{GOOD}"),
    );
    refused(&s, &input, "E0101");
}

#[test]
fn include_cycle() {
    let s = Scratch::new("include-cycle");
    s.write("a.ekonte", "include \"b.ekonte\"\n");
    s.write("b.ekonte", "include \"a.ekonte\"\n");
    let input = s.write("main.ekonte", format!("include \"a.ekonte\"\n{GOOD}"));
    refused(&s, &input, "E0102");
    // A file that includes itself.
    let input = s.write("self.ekonte", "include \"self.ekonte\"\n");
    refused(&s, &input, "E0102");
}

#[test]
fn billion_second_panel() {
    let s = Scratch::new("long-panel");
    let input = s.write("long.ekonte", GOOD.replace("2s", "1000000000s"));
    refused(&s, &input, "E0402");
    let input = s.write("frames.ekonte", GOOD.replace("2s", "1e9 frames"));
    refused(&s, &input, "E0402");
}

#[test]
fn missing_input_file_is_a_usage_error() {
    let s = Scratch::new("missing");
    let input = s.0.join("nowhere.ekonte");
    let check = ekonte(&["check".as_ref(), input.as_os_str()]);
    assert_eq!(check.code, Some(2), "stderr:\n{}", check.stderr);
    assert!(check.stderr.contains("nowhere.ekonte"), "{}", check.stderr);
    let out = s.0.join("out.json");
    let build = ekonte(&[
        "build".as_ref(),
        input.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(build.code, Some(2), "stderr:\n{}", build.stderr);
    assert!(!out.exists());
    // A folder is not a storyboard either.
    let dir = ekonte(&["check".as_ref(), s.0.as_os_str()]);
    assert_eq!(dir.code, Some(2), "stderr:\n{}", dir.stderr);
}

/// Not bad input: editors may start a UTF-8 file with a byte-order mark, or
/// end its lines with CR LF.
#[test]
fn byte_order_mark_and_crlf_are_accepted() {
    let s = Scratch::new("bom");
    let input = s.write("bom.ekonte", format!("\u{feff}{GOOD}"));
    let check = ekonte(&["check".as_ref(), input.as_os_str()]);
    assert_eq!(check.code, Some(0), "stderr:\n{}", check.stderr);
    let input = s.write("crlf.ekonte", GOOD.replace('\n', "\r\n"));
    let check = ekonte(&["check".as_ref(), input.as_os_str()]);
    assert_eq!(check.code, Some(0), "stderr:\n{}", check.stderr);
}

/// `ekonte fmt` on a file it cannot parse reports why, exits 1 and leaves
/// the file exactly as it was.
#[test]
fn fmt_leaves_unparsable_files_alone() {
    let s = Scratch::new("fmt");
    let inputs: [(&str, Vec<u8>, &str); 4] = [
        ("utf8.ekonte", b"title \"Caf\xe9\"\n".to_vec(), "E0002"),
        ("nul.ekonte", b"fps 3\x000\n".to_vec(), "E0003"),
        ("string.ekonte", b"title \"open\n".to_vec(), "E0004"),
        ("nested.ekonte", "{".repeat(100_000).into_bytes(), "E0005"),
    ];
    for (name, bytes, code) in inputs {
        let input = s.write(name, &bytes);
        let before = s.listing();
        let run = ekonte(&["fmt".as_ref(), input.as_os_str()]);
        assert_eq!(run.code, Some(1), "fmt {name}; stderr:\n{}", run.stderr);
        assert!(has_code(&run.stderr, code), "fmt {name}:\n{}", run.stderr);
        assert_eq!(
            fs::read(&input).expect("still there"),
            bytes,
            "fmt changed {name}"
        );
        assert_eq!(s.listing(), before, "fmt left files behind");
    }
}

/// 300,000 unreadable lines: the first ones are explained, the rest
/// counted, so memory and output stay bounded.
#[test]
fn hundreds_of_thousands_of_bad_lines() {
    let s = Scratch::new("bad-lines");
    let input = s.write("lines.ekonte", "x\n".repeat(300_000));
    refused(&s, &input, "E0011");
    let check = ekonte(&["check".as_ref(), input.as_os_str()]);
    assert!(
        check.stderr.contains("more lines could not be read"),
        "{}",
        &check.stderr[check.stderr.len().saturating_sub(2000)..]
    );
    assert!(
        check.stderr.len() < 1_000_000,
        "{} bytes of diagnostics",
        check.stderr.len()
    );
    // A line of a million stray braces is one problem, shown once.
    let input = s.write("braces.ekonte", "}".repeat(1_000_000));
    refused(&s, &input, "E0007");
    let check = ekonte(&["check".as_ref(), input.as_os_str()]);
    assert!(
        check.stderr.len() < 3_000_000,
        "{} bytes of diagnostics",
        check.stderr.len()
    );
}
