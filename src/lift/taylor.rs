//! Step 1 of lifting: each bone's depth from its length (Taylor 2000).
//!
//! Under orthography a bone of length L drawn ℓ long (in metres) spans
//! Δz = ±sqrt(L² − ℓ²) in depth. Under a pinhole the child lies on its
//! image ray at distance L from the already placed parent: a ray–sphere
//! intersection with the same two solutions. Where the drawing is longer
//! than the bone the square root is clamped at zero and the bone reported.

use super::camera::LiftCamera;
use super::skeleton::LiftSkeleton;
use nalgebra::{Vector2, Vector3};

/// Joints placed from a drawing and a choice of depth signs.
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    /// Camera-frame position of every joint.
    pub positions: Vec<Vector3<f64>>,
    /// Joints whose bone (from the parent) was drawn longer than it is.
    pub clamped: Vec<usize>,
    /// The unsigned depth offset of each bone's two solutions from their
    /// middle (0 for the root and undrawn joints): how much the sign matters.
    pub spread: Vec<f64>,
}

/// Places every joint: the root at the camera's pelvis depth, each drawn
/// child on its image ray at its bone's length from its parent, on the far
/// side (`signs[j] > 0`) or the near side (`< 0`; `0` takes the middle).
/// Undrawn joints (`None`) follow `fallback[j]`, a unit direction from the
/// parent in camera coordinates.
pub fn place(
    skeleton: &LiftSkeleton,
    camera: &LiftCamera,
    points: &[Option<Vector2<f64>>],
    fallback: &[Vector3<f64>],
    signs: &[i8],
) -> Placement {
    let n = skeleton.len();
    let lengths = skeleton.lengths();
    let mut positions = Vec::with_capacity(n);
    let mut clamped = Vec::new();
    let mut spread = vec![0.0; n];
    let root_uv = points[0].unwrap_or_else(Vector2::zeros);
    positions.push(camera.unproject(&root_uv, camera.pelvis_depth()));
    for j in 1..n {
        let p = positions[skeleton.parents[j].expect("only joint 0 is a root")];
        let l = lengths[j];
        let Some(uv) = points[j] else {
            positions.push(p + fallback[j] * l);
            continue;
        };
        let (mid, half) = solutions(camera, &p, &uv, l);
        let half = half.unwrap_or_else(|| {
            clamped.push(j);
            0.0
        });
        spread[j] = half;
        let t = mid + f64::from(signs[j].signum()) * half;
        positions.push(camera.unproject(&uv, t));
    }
    Placement {
        positions,
        clamped,
        spread,
    }
}

/// The two depths `mid ± half` of the points on `uv`'s ray at distance `l`
/// from `p` (depth = the ray parameter: camera z); `half` is `None` when the
/// ray misses the sphere (the drawn bone is too long), `mid` is then the
/// depth of the ray's point closest to `p`. A ray missing by about 1 % of
/// `l` or less counts as touching (`half` = 0).
pub fn solutions(
    camera: &LiftCamera,
    p: &Vector3<f64>,
    uv: &Vector2<f64>,
    l: f64,
) -> (f64, Option<f64>) {
    // Ray x(t) = o + t·r; solve |x(t) − p|² = l².
    let (o, r) = ray(camera, uv);
    let (mid, closest) = closest_on_ray(&o, &r, p);
    let rr = r.norm_squared();
    let disc = l * l - closest;
    // A bone drawn up to about 1 % too long (rounding, or a parent placed
    // a few millimetres off) is clamped without being reported.
    let tolerance = 0.02 * l * l;
    (
        mid,
        (disc >= -tolerance).then(|| (disc.max(0.0) / rr).sqrt()),
    )
}

/// The ray of image point `uv`: origin and direction, the direction's
/// depth (camera z) component 1.
fn ray(camera: &LiftCamera, uv: &Vector2<f64>) -> (Vector3<f64>, Vector3<f64>) {
    match camera.projection {
        super::camera::Projection::Orthographic { scale } => {
            (Vector3::new(uv.x / scale, uv.y / scale, 0.0), Vector3::z())
        }
        super::camera::Projection::Pinhole { focal, .. } => (
            Vector3::zeros(),
            Vector3::new(uv.x / focal, uv.y / focal, 1.0),
        ),
    }
}

/// The ray parameter (depth) of the point of ray `o + t·r` closest to `p`,
/// and that point's squared distance to `p`.
fn closest_on_ray(o: &Vector3<f64>, r: &Vector3<f64>, p: &Vector3<f64>) -> (f64, f64) {
    let t = r.dot(&(p - o)) / r.norm_squared();
    (t, (o + r * t - p).norm_squared())
}

/// The squared distance from `p` to the image ray of `uv`: under
/// orthography the squared drawn length (metres) of a bone from `p` to `uv`;
/// under a pinhole the same at the bone's depth.
pub fn ray_distance2(camera: &LiftCamera, p: &Vector3<f64>, uv: &Vector2<f64>) -> f64 {
    let (o, r) = ray(camera, uv);
    closest_on_ray(&o, &r, p).1
}

/// The depth sign of each joint's bone in `positions` (camera frame): +1
/// when the child is deeper than its parent, −1 when nearer, 0 at the root.
pub fn signs_of(skeleton: &LiftSkeleton, positions: &[Vector3<f64>]) -> Vec<i8> {
    (0..skeleton.len())
        .map(|j| match skeleton.parents[j] {
            None => 0,
            Some(p) if positions[j].z >= positions[p].z => 1,
            Some(_) => -1,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lift::camera::Projection;

    fn chain() -> LiftSkeleton {
        LiftSkeleton {
            names: vec!["a".into(), "b".into()],
            parents: vec![None, Some(0)],
            offsets: vec![Vector3::zeros(), Vector3::new(0.0, 1.0, 0.0)],
            roles: vec![None, None],
            limits: vec![None, None],
        }
    }

    #[test]
    fn orthographic_depth_is_pythagoras() {
        let c = LiftCamera::orbit(0.0, 0.0, Projection::Orthographic { scale: 1.0 });
        let pts = [Some(Vector2::zeros()), Some(Vector2::new(0.6, 0.0))];
        let fb = vec![Vector3::zeros(); 2];
        let far = place(&chain(), &c, &pts, &fb, &[0, 1]);
        assert!((far.positions[1].z - 0.8).abs() < 1e-12);
        let near = place(&chain(), &c, &pts, &fb, &[0, -1]);
        assert!((near.positions[1].z + 0.8).abs() < 1e-12);
        assert!(far.clamped.is_empty());
        let long = [Some(Vector2::zeros()), Some(Vector2::new(1.5, 0.0))];
        assert_eq!(place(&chain(), &c, &long, &fb, &[0, 1]).clamped, vec![1]);
    }

    #[test]
    fn pinhole_child_is_at_bone_length() {
        let c = LiftCamera::orbit(
            0.0,
            0.0,
            Projection::Pinhole {
                focal: 1.0,
                pelvis_depth: 4.0,
            },
        );
        let child = Vector3::new(0.3, 0.5, 4.0 + 0.81f64.sqrt() * 0.0 + 0.4);
        let root = Vector3::new(0.0, 0.0, 4.0);
        let s = chain().with_lengths(&[0.0, (child - root).norm()]);
        let pts = [Some(c.project(&root)), Some(c.project(&child))];
        let fb = vec![Vector3::zeros(); 2];
        let p = place(&s, &c, &pts, &fb, &[0, 1]);
        assert!((p.positions[1] - child).norm() < 1e-9);
    }
}
