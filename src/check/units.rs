//! Reading quantities: every physical quantity carries a unit of the right
//! dimension, converted here to seconds, metres or radians.

use crate::diag::Diagnostic;
use crate::syntax::ast::{Quantity, Tuple, Unit};

/// The dimension a quantity must have where it is used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dim {
    /// s, ms or frames.
    Time,
    /// m, cm or mm.
    Length,
    /// deg or rad.
    Angle,
    /// Pixels of a drawing: px, or no unit.
    Pixels,
    /// A ratio: %, or no unit (1.0 = 100 %).
    Ratio,
    /// A plain number, no unit allowed.
    Number,
}

impl Dim {
    fn name(self) -> &'static str {
        match self {
            Dim::Time => "a time",
            Dim::Length => "a length",
            Dim::Angle => "an angle",
            Dim::Pixels => "a drawing coordinate",
            Dim::Ratio => "a ratio",
            Dim::Number => "a plain number",
        }
    }

    fn units(self) -> &'static str {
        match self {
            Dim::Time => "`s`, `ms` or `frames`",
            Dim::Length => "`m`, `cm` or `mm`",
            Dim::Angle => "`deg` or `rad`",
            Dim::Pixels => "`px` or no unit",
            Dim::Ratio => "`%` or no unit",
            Dim::Number => "no unit",
        }
    }

    fn example(self) -> &'static str {
        match self {
            Dim::Time => "2s",
            Dim::Length => "1.5m",
            Dim::Angle => "90deg",
            Dim::Pixels => "120px",
            Dim::Ratio => "80%",
            Dim::Number => "3",
        }
    }
}

/// Converts a quantity to SI (seconds, metres, radians; ratios as fractions;
/// pixels and numbers unchanged). `fps` converts frames to seconds.
pub fn convert(q: &Quantity, dim: Dim, fps: f64) -> Result<f64, Diagnostic> {
    let v = q.value;
    let ok = match (dim, q.unit) {
        (Dim::Time, Some(Unit::Seconds)) => Some(v),
        (Dim::Time, Some(Unit::Milliseconds)) => Some(v / 1000.0),
        (Dim::Time, Some(Unit::Frames)) => Some(v / fps),
        (Dim::Length, Some(Unit::Metres)) => Some(v),
        (Dim::Length, Some(Unit::Centimetres)) => Some(v / 100.0),
        (Dim::Length, Some(Unit::Millimetres)) => Some(v / 1000.0),
        (Dim::Angle, Some(Unit::Degrees)) => Some(v.to_radians()),
        (Dim::Angle, Some(Unit::Radians)) => Some(v),
        (Dim::Pixels, None | Some(Unit::Pixels)) => Some(v),
        (Dim::Ratio, None) => Some(v),
        (Dim::Ratio, Some(Unit::Percent)) => Some(v / 100.0),
        (Dim::Number, None) => Some(v),
        _ => None,
    };
    if let Some(x) = ok {
        return Ok(x);
    }
    Err(match q.unit {
        None => Diagnostic::error("E0301", format!("`{}` needs a unit", q.raw))
            .at(q.span, format!("{} without a unit", dim.name()))
            .with_help(format!(
                "write {} with {}, for example `{}`",
                dim.name(),
                dim.units(),
                dim.example()
            )),
        Some(u) if dim == Dim::Number => {
            Diagnostic::error("E0303", format!("`{}` takes no unit", q.raw))
                .at(
                    q.span,
                    format!("unit `{}` not allowed here", u.as_str().trim()),
                )
                .with_help(format!("write the plain number `{}`", q.raw))
        }
        Some(u) => Diagnostic::error(
            "E0302",
            format!(
                "expected {}, found a quantity in `{}`",
                dim.name(),
                u.as_str().trim()
            ),
        )
        .at(q.span, format!("{} is expected here", dim.name()))
        .with_help(format!("{} is written in {}", dim.name(), dim.units())),
    })
}

/// Converts every item of a tuple that must have exactly `arity` items.
pub fn convert_tuple(
    t: &Tuple,
    arity: usize,
    what: &str,
    dim: Dim,
    fps: f64,
) -> Result<Vec<f64>, Vec<Diagnostic>> {
    if t.items.len() != arity {
        return Err(vec![Diagnostic::error(
            "E0304",
            format!("{what} needs {arity} coordinates, found {}", t.items.len()),
        )
        .at(t.span, format!("{} coordinates", t.items.len()))
        .with_help(format!(
            "write {what} as ({})",
            vec![dim.example(); arity].join(", ")
        ))]);
    }
    let mut out = Vec::with_capacity(arity);
    let mut errs = Vec::new();
    for q in &t.items {
        match convert(q, dim, fps) {
            Ok(v) => out.push(v),
            Err(d) => errs.push(d),
        }
    }
    if errs.is_empty() {
        Ok(out)
    } else {
        Err(errs)
    }
}
