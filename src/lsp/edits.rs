//! Edits the server proposes: the whole document formatted by `ekonte fmt`,
//! and quick fixes for the diagnostics whose help says `did you mean …?`.

use super::analysis::Analysis;
use super::diagnostics::suggestion;
use crate::fmt::format_source;
use lsp_types::{
    CodeAction, CodeActionKind, CodeActionOrCommand, Position, Range, TextEdit, Uri, WorkspaceEdit,
};
use std::collections::HashMap;

/// The edit that formats the whole document, or `None` when it has syntax
/// errors (or is formatted already: no edit).
pub fn format(analysis: &Analysis) -> Option<Vec<TextEdit>> {
    let text = analysis.text();
    let formatted = format_source(analysis.main, text).ok()?;
    if formatted == text {
        return Some(Vec::new());
    }
    let end = analysis.main_lines().position(text, text.len());
    Some(vec![TextEdit::new(
        Range::new(Position::new(0, 0), end),
        formatted,
    )])
}

/// Quick fixes for the diagnostics the client sends (those of `range`):
/// each `did you mean `X`?` replaces the misspelt word with `X`.
pub fn quick_fixes(
    analysis: &Analysis,
    uri: &Uri,
    diagnostics: &[lsp_types::Diagnostic],
) -> Vec<CodeActionOrCommand> {
    let text = analysis.text();
    let lines = analysis.main_lines();
    let mut out = Vec::new();
    for d in diagnostics {
        let help = d
            .data
            .as_ref()
            .and_then(|v| v.get("help"))
            .and_then(|h| h.as_str())
            .map(str::to_string)
            .or_else(|| {
                d.message
                    .split("help: ")
                    .nth(1)
                    .map(|h| h.lines().next().unwrap_or("").to_string())
            });
        let Some(help) = help else { continue };
        let Some(name) = suggestion(&help) else {
            continue;
        };
        let start = lines.offset(text, d.range.start);
        let end = lines.offset(text, d.range.end);
        let word = text.get(start..end).unwrap_or("");
        // Only a misspelt word is replaced, never a longer span.
        if word.is_empty() || word.contains(char::is_whitespace) || word == name {
            continue;
        }
        let edit = TextEdit::new(d.range, name.to_string());
        out.push(CodeActionOrCommand::CodeAction(CodeAction {
            title: format!("Replace `{word}` with `{name}`"),
            kind: Some(CodeActionKind::QUICKFIX),
            diagnostics: Some(vec![d.clone()]),
            edit: Some(WorkspaceEdit {
                changes: Some(HashMap::from([(uri.clone(), vec![edit])])),
                ..Default::default()
            }),
            is_preferred: Some(true),
            ..Default::default()
        }));
    }
    out
}
