//! Go to definition, find references and the document's outline.

use super::analysis::Analysis;
use super::index::Kind;
use super::uri;
use lsp_types::{DocumentSymbol, Location, Position, Range, SymbolKind};
use std::path::Path;

/// Where the name, include or sketch at `position` is defined: the
/// definition in a user file (the stdlib's are compiled into the binary,
/// not on the disk), or the start of an included or sketched file.
pub fn definition(analysis: &Analysis, position: Position) -> Vec<Location> {
    let text = analysis.text();
    let offset = analysis.main_lines().offset(text, position);
    let Some((kind, name, _)) = analysis.index.at(analysis.main, offset) else {
        return Vec::new();
    };
    if matches!(kind, Kind::Include | Kind::Sketch) {
        let start = Range::new(Position::new(0, 0), Position::new(0, 0));
        return uri::from_path(Path::new(name))
            .map(|u| vec![Location::new(u, start)])
            .unwrap_or_default();
    }
    analysis
        .index
        .definitions(kind, name)
        .filter(|d| !analysis.is_stdlib(d.span.file))
        .filter_map(|d| location(analysis, d.span))
        .take(1)
        .collect()
}

/// Every use of the name, include or sketch at `position` in the document
/// and the files it includes, with the definition when asked for.
pub fn references(analysis: &Analysis, position: Position, with_definition: bool) -> Vec<Location> {
    let text = analysis.text();
    let offset = analysis.main_lines().offset(text, position);
    let Some((kind, name, _)) = analysis.index.at(analysis.main, offset) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    if with_definition {
        for d in analysis.index.definitions(kind, name) {
            if !analysis.is_stdlib(d.span.file) {
                out.extend(location(analysis, d.span));
            }
        }
    }
    for r in &analysis.index.references {
        if kind.matches(r.kind) && r.name == name && !analysis.is_stdlib(r.span.file) {
            out.extend(location(analysis, r.span));
        }
    }
    out
}

fn location(analysis: &Analysis, span: crate::source::Span) -> Option<Location> {
    let path = &analysis.sources.get(span.file).path;
    Some(Location::new(uri::from_path(path)?, analysis.range(span)))
}

/// The document's outline: its panels, numbered, with their times when the
/// storyboard checks clean.
pub fn symbols(analysis: &Analysis) -> Vec<DocumentSymbol> {
    let main = analysis.main;
    analysis
        .index
        .panels
        .iter()
        .filter(|p| p.keyword.file == main)
        .enumerate()
        .map(|(i, p)| {
            let name = match &p.name {
                Some(n) if !n.trim().is_empty() => format!("{} {n}", i + 1),
                _ => format!("{} (panel)", i + 1),
            };
            let detail = analysis.board.as_ref().and_then(|b| {
                b.panels
                    .iter()
                    .find(|bp| bp.span.file == main && bp.span.start == p.keyword.start)
                    .map(|bp| format!("{:.2}s–{:.2}s", bp.start, bp.end))
            });
            let selection = p.name_span.map_or(p.keyword, |n| p.keyword.join(n));
            #[allow(deprecated)]
            DocumentSymbol {
                name,
                detail,
                kind: SymbolKind::EVENT,
                tags: None,
                deprecated: None,
                range: analysis.range(p.whole),
                selection_range: analysis.range(selection),
                children: None,
            }
        })
        .collect()
}
