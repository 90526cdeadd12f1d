//! Printing that never panics: `println!` and `eprintln!` panic when the
//! stream cannot be written (`> /dev/full`, a closed pipe), so the commands
//! print through [`stdout!`], [`stdoutln!`], [`stderr!`] and [`stderrln!`]
//! instead. A failed write is remembered, and [`finish`] turns it into exit
//! code 2 with a message, so that output lost to a full disk never looks
//! like success.

use std::io::Write;
use std::process::ExitCode;
use std::sync::Mutex;

/// The first write that failed, and on which stream.
static FAILED: Mutex<Option<(&'static str, std::io::ErrorKind, String)>> = Mutex::new(None);

fn remember(stream: &'static str, e: std::io::Error) {
    let mut failed = FAILED.lock().unwrap_or_else(|p| p.into_inner());
    if failed.is_none() {
        *failed = Some((stream, e.kind(), e.to_string()));
    }
}

/// Writes formatted text to stdout, remembering a failure.
pub(crate) fn print_stdout(args: std::fmt::Arguments) {
    if let Err(e) = std::io::stdout().lock().write_fmt(args) {
        remember("stdout", e);
    }
}

/// Writes bytes to stdout (`-o -`), remembering a failure.
pub(crate) fn write_stdout(bytes: &[u8]) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(bytes).and_then(|()| out.flush()) {
        remember("stdout", e);
    }
}

/// Writes formatted text to stderr, remembering a failure.
pub(crate) fn print_stderr(args: std::fmt::Arguments) {
    if let Err(e) = std::io::stderr().lock().write_fmt(args) {
        remember("stderr", e);
    }
}

/// The command's exit code: `code`, unless writing stdout or stderr failed
/// (or fails now, as stdout is flushed), which is exit code 2 with a
/// message on stderr (if stderr still takes it).
pub(crate) fn finish(code: ExitCode) -> ExitCode {
    if let Err(e) = std::io::stdout().lock().flush() {
        remember("stdout", e);
    }
    let failed = FAILED.lock().unwrap_or_else(|p| p.into_inner()).take();
    match failed {
        None => code,
        Some((stream, _, reason)) => {
            let reason = reason
                .split(" (os error")
                .next()
                .unwrap_or(&reason)
                .to_string();
            let _ = writeln!(
                std::io::stderr(),
                "error: cannot write to {stream}: {reason}; the output is incomplete"
            );
            ExitCode::from(2)
        }
    }
}

/// `print!` that never panics (see the module doc).
macro_rules! stdout {
    ($($t:tt)*) => { $crate::cli::stdio::print_stdout(format_args!($($t)*)) };
}

/// `println!` that never panics (see the module doc).
macro_rules! stdoutln {
    () => { $crate::cli::stdio::print_stdout(format_args!("\n")) };
    ($($t:tt)*) => { $crate::cli::stdio::print_stdout(format_args!("{}\n", format_args!($($t)*))) };
}

/// `eprint!` that never panics (see the module doc).
macro_rules! stderr {
    ($($t:tt)*) => { $crate::cli::stdio::print_stderr(format_args!($($t)*)) };
}

/// `eprintln!` that never panics (see the module doc).
macro_rules! stderrln {
    () => { $crate::cli::stdio::print_stderr(format_args!("\n")) };
    ($($t:tt)*) => { $crate::cli::stdio::print_stderr(format_args!("{}\n", format_args!($($t)*))) };
}
