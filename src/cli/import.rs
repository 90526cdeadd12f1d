//! `ekonte import SCRIPT.fountain [-o BOARD.ekonte]`: a Fountain screenplay
//! to a storyboard skeleton (see [`crate::import`]).

use super::report::Reporter;
use super::Format;
use crate::diag::Diagnostic;
use crate::import::{self, timing::Timing, CANNOT_READ, OUTPUT_EXISTS};
use crate::limits::MAX_FILE_BYTES;
use crate::source::{FileId, SourceMap};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `ekonte import`.
#[derive(Debug, clap::Args)]
pub struct ImportArgs {
    /// The Fountain screenplay (`.fountain`, plain text).
    pub script: PathBuf,
    /// The storyboard to write; defaults to the script with `.ekonte`;
    /// `-` prints it.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Replace the output if it exists (never the script itself).
    #[arg(long)]
    pub force: bool,
    /// How to print diagnostics.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// Runs `ekonte import`: exit code 0 when written, 1 when the script cannot
/// be imported, 2 when it cannot be read or the output cannot be written.
pub fn run(args: ImportArgs) -> ExitCode {
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| args.script.with_extension("ekonte"));
    let to_stdout = output == Path::new("-");
    let mut reporter = Reporter::new(args.format, to_stdout);
    let mut sources = SourceMap::new();
    let bytes = match crate::disk::read_regular(&args.script, MAX_FILE_BYTES) {
        Ok(b) => b,
        Err(e) => {
            let d = Diagnostic::error(
                CANNOT_READ,
                format!(
                    "cannot read the script `{}`: {}",
                    args.script.display(),
                    crate::check::io_reason(&e)
                ),
            )
            .with_help("name a Fountain screenplay, a plain-text file");
            reporter.add(&sources, &[d]);
            return reporter.finish(&sources, ExitCode::from(2));
        }
    };
    // The script is the first file of the map: its id is known before it is decoded.
    let id = FileId(0);
    let (text, decoded) = match import::decode(id, &bytes) {
        Ok(t) => (t, Ok(())),
        Err((text, d)) => (text, Err(d)),
    };
    sources.add(args.script.clone(), text);
    if let Err(d) = decoded {
        reporter.add(&sources, &[d]);
        return reporter.finish(&sources, ExitCode::from(1));
    }
    let name = args.script.file_name().map_or_else(
        || args.script.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let result = import::import(
        id,
        &sources.get(id).text,
        &name,
        &output,
        &Timing::default(),
    );
    let Some(imported) = reporter.take(&sources, result) else {
        return reporter.finish(&sources, ExitCode::from(1));
    };
    if to_stdout {
        stdout!("{}", imported.text);
        return reporter.finish(&sources, ExitCode::SUCCESS);
    }
    if !args.force && std::fs::symlink_metadata(&output).is_ok() {
        let d = Diagnostic::error(
            OUTPUT_EXISTS,
            format!("`{}` exists; it was not replaced", output.display()),
        )
        .with_help("an imported storyboard is a starting point to edit; name another output with `-o`, or add `--force` to replace it");
        reporter.add(&sources, &[d]);
        return reporter.finish(&sources, ExitCode::from(2));
    }
    let files = [(output.as_path(), imported.text.as_bytes())];
    if let Err(d) = crate::disk::replace_outputs(&files, std::slice::from_ref(&args.script)) {
        reporter.add(&sources, &[d]);
        return reporter.finish(&sources, ExitCode::from(2));
    }
    if args.format == Format::Human {
        stderrln!(
            "wrote {}: {} panel(s), {} character(s), {} line(s) of dialogue, {:.1} s",
            output.display(),
            imported.panels,
            imported.characters,
            imported.says,
            imported.seconds
        );
    }
    reporter.finish(&sources, ExitCode::SUCCESS)
}
