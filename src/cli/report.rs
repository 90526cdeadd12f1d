//! The diagnostics of one `ekonte build` or `ekonte sheet`, which come from several stages
//! (checking, synthesis): printed as they come for people, gathered into one
//! JSON array printed when the build ends for editors, so that stdout holds
//! exactly one JSON document whatever failed.

use super::compile::report;
use super::Format;
use crate::diag::{self, Diagnostic};
use crate::source::SourceMap;
use std::process::ExitCode;

/// Collects the diagnostics of a build.
pub(crate) struct Reporter<'a> {
    sources: &'a SourceMap,
    format: Format,
    /// Whether stdout carries the build's output (`-o -`), in which case the
    /// JSON array goes to stderr.
    stdout_taken: bool,
    gathered: Vec<Diagnostic>,
}

impl<'a> Reporter<'a> {
    /// A reporter for diagnostics whose spans lie in `sources`.
    pub(crate) fn new(sources: &'a SourceMap, format: Format, stdout_taken: bool) -> Self {
        Reporter {
            sources,
            format,
            stdout_taken,
            gathered: Vec::new(),
        }
    }

    /// Prints `diags` now (human) or keeps them for [`Reporter::finish`] (JSON).
    pub(crate) fn add(&mut self, diags: &[Diagnostic]) {
        match self.format {
            Format::Human => report(self.sources, diags, Format::Human),
            Format::Json => self.gathered.extend_from_slice(diags),
        }
    }

    /// Ends the build with `code`; with `--format json`, prints the one array
    /// of every diagnostic (empty when there were none).
    pub(crate) fn finish(self, code: ExitCode) -> ExitCode {
        if self.format == Format::Json {
            let json = diag::to_json(self.sources, &self.gathered);
            if self.stdout_taken {
                eprintln!("{json}");
            } else {
                println!("{json}");
            }
        }
        code
    }
}
