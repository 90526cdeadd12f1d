//! The smooth displacement that bends a time-warped piece through both keys
//! with the velocities chosen at the keys (brief, "Synthesis").
//!
//! Per channel, the piece p(u) on u ∈ [0, 1] becomes p(u) + δ(u), where δ is
//! the cubic Hermite segment with δ(0) = key_a − p(0), δ(1) = key_b − p(1)
//! and end slopes that turn the piece's own velocity at each key into the
//! chosen one. The piece's detail (all of θ, not only the m components)
//! survives because δ is smooth.

use super::hermite::segment;
use ndarray::Array2;

/// A piece to be bent: `d + 1` rows of channels, and its slopes per frame
/// at both ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Base {
    /// The samples, one row per output frame.
    pub rows: Array2<f64>,
    /// The derivative per frame at the first row.
    pub start_slope: Vec<f64>,
    /// The derivative per frame at the last row.
    pub end_slope: Vec<f64>,
}

/// Where and how fast the bent piece must be at its two keys.
#[derive(Debug, Clone, PartialEq)]
pub struct Ends<'a> {
    /// Values at the first and the last row.
    pub values: (&'a [f64], &'a [f64]),
    /// Velocities per frame there.
    pub velocities: (&'a [f64], &'a [f64]),
}

/// The piece bent through `ends`: exact at both end rows, with their
/// velocities.
pub fn displace(base: &Base, ends: &Ends<'_>) -> Array2<f64> {
    let rows = base.rows.nrows();
    let d = rows.saturating_sub(1).max(1) as f64;
    let mut out = base.rows.clone();
    for c in 0..base.rows.ncols() {
        let ra = ends.values.0[c] - base.rows[[0, c]];
        let rb = ends.values.1[c] - base.rows[[rows - 1, c]];
        // Slopes per unit u are slopes per frame times the frames of the gap.
        let ma = (ends.velocities.0[c] - base.start_slope[c]) * d;
        let mb = (ends.velocities.1[c] - base.end_slope[c]) * d;
        for i in 0..rows {
            out[[i, c]] += segment(ra, rb, ma, mb, i as f64 / d);
        }
        out[[0, c]] = ends.values.0[c];
        out[[rows - 1, c]] = ends.values.1[c];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bent_piece_hits_both_ends() {
        let base = Base {
            rows: Array2::from_shape_fn((7, 2), |(i, c)| (i * (c + 1)) as f64),
            start_slope: vec![1.0, 2.0],
            end_slope: vec![1.0, 2.0],
        };
        let (a, b) = ([0.5, -1.0], [3.0, 9.0]);
        let v = [0.0, 0.0];
        let out = displace(
            &base,
            &Ends {
                values: (&a, &b),
                velocities: (&v, &v),
            },
        );
        assert_eq!(out[[0, 0]], 0.5);
        assert_eq!(out[[6, 1]], 9.0);
    }
}
