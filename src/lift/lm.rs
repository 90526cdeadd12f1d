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
    let (r, j) = problem.linearise(&state);
    // JᵀJ and Jᵀr change only when a step is accepted.
    let (mut jtj, mut g) = normal_equations(&r, &j);
    let mut cost = 0.5 * r.norm_squared();
    let mut lambda = options.initial_damping;
    let mut iterations = 0;
    while iterations < options.max_iterations {
        iterations += 1;
        let mut a = jtj.clone();
        for i in 0..a.nrows() {
            a[(i, i)] += lambda * jtj[(i, i)].max(1e-9);
        }
        let Some(chol) = a.cholesky() else {
            lambda *= 10.0;
            continue;
        };
        let delta = -chol.solve(&g);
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
            let (r, j) = problem.linearise(&state);
            (jtj, g) = normal_equations(&r, &j);
        } else {
            lambda *= 4.0;
            if lambda > 1e8 {
                break;
            }
        }
    }
    (state, LmReport { iterations, cost })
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
