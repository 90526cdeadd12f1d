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
use nalgebra::Vector2;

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
    // Centred observations; the library side is centred through its sums
    // below, so each pose is read once.
    let observed: Vec<(usize, Vector2<f64>)> =
        drawn.iter().map(|&(j, o)| (j, o - centre)).collect();
    let observed_sq: f64 = observed.iter().map(|(_, o)| o.norm_squared()).sum();
    let size2 = size * size;
    for (index, pose) in prior.library.iter().enumerate() {
        // Per image row: Σa, Σb, Σk, Σa², Σb², Σab, Σak, Σbk, Σk², Σa·o,
        // Σb·o, Σk·o of the uncentred, unscaled pose.
        let mut t = [[0.0; 12]; 2];
        for &(j, o) in &observed {
            let p = pose[j];
            let [t1, t2] = &mut t;
            for (t, r, obs) in [(t1, &r1, o.x), (t2, &r2, o.y)] {
                let a = r[0] * p.x + r[2] * p.z;
                let b = r[0] * p.z - r[2] * p.x;
                let k = r[1] * p.y;
                t[0] += a;
                t[1] += b;
                t[2] += k;
                t[3] += a * a;
                t[4] += b * b;
                t[5] += a * b;
                t[6] += a * k;
                t[7] += b * k;
                t[8] += k * k;
                t[9] += a * obs;
                t[10] += b * obs;
                t[11] += k * obs;
            }
        }
        // The sums of the centred, scaled pose minus the observation
        // (Σ o = 0): a = size·(A − Ā), kk = size·(K − K̄) − o.
        let mut s = [0.0; 6];
        for t in &t {
            s[0] += size2 * (t[3] - t[0] * t[0] / count);
            s[1] += size2 * (t[4] - t[1] * t[1] / count);
            s[2] += size2 * (t[5] - t[0] * t[1] / count);
            s[3] += size2 * (t[6] - t[0] * t[2] / count) - size * t[9];
            s[4] += size2 * (t[7] - t[1] * t[2] / count) - size * t[10];
            s[5] += size2 * (t[8] - t[2] * t[2] / count) - 2.0 * size * t[11];
        }
        s[5] += observed_sq;
        s[3] -= lambda * count * toward.1;
        s[4] -= lambda * count * toward.0;
        s[5] += 2.0 * lambda * count;
        if best.len() == k {
            // On the unit circle v = (cos α, sin α), f = vᵀQv + 2bᵀv is at
            // least Q's smaller eigenvalue less 2|b|: a pose this bound
            // already rules out needs no scan.
            let half_gap = 0.5 * (s[0] - s[1]);
            let smallest = 0.5 * (s[0] + s[1]) - (half_gap * half_gap + s[2] * s[2]).sqrt();
            let bound = smallest - 2.0 * s[3].hypot(s[4]);
            if ((bound + s[5]) / count).max(0.0) >= best[k - 1].cost {
                continue;
            }
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lift::camera::Projection;
    use crate::lift::prior::{yaw, PriorOptions};
    use crate::lift::LiftSkeleton;
    use nalgebra::Vector3;

    /// Library poses: the humanoid's rest pose with every joint moved by a
    /// different small offset, turned to different headings.
    fn poses(skeleton: &LiftSkeleton) -> Vec<Vec<Vector3<f64>>> {
        let mut rest: Vec<Vector3<f64>> = Vec::new();
        for j in 0..skeleton.len() {
            let at = skeleton.parents[j].map_or_else(Vector3::zeros, |p| rest[p]);
            rest.push(at + skeleton.offsets[j]);
        }
        (0..12)
            .map(|i| {
                let turn = yaw(0.5 * i as f64);
                rest.iter()
                    .enumerate()
                    .map(|(j, p)| {
                        let k = (i * 31 + j * 17) as f64;
                        let wobble = Vector3::new(k.sin(), (1.3 * k).cos(), (0.7 * k).sin());
                        turn * (p + wobble * 0.05)
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn each_neighbours_cost_is_its_turned_poses_mean_squared_image_error() {
        let skeleton = LiftSkeleton::from_skeleton(crate::stdlib::humanoid(), 1.75);
        let library = poses(&skeleton);
        let options = PriorOptions {
            library_stride: 1,
            ..PriorOptions::default()
        };
        let prior = PosePrior::fit(&skeleton, &library, &options);
        let camera = LiftCamera::orbit(0.6, 0.3, Projection::Orthographic { scale: 2.0 });
        let drawn = &library[5];
        let points: Vec<Option<Vector2<f64>>> = drawn
            .iter()
            .enumerate()
            .map(|(j, p)| (j % 4 != 3).then(|| camera.project(&(camera.rotation * p))))
            .collect();
        // The drawn pose's own size, so that it matches itself exactly.
        let size: f64 = (1..skeleton.len())
            .map(|j| (drawn[j] - drawn[skeleton.parents[j].unwrap()]).norm())
            .sum();
        let found = nearest(&prior, size, &camera, &points, 4, None);
        assert_eq!(found.len(), 4);
        assert_eq!(found[0].index, 5, "{found:?}");
        let metric = camera.metres_per_unit();
        let observed: Vec<(usize, Vector2<f64>)> = points
            .iter()
            .enumerate()
            .filter_map(|(j, p)| p.map(|p| (j, p * metric)))
            .collect();
        let count = observed.len() as f64;
        let centre = observed.iter().map(|(_, o)| o).sum::<Vector2<f64>>() / count;
        for n in &found {
            let turned: Vec<Vector3<f64>> = observed
                .iter()
                .map(|&(j, _)| yaw(n.yaw) * prior.library[n.index][j] * size)
                .collect();
            let mean = turned.iter().sum::<Vector3<f64>>() / count;
            let cost: f64 = observed
                .iter()
                .zip(&turned)
                .map(|((_, o), q)| {
                    let image = (camera.rotation * (q - mean)).xy();
                    (image - (o - centre)).norm_squared()
                })
                .sum::<f64>()
                / count;
            assert!((cost - n.cost).abs() < 1e-9, "{} vs {}", cost, n.cost);
        }
        // The drawn pose itself, up to the yaw scan's refinement.
        assert!(found[0].cost < 1e-4, "{found:?}");
        assert!(found[1].cost > 10.0 * found[0].cost, "{found:?}");
    }
}
