//! Parsing the SVG text as XML, safely: no external entities (roxmltree
//! never fetches them), no entity declarations at all (which also rules out
//! billion-laughs), a bounded number of nodes and a bounded depth.

use super::limits::{MAX_DEPTH, MAX_NODES};
use super::scan::Bad;
use crate::diag::Diagnostic;
use crate::source::{FileId, Span};
use roxmltree::{Attribute, Document, Node, ParsingOptions, TextPos};

/// The Inkscape namespace, for `inkscape:label`.
pub const INKSCAPE: &str = "http://www.inkscape.org/namespaces/inkscape";

/// Parses `text` (the file `file`), refusing entity declarations, too many
/// nodes and too deep nesting.
pub fn parse(file: FileId, text: &str) -> Result<Document<'_>, Diagnostic> {
    if let Some(at) = text.find("<!ENTITY") {
        return Err(
            Diagnostic::error("E0703", "entity declarations are not allowed in a sketch")
                .at(
                    Span::new(file, at, at + "<!ENTITY".len()),
                    "entity declared here",
                )
                .with_help("save the drawing as plain SVG (Inkscape: File ▸ Save As ▸ Plain SVG)"),
        );
    }
    let options = ParsingOptions {
        allow_dtd: true,
        nodes_limit: MAX_NODES,
        entity_resolver: None,
    };
    let doc = Document::parse_with_options(text, options).map_err(|e| xml_error(file, text, e))?;
    check_depth(file, &doc)?;
    Ok(doc)
}

fn xml_error(file: FileId, text: &str, e: roxmltree::Error) -> Diagnostic {
    if let roxmltree::Error::NodesLimitReached = e {
        return Diagnostic::error("E0704", "the sketch has too many XML nodes")
            .at(
                Span::new(file, 0, 0),
                format!("more than {MAX_NODES} nodes"),
            )
            .with_help(
                "a stick figure needs a few elements; remove hidden layers and embedded images",
            );
    }
    let at = offset(text, e.pos());
    let end = text[at..].chars().next().map_or(at, |c| at + c.len_utf8());
    let message = e.to_string();
    // roxmltree appends "at ROW:COL"; the span shows where.
    let message = match message.rfind(" at ") {
        Some(i) if message[i + 4..].contains(':') => message[..i].to_string(),
        _ => message,
    };
    Diagnostic::error("E0702", "the sketch is not well-formed XML")
        .at(Span::new(file, at, end), message)
        .with_help("open the file in an SVG editor and save it again")
}

/// The byte offset of a row and column (1-based, columns in characters).
fn offset(text: &str, pos: TextPos) -> usize {
    let mut line_start = 0;
    for _ in 1..pos.row {
        match text[line_start..].find('\n') {
            Some(i) => line_start += i + 1,
            None => return text.len(),
        }
    }
    let line = &text[line_start..];
    let col: usize = line
        .chars()
        .take(pos.col.saturating_sub(1) as usize)
        .map(char::len_utf8)
        .sum();
    line_start + col
}

/// Refuses elements nested deeper than [`MAX_DEPTH`], before anything walks
/// the tree.
fn check_depth(file: FileId, doc: &Document) -> Result<(), Diagnostic> {
    let mut stack = vec![(doc.root(), 0usize)];
    while let Some((node, depth)) = stack.pop() {
        if depth > MAX_DEPTH {
            return Err(
                Diagnostic::error("E0704", "the sketch is nested too deeply")
                    .at(
                        tag_span(file, node),
                        format!("more than {MAX_DEPTH} levels deep"),
                    )
                    .with_help("ungroup the drawing (Inkscape: Object ▸ Ungroup)"),
            );
        }
        stack.extend(
            node.children()
                .filter(Node::is_element)
                .map(|c| (c, depth + 1)),
        );
    }
    Ok(())
}

/// The span of an element's start: `<` and its name.
pub fn tag_span(file: FileId, node: Node) -> Span {
    let r = node.range();
    let name = node.tag_name().name().len();
    // A prefixed name (`svg:path`) is longer; find the end of the name.
    let text = &node.document().input_text()[r.clone()];
    let end = text
        .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
        .unwrap_or(1 + name);
    Span::new(file, r.start, r.start + end.max(1))
}

/// The span of a whole element when it fits on one line, else of its start.
pub fn element_span(file: FileId, node: Node) -> Span {
    let r = node.range();
    if node.document().input_text()[r.clone()].contains('\n') {
        tag_span(file, node)
    } else {
        Span::new(file, r.start, r.end)
    }
}

/// The span of an attribute's value (without quotes).
pub fn value_span(file: FileId, attr: &Attribute) -> Span {
    let r = attr.range_value();
    Span::new(file, r.start, r.end)
}

/// The span of a problem inside an attribute's value. When the value was
/// written with entity references, offsets in the decoded value do not match
/// the file, so the whole value is shown.
pub fn bad_span(file: FileId, attr: &Attribute, bad: &Bad) -> Span {
    let r = attr.range_value();
    if r.len() == attr.value().len() {
        Span::new(
            file,
            r.start + bad.start.min(r.len()),
            r.start + bad.end.min(r.len()),
        )
    } else {
        Span::new(file, r.start, r.end)
    }
}

/// The error for a bad attribute value.
pub fn bad_value(file: FileId, attr: &Attribute, bad: &Bad, name: &str) -> Diagnostic {
    Diagnostic::error("E0706", format!("bad `{name}` value in the sketch"))
        .at(bad_span(file, attr, bad), bad.message.clone())
        .with_help("fix the attribute in a text editor, or redraw the element")
}

/// The 1-based line of a span's start.
pub fn line_of(text: &str, span: Span) -> usize {
    let at = (span.start as usize).min(text.len());
    text.as_bytes()[..at]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_row_and_column_to_bytes() {
        let t = "ab\nçd\nxyz";
        assert_eq!(offset(t, TextPos::new(1, 1)), 0);
        assert_eq!(offset(t, TextPos::new(2, 2)), 5);
        assert_eq!(offset(t, TextPos::new(3, 3)), 9);
    }

    #[test]
    fn refuses_entities_and_depth() {
        let f = FileId(0);
        assert_eq!(
            parse(f, "<!DOCTYPE svg [<!ENTITY a \"x\">]><svg/>")
                .unwrap_err()
                .code,
            "E0703"
        );
        let deep = format!("<svg>{}{}</svg>", "<g>".repeat(200), "</g>".repeat(200));
        assert_eq!(parse(f, &deep).unwrap_err().code, "E0704");
        assert_eq!(parse(f, "<svg><g></svg>").unwrap_err().code, "E0702");
        assert!(parse(f, "<!DOCTYPE svg PUBLIC \"-//W3C//DTD SVG 1.1//EN\" \"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd\"><svg/>").is_ok());
    }
}
