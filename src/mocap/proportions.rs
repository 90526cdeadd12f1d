//! The proportions of a library's performers: how long each humanoid bone is
//! on the captured bodies, measured on the clips' own skeletons before they
//! are retargeted onto the humanoid's proportions.
//!
//! A stick figure drawn as a few whole strokes does not mark its inner
//! joints; the lifter places them along each stroke in proportion to the
//! bone lengths. Real bodies divide a limb differently from the stdlib
//! humanoid (Bandai Namco's spine joint sits a third of the way up the back,
//! the humanoid's a sixth), so the performers' own proportions place them
//! closer to where a drawing of such a body has them.

use super::clip::{Clip, GlobalPose};
use super::retarget::resolve;
use super::retarget_map::RetargetMap;
use crate::skeleton::Skeleton;
use crate::stats::median;

/// Bone lengths per humanoid joint in units of the humanoid's height (as
/// [`Skeleton::bone_lengths`] at height 1), `None` where the library does not
/// show the bone (both ends mapped in no clip).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Proportions {
    /// One entry per humanoid joint, in the humanoid's joint order.
    pub bones: Vec<Option<f64>>,
}

/// The humanoid bone lengths shown by one clip in `pose` (a pose of its own
/// skeleton, metres), scaled so that the bones it shows sum to the same as
/// the humanoid's (height 1): `None` where either end of a bone is unmapped.
pub fn clip_proportions(
    clip: &Clip,
    map: &RetargetMap,
    humanoid: &Skeleton,
    pose: &GlobalPose,
) -> Vec<Option<f64>> {
    let n = humanoid.joints.len();
    let Ok((source_of, _)) = resolve(clip, map, humanoid) else {
        return vec![None; n];
    };
    let declared = humanoid.bone_lengths(1.0);
    let measured: Vec<Option<f64>> = (0..n)
        .map(|h| {
            let p = humanoid.joints[h].parent?;
            let (a, b) = (source_of[h]?, source_of[p]?);
            let length = (pose.positions.get(a)? - pose.positions.get(b)?).norm();
            (length.is_finite() && declared[h] > 1e-9).then_some(length)
        })
        .collect();
    let (shown, own): (f64, f64) = measured
        .iter()
        .zip(&declared)
        .filter_map(|(m, d)| m.map(|m| (m, *d)))
        .fold((0.0, 0.0), |(s, o), (m, d)| (s + m, o + d));
    if shown <= 1e-9 {
        return vec![None; n];
    }
    let scale = own / shown;
    measured.iter().map(|m| m.map(|m| m * scale)).collect()
}

impl Proportions {
    /// The median, bone by bone, of the clips' proportions.
    pub fn median(clips: &[Vec<Option<f64>>], joints: usize) -> Proportions {
        let bones = (0..joints)
            .map(|h| {
                let mut values: Vec<f64> = clips
                    .iter()
                    .filter_map(|c| c.get(h).copied().flatten())
                    .collect();
                (!values.is_empty()).then(|| median(&mut values))
            })
            .collect();
        Proportions { bones }
    }

    /// `skeleton` (a humanoid joint tree, matched by joint name to
    /// `humanoid`) with each bone the library shows rescaled to the
    /// library's length, the others as they are.
    pub fn apply(&self, skeleton: &Skeleton, humanoid: &Skeleton) -> Skeleton {
        let mut out = skeleton.clone();
        let lengths = skeleton.bone_lengths(1.0);
        for (j, joint) in skeleton.joints.iter().enumerate() {
            let Some(h) = humanoid.joint(&joint.name) else {
                continue;
            };
            if let Some(Some(length)) = self.bones.get(h) {
                if lengths[j] > 1e-9 && length.is_finite() && *length > 0.0 {
                    let ratio = length / lengths[j];
                    for x in out.joints[j].offset.iter_mut() {
                        *x *= ratio;
                    }
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mocap::retarget_map::stdlib_map;

    #[test]
    fn a_clip_on_the_humanoid_shows_the_humanoid_proportions() {
        let humanoid = crate::stdlib::humanoid();
        let rig = crate::mocap::rig::rig(humanoid, 1.7);
        let clip = Clip::rest(rig.skeleton, 1.0 / 30.0, 2);
        let map = stdlib_map("ekonte").expect("the stdlib has the ekonte map");
        let shown = clip_proportions(&clip, &map, humanoid, &clip.global_pose(0));
        let declared = humanoid.bone_lengths(1.0);
        let shin = humanoid.joint("shin.l").expect("shin");
        assert!((shown[shin].expect("shown") - declared[shin]).abs() < 1e-9);
        assert_eq!(shown[0], None, "the root has no bone");
    }

    #[test]
    fn the_median_rescales_only_the_bones_shown() {
        let humanoid = crate::stdlib::humanoid();
        let n = humanoid.joints.len();
        let declared = humanoid.bone_lengths(1.0);
        let shin = humanoid.joint("shin.l").expect("shin");
        let chest = humanoid.joint("chest").expect("chest");
        let clip = |s: f64| {
            let mut b = vec![None; n];
            b[shin] = Some(declared[shin] * s);
            b
        };
        let p = Proportions::median(&[clip(1.1), clip(1.3), clip(2.0)], n);
        assert!((p.bones[shin].expect("shin shown") / declared[shin] - 1.3).abs() < 1e-9);
        assert_eq!(p.bones[chest], None);
        let applied = p.apply(humanoid, humanoid).bone_lengths(1.0);
        assert!((applied[shin] / declared[shin] - 1.3).abs() < 1e-9);
        assert!((applied[chest] - declared[chest]).abs() < 1e-12);
    }
}
