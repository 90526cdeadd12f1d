//! The outputs of one compilation: refused when they would destroy an
//! input, each other or something that is not a file, otherwise written
//! together. Shared by `build`, `sheet` and `watch`.

use super::refuse::refuse_outputs;
use super::write::write_files;
use crate::diag::Diagnostic;
use std::path::{Path, PathBuf};

/// The code of an output that could not be written (a missing folder, a
/// full disk, no permission).
pub const CANNOT_WRITE: &str = "E0904";

/// Checks `files` (target, bytes) against the compilation's `inputs` and
/// each other ([`refuse_outputs`]), then replaces them all together
/// ([`write_files`]). On any problem nothing is written (a failed rename,
/// after every file was written, may leave the outputs renamed before it)
/// and the problem is returned as an error diagnostic.
pub fn replace_outputs(files: &[(&Path, &[u8])], inputs: &[PathBuf]) -> Result<(), Diagnostic> {
    let paths: Vec<&Path> = files.iter().map(|(p, _)| *p).collect();
    refuse_outputs(&paths, inputs)?;
    write_files(files).map_err(|e| {
        Diagnostic::error(CANNOT_WRITE, e.to_string())
            .with_help("the folder of every output must exist and be writable; nothing was written")
    })
}

/// A diagnostic without a span on one line, for a status line: `[CODE]
/// message; help`.
pub fn one_line(d: &Diagnostic) -> String {
    match &d.help {
        Some(help) => format!("[{}] {}; {help}", d.code, d.message),
        None => format!("[{}] {}", d.code, d.message),
    }
}
