//! `ekonte watch FILE`: recompile on every save until Ctrl-C.

use super::compile::{check_output, fail};
use super::Emit;
use crate::watch::{AnimationCompiler, BoardCompiler, Compiler, Status, Watch};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `ekonte watch`.
#[derive(Debug, clap::Args)]
pub struct WatchArgs {
    /// The storyboard to compile and watch.
    pub file: PathBuf,
    /// What to write on every successful compile; glTF unless `--emit
    /// board`.
    #[arg(long, value_enum)]
    pub emit: Option<Emit>,
    /// Output file: `.glb` or `.gltf` (with a `.bin` beside it) for glTF,
    /// any name for the Board; defaults to the input with `.glb`
    /// (`.board.json` for the Board).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Also write each character's motion as BVH.
    #[arg(long)]
    pub bvh: Option<PathBuf>,
    /// Also write the dialogue as WebVTT subtitles.
    #[arg(long)]
    pub vtt: Option<PathBuf>,
    /// Serve a live preview (the sheet and a 3D player) over HTTP, by
    /// default on 127.0.0.1:8137; port 0 picks a free port.
    #[arg(long, value_name = "ADDR", num_args = 0..=1,
          default_missing_value = crate::preview::DEFAULT_ADDR)]
    pub serve: Option<std::net::SocketAddr>,
}

/// Runs `ekonte watch`: exit code 0 when stopped by Ctrl-C, 2 when watching
/// cannot start.
pub fn run(args: WatchArgs) -> ExitCode {
    let kind = args.emit.unwrap_or(Emit::Gltf);
    let output = args.output.clone().unwrap_or_else(|| match kind {
        Emit::Gltf => args.file.with_extension("glb"),
        Emit::Board => args.file.with_extension("board.json"),
    });
    if output == Path::new("-") {
        return fail("`watch` writes files; give an output path instead of `-`");
    }
    let color = std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
    let width = std::env::var("COLUMNS")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(100);
    if let Err(code) = check_output(kind, &output) {
        return code;
    }
    let board_only = kind == Emit::Board;
    let compiler: Box<dyn Compiler> = if board_only {
        Box::new(BoardCompiler {
            output,
            color,
            width,
        })
    } else {
        Box::new(AnimationCompiler {
            pipeline: crate::pipeline::Pipeline::new(crate::synth::library::default_cache()),
            request: crate::emit::Request {
                gltf: Some(output),
                bvh: args.bvh.clone(),
                vtt: args.vtt.clone(),
                // The preview's three.js reads core glTF only.
                gltf_options: Default::default(),
            },
            color,
            width,
        })
    };
    let compiler: Box<dyn Compiler> = match args.serve {
        Some(addr) => {
            let shared = crate::preview::Shared::new();
            match crate::preview::serve(addr, shared.clone()) {
                Ok(local) => {
                    if !local.ip().is_loopback() {
                        stderrln!(
                            "warning[W0901]: the preview is served on {local}, which other machines can reach; \
                             it shows your storyboard to anyone who connects (use 127.0.0.1 to keep it local)"
                        );
                    }
                    stderrln!("preview at http://{local}/");
                }
                Err(e) => return fail(format!("cannot serve the preview on {addr}: {e}")),
            }
            Box::new(crate::preview::PreviewCompiler {
                inner: compiler,
                shared,
                pipeline: crate::pipeline::Pipeline::new(crate::synth::library::default_cache()),
            })
        }
        None => compiler,
    };
    let watch = match Watch::new(&args.file, compiler) {
        Ok(w) => w,
        Err(e) => return fail(format!("cannot watch files: {e}")),
    };
    let stopper = watch.stopper();
    if let Err(e) = ctrlc::set_handler(move || stopper.stop()) {
        return fail(format!("cannot handle Ctrl-C: {e}"));
    }
    stderrln!("watching {} (Ctrl-C to stop)", args.file.display());
    watch.run(print);
    ExitCode::SUCCESS
}

/// Prints one step of the loop to stderr.
fn print(status: Status) {
    match status {
        Status::Changed { paths, rescan } => {
            let cwd = std::env::current_dir().and_then(|d| d.canonicalize()).ok();
            let mut names: Vec<String> = paths
                .iter()
                .map(|p| {
                    let shown = cwd.as_ref().and_then(|d| p.strip_prefix(d).ok());
                    shown.unwrap_or(p).display().to_string()
                })
                .collect();
            if rescan {
                names.push("(events were lost: rebuilding)".into());
            }
            stderrln!("changed: {}", names.join(", "));
        }
        Status::Compiled {
            elapsed,
            outputs,
            warnings,
        } => {
            stderr!("{warnings}");
            let names: Vec<String> = outputs.iter().map(|p| p.display().to_string()).collect();
            stderrln!(
                "compiled in {} ms → {}",
                elapsed.as_millis(),
                names.join(", ")
            );
        }
        Status::Failed { diagnostics } => {
            stderr!("{diagnostics}");
            stderrln!("not compiled: the last good output is kept; watching for changes");
        }
        Status::Problem(message) => stderrln!("error: {message}"),
    }
}
