//! `ekonte export BOARD.ekonte --otio CUT.otio --edl CUT.edl`: the
//! animatic's cut for an NLE.

use super::report::Reporter;
use super::Format;
use crate::check::check_file;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `ekonte export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// The storyboard to export.
    pub file: PathBuf,
    /// Write the cut as an OpenTimelineIO timeline (JSON).
    #[arg(long, value_name = "CUT.otio")]
    pub otio: Option<PathBuf>,
    /// Write the cut as a CMX 3600 edit decision list.
    #[arg(long, value_name = "CUT.edl")]
    pub edl: Option<PathBuf>,
    /// How to print diagnostics.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// Runs `ekonte export`: exit code 0 when written, 1 when the storyboard has
/// errors, 2 on usage or I/O problems.
pub fn run(args: ExportArgs) -> ExitCode {
    if args.otio.is_none() && args.edl.is_none() {
        return super::compile::fail("say what to write: `--otio CUT.otio` and/or `--edl CUT.edl`");
    }
    if let Err(code) = super::compile::readable(&args.file) {
        return code;
    }
    let crate::check::Checked {
        sources, result, ..
    } = check_file(&args.file);
    let mut reporter = Reporter::new(args.format, false);
    let Some(board) = reporter.take(&sources, result) else {
        return reporter.finish(&sources, ExitCode::from(1));
    };
    let mut outputs: Vec<(PathBuf, String)> = Vec::new();
    if let Some(path) = &args.otio {
        outputs.push((path.clone(), crate::export::otio::otio(&board)));
    }
    if let Some(path) = &args.edl {
        outputs.push((path.clone(), crate::export::edl::edl(&board)));
    }
    let files: Vec<(&std::path::Path, &[u8])> = outputs
        .iter()
        .map(|(p, t)| (p.as_path(), t.as_bytes()))
        .collect();
    let mut inputs = board.inputs.clone();
    inputs.push(args.file.clone());
    match crate::disk::replace_outputs(&files, &inputs) {
        Ok(()) => reporter.finish(&sources, ExitCode::SUCCESS),
        Err(d) => {
            reporter.add(&sources, &[d]);
            reporter.finish(&sources, ExitCode::from(2))
        }
    }
}
