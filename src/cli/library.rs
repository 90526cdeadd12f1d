//! `ekonte library`: build and inspect motion libraries.

use std::process::ExitCode;

/// Arguments of `ekonte library`.
#[derive(Debug, clap::Args)]
pub struct LibraryArgs {}

/// Runs `ekonte library`.
pub fn run(_args: LibraryArgs) -> ExitCode {
    ExitCode::from(2)
}
