//! The motion library folder a storyboard names (`library "DIR"`), looked
//! into as `build` would load it: what `build` would report about its
//! entries (W0530–W0533, E0534) is reported by `check` too, without
//! retargeting a clip or fitting the feature space
//! ([`crate::mocap::library::inspect_library`]).
//!
//! Not part of [`super::check_bytes`]: the language server checks on every
//! keystroke and must not parse a library each time; `ekonte check` calls
//! [`inspect_library_folder`] on what it checked.

use super::Checked;
use crate::board::LibraryRef;
use crate::diag::{has_errors, Diagnostic};
use crate::mocap::library::{inspect_library, LibraryOptions};

/// Adds to `checked` what loading its library folder would report (nothing
/// for the stdlib library or a storyboard with errors). Diagnostics
/// without a place are put on the `library` line; an error makes the check
/// fail, as it makes `build` fail.
pub fn inspect_library_folder(checked: &mut Checked) {
    let Ok(warned) = &checked.result else {
        return;
    };
    let board = &warned.value;
    let LibraryRef::Folder { path, span } = &board.library else {
        return;
    };
    let options = LibraryOptions {
        fps: board.fps as f64,
        ..LibraryOptions::default()
    };
    let span = *span;
    let found: Vec<Diagnostic> = inspect_library(path, &options, &mut checked.sources)
        .into_iter()
        .map(|d| {
            if d.span().is_none() {
                d.at(span, "the library named here")
            } else {
                d
            }
        })
        .collect();
    if found.is_empty() {
        return;
    }
    let Ok(warned) = std::mem::replace(&mut checked.result, Err(Vec::new())) else {
        return;
    };
    let mut all = warned.warnings;
    all.extend(found);
    crate::diag::limit(&mut all, crate::limits::MAX_DIAGNOSTICS);
    checked.result = if has_errors(&all) {
        Err(all)
    } else {
        Ok(crate::diag::Warned {
            value: warned.value,
            warnings: all,
        })
    };
}
