//! Time-warping a clip piece to the length of a gap (brief, "Synthesis").

use ndarray::{Array2, ArrayView2};

/// Samples of a piece from clip time `ta` to `tb` (frames, fractional) at
/// `d + 1` evenly spaced times, so that sample 0 is at `ta` and sample `d`
/// at `tb` (a uniform time warp).
pub fn warp_times(ta: f64, tb: f64, d: usize) -> Vec<f64> {
    let d = d.max(1);
    (0..=d)
        .map(|i| ta + (tb - ta) * i as f64 / d as f64)
        .collect()
}

/// Row `t` of `rows` at a fractional frame, by linear interpolation between
/// neighbouring frames (clamped to the clip).
pub fn sample_row(rows: ArrayView2<f64>, t: f64) -> Vec<f64> {
    let last = rows.nrows().saturating_sub(1);
    let t = t.clamp(0.0, last as f64);
    let i = (t.floor() as usize).min(last);
    let j = (i + 1).min(last);
    let u = t - i as f64;
    rows.row(i)
        .iter()
        .zip(rows.row(j).iter())
        .map(|(a, b)| a + (b - a) * u)
        .collect()
}

/// The rows of `rows` at every time of `times`.
pub fn warp(rows: ArrayView2<f64>, times: &[f64]) -> Array2<f64> {
    let mut out = Array2::zeros((times.len(), rows.ncols()));
    for (k, &t) in times.iter().enumerate() {
        for (o, v) in out.row_mut(k).iter_mut().zip(sample_row(rows, t)) {
            *o = v;
        }
    }
    out
}

/// The derivative of `rows` at fractional frame `t` per clip frame (central
/// difference over one frame, one-sided at the ends).
pub fn slope(rows: ArrayView2<f64>, t: f64) -> Vec<f64> {
    let last = rows.nrows().saturating_sub(1) as f64;
    let (a, b) = ((t - 0.5).max(0.0), (t + 0.5).min(last));
    if b <= a {
        return vec![0.0; rows.ncols()];
    }
    let (ra, rb) = (sample_row(rows, a), sample_row(rows, b));
    ra.iter().zip(&rb).map(|(x, y)| (y - x) / (b - a)).collect()
}
