//! Changing a motion's character by editing its independent component
//! curves (paper section 3.4; `board::StyleEdit` is the language's form).
//!
//! Edits act on the sources y_i(t) of one motion (`ic` is 1-based): a gain
//! scales a curve about its mean, an offset shifts it (in units of the
//! component's standard deviation, which is 1 for ICA sources), a speed
//! plays it faster or slower, and a Hermite edit moves its pass points
//! (eq. 15–18). The change is added to θ through the mixing matrix,
//! θ' = θ + A (y' − y) (eq. 14), so the detail outside the m components
//! survives and identity edits change nothing.

use super::hermite::{d as tangent_basis, h as value_basis};
use super::timewarp::sample_row;
use crate::board::{HermitePoint, StyleEdit};
use crate::ica::FeatureSpace;
use ndarray::{Array1, Array2, ArrayView2, Axis};

/// The component an edit acts on (0-based), or `None` when out of range.
fn component(edit: &StyleEdit, m: usize) -> Option<usize> {
    let ic = match edit {
        StyleEdit::Gain { ic, .. }
        | StyleEdit::Offset { ic, .. }
        | StyleEdit::Speed { ic, .. }
        | StyleEdit::Hermite { ic, .. } => *ic,
    };
    (1..=m).contains(&ic).then(|| ic - 1)
}

/// The Hermite curve of eq. 16 through `points` (phases increasing, in
/// [0, 1]) at phase `p`: between points k and k+1, with x the local
/// parameter, H(x) Q_k + H(x−1) Q_{k+1} + α_k D(x) l_k + α_{k+1} D(x−1) l_{k+1},
/// where the value part of the unit tangent l_i (eq. 15) at angle φ is
/// sin φ. Outside the first and last point the curve holds their values.
pub fn hermite_at(points: &[(f64, f64, f64, f64)], p: f64) -> f64 {
    let Some(first) = points.first() else {
        return 0.0;
    };
    if points.len() == 1 || p <= first.0 {
        return first.1;
    }
    let k = points
        .windows(2)
        .position(|w| p <= w[1].0)
        .unwrap_or(points.len() - 2);
    let (a, b) = (points[k], points[k + 1]);
    if p > b.0 {
        return b.1;
    }
    let x = (p - a.0) / (b.0 - a.0).max(1e-12);
    value_basis(x) * a.1
        + value_basis(x - 1.0) * b.1
        + a.3 * tangent_basis(x) * a.2.sin()
        + b.3 * tangent_basis(x - 1.0) * b.2.sin()
}

/// A component curve `y` (one value per frame) under one edit.
pub fn edit_curve(y: &[f64], edit: &StyleEdit) -> Vec<f64> {
    let t = y.len();
    let mean = y.iter().sum::<f64>() / t.max(1) as f64;
    match edit {
        StyleEdit::Gain { gain, .. } => y.iter().map(|v| mean + gain * (v - mean)).collect(),
        StyleEdit::Offset { offset, .. } => y.iter().map(|v| v + offset).collect(),
        StyleEdit::Speed { speed, .. } => {
            let rows = Array2::from_shape_vec((t, 1), y.to_vec()).unwrap_or_default();
            // Played `speed` times as fast, looping over the clip so a cyclic
            // motion keeps going (the curve's ends may not join exactly).
            let period = (t.max(2) - 1) as f64;
            (0..t)
                .map(|i| {
                    let at = i as f64 * speed;
                    let at = if at > period {
                        at.rem_euclid(period)
                    } else {
                        at
                    };
                    sample_row(rows.view(), at)[0]
                })
                .collect()
        }
        StyleEdit::Hermite { points, .. } => hermite_edit(y, points),
    }
}

/// A Hermite edit as a displacement: the curve through the edited pass
/// points minus the one through the curve's own values at those phases
/// (flat tangents), so the result passes through every pass point and keeps
/// the curve's detail between them.
fn hermite_edit(y: &[f64], points: &[HermitePoint]) -> Vec<f64> {
    let t = y.len();
    if t == 0 || points.is_empty() {
        return y.to_vec();
    }
    let last = (t.max(2) - 1) as f64;
    let rows = Array2::from_shape_vec((t, 1), y.to_vec()).unwrap_or_default();
    let edited: Vec<(f64, f64, f64, f64)> = points
        .iter()
        .map(|p| (p.phase, p.value, p.tangent, p.weight))
        .collect();
    let own: Vec<(f64, f64, f64, f64)> = points
        .iter()
        .map(|p| {
            (
                p.phase,
                sample_row(rows.view(), p.phase * last)[0],
                0.0,
                0.0,
            )
        })
        .collect();
    (0..t)
        .map(|i| {
            let p = i as f64 / last;
            y[i] + hermite_at(&edited, p) - hermite_at(&own, p)
        })
        .collect()
}

/// The sources of `y` (T × m) under `edits`, in order; edits of components
/// the space does not have are ignored (the checker reports them).
pub fn edit_sources(y: ArrayView2<f64>, edits: &[StyleEdit]) -> Array2<f64> {
    let mut out = y.to_owned();
    for edit in edits {
        let Some(i) = component(edit, y.ncols()) else {
            continue;
        };
        let curve: Vec<f64> = out.column(i).to_vec();
        let edited = edit_curve(&curve, edit);
        out.column_mut(i).assign(&Array1::from(edited));
    }
    out
}

/// θ (T × n) of a motion under `edits` in `space`: θ + A (y' − y).
pub fn apply_style(
    space: &FeatureSpace,
    theta: ArrayView2<f64>,
    edits: &[StyleEdit],
) -> Array2<f64> {
    let y = space.project_all(theta);
    let delta = edit_sources(y.view(), edits) - &y;
    let mut out = theta.to_owned();
    // A (y' − y) per frame, without the mean C.
    out += &delta.dot(&space.mixing().t());
    out
}

/// Mean, standard deviation and dominant frequency (cycles per frame, the
/// strongest non-zero DFT bin) of each component over `clips`' sources,
/// each statistic averaged over the clips weighted by their frames.
pub fn component_stats(clips: &[Array2<f64>]) -> Vec<[f64; 3]> {
    let m = clips.first().map_or(0, |c| c.ncols());
    let total: f64 = clips.iter().map(|c| c.nrows() as f64).sum();
    (0..m)
        .map(|i| {
            let mut acc = [0.0; 3];
            for c in clips {
                let col = c.column(i);
                let t = col.len();
                let w = t as f64 / total.max(1.0);
                let mean = col.mean().unwrap_or(0.0);
                let std = col.std(0.0);
                acc[0] += w * mean;
                acc[1] += w * std;
                acc[2] += w * dominant_frequency(&col.to_vec());
            }
            acc
        })
        .collect()
}

/// The frequency (cycles per frame) of the strongest non-zero DFT bin of
/// `x` after removing its mean, refined by a parabola through the peak.
pub fn dominant_frequency(x: &[f64]) -> f64 {
    let t = x.len();
    if t < 4 {
        return 0.0;
    }
    let mean = x.iter().sum::<f64>() / t as f64;
    let power = |k: usize| {
        let (mut re, mut im) = (0.0, 0.0);
        for (n, v) in x.iter().enumerate() {
            let a = std::f64::consts::TAU * (k * n) as f64 / t as f64;
            re += (v - mean) * a.cos();
            im -= (v - mean) * a.sin();
        }
        re * re + im * im
    };
    let bins: Vec<f64> = (0..=t / 2).map(power).collect();
    let k = (1..bins.len())
        .max_by(|a, b| bins[*a].total_cmp(&bins[*b]))
        .unwrap_or(1);
    let (l, c, r) = (
        bins[k - 1],
        bins[k],
        bins.get(k + 1).copied().unwrap_or(bins[k - 1]),
    );
    let denom = l - 2.0 * c + r;
    let shift = if denom.abs() > 1e-300 {
        (0.5 * (l - r) / denom).clamp(-0.5, 0.5)
    } else {
        0.0
    };
    (k as f64 + shift) / t as f64
}

/// The style that turns motions like the first of each pair into motions
/// like the second (the sources of two clips of the same content, e.g. the
/// normal and the tired walk): per component a gain (ratio of std), an
/// offset (difference of means) and a speed (ratio of dominant
/// frequencies), each averaged over the pairs (ratios geometrically), so
/// that differences between contents cancel, and shrunk where the pairs
/// disagree (see [`consistent_mean`]); changes smaller than
/// `threshold` (relative for gains and speeds, in std units for offsets)
/// are left out.
pub fn learn_style(pairs: &[(Array2<f64>, Array2<f64>)], threshold: f64) -> Vec<StyleEdit> {
    let m = pairs.first().map_or(0, |p| p.0.ncols());
    // Per component, the change of (log std, mean, log frequency) of every
    // pair where it is defined.
    let mut changes: Vec<[Vec<f64>; 3]> = vec![Default::default(); m];
    for (from, to) in pairs {
        let (a, b) = (
            component_stats(std::slice::from_ref(from)),
            component_stats(std::slice::from_ref(to)),
        );
        for i in 0..m.min(a.len()).min(b.len()) {
            if a[i][1] > 1e-9 && b[i][1] > 1e-9 {
                changes[i][0].push((b[i][1] / a[i][1]).ln());
            }
            changes[i][1].push(b[i][0] - a[i][0]);
            if a[i][2] > 1e-9 && b[i][2] > 1e-9 {
                changes[i][2].push((b[i][2] / a[i][2]).ln());
            }
        }
    }
    let mut edits = Vec::new();
    for (i, c) in changes.iter().enumerate() {
        let ic = i + 1;
        let gain = consistent_mean(&c[0]).exp();
        let offset = consistent_mean(&c[1]);
        let speed = consistent_mean(&c[2]).exp();
        if (gain - 1.0).abs() > threshold {
            edits.push(StyleEdit::Gain { ic, gain });
        }
        if offset.abs() > threshold {
            edits.push(StyleEdit::Offset { ic, offset });
        }
        if (speed - 1.0).abs() > threshold && (0.5..=2.0).contains(&speed) {
            edits.push(StyleEdit::Speed { ic, speed });
        }
    }
    edits
}

/// How strongly a learned change is shrunk by the disagreement of the pairs
/// (see [`consistent_mean`]): 4 drops a change whose mean is within two
/// standard errors of zero. Chosen by the held-out checks on `run` and
/// `bow` (not on `walk`, the check reported).
const CONSISTENCY: f64 = 4.0;

/// The mean of `values` shrunk towards zero by how much the values
/// disagree: mean · max(0, 1 − c·se²/mean²), c = [`CONSISTENCY`] and se the
/// standard error of the mean (James–Stein-like; a change seen in one pair
/// only is kept as is).
/// A change that the pairs of different contents do not agree on is not
/// part of the style.
fn consistent_mean(values: &[f64]) -> f64 {
    let n = values.len();
    if n == 0 {
        return 0.0;
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    if n < 2 || mean == 0.0 {
        return mean;
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    let se2 = var / n as f64;
    mean * (1.0 - CONSISTENCY * se2 / (mean * mean)).max(0.0)
}

/// A style in the storyboard language: `style NAME { ic 1 gain 0.80 … }`.
pub fn render_style(name: &str, edits: &[StyleEdit]) -> String {
    let mut out = format!("style {name} {{\n");
    for e in edits {
        let line = match e {
            StyleEdit::Gain { ic, gain } => format!("  ic {ic} gain {gain:.3}"),
            StyleEdit::Offset { ic, offset } => format!("  ic {ic} offset {offset:.3}"),
            StyleEdit::Speed { ic, speed } => format!("  ic {ic} speed {speed:.3}"),
            StyleEdit::Hermite { ic, points } => {
                let mut s = format!("  ic {ic} hermite {{\n");
                for p in points {
                    s.push_str(&format!(
                        "    point {:.1}% {:.3} tangent {:.1}deg weight {:.3}\n",
                        p.phase * 100.0,
                        p.value,
                        p.tangent.to_degrees(),
                        p.weight
                    ));
                }
                s.push_str("  }");
                s
            }
        };
        out.push_str(&line);
        out.push('\n');
    }
    out.push_str("}\n");
    out
}

/// Stacks the rows of several matrices (helper for callers that fit on
/// many clips).
pub fn stack(parts: &[Array2<f64>]) -> Array2<f64> {
    let views: Vec<_> = parts.iter().map(|p| p.view()).collect();
    ndarray::concatenate(Axis(0), &views).unwrap_or_else(|_| Array2::zeros((0, 0)))
}
