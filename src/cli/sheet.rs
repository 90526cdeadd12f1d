//! `ekonte sheet FILE -o OUT.svg`: the storyboard sheet.

use super::report::Reporter;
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
    if let Err(code) = super::compile::readable(&args.file) {
        return code;
    }
    let output = args
        .output
        .unwrap_or_else(|| args.file.with_extension("svg"));
    let to_stdout = output == std::path::Path::new("-");
    let crate::check::Checked {
        mut sources,
        result,
        ..
    } = check_file(&args.file);
    // One JSON array of every diagnostic, on stderr when stdout has the SVG.
    let mut reporter = Reporter::new(args.format, to_stdout);
    let Some(board) = reporter.take(&sources, result) else {
        return reporter.finish(&sources, ExitCode::from(1));
    };
    let board = &board;
    let mut pipeline = crate::pipeline::Pipeline::new(crate::synth::library::default_cache());
    let compiled = pipeline.compile(board, &mut sources);
    let Some(compiled) = reporter.take(&sources, compiled) else {
        return reporter.finish(&sources, ExitCode::from(1));
    };
    let svg = crate::sheet::sheet(&compiled.board, &compiled.animation);
    if to_stdout {
        stdout!("{svg}");
        return reporter.finish(&sources, ExitCode::SUCCESS);
    }
    let mut inputs = compiled.board.inputs.clone();
    inputs.push(args.file.clone());
    inputs.extend(pipeline.inputs());
    match crate::disk::replace_outputs(&[(&output, svg.as_bytes())], &inputs) {
        Ok(()) => reporter.finish(&sources, ExitCode::SUCCESS),
        Err(d) => {
            reporter.add(&sources, &[d]);
            reporter.finish(&sources, ExitCode::from(2))
        }
    }
}
