//! The checker's diagnostics as LSP diagnostics: code, severity, the
//! primary span as the range, every other label as related information,
//! the help line appended to the message (and kept in `data` for quick
//! fixes). A diagnostic whose primary span is in another file (an include)
//! is shown on the document's first line, naming the place.

use super::analysis::Analysis;
use super::uri;
use crate::diag::{Diagnostic, Severity};
use lsp_types::{
    DiagnosticRelatedInformation, DiagnosticSeverity, Location, NumberOrString, Position, Range,
};

/// The LSP diagnostics of the document for `diags` (found on `analysis`).
pub fn to_lsp(analysis: &Analysis, diags: &[Diagnostic]) -> Vec<lsp_types::Diagnostic> {
    diags.iter().map(|d| one(analysis, d)).collect()
}

fn one(analysis: &Analysis, d: &Diagnostic) -> lsp_types::Diagnostic {
    let primary = d.span();
    let (range, elsewhere) = match primary {
        Some(s) if s.file == analysis.main => (analysis.range(s), None),
        Some(s) => {
            let file = analysis.sources.get(s.file);
            let (line, col) = file.line_col(s.start as usize);
            (
                Range::new(Position::new(0, 0), Position::new(0, 0)),
                Some(format!("{}:{line}:{col}", file.path.display())),
            )
        }
        None => (Range::new(Position::new(0, 0), Position::new(0, 0)), None),
    };
    let mut message = d.message.clone();
    if let Some(place) = elsewhere {
        message = format!("{message} (in {place})");
    }
    if let Some(help) = &d.help {
        message = format!("{message}\nhelp: {help}");
    }
    let related: Vec<DiagnosticRelatedInformation> = d
        .labels
        .iter()
        .enumerate()
        .filter(|(i, l)| *i > 0 || l.span.file != analysis.main)
        .filter(|(_, l)| !analysis.is_stdlib(l.span.file))
        .filter_map(|(_, l)| {
            let path = &analysis.sources.get(l.span.file).path;
            Some(DiagnosticRelatedInformation {
                location: Location::new(uri::from_path(path)?, analysis.range(l.span)),
                message: if l.text.is_empty() {
                    "here".into()
                } else {
                    l.text.clone()
                },
            })
        })
        .collect();
    let primary_label = d.labels.first().map(|l| l.text.as_str()).unwrap_or("");
    lsp_types::Diagnostic {
        range,
        severity: Some(match d.severity {
            Severity::Error => DiagnosticSeverity::ERROR,
            Severity::Warning => DiagnosticSeverity::WARNING,
        }),
        code: Some(NumberOrString::String(d.code.to_string())),
        code_description: None,
        source: Some("ekonte".into()),
        message: if primary_label.is_empty() {
            message
        } else {
            format!("{message}\n{primary_label}")
        },
        related_information: (!related.is_empty()).then_some(related),
        tags: None,
        data: d.help.as_ref().map(|h| serde_json::json!({ "help": h })),
    }
}

/// The name a `did you mean `NAME`?` help suggests, if it does.
pub fn suggestion(help: &str) -> Option<&str> {
    let rest = help.split("did you mean `").nth(1)?;
    let name = rest.split('`').next()?;
    // `did you mean the statement `say`?` names a statement, not a fix of
    // the word; replacing it would drop what follows.
    (!help.contains("did you mean the statement")).then_some(name)
}

#[cfg(test)]
mod tests {
    #[test]
    fn suggestions_are_read_from_help_lines() {
        assert_eq!(super::suggestion("did you mean `aki`?"), Some("aki"));
        assert_eq!(super::suggestion("did you mean the statement `say`?"), None);
        assert_eq!(super::suggestion("the cast is `a`, `b`"), None);
    }
}
