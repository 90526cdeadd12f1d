//! The humanoid [`Skeleton`] as a BVH-style [`ClipSkeleton`], so that
//! retargeted motion is an ordinary [`Clip`](super::Clip).
//!
//! Joints without children (`head_end`, `hand_end.l`, …) have no rotation of
//! their own and become End Sites of their parents.

use super::clip::{Channel, ClipJoint, ClipSkeleton};
use crate::skeleton::Skeleton;
use nalgebra::Vector3;

/// A humanoid turned into a clip skeleton, with the index correspondence.
#[derive(Debug, Clone, PartialEq)]
pub struct Rig {
    /// The clip skeleton: the humanoid's joints that have children.
    pub skeleton: ClipSkeleton,
    /// For each humanoid joint, its index in `skeleton` (`None` for end points).
    pub clip_index: Vec<Option<usize>>,
    /// The height the offsets were scaled to, in metres.
    pub height: f64,
}

/// Whether humanoid joint `i` is an end point (no children, no rotation).
pub fn is_end(humanoid: &Skeleton, i: usize) -> bool {
    humanoid.children(i).next().is_none()
}

/// The clip skeleton of `humanoid` at `height` metres.
pub fn rig(humanoid: &Skeleton, height: f64) -> Rig {
    let mut clip_index: Vec<Option<usize>> = vec![None; humanoid.joints.len()];
    let mut joints: Vec<ClipJoint> = Vec::new();
    let rotation = [Channel::Zrotation, Channel::Xrotation, Channel::Yrotation];
    for (i, j) in humanoid.joints.iter().enumerate() {
        let offset = Vector3::from(j.offset) * height;
        let parent = j.parent.and_then(|p| clip_index[p]);
        if is_end(humanoid, i) && j.parent.is_some() {
            if let Some(p) = parent {
                joints[p].end_sites.push(offset);
            }
            continue;
        }
        let channels = if j.parent.is_none() {
            [Channel::Xposition, Channel::Yposition, Channel::Zposition]
                .into_iter()
                .chain(rotation)
                .collect()
        } else {
            rotation.to_vec()
        };
        clip_index[i] = Some(joints.len());
        joints.push(ClipJoint {
            name: j.name.clone(),
            parent,
            offset,
            channels,
            end_sites: Vec::new(),
        });
    }
    Rig {
        skeleton: ClipSkeleton { joints },
        clip_index,
        height,
    }
}
