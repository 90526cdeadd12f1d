//! From the strokes as drawn to the Board's strokes: labels checked, the
//! missing ones inferred, every stroke ordered from its root.

use super::figure::RawStroke;
use super::label::Label;
use super::{geometry, infer, orient, xml, Request};
use crate::board::Stroke;
use crate::diag::{Diagnostic, Diagnostics};
use crate::source::Span;

/// Checks the labels, infers the missing ones and orders every stroke.
pub fn assemble(
    req: &Request,
    raw: Vec<RawStroke>,
    group: Span,
) -> Result<Vec<Stroke>, Diagnostics> {
    let mut errors = Vec::new();
    if raw.is_empty() {
        return Err(vec![Diagnostic::error(
            "E0712",
            "the sketch has no strokes for this figure",
        )
        .at(group, "nothing drawn in here")
        .at(req.reference, "sketch used here")
        .with_help(
            "draw each limb as a `<path>`, `<polyline>` or `<line>` inside the group",
        )]);
    }
    let sized = |s: &RawStroke| geometry::length(&s.points) > 0.0;
    if !raw.iter().any(sized) {
        return Err(vec![Diagnostic::error(
            "E0710",
            "the figure has no size: all its points are the same",
        )
        .at(group, "every stroke of this figure is a single point")
        .with_help(
            "check the coordinates and the `transform` of the group (a `scale(0)`?)",
        )]);
    }
    let mut points = Vec::new();
    let mut labels = Vec::new();
    let mut spans = Vec::new();
    for s in raw {
        if !sized(&s) {
            errors.push(
                Diagnostic::error("E0710", "the stroke has no length")
                    .at(s.span, "all its points are the same")
                    .with_help(
                        "a stroke goes from one joint to another; delete the dot or redraw it",
                    ),
            );
            continue;
        }
        match &s.label {
            Label::Limb { name, span } => {
                if let Some(k) = labels
                    .iter()
                    .position(|l: &Option<String>| l.as_deref() == Some(name))
                {
                    errors.push(
                        Diagnostic::error("E0708", format!("limb `{name}` is drawn twice"))
                            .at(*span, "second stroke")
                            .at(spans[k], "first stroke")
                            .with_help("draw each limb with one stroke"),
                    );
                    continue;
                }
            }
            Label::Unknown {
                written,
                span,
                suggestion,
            } => {
                let names: Vec<&str> = req.skeleton.limbs.iter().map(|l| l.name.as_str()).collect();
                let d = Diagnostic::error("E0707", format!("unknown limb `{written}`"))
                    .at(*span, format!("not a limb of `{}`", req.skeleton.name));
                errors.push(match suggestion {
                    Some(x) => d.with_help(format!("did you mean `{x}`?")),
                    None => d.with_help(format!(
                        "the limbs are {}",
                        crate::diag::quoted_list(&names)
                    )),
                });
                continue;
            }
            Label::None => {}
        }
        labels.push(match s.label {
            Label::Limb { name, .. } => Some(name),
            _ => None,
        });
        spans.push(s.span);
        points.push(s.points);
    }
    infer::infer(&points, &mut labels, req.skeleton);
    let unknown: Vec<usize> = (0..labels.len()).filter(|&i| labels[i].is_none()).collect();
    if !unknown.is_empty() {
        let lines: Vec<String> = unknown
            .iter()
            .map(|&i| xml::line_of(req.text, spans[i]).to_string())
            .collect();
        let (what, lines) = match lines.len() {
            1 => ("a stroke".to_string(), format!("line {}", lines[0])),
            n => (
                format!("{n} strokes"),
                format!("lines {}", lines.join(", ")),
            ),
        };
        let mut d = Diagnostic::error(
            "E0709",
            format!(
                "cannot tell which limb {what} on {lines} draw{}",
                if unknown.len() == 1 { "s" } else { "" }
            ),
        );
        for &i in unknown.iter().take(8) {
            d = d.at(
                spans[i],
                "no limb label, and its place in the figure does not say",
            );
        }
        errors.push(d.with_help(
            "label each such stroke with its limb: `id=\"arm.l\"`, `inkscape:label=\"arm.l\"` (Inkscape: Object ▸ Object Properties), `class` or `data-limb`",
        ));
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let labels: Vec<Option<String>> = labels;
    orient::orient(&mut points, &labels);
    Ok(points
        .into_iter()
        .zip(labels)
        .zip(spans)
        .filter_map(|((points, limb), span)| {
            let limb = limb?;
            let joints = req.skeleton.limb(&limb)?.joints.clone();
            Some(Stroke {
                limb,
                joints,
                points,
                span,
            })
        })
        .collect())
}
