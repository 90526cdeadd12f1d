//! The [`Clip`] type: a skeleton in BVH terms and its motion, with forward
//! kinematics.

use nalgebra::{UnitQuaternion, Vector3};

/// One motion channel of a BVH joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Channel {
    /// Translation along X.
    Xposition,
    /// Translation along Y.
    Yposition,
    /// Translation along Z.
    Zposition,
    /// Rotation about X, in degrees in the file.
    Xrotation,
    /// Rotation about Y, in degrees in the file.
    Yrotation,
    /// Rotation about Z, in degrees in the file.
    Zrotation,
}

impl Channel {
    /// The channel named `name` in a BVH `CHANNELS` line (case-insensitive).
    pub fn from_name(name: &str) -> Option<Channel> {
        Some(match name.to_ascii_lowercase().as_str() {
            "xposition" => Channel::Xposition,
            "yposition" => Channel::Yposition,
            "zposition" => Channel::Zposition,
            "xrotation" => Channel::Xrotation,
            "yrotation" => Channel::Yrotation,
            "zrotation" => Channel::Zrotation,
            _ => return None,
        })
    }

    /// The name written in a BVH file.
    pub fn name(self) -> &'static str {
        match self {
            Channel::Xposition => "Xposition",
            Channel::Yposition => "Yposition",
            Channel::Zposition => "Zposition",
            Channel::Xrotation => "Xrotation",
            Channel::Yrotation => "Yrotation",
            Channel::Zrotation => "Zrotation",
        }
    }

    /// The axis (0 = X, 1 = Y, 2 = Z) the channel acts along or about.
    pub fn axis(self) -> usize {
        match self {
            Channel::Xposition | Channel::Xrotation => 0,
            Channel::Yposition | Channel::Yrotation => 1,
            Channel::Zposition | Channel::Zrotation => 2,
        }
    }

    /// Whether this is a rotation channel.
    pub fn is_rotation(self) -> bool {
        matches!(
            self,
            Channel::Xrotation | Channel::Yrotation | Channel::Zrotation
        )
    }
}

/// One joint of a clip's skeleton.
#[derive(Debug, Clone, PartialEq)]
pub struct ClipJoint {
    /// The joint's name as the file spells it.
    pub name: String,
    /// Index of the parent joint; `None` for the root.
    pub parent: Option<usize>,
    /// Rest offset from the parent joint, in the parent's frame.
    pub offset: Vector3<f64>,
    /// The joint's channels in file order.
    pub channels: Vec<Channel>,
    /// Offsets of the `End Site`s under this joint, in this joint's frame.
    pub end_sites: Vec<Vector3<f64>>,
}

impl ClipJoint {
    /// Whether the joint has any position channel.
    pub fn has_position(&self) -> bool {
        self.channels.iter().any(|c| !c.is_rotation())
    }
}

/// A joint hierarchy as a BVH file describes it; joints are stored parents
/// first and joint 0 is the root.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ClipSkeleton {
    /// The joints, parents first.
    pub joints: Vec<ClipJoint>,
}

impl ClipSkeleton {
    /// The joints' names, in order.
    pub fn names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// Index of the joint with this name.
    pub fn joint(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Indices of the children of joint `i`.
    pub fn children(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        self.joints
            .iter()
            .enumerate()
            .filter(move |(_, j)| j.parent == Some(i))
            .map(|(k, _)| k)
    }

    /// Number of channels of all joints together (values per frame line).
    pub fn channel_count(&self) -> usize {
        self.joints.iter().map(|j| j.channels.len()).sum()
    }
}

/// A motion clip: a skeleton and, per frame, the root translation and every
/// joint's local rotation (plus local translations where the file has
/// position channels below the root).
#[derive(Debug, Clone, PartialEq)]
pub struct Clip {
    /// The skeleton.
    pub skeleton: ClipSkeleton,
    /// Seconds between frames.
    pub frame_time: f64,
    /// Per frame, the root joint's translation in its parent (world) frame.
    pub root_translation: Vec<Vector3<f64>>,
    /// Per frame and joint (`frame * joints + joint`), the local rotation.
    pub rotations: Vec<UnitQuaternion<f64>>,
    /// Per frame and joint, the local translation, present when a joint other
    /// than the root carries position channels; otherwise each joint's offset
    /// is its translation.
    pub translations: Option<Vec<Vector3<f64>>>,
}

/// World positions and rotations of every joint in one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct GlobalPose {
    /// World position of each joint.
    pub positions: Vec<Vector3<f64>>,
    /// World rotation of each joint.
    pub rotations: Vec<UnitQuaternion<f64>>,
}

impl Clip {
    /// A clip of `frames` frames in the rest pose (identity rotations, the
    /// root at its offset).
    pub fn rest(skeleton: ClipSkeleton, frame_time: f64, frames: usize) -> Clip {
        let n = skeleton.joints.len();
        let root = skeleton
            .joints
            .first()
            .map_or(Vector3::zeros(), |j| j.offset);
        Clip {
            skeleton,
            frame_time,
            root_translation: vec![root; frames],
            rotations: vec![UnitQuaternion::identity(); frames * n],
            translations: None,
        }
    }

    /// Number of frames.
    pub fn frames(&self) -> usize {
        self.root_translation.len()
    }

    /// Number of joints.
    pub fn joint_count(&self) -> usize {
        self.skeleton.joints.len()
    }

    /// Frames per second.
    pub fn fps(&self) -> f64 {
        1.0 / self.frame_time
    }

    /// Local rotation of joint `j` in frame `f`.
    pub fn rotation(&self, f: usize, j: usize) -> UnitQuaternion<f64> {
        self.rotations[f * self.joint_count() + j]
    }

    /// Local translation of joint `j` in frame `f` (for the root: the root
    /// translation).
    pub fn translation(&self, f: usize, j: usize) -> Vector3<f64> {
        if j == 0 {
            return self.root_translation[f];
        }
        match &self.translations {
            Some(t) => t[f * self.joint_count() + j],
            None => self.skeleton.joints[j].offset,
        }
    }

    /// Forward kinematics: world positions and rotations of frame `f`.
    pub fn global_pose(&self, f: usize) -> GlobalPose {
        let n = self.joint_count();
        let mut positions = Vec::with_capacity(n);
        let mut rotations: Vec<UnitQuaternion<f64>> = Vec::with_capacity(n);
        for (j, joint) in self.skeleton.joints.iter().enumerate() {
            let local = self.rotation(f, j);
            let t = self.translation(f, j);
            match joint.parent {
                None => {
                    positions.push(t);
                    rotations.push(local);
                }
                Some(p) => {
                    positions.push(positions[p] + rotations[p] * t);
                    rotations.push(rotations[p] * local);
                }
            }
        }
        GlobalPose {
            positions,
            rotations,
        }
    }

    /// World positions of the end sites of frame `f`, as `(joint, position)`.
    pub fn end_site_positions(&self, pose: &GlobalPose) -> Vec<(usize, Vector3<f64>)> {
        let mut out = Vec::new();
        for (j, joint) in self.skeleton.joints.iter().enumerate() {
            for e in &joint.end_sites {
                out.push((j, pose.positions[j] + pose.rotations[j] * e));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn chain() -> ClipSkeleton {
        let joint = |name: &str, parent, offset: [f64; 3]| ClipJoint {
            name: name.into(),
            parent,
            offset: Vector3::from(offset),
            channels: vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation],
            end_sites: vec![],
        };
        ClipSkeleton {
            joints: vec![
                joint("a", None, [0.0, 1.0, 0.0]),
                joint("b", Some(0), [1.0, 0.0, 0.0]),
            ],
        }
    }

    #[test]
    fn forward_kinematics_rotates_children() {
        let mut clip = Clip::rest(chain(), 1.0 / 30.0, 1);
        clip.rotations[0] = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), FRAC_PI_2);
        let pose = clip.global_pose(0);
        assert!((pose.positions[1] - Vector3::new(0.0, 2.0, 0.0)).norm() < 1e-12);
    }
}
