//! The storyboard benchmark's SLERP reference (`bench/storyboard-dev/
//! README.md`, "Reference numbers"): the clip's true local pose at every
//! panel start, local rotations SLERPed and local translations LERPed
//! between consecutive keys, the last key held. It reads the clip's source
//! BVH, so it uses the case's `meta`; it is a yardstick, not a method.

use crate::mocap::{parse_bvh, write_bvh, Clip};
use crate::source::SourceMap;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::path::Path;

/// Reads a BVH file into a clip (diagnostics flattened to one message).
pub fn read_clip(path: &Path) -> Result<Clip, String> {
    let mut sources = SourceMap::new();
    crate::mocap::read_bvh(path, &mut sources)
        .map(|(_, c)| c)
        .map_err(|d| first_message(&d, path))
}

fn first_message(d: &[crate::diag::Diagnostic], path: &Path) -> String {
    d.first().map_or_else(
        || format!("cannot read `{}`", path.display()),
        |d| format!("`{}`: {}", path.display(), d.message),
    )
}

/// Parses BVH text written in memory.
pub fn parse_clip(text: &str, name: &Path) -> Result<Clip, String> {
    let mut sources = SourceMap::new();
    let file = sources.add(name, text.to_string());
    parse_bvh(&sources.get(file).text, file).map_err(|d| first_message(&d, name))
}

/// Shortest-path spherical interpolation from `a` to `b` at `u` ∈ [0, 1].
pub fn slerp(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>, u: f64) -> UnitQuaternion<f64> {
    let (qa, mut qb) = (a.into_inner(), b.into_inner());
    let mut dot = qa.coords.dot(&qb.coords);
    if dot < 0.0 {
        qb = -qb;
        dot = -dot;
    }
    if dot > 0.999_999 {
        let q: Quaternion<f64> = qa * (1.0 - u) + qb * u;
        return UnitQuaternion::from_quaternion(q);
    }
    let theta = dot.min(1.0).acos();
    let s = theta.sin();
    let q = qa * (((1.0 - u) * theta).sin() / s) + qb * ((u * theta).sin() / s);
    UnitQuaternion::from_quaternion(q)
}

/// The clip of `frames` frames keyed at `starts` from `source`'s own frames
/// and interpolated between them, on `source`'s skeleton.
pub fn slerp_clip(source: &Clip, starts: &[usize], frames: usize) -> Clip {
    let n = source.joint_count();
    let last_src = source.frames().saturating_sub(1);
    let key = |s: usize| s.min(last_src);
    let mut rotations = Vec::with_capacity(frames * n);
    let mut translations: Vec<Vector3<f64>> = Vec::with_capacity(frames * n);
    let mut root = Vec::with_capacity(frames);
    for f in 0..frames {
        let k = starts.partition_point(|&s| s <= f).max(1) - 1;
        let (a, b, u) = match starts.get(k + 1) {
            Some(&b) if f >= starts[k] => {
                let a = starts[k];
                (key(a), key(b), (f - a) as f64 / (b - a) as f64)
            }
            _ => {
                let a = key(starts[k.min(starts.len() - 1)]);
                (a, a, 0.0)
            }
        };
        for j in 0..n {
            rotations.push(slerp(&source.rotation(a, j), &source.rotation(b, j), u));
            let (ta, tb) = (source.translation(a, j), source.translation(b, j));
            translations.push(ta + (tb - ta) * u);
        }
        root.push(translations[f * n]);
    }
    Clip {
        skeleton: source.skeleton.clone(),
        frame_time: source.frame_time,
        root_translation: root,
        rotations,
        translations: source.translations.as_ref().map(|_| translations),
    }
}

/// The SLERP reference as BVH text (written like any output, so that it is
/// scored through the same reader).
pub fn slerp_bvh(source: &Clip, starts: &[usize], frames: usize) -> String {
    write_bvh(&slerp_clip(source, starts, frames))
}
