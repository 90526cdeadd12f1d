//! `ekonte library`: build and inspect motion libraries.

use super::learn_style;
use std::process::ExitCode;

/// Arguments of `ekonte library`.
#[derive(Debug, clap::Args)]
pub struct LibraryArgs {
    /// What to do with the library.
    #[command(subcommand)]
    pub command: LibraryCommand,
}

/// The subcommands of `ekonte library` (room for `build` and `inspect`).
#[derive(Debug, clap::Subcommand)]
pub enum LibraryCommand {
    /// Derive a named style from labelled clips and print it in the
    /// storyboard language (`style tired { ic 1 gain … }`).
    LearnStyle(learn_style::LearnStyleArgs),
}

/// Runs `ekonte library`.
pub fn run(args: LibraryArgs) -> ExitCode {
    match args.command {
        LibraryCommand::LearnStyle(a) => learn_style::run(a),
    }
}
