//! Resampling a clip to another frame rate: slerp for rotations, lerp for
//! translations.

use super::clip::Clip;
use nalgebra::UnitQuaternion;

/// Spherical interpolation that takes the short way and never fails, even for
/// opposite or equal quaternions.
pub fn slerp(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>, t: f64) -> UnitQuaternion<f64> {
    let b = if a.coords.dot(&b.coords) < 0.0 {
        UnitQuaternion::new_unchecked(-b.into_inner())
    } else {
        *b
    };
    let q = a.try_slerp(&b, t, 1e-12).map_or_else(
        || a.into_inner().lerp(&b.into_inner(), t),
        |q| q.into_inner(),
    );
    // Renormalised: nalgebra's slerp drifts from unit length by about 1e-9.
    UnitQuaternion::new_normalize(q)
}

/// How many frames [`resample`] makes of `clip` at `fps`, computed without
/// allocating (saturating at `usize::MAX`), so that callers can refuse a
/// clip before resampling it.
pub fn resampled_frames(clip: &Clip, fps: f64) -> usize {
    let n = clip.frames();
    if n == 0 || !(fps.is_finite() && fps > 0.0) || (clip.fps() - fps).abs() < 1e-9 {
        return n;
    }
    let duration = (n - 1) as f64 * clip.frame_time;
    // A tiny tolerance so that 0.0333333 s frames resampled to 30 fps keep the last frame.
    let frames = (duration / (1.0 / fps) + 1e-6).floor();
    if frames.is_finite() && frames < (usize::MAX / 2) as f64 {
        frames as usize + 1
    } else {
        usize::MAX
    }
}

/// `clip` resampled to `fps` frames per second over the same duration (the
/// last frame is the last sample at or before the clip's end). The result
/// has [`resampled_frames`] frames: check that first for untrusted clips.
pub fn resample(clip: &Clip, fps: f64) -> Clip {
    let n = clip.frames();
    if n == 0 || !(fps.is_finite() && fps > 0.0) || (clip.fps() - fps).abs() < 1e-9 {
        return clip.clone();
    }
    let frame_time = 1.0 / fps;
    let out_frames = resampled_frames(clip, fps);
    let joints = clip.joint_count();
    let mut out = Clip {
        skeleton: clip.skeleton.clone(),
        frame_time,
        root_translation: Vec::with_capacity(out_frames),
        rotations: Vec::with_capacity(out_frames * joints),
        translations: clip
            .translations
            .as_ref()
            .map(|_| Vec::with_capacity(out_frames * joints)),
    };
    for k in 0..out_frames {
        let x = k as f64 * frame_time / clip.frame_time;
        let i = (x.floor() as usize).min(n - 1);
        let i1 = (i + 1).min(n - 1);
        let u = (x - i as f64).clamp(0.0, 1.0);
        out.root_translation
            .push(clip.root_translation[i].lerp(&clip.root_translation[i1], u));
        for j in 0..joints {
            out.rotations
                .push(slerp(&clip.rotation(i, j), &clip.rotation(i1, j), u));
        }
        if let (Some(src), Some(dst)) = (clip.translations.as_ref(), out.translations.as_mut()) {
            for j in 0..joints {
                dst.push(src[i * joints + j].lerp(&src[i1 * joints + j], u));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mocap::clip::{Channel, ClipJoint, ClipSkeleton};
    use nalgebra::Vector3;

    fn one_joint(frames: usize, fps: f64) -> Clip {
        let skeleton = ClipSkeleton {
            joints: vec![ClipJoint {
                name: "root".into(),
                parent: None,
                offset: Vector3::zeros(),
                channels: vec![Channel::Xposition, Channel::Zrotation],
                end_sites: vec![],
            }],
        };
        let mut clip = Clip::rest(skeleton, 1.0 / fps, frames);
        for f in 0..frames {
            clip.root_translation[f] = Vector3::new(f as f64, 0.0, 0.0);
            clip.rotations[f] = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.1 * f as f64);
        }
        clip
    }

    #[test]
    fn resampling_120_to_30_keeps_every_fourth_frame() {
        let clip = one_joint(9, 120.0);
        let out = resample(&clip, 30.0);
        assert_eq!(out.frames(), 3);
        assert!((out.root_translation[2].x - 8.0).abs() < 1e-9);
        assert!((out.rotation(1, 0).angle() - 0.4).abs() < 1e-9);
    }

    #[test]
    fn upsampling_interpolates_halfway() {
        let clip = one_joint(3, 30.0);
        let out = resample(&clip, 60.0);
        assert_eq!(out.frames(), 5);
        assert!((out.root_translation[1].x - 0.5).abs() < 1e-9);
        assert!((out.rotation(3, 0).angle() - 0.15).abs() < 1e-9);
    }

    #[test]
    fn slerp_handles_opposite_signs() {
        let a = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.2);
        let b = UnitQuaternion::new_unchecked(-a.into_inner());
        assert!(slerp(&a, &b, 0.5).angle_to(&a) < 1e-9);
    }
}
