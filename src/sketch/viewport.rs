//! Viewports: how an `<svg>` element's `viewBox`, `width`, `height` and
//! `preserveAspectRatio` map its user units to the units outside it (for
//! the outermost one: panel pixels).

use super::scan::{self, Bad, Scanner};
use super::transform::{self, Affine};
use super::xml;
use crate::diag::Diagnostics;
use crate::source::FileId;
use roxmltree::Node;

/// Pixels per unit of the absolute length units (CSS: 96 px per inch).
const UNITS: [(&str, f64); 7] = [
    ("px", 1.0),
    ("in", 96.0),
    ("cm", 96.0 / 2.54),
    ("mm", 96.0 / 25.4),
    ("q", 96.0 / 101.6),
    ("pt", 96.0 / 72.0),
    ("pc", 16.0),
];

/// A length attribute in pixels: a number with an optional absolute unit.
/// A percentage gives `None` (the caller falls back to the viewBox).
pub fn length(text: &str) -> Result<Option<f64>, Bad> {
    let mut s = Scanner::new(text);
    let v = s.number()?;
    let unit = s.rest().trim();
    if unit == "%" {
        return Ok(None);
    }
    match UNITS
        .iter()
        .find(|(u, _)| u.eq_ignore_ascii_case(unit) || unit.is_empty())
    {
        Some((_, k)) => Ok(Some(v * k)),
        None => Err(Bad::new(
            s.pos(),
            text.len(),
            format!("unknown unit `{unit}`; use px, mm, cm, in, pt or pc"),
        )),
    }
}

/// A `viewBox`: min-x, min-y, width, height, with a positive size.
pub fn view_box(text: &str) -> Result<[f64; 4], Bad> {
    let v = scan::numbers(text)?;
    match *v.as_slice() {
        [x, y, w, h] if w > 0.0 && h > 0.0 => Ok([x, y, w, h]),
        [_, _, _, _] => Err(Bad::new(
            0,
            text.len(),
            "a viewBox needs a positive width and height",
        )),
        _ => Err(Bad::new(
            0,
            text.len(),
            format!(
                "a viewBox has 4 numbers (min-x min-y width height), not {}",
                v.len()
            ),
        )),
    }
}

/// The map from viewBox units to a viewport of `size` (SVG's viewBox
/// transform, with `preserveAspectRatio` as written or its default).
pub fn view_box_transform(vb: [f64; 4], size: [f64; 2], aspect: Option<&str>) -> Affine {
    let mut sx = size[0] / vb[2];
    let mut sy = size[1] / vb[3];
    let mut words = aspect
        .unwrap_or("")
        .split_whitespace()
        .filter(|w| *w != "defer");
    let align = words.next().unwrap_or("xMidYMid");
    let slice = words.next() == Some("slice");
    if align == "none" {
        return Affine::new(sx, 0.0, 0.0, sy, -vb[0] * sx, -vb[1] * sy);
    }
    let k = if slice { sx.max(sy) } else { sx.min(sy) };
    sx = k;
    sy = k;
    let fraction = |axis: &str| {
        if align.contains(&format!("{axis}Min")) {
            0.0
        } else if align.contains(&format!("{axis}Max")) {
            1.0
        } else {
            0.5
        }
    };
    let tx = -vb[0] * sx + (size[0] - vb[2] * sx) * fraction("x");
    let ty = -vb[1] * sy + (size[1] - vb[3] * sy) * fraction("Y");
    Affine::new(sx, 0.0, 0.0, sy, tx, ty)
}

/// The map from a node's user units to its parent's: its `transform` and,
/// for `<svg>`, its viewport. Bad values are reported in `errors` and
/// count as the identity.
pub fn own_transform(file: FileId, node: Node, errors: &mut Diagnostics) -> Affine {
    let mut t = match node.attribute_node("transform") {
        Some(attr) => match transform::parse(attr.value()) {
            Ok(t) => t,
            Err(bad) => {
                errors.push(xml::bad_value(file, &attr, &bad, "transform"));
                Affine::IDENTITY
            }
        },
        None => Affine::IDENTITY,
    };
    if node.tag_name().name() == "svg" {
        t = t.then_after(viewport(file, node, errors));
    }
    t
}

fn viewport(file: FileId, node: Node, errors: &mut Diagnostics) -> Affine {
    let outermost = node.parent_element().is_none();
    let mut number = |name: &str| -> Option<f64> {
        let attr = node.attribute_node(name)?;
        match length(attr.value()) {
            Ok(v) => v,
            Err(bad) => {
                errors.push(xml::bad_value(file, &attr, &bad, name));
                None
            }
        }
    };
    let (w, h) = (number("width"), number("height"));
    let (x, y) = if outermost {
        (0.0, 0.0)
    } else {
        (number("x").unwrap_or(0.0), number("y").unwrap_or(0.0))
    };
    let vb = node
        .attribute_node("viewBox")
        .and_then(|attr| match view_box(attr.value()) {
            Ok(vb) => Some(vb),
            Err(bad) => {
                errors.push(xml::bad_value(file, &attr, &bad, "viewBox"));
                None
            }
        });
    let place = Affine::translate(x, y);
    let Some(vb) = vb else {
        return place;
    };
    // A missing or relative size takes the viewBox's, keeping its shape.
    let size = match (w, h) {
        (Some(w), Some(h)) => [w, h],
        (Some(w), None) => [w, w * vb[3] / vb[2]],
        (None, Some(h)) => [h * vb[2] / vb[3], h],
        (None, None) => [vb[2], vb[3]],
    };
    place.then_after(view_box_transform(
        vb,
        size,
        node.attribute("preserveAspectRatio"),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_in_absolute_units() {
        assert_eq!(length("10").unwrap(), Some(10.0));
        assert_eq!(length("1in").unwrap(), Some(96.0));
        assert!((length("210mm").unwrap().unwrap() - 793.700_787).abs() < 1e-5);
        assert_eq!(length("100%").unwrap(), None);
        assert!(length("3em").is_err());
    }

    #[test]
    fn meet_centres_the_view_box() {
        let t = view_box_transform([0.0, 0.0, 100.0, 50.0], [100.0, 100.0], None);
        assert_eq!(t.apply([0.0, 0.0]), [0.0, 25.0]);
        let n = view_box_transform([10.0, 0.0, 100.0, 50.0], [200.0, 100.0], Some("none"));
        assert_eq!(n.apply([10.0, 50.0]), [0.0, 100.0]);
    }
}
