//! Cubic Hermite curves (paper section 3.4, equations 15–18).
//!
//! A curve through pass points Q₀…Qₙ at integer parameters 0…n is
//! P(t) = Σ H(t−i) Qᵢ + Σ αᵢ D(t−i) lᵢ (eq. 16), where on each unit segment
//! the value basis H (eq. 17) and the tangent basis D (eq. 18) are used on
//! both of its ends (mirrored for the right end), lᵢ is the unit tangent
//! (eq. 15) and αᵢ its free weight.

/// The value basis H(t) = 2t³ − 3t² + 1 (eq. 17) on t ∈ [0, 1]; mirrored,
/// H(|t|) for t ∈ [−1, 0], and 0 outside.
pub fn h(t: f64) -> f64 {
    let t = t.abs();
    if t >= 1.0 {
        return 0.0;
    }
    2.0 * t * t * t - 3.0 * t * t + 1.0
}

/// The tangent basis D(t) = t³ − 2t² + t (eq. 18) on t ∈ [0, 1]; odd
/// mirrored for t ∈ [−1, 0] (−D(−t)), so that a unit weight gives slope 1 at
/// t = 0 from both sides, and 0 outside.
pub fn d(t: f64) -> f64 {
    if t.abs() >= 1.0 {
        return 0.0;
    }
    let s = t.abs();
    let v = s * s * s - 2.0 * s * s + s;
    if t >= 0.0 {
        v
    } else {
        -v
    }
}

/// One cubic Hermite segment on u ∈ [0, 1] from `p0` to `p1` with end
/// derivatives (per unit u) `m0` and `m1`.
pub fn segment(p0: f64, p1: f64, m0: f64, m1: f64, u: f64) -> f64 {
    let (u2, u3) = (u * u, u * u * u);
    (2.0 * u3 - 3.0 * u2 + 1.0) * p0
        + (u3 - 2.0 * u2 + u) * m0
        + (-2.0 * u3 + 3.0 * u2) * p1
        + (u3 - u2) * m1
}

/// The derivative (per unit u) of [`segment`].
pub fn segment_slope(p0: f64, p1: f64, m0: f64, m1: f64, u: f64) -> f64 {
    let u2 = u * u;
    (6.0 * u2 - 6.0 * u) * p0
        + (3.0 * u2 - 4.0 * u + 1.0) * m0
        + (-6.0 * u2 + 6.0 * u) * p1
        + (3.0 * u2 - 2.0 * u) * m1
}

/// The unit tangents lᵢ of eq. 15 for scalar pass points (the sign of
/// Q_{i+1} − Q_{i−1}, one-sided at the ends, 0 where flat). For a scalar
/// curve the "unit" vector of eq. 15 is a sign; the weight αᵢ carries the
/// magnitude.
pub fn unit_tangents(q: &[f64]) -> Vec<f64> {
    let n = q.len();
    (0..n)
        .map(|i| {
            let (a, b) = (q[i.saturating_sub(1)], q[(i + 1).min(n.saturating_sub(1))]);
            let diff = b - a;
            if diff.abs() < 1e-300 {
                0.0
            } else {
                diff.signum()
            }
        })
        .collect()
}

/// A Hermite curve through pass points at parameters 0, 1, …, n (eq. 16).
#[derive(Debug, Clone, PartialEq)]
pub struct HermiteCurve {
    /// The pass points Qᵢ.
    pub points: Vec<f64>,
    /// The tangent directions lᵢ.
    pub tangents: Vec<f64>,
    /// The tangent weights αᵢ.
    pub weights: Vec<f64>,
}

impl HermiteCurve {
    /// P(t) of eq. 16; t is clamped to [0, n].
    pub fn eval(&self, t: f64) -> f64 {
        let n = self.points.len();
        if n == 0 {
            return 0.0;
        }
        let t = t.clamp(0.0, (n - 1) as f64);
        // Only the two pass points around t contribute.
        let i = (t.floor() as usize).min(n.saturating_sub(2));
        (i..(i + 2).min(n))
            .map(|k| {
                let x = t - k as f64;
                h(x) * self.points[k] + self.weights[k] * d(x) * self.tangents[k]
            })
            .sum()
    }

    /// The curve that approximates `samples` (one value per unit of t) by
    /// pass points every `step` samples, with the tangents of eq. 15 and the
    /// weights that reproduce the samples' slope there (Catmull-Rom).
    pub fn fit(samples: &[f64], step: usize) -> HermiteCurve {
        let step = step.max(1);
        let last = samples.len().saturating_sub(1);
        let mut idx: Vec<usize> = (0..=last).step_by(step).collect();
        if idx.last() != Some(&last) {
            idx.push(last);
        }
        let points: Vec<f64> = idx
            .iter()
            .map(|&i| samples.get(i).copied().unwrap_or(0.0))
            .collect();
        let tangents = unit_tangents(&points);
        let n = points.len();
        let weights = (0..n)
            .map(|i| {
                let (a, b) = (i.saturating_sub(1), (i + 1).min(n.saturating_sub(1)));
                let span = (b - a).max(1) as f64;
                ((points[b] - points[a]) / span).abs()
            })
            .collect();
        HermiteCurve {
            points,
            tangents,
            weights,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bases_match_equations_17_and_18() {
        assert_eq!(h(0.0), 1.0);
        assert_eq!(h(1.0), 0.0);
        assert!((h(0.5) - 0.5).abs() < 1e-15);
        assert_eq!(d(0.0), 0.0);
        assert!((d(0.5) - 0.125).abs() < 1e-15);
        assert!((d(-0.5) + 0.125).abs() < 1e-15);
    }

    #[test]
    fn segment_hits_its_ends_with_its_slopes() {
        assert_eq!(segment(1.0, 3.0, 0.5, -2.0, 0.0), 1.0);
        assert_eq!(segment(1.0, 3.0, 0.5, -2.0, 1.0), 3.0);
        assert!((segment_slope(1.0, 3.0, 0.5, -2.0, 0.0) - 0.5).abs() < 1e-12);
        assert!((segment_slope(1.0, 3.0, 0.5, -2.0, 1.0) + 2.0).abs() < 1e-12);
    }
}
