//! Baseline in-betweeners of the evaluation (brief, "In-betweening"):
//! INTERP (translations by LERP, local quaternions by shortest-path SLERP),
//! SPLINE (uniform Catmull-Rom through the neighbouring keys, clamped at the
//! ends, on translations and sign-continuous quaternion components, then
//! normalised) and ZEROV (hold the previous key).
//!
//! Each takes a clip and the frame indices of its keys and returns a clip of
//! the same length whose frames strictly between consecutive keys are
//! generated from the keys alone; every other frame is copied.

use crate::mocap::resample::slerp;
use crate::mocap::Clip;
use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector4};

/// The three baselines.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Baseline {
    /// Linear translations, SLERP of local rotations.
    Interp,
    /// Catmull-Rom through keys k−1, k, k+1, k+2.
    Spline,
    /// Hold key k.
    ZeroV,
}

/// Every joint's local translation of frame `f` (the root's included).
pub fn translations(clip: &Clip, f: usize) -> Vec<Vector3<f64>> {
    (0..clip.joint_count())
        .map(|j| clip.translation(f, j))
        .collect()
}

/// Writes joint `j`'s local translation of frame `f`, creating the
/// per-joint translation table if the clip had none.
pub fn set_translation(clip: &mut Clip, f: usize, j: usize, t: Vector3<f64>) {
    if j == 0 {
        clip.root_translation[f] = t;
        return;
    }
    let n = clip.joint_count();
    if clip.translations.is_none() {
        let table = (0..clip.frames())
            .flat_map(|_| clip.skeleton.joints.iter().map(|j| j.offset))
            .collect();
        clip.translations = Some(table);
    }
    if let Some(table) = clip.translations.as_mut() {
        table[f * n + j] = t;
    }
}

/// `q` or `−q`, whichever lies in the hemisphere of `reference`.
pub fn same_hemisphere(q: &UnitQuaternion<f64>, reference: &UnitQuaternion<f64>) -> Vector4<f64> {
    if q.coords.dot(&reference.coords) < 0.0 {
        -q.coords
    } else {
        q.coords
    }
}

fn catmull_rom<const D: usize>(
    p: [&nalgebra::SVector<f64, D>; 4],
    u: f64,
) -> nalgebra::SVector<f64, D> {
    let (u2, u3) = (u * u, u * u * u);
    (p[1] * 2.0
        + (p[2] - p[0]) * u
        + (p[0] * 2.0 - p[1] * 5.0 + p[2] * 4.0 - p[3]) * u2
        + (p[1] * 3.0 - p[0] - p[2] * 3.0 + p[3]) * u3)
        * 0.5
}

/// Fills the frames strictly between consecutive `keys` of `clip` with the
/// baseline `method`. Keys must be increasing frame indices of the clip.
pub fn inbetween(clip: &Clip, keys: &[usize], method: Baseline) -> Clip {
    let mut out = clip.clone();
    let n = clip.joint_count();
    for w in 0..keys.len().saturating_sub(1) {
        let (a, b) = (keys[w], keys[w + 1]);
        let prev = keys[w.saturating_sub(1)];
        let next = keys[(w + 2).min(keys.len() - 1)];
        let gap = (b - a) as f64;
        for f in a + 1..b {
            let u = (f - a) as f64 / gap;
            for j in 0..n {
                let (t, q) = match method {
                    Baseline::ZeroV => (clip.translation(a, j), clip.rotation(a, j)),
                    Baseline::Interp => (
                        clip.translation(a, j).lerp(&clip.translation(b, j), u),
                        slerp(&clip.rotation(a, j), &clip.rotation(b, j), u),
                    ),
                    Baseline::Spline => {
                        let t = [prev, a, b, next].map(|k| clip.translation(k, j));
                        let t = catmull_rom([&t[0], &t[1], &t[2], &t[3]], u);
                        let q1 = clip.rotation(a, j);
                        let q0 = same_hemisphere(&clip.rotation(prev, j), &q1);
                        let q2 = same_hemisphere(&clip.rotation(b, j), &q1);
                        let q3 = same_hemisphere(
                            &clip.rotation(next, j),
                            &UnitQuaternion::new_unchecked(Quaternion::from(q2)),
                        );
                        let c = catmull_rom([&q0, &q1.coords, &q2, &q3], u);
                        (t, UnitQuaternion::new_normalize(Quaternion::from(c)))
                    }
                };
                set_translation(&mut out, f, j, t);
                out.rotations[f * n + j] = q;
            }
        }
    }
    out
}
