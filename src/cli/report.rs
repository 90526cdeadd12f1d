//! The diagnostics of one `ekonte build` or `ekonte sheet`, which come from
//! several stages (checking, the motion library, synthesis): printed as they
//! come for people, gathered into one JSON array printed when the command
//! ends for editors, so that stdout holds exactly one JSON document whatever
//! failed.

use super::compile::report;
use super::Format;
use crate::diag::{self, Diagnostic, Diagnostics, Warned};
use crate::source::SourceMap;
use std::process::ExitCode;

/// Collects the diagnostics of a build.
pub(crate) struct Reporter {
    format: Format,
    /// Whether stdout carries the command's output (`-o -`), in which case
    /// the JSON array goes to stderr.
    stdout_taken: bool,
    gathered: Vec<Diagnostic>,
}

impl Reporter {
    /// A reporter printing in `format`.
    pub(crate) fn new(format: Format, stdout_taken: bool) -> Self {
        Reporter {
            format,
            stdout_taken,
            gathered: Vec::new(),
        }
    }

    /// Prints `diags` (whose spans lie in `sources`) now, or keeps them for
    /// [`Reporter::finish`] with `--format json`.
    pub(crate) fn add(&mut self, sources: &SourceMap, diags: &[Diagnostic]) {
        match self.format {
            Format::Human => report(sources, diags, Format::Human),
            Format::Json => self.gathered.extend_from_slice(diags),
        }
    }

    /// The value of a stage's result, its warnings or errors added; `None`
    /// when the stage failed.
    pub(crate) fn take<T>(
        &mut self,
        sources: &SourceMap,
        result: Result<Warned<T>, Diagnostics>,
    ) -> Option<T> {
        match result {
            Ok(w) => {
                self.add(sources, &w.warnings);
                Some(w.value)
            }
            Err(errors) => {
                self.add(sources, &errors);
                None
            }
        }
    }

    /// Ends the command with `code`; with `--format json`, prints the one
    /// array of every diagnostic (empty when there were none). `sources`
    /// holds every file the diagnostics point into (it only grows while a
    /// build runs, as the library's clips are read).
    pub(crate) fn finish(self, sources: &SourceMap, code: ExitCode) -> ExitCode {
        if self.format == Format::Json {
            let json = diag::to_json(sources, &self.gathered);
            if self.stdout_taken {
                stderrln!("{json}");
            } else {
                stdoutln!("{json}");
            }
        }
        code
    }
}
