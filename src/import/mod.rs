//! `ekonte import`: a Fountain screenplay to a storyboard skeleton.
//!
//! The script is read ([`fountain`]), its inline markup reduced to text
//! ([`inline`]), its speaking characters named ([`names`]), its panels timed
//! from the dialogue ([`timing`]) and the whole written as storyboard text
//! ([`storyboard`]) in the canonical layout of `ekonte fmt`. The result
//! checks clean: [`import`] checks it before giving it back, so a script the
//! importer cannot map is an error here rather than a broken storyboard.

pub mod fountain;
pub mod inline;
pub mod names;
pub mod storyboard;
pub mod timing;

use crate::diag::{Diagnostic, Diagnostics, Warned};
use crate::limits::{MAX_CHARACTERS, MAX_FILE_BYTES, MAX_PANELS};
use crate::source::{FileId, Span};
use std::path::Path;
use storyboard::Item;
use timing::Timing;

/// The code of a script that cannot be read (missing, a folder, a FIFO).
pub const CANNOT_READ: &str = "E0880";
/// The code of a script that is not UTF-8 text.
pub const NOT_UTF8: &str = "E0881";
/// The code of a script with nothing to import.
pub const NOTHING: &str = "E0882";
/// The code of a script over the size limit.
pub const TOO_LARGE: &str = "E0883";
/// The code of an output that exists (without `--force`).
pub const OUTPUT_EXISTS: &str = "E0884";
/// The code of a script with more characters or panels than a storyboard may hold.
pub const TOO_MANY: &str = "E0885";
/// The code of a storyboard the importer wrote that does not check (a bug).
pub const DOES_NOT_CHECK: &str = "E0886";

/// An imported storyboard and what it holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    /// The storyboard text, in the canonical layout.
    pub text: String,
    /// How many panels it has.
    pub panels: usize,
    /// How many characters its cast has.
    pub characters: usize,
    /// How many `say` lines it has: one per dialogue block with words.
    pub says: usize,
    /// Its length in seconds.
    pub seconds: f64,
}

/// Decodes a script's bytes: UTF-8 (a byte-order mark dropped), at most
/// [`MAX_FILE_BYTES`]. On failure the text (lossy) is still returned, to
/// show the diagnostic in.
pub fn decode(file: FileId, bytes: &[u8]) -> Result<String, (String, Diagnostic)> {
    if bytes.len() > MAX_FILE_BYTES {
        let d = Diagnostic::error(
            TOO_LARGE,
            format!("the script is larger than {} MiB", MAX_FILE_BYTES >> 20),
        )
        .at(Span::new(file, 0, 0), "this file")
        .with_help("import the script in parts (split it at scene headings)");
        return Err((String::new(), d));
    }
    match std::str::from_utf8(bytes) {
        Ok(text) => Ok(text.strip_prefix('\u{feff}').unwrap_or(text).to_owned()),
        Err(e) => {
            let at = e.valid_up_to();
            let text = String::from_utf8_lossy(bytes).into_owned();
            let d = Diagnostic::error(NOT_UTF8, "the script is not valid UTF-8")
                .at(
                    Span::new(file, at, at + char::REPLACEMENT_CHARACTER.len_utf8()),
                    format!("invalid byte 0x{:02x} here", bytes[at]),
                )
                .with_help(
                    "Fountain scripts are plain text; save it as UTF-8 (a Final Draft or PDF file must be exported to Fountain first)",
                );
            Err((text, d))
        }
    }
}

/// Imports the script `text` (file `file`, named `script` in the header
/// comment) as a storyboard that `ekonte check` passes, to be written at
/// `output` (for checking its relative paths: it has none).
pub fn import(
    file: FileId,
    text: &str,
    script: &str,
    output: &Path,
    timing: &Timing,
) -> Result<Warned<Imported>, Diagnostics> {
    let (elements, unclosed) = fountain::parse(file, text);
    let mut warnings = Vec::new();
    if let Some(at) = unclosed.boneyard {
        warnings.push(
            Diagnostic::warning("W0881", "boneyard `/*` is never closed")
                .at(
                    Span::new(file, at, at + 2),
                    "the rest of the script is left out from here",
                )
                .with_help("close it with `*/` where the cut text ends"),
        );
    }
    if let Some(at) = unclosed.note {
        warnings.push(
            Diagnostic::warning("W0882", "note `[[` is never closed")
                .at(Span::new(file, at, at + 2), "read as text")
                .with_help("close the note with `]]` (a note cannot hold a blank line)"),
        );
    }
    let skeleton = storyboard::skeleton(&elements);
    for (name, shown, span) in &skeleton.made_up {
        warnings.push(
            Diagnostic::warning(
                "W0880",
                format!("character `{shown}` has no Latin letter to name it by; named `{name}`"),
            )
            .at(*span, "this cue")
            .with_help(
                "ekonte names are ASCII; the script's name is kept as a comment in the cast",
            ),
        );
    }
    let panels = skeleton
        .items
        .iter()
        .filter(|i| matches!(i, Item::Panel(_)))
        .count();
    let fail = |error: Diagnostic| {
        let mut all = vec![error];
        all.extend(warnings.iter().cloned());
        all
    };
    if panels == 0 {
        return Err(fail(Diagnostic::error(NOTHING, "nothing to import")
            .at(Span::new(file, 0, 0), "this script")
            .with_help(
                "a storyboard is made of the script's scene headings (`INT. HOUSE - DAY`), action paragraphs and dialogue (a cue in capitals, then the lines); this script has none",
            )));
    }
    if panels > MAX_PANELS || skeleton.cast.len() > MAX_CHARACTERS {
        return Err(fail(Diagnostic::error(
            TOO_MANY,
            format!(
                "the script makes {panels} panels and {} speaking characters; a storyboard holds at most {MAX_PANELS} panels and {MAX_CHARACTERS} characters",
                skeleton.cast.len()
            ),
        )
        .at(Span::new(file, 0, 0), "this script")
        .with_help("import the script in parts (split it at scene headings)")));
    }
    let intro = [
        format!("Imported from `{script}` by `ekonte import`: a panel per scene heading"),
        "and action paragraph, dialogue as `say`, action as `direction`; durations".into(),
        format!(
            "from the dialogue at {:.0} words a minute, at least {} s a panel.",
            timing.words_per_second * 60.0,
            timing.min_panel
        ),
    ];
    let raw = storyboard::print(&skeleton, &intro, timing);
    let internal = |what: String| {
        vec![
            Diagnostic::error(DOES_NOT_CHECK, format!("the imported storyboard {what}"))
                .with_help("this is a bug of `ekonte import`; please report it with the script"),
        ]
    };
    let formatted = crate::fmt::format_source(FileId(0), &raw)
        .map_err(|d| internal(format!("does not parse: {}", first_message(&d))))?;
    let checked = crate::check::check_text(output, &formatted);
    let board = match checked.result {
        Ok(w) => w.value,
        Err(d) => return Err(internal(format!("does not check: {}", first_message(&d)))),
    };
    let seconds = board.panels.iter().map(|p| p.end).fold(0.0, f64::max);
    Ok(Warned {
        value: Imported {
            text: formatted,
            panels,
            characters: skeleton.cast.len(),
            says: skeleton.dialogue_blocks,
            seconds,
        },
        warnings,
    })
}

fn first_message(diags: &Diagnostics) -> String {
    diags
        .iter()
        .find(|d| d.is_error())
        .map_or_else(String::new, |d| format!("[{}] {}", d.code, d.message))
}
