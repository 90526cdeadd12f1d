//! The fitted ICA feature space of a set of posture vectors: projection
//! y(t) = Wᵀ V (θ(t) − C) (paper section 3.1) and reconstruction
//! θ(t) = A y(t) + C with A = E D^1/2 W (eq. 13–14).

use super::settings::IcaSettings;
use super::{fastica, input, pca};
use crate::diag::{Diagnostic, Diagnostics, Warned};
use ndarray::linalg::general_mat_mul;
use ndarray::{s, Array1, Array2, ArrayView1, ArrayView2, Axis};
use serde::{Deserialize, Serialize};

/// A fitted feature space: n posture parameters ↔ m independent components.
///
/// Components are ordered by the variance they explain in posture space
/// (‖aᵢ‖², largest first), and each sign is fixed so that the largest-magnitude
/// loading of aᵢ is positive, so users may refer to components by index.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FeatureSpace {
    settings: IcaSettings,
    frames: usize,
    mean: Array1<f64>,
    eigenvalues: Array1<f64>,
    basis: Array2<f64>,
    whitening: Array2<f64>,
    unmixing: Array2<f64>,
    mixing: Array2<f64>,
    separating: Array2<f64>,
    iterations: usize,
    converged: bool,
}

impl FeatureSpace {
    /// Fits a feature space on a T×n matrix of posture vectors (one frame per row).
    ///
    /// Errors (E0601–E0610) for empty, one-frame, non-finite, constant or
    /// overflowing data and invalid settings. Warnings: W0601 when FastICA
    /// does not converge within `max_iter`, W0602 when fewer components
    /// than asked for exist.
    pub fn fit(
        data: ArrayView2<f64>,
        settings: &IcaSettings,
    ) -> Result<Warned<FeatureSpace>, Diagnostics> {
        Self::fit_with_sources(data, settings).map(|(space, _)| space)
    }

    /// [`Self::fit`], and the T×m sources of the fitted frames themselves
    /// (one frame per row, as [`Self::project_all`] gives them up to
    /// rounding), taken from the whitened frames the fit already made:
    /// m² instead of m·n products per frame.
    pub fn fit_with_sources(
        data: ArrayView2<f64>,
        settings: &IcaSettings,
    ) -> Result<(Warned<FeatureSpace>, Array2<f64>), Diagnostics> {
        settings.validate().map_err(|d| vec![d])?;
        input::check(data).map_err(|d| vec![d])?;
        let pca = pca::fit(data).map_err(|d| vec![d])?;
        let mut warnings = Vec::new();
        let (m, warning) = pca::choose_components(&pca.eigenvalues, settings.components);
        warnings.extend(warning);
        let whitening = pca::whitening(&pca, m);
        let x = pca::whiten(&whitening, data, &pca.mean);
        let ica = fastica::fastica(
            x.view(),
            settings.a1,
            settings.tol,
            settings.max_iter,
            settings.seed,
        );
        if !ica.converged {
            warnings.push(
                Diagnostic::warning(
                    "W0601",
                    format!(
                        "FastICA did not converge in {} iterations (last change {:.2e}, tolerance {:.0e}); the components may be poorly separated",
                        ica.iterations, ica.change, settings.tol
                    ),
                )
                .with_help("raise max_iter or the tolerance, or keep fewer components"),
            );
        }
        let basis = pca.eigenvectors.slice(s![.., ..m]).to_owned();
        let eigenvalues = pca.eigenvalues;
        let (unmixing, mixing) = canonical_order(&basis, &eigenvalues, ica.unmixing);
        // y(t) = Wᵀ x(t) for every whitened frame x(t), frames as rows.
        let mut sources = Array2::<f64>::zeros((data.nrows(), m));
        general_mat_mul(1.0, &x.t(), &unmixing, 0.0, &mut sources);
        // Wᵀ V maps a centred posture straight to its sources.
        let separating = unmixing.t().dot(&whitening);
        // Row-major like a deserialised space, so that a cached space
        // computes exactly as the fitted one.
        let value = FeatureSpace {
            settings: *settings,
            frames: data.nrows(),
            mean: pca.mean,
            eigenvalues,
            basis: row_major(basis),
            whitening: row_major(whitening),
            unmixing: row_major(unmixing),
            mixing: row_major(mixing),
            separating: row_major(separating),
            iterations: ica.iterations,
            converged: ica.converged,
        };
        Ok((Warned { value, warnings }, sources))
    }

    /// Whether this space, consistent in shape ([`Self::is_consistent`]), is
    /// the one fitted on `data`: the mean is the data's, the basis and the
    /// unmixing matrix are orthonormal, whitening, mixing and separating
    /// matrices follow from them, and the eigenvalues are non-negative and
    /// sum to at most the data's variance. A cached space with one value
    /// forged (1e308, a flipped sign) fails one of these, so it is refitted
    /// instead of silently changing the output.
    pub fn fits(&self, data: ArrayView2<f64>) -> bool {
        if !self.is_consistent() || data.nrows() != self.frames || data.ncols() != self.mean.len() {
            return false;
        }
        let m = self.unmixing.ncols();
        let close = |a: &Array2<f64>, b: &Array2<f64>| {
            let scale = a.iter().chain(b.iter()).fold(1.0f64, |s, v| s.max(v.abs()));
            a.iter()
                .zip(b.iter())
                .all(|(x, y)| (x - y).abs() <= 1e-6 * scale)
        };
        let Some(mean) = data.mean_axis(Axis(0)) else {
            return false;
        };
        let spread = data.iter().fold(1.0f64, |s, v| s.max(v.abs()));
        let mean_ok = mean
            .iter()
            .zip(&self.mean)
            .all(|(a, b)| (a - b).abs() <= 1e-9 * spread);
        let variance: f64 = data
            .axis_iter(Axis(1))
            .zip(&mean)
            .map(|(col, mu)| col.iter().map(|v| (v - mu).powi(2)).sum::<f64>())
            .sum::<f64>()
            / (data.nrows().max(2) - 1) as f64;
        let eig = self.eigenvalues.slice(s![..m]);
        let eig_ok = eig.iter().all(|&l| l > 0.0)
            && self
                .eigenvalues
                .iter()
                .all(|&l| l >= -1e-9 * variance.max(1.0))
            && self.eigenvalues.iter().sum::<f64>() <= variance * (1.0 + 1e-6) + 1e-12;
        if !(mean_ok && eig_ok) {
            return false;
        }
        let identity = Array2::<f64>::eye(m);
        let sqrt_d = eig.mapv(f64::sqrt);
        let whitening = (&self.basis / &sqrt_d).t().to_owned();
        let mixing = (&self.basis * &sqrt_d).dot(&self.unmixing);
        let separating = self.unmixing.t().dot(&self.whitening);
        close(&self.basis.t().dot(&self.basis), &identity)
            && close(&self.unmixing.t().dot(&self.unmixing), &identity)
            && close(&whitening, &self.whitening)
            && close(&mixing, &self.mixing)
            && close(&separating, &self.separating)
    }

    /// Whether the matrices have the shapes of one n-parameter, m-component
    /// space and only finite entries: a space read from a damaged or forged
    /// cache file must not reach the matrix products, which would panic.
    pub fn is_consistent(&self) -> bool {
        let (n, m) = (self.mean.len(), self.unmixing.ncols());
        let shapes = self.eigenvalues.len() == n
            && self.basis.dim() == (n, m)
            && self.whitening.dim() == (m, n)
            && self.unmixing.dim() == (m, m)
            && self.mixing.dim() == (n, m)
            && self.separating.dim() == (m, n)
            && (1..=n).contains(&m);
        let finite = [
            &self.basis,
            &self.whitening,
            &self.unmixing,
            &self.mixing,
            &self.separating,
        ]
        .iter()
        .all(|a| a.iter().all(|v| v.is_finite()))
            && self
                .mean
                .iter()
                .chain(&self.eigenvalues)
                .all(|v| v.is_finite());
        shapes && finite
    }

    /// The settings the space was fitted with.
    pub fn settings(&self) -> &IcaSettings {
        &self.settings
    }
    /// How many frames T the space was fitted on.
    pub fn frames(&self) -> usize {
        self.frames
    }
    /// The number n of posture parameters.
    pub fn params(&self) -> usize {
        self.mean.len()
    }
    /// The number m of independent components.
    pub fn components(&self) -> usize {
        self.unmixing.ncols()
    }
    /// FastICA iterations run.
    pub fn iterations(&self) -> usize {
        self.iterations
    }
    /// Whether FastICA converged.
    pub fn converged(&self) -> bool {
        self.converged
    }
    /// The mean posture C (eq. 1).
    pub fn mean(&self) -> ArrayView1<'_, f64> {
        self.mean.view()
    }
    /// All n PCA eigenvalues (variances along the principal axes), descending.
    pub fn eigenvalues(&self) -> ArrayView1<'_, f64> {
        self.eigenvalues.view()
    }
    /// The fraction of the total variance the m kept principal components carry.
    pub fn contribution(&self) -> f64 {
        pca::contribution(&self.eigenvalues, self.components())
    }
    /// The n×m principal axes E kept.
    pub fn basis(&self) -> ArrayView2<'_, f64> {
        self.basis.view()
    }
    /// The m×n whitening matrix V = D^-1/2 Eᵀ (eq. 4).
    pub fn whitening(&self) -> ArrayView2<'_, f64> {
        self.whitening.view()
    }
    /// The m×m orthogonal unmixing matrix W, one unmixing vector per column: y = Wᵀ x.
    pub fn unmixing(&self) -> ArrayView2<'_, f64> {
        self.unmixing.view()
    }
    /// The n×m mixing matrix A = E D^1/2 W (eq. 13), one basis vector aᵢ per column.
    pub fn mixing(&self) -> ArrayView2<'_, f64> {
        self.mixing.view()
    }

    /// The sources y = Wᵀ V (θ − C) of one posture (section 3.1).
    ///
    /// # Panics
    /// When `theta` does not have n entries.
    pub fn project(&self, theta: ArrayView1<f64>) -> Array1<f64> {
        assert_eq!(theta.len(), self.params(), "posture length");
        self.separating.dot(&(&theta - &self.mean))
    }

    /// The posture θ = A y + C of one source vector (eq. 14).
    ///
    /// # Panics
    /// When `y` does not have m entries.
    pub fn reconstruct(&self, y: ArrayView1<f64>) -> Array1<f64> {
        assert_eq!(y.len(), self.components(), "source length");
        self.mixing.dot(&y) + &self.mean
    }

    /// The T×m sources of a T×n matrix of postures, one frame per row.
    ///
    /// # Panics
    /// When `thetas` does not have n columns.
    pub fn project_all(&self, thetas: ArrayView2<f64>) -> Array2<f64> {
        assert_eq!(thetas.ncols(), self.params(), "posture length");
        // By blocks of frames on all cores, each centred in a scratch buffer.
        const BLOCK: usize = 4096;
        let (frames, n) = thetas.dim();
        let ranges = super::blocks::ranges(frames, BLOCK);
        let parts = super::blocks::map(
            &ranges,
            || Array2::<f64>::zeros((BLOCK.min(frames), n)),
            |rows, scratch| {
                let mut centred = scratch.slice_mut(s![..rows.len(), ..]);
                centred.assign(&thetas.slice(s![rows.clone(), ..]));
                centred -= &self.mean;
                let mut part = Array2::<f64>::zeros((rows.len(), self.components()));
                general_mat_mul(1.0, &centred, &self.separating.t(), 0.0, &mut part);
                part
            },
        );
        let mut y = Array2::<f64>::zeros((frames, self.components()));
        for (rows, part) in ranges.into_iter().zip(parts) {
            y.slice_mut(s![rows, ..]).assign(&part);
        }
        y
    }

    /// The T×n postures of a T×m matrix of sources, one frame per row (eq. 14).
    ///
    /// # Panics
    /// When `ys` does not have m columns.
    pub fn reconstruct_all(&self, ys: ArrayView2<f64>) -> Array2<f64> {
        assert_eq!(ys.ncols(), self.components(), "source length");
        let mut thetas = Array2::<f64>::zeros((ys.nrows(), self.params()));
        general_mat_mul(1.0, &ys, &self.mixing.t(), 0.0, &mut thetas);
        thetas += &self.mean;
        thetas
    }

    /// The T×m whitened data x(t) = V (θ(t) − C) (eq. 4), one frame per row.
    ///
    /// # Panics
    /// When `thetas` does not have n columns.
    pub fn whiten_all(&self, thetas: ArrayView2<f64>) -> Array2<f64> {
        assert_eq!(thetas.ncols(), self.params(), "posture length");
        pca::whiten(&self.whitening, thetas, &self.mean).reversed_axes()
    }
}

fn row_major(a: Array2<f64>) -> Array2<f64> {
    if a.is_standard_layout() {
        a
    } else {
        a.as_standard_layout().into_owned()
    }
}

/// Orders the unmixing vectors by ‖aᵢ‖² = wᵢᵀ D wᵢ (the variance component i
/// explains in posture space, its source having unit variance), largest
/// first, and flips each so that the largest-magnitude loading of aᵢ is
/// positive. Returns (W, A) with A = E D^1/2 W (eq. 13).
fn canonical_order(
    basis: &Array2<f64>,
    eigenvalues: &Array1<f64>,
    unmixing: Array2<f64>,
) -> (Array2<f64>, Array2<f64>) {
    let m = unmixing.nrows();
    let sqrt_d = eigenvalues.slice(s![..m]).mapv(f64::sqrt);
    let scaled_basis = basis * &sqrt_d;
    let mixing = scaled_basis.dot(&unmixing);
    let power: Vec<f64> = mixing.axis_iter(Axis(1)).map(|a| a.dot(&a)).collect();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| power[j].total_cmp(&power[i]));
    let mut w = unmixing.select(Axis(1), &order);
    let mut a = mixing.select(Axis(1), &order);
    for (mut wi, mut ai) in w.axis_iter_mut(Axis(1)).zip(a.axis_iter_mut(Axis(1))) {
        if pca::largest_magnitude(ai.view()) < 0.0 {
            wi.mapv_inplace(|v| -v);
            ai.mapv_inplace(|v| -v);
        }
    }
    (w, a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ica::rng::SplitMix64;
    use crate::ica::settings::ComponentRule;

    fn random(frames: usize, n: usize, seed: u64) -> Array2<f64> {
        let mut r = SplitMix64::new(seed);
        let z = Array2::from_shape_fn((frames, n), |(_, j)| {
            let u = r.next_open01();
            if j % 2 == 0 {
                u - 0.5
            } else {
                -u.ln() * if r.next_u64() & 1 == 0 { 1.0 } else { -1.0 }
            }
        });
        let mix = Array2::from_shape_fn((n, n), |_| r.next_gaussian());
        z.dot(&mix) + 1.0
    }

    fn fixed(m: usize) -> IcaSettings {
        IcaSettings {
            components: ComponentRule::Fixed(m),
            ..IcaSettings::default()
        }
    }

    #[test]
    fn components_are_sorted_and_signed() {
        let data = random(2000, 6, 4);
        let fs = FeatureSpace::fit(data.view(), &fixed(6)).unwrap().value;
        let power: Vec<f64> = fs.mixing().axis_iter(Axis(1)).map(|a| a.dot(&a)).collect();
        assert!(power.windows(2).all(|w| w[0] >= w[1]), "{power:?}");
        for a in fs.mixing().axis_iter(Axis(1)) {
            assert!(pca::largest_magnitude(a) > 0.0);
        }
    }

    #[test]
    fn sources_are_white_and_match_single_frame_projection() {
        let data = random(2000, 6, 5);
        let fs = FeatureSpace::fit(data.view(), &fixed(4)).unwrap().value;
        let y = fs.project_all(data.view());
        let cov = y.t().dot(&y) / y.nrows() as f64;
        let err = (&cov - &Array2::<f64>::eye(4))
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(err < 1e-9, "{err}");
        let y7 = fs.project(data.row(7));
        assert!((&y7 - &y.row(7)).iter().all(|d| d.abs() < 1e-12));
        let back = fs.reconstruct_all(y.view());
        assert!((&fs.reconstruct(y.row(7)) - &back.row(7))
            .iter()
            .all(|d| d.abs() < 1e-12));
    }

    #[test]
    fn fewer_frames_than_parameters_and_constant_columns_do_not_panic() {
        let mut data = random(5, 9, 6);
        data.column_mut(3).fill(0.25);
        let warned = FeatureSpace::fit(data.view(), &IcaSettings::default()).unwrap();
        assert!(
            warned.value.components() <= 4,
            "rank of 5 centred frames is at most 4"
        );
        let warned = FeatureSpace::fit(data.view(), &fixed(9)).unwrap();
        assert_eq!(warned.value.components(), 4);
        assert!(warned.warnings.iter().any(|w| w.code == "W0602"));
    }

    #[test]
    fn non_convergence_is_a_warning() {
        let data = random(2000, 6, 7);
        let settings = IcaSettings {
            max_iter: 1,
            tol: 1e-12,
            ..fixed(6)
        };
        let warned = FeatureSpace::fit(data.view(), &settings).unwrap();
        assert!(!warned.value.converged());
        assert_eq!(warned.warnings[0].code, "W0601");
    }

    #[test]
    fn bad_input_is_an_error() {
        let mut data = random(50, 3, 8);
        data[[10, 1]] = f64::NAN;
        assert_eq!(
            FeatureSpace::fit(data.view(), &IcaSettings::default()).unwrap_err()[0].code,
            "E0603"
        );
        let one = Array2::<f64>::zeros((1, 3));
        assert_eq!(
            FeatureSpace::fit(one.view(), &IcaSettings::default()).unwrap_err()[0].code,
            "E0602"
        );
        let none = Array2::<f64>::zeros((0, 3));
        assert_eq!(
            FeatureSpace::fit(none.view(), &IcaSettings::default()).unwrap_err()[0].code,
            "E0601"
        );
    }
}
