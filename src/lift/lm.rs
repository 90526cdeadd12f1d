//! A small Levenberg–Marquardt loop over a dense Jacobian, for problems whose
//! parameters are increments applied to a state (rotations compose, they do
//! not add).

use nalgebra::{DMatrix, DVector};

/// A nonlinear least-squares problem over states of type `State`.
pub trait Problem {
    /// The state the increments act on.
    type State: Clone;
    /// Residuals at `state`.
    fn residuals(&self, state: &Self::State) -> DVector<f64>;
    /// Residuals and their Jacobian with respect to an increment at `state`.
    fn linearise(&self, state: &Self::State) -> (DVector<f64>, DMatrix<f64>);
    /// `state` moved by the increment `delta`.
    fn apply(&self, state: &Self::State, delta: &DVector<f64>) -> Self::State;
    /// Residuals r, JᵀJ and Jᵀr at `state`, J the Jacobian of
    /// [`Problem::linearise`]; a problem that knows the structure of its
    /// Jacobian computes them without forming it.
    fn normal_equations(&self, state: &Self::State) -> (DVector<f64>, DMatrix<f64>, DVector<f64>) {
        let (r, j) = self.linearise(state);
        let (jtj, g) = normal_equations(&r, &j);
        (r, jtj, g)
    }
}

/// Settings of [`minimise`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LmOptions {
    /// Most iterations (accepted or rejected steps).
    pub max_iterations: usize,
    /// Initial damping, relative to the diagonal of JᵀJ.
    pub initial_damping: f64,
    /// Stop once a step lowers the cost by less than this fraction.
    pub tolerance: f64,
}

impl Default for LmOptions {
    fn default() -> LmOptions {
        LmOptions {
            max_iterations: 30,
            initial_damping: 1e-3,
            tolerance: 1e-6,
        }
    }
}

/// What [`minimise`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmReport {
    /// Iterations run.
    pub iterations: usize,
    /// Final cost, ½‖r‖².
    pub cost: f64,
}

/// Minimises ½‖r‖² from `start` by Levenberg–Marquardt with Marquardt's
/// diagonal scaling.
pub fn minimise<P: Problem>(
    problem: &P,
    start: P::State,
    options: &LmOptions,
) -> (P::State, LmReport) {
    let mut state = start;
    // JᵀJ and Jᵀr change only when a step is accepted.
    let (r, mut jtj, mut g) = problem.normal_equations(&state);
    let mut cost = 0.5 * r.norm_squared();
    let mut lambda = options.initial_damping;
    let mut iterations = 0;
    let mut factor = Vec::new();
    while iterations < options.max_iterations {
        iterations += 1;
        let Some(delta) = damped_step(&jtj, &g, lambda, &mut factor) else {
            lambda *= 10.0;
            continue;
        };
        let candidate = problem.apply(&state, &delta);
        let rc = problem.residuals(&candidate);
        let new_cost = 0.5 * rc.norm_squared();
        if new_cost.is_finite() && new_cost < cost {
            let gain = (cost - new_cost) / cost.max(1e-300);
            state = candidate;
            cost = new_cost;
            lambda = (lambda / 3.0).max(1e-9);
            if gain < options.tolerance {
                break;
            }
            (_, jtj, g) = problem.normal_equations(&state);
        } else {
            lambda *= 4.0;
            if lambda > 1e8 {
                break;
            }
        }
    }
    (state, LmReport { iterations, cost })
}

/// The step −(JᵀJ + λ·diag(JᵀJ))⁻¹·Jᵀr (each diagonal entry at least
/// 1e-9 in the damping), by a Cholesky factorisation into `factor` (column
/// major, the lower triangle; reused across calls); `None` when the damped
/// matrix is not positive definite.
fn damped_step(
    jtj: &DMatrix<f64>,
    g: &DVector<f64>,
    lambda: f64,
    factor: &mut Vec<f64>,
) -> Option<DVector<f64>> {
    let n = jtj.nrows();
    factor.clear();
    factor.extend_from_slice(jtj.as_slice());
    for j in 0..n {
        factor[j * n + j] += lambda * jtj[(j, j)].max(1e-9);
    }
    if !cholesky(factor, n) {
        return None;
    }
    let l = factor.as_slice();
    // L·y = g, then Lᵀ·x = y; the step is −x.
    let mut x: Vec<f64> = g.iter().copied().collect();
    for j in 0..n {
        let y = x[j] / l[j * n + j];
        x[j] = y;
        if y != 0.0 {
            for (a, b) in x[j + 1..].iter_mut().zip(&l[j * n + j + 1..j * n + n]) {
                *a -= b * y;
            }
        }
    }
    for i in (0..n).rev() {
        let s = x[i] - dot(&l[i * n + i + 1..i * n + n], &x[i + 1..]);
        x[i] = s / l[i * n + i];
    }
    Some(DVector::from_iterator(n, x.into_iter().map(|v| -v)))
}

/// Factors the symmetric `n` × `n` matrix in `l` (column major; only its
/// lower triangle is read) in place into its lower Cholesky factor, with
/// 4-wide AVX2 instructions where the CPU has them (no fused
/// multiply-adds, so both paths give the same bits); false when it is not
/// positive definite.
fn cholesky(l: &mut [f64], n: usize) -> bool {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2, checked just above.
        return unsafe { cholesky_avx2(l, n) };
    }
    cholesky_portable(l, n)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn cholesky_avx2(l: &mut [f64], n: usize) -> bool {
    cholesky_portable(l, n)
}

/// [`cholesky`]: column by column, each column updated by the earlier ones
/// with contiguous axpys, four earlier columns per pass over it (in the
/// same order, so with the same rounding, as one at a time).
#[inline(always)]
fn cholesky_portable(l: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let (done, rest) = l.split_at_mut(j * n);
        let column = &mut rest[j..n];
        let below = |k: usize| &done[k * n + j..k * n + n];
        let mut k = 0;
        while k + 4 <= j {
            let f = [0, 1, 2, 3].map(|i| done[(k + i) * n + j]);
            let (b0, b1, b2, b3) = (below(k), below(k + 1), below(k + 2), below(k + 3));
            for (i, a) in column.iter_mut().enumerate() {
                *a = (((*a - f[0] * b0[i]) - f[1] * b1[i]) - f[2] * b2[i]) - f[3] * b3[i];
            }
            k += 4;
        }
        for k in k..j {
            let f = done[k * n + j];
            for (a, b) in column.iter_mut().zip(below(k)) {
                *a -= f * b;
            }
        }
        let d = column[0];
        // Not positive (or NaN): not positive definite.
        if d.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return false;
        }
        let d = d.sqrt();
        column[0] = d;
        for a in &mut column[1..] {
            *a /= d;
        }
    }
    true
}

/// The dot product of two equally long slices, with four partial sums
/// (so that it vectorises).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut s = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            s[k] += x[k] * y[k];
        }
    }
    let mut tail = 0.0;
    for (x, y) in ra.iter().zip(rb) {
        tail += x * y;
    }
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}

/// JᵀJ and Jᵀr. The explicit transpose lets the product run as a blocked
/// matrix product (`tr_mul` takes one dot product per entry, four times
/// slower at the lifter's sizes).
fn normal_equations(r: &DVector<f64>, j: &DMatrix<f64>) -> (DMatrix<f64>, DVector<f64>) {
    let jt = j.transpose();
    (&jt * j, &jt * r)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fit y = exp(a·x) + b to exact data.
    struct Curve;
    impl Problem for Curve {
        type State = DVector<f64>;
        fn residuals(&self, s: &DVector<f64>) -> DVector<f64> {
            DVector::from_iterator(
                10,
                (0..10).map(|i| {
                    let x = i as f64 * 0.1;
                    (s[0] * x).exp() + s[1] - ((0.7 * x).exp() - 0.3)
                }),
            )
        }
        fn linearise(&self, s: &DVector<f64>) -> (DVector<f64>, DMatrix<f64>) {
            let j = DMatrix::from_fn(10, 2, |i, k| {
                let x = i as f64 * 0.1;
                if k == 0 {
                    x * (s[0] * x).exp()
                } else {
                    1.0
                }
            });
            (self.residuals(s), j)
        }
        fn apply(&self, s: &DVector<f64>, d: &DVector<f64>) -> DVector<f64> {
            s + d
        }
    }

    #[test]
    fn the_damped_step_solves_the_damped_normal_equations() {
        let n = 9;
        let j = DMatrix::from_fn(14, n, |i, k| ((i * 7 + k * 3) as f64 * 0.37).sin());
        let jtj = j.transpose() * &j;
        let g = DVector::from_fn(n, |i, _| (i as f64 * 0.9).cos());
        let lambda = 0.3;
        let mut a = jtj.clone();
        for i in 0..n {
            a[(i, i)] += lambda * jtj[(i, i)].max(1e-9);
        }
        let want = -a.clone().cholesky().expect("positive definite").solve(&g);
        let mut factor = Vec::new();
        let step = damped_step(&jtj, &g, lambda, &mut factor).expect("positive definite");
        assert!(
            (&step - &want).amax() < 1e-12 * want.amax(),
            "{step} vs {want}"
        );
        // Not positive definite: no step.
        let minus = -jtj;
        assert!(damped_step(&minus, &g, 0.0, &mut factor).is_none());
    }

    #[test]
    fn fits_a_curve() {
        let (s, report) = minimise(
            &Curve,
            DVector::from_vec(vec![0.0, 0.0]),
            &LmOptions::default(),
        );
        assert!(
            (s[0] - 0.7).abs() < 1e-5 && (s[1] + 0.3).abs() < 1e-5,
            "{s}"
        );
        assert!(report.cost < 1e-10);
    }
}
