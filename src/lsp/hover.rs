//! Hover: a quantity in SI units, the definition of a named thing (pose,
//! style, shot, angle, camera, character, skeleton), a panel's place on the
//! timeline.

use super::analysis::Analysis;
use super::index::Kind;
use crate::check::{convert_quantity, Dim};
use crate::source::Span;
use crate::syntax::ast::{Quantity, Unit};
use lsp_types::{Hover, HoverContents, MarkupContent, MarkupKind, Position};

/// The hover at `position` of the analysed document.
pub fn hover(analysis: &Analysis, position: Position) -> Option<Hover> {
    let text = analysis.text();
    let offset = analysis.main_lines().offset(text, position);
    let (markdown, span) = panel(analysis, offset)
        .or_else(|| name(analysis, offset))
        .or_else(|| quantity(analysis, offset))?;
    Some(Hover {
        contents: HoverContents::Markup(MarkupContent {
            kind: MarkupKind::Markdown,
            value: markdown,
        }),
        range: Some(analysis.range(span)),
    })
}

/// A panel's keyword or name: its start, end and frames.
fn panel(analysis: &Analysis, offset: usize) -> Option<(String, Span)> {
    let main = analysis.main;
    let (number, site) = analysis
        .index
        .panels
        .iter()
        .filter(|p| p.keyword.file == main)
        .enumerate()
        .find(|(_, p)| {
            let on = |s: Span| (s.start as usize) <= offset && offset <= s.end as usize;
            on(p.keyword) || p.name_span.is_some_and(on)
        })?;
    let span = site
        .name_span
        .map_or(site.keyword, |n| site.keyword.join(n));
    let title = match &site.name {
        Some(n) => format!("panel {} \u{201c}{n}\u{201d}", number + 1),
        None => format!("panel {}", number + 1),
    };
    let timing = analysis
        .board
        .as_ref()
        .and_then(|b| {
            b.panels
                .iter()
                .find(|p| p.span.start == site.keyword.start && same_file(analysis, p.span))
        })
        .map(|p| {
            format!(
                "{:.3} s – {:.3} s ({:.3} s; frames {}–{} at {} fps)",
                p.start,
                p.end,
                p.end - p.start,
                p.start_frame,
                p.end_frame,
                analysis.fps
            )
        })
        .unwrap_or_else(|| "times known once the storyboard checks clean".into());
    Some((format!("**{title}**\n\n{timing}"), span))
}

fn same_file(analysis: &Analysis, span: Span) -> bool {
    span.file == analysis.main
}

/// A name: its definition, as written.
fn name(analysis: &Analysis, offset: usize) -> Option<(String, Span)> {
    let (kind, name, span) = analysis.index.at(analysis.main, offset)?;
    if matches!(kind, Kind::Include | Kind::Sketch) {
        return Some((format!("{} `{name}`", kind.word()), span));
    }
    let Some(def) = analysis.index.definitions(kind, name).next() else {
        return Some((format!("{} `{name}` (not defined)", kind.word()), span));
    };
    let file = &analysis.sources.get(def.whole.file).path;
    let mut shown = analysis.slice(def.whole).to_string();
    const MAX_LINES: usize = 20;
    if shown.lines().count() > MAX_LINES {
        shown = shown.lines().take(MAX_LINES).collect::<Vec<_>>().join("\n") + "\n…";
    }
    let line = analysis
        .sources
        .get(def.whole.file)
        .line_col(def.whole.start as usize)
        .0;
    Some((
        format!(
            "{} `{}` — {}:{line}\n\n```ekonte\n{shown}\n```",
            def.kind.word(),
            def.name,
            file.display()
        ),
        span,
    ))
}

/// A number with its unit under the cursor, in SI units.
fn quantity(analysis: &Analysis, offset: usize) -> Option<(String, Span)> {
    let text = analysis.text();
    let (start, end) = token_at(text, offset)?;
    let token = &text[start..end];
    let digits = token
        .char_indices()
        .take_while(|(i, c)| c.is_ascii_digit() || *c == '.' || (*i == 0 && matches!(c, '-' | '+')))
        .last()
        .map(|(i, c)| i + c.len_utf8())?;
    let (number, mut unit_text) = token.split_at(digits);
    let value: f64 = number.parse().ok()?;
    let mut end = end;
    if unit_text.is_empty() && text[end..].starts_with(" frames") {
        unit_text = "frames";
        end += " frames".len();
    }
    let unit = if unit_text.is_empty() {
        None
    } else {
        Some(Unit::parse(unit_text)?)
    };
    let dim = match unit {
        None => return None,
        Some(Unit::Seconds | Unit::Milliseconds | Unit::Frames) => Dim::Time,
        Some(Unit::Metres | Unit::Centimetres | Unit::Millimetres) => Dim::Length,
        Some(Unit::Degrees | Unit::Radians) => Dim::Angle,
        Some(Unit::Pixels) => Dim::Pixels,
        Some(Unit::Percent) => Dim::Ratio,
    };
    let span = Span::new(analysis.main, start, end);
    let q = Quantity {
        value,
        unit,
        raw: number.to_string(),
        span,
    };
    let si = convert_quantity(&q, dim, analysis.fps).ok()?;
    let shown = match dim {
        Dim::Time => format!(
            "{} s ({} frames at {} fps)",
            fmt(si),
            fmt(si * analysis.fps),
            analysis.fps
        ),
        Dim::Length => format!("{} m", fmt(si)),
        Dim::Angle => format!("{} rad ({}°)", fmt(si), fmt(si.to_degrees())),
        Dim::Pixels => format!("{} px (drawing coordinate)", fmt(si)),
        Dim::Ratio => format!("{} (ratio)", fmt(si)),
        Dim::Number => fmt(si),
    };
    Some((format!("`{}` = **{shown}**", &text[start..end]), span))
}

/// A number for people: up to six decimals, trailing zeros dropped.
fn fmt(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// The byte range of the number-and-unit token around `offset`, outside
/// strings and comments.
fn token_at(text: &str, offset: usize) -> Option<(usize, usize)> {
    let offset = offset.min(text.len());
    if !text.is_char_boundary(offset) {
        return None;
    }
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let before = &text[line_start..offset];
    if before.matches('"').count() % 2 == 1 || before.contains("//") {
        return None;
    }
    let part = |c: char| c.is_ascii_alphanumeric() || matches!(c, '.' | '%' | '-' | '+');
    let start = offset
        - text[..offset]
            .chars()
            .rev()
            .take_while(|&c| part(c))
            .map(char::len_utf8)
            .sum::<usize>();
    let end = offset
        + text[offset..]
            .chars()
            .take_while(|&c| part(c))
            .map(char::len_utf8)
            .sum::<usize>();
    let first = text[start..end].chars().next()?;
    (first.is_ascii_digit() || matches!(first, '-' | '+' | '.')).then_some((start, end))
}

#[cfg(test)]
mod tests {
    #[test]
    fn numbers_read_for_people() {
        assert_eq!(super::fmt(1.5), "1.5");
        assert_eq!(super::fmt(0.0162), "0.0162");
        assert_eq!(super::fmt(2.0), "2");
    }
}
