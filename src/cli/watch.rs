//! `ekonte watch FILE`: recompile on every save until Ctrl-C.

use super::compile::fail;
use crate::watch::{BoardCompiler, Status, Watch};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `ekonte watch`.
#[derive(Debug, clap::Args)]
pub struct WatchArgs {
    /// The storyboard to compile and watch.
    pub file: PathBuf,
    /// Output file; defaults to the input with the extension `.board.json`.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Runs `ekonte watch`: exit code 0 when stopped by Ctrl-C, 2 when watching
/// cannot start.
pub fn run(args: WatchArgs) -> ExitCode {
    let output = args
        .output
        .unwrap_or_else(|| args.file.with_extension("board.json"));
    if output == Path::new("-") {
        return fail("`watch` writes files; give an output path instead of `-`");
    }
    let color = std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
    let width = std::env::var("COLUMNS")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(100);
    let compiler = BoardCompiler {
        output,
        color,
        width,
    };
    let watch = match Watch::new(&args.file, compiler) {
        Ok(w) => w,
        Err(e) => return fail(format!("cannot watch files: {e}")),
    };
    let stopper = watch.stopper();
    if let Err(e) = ctrlc::set_handler(move || stopper.stop()) {
        return fail(format!("cannot handle Ctrl-C: {e}"));
    }
    eprintln!("watching {} (Ctrl-C to stop)", args.file.display());
    watch.run(print);
    ExitCode::SUCCESS
}

/// Prints one step of the loop to stderr.
fn print(status: Status) {
    match status {
        Status::Compiled {
            elapsed,
            outputs,
            warnings,
        } => {
            eprint!("{warnings}");
            let names: Vec<String> = outputs.iter().map(|p| p.display().to_string()).collect();
            eprintln!(
                "compiled in {} ms → {}",
                elapsed.as_millis(),
                names.join(", ")
            );
        }
        Status::Failed { diagnostics } => {
            eprint!("{diagnostics}");
            eprintln!("not compiled: the last good output is kept; watching for changes");
        }
        Status::Problem(message) => eprintln!("error: {message}"),
    }
}
