//! 2D affine transforms and the SVG `transform` attribute.

use super::scan::{Bad, Scanner};

/// An affine map `x' = a·x + c·y + e`, `y' = b·x + d·y + f` (SVG's matrix
/// order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Affine {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub d: f64,
    pub e: f64,
    pub f: f64,
}

impl Affine {
    /// The identity.
    pub const IDENTITY: Affine = Affine::new(1.0, 0.0, 0.0, 1.0, 0.0, 0.0);

    /// The map with these matrix entries.
    pub const fn new(a: f64, b: f64, c: f64, d: f64, e: f64, f: f64) -> Affine {
        Affine { a, b, c, d, e, f }
    }

    /// A translation.
    pub fn translate(x: f64, y: f64) -> Affine {
        Affine::new(1.0, 0.0, 0.0, 1.0, x, y)
    }

    /// A scaling about the origin.
    pub fn scale(sx: f64, sy: f64) -> Affine {
        Affine::new(sx, 0.0, 0.0, sy, 0.0, 0.0)
    }

    /// A rotation by `degrees` about the origin (clockwise on screen, as y
    /// points down).
    pub fn rotate(degrees: f64) -> Affine {
        let (s, c) = degrees.to_radians().sin_cos();
        Affine::new(c, s, -s, c, 0.0, 0.0)
    }

    /// This map applied after `first`.
    pub fn then_after(self, first: Affine) -> Affine {
        let m = self;
        Affine::new(
            m.a * first.a + m.c * first.b,
            m.b * first.a + m.d * first.b,
            m.a * first.c + m.c * first.d,
            m.b * first.c + m.d * first.d,
            m.a * first.e + m.c * first.f + m.e,
            m.b * first.e + m.d * first.f + m.f,
        )
    }

    /// The image of a point.
    pub fn apply(&self, p: [f64; 2]) -> [f64; 2] {
        [
            self.a * p[0] + self.c * p[1] + self.e,
            self.b * p[0] + self.d * p[1] + self.f,
        ]
    }
}

/// Parses a `transform` attribute: a list like
/// `translate(10, 20) rotate(30 5 5) scale(2)`, applied right to left.
pub fn parse(text: &str) -> Result<Affine, Bad> {
    let mut s = Scanner::new(text);
    let mut out = Affine::IDENTITY;
    loop {
        s.skip_separator();
        if s.at_end() {
            return Ok(out);
        }
        let start = s.pos();
        let name: String = s
            .rest()
            .chars()
            .take_while(|c| c.is_ascii_alphabetic())
            .collect();
        for _ in 0..name.len() {
            s.bump();
        }
        if name.is_empty() {
            return Err(Bad::new(
                start,
                s.char_end(),
                "expected a transform like `translate(…)`, `scale(…)` or `matrix(…)`",
            ));
        }
        let name_end = s.pos();
        s.skip_ws();
        if s.peek() != Some(b'(') {
            return Err(Bad::new(
                s.pos(),
                s.char_end(),
                format!("expected `(` after `{name}`"),
            ));
        }
        s.bump();
        let mut args = Vec::new();
        loop {
            s.skip_separator();
            if s.peek() == Some(b')') {
                s.bump();
                break;
            }
            if args.len() == 6 || s.at_end() {
                return Err(Bad::new(
                    s.pos(),
                    s.char_end(),
                    format!("expected `)` to close `{name}(`"),
                ));
            }
            args.push(s.number()?);
        }
        let wrong = |want: &str| {
            Bad::new(
                start,
                name_end,
                format!("`{name}` takes {want} numbers, not {}", args.len()),
            )
        };
        let t = match (name.as_str(), args.as_slice()) {
            ("matrix", &[a, b, c, d, e, f]) => Affine::new(a, b, c, d, e, f),
            ("matrix", _) => return Err(wrong("6")),
            ("translate", &[x]) => Affine::translate(x, 0.0),
            ("translate", &[x, y]) => Affine::translate(x, y),
            ("translate", _) => return Err(wrong("1 or 2")),
            ("scale", &[k]) => Affine::scale(k, k),
            ("scale", &[x, y]) => Affine::scale(x, y),
            ("scale", _) => return Err(wrong("1 or 2")),
            ("rotate", &[deg]) => Affine::rotate(deg),
            ("rotate", &[deg, cx, cy]) => Affine::translate(cx, cy)
                .then_after(Affine::rotate(deg))
                .then_after(Affine::translate(-cx, -cy)),
            ("rotate", _) => return Err(wrong("1 or 3")),
            ("skewX", &[deg]) => Affine::new(1.0, 0.0, deg.to_radians().tan(), 1.0, 0.0, 0.0),
            ("skewY", &[deg]) => Affine::new(1.0, deg.to_radians().tan(), 0.0, 1.0, 0.0, 0.0),
            ("skewX" | "skewY", _) => return Err(wrong("1")),
            _ => {
                return Err(Bad::new(
                    start,
                    name_end,
                    format!("unknown transform `{name}`; SVG has matrix, translate, scale, rotate, skewX and skewY"),
                ))
            }
        };
        out = out.then_after(t);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(p: [f64; 2], q: [f64; 2]) -> bool {
        (p[0] - q[0]).abs() < 1e-9 && (p[1] - q[1]).abs() < 1e-9
    }

    #[test]
    fn lists_apply_right_to_left() {
        let t = parse("translate(10,0) scale(2)").unwrap();
        assert!(close(t.apply([1.0, 1.0]), [12.0, 2.0]));
        let r = parse("rotate(90 10 10)").unwrap();
        assert!(close(r.apply([20.0, 10.0]), [10.0, 20.0]));
        let k = parse("skewX(45)").unwrap();
        assert!(close(k.apply([0.0, 1.0]), [1.0, 1.0]));
    }

    #[test]
    fn refuses_bad_lists() {
        assert!(parse("scale(1,2,3)").is_err());
        assert!(parse("spin(3)").is_err());
        assert!(parse("translate(1").is_err());
        assert!(parse("matrix(1 0 0 1 0 0 0 0)").is_err());
    }
}
