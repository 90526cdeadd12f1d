//! FastICA recovers known independent non-Gaussian sources from a random mixing.

#[path = "ica_common.rs"]
mod common;

use ekonte::ica::rng::SplitMix64;
use ekonte::ica::{ComponentRule, FeatureSpace, IcaSettings};
use ndarray::{Array2, Axis};
use std::f64::consts::TAU;

/// Six independent sources: uniform, Laplace, sine, square, sawtooth, and a
/// sine at an incommensurate frequency, over `frames` samples.
fn sources(frames: usize) -> Array2<f64> {
    let mut r = SplitMix64::new(11);
    Array2::from_shape_fn((frames, 6), |(t, k)| {
        let t = t as f64;
        match k {
            0 => r.next_open01() - 0.5,
            1 => {
                let u = r.next_open01() - 0.5;
                -u.signum() * (1.0 - 2.0 * u.abs()).ln()
            }
            2 => (TAU * t / 97.0).sin(),
            3 => (TAU * t / 263.0).sin().signum(),
            4 => (t / 151.0).fract() * 2.0 - 1.0,
            _ => (TAU * t / (41.0 * std::f64::consts::SQRT_2)).sin(),
        }
    })
}

#[test]
fn recovers_mixed_sources_up_to_sign_and_order() {
    let s = sources(6000);
    let mixing = common::gaussian(6, 9, 5); // 6 sources into 9 observed parameters
    let observed = s.dot(&mixing) + 0.3;
    let settings = IcaSettings {
        components: ComponentRule::Fixed(6),
        ..IcaSettings::default()
    };
    let fitted = FeatureSpace::fit(observed.view(), &settings).unwrap();
    assert!(fitted.warnings.is_empty(), "{:?}", fitted.warnings);
    let y = fitted.value.project_all(observed.view());
    let mut used = [false; 6];
    for (k, truth) in s.axis_iter(Axis(1)).enumerate() {
        let (best, corr) = (0..6)
            .filter(|&j| !used[j])
            .map(|j| (j, common::correlation(truth, y.column(j)).abs()))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        used[best] = true;
        assert!(
            corr > 0.98,
            "source {k} best matched by component {best} with |r| = {corr:.4}"
        );
    }
}
