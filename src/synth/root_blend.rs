//! How the root paths of a gap's candidate pieces become one (brief,
//! "Synthesis": follow the clips' root velocity, bent to reach the keys).
//!
//! Measured on a validation split of the training clips, a single piece's
//! root path misses the true one by about as much as the straight line
//! between the keys does; what the pieces know is in their consensus. So the
//! paths are averaged over many pieces, a piece whose own travel differs
//! from the keys' or whose legs are further from the keys' counts less, the average is pulled towards the paths' geometric
//! median (a few pieces far off the rest do not drag it), and the resulting
//! deviation from the straight line is scaled: kept less between keys that
//! barely move (a bow's sway is not the sway of this bow), and kept slightly
//! more elsewhere (averaging pieces slightly out of phase flattens it).

use super::displacement::Base;
use nalgebra::Vector2;
use ndarray::{s, Array2, ArrayView2};

/// The log of the factor on a piece's root weight for how its root travel
/// `own` compares with the keys' `keys` (each
/// [`relative`](super::root::relative): x and z in the heading frame, m, and
/// the turn), with strengths `(length, vector)`:
/// −length · ln²((|own| + 5 cm) / (|keys| + 5 cm)), so that pieces moving
/// twice or half as far count less and nearly still pieces are compared on
/// a scale of centimetres, minus vector · |own − keys|² / (|keys|² +
/// (10 cm)²), so that a piece travelling another way (sideways, backwards)
/// counts less. Logs, because between still keys a travelling piece's
/// factor is far below the smallest float.
pub fn travel_log_weight(own: [f64; 3], keys: [f64; 3], (length, vector): (f64, f64)) -> f64 {
    let norm = |v: [f64; 3]| v[0].hypot(v[1]);
    let ratio = ((norm(own) + 0.05) / (norm(keys) + 0.05)).ln();
    let miss = (own[0] - keys[0]).powi(2) + (own[1] - keys[1]).powi(2);
    let scale = norm(keys).powi(2) + 0.01;
    -length * ratio * ratio - vector * miss / scale
}

/// The log of the factor on a piece's root weight for legs `excess`
/// further (squared θ distance) from the keys' than the closest piece's:
/// −excess / temperature, 0 for a temperature of 0. The legs decide where
/// the root goes, and the matching cost weighs them no more than the arms.
pub fn leg_log_weight(excess: f64, temperature: f64) -> f64 {
    if temperature > 0.0 {
        -excess.max(0.0) / temperature
    } else {
        0.0
    }
}

/// Weights from log weights, the largest 1 (so that they never all
/// underflow to 0).
pub fn from_logs(logs: &[f64]) -> Vec<f64> {
    let top = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    logs.iter().map(|l| (l - top).exp()).collect()
}

/// Weights that move the weighted mean of `paths` (each the horizontal
/// root positions of every frame, as one vector) to their weighted
/// geometric median, by `steps` Weiszfeld iterations from the weights
/// `prior` (each path's weight divided by its distance from the current
/// mean, distances below 3 mm per frame counting as 3 mm).
pub fn median_weights(paths: &[ArrayView2<'_, f64>], prior: &[f64], steps: usize) -> Vec<f64> {
    let mut weights = prior.to_vec();
    let Some(first) = paths.first() else {
        return weights;
    };
    if paths.len() < 3 {
        return weights;
    }
    let frames = first.nrows();
    for _ in 0..steps {
        let total: f64 = weights.iter().sum();
        if total <= 0.0 {
            break;
        }
        let mut mean = Array2::<f64>::zeros(first.raw_dim());
        for (p, w) in paths.iter().zip(&weights) {
            mean.scaled_add(*w / total, p);
        }
        for (i, p) in paths.iter().enumerate() {
            let distance = (p - &mean).iter().map(|x| x * x).sum::<f64>().sqrt();
            let per_frame = distance / (frames as f64).sqrt();
            weights[i] = prior[i] / per_frame.max(0.003);
        }
    }
    weights
}

/// The factor on the blended root path's deviation from the straight line
/// between two keys `travel` metres apart: `gain`, faded out smoothly below
/// `still` metres of travel (0: never faded).
pub fn deviation_gain(travel: f64, still: f64, gain: f64) -> f64 {
    let u = if still > 0.0 {
        (travel / still).min(1.0)
    } else {
        1.0
    };
    u * u * (3.0 - 2.0 * u) * gain
}

/// Scales the deviation of the horizontal root path of `root` (channels x
/// and z) from the straight line `from → to`, evenly paced, by `gain`, its
/// end slopes with it.
pub fn scale_deviation(root: &mut Base, (from, to): (Vector2<f64>, Vector2<f64>), gain: f64) {
    let n = root.rows.nrows();
    let d = n.saturating_sub(1).max(1) as f64;
    let step = (to - from) / d;
    let mut rows = root.rows.slice_mut(s![.., 0..2]);
    for (i, mut row) in rows.rows_mut().into_iter().enumerate() {
        let p = from + step * i as f64;
        for c in 0..2 {
            row[c] = p[c] + gain * (row[c] - p[c]);
        }
    }
    for c in 0..2 {
        root.start_slope[c] = step[c] + gain * (root.start_slope[c] - step[c]);
        root.end_slope[c] = step[c] + gain * (root.end_slope[c] - step[c]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::arr2;

    #[test]
    fn equal_travel_keeps_the_weight() {
        let keys = [0.0, 0.6, 0.1];
        let s = (3.0, 1.0);
        let w = |own| travel_log_weight(own, keys, s).exp();
        assert_eq!(w(keys), 1.0);
        assert!(w([0.0, 1.2, 0.0]) < 0.5);
        assert!(w([0.0, 0.0, 0.0]) < w([0.0, 0.3, 0.0]));
        assert!(w([0.6, 0.0, 0.0]) < 0.3, "same length, another way");
    }

    #[test]
    fn closer_legs_weigh_more() {
        assert_eq!(leg_log_weight(0.0, 0.5), 0.0);
        assert!(leg_log_weight(1.0, 0.5) < leg_log_weight(0.5, 0.5));
        assert_eq!(leg_log_weight(3.0, 0.0), 0.0);
    }

    #[test]
    fn weights_from_logs_never_all_vanish() {
        // Still keys, pieces that all travel metres: every factor underflows.
        let still = [0.0, 0.0, 0.0];
        let logs: Vec<f64> = [3.0, 4.0]
            .map(|d| travel_log_weight([0.0, d, 0.0], still, (3.0, 1.0)))
            .to_vec();
        assert!(logs.iter().all(|l| l.exp() == 0.0), "{logs:?}");
        let w = from_logs(&logs);
        assert_eq!(w[0], 1.0);
        assert!(w[1] >= 0.0 && w[1] < 1.0);
    }

    #[test]
    fn median_ignores_an_outlying_path() {
        let near = [
            arr2(&[[0.0, 0.0], [0.0, 0.0]]),
            arr2(&[[0.01, 0.0], [0.01, 0.0]]),
        ];
        let far = arr2(&[[5.0, 0.0], [5.0, 0.0]]);
        let paths = [near[0].view(), near[1].view(), near[1].view(), far.view()];
        let w = median_weights(&paths, &[1.0; 4], 10);
        let total: f64 = w.iter().sum();
        assert!(w[3] / total < 0.01, "{w:?}");
        assert_eq!(median_weights(&paths, &[1.0; 4], 0), vec![1.0; 4]);
    }

    #[test]
    fn unit_gain_changes_nothing_and_zero_gain_gives_the_line() {
        let base = Base {
            rows: arr2(&[[0.0, 0.0, 0.1], [0.6, 0.2, 0.2], [1.0, 0.0, 0.3]]),
            start_slope: vec![0.4, 0.3, 0.1],
            end_slope: vec![0.6, -0.3, 0.1],
        };
        let ends = (Vector2::new(0.0, 0.0), Vector2::new(1.0, 0.0));
        let mut same = base.clone();
        scale_deviation(&mut same, ends, 1.0);
        assert!((&same.rows - &base.rows).iter().all(|x| x.abs() < 1e-12));
        let mut line = base.clone();
        scale_deviation(&mut line, ends, 0.0);
        assert!((line.rows[[1, 0]] - 0.5).abs() < 1e-12 && line.rows[[1, 1]].abs() < 1e-12);
        assert_eq!(line.rows[[1, 2]], 0.2, "the heading is left alone");
        assert_eq!(line.start_slope[..2], [0.5, 0.0]);
    }

    #[test]
    fn still_keys_fade_the_gain() {
        assert_eq!(deviation_gain(0.0, 0.15, 1.15), 0.0);
        assert_eq!(deviation_gain(1.0, 0.15, 1.15), 1.15);
        assert_eq!(deviation_gain(0.0, 0.0, 1.0), 1.0);
    }
}
