//! Which limb an element says it draws.
//!
//! An element names its limb with, in this order of precedence,
//! `data-limb`, `inkscape:label`, `id` or a `class` token. `data-limb` and
//! `inkscape:label` are always meant as limb names, so an unknown one is an
//! error; an `id` only when it is close to a limb name (editors give every
//! element an id such as `path815`); a class token only when it is a limb
//! name. A trailing `-N` or `_N` (how editors keep duplicated ids unique,
//! e.g. `arm.l-3`, `arm.l_2`) is ignored when the name without it is a limb.

use super::xml::INKSCAPE;
use crate::diag::did_you_mean;
use crate::skeleton::Skeleton;
use crate::source::{FileId, Span};
use roxmltree::{Attribute, Node};

/// What an element's attributes say about its limb.
#[derive(Debug, Clone, PartialEq)]
pub enum Label {
    /// A limb of the skeleton, named at `span`.
    Limb { name: String, span: Span },
    /// A name meant as a limb that the skeleton does not have.
    Unknown {
        written: String,
        span: Span,
        suggestion: Option<String>,
    },
    /// No label: the limb is inferred from the drawing.
    None,
}

/// The label of a drawing element.
pub fn of(file: FileId, node: Node, skeleton: &Skeleton) -> Label {
    let limbs = || skeleton.limbs.iter().map(|l| l.name.as_str());
    let explicit = [
        node.attribute_node("data-limb"),
        node.attribute_node((INKSCAPE, "label")),
    ];
    if let Some(attr) = explicit.into_iter().flatten().next() {
        let written = attr.value().trim();
        let span = super::xml::value_span(file, &attr);
        return match resolve(written, skeleton) {
            Some(name) => Label::Limb { name, span },
            None => Label::Unknown {
                written: written.to_string(),
                span,
                suggestion: did_you_mean(strip_suffix(written), limbs()).map(str::to_string),
            },
        };
    }
    if let Some(attr) = node.attribute_node("id") {
        let written = attr.value().trim();
        if let Some(name) = resolve(written, skeleton) {
            return Label::Limb {
                name,
                span: super::xml::value_span(file, &attr),
            };
        }
        if let Some(s) = did_you_mean(strip_suffix(written), limbs()) {
            return Label::Unknown {
                written: written.to_string(),
                span: super::xml::value_span(file, &attr),
                suggestion: Some(s.to_string()),
            };
        }
    }
    if let Some(attr) = node.attribute_node("class") {
        for (at, token) in tokens(attr.value()) {
            if let Some(name) = resolve(token, skeleton) {
                return Label::Limb {
                    name,
                    span: token_span(file, &attr, at, token.len()),
                };
            }
        }
    }
    Label::None
}

/// The limb a written name means: itself, or itself without a duplicate
/// suffix.
fn resolve(written: &str, skeleton: &Skeleton) -> Option<String> {
    [written, strip_suffix(written)]
        .into_iter()
        .find(|w| skeleton.limb(w).is_some())
        .map(str::to_string)
}

/// `arm.l-3` and `arm.l_2` without the suffix; other names unchanged.
fn strip_suffix(name: &str) -> &str {
    let digits = name.trim_end_matches(|c: char| c.is_ascii_digit());
    match digits.strip_suffix(['-', '_']) {
        Some(base) if digits.len() < name.len() && !base.is_empty() => base,
        _ => name,
    }
}

/// The white-space separated tokens of a value with their byte offsets.
fn tokens(value: &str) -> impl Iterator<Item = (usize, &str)> {
    value
        .split_whitespace()
        .map(move |t| (t.as_ptr() as usize - value.as_ptr() as usize, t))
}

fn token_span(file: FileId, attr: &Attribute, at: usize, len: usize) -> Span {
    let r = attr.range_value();
    if r.len() == attr.value().len() {
        Span::new(file, r.start + at, r.start + at + len)
    } else {
        Span::new(file, r.start, r.end)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicate_suffixes() {
        assert_eq!(strip_suffix("arm.l-3"), "arm.l");
        assert_eq!(strip_suffix("arm.l_12"), "arm.l");
        assert_eq!(strip_suffix("path815"), "path815");
        assert_eq!(strip_suffix("-3"), "-3");
    }
}
