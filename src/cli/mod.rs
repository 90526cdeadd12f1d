//! The command-line interface. Each subcommand lives in its own file; this
//! one holds the argument types and turns results into exit codes:
//! 0 clean (warnings allowed), 1 errors in the sources, 2 usage or I/O problems.

mod compile;
pub mod eval;
pub mod ica;
pub mod library;

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

/// ekonte turns storyboards written as text into 3D character animation.
///
/// A storyboard (`.ekonte`) lists panels; each panel has a camera, stick
/// figures drawn as strokes of points or SVG sketches, dialogue and stage
/// directions. ekonte checks it, lifts every figure to a 3D key pose and fills
/// the motion between panels from a motion-capture library.
///
/// Start with `ekonte check examples/walk.ekonte`, then
/// `ekonte build examples/walk.ekonte --emit board -o walk.json`.
#[derive(Debug, Parser)]
#[command(
    name = "ekonte",
    version,
    propagate_version = true,
    max_term_width = 100
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Check storyboards and report every problem found, without writing anything.
    ///
    /// Exit code 0 when clean (warnings allowed), 1 when a source has errors,
    /// 2 when a file cannot be read.
    Check(CheckArgs),
    /// Compile a storyboard and write its output.
    Build(BuildArgs),
    /// Rewrite storyboards in the one canonical layout (comments are kept).
    Fmt(FmtArgs),
    /// Fit an ICA feature space on a raw T×n matrix in a `.npy` file.
    Ica(ica::IcaArgs),
    /// Build or inspect a motion library (a folder of BVH clips).
    Library(library::LibraryArgs),
    /// Run a benchmark of the brief's evaluation protocols.
    Eval(eval::EvalArgs),
}

/// How diagnostics are printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum Format {
    /// Human-readable reports with the source shown.
    #[default]
    Human,
    /// A JSON array of diagnostics on stdout, for editors.
    Json,
}

/// Arguments of `ekonte check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// Storyboard files to check.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// How to print diagnostics.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// What `ekonte build` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Emit {
    /// The checked storyboard (the typed Board) as JSON.
    Board,
}

/// Arguments of `ekonte build`.
#[derive(Debug, clap::Args)]
pub struct BuildArgs {
    /// The storyboard to compile.
    pub file: PathBuf,
    /// What to write.
    #[arg(long, value_enum, default_value = "board")]
    pub emit: Emit,
    /// Output file (`-` for stdout); defaults to the input with the emitted kind's extension.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// How to print diagnostics.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// Arguments of `ekonte fmt`.
#[derive(Debug, clap::Args)]
pub struct FmtArgs {
    /// Storyboard files to format in place.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Write nothing; exit 1 if any file is not formatted (for CI).
    #[arg(long)]
    pub check: bool,
    /// How to print diagnostics.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// Parses the command line and runs the subcommand.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Check(args) => compile::check(args),
        Command::Build(args) => compile::build(args),
        Command::Fmt(args) => compile::fmt(args),
        Command::Ica(args) => ica::run(args),
        Command::Library(args) => library::run(args),
        Command::Eval(args) => eval::run(args),
    }
}
