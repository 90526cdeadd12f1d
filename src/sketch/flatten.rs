//! Curves to polylines: path segments mapped to panel pixels and flattened
//! so that no point of the true curve is farther than
//! [`TOLERANCE`](super::limits::TOLERANCE) from the polyline.

use super::limits::{MAX_PIECES_PER_CURVE, TOLERANCE};
use super::path::Segment;
use super::transform::Affine;

/// A subpath had more points than allowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TooManyPoints;

/// The subpaths of `segments` under `ctm`, as polylines in panel pixels.
/// Subpaths with nothing drawn are left out; repeated points are merged.
pub fn flatten(
    segments: &[Segment],
    ctm: &Affine,
    max_points: usize,
) -> Result<Vec<Vec<[f64; 2]>>, TooManyPoints> {
    let mut out = Vec::new();
    let mut line = Polyline::default();
    let mut start = ctm.apply([0.0, 0.0]);
    let mut cur = start;
    for seg in segments {
        match *seg {
            Segment::Move(p) => {
                line.finish(&mut out);
                start = ctm.apply(p);
                cur = start;
            }
            Segment::Line(p) => {
                line.begin(cur);
                cur = ctm.apply(p);
                line.push(cur, max_points)?;
            }
            Segment::Quad(c, p) => {
                line.begin(cur);
                let (c, p) = (ctm.apply(c), ctm.apply(p));
                let dd = norm(second_difference(cur, c, p));
                let n = pieces(dd / (4.0 * TOLERANCE));
                for i in 1..=n {
                    let t = i as f64 / n as f64;
                    line.push(quad_at(cur, c, p, t), max_points)?;
                }
                cur = p;
            }
            Segment::Cubic(c1, c2, p) => {
                line.begin(cur);
                let (c1, c2, p) = (ctm.apply(c1), ctm.apply(c2), ctm.apply(p));
                let dd =
                    norm(second_difference(cur, c1, c2)).max(norm(second_difference(c1, c2, p)));
                let n = pieces(0.75 * dd / TOLERANCE);
                for i in 1..=n {
                    let t = i as f64 / n as f64;
                    line.push(cubic_at(cur, c1, c2, p, t), max_points)?;
                }
                cur = p;
            }
            Segment::Close => {
                line.begin(cur);
                line.push(start, max_points)?;
                line.finish(&mut out);
                cur = start;
            }
        }
    }
    line.finish(&mut out);
    Ok(out)
}

/// The subpath being built.
#[derive(Default)]
struct Polyline {
    points: Vec<[f64; 2]>,
}

impl Polyline {
    /// Starts the polyline at `p` unless it has already begun.
    fn begin(&mut self, p: [f64; 2]) {
        if self.points.is_empty() {
            self.points.push(p);
        }
    }

    fn push(&mut self, p: [f64; 2], max: usize) -> Result<(), TooManyPoints> {
        if self.points.last() == Some(&p) {
            return Ok(());
        }
        if self.points.len() >= max {
            return Err(TooManyPoints);
        }
        self.points.push(p);
        Ok(())
    }

    fn finish(&mut self, out: &mut Vec<Vec<[f64; 2]>>) {
        if !self.points.is_empty() {
            out.push(std::mem::take(&mut self.points));
        }
    }
}

/// Pieces for a curve whose chord error with one piece would be `err1`
/// (the error falls with the square of the number of pieces).
fn pieces(err1: f64) -> usize {
    if err1.is_finite() {
        (err1.sqrt().ceil() as usize).clamp(1, MAX_PIECES_PER_CURVE)
    } else {
        MAX_PIECES_PER_CURVE
    }
}

fn second_difference(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> [f64; 2] {
    [a[0] - 2.0 * b[0] + c[0], a[1] - 2.0 * b[1] + c[1]]
}

fn norm(v: [f64; 2]) -> f64 {
    v[0].hypot(v[1])
}

/// The point at `t` of a quadratic Bézier curve.
pub fn quad_at(p0: [f64; 2], p1: [f64; 2], p2: [f64; 2], t: f64) -> [f64; 2] {
    let u = 1.0 - t;
    let w = [u * u, 2.0 * u * t, t * t];
    [
        w[0] * p0[0] + w[1] * p1[0] + w[2] * p2[0],
        w[0] * p0[1] + w[1] * p1[1] + w[2] * p2[1],
    ]
}

/// The point at `t` of a cubic Bézier curve.
pub fn cubic_at(p0: [f64; 2], p1: [f64; 2], p2: [f64; 2], p3: [f64; 2], t: f64) -> [f64; 2] {
    let u = 1.0 - t;
    let w = [u * u * u, 3.0 * u * u * t, 3.0 * u * t * t, t * t * t];
    [
        w[0] * p0[0] + w[1] * p1[0] + w[2] * p2[0] + w[3] * p3[0],
        w[0] * p0[1] + w[1] * p1[1] + w[2] * p2[1] + w[3] * p3[1],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_stays_within_tolerance() {
        let (p0, p1, p2, p3) = ([0.0, 0.0], [0.0, 100.0], [100.0, 100.0], [100.0, 0.0]);
        let lines = flatten(
            &[Segment::Move(p0), Segment::Cubic(p1, p2, p3)],
            &Affine::IDENTITY,
            4096,
        )
        .unwrap();
        let line = &lines[0];
        assert_eq!(line.first(), Some(&p0));
        assert_eq!(line.last(), Some(&p3));
        for k in 0..=1000 {
            let q = cubic_at(p0, p1, p2, p3, k as f64 / 1000.0);
            let d = crate::sketch::geometry::distance_to(q, line);
            assert!(d <= TOLERANCE + 1e-9, "{d}");
        }
    }

    #[test]
    fn caps_points() {
        let segs: Vec<Segment> = std::iter::once(Segment::Move([0.0, 0.0]))
            .chain((1..100).map(|i| Segment::Line([i as f64, 0.0])))
            .collect();
        assert_eq!(flatten(&segs, &Affine::IDENTITY, 50), Err(TooManyPoints));
    }
}
