//! FastICA, parallel (symmetric) version, on whitened data (paper eq. 9–12;
//! Hyvärinen 1999, "Fast and robust fixed-point algorithms for ICA").
//!
//! The contrast is G(y) = log cosh(a₁y)/a₁, so g(y) = tanh(a₁y) and
//! g′(y) = a₁(1 − tanh²(a₁y)). All m unmixing vectors are updated at once by
//! eq. 12 and then made orthonormal together by symmetric decorrelation
//! W ← (W Wᵀ)^-1/2 W, the constraint of eq. 11.

use super::rng::SplitMix64;
use super::tanh::tanh;
use ndarray::linalg::general_mat_mul;
use ndarray::{Array2, ArrayView2, Axis, Zip};

/// The outcome of a FastICA run.
#[derive(Debug, Clone)]
pub struct FastIca {
    /// The m×m orthogonal unmixing matrix W, one unmixing vector wᵢ per
    /// column, so that the sources are y(t) = Wᵀ x(t).
    pub unmixing: Array2<f64>,
    /// Fixed-point iterations run.
    pub iterations: usize,
    /// Whether the change fell below the tolerance within the iteration cap.
    pub converged: bool,
    /// The last change max |1 − |⟨wᵢ⁺, wᵢ⟩||.
    pub change: f64,
}

/// Separates whitened data `x` (m×T, one row per whitened component, rows
/// of unit variance and mutually uncorrelated) into independent components.
///
/// Single-threaded and in a fixed order, so a seed gives bit-identical results.
pub fn fastica(x: ArrayView2<f64>, a1: f64, tol: f64, max_iter: usize, seed: u64) -> FastIca {
    let (m, frames) = x.dim();
    let x = x.as_standard_layout();
    // The rows of `b` are the unmixing vectors (b = Wᵀ), as in sklearn, so
    // that b·x is the m×T matrix of current source estimates.
    let mut rng = SplitMix64::new(seed);
    let mut b = symmetric_decorrelation(Array2::from_shape_fn((m, m), |_| rng.next_gaussian()));
    let mut bx = Array2::<f64>::zeros((m, frames));
    let mut next = Array2::<f64>::zeros((m, m));
    let mut mean_gprime = vec![0.0; m];
    let mut change = f64::INFINITY;
    for iteration in 1..=max_iter {
        general_mat_mul(1.0, &b, &x, 0.0, &mut bx);
        // bx becomes g(bx) in place; mean_gprime collects E{g′(wᵢᵀx)}.
        for (row, gp) in bx.axis_iter_mut(Axis(0)).zip(mean_gprime.iter_mut()) {
            *gp = a1
                * (1.0 - tanh_in_place(row.into_slice().expect("row-major"), a1) / frames as f64);
        }
        // Eq. 12 for all i at once: wᵢ⁺ = E{x g(wᵢᵀx)} − E{g′(wᵢᵀx)} wᵢ.
        general_mat_mul(1.0 / frames as f64, &bx, &x.t(), 0.0, &mut next);
        for ((mut row, old), gp) in next
            .axis_iter_mut(Axis(0))
            .zip(b.axis_iter(Axis(0)))
            .zip(&mean_gprime)
        {
            row.scaled_add(-gp, &old);
        }
        let new = symmetric_decorrelation(next.clone());
        change = Zip::from(new.rows())
            .and(b.rows())
            .fold(0.0f64, |acc, w1, w| acc.max((w1.dot(&w).abs() - 1.0).abs()));
        b = new;
        if change < tol {
            return FastIca {
                unmixing: row_major_transpose(&b),
                iterations: iteration,
                converged: true,
                change,
            };
        }
    }
    FastIca {
        unmixing: row_major_transpose(&b),
        iterations: max_iter,
        converged: false,
        change,
    }
}

fn row_major_transpose(b: &Array2<f64>) -> Array2<f64> {
    b.t().as_standard_layout().into_owned()
}

/// Replaces every y by tanh(a₁y) and returns Σ tanh²(a₁y).
///
/// Two passes so that the first has no loop-carried dependency and
/// vectorises; the sum uses four interleaved partial sums in a fixed order,
/// which keeps it deterministic.
fn tanh_in_place(row: &mut [f64], a1: f64) -> f64 {
    map_tanh(row, a1);
    let mut partial = [0.0; 4];
    let mut chunks = row.chunks_exact(4);
    for chunk in &mut chunks {
        for (p, t) in partial.iter_mut().zip(chunk) {
            *p += t * t;
        }
    }
    let tail: f64 = chunks.remainder().iter().map(|t| t * t).sum();
    (partial[0] + partial[1]) + (partial[2] + partial[3]) + tail
}

/// y ← tanh(a₁y) over a row, with 4-wide AVX2 instructions where the CPU
/// has them. Rust never fuses a·b + c on its own, so both paths round every
/// operation the same way and give bit-identical results.
fn map_tanh(row: &mut [f64], a1: f64) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2, checked just above.
        unsafe { map_tanh_avx2(row, a1) };
        return;
    }
    map_tanh_portable(row, a1);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn map_tanh_avx2(row: &mut [f64], a1: f64) {
    map_tanh_portable(row, a1);
}

#[inline(always)]
fn map_tanh_portable(row: &mut [f64], a1: f64) {
    for y in row.iter_mut() {
        *y = tanh(a1 * *y);
    }
}

/// (B Bᵀ)^-1/2 B: the orthonormal matrix nearest to B whose rows span the same space.
pub fn symmetric_decorrelation(b: Array2<f64>) -> Array2<f64> {
    let bbt = b.dot(&b.t());
    let (values, vectors) =
        super::pca::symmetric_eigen(&bbt).expect("eigen of a small symmetric matrix");
    let mut scaled = vectors.clone();
    for (mut column, l) in scaled.axis_iter_mut(Axis(1)).zip(values.iter()) {
        column /= l.max(f64::MIN_POSITIVE).sqrt();
    }
    scaled.dot(&vectors.t()).dot(&b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symmetric_decorrelation_gives_an_orthogonal_matrix() {
        let mut r = SplitMix64::new(3);
        let b = symmetric_decorrelation(Array2::from_shape_fn((6, 6), |_| r.next_gaussian()));
        let err = (&b.dot(&b.t()) - &Array2::<f64>::eye(6))
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(err < 1e-12, "{err}");
    }

    #[test]
    fn vector_and_portable_tanh_agree_bit_for_bit() {
        let mut r = SplitMix64::new(9);
        let xs: Vec<f64> = (0..1001).map(|_| 6.0 * r.next_gaussian()).collect();
        let (mut fast, mut plain) = (xs.clone(), xs);
        map_tanh(&mut fast, 1.3);
        map_tanh_portable(&mut plain, 1.3);
        assert!(fast
            .iter()
            .zip(&plain)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
    }

    #[test]
    fn tanh_in_place_sums_squares() {
        let mut v = [0.0, 1.0, -2.0];
        let s = tanh_in_place(&mut v, 1.5);
        assert_eq!(v, [0.0, tanh(1.5), tanh(-3.0)]);
        assert!((s - (tanh(1.5).powi(2) + tanh(3.0).powi(2))).abs() < 1e-15);
    }
}
