//! The path data of `<path d="…">`: every command, absolute and relative,
//! turned into absolute line, quadratic and cubic segments (arcs become
//! cubics, see [`super::arc`]).

use super::arc;
use super::scan::{Bad, Scanner};

/// One absolute piece of a path, in the element's user units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segment {
    /// Starts a new subpath here.
    Move([f64; 2]),
    /// A straight line to a point.
    Line([f64; 2]),
    /// A quadratic Bézier curve: control point, end point.
    Quad([f64; 2], [f64; 2]),
    /// A cubic Bézier curve: two control points, end point.
    Cubic([f64; 2], [f64; 2], [f64; 2]),
    /// Closes the subpath with a line to its start.
    Close,
}

/// Why path data was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum PathError {
    /// The text is not path data.
    Syntax(Bad),
    /// The file has more path commands than allowed; at this byte.
    TooMany(usize),
}

impl From<Bad> for PathError {
    fn from(b: Bad) -> PathError {
        PathError::Syntax(b)
    }
}

/// Parses path data, spending one unit of `budget` per command (implicit
/// repeats count). Fails when the budget runs out.
pub fn parse(d: &str, budget: &mut usize) -> Result<Vec<Segment>, PathError> {
    let mut s = Scanner::new(d);
    let mut out = Vec::new();
    let mut cur = [0.0, 0.0];
    let mut start = [0.0, 0.0];
    // The second control point of the previous cubic, or the control point
    // of the previous quadratic, for the smooth commands S and T.
    let mut last_cubic: Option<[f64; 2]> = None;
    let mut last_quad: Option<[f64; 2]> = None;
    let mut cmd: Option<u8> = None;
    loop {
        s.skip_separator();
        if s.at_end() {
            return Ok(out);
        }
        let at = s.pos();
        let c = match s.peek() {
            Some(b) if b.is_ascii_alphabetic() => {
                s.bump();
                if !b"MmLlHhVvCcSsQqTtAaZz".contains(&b) {
                    return Err(Bad::new(
                        at,
                        at + 1,
                        format!(
                            "unknown path command `{}`; the commands are M L H V C S Q T A Z (lower case: relative)",
                            b as char
                        ),
                    )
                    .into());
                }
                b
            }
            _ if s.number_ahead() => match cmd {
                Some(b'M') => b'L',
                Some(b'm') => b'l',
                Some(b'Z' | b'z') | None => {
                    return Err(Bad::new(
                        at,
                        s.char_end(),
                        "expected a path command such as `M` or `L`",
                    )
                    .into())
                }
                Some(c) => c,
            },
            _ => {
                let found = s.rest().chars().next().unwrap_or(' ');
                return Err(Bad::new(
                    at,
                    s.char_end(),
                    format!("expected a path command or a number, found `{found}`"),
                )
                .into());
            }
        };
        if cmd.is_none() && !matches!(c, b'M' | b'm') {
            return Err(Bad::new(at, at + 1, "path data must start with `M` or `m`").into());
        }
        if *budget == 0 {
            return Err(PathError::TooMany(at));
        }
        *budget -= 1;
        cmd = Some(c);
        let rel = c.is_ascii_lowercase();
        let base = if rel { cur } else { [0.0, 0.0] };
        let point = |s: &mut Scanner| -> Result<[f64; 2], Bad> {
            let x = s.next_number()?;
            let y = s.next_number()?;
            Ok([base[0] + x, base[1] + y])
        };
        let (mut next_cubic, mut next_quad) = (None, None);
        match c.to_ascii_uppercase() {
            b'M' => {
                cur = point(&mut s)?;
                start = cur;
                out.push(Segment::Move(cur));
            }
            b'L' => {
                cur = point(&mut s)?;
                out.push(Segment::Line(cur));
            }
            b'H' => {
                let x = s.next_number()?;
                cur = [if rel { cur[0] + x } else { x }, cur[1]];
                out.push(Segment::Line(cur));
            }
            b'V' => {
                let y = s.next_number()?;
                cur = [cur[0], if rel { cur[1] + y } else { y }];
                out.push(Segment::Line(cur));
            }
            b'C' => {
                let (c1, c2, end) = (point(&mut s)?, point(&mut s)?, point(&mut s)?);
                out.push(Segment::Cubic(c1, c2, end));
                next_cubic = Some(c2);
                cur = end;
            }
            b'S' => {
                let c1 = last_cubic.map_or(cur, |p| reflect(p, cur));
                let (c2, end) = (point(&mut s)?, point(&mut s)?);
                out.push(Segment::Cubic(c1, c2, end));
                next_cubic = Some(c2);
                cur = end;
            }
            b'Q' => {
                let (c1, end) = (point(&mut s)?, point(&mut s)?);
                out.push(Segment::Quad(c1, end));
                next_quad = Some(c1);
                cur = end;
            }
            b'T' => {
                let c1 = last_quad.map_or(cur, |p| reflect(p, cur));
                let end = point(&mut s)?;
                out.push(Segment::Quad(c1, end));
                next_quad = Some(c1);
                cur = end;
            }
            b'A' => {
                let rx = s.next_number()?;
                let ry = s.next_number()?;
                let rotation = s.next_number()?;
                let large = s.flag()?;
                let sweep = s.flag()?;
                let end = point(&mut s)?;
                let from = cur;
                arc::to_cubics(
                    from,
                    end,
                    [rx, ry],
                    rotation,
                    large,
                    sweep,
                    &mut |c1, c2, p| out.push(Segment::Cubic(c1, c2, p)),
                );
                cur = end;
            }
            _ => {
                out.push(Segment::Close);
                cur = start;
            }
        }
        last_cubic = next_cubic;
        last_quad = next_quad;
    }
}

/// `p` mirrored through `centre`.
fn reflect(p: [f64; 2], centre: [f64; 2]) -> [f64; 2] {
    [2.0 * centre[0] - p[0], 2.0 * centre[1] - p[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn segs(d: &str) -> Vec<Segment> {
        parse(d, &mut 1000).unwrap()
    }

    #[test]
    fn relative_and_implicit_commands() {
        assert_eq!(
            segs("m 10,10 5,0 v 5 h-5 z"),
            [
                Segment::Move([10.0, 10.0]),
                Segment::Line([15.0, 10.0]),
                Segment::Line([15.0, 15.0]),
                Segment::Line([10.0, 15.0]),
                Segment::Close,
            ]
        );
        assert_eq!(
            segs("M0 0C1 0 2 1 2 2S3 4 4 4"),
            [
                Segment::Move([0.0, 0.0]),
                Segment::Cubic([1.0, 0.0], [2.0, 1.0], [2.0, 2.0]),
                Segment::Cubic([2.0, 3.0], [3.0, 4.0], [4.0, 4.0]),
            ]
        );
        assert_eq!(
            segs("M0 0Q1 1 2 0T4 0"),
            [
                Segment::Move([0.0, 0.0]),
                Segment::Quad([1.0, 1.0], [2.0, 0.0]),
                Segment::Quad([3.0, -1.0], [4.0, 0.0]),
            ]
        );
    }

    #[test]
    fn compact_arc_flags() {
        let s = segs("M0 0a5 5 0 1010 0");
        assert!(matches!(s.last(), Some(Segment::Cubic(_, _, p)) if (p[0] - 10.0).abs() < 1e-9));
    }

    #[test]
    fn refuses_garbage_and_counts_commands() {
        assert!(matches!(parse("M0 0 X 3", &mut 10), Err(PathError::Syntax(b)) if b.start == 5));
        assert!(matches!(parse("L0 0", &mut 10), Err(PathError::Syntax(_))));
        assert!(matches!(
            parse("M0 0 L1", &mut 10),
            Err(PathError::Syntax(_))
        ));
        assert_eq!(parse("M0 0 1 1 2 2", &mut 2), Err(PathError::TooMany(9)));
    }
}
