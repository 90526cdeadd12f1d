//! Filters for a following camera's aim: the gait's bob and sway (a step
//! is about 0.5 s, a stride 1 s) taken out, the travel kept.

/// The maximum of `xs` within `half` samples either side of each sample.
pub fn sliding_max(xs: &[f64], half: usize) -> Vec<f64> {
    (0..xs.len())
        .map(|k| {
            let a = k.saturating_sub(half);
            let b = (k + half + 1).min(xs.len());
            xs[a..b].iter().copied().fold(f64::NEG_INFINITY, f64::max)
        })
        .collect()
}

/// Gaussian weights of standard deviation `sigma` samples, truncated at
/// `half` samples either side.
fn weight(j: isize, sigma: f64) -> f64 {
    (-(j as f64).powi(2) / (2.0 * sigma * sigma)).exp()
}

/// A Gaussian average of `xs` (σ `sigma` samples, truncated at `half`),
/// renormalised at the ends. Of a sliding maximum with the same `half`,
/// every output is at least the input sample (each term is).
pub fn gaussian(xs: &[f64], sigma: f64, half: usize) -> Vec<f64> {
    let n = xs.len() as isize;
    let h = half as isize;
    (0..n)
        .map(|k| {
            let (mut sw, mut sx) = (0.0, 0.0);
            for j in -h..=h {
                let i = k + j;
                if (0..n).contains(&i) {
                    let w = weight(j, sigma.max(1e-9));
                    sw += w;
                    sx += w * xs[i as usize];
                }
            }
            sx / sw
        })
        .collect()
}

/// A locally linear fit of `xs` (Gaussian weights, σ `sigma` samples,
/// truncated at `half`): a steady travel passes unchanged, even at the ends,
/// and oscillations faster than σ are removed.
pub fn local_linear(xs: &[f64], sigma: f64, half: usize) -> Vec<f64> {
    let n = xs.len() as isize;
    let h = half as isize;
    (0..n)
        .map(|k| {
            let (mut s0, mut s1, mut s2, mut t0, mut t1) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for j in -h..=h {
                let i = k + j;
                if (0..n).contains(&i) {
                    let w = weight(j, sigma.max(1e-9));
                    let x = j as f64;
                    s0 += w;
                    s1 += w * x;
                    s2 += w * x * x;
                    t0 += w * xs[i as usize];
                    t1 += w * x * xs[i as usize];
                }
            }
            let det = s0 * s2 - s1 * s1;
            if det.abs() < 1e-12 {
                t0 / s0
            } else {
                (s2 * t0 - s1 * t1) / det
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_steady_travel_passes_and_a_bob_is_removed() {
        let xs: Vec<f64> = (0..120)
            .map(|k| 0.04 * k as f64 + 0.03 * (k as f64 * std::f64::consts::TAU / 15.0).sin())
            .collect();
        let ys = local_linear(&xs, 15.0, 45);
        for (k, y) in ys.iter().enumerate() {
            // A third of the bob is left at the very ends, where the fit
            // sees one side only.
            let allowed = if (45..75).contains(&k) { 0.004 } else { 0.012 };
            assert!((y - 0.04 * k as f64).abs() < allowed, "{k}: {y}");
        }
    }

    #[test]
    fn a_smoothed_sliding_maximum_stays_above_its_input() {
        let xs: Vec<f64> = (0..90).map(|k| ((k * 37) % 11) as f64).collect();
        let ys = gaussian(&sliding_max(&xs, 9), 3.0, 9);
        assert!(xs.iter().zip(&ys).all(|(x, y)| y >= x));
    }
}
