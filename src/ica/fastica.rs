//! FastICA, parallel (symmetric) version, on whitened data (paper eq. 9–12;
//! Hyvärinen 1999, "Fast and robust fixed-point algorithms for ICA").
//!
//! The contrast is G(y) = log cosh(a₁y)/a₁, so g(y) = tanh(a₁y) and
//! g′(y) = a₁(1 − tanh²(a₁y)). All m unmixing vectors are updated at once by
//! eq. 12 and then made orthonormal together by symmetric decorrelation
//! W ← (W Wᵀ)^-1/2 W, the constraint of eq. 11.

use super::blocks;
use super::rng::SplitMix64;
use super::tanh::tanh;
use ndarray::linalg::general_mat_mul;
use ndarray::{s, Array2, ArrayView2, Axis, Zip};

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

/// Frames per block of the iteration: each block's products and tanh run
/// while its data is in cache, and the blocks' sums are added in block
/// order, so results do not depend on how many threads run them.
const BLOCK: usize = 2048;

/// Random starts tried on a subsample before the full fit ([`fastica`]).
pub const STARTS: u64 = 4;

/// Most iterations of a start (the best is finished on all frames anyway).
const START_ITERATIONS: usize = 200;

/// Iterations every start runs on the subsample before the starts are
/// compared; only the best is iterated on. By then the negentropy sum picks
/// the start it picks at convergence (on the benchmark matrix, seeds 0–3,
/// also after 6 or 10 iterations), for a third of the work of converging
/// every start.
const SCREEN_ITERATIONS: usize = 8;

/// About how many frames the starts are compared on.
const SUBSAMPLE_FRAMES: usize = 4096;

/// E log cosh ν for a standard normal ν: the negentropy reference.
const GAUSSIAN_LOG_COSH: f64 = 0.374_567_207_491_438_9;

/// Separates whitened data `x` (m×T, one row per whitened component, rows
/// of unit variance and mutually uncorrelated) into independent components.
///
/// FastICA finds a local optimum of the contrast; which one depends on the
/// start. [`STARTS`] random starts (seeds `seed`, `seed + 1`, …) are each
/// iterated [`SCREEN_ITERATIONS`] times on every k-th frame (about
/// [`SUBSAMPLE_FRAMES`] of them), the one whose sources have the largest
/// negentropy sum ([`objective`]) is iterated to convergence there, and the
/// fit is finished on all frames from it.
/// Frames are processed in blocks on all cores, each block's sums added in
/// a fixed order, so a seed gives bit-identical results on any machine.
pub fn fastica(x: ArrayView2<f64>, a1: f64, tol: f64, max_iter: usize, seed: u64) -> FastIca {
    let (m, frames) = x.dim();
    let x = x.as_standard_layout();
    let step = frames / SUBSAMPLE_FRAMES;
    let start = if step >= 2 {
        let sub = x.slice(s![.., ..;step]).as_standard_layout().into_owned();
        let limit = max_iter.min(START_ITERATIONS);
        let screen = limit.min(SCREEN_ITERATIONS);
        // The starts run side by side, each on one thread, for a few
        // iterations: their negentropy by then tells the best apart.
        let seeds: Vec<u64> = (0..STARTS).map(|k| seed.wrapping_add(k)).collect();
        let runs = blocks::map(
            &seeds,
            || (),
            |&s, _| {
                let run = iterate(sub.view(), initial(m, s), a1, tol, screen, false);
                (objective(sub.view(), run.unmixing.view()), run)
            },
        );
        let mut best: Option<(f64, FastIca)> = None;
        for (j, run) in runs {
            if best.as_ref().is_none_or(|(b, _)| j > *b) {
                best = Some((j, run));
            }
        }
        // Only the best goes on to convergence on the subsample, on all cores
        // (the same blocks in the same order as on one thread, so the same bits).
        best.map(|(_, run)| {
            let b = row_major_transpose(&run.unmixing);
            if run.converged {
                b
            } else {
                let rest = iterate(sub.view(), b, a1, tol, limit - run.iterations, true);
                row_major_transpose(&rest.unmixing)
            }
        })
    } else {
        None
    };
    let b = start.unwrap_or_else(|| initial(m, seed));
    iterate(x.view(), b, a1, tol, max_iter, true)
}

/// The orthonormalised Gaussian matrix of `seed` (rows act on whitened data).
fn initial(m: usize, seed: u64) -> Array2<f64> {
    let mut rng = SplitMix64::new(seed);
    symmetric_decorrelation(Array2::from_shape_fn((m, m), |_| rng.next_gaussian()))
}

/// The negentropy sum J = Σᵢ (E log cosh yᵢ − E log cosh ν)² of the
/// sources y = Wᵀ x (unmixing vectors in the columns of `unmixing`).
pub fn objective(x: ArrayView2<f64>, unmixing: ArrayView2<f64>) -> f64 {
    let y = unmixing.t().dot(&x);
    y.rows()
        .into_iter()
        .map(|row| {
            let mean = row.iter().map(|&v| log_cosh(v)).sum::<f64>() / row.len().max(1) as f64;
            (mean - GAUSSIAN_LOG_COSH).powi(2)
        })
        .sum()
}

/// log cosh y = |y| + ln(1 + e^(−2|y|)) − ln 2, without overflow.
fn log_cosh(y: f64) -> f64 {
    let a = y.abs();
    a + (-2.0 * a).exp().ln_1p() - std::f64::consts::LN_2
}

/// The symmetric fixed-point iteration (eq. 12 and 11) from `b` (rows are
/// the unmixing vectors, b = Wᵀ, as in sklearn), on all cores when
/// `parallel`.
fn iterate(
    x: ArrayView2<f64>,
    mut b: Array2<f64>,
    a1: f64,
    tol: f64,
    max_iter: usize,
    parallel: bool,
) -> FastIca {
    let (m, frames) = x.dim();
    let ranges = blocks::ranges(frames, BLOCK);
    let mut change = f64::INFINITY;
    for iteration in 1..=max_iter {
        // Per block: g(b·x) and its products with x, Σ tanh² per row.
        let block = |rows: &std::ops::Range<usize>, bx: &mut Array2<f64>| {
            let xs = x.slice(s![.., rows.clone()]);
            let mut bx = bx.slice_mut(s![.., ..rows.len()]);
            general_mat_mul(1.0, &b, &xs, 0.0, &mut bx);
            let squares: Vec<f64> = bx
                .axis_iter_mut(Axis(0))
                .map(|row| tanh_in_place(row.into_slice().expect("row-major"), a1))
                .collect();
            let mut product = Array2::<f64>::zeros((m, m));
            general_mat_mul(1.0, &bx, &xs.t(), 0.0, &mut product);
            (product, squares)
        };
        let scratch = || Array2::<f64>::zeros((m, BLOCK.min(frames)));
        let partial: Vec<(Array2<f64>, Vec<f64>)> = if parallel {
            blocks::map(&ranges, scratch, block)
        } else {
            let mut bx = scratch();
            ranges.iter().map(|r| block(r, &mut bx)).collect()
        };
        // The blocks' sums, in block order.
        let mut next = Array2::<f64>::zeros((m, m));
        let mut squares = vec![0.0; m];
        for (p, sq) in &partial {
            next += p;
            for (a, b) in squares.iter_mut().zip(sq) {
                *a += b;
            }
        }
        next /= frames as f64;
        // Eq. 12 for all i at once: wᵢ⁺ = E{x g(wᵢᵀx)} − E{g′(wᵢᵀx)} wᵢ,
        // with E{g′} = a₁(1 − E{tanh²}).
        for ((mut row, old), sq) in next
            .axis_iter_mut(Axis(0))
            .zip(b.axis_iter(Axis(0)))
            .zip(&squares)
        {
            row.scaled_add(-a1 * (1.0 - sq / frames as f64), &old);
        }
        let new = symmetric_decorrelation(next);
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

/// y ← tanh(a₁y) over a row, with 4-wide AVX2 and FMA instructions where
/// the CPU has them. Rust never fuses a·b + c on its own and the explicit
/// fused multiply-adds are exactly rounded on both paths, so they give
/// bit-identical results.
fn map_tanh(row: &mut [f64], a1: f64) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU supports AVX2 and FMA, checked just above.
        unsafe { map_tanh_avx2(row, a1) };
        return;
    }
    map_tanh_portable(row, a1);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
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
