//! The geometry of the drawing elements, as path segments.

use super::limits::MAX_PATH_COMMANDS;
use super::path::{self, PathError, Segment};
use super::scan::{self, Bad};
use super::{viewport, xml};
use crate::diag::{Diagnostic, Diagnostics};
use crate::source::FileId;
use roxmltree::Node;

/// Points a `<circle>` or `<ellipse>` is drawn with.
const ELLIPSE_POINTS: usize = 24;

/// The segments of a drawing element (`path`, `line`, `polyline`,
/// `polygon`, and a labelled `circle` or `ellipse`) in its user units, spending path commands from `budget`;
/// `None`, with the problem in `errors`, when they cannot be read.
pub fn segments(
    file: FileId,
    node: Node,
    budget: &mut usize,
    errors: &mut Diagnostics,
) -> Option<Vec<Segment>> {
    match node.tag_name().name() {
        "path" => {
            let attr = node.attribute_node("d")?;
            match path::parse(attr.value(), budget) {
                Ok(s) => Some(s),
                Err(PathError::Syntax(bad)) => {
                    errors.push(xml::bad_value(file, &attr, &bad, "d"));
                    None
                }
                Err(PathError::TooMany(at)) => {
                    let bad = Bad::new(at, at + 1, "");
                    errors.push(
                        Diagnostic::error("E0704", "the sketch has too many path commands")
                            .at(
                                xml::bad_span(file, &attr, &bad),
                                format!("more than {MAX_PATH_COMMANDS} in the file"),
                            )
                            .with_help("simplify the paths (Inkscape: Path ▸ Simplify)"),
                    );
                    None
                }
            }
        }
        "line" => {
            let mut coord = |name: &str| -> Option<f64> {
                let Some(attr) = node.attribute_node(name) else {
                    return Some(0.0);
                };
                match viewport::length(attr.value()) {
                    Ok(Some(v)) => Some(v),
                    Ok(None) => {
                        let bad =
                            Bad::new(0, attr.value().len(), "percentages are not supported here");
                        errors.push(xml::bad_value(file, &attr, &bad, name));
                        None
                    }
                    Err(bad) => {
                        errors.push(xml::bad_value(file, &attr, &bad, name));
                        None
                    }
                }
            };
            let (x1, y1, x2, y2) = (coord("x1")?, coord("y1")?, coord("x2")?, coord("y2")?);
            Some(vec![Segment::Move([x1, y1]), Segment::Line([x2, y2])])
        }
        "circle" | "ellipse" => {
            let mut length = |name: &str| -> Option<f64> {
                let attr = node.attribute_node(name)?;
                match viewport::length(attr.value()) {
                    Ok(Some(v)) => Some(v),
                    Ok(None) => {
                        let bad =
                            Bad::new(0, attr.value().len(), "percentages are not supported here");
                        errors.push(xml::bad_value(file, &attr, &bad, name));
                        None
                    }
                    Err(bad) => {
                        errors.push(xml::bad_value(file, &attr, &bad, name));
                        None
                    }
                }
            };
            let (cx, cy) = (length("cx").unwrap_or(0.0), length("cy").unwrap_or(0.0));
            let (rx, ry) = if node.tag_name().name() == "circle" {
                let r = length("r")?;
                (r, r)
            } else {
                (length("rx")?, length("ry")?)
            };
            // From the bottom (y down) round and back: a closed stroke.
            let mut segs = vec![Segment::Move([cx, cy + ry])];
            for i in 1..ELLIPSE_POINTS {
                let a = std::f64::consts::TAU * i as f64 / ELLIPSE_POINTS as f64;
                segs.push(Segment::Line([cx + rx * a.sin(), cy + ry * a.cos()]));
            }
            segs.push(Segment::Close);
            Some(segs)
        }
        closed => {
            let attr = node.attribute_node("points")?;
            let v = match scan::numbers(attr.value()) {
                Ok(v) if v.len() % 2 == 0 => v,
                Ok(_) => {
                    let bad = Bad::new(
                        0,
                        attr.value().len(),
                        "points come in x,y pairs; one number is left over",
                    );
                    errors.push(xml::bad_value(file, &attr, &bad, "points"));
                    return None;
                }
                Err(bad) => {
                    errors.push(xml::bad_value(file, &attr, &bad, "points"));
                    return None;
                }
            };
            let mut segs: Vec<Segment> = v
                .chunks(2)
                .enumerate()
                .map(|(i, p)| {
                    if i == 0 {
                        Segment::Move([p[0], p[1]])
                    } else {
                        Segment::Line([p[0], p[1]])
                    }
                })
                .collect();
            if segs.len() == 1 {
                segs.push(Segment::Line([v[0], v[1]]));
            }
            if closed == "polygon" && !segs.is_empty() {
                segs.push(Segment::Close);
            }
            Some(segs)
        }
    }
}
