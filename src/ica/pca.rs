//! Principal component analysis of posture vectors: the mean C (paper eq. 1),
//! the covariance and its eigendecomposition E, D, and the whitening V = D^-1/2 Eᵀ (eq. 4).

use super::blocks;
use super::settings::ComponentRule;
use crate::diag::Diagnostic;
use ndarray::linalg::general_mat_mul;
use ndarray::{Array1, Array2, ArrayView2, Axis};

/// Eigenvalues at or below this fraction of the largest are numerically zero:
/// the data has no extent in their direction and cannot be whitened along it.
pub const RANK_TOLERANCE: f64 = 1e-12;

/// The principal axes of a set of posture vectors.
#[derive(Debug, Clone)]
pub struct Pca {
    /// The mean posture C (eq. 1).
    pub mean: Array1<f64>,
    /// All n eigenvalues of the covariance, in descending order, negatives clamped to 0.
    pub eigenvalues: Array1<f64>,
    /// n×n eigenvectors, column k for eigenvalue k; each column's largest-magnitude entry is positive.
    pub eigenvectors: Array2<f64>,
}

/// The mean of each column (eq. 1), summed in frame order.
pub fn mean(data: ArrayView2<f64>) -> Array1<f64> {
    let mut sum = Array1::<f64>::zeros(data.ncols());
    for row in data.rows() {
        sum += &row;
    }
    sum / data.nrows() as f64
}

/// `data − mean` as a new row-major T×n matrix (θ′(t) of the paper).
pub fn centre(data: ArrayView2<f64>, mean: &Array1<f64>) -> Array2<f64> {
    let mut centred = Array2::<f64>::zeros(data.dim());
    centred.assign(&data);
    centred -= mean;
    centred
}

/// Frames per block of the covariance and whitening products.
const BLOCK: usize = 4096;

/// Columns per tile of the covariance: only the tiles on and above the
/// diagonal are multiplied (the rest is their mirror image), 5/8 of the
/// products for 61 parameters.
const TILE: usize = 16;

/// The covariance (1/T) Σₜ θ′(t) θ′(t)ᵀ, summed over blocks of frames on
/// all cores (each block centred in a scratch buffer, not the whole
/// matrix), the blocks added in order. Within a block, each tile on or
/// above the diagonal is one product and is mirrored below it; every entry
/// is the same sum over the same frames in the same order as in the whole
/// product, so the result is too, bit for bit.
fn covariance(data: ArrayView2<f64>, mean: &Array1<f64>) -> Array2<f64> {
    let (frames, n) = data.dim();
    let tiles = blocks::ranges(n, TILE);
    let parts = blocks::map(
        &blocks::ranges(frames, BLOCK),
        || Array2::<f64>::zeros((BLOCK.min(frames), n)),
        |rows, scratch| {
            let mut centred = scratch.slice_mut(ndarray::s![..rows.len(), ..]);
            centred.assign(&data.slice(ndarray::s![rows.clone(), ..]));
            centred -= mean;
            let mut part = Array2::<f64>::zeros((n, n));
            for (a, ra) in tiles.iter().enumerate() {
                for rb in &tiles[a..] {
                    general_mat_mul(
                        1.0,
                        &centred.slice(ndarray::s![.., ra.clone()]).t(),
                        &centred.slice(ndarray::s![.., rb.clone()]),
                        0.0,
                        &mut part.slice_mut(ndarray::s![ra.clone(), rb.clone()]),
                    );
                }
            }
            mirror_upper(&mut part, &tiles);
            part
        },
    );
    let mut cov = Array2::<f64>::zeros((n, n));
    for p in &parts {
        cov += p;
    }
    cov / frames as f64
}

/// Copies the tiles above the diagonal onto their mirror images below it.
fn mirror_upper(part: &mut Array2<f64>, tiles: &[std::ops::Range<usize>]) {
    for (a, ra) in tiles.iter().enumerate() {
        for rb in &tiles[a + 1..] {
            for i in ra.clone() {
                for j in rb.clone() {
                    part[[j, i]] = part[[i, j]];
                }
            }
        }
    }
}

/// Fits PCA on a checked T×n matrix (T ≥ 2, all values finite).
///
/// Errors: E0604 when every frame is the same posture (zero variance),
/// E0605 when values are so large that the covariance overflows,
/// E0606 when the eigendecomposition does not converge.
pub fn fit(data: ArrayView2<f64>) -> Result<Pca, Diagnostic> {
    let frames = data.nrows();
    let n = data.ncols();
    let mean = mean(data);
    let mut cov = covariance(data, &mean);
    if cov.iter().any(|v| !v.is_finite()) {
        return Err(Diagnostic::error(
            "E0605",
            "the posture values are too large: their covariance overflows",
        )
        .with_help("use units in which the values are of moderate size (radians, metres)"));
    }
    // The product is symmetric only up to rounding; the eigensolver wants it exact.
    for i in 0..n {
        for j in 0..i {
            let s = 0.5 * (cov[[i, j]] + cov[[j, i]]);
            cov[[i, j]] = s;
            cov[[j, i]] = s;
        }
    }
    if cov.diag().iter().all(|&v| v == 0.0) {
        return Err(Diagnostic::error(
            "E0604",
            format!("all {frames} frames are the same posture: the data has no variance"),
        ));
    }
    let (eigenvalues, eigenvectors) = symmetric_eigen(&cov).ok_or_else(|| {
        Diagnostic::error(
            "E0606",
            "the eigendecomposition of the covariance did not converge",
        )
    })?;
    Ok(Pca {
        mean,
        eigenvalues,
        eigenvectors,
    })
}

/// Eigenvalues (descending, clamped at 0) and eigenvectors (columns, sign-fixed)
/// of a symmetric matrix.
pub fn symmetric_eigen(m: &Array2<f64>) -> Option<(Array1<f64>, Array2<f64>)> {
    let n = m.nrows();
    let mat = nalgebra::DMatrix::from_fn(n, n, |i, j| m[[i, j]]);
    let eig = nalgebra::SymmetricEigen::try_new(mat, f64::EPSILON, 100_000)?;
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let values = Array1::from_iter(order.iter().map(|&k| eig.eigenvalues[k].max(0.0)));
    let mut vectors = Array2::from_shape_fn((n, n), |(i, k)| eig.eigenvectors[(i, order[k])]);
    for mut column in vectors.columns_mut() {
        if largest_magnitude(column.view()) < 0.0 {
            column.mapv_inplace(|v| -v);
        }
    }
    Some((values, vectors))
}

/// The entry of largest magnitude (the first one on ties), with its sign.
pub fn largest_magnitude(v: ndarray::ArrayView1<f64>) -> f64 {
    v.iter().fold(
        0.0,
        |best: f64, &x| if x.abs() > best.abs() { x } else { best },
    )
}

/// How many eigenvalues are non-zero (above [`RANK_TOLERANCE`] of the largest).
pub fn rank(eigenvalues: &Array1<f64>) -> usize {
    let threshold = eigenvalues[0] * RANK_TOLERANCE;
    eigenvalues.iter().take_while(|&&l| l > threshold).count()
}

/// The number m of components a rule keeps, never more than the rank, and a
/// warning (W0602) when a fixed request had to be lowered.
pub fn choose_components(
    eigenvalues: &Array1<f64>,
    rule: ComponentRule,
) -> (usize, Option<Diagnostic>) {
    let rank = rank(eigenvalues);
    match rule {
        ComponentRule::Variance(fraction) => {
            let total: f64 = eigenvalues.sum();
            let mut cumulative = 0.0;
            for (k, l) in eigenvalues.iter().take(rank).enumerate() {
                cumulative += l;
                if cumulative >= fraction * total {
                    return (k + 1, None);
                }
            }
            (rank, None)
        }
        ComponentRule::Fixed(m) if m > rank => (
            rank,
            Some(Diagnostic::warning(
                "W0602",
                format!("{m} components were asked for but the data has only {rank} independent directions; keeping {rank}"),
            )),
        ),
        ComponentRule::Fixed(m) => (m, None),
    }
}

/// The fraction of the total variance carried by the first `m` components.
pub fn contribution(eigenvalues: &Array1<f64>, m: usize) -> f64 {
    eigenvalues.iter().take(m).sum::<f64>() / eigenvalues.sum()
}

/// The m×n whitening matrix V = D^-1/2 Eᵀ of the first m components (eq. 4).
pub fn whitening(pca: &Pca, m: usize) -> Array2<f64> {
    let mut v = pca.eigenvectors.slice(ndarray::s![.., ..m]).t().to_owned();
    for (mut row, l) in v.axis_iter_mut(Axis(0)).zip(pca.eigenvalues.iter()) {
        row /= l.sqrt();
    }
    v
}

/// x(t) = V (θ(t) − C) (eq. 4) for every frame, as a row-major m×T matrix
/// (one row per component, the layout the FastICA iteration reads fastest),
/// by blocks of frames on all cores without centring the whole matrix.
pub fn whiten(v: &Array2<f64>, data: ArrayView2<f64>, mean: &Array1<f64>) -> Array2<f64> {
    let (frames, n) = data.dim();
    let ranges = blocks::ranges(frames, BLOCK);
    let parts = blocks::map(
        &ranges,
        || Array2::<f64>::zeros((BLOCK.min(frames), n)),
        |rows, scratch| {
            let mut centred = scratch.slice_mut(ndarray::s![..rows.len(), ..]);
            centred.assign(&data.slice(ndarray::s![rows.clone(), ..]));
            centred -= mean;
            let mut part = Array2::<f64>::zeros((v.nrows(), rows.len()));
            general_mat_mul(1.0, v, &centred.t(), 0.0, &mut part);
            part
        },
    );
    let mut x = Array2::<f64>::zeros((v.nrows(), frames));
    for (rows, part) in ranges.into_iter().zip(parts) {
        x.slice_mut(ndarray::s![.., rows]).assign(&part);
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ica::rng::SplitMix64;
    use ndarray::array;

    fn random_correlated(frames: usize, n: usize, seed: u64) -> Array2<f64> {
        let mut r = SplitMix64::new(seed);
        let z = Array2::from_shape_fn((frames, n), |_| r.next_gaussian());
        let mix = Array2::from_shape_fn((n, n), |_| r.next_gaussian());
        z.dot(&mix) + 3.0
    }

    #[test]
    fn the_tiled_covariance_is_the_whole_product_bit_for_bit() {
        for (frames, n) in [(5000, 61), (300, 7), (4097, 33), (10, 16)] {
            let data = random_correlated(frames, n, 5);
            let mean = mean(data.view());
            let centred = centre(data.view(), &mean);
            let mut whole = Array2::<f64>::zeros((n, n));
            let mut expected = Array2::<f64>::zeros((n, n));
            for rows in blocks::ranges(frames, BLOCK) {
                let c = centred.slice(ndarray::s![rows, ..]);
                general_mat_mul(1.0, &c.t(), &c, 0.0, &mut whole);
                expected += &whole;
            }
            expected /= frames as f64;
            let tiled = covariance(data.view(), &mean);
            assert!(
                tiled
                    .iter()
                    .zip(&expected)
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
                "{frames}×{n}"
            );
        }
    }

    #[test]
    fn whitened_data_has_identity_covariance() {
        let data = random_correlated(3000, 12, 1);
        let pca = fit(data.view()).unwrap();
        let v = whitening(&pca, 12);
        let x = whiten(&v, data.view(), &pca.mean);
        let cov = x.dot(&x.t()) / x.ncols() as f64;
        let err = (&cov - &Array2::<f64>::eye(12))
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(err < 1e-9, "max deviation from identity {err}");
    }

    #[test]
    fn eigenvectors_are_orthonormal_and_sorted() {
        let data = random_correlated(500, 8, 2);
        let pca = fit(data.view()).unwrap();
        let e = &pca.eigenvectors;
        let err = (&e.t().dot(e) - &Array2::<f64>::eye(8))
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(err < 1e-12);
        assert!(pca.eigenvalues.windows(2).into_iter().all(|w| w[0] >= w[1]));
        for c in e.columns() {
            assert!(largest_magnitude(c) > 0.0);
        }
    }

    #[test]
    fn chooses_components_by_cumulative_contribution() {
        let l = array![5.0, 3.0, 1.5, 0.5, 0.0];
        assert_eq!(choose_components(&l, ComponentRule::Variance(0.5)).0, 1);
        assert_eq!(choose_components(&l, ComponentRule::Variance(0.8)).0, 2);
        assert_eq!(choose_components(&l, ComponentRule::Variance(0.9)).0, 3);
        assert_eq!(choose_components(&l, ComponentRule::Variance(1.0)).0, 4);
        assert_eq!(choose_components(&l, ComponentRule::Fixed(2)), (2, None));
        let (m, w) = choose_components(&l, ComponentRule::Fixed(5));
        assert_eq!(m, 4);
        assert_eq!(w.unwrap().code, "W0602");
    }

    #[test]
    fn constant_and_huge_data_are_refused() {
        let data = Array2::from_elem((10, 3), 2.5);
        assert_eq!(fit(data.view()).unwrap_err().code, "E0604");
        let huge = array![[1e300, 0.0], [-1e300, 1.0]];
        assert_eq!(fit(huge.view()).unwrap_err().code, "E0605");
    }
}
