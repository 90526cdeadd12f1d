//! `ekonte sheet FILE -o OUT.svg`: the storyboard sheet.

use super::compile::{fail, report};
use super::Format;
use crate::check::check_file;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `ekonte sheet`.
#[derive(Debug, clap::Args)]
pub struct SheetArgs {
    /// The storyboard to draw.
    pub file: PathBuf,
    /// The SVG to write; `-` for stdout; defaults to the input with `.svg`.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// How to print diagnostics.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// Runs `ekonte sheet`: exit code 0 when written, 1 when the storyboard has
/// errors, 2 on I/O problems.
pub fn run(args: SheetArgs) -> ExitCode {
    if !args.file.is_file() {
        return fail(format!("cannot read `{}`", args.file.display()));
    }
    let crate::check::Checked {
        mut sources,
        result,
    } = check_file(&args.file);
    let board = match &result {
        Ok(board) => {
            report(&sources, &board.warnings, args.format);
            &board.value
        }
        Err(errors) => {
            report(&sources, errors, args.format);
            return ExitCode::from(1);
        }
    };
    let mut pipeline = crate::pipeline::Pipeline::new(crate::synth::library::default_cache());
    let anim = match pipeline.animate(board, &mut sources) {
        Ok(a) => {
            report(&sources, &a.warnings, args.format);
            a.value
        }
        Err(diags) => {
            report(&sources, &diags, args.format);
            return ExitCode::from(1);
        }
    };
    let svg = crate::sheet::sheet(board, &anim);
    let output = args
        .output
        .unwrap_or_else(|| args.file.with_extension("svg"));
    if output == std::path::Path::new("-") {
        print!("{svg}");
        return ExitCode::SUCCESS;
    }
    match crate::fmt::write_atomically(&output, svg.as_bytes()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(format!("cannot write `{}`: {e}", output.display())),
    }
}
