//! Finding a character's group in the document and collecting the strokes
//! drawn in it, in panel pixels.

use super::flatten::{flatten, TooManyPoints};
use super::label::{self, Label};
use super::limits::{MAX_PATH_COMMANDS, MAX_PIXELS, MAX_POINTS_PER_STROKE, MAX_STROKES};
use super::transform::Affine;
use super::{shape, viewport, xml};
use crate::diag::{Diagnostic, Diagnostics};
use crate::skeleton::Skeleton;
use crate::source::{FileId, Span};
use roxmltree::{Document, Node};
use std::collections::BTreeMap;

const SVG: &str = "http://www.w3.org/2000/svg";

/// A stroke as drawn, before its limb is known for sure.
#[derive(Debug, Clone)]
pub struct RawStroke {
    /// What the element's attributes say about its limb.
    pub label: Label,
    /// Panel pixels, in the order drawn.
    pub points: Vec<[f64; 2]>,
    /// The element that draws it.
    pub span: Span,
}

/// Everything drawn in a figure's group.
pub struct Drawn {
    /// The strokes, in document order.
    pub strokes: Vec<RawStroke>,
    /// Elements that were not read.
    pub warnings: Diagnostics,
    /// The group's start tag.
    pub span: Span,
}

/// The state of one walk over a figure.
struct Walk<'s> {
    file: FileId,
    skeleton: &'s Skeleton,
    strokes: Vec<RawStroke>,
    errors: Diagnostics,
    /// Elements not read, by tag name: how many and the first one.
    ignored: BTreeMap<String, (usize, Span)>,
    /// Path commands left for the whole file.
    budget: usize,
}

/// Collects the strokes drawn in `group` (a `<g>`, an `<svg>` or a single
/// drawing element), mapped to panel pixels.
pub fn collect(file: FileId, group: Node, skeleton: &Skeleton) -> Result<Drawn, Diagnostics> {
    let mut walk = Walk {
        file,
        skeleton,
        strokes: Vec::new(),
        errors: Vec::new(),
        ignored: BTreeMap::new(),
        budget: MAX_PATH_COMMANDS,
    };
    let ctm = walk.ctm_of(group);
    let mut stack = vec![(group, ctm)];
    while let Some((node, ctm)) = stack.pop() {
        if walk.strokes.len() > MAX_STROKES {
            walk.errors.push(
                Diagnostic::error("E0704", "the figure has too many strokes")
                    .at(
                        xml::tag_span(file, node),
                        format!("more than {MAX_STROKES} strokes"),
                    )
                    .with_help("a stick figure has one stroke per limb"),
            );
            break;
        }
        if walk.budget == 0 {
            break;
        }
        let ctm = ctm.then_after(viewport::own_transform(file, node, &mut walk.errors));
        let name = node.tag_name().name();
        match name {
            "g" | "svg" | "a" | "switch" => {
                // Reversed, so that children pop in document order.
                let kids: Vec<Node> = node.children().filter(|c| walk.is_drawn(*c)).collect();
                stack.extend(kids.into_iter().rev().map(|c| (c, ctm)));
            }
            "path" | "line" | "polyline" | "polygon" => walk.shape(node, &ctm),
            // A circle or an ellipse is a stroke only when labelled (a head):
            // unlabelled, it is decoration.
            "circle" | "ellipse" if label::of(file, node, walk.skeleton) != Label::None => {
                walk.shape(node, &ctm)
            }
            _ => {
                let entry = walk
                    .ignored
                    .entry(name.to_string())
                    .or_insert((0, xml::tag_span(file, node)));
                entry.0 += 1;
            }
        }
    }
    if !walk.errors.is_empty() {
        return Err(walk.errors);
    }
    let warnings = walk
        .ignored
        .into_iter()
        .map(|(name, (count, span))| {
            let what = if count == 1 {
                format!("a `<{name}>` element is not read as a stroke")
            } else {
                format!("{count} `<{name}>` elements are not read as strokes")
            };
            Diagnostic::warning("W0701", what)
                .at(span, "ignored")
                .with_help("draw limbs with `<path>`, `<polyline>` or `<line>`; a head is a short stroke from the neck up, or a `<circle>` labelled `head`")
        })
        .collect();
    Ok(Drawn {
        strokes: walk.strokes,
        warnings,
        span: xml::tag_span(file, group),
    })
}

/// The elements that can carry a figure's group: the first with this `id`,
/// else those with this `inkscape:label`.
pub fn find<'a, 'i>(doc: &'a Document<'i>, name: &str) -> Vec<Node<'a, 'i>> {
    let elements = || doc.descendants().filter(Node::is_element);
    if let Some(n) = elements().find(|n| n.attribute("id") == Some(name)) {
        return vec![n];
    }
    elements()
        .filter(|n| n.attribute((xml::INKSCAPE, "label")) == Some(name))
        .collect()
}

/// The ids and labels of the document's groups, for a help line.
pub fn group_names(doc: &Document) -> Vec<String> {
    let mut names: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("g"))
        .flat_map(|n| [n.attribute("id"), n.attribute((xml::INKSCAPE, "label"))])
        .flatten()
        .map(str::to_string)
        .collect();
    names.sort();
    names.dedup();
    names
}

impl Walk<'_> {
    /// Whether a child is part of the rendered drawing (an SVG element,
    /// not hidden, not a definition).
    fn is_drawn(&self, node: Node) -> bool {
        if !node.is_element() || !matches!(node.tag_name().namespace(), None | Some(SVG)) {
            return false;
        }
        let hidden = node.attribute("display") == Some("none")
            || node.attribute("style").is_some_and(|s| {
                s.split(';').any(|d| {
                    let mut kv = d.splitn(2, ':').map(str::trim);
                    kv.next() == Some("display") && kv.next() == Some("none")
                })
            });
        let definition = matches!(
            node.tag_name().name(),
            "defs"
                | "symbol"
                | "clipPath"
                | "mask"
                | "marker"
                | "pattern"
                | "metadata"
                | "title"
                | "desc"
                | "style"
                | "script"
        );
        !hidden && !definition
    }

    /// The map from a node's parent's user units to panel pixels.
    fn ctm_of(&mut self, node: Node) -> Affine {
        let mut chain: Vec<Node> = node.ancestors().skip(1).filter(Node::is_element).collect();
        chain.reverse();
        chain.into_iter().fold(Affine::IDENTITY, |ctm, n| {
            ctm.then_after(viewport::own_transform(self.file, n, &mut self.errors))
        })
    }

    /// Reads a drawing element into strokes.
    fn shape(&mut self, node: Node, ctm: &Affine) {
        let Some(segments) = shape::segments(self.file, node, &mut self.budget, &mut self.errors)
        else {
            return;
        };
        let span = xml::element_span(self.file, node);
        let pieces = match flatten(&segments, ctm, MAX_POINTS_PER_STROKE) {
            Ok(p) => p,
            Err(TooManyPoints) => {
                self.errors.push(
                    Diagnostic::error("E0704", "the stroke has too many points")
                        .at(span, format!("more than {MAX_POINTS_PER_STROKE} points once curves are flattened"))
                        .with_help("simplify the path (Inkscape: Path ▸ Simplify)"),
                );
                return;
            }
        };
        if pieces
            .iter()
            .flatten()
            .any(|p| !(p[0].abs() <= MAX_PIXELS && p[1].abs() <= MAX_PIXELS))
        {
            self.errors.push(
                Diagnostic::error("E0711", "the stroke lies far outside the panel")
                    .at(span, "coordinates beyond ±10,000,000 px once transformed")
                    .with_help("check the `transform`, `viewBox` and `width`/`height` of the drawing and its groups"),
            );
            return;
        }
        let label = label::of(self.file, node, self.skeleton);
        // A labelled element is one limb, perhaps combined from touching
        // pieces; an unlabelled one may draw several limbs, one per subpath.
        let pieces = match label {
            Label::None => pieces,
            _ => join(pieces),
        };
        if pieces.iter().any(|p| p.len() > MAX_POINTS_PER_STROKE) {
            self.errors.push(
                Diagnostic::error("E0704", "the stroke has too many points")
                    .at(
                        span,
                        format!(
                            "more than {MAX_POINTS_PER_STROKE} points once curves are flattened"
                        ),
                    )
                    .with_help("simplify the path (Inkscape: Path ▸ Simplify)"),
            );
            return;
        }
        if pieces.len() > 1 {
            if let Label::Limb { name, .. } = &label {
                self.errors.push(
                    Diagnostic::error("E0713", format!("limb `{name}` is drawn in {} separate pieces", pieces.len()))
                        .at(span, "one limb, several pieces")
                        .with_help("draw each limb as one connected line (Inkscape: Path ▸ Combine joins only touching ends)"),
                );
                return;
            }
        }
        for points in pieces {
            self.strokes.push(RawStroke {
                label: label.clone(),
                points,
                span,
            });
        }
    }
}

/// Joins subpaths that continue where the previous one ended.
fn join(pieces: Vec<Vec<[f64; 2]>>) -> Vec<Vec<[f64; 2]>> {
    let mut out: Vec<Vec<[f64; 2]>> = Vec::new();
    for piece in pieces {
        match out.last_mut() {
            Some(last)
                if last
                    .last()
                    .zip(piece.first())
                    .is_some_and(|(a, b)| super::geometry::distance(*a, *b) < 1e-6) =>
            {
                last.extend_from_slice(&piece[1..]);
            }
            _ => out.push(piece),
        }
    }
    out
}
