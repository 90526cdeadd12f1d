//! The baselines of the lifting benchmark (bench/README.md, "Lifting"):
//! FLAT, GREEDY, ORACLE and GT-DEPTH. Each returns camera-frame positions.

use crate::lift::rules::body_frame;
use crate::lift::taylor::solutions;
use crate::lift::{LiftCamera, LiftSkeleton, Projection, Role, Side};
use nalgebra::{Vector2, Vector3};

/// FLAT: every joint at the pelvis depth.
pub fn flat(camera: &LiftCamera, points: &[Vector2<f64>]) -> Vec<Vector3<f64>> {
    let z = camera.pelvis_depth();
    points.iter().map(|p| camera.unproject(p, z)).collect()
}

/// GT-DEPTH: each (noisy) image point at its joint's true depth.
pub fn gt_depth(
    camera: &LiftCamera,
    points: &[Vector2<f64>],
    truth: &[Vector3<f64>],
) -> Vec<Vector3<f64>> {
    points
        .iter()
        .zip(truth)
        .map(|(p, t)| camera.unproject(p, t.z))
        .collect()
}

/// The image points as scaled-orthographic metres (pinhole: times the
/// pelvis depth over the focal length).
fn metric(camera: &LiftCamera, points: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
    let k = camera.metres_per_unit();
    points.iter().map(|p| p * k).collect()
}

/// ORACLE: Taylor depths under (scaled) orthography from the pelvis down,
/// z_child = z_parent + s · sqrt(max(L² − ℓ², 0)) with s the sign of the
/// true depth difference.
pub fn oracle(
    skeleton: &LiftSkeleton,
    lengths: &[f64],
    camera: &LiftCamera,
    points: &[Vector2<f64>],
    truth: &[Vector3<f64>],
) -> Vec<Vector3<f64>> {
    let m = metric(camera, points);
    let mut z = vec![0.0; skeleton.len()];
    for j in 1..skeleton.len() {
        let p = skeleton.parents[j].expect("non-root");
        let l2 = (m[j] - m[p]).norm_squared();
        let s = sign(truth[j].z - truth[p].z);
        z[j] = z[p] + s * (lengths[j].powi(2) - l2).max(0.0).sqrt();
    }
    let z0 = camera.pelvis_depth();
    m.iter()
        .zip(&z)
        .map(|(p, &z)| Vector3::new(p.x, p.y, z + z0))
        .collect()
}

/// numpy's sign: −1, 0 or +1.
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// GREEDY: Taylor depths (the camera's own projection) with signs by rules,
/// parents first: the hips' signs from which way the toes point in the
/// image; trunk bones point up; shoulder-to-arm bones point outwards; toes
/// point forward; knees and elbows bend the natural way; any other bone
/// puts its child nearer the vertical plane through the pelvis facing the
/// figure's front.
pub fn greedy(
    skeleton: &LiftSkeleton,
    camera: &LiftCamera,
    points: &[Vector2<f64>],
) -> Vec<Vector3<f64>> {
    let n = skeleton.len();
    let lengths = skeleton.lengths();
    let up = camera.up();
    let mut pos: Vec<Vector3<f64>> = vec![Vector3::zeros(); n];
    pos[0] = camera.unproject(&points[0], camera.pelvis_depth());
    let both = |pos: &[Vector3<f64>], j: usize| -> [Vector3<f64>; 2] {
        let p = pos[skeleton.parents[j].expect("non-root")];
        let (mid, half) = solutions(camera, &p, &points[j], lengths[j]);
        let h = half.unwrap_or(0.0);
        [
            camera.unproject(&points[j], mid + h),
            camera.unproject(&points[j], mid - h),
        ]
    };
    let hips = skeleton
        .hips()
        .filter(|&(l, r)| skeleton.parents[l] == Some(0) && skeleton.parents[r] == Some(0));
    if let Some((l, r)) = hips {
        let toes: Vector2<f64> = (0..n)
            .filter(|&j| matches!(skeleton.roles[j], Some(Role::Toe(_))))
            .filter_map(|j| skeleton.parents[j].map(|p| points[j] - points[p]))
            .sum();
        let (cl, cr) = (both(&pos, l), both(&pos, r));
        let mut best = (f64::NEG_INFINITY, cl[0], cr[0]);
        for a in cl {
            for b in cr {
                let forward = (a - b).cross(&up);
                let in_image = project_direction(camera, &pos[0], &forward);
                let score = in_image.dot(&toes);
                if score > best.0 {
                    best = (score, a, b);
                }
            }
        }
        pos[l] = best.1;
        pos[r] = best.2;
    }
    let frame = body_frame(skeleton, &pos, &up);
    for j in 1..n {
        if hips.is_some_and(|(l, r)| j == l || j == r) {
            continue;
        }
        let p = skeleton.parents[j].expect("non-root");
        let c = both(&pos, j);
        let Some((forward, left)) = frame else {
            pos[j] = c[0];
            continue;
        };
        let gp = skeleton.parents[p];
        let bend = |x: &Vector3<f64>| -> f64 {
            let a = pos[p] - gp.map_or(pos[p], |g| pos[g]);
            let b = x - pos[p];
            match skeleton.roles[j] {
                Some(Role::Foot(_)) => a.cross(&b).dot(&left),
                _ => (b - a * (a.dot(&b) / a.norm_squared().max(1e-12))).dot(&forward),
            }
        };
        let outward = |side: Side| if side == Side::Left { left } else { -left };
        let score = |x: &Vector3<f64>| -> f64 {
            let d = x - pos[p];
            match skeleton.roles[j] {
                Some(Role::Trunk) => d.dot(&up),
                Some(Role::Shoulder(s) | Role::UpperArm(s)) => d.dot(&outward(s)),
                Some(Role::Toe(_)) => d.dot(&forward),
                Some(Role::Foot(_) | Role::Hand(_)) if gp.is_some() => bend(x),
                _ => -(x - pos[0]).dot(&forward).abs(),
            }
        };
        pos[j] = if score(&c[1]) > score(&c[0]) {
            c[1]
        } else {
            c[0]
        };
    }
    pos
}

/// The image direction of a small step along `d` from camera-frame `at`.
fn project_direction(camera: &LiftCamera, at: &Vector3<f64>, d: &Vector3<f64>) -> Vector2<f64> {
    match camera.projection {
        Projection::Orthographic { .. } => camera.project(d),
        Projection::Pinhole { .. } => camera.project(&(at + d * 1e-3)) - camera.project(at),
    }
}
