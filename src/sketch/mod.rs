//! The sketch stage: a character's stick figure read from an SVG drawing.
//!
//! A panel's `NAME sketch "file.svg#group"` names a group of an SVG file
//! (found by `id`, else by `inkscape:label`; without `#group`, the group
//! named after the character, else the whole drawing). Every `<path>`,
//! `<polyline>`, `<polygon>` and `<line>` in it is one stroke (an
//! unlabelled path is one stroke per subpath; a labelled one joins the
//! subpaths that touch and must end up in one piece), mapped
//! through every `transform`, nested `<svg>` viewport and the root's
//! `viewBox`/`width`/`height` to panel pixels (y down); curves and arcs are
//! flattened to within [`limits::TOLERANCE`] px. Hidden elements
//! (`display: none`) and definitions are skipped. Strokes are labelled as
//! [`label`] explains, unlabelled ones inferred as [`infer`] explains, and
//! ordered from the body outwards ([`orient`]).
//!
//! The file is parsed safely ([`xml`]) and bounded everywhere ([`limits`]).
//! Diagnostics point into the SVG file, which the checker adds to the
//! compilation's source map:
//!
//! | code | problem |
//! |---|---|
//! | E0701 | the file cannot be read: too large, not UTF-8 (reported by the checker's loader) |
//! | E0702 | not well-formed XML |
//! | E0703 | entity declarations |
//! | E0704 | a limit: nodes, depth, path commands, strokes, points |
//! | E0705 | no group for the character, or several with its label |
//! | E0706 | a bad attribute value (`d`, `points`, `transform`, `viewBox`, lengths) |
//! | E0707 | a label that is not a limb of the skeleton |
//! | E0708 | a limb drawn twice |
//! | E0709 | strokes whose limb cannot be inferred |
//! | E0710 | a stroke, or the whole figure, with no length |
//! | E0711 | coordinates far outside the panel |
//! | E0712 | a group with no strokes |
//! | E0713 | a labelled element in separate pieces |
//! | W0701 | elements that are not read (`<circle>`, `<rect>`, `<text>`, …) |

mod arc;
mod assemble;
mod figure;
mod flatten;
mod geometry;
pub mod infer;
pub mod label;
pub mod limits;
pub mod orient;
mod path;
mod scan;
mod shape;
mod transform;
mod viewport;
pub mod xml;

pub use limits::MAX_SVG_BYTES;

use crate::board::Stroke;
use crate::diag::{did_you_mean, Diagnostic, Diagnostics, Warned};
use crate::skeleton::Skeleton;
use crate::source::{FileId, Span};

/// What to read: which SVG text, which group, for which character.
pub struct Request<'a> {
    /// The SVG file in the source map, and its text.
    pub file: FileId,
    pub text: &'a str,
    /// The group named after `#` in the reference, if any.
    pub group: Option<&'a str>,
    /// The character drawn, whose skeleton names the limbs.
    pub character: &'a str,
    pub skeleton: &'a Skeleton,
    /// The reference in the storyboard, for problems not inside the SVG.
    pub reference: Span,
}

/// Splits a reference `file.svg#group` into the file and the group.
pub fn split_reference(reference: &str) -> (&str, Option<&str>) {
    match reference.split_once('#') {
        Some((file, group)) => (file, Some(group)),
        None => (reference, None),
    }
}

/// Reads the figure: its strokes in panel pixels with the limbs they draw,
/// spans into the SVG file, and warnings; or every problem found.
pub fn read_figure(req: &Request) -> Result<Warned<Vec<Stroke>>, Diagnostics> {
    let doc = xml::parse(req.file, req.text).map_err(|d| vec![d])?;
    let group = find_group(req, &doc)?;
    let drawn = figure::collect(req.file, group, req.skeleton)?;
    let strokes = assemble::assemble(req, drawn.strokes, drawn.span)?;
    Ok(Warned {
        value: strokes,
        warnings: drawn.warnings,
    })
}

fn find_group<'a, 'i>(
    req: &Request,
    doc: &'a roxmltree::Document<'i>,
) -> Result<roxmltree::Node<'a, 'i>, Diagnostics> {
    let name = req.group.unwrap_or(req.character);
    let found = figure::find(doc, name);
    match found[..] {
        [one] => Ok(one),
        [] if req.group.is_none() => Ok(doc.root_element()),
        [] => {
            let names = figure::group_names(doc);
            let mut d = Diagnostic::error("E0705", format!("no group `{name}` in the sketch"))
                .at(req.reference, "no element has this id or Inkscape label");
            d = match did_you_mean(name, names.iter().map(String::as_str)) {
                Some(s) => d.with_help(format!("did you mean `{s}`?")),
                None if names.is_empty() => d.with_help(
                    "group the character's strokes and give the group an id (Inkscape: Object ▸ Object Properties)",
                ),
                None => {
                    let names: Vec<&str> = names.iter().map(String::as_str).collect();
                    d.with_help(format!("the groups are {}", crate::diag::quoted_list(&names)))
                }
            };
            Err(vec![d])
        }
        [first, ..] => {
            let mut d = Diagnostic::error("E0705", format!("several groups are labelled `{name}`"))
                .at(req.reference, "which one?");
            for n in found.iter().take(4) {
                d = d.at(xml::tag_span(req.file, *n), "labelled so");
            }
            let _ = first;
            Err(vec![d.with_help(
                "give the character's group a unique id and name it after `#`",
            )])
        }
    }
}
