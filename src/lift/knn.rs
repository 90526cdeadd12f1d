//! Nearest library poses to a drawing under a known camera.
//!
//! Each library pose is turned about +Y by the yaw α that best explains the
//! drawing under (scaled) orthography, both centred on their centroids.
//! The image of a yawed pose is linear in (cos α, sin α), so the squared
//! error is a quadratic form in them: five sums per pose, then a scan over α.
//! A stated facing adds λ·|f(α) − f★|² = λ·(2 − 2 cos(α − θ★)), linear in
//! (cos α, sin α), so it folds into the same sums.

use super::camera::LiftCamera;
use super::prior::PosePrior;
use nalgebra::{Vector2, Vector3};

/// One library pose matched to a drawing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neighbour {
    /// Index into [`PosePrior::library`].
    pub index: usize,
    /// The yaw (radians about +Y) that turns it to face like the drawing.
    pub yaw: f64,
    /// Mean squared 2D error per drawn joint, metres².
    pub cost: f64,
}

/// Yaw samples of the scan.
const YAW_STEPS: usize = 24;

/// A stated facing as the neighbour search weighs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FacingPrior {
    /// The stated heading θ★ (radians about +Y, 0 facing +Z, world frame).
    pub heading: f64,
    /// Weight per squared distance of the unit forward directions, in
    /// squared hundredths of the figure's summed bone length (with 4, being
    /// turned about costs as much as a mean 2D error of 4 % of it per joint).
    pub weight: f64,
}

/// The `k` library poses of `prior` closest to the drawn `points` of a
/// figure whose bones sum to `size` metres, best first; with a `facing`,
/// poses turned away from it cost more.
pub fn nearest(
    prior: &PosePrior,
    size: f64,
    camera: &LiftCamera,
    points: &[Option<Vector2<f64>>],
    k: usize,
    facing: Option<FacingPrior>,
) -> Vec<Neighbour> {
    let metric = camera.metres_per_unit();
    let drawn: Vec<(usize, Vector2<f64>)> = points
        .iter()
        .enumerate()
        .filter_map(|(j, p)| p.map(|p| (j, p * metric)))
        .collect();
    if drawn.is_empty() || k == 0 {
        return Vec::new();
    }
    let count = drawn.len() as f64;
    let centre = drawn.iter().map(|(_, p)| p).sum::<Vector2<f64>>() / count;
    let r1 = camera.rotation.row(0).into_owned();
    let r2 = camera.rotation.row(1).into_owned();
    let trig: Vec<(f64, f64)> = (0..YAW_STEPS)
        .map(|i| (i as f64 * std::f64::consts::TAU / YAW_STEPS as f64).sin_cos())
        .map(|(s, c)| (c, s))
        .collect();
    // The facing term per drawn joint: λ·(2 − 2c·cos θ★ − 2s·sin θ★).
    let (lambda, toward) = facing.map_or((0.0, (0.0, 0.0)), |f| {
        (f.weight * (0.01 * size).powi(2), f.heading.sin_cos())
    });
    let mut best: Vec<Neighbour> = Vec::with_capacity(k + 1);
    for (index, pose) in prior.library.iter().enumerate() {
        let lib_centre = drawn.iter().map(|&(j, _)| pose[j]).sum::<Vector3<f64>>() / count * size;
        let mut s = [0.0; 6];
        for &(j, o) in &drawn {
            let p = pose[j] * size - lib_centre;
            let o = o - centre;
            for (r, obs) in [(&r1, o.x), (&r2, o.y)] {
                let a = r[0] * p.x + r[2] * p.z;
                let b = r[0] * p.z - r[2] * p.x;
                let kk = r[1] * p.y - obs;
                s[0] += a * a;
                s[1] += b * b;
                s[2] += a * b;
                s[3] += a * kk;
                s[4] += b * kk;
                s[5] += kk * kk;
            }
        }
        s[3] -= lambda * count * toward.1;
        s[4] -= lambda * count * toward.0;
        s[5] += 2.0 * lambda * count;
        let f = |c: f64, sn: f64| {
            c * c * s[0] + sn * sn * s[1] + 2.0 * (c * sn * s[2] + c * s[3] + sn * s[4])
        };
        let (i, sampled) = trig
            .iter()
            .enumerate()
            .map(|(i, &(c, sn))| (i, f(c, sn)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("YAW_STEPS > 0");
        if best.len() == k {
            // |df/dα| is at most `slope`, so no yaw within half a step of
            // the best sample does better than this bound.
            let slope = (s[1] - s[0]).abs() + 2.0 * (s[2].abs() + s[3].abs() + s[4].abs());
            let bound = sampled - slope * std::f64::consts::PI / YAW_STEPS as f64;
            if ((bound + s[5]) / count).max(0.0) >= best[k - 1].cost {
                continue;
            }
        }
        let yaw = refine(&f, i);
        let cost = f(yaw.cos(), yaw.sin());
        let cost = ((cost + s[5]) / count).max(0.0);
        if best.len() < k || cost < best[best.len() - 1].cost {
            let at = best.partition_point(|n| n.cost <= cost);
            best.insert(at, Neighbour { index, yaw, cost });
            best.truncate(k);
        }
    }
    best
}

/// Parabolic refinement of the scan's best sample `i`.
fn refine(f: &impl Fn(f64, f64) -> f64, i: usize) -> f64 {
    let step = std::f64::consts::TAU / YAW_STEPS as f64;
    let at = |k: f64| {
        let a = (i as f64 + k) * step;
        f(a.cos(), a.sin())
    };
    let (l, m, r) = (at(-1.0), at(0.0), at(1.0));
    let denom = l - 2.0 * m + r;
    let shift = if denom > 1e-15 {
        0.5 * (l - r) / denom
    } else {
        0.0
    };
    (i as f64 + shift.clamp(-0.5, 0.5)) * step
}
