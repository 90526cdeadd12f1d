//! `ekonte check`, `ekonte build` and `ekonte fmt`.

use super::report::Reporter;
use super::{BuildArgs, CheckArgs, Emit, FmtArgs, Format};
use crate::check::{check_file, Checked};
use crate::diag::{self, Diagnostic};
use crate::emit;
use crate::pipeline::{Animated, Pipeline};
use crate::source::SourceMap;
use crate::synth::library::default_cache;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Prints diagnostics to stderr (human) or collects them for stdout (JSON).
pub(crate) fn report(sources: &SourceMap, diags: &[Diagnostic], format: Format) {
    if diags.is_empty() {
        return;
    }
    match format {
        Format::Human => {
            let color = std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
            let width = terminal_width();
            stderr!("{}", diag::render(sources, diags, color, width));
        }
        Format::Json => stdoutln!("{}", diag::to_json(sources, diags)),
    }
}

fn terminal_width() -> usize {
    std::env::var("COLUMNS")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(100)
}

/// A usage or I/O problem: printed plainly, exit code 2.
pub(crate) fn fail(message: impl std::fmt::Display) -> ExitCode {
    stderrln!("error: {message}");
    ExitCode::from(2)
}

/// Refuses (exit code 2) a glTF output whose name is not `.glb` or
/// `.gltf`, pointing a `.json` at `--emit board`; any name does for the
/// Board. Shared by `build` and `watch`.
pub(crate) fn check_output(kind: Emit, output: &Path) -> Result<(), ExitCode> {
    if kind == Emit::Board || emit::gltf_form(output).is_some() {
        return Ok(());
    }
    let json = output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    Err(fail(format!(
        "the output `{}` must end in `.glb` or `.gltf`{}",
        output.display(),
        if json {
            "; add `--emit board` to write the checked storyboard as JSON"
        } else {
            ""
        }
    )))
}

/// The codes of the notes that say how many diagnostics were not shown.
const NOT_SHOWN: [&str; 2] = ["E0099", "W0099"];

/// The errors and warnings shown, and whether more were left out. The notes
/// of those left out are not counted: errors are kept first, so the check
/// failed (exit code 1) exactly when the count of errors is not zero.
fn summary(checked: &Checked) -> (usize, usize, bool) {
    let (notes, shown): (Vec<&Diagnostic>, Vec<&Diagnostic>) = checked
        .diagnostics()
        .iter()
        .partition(|d| NOT_SHOWN.contains(&d.code));
    let errors = shown.iter().filter(|d| d.is_error()).count();
    (errors, shown.len() - errors, !notes.is_empty())
}

/// Whether a path can be read at all, as a regular file (otherwise exit
/// code 2, not 1). Shared by `check`, `build` and `sheet`.
pub(crate) fn readable(path: &Path) -> Result<(), ExitCode> {
    match crate::disk::open_regular(path) {
        Ok(_) => Ok(()),
        Err(e) => Err(fail(format!(
            "cannot read `{}`: {}",
            path.display(),
            crate::check::io_reason(&e)
        ))),
    }
}

/// `ekonte check FILE…`.
pub fn check(args: CheckArgs) -> ExitCode {
    let mut worst = 0u8;
    let mut all_json = Vec::new();
    for path in &args.files {
        if let Err(code) = readable(path) {
            return code;
        }
        let mut checked = check_file(path);
        crate::check::library::inspect_library_folder(&mut checked);
        match args.format {
            Format::Human => report(&checked.sources, checked.diagnostics(), Format::Human),
            Format::Json => {
                let text = diag::to_json(&checked.sources, checked.diagnostics());
                if let Ok(serde_json::Value::Array(items)) = serde_json::from_str(&text) {
                    all_json.extend(items);
                }
            }
        }
        let (errors, warnings, more) = summary(&checked);
        if checked.result.is_err() {
            worst = 1;
        }
        if args.format == Format::Human {
            let more = if more { ", and more not shown" } else { "" };
            if checked.result.is_err() {
                stderrln!(
                    "{}: {errors} error(s), {warnings} warning(s){more}",
                    path.display()
                );
            } else {
                stderrln!(
                    "{}: ok{}{more}",
                    path.display(),
                    if warnings > 0 {
                        format!(", {warnings} warning(s)")
                    } else {
                        String::new()
                    }
                );
            }
        }
    }
    if args.format == Format::Json {
        stdoutln!(
            "{}",
            serde_json::to_string_pretty(&all_json).unwrap_or_default()
        );
    }
    ExitCode::from(worst)
}

/// `ekonte build FILE`: compiles, computes every requested output in memory,
/// then writes each atomically; nothing is written when anything failed.
pub fn build(args: BuildArgs) -> ExitCode {
    if let Err(code) = readable(&args.file) {
        return code;
    }
    let stdout = Path::new("-");
    let kind = args.emit_kind();
    let main_out = args.output.clone().unwrap_or_else(|| match kind {
        Emit::Gltf => args.file.with_extension("glb"),
        Emit::Board => args.file.with_extension("board.json"),
    });
    if main_out != stdout {
        if let Err(code) = check_output(kind, &main_out) {
            return code;
        }
    }
    let Checked {
        mut sources,
        result,
        ..
    } = check_file(&args.file);
    let mut reporter = Reporter::new(args.format, main_out == stdout);
    let Some(board) = reporter.take(&sources, result) else {
        return reporter.finish(&sources, ExitCode::from(1));
    };
    let board = &board;
    // What the outputs must not overwrite: the storyboard, its includes and
    // sketches, and the library's clips (added once read).
    let mut inputs = board.inputs.clone();
    inputs.push(args.file.clone());
    let mut request = emit::Request {
        gltf: None,
        bvh: args.bvh.clone(),
        vtt: args.vtt.clone(),
        gltf_options: emit::gltf::GltfOptions {
            animation_pointer: args.animation_pointer,
        },
    };
    let mut files = Vec::new();
    let mut to_stdout: Option<Vec<u8>> = None;
    match kind {
        Emit::Board => {
            let mut s = serde_json::to_string_pretty(board).unwrap_or_default();
            s.push('\n');
            if main_out == stdout {
                to_stdout = Some(s.into_bytes());
            } else {
                files.push(emit::OutputFile {
                    path: main_out,
                    bytes: s.into_bytes(),
                });
            }
        }
        Emit::Gltf if main_out != stdout => request.gltf = Some(main_out),
        Emit::Gltf => {}
    }
    // Refused before the work when the names alone show the problem.
    let mut planned: Vec<PathBuf> = files.iter().map(|f| f.path.clone()).collect();
    planned.extend(emit::planned_paths(board, &request));
    let planned: Vec<&Path> = planned.iter().map(PathBuf::as_path).collect();
    if let Err(d) = crate::disk::refuse_outputs(&planned, &inputs) {
        reporter.add(&sources, &[d]);
        return reporter.finish(&sources, ExitCode::from(2));
    }
    let wants_motion = kind == Emit::Gltf || request != emit::Request::default();
    if wants_motion {
        let mut pipeline = Pipeline::new(if args.no_cache { None } else { default_cache() });
        let compiled = pipeline.compile(board, &mut sources);
        inputs.extend(pipeline.inputs());
        let Some(Animated {
            board,
            animation: anim,
            ..
        }) = reporter.take(&sources, compiled)
        else {
            return reporter.finish(&sources, ExitCode::from(1));
        };
        if kind == Emit::Gltf && to_stdout.is_none() && request.gltf.is_none() {
            to_stdout =
                Some(emit::gltf::document_with(&board, &anim, request.gltf_options).to_glb());
        }
        match emit::outputs(&board, &anim, &request) {
            Ok(more) => files.extend(more),
            Err(message) => return reporter.finish(&sources, fail(message)),
        }
    }
    let refs: Vec<(&Path, &[u8])> = files
        .iter()
        .map(|f| (f.path.as_path(), f.bytes.as_slice()))
        .collect();
    if let Err(d) = crate::disk::replace_outputs(&refs, &inputs) {
        reporter.add(&sources, &[d]);
        return reporter.finish(&sources, ExitCode::from(2));
    }
    if let Some(bytes) = to_stdout {
        super::stdio::write_stdout(&bytes);
    }
    if args.format == Format::Human {
        for f in &files {
            stderrln!("wrote {}", f.path.display());
        }
    }
    reporter.finish(&sources, ExitCode::SUCCESS)
}

/// `ekonte fmt FILE…`.
pub fn fmt(args: FmtArgs) -> ExitCode {
    let mut unformatted = Vec::new();
    let mut had_errors = false;
    for path in &args.files {
        let limit = crate::limits::MAX_FILE_BYTES;
        let text = match crate::disk::read_regular(path, limit) {
            Ok(b) if b.len() > limit => {
                return fail(format!(
                    "cannot read `{}`: it is larger than {} MiB",
                    path.display(),
                    limit >> 20
                ))
            }
            Ok(b) => b,
            Err(e) => {
                return fail(format!(
                    "cannot read `{}`: {}",
                    path.display(),
                    crate::check::io_reason(&e)
                ))
            }
        };
        let mut sources = SourceMap::new();
        match crate::fmt::format_bytes(&mut sources, path, &text) {
            Err(diags) => {
                report(&sources, &diags, args.format);
                had_errors = true;
            }
            Ok(formatted) => {
                if formatted.as_bytes() == text.as_slice() {
                    continue;
                }
                if args.check {
                    unformatted.push(path.clone());
                } else if let Err(e) = crate::disk::write_file(path, formatted.as_bytes()) {
                    return fail(format!("cannot write `{}`: {e}", path.display()));
                }
            }
        }
    }
    for p in &unformatted {
        stderrln!(
            "{}: not formatted (run `ekonte fmt {}`)",
            p.display(),
            p.display()
        );
    }
    if had_errors || !unformatted.is_empty() {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
