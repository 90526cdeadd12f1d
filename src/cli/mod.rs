//! The command-line interface. Each subcommand lives in its own file; this
//! one holds the argument types and turns results into exit codes:
//! 0 clean (warnings allowed), 1 errors in the sources, 2 usage or I/O problems.

#[macro_use]
mod stdio;
mod compile;
pub mod eval;
pub mod eval_artefacts;
pub mod eval_framing;
pub mod eval_inbetween;
pub mod eval_storyboard;
pub mod eval_storyboard_cases;
pub mod explain;
pub mod export;
pub mod ica;
pub mod import;
pub mod learn_style;
pub mod library;
mod library_svg;
mod report;
pub mod settings;
pub mod sheet;
pub mod watch;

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
/// `ekonte build examples/walk.ekonte -o walk.glb`.
#[derive(Debug, Parser)]
#[command(
    name = "ekonte",
    version,
    propagate_version = true,
    max_term_width = 100,
    after_long_help = EXAMPLES
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

const EXAMPLES: &str = "\
Examples:
  ekonte check scene.ekonte              report every problem, write nothing
  ekonte check --format json *.ekonte    the same for an editor
  ekonte build scene.ekonte --emit board -o scene.json
  ekonte fmt --check scenes/*.ekonte     fail CI when a file is not formatted

A minimal storyboard:
  cast {
    mika: humanoid(height: 1.65m)
  }
  panel \"Enter\" 2s {
    camera full three-quarter
    mika at (-2m, 0m) facing right
    mika walks to (1m, 0m)
    say mika \"Hello.\"
  }

Every quantity has a unit (s ms frames, m cm mm, deg rad, px, %). The README
has a tour of the language; stdlib/*.ekonte lists the skeleton's joints and
limbs, the camera shots and angles, the poses and the styles.";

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
    /// Compile a storyboard, then recompile it on every save until Ctrl-C.
    Watch(watch::WatchArgs),
    /// Run a benchmark of the brief's evaluation protocols.
    Eval(eval::EvalArgs),
    /// Draw the storyboard sheet as SVG: every panel's drawing and pose.
    Sheet(sheet::SheetArgs),
    /// Explain a diagnostic code (`ekonte explain E0201`), or list them all.
    Explain(explain::ExplainArgs),
    /// Write the animatic's cut for an NLE: an OpenTimelineIO timeline
    /// (`--otio`) and/or a CMX 3600 EDL (`--edl`), one clip per panel.
    Export(export::ExportArgs),
    /// Turn a Fountain screenplay into a storyboard skeleton: a cast of the
    /// speaking characters, a panel per scene heading and action paragraph,
    /// dialogue as `say`, action as `direction`, durations from the dialogue.
    Import(import::ImportArgs),
    /// Run the Language Server on stdin and stdout, for editors
    /// (diagnostics, completion, hover, definitions, references, outline,
    /// formatting, quick fixes).
    Lsp,
    /// Print the stages' settings of a preset: every value with its unit
    /// and how it was chosen.
    Settings(settings::SettingsArgs),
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

/// What `ekonte build` writes as its main output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Emit {
    /// The animation as glTF 2.0 (`.glb`, or `.gltf` with a `.bin`).
    Gltf,
    /// The checked storyboard (the typed Board) as JSON.
    Board,
}

/// Arguments of `ekonte build`.
#[derive(Debug, clap::Args)]
pub struct BuildArgs {
    /// The storyboard to compile.
    pub file: PathBuf,
    /// What to write as the main output; glTF unless `--emit board`.
    #[arg(long, value_enum)]
    pub emit: Option<Emit>,
    /// Main output file: `.glb` or `.gltf` (+ `.bin`) for glTF, any name
    /// for the Board, `-` for stdout; defaults to the input with `.glb`
    /// (`.board.json` for the Board).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Also write each character's motion as BVH (with several characters,
    /// `OUT.bvh` becomes `OUT.NAME.bvh`).
    #[arg(long, value_name = "OUT")]
    pub bvh: Option<PathBuf>,
    /// Also write the dialogue as WebVTT subtitles.
    #[arg(long, value_name = "OUT")]
    pub vtt: Option<PathBuf>,
    /// How to print diagnostics.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    /// Fit the library's feature space afresh instead of reading it from the
    /// cache (`$EKONTE_CACHE_DIR`, else `$XDG_CACHE_HOME/ekonte`, else
    /// `~/.cache/ekonte`).
    #[arg(long)]
    pub no_cache: bool,
    /// Animate a zoom inside a cut (the camera's field of view) in the glTF
    /// with the `KHR_animation_pointer` extension, which Blender 4.x reads.
    /// Off by default: readers without the extension (the `gltf` crate, for
    /// one) refuse such a file; without it the zoom is in the camera node's
    /// `extras` (`yfov`) only.
    #[arg(long)]
    pub animation_pointer: bool,
}

impl BuildArgs {
    /// What to emit: `--emit`, glTF by default. An output named `.json` does
    /// not choose the Board by itself: the user may have meant glTF (whose
    /// JSON form is `.gltf`), so `build` refuses it without `--emit board`.
    pub fn emit_kind(&self) -> Emit {
        self.emit.unwrap_or(Emit::Gltf)
    }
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
    let code = match cli.command {
        Command::Check(args) => compile::check(args),
        Command::Build(args) => compile::build(args),
        Command::Fmt(args) => compile::fmt(args),
        Command::Ica(args) => ica::run(args),
        Command::Library(args) => library::run(args),
        Command::Watch(args) => watch::run(args),
        Command::Eval(args) => eval::run(args),
        Command::Sheet(args) => sheet::run(args),
        Command::Explain(args) => explain::run(args),
        Command::Settings(args) => settings::run(args),
        Command::Export(args) => export::run(args),
        Command::Import(args) => import::run(args),
        Command::Lsp => match crate::lsp::run() {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("ekonte lsp: {e}");
                ExitCode::from(2)
            }
        },
    };
    stdio::finish(code)
}
