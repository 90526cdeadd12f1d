//! `ekonte explain CODE`: what a diagnostic code means, from [`crate::codes`].

use crate::codes::{lookup, CODES};
use std::process::ExitCode;

/// Arguments of `ekonte explain`.
#[derive(Debug, clap::Args)]
pub struct ExplainArgs {
    /// A diagnostic code such as `E0201`; without one, every code is listed.
    pub code: Option<String>,
}

/// Prints the explanation of one code (exit 2 for an unknown code), or the
/// whole table.
pub fn run(args: ExplainArgs) -> ExitCode {
    let Some(code) = args.code else {
        let mut out = String::new();
        for c in CODES {
            out.push_str(&format!("{}  {}\n", c.code, c.title));
        }
        return print_stdout(&out);
    };
    match lookup(&code) {
        Some(c) => print_stdout(&format!("{}: {}\n\n{}\n", c.code, c.title, c.explanation)),
        None => {
            eprintln!(
                "error: `{code}` is not a diagnostic code of ekonte; `ekonte explain` lists them"
            );
            ExitCode::from(2)
        }
    }
}

/// Writes `text` to stdout; exit 2 with a message when it cannot be written
/// (`> /dev/full`), never a panic.
fn print_stdout(text: &str) -> ExitCode {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: cannot write to stdout: {e}");
            ExitCode::from(2)
        }
    }
}
