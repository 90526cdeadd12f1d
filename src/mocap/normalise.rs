//! Normalisation: every clip in metres, Y up, at one frame rate.
//!
//! The unit is either declared or inferred from the skeleton's height: the
//! candidate unit that makes the subject closest to an adult's height wins.

use super::clip::Clip;
use super::resample::{resample, resampled_frames};
use crate::diag::Diagnostic;
use crate::limits::MAX_CLIP_SAMPLES;
use nalgebra::{UnitQuaternion, Vector3};

/// A length unit a BVH file may be written in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LengthUnit {
    /// Metres.
    Metre,
    /// Centimetres (Bandai Namco).
    Centimetre,
    /// Millimetres.
    Millimetre,
    /// Inches.
    Inch,
    /// The CMU database's unit: an inch divided by 0.45.
    Cmu,
    /// Any other unit, given in metres.
    Metres(f64),
}

impl LengthUnit {
    /// Metres per unit.
    pub fn metres(self) -> f64 {
        match self {
            LengthUnit::Metre => 1.0,
            LengthUnit::Centimetre => 0.01,
            LengthUnit::Millimetre => 0.001,
            LengthUnit::Inch => 0.0254,
            LengthUnit::Cmu => 0.0254 / 0.45,
            LengthUnit::Metres(m) => m,
        }
    }
}

/// Which world axis points up in a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UpAxis {
    /// Y up, the BVH convention and ours.
    Y,
    /// Z up.
    Z,
}

/// What to normalise a clip to; `None` fields are inferred or left alone.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NormaliseOptions {
    /// Target frame rate; `None` keeps the clip's own.
    pub fps: Option<f64>,
    /// The file's unit; `None` infers it from the height.
    pub unit: Option<LengthUnit>,
    /// The file's up axis; `None` infers it from the first frame.
    pub up: Option<UpAxis>,
}

/// Height of a typical adult, in metres, that unit inference aims for.
const TYPICAL_HEIGHT: f64 = 1.7;
/// Inference fails when the best unit is off by more than this factor.
const HEIGHT_TOLERANCE: f64 = 1.8;

/// Extent of the clip's first frame along each world axis, in file units,
/// end sites included.
pub fn extent(clip: &Clip) -> Vector3<f64> {
    if clip.frames() == 0 {
        return Vector3::zeros();
    }
    let pose = clip.global_pose(0);
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    let ends = clip.end_site_positions(&pose);
    for p in pose.positions.iter().chain(ends.iter().map(|(_, p)| p)) {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    hi - lo
}

/// The up axis suggested by the first frame: the longest extent, preferring Y.
pub fn infer_up(clip: &Clip) -> UpAxis {
    let e = extent(clip);
    if e.z > 1.5 * e.y && e.z > e.x {
        UpAxis::Z
    } else {
        UpAxis::Y
    }
}

/// The unit that makes a subject of `height` file units closest to an adult.
pub fn infer_unit(height: f64) -> Option<LengthUnit> {
    let units = [
        LengthUnit::Metre,
        LengthUnit::Centimetre,
        LengthUnit::Millimetre,
        LengthUnit::Inch,
        LengthUnit::Cmu,
    ];
    let miss = |u: &LengthUnit| (height * u.metres() / TYPICAL_HEIGHT).ln().abs();
    let best = units
        .into_iter()
        .min_by(|a, b| miss(a).total_cmp(&miss(b)))?;
    (miss(&best) <= HEIGHT_TOLERANCE.ln()).then_some(best)
}

/// Multiplies every length of the clip by `k`.
pub fn scale(clip: &mut Clip, k: f64) {
    for j in &mut clip.skeleton.joints {
        j.offset *= k;
        for e in &mut j.end_sites {
            *e *= k;
        }
    }
    clip.root_translation.iter_mut().for_each(|t| *t *= k);
    if let Some(tr) = clip.translations.as_mut() {
        tr.iter_mut().for_each(|t| *t *= k);
    }
}

/// Turns a Z-up clip into a Y-up one by rotating the world about X.
pub fn z_up_to_y_up(clip: &mut Clip) {
    let r = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -std::f64::consts::FRAC_PI_2);
    let n = clip.joint_count();
    for f in 0..clip.frames() {
        clip.root_translation[f] = r * clip.root_translation[f];
        clip.rotations[f * n] = r * clip.rotations[f * n];
        if let Some(tr) = clip.translations.as_mut() {
            tr[f * n] = r * tr[f * n];
        }
    }
}

/// What [`normalise`] found and did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Normalised {
    /// The unit the file was in.
    pub unit: LengthUnit,
    /// The file's up axis.
    pub up: UpAxis,
    /// The subject's height in metres (extent of the first frame along up).
    pub height: f64,
}

/// Brings `clip` to metres, Y up and `options.fps`; E0541 when the clip
/// resampled to that rate would hold more than [`MAX_CLIP_SAMPLES`]
/// joint-frames (checked before anything is allocated).
pub fn normalise(
    clip: &Clip,
    options: &NormaliseOptions,
) -> Result<(Clip, Normalised), Diagnostic> {
    if let Some(fps) = options.fps {
        let frames = resampled_frames(clip, fps);
        if frames.saturating_mul(clip.joint_count().max(1)) > MAX_CLIP_SAMPLES {
            return Err(Diagnostic::error(
                "E0541",
                format!(
                    "{} frames of {} s resampled to {fps} fps would make {frames} frames of {} joints, more than the {MAX_CLIP_SAMPLES} joint-frames allowed",
                    clip.frames(),
                    clip.frame_time,
                    clip.joint_count()
                ),
            )
            .with_help("check the `Frame Time:` line (seconds per frame, e.g. 0.0333333 for 30 fps), or split the clip"));
        }
    }
    let mut out = clip.clone();
    let up = options.up.unwrap_or_else(|| infer_up(&out));
    if up == UpAxis::Z {
        z_up_to_y_up(&mut out);
    }
    let height = extent(&out).y;
    let unit = match options.unit {
        Some(u) => u,
        None => infer_unit(height).ok_or_else(|| {
            Diagnostic::error(
                "E0540",
                format!("cannot tell the length unit of a skeleton {height:.3} units tall"),
            )
            .with_help("declare the unit (m, cm, mm, in or cmu) for this clip")
        })?,
    };
    scale(&mut out, unit.metres());
    if let Some(fps) = options.fps {
        out = resample(&out, fps);
    }
    Ok((
        out,
        Normalised {
            unit,
            up,
            height: height * unit.metres(),
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mocap::clip::{Channel, ClipJoint, ClipSkeleton};

    /// A two-joint figure 170 units tall along `up`.
    fn stick(up: Vector3<f64>) -> Clip {
        let joint = |name: &str, parent, offset| ClipJoint {
            name: name.into(),
            parent,
            offset,
            channels: vec![
                Channel::Xposition,
                Channel::Yposition,
                Channel::Zposition,
                Channel::Zrotation,
            ],
            end_sites: vec![],
        };
        let skeleton = ClipSkeleton {
            joints: vec![
                joint("hips", None, up * 90.0),
                joint("head", Some(0), up * 80.0),
            ],
        };
        let mut clip = Clip::rest(skeleton, 0.01, 3);
        let mut foot = clip.skeleton.joints[0].clone();
        foot.name = "foot".into();
        foot.parent = Some(0);
        foot.offset = -up * 90.0;
        clip.skeleton.joints.push(foot);
        clip.rotations = vec![UnitQuaternion::identity(); 9];
        clip
    }

    #[test]
    fn z_up_clips_are_turned_y_up_and_scaled() {
        let clip = stick(Vector3::z());
        assert_eq!(infer_up(&clip), UpAxis::Z);
        let (out, info) = normalise(&clip, &NormaliseOptions::default()).unwrap();
        assert_eq!(info.up, UpAxis::Z);
        assert_eq!(info.unit, LengthUnit::Centimetre);
        let e = extent(&out);
        assert!((e.y - 1.7).abs() < 1e-9 && e.z.abs() < 1e-9, "{e:?}");
        assert_eq!(infer_up(&stick(Vector3::y())), UpAxis::Y);
    }

    #[test]
    fn units_are_inferred_from_height() {
        assert_eq!(infer_unit(170.0), Some(LengthUnit::Centimetre));
        assert_eq!(infer_unit(1.62), Some(LengthUnit::Metre));
        assert_eq!(infer_unit(30.5), Some(LengthUnit::Cmu));
        assert_eq!(infer_unit(68.0), Some(LengthUnit::Inch));
        assert_eq!(infer_unit(1750.0), Some(LengthUnit::Millimetre));
        assert_eq!(infer_unit(0.0), None);
    }
}
