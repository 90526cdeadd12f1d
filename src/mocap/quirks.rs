//! Quirks of particular mocap sources, fixed at import.
//!
//! Bandai Namco clips put a placeholder `joint_Root` above the pelvis (`Hips`).
//! It usually stays at the origin, but in a few clips it carries the forward
//! motion of the whole body. [`fold_root`] moves its motion into the child so
//! that the pelvis alone carries the root motion.
//!
//! Character Creator exports whose root is the hips (`CC_Base_Hip`, with
//! position channels) write the root's position relative to its OFFSET (the
//! hips' height), where BVH readers take position channels as the position
//! itself: [`cc_root_offset`] adds the offset back. (Exports under a
//! zero-offset `RL_BoneRoot` need nothing.)

use super::clip::{Clip, ClipSkeleton};

/// Names of placeholder roots folded away by [`apply_quirks`].
pub const PLACEHOLDER_ROOTS: &[&str] = &["joint_Root"];

/// Root joints of Character Creator skeletons whose position channels are
/// relative to their offset, fixed by [`cc_root_offset`].
pub const OFFSET_RELATIVE_ROOTS: &[&str] = &["CC_Base_Hip"];

/// Applies every known quirk fix to `clip`; returns whether anything changed.
pub fn apply_quirks(clip: &mut Clip) -> bool {
    let root_name = clip.skeleton.joints.first().map(|j| j.name.as_str());
    if root_name.is_some_and(|n| OFFSET_RELATIVE_ROOTS.contains(&super::retarget_map::bare_name(n)))
    {
        return cc_root_offset(clip);
    }
    if root_name.is_some_and(|n| PLACEHOLDER_ROOTS.contains(&n))
        && clip.skeleton.children(0).count() == 1
    {
        *clip = fold_root(clip);
        return true;
    }
    false
}

/// Adds the root's OFFSET to its position in every frame when the root has
/// position channels (see the module doc); returns whether it did.
pub fn cc_root_offset(clip: &mut Clip) -> bool {
    let Some(root) = clip.skeleton.joints.first() else {
        return false;
    };
    let offset = root.offset;
    if !root.has_position() || offset.norm() == 0.0 {
        return false;
    }
    for t in &mut clip.root_translation {
        *t += offset;
    }
    if let Some(tr) = clip.translations.as_mut() {
        let n = clip.skeleton.joints.len();
        for f in 0..clip.root_translation.len() {
            tr[f * n] = clip.root_translation[f];
        }
    }
    true
}

/// The clip without its root joint, whose only child becomes the root and
/// carries the composed motion of both. The old root's end sites are dropped.
///
/// A clip whose root has no child or several children is returned unchanged.
pub fn fold_root(clip: &Clip) -> Clip {
    let children: Vec<usize> = clip.skeleton.children(0).collect();
    if children.len() != 1 || clip.joint_count() < 2 {
        return clip.clone();
    }
    let child = children[0];
    let n = clip.joint_count();
    // New order: the child first, then every other joint except the old root.
    let order: Vec<usize> = std::iter::once(child)
        .chain((1..n).filter(|&j| j != child))
        .collect();
    let mut new_index = vec![usize::MAX; n];
    for (k, &j) in order.iter().enumerate() {
        new_index[j] = k;
    }
    let joints = order
        .iter()
        .map(|&j| {
            let mut joint = clip.skeleton.joints[j].clone();
            joint.parent = joint.parent.filter(|&p| p != 0).map(|p| new_index[p]);
            joint
        })
        .collect();
    let skeleton = ClipSkeleton { joints };
    let frames = clip.frames();
    let mut out = Clip {
        skeleton,
        frame_time: clip.frame_time,
        root_translation: Vec::with_capacity(frames),
        rotations: Vec::with_capacity(frames * (n - 1)),
        translations: clip
            .translations
            .as_ref()
            .map(|_| Vec::with_capacity(frames * (n - 1))),
    };
    for f in 0..frames {
        let root_q = clip.rotation(f, 0);
        let root_t = clip.translation(f, 0);
        for (k, &j) in order.iter().enumerate() {
            let (q, t) = if k == 0 {
                (
                    root_q * clip.rotation(f, j),
                    root_t + root_q * clip.translation(f, j),
                )
            } else {
                (clip.rotation(f, j), clip.translation(f, j))
            };
            out.rotations.push(q);
            if k == 0 {
                out.root_translation.push(t);
            }
            if let Some(tr) = out.translations.as_mut() {
                tr.push(t);
            }
        }
    }
    // Keeps the skeleton's parents-first order valid: the child's subtree
    // keeps its relative order, so parents still come before children.
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mocap::clip::{Channel, ClipJoint};
    use nalgebra::{UnitQuaternion, Vector3};

    #[test]
    fn folding_keeps_world_positions() {
        let joint = |name: &str, parent, offset: [f64; 3]| ClipJoint {
            name: name.into(),
            parent,
            offset: Vector3::from(offset),
            channels: vec![
                Channel::Xposition,
                Channel::Yposition,
                Channel::Zposition,
                Channel::Yrotation,
            ],
            end_sites: vec![Vector3::new(0.0, 1.0, 0.0)],
        };
        let skeleton = ClipSkeleton {
            joints: vec![
                joint("joint_Root", None, [0.0; 3]),
                joint("Hips", Some(0), [0.0, 1.0, 0.0]),
                joint("Leg", Some(1), [1.0, 0.0, 0.0]),
            ],
        };
        let mut clip = Clip::rest(skeleton, 0.1, 1);
        clip.root_translation[0] = Vector3::new(5.0, 0.0, 0.0);
        clip.rotations[0] = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.5);
        clip.rotations[1] = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.3);
        let before = clip.global_pose(0);
        assert!(apply_quirks(&mut clip));
        let after = clip.global_pose(0);
        assert_eq!(clip.skeleton.joints[0].name, "Hips");
        assert_eq!(clip.skeleton.joints[1].parent, Some(0));
        for k in 0..2 {
            assert!((before.positions[k + 1] - after.positions[k]).norm() < 1e-12);
            assert!(before.rotations[k + 1].angle_to(&after.rotations[k]) < 1e-12);
        }
    }

    #[test]
    fn a_character_creator_hip_root_stands_on_its_offset() {
        let hip = ClipJoint {
            name: "CC_Base_Hip".into(),
            parent: None,
            offset: Vector3::new(0.0, 105.0, 0.0),
            channels: vec![Channel::Xposition, Channel::Yposition, Channel::Zposition],
            end_sites: vec![],
        };
        let mut clip = Clip::rest(
            ClipSkeleton {
                joints: vec![hip.clone()],
            },
            0.1,
            2,
        );
        clip.root_translation = vec![Vector3::new(1.0, 0.5, 2.0), Vector3::new(3.0, -0.5, 4.0)];
        assert!(apply_quirks(&mut clip));
        assert_eq!(clip.root_translation[0], Vector3::new(1.0, 105.5, 2.0));
        assert_eq!(clip.root_translation[1], Vector3::new(3.0, 104.5, 4.0));
        // Anything else keeps its positions.
        let mut other = Clip::rest(
            ClipSkeleton {
                joints: vec![ClipJoint {
                    name: "Hips".into(),
                    ..hip
                }],
            },
            0.1,
            1,
        );
        other.root_translation = vec![Vector3::new(1.0, 0.5, 2.0)];
        assert!(!apply_quirks(&mut other));
        assert_eq!(other.root_translation[0], Vector3::new(1.0, 0.5, 2.0));
    }
}
