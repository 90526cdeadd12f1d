//! Diagnostics: what every stage returns when the user's input is wrong.
//!
//! A [`Diagnostic`] has a stable code (`E0101`, warnings `W0101`), a message,
//! labelled spans and an optional `help`. Stages never print; the CLI renders
//! diagnostics with miette ([`render`]) or as JSON ([`to_json`]).

use crate::source::{FileId, SourceMap, Span};
use serde::Serialize;
use std::fmt;
use window::WindowedSource;

mod window;

/// How bad a diagnostic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Error,
    Warning,
}

/// A span with a short text shown under it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Label {
    pub span: Span,
    pub text: String,
}

/// One problem found in the user's input.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Diagnostic {
    pub code: &'static str,
    pub severity: Severity,
    pub message: String,
    /// The first label is the primary one; it decides the file shown.
    pub labels: Vec<Label>,
    pub help: Option<String>,
}

/// A list of diagnostics, the error type of every stage.
pub type Diagnostics = Vec<Diagnostic>;

impl Diagnostic {
    /// An error with a code and a message, not yet placed in a file.
    pub fn error(code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            code,
            severity: Severity::Error,
            message: message.into(),
            labels: Vec::new(),
            help: None,
        }
    }

    /// A warning with a code and a message.
    pub fn warning(code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(code, message)
        }
    }

    /// Adds a labelled span (the first one added is the primary span).
    pub fn at(mut self, span: Span, text: impl Into<String>) -> Diagnostic {
        self.labels.push(Label {
            span,
            text: text.into(),
        });
        self
    }

    /// Adds a `help:` line.
    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// Whether this is an error (not a warning).
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// The primary span, if the diagnostic has one.
    pub fn span(&self) -> Option<Span> {
        self.labels.first().map(|l| l.span)
    }
}

/// A successful result with the warnings found on the way.
#[derive(Debug, Clone)]
pub struct Warned<T> {
    pub value: T,
    pub warnings: Diagnostics,
}

/// Whether any diagnostic in the list is an error.
pub fn has_errors(diags: &[Diagnostic]) -> bool {
    diags.iter().any(Diagnostic::is_error)
}

/// Suggests the candidate closest to `name` (edit distance), for `help: did you mean …?`.
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        let d = edit_distance(name, c);
        // Close enough, and not a rewrite of most of the candidate (`knee.l`
        // is not a misspelling of `toe.l`). Ties go to the first name in
        // alphabetical order, so the suggestion does not depend on the
        // order of the candidates.
        let close = d <= (name.chars().count().max(3) / 3).max(1) + 1 && 2 * d <= c.chars().count();
        if close && best.is_none_or(|(bd, bc)| d < bd || (d == bd && c < bc)) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// `` `a`, `b`, `c` `` for a help line: at most 12 names, then `…`.
pub fn quoted_list(names: &[&str]) -> String {
    let q: Vec<String> = names.iter().take(12).map(|n| format!("`{n}`")).collect();
    let more = if names.len() > 12 { ", …" } else { "" };
    format!("{}{more}", q.join(", "))
}

fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// Sorts `diags` by position and keeps at most `max` of them, errors first,
/// followed by one that says how many were left out: E0099 (an error) when
/// errors were left out, W0099 when only warnings were, so that too many
/// warnings never fail a build. Since errors are kept first, the check fails
/// exactly when an error is shown. Every stage that can report many
/// problems applies it with [`crate::limits::MAX_DIAGNOSTICS`].
pub fn limit(diags: &mut Diagnostics, max: usize) {
    let position = |d: &Diagnostic| {
        let s = d.span();
        (s.map(|s| s.file), s.map(|s| s.start))
    };
    diags.sort_by_key(position);
    if diags.len() <= max {
        return;
    }
    // Stable: errors, then warnings, each still in source order.
    diags.sort_by_key(|d| !d.is_error());
    let dropped = diags.split_off(max);
    diags.sort_by_key(position);
    let more = dropped.len();
    let mut note = if dropped.iter().any(Diagnostic::is_error) {
        Diagnostic::error(
            "E0099",
            format!("{more} more problems not shown; fix these first"),
        )
    } else {
        Diagnostic::warning("W0099", format!("{more} more warnings not shown"))
    };
    if let Some(span) = dropped
        .iter()
        .filter_map(Diagnostic::span)
        .min_by_key(|s| (s.file, s.start))
    {
        note = note.at(span, "the first of them");
    }
    diags.push(note);
}

/// A diagnostic joined with the file its primary span points into, in the
/// shape miette renders.
struct Report<'a> {
    diag: &'a Diagnostic,
    file: Option<FileId>,
    source: Option<WindowedSource<'a>>,
    related: Vec<Report<'a>>,
    /// A related report showing only the labels in another file.
    is_note: bool,
}

impl fmt::Debug for Report<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.diag.message)
    }
}

impl fmt::Display for Report<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_note {
            return f.write_str("note: also here");
        }
        let severity = match self.diag.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        write!(f, "{severity}[{}]: {}", self.diag.code, self.diag.message)
    }
}

impl std::error::Error for Report<'_> {}

impl miette::Diagnostic for Report<'_> {
    fn severity(&self) -> Option<miette::Severity> {
        Some(match self.diag.severity {
            Severity::Error => miette::Severity::Error,
            Severity::Warning => miette::Severity::Warning,
        })
    }
    fn help<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        if self.is_note {
            return None;
        }
        self.diag
            .help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn fmt::Display>)
    }
    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        self.source.as_ref().map(|s| s as &dyn miette::SourceCode)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = miette::LabeledSpan> + '_>> {
        let file = self.file?;
        Some(Box::new(
            self.diag
                .labels
                .iter()
                .filter(move |l| l.span.file == file)
                .map(|l| {
                    let text = (!l.text.is_empty()).then(|| l.text.clone());
                    miette::LabeledSpan::new(
                        text,
                        l.span.start as usize,
                        (l.span.end - l.span.start) as usize,
                    )
                }),
        ))
    }
    fn related<'b>(&'b self) -> Option<Box<dyn Iterator<Item = &'b dyn miette::Diagnostic> + 'b>> {
        if self.related.is_empty() {
            return None;
        }
        Some(Box::new(
            self.related.iter().map(|r| r as &dyn miette::Diagnostic),
        ))
    }
}

/// Source lines longer than this (in bytes) are not shown: a minified SVG
/// is one huge line, and miette cannot pad past 65,535 columns.
const MAX_SHOWN_LINE: usize = 1000;

/// Whether a label of `d` lies on a line too long to show.
fn has_long_line(map: &SourceMap, d: &Diagnostic) -> bool {
    d.labels.iter().any(|l| {
        let text = &map.get(l.span.file).text;
        let at = (l.span.start as usize).min(text.len());
        let start = text.as_bytes()[..at]
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |i| i + 1);
        let end = text.as_bytes()[at..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(text.len(), |i| at + i);
        end - start > MAX_SHOWN_LINE
    })
}

/// `d` with its labels written into the message as `file:line:col: text`,
/// to render without source.
fn locations_in_message(map: &SourceMap, d: &Diagnostic) -> Diagnostic {
    let places: Vec<String> = d
        .labels
        .iter()
        .map(|l| {
            let f = map.get(l.span.file);
            let (line, col) = f.line_col(l.span.start as usize);
            format!("{}:{line}:{col}: {}", f.path.display(), l.text)
        })
        .collect();
    Diagnostic {
        message: format!("{}\n  at {}", d.message, places.join("\n  at ")),
        labels: Vec::new(),
        ..d.clone()
    }
}

/// The text of `file` named by its path, read through its line ends
/// (`ends`, as [`window::line_ends`] found them for every file).
fn named_source<'a>(
    map: &'a SourceMap,
    ends: &'a [(FileId, Option<Vec<usize>>)],
    file: FileId,
) -> WindowedSource<'a> {
    let f = map.get(file);
    WindowedSource {
        name: f.path.display().to_string(),
        text: &f.text,
        line_ends: ends
            .iter()
            .find(|(id, _)| *id == file)
            .and_then(|(_, e)| e.as_deref()),
    }
}

/// Renders diagnostics as miette's graphical report, one after another.
///
/// `color` chooses ANSI colours; `width` the wrapping width.
pub fn render(map: &SourceMap, diags: &[Diagnostic], color: bool, width: usize) -> String {
    let mut theme = if color {
        miette::GraphicalTheme::unicode()
    } else {
        miette::GraphicalTheme::unicode_nocolor()
    };
    // The severity is spelled out in the message (`error[E0201]: …`).
    theme.characters.error = String::new();
    theme.characters.warning = String::new();
    theme.characters.advice = String::new();
    let handler = miette::GraphicalReportHandler::new_themed(theme)
        .with_width(width)
        .with_links(false);
    // Each file's line ends, found once for all its diagnostics.
    let mut ends: Vec<(FileId, Option<Vec<usize>>)> = Vec::new();
    for l in diags.iter().flat_map(|d| &d.labels) {
        if !ends.iter().any(|(id, _)| *id == l.span.file) {
            ends.push((l.span.file, window::line_ends(&map.get(l.span.file).text)));
        }
    }
    let mut out = String::new();
    for d in diags {
        let placed;
        let d = if has_long_line(map, d) {
            placed = locations_in_message(map, d);
            &placed
        } else {
            d
        };
        let file = d.span().map(|s| s.file);
        let mut related = Vec::new();
        if let Some(primary) = file {
            let mut others: Vec<FileId> = d
                .labels
                .iter()
                .map(|l| l.span.file)
                .filter(|f| *f != primary)
                .collect();
            others.dedup();
            for other in others {
                related.push(Report {
                    diag: d,
                    file: Some(other),
                    source: Some(named_source(map, &ends, other)),
                    related: Vec::new(),
                    is_note: true,
                });
            }
        }
        let report = Report {
            diag: d,
            file,
            source: file.map(|f| named_source(map, &ends, f)),
            related,
            is_note: false,
        };
        let _ = handler.render_report(&mut out, &report);
    }
    out
}

/// One diagnostic in the JSON shape editors read (`--format json`).
#[derive(Serialize)]
struct JsonDiagnostic<'a> {
    code: &'a str,
    severity: Severity,
    message: &'a str,
    file: Option<String>,
    line: Option<usize>,
    column: Option<usize>,
    labels: Vec<JsonLabel<'a>>,
    help: Option<&'a str>,
}

#[derive(Serialize)]
struct JsonLabel<'a> {
    file: String,
    start: u32,
    end: u32,
    line: usize,
    column: usize,
    end_line: usize,
    end_column: usize,
    text: &'a str,
}

/// Renders diagnostics as a JSON array, one object per diagnostic.
pub fn to_json(map: &SourceMap, diags: &[Diagnostic]) -> String {
    let items: Vec<JsonDiagnostic> = diags
        .iter()
        .map(|d| {
            let labels: Vec<JsonLabel> = d
                .labels
                .iter()
                .map(|l| {
                    let f = map.get(l.span.file);
                    let (line, column) = f.line_col(l.span.start as usize);
                    let (end_line, end_column) = f.line_col(l.span.end as usize);
                    JsonLabel {
                        file: f.path.display().to_string(),
                        start: l.span.start,
                        end: l.span.end,
                        line,
                        column,
                        end_line,
                        end_column,
                        text: &l.text,
                    }
                })
                .collect();
            JsonDiagnostic {
                code: d.code,
                severity: d.severity,
                message: &d.message,
                file: labels.first().map(|l| l.file.clone()),
                line: labels.first().map(|l| l.line),
                column: labels.first().map(|l| l.column),
                labels,
                help: d.help.as_deref(),
            }
        })
        .collect();
    serde_json::to_string_pretty(&items).unwrap_or_else(|_| "[]".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_close_names() {
        assert_eq!(
            did_you_mean("arm.k", ["arm.l", "leg.l", "spine"]),
            Some("arm.l")
        );
        assert_eq!(did_you_mean("zzzzzz", ["arm.l", "leg.l"]), None);
        assert_eq!(did_you_mean("knee.l", ["toe.l", "shin.l"]), None);
        assert_eq!(did_you_mean("leg.x", ["leg.r", "leg.l"]), Some("leg.l"));
    }
}
