//! The joint tree a figure is lifted onto: parents, rest offsets (whose
//! lengths are the bone lengths), the body part each joint is, and joint
//! limits where the skeleton knows them.

use crate::skeleton::Skeleton;
use nalgebra::Vector3;

/// Which side of the body a joint is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The character's left (+X of the humanoid).
    Left,
    /// The character's right.
    Right,
}

/// The body part a joint is, named after the stdlib humanoid's joint it
/// corresponds to; the anatomical rules of the sign search use it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The root of the tree (`pelvis`).
    Pelvis,
    /// `spine`, `chest`, `neck`, `head` and `head_end`.
    Trunk,
    /// `shoulder.*`: the collar bone ends here.
    Shoulder(Side),
    /// `upper_arm.*`: the shoulder joint.
    UpperArm(Side),
    /// `forearm.*`: the elbow.
    Forearm(Side),
    /// `hand.*` and `hand_end.*`.
    Hand(Side),
    /// `thigh.*`: the hip joint.
    Thigh(Side),
    /// `shin.*`: the knee.
    Shin(Side),
    /// `foot.*`: the ankle.
    Foot(Side),
    /// `toe.*` and `toe_end.*`.
    Toe(Side),
}

impl Role {
    /// The role of the stdlib humanoid joint called `name`.
    pub fn from_humanoid(name: &str) -> Option<Role> {
        let side = if name.ends_with(".l") {
            Some(Side::Left)
        } else if name.ends_with(".r") {
            Some(Side::Right)
        } else {
            None
        };
        let base = name.split('.').next().unwrap_or(name);
        Some(match (base, side) {
            ("pelvis", None) => Role::Pelvis,
            ("spine" | "chest" | "neck" | "head" | "head_end", None) => Role::Trunk,
            ("shoulder", Some(s)) => Role::Shoulder(s),
            ("upper_arm", Some(s)) => Role::UpperArm(s),
            ("forearm", Some(s)) => Role::Forearm(s),
            ("hand" | "hand_end", Some(s)) => Role::Hand(s),
            ("thigh", Some(s)) => Role::Thigh(s),
            ("shin", Some(s)) => Role::Shin(s),
            ("foot", Some(s)) => Role::Foot(s),
            ("toe" | "toe_end", Some(s)) => Role::Toe(s),
            _ => return None,
        })
    }
}

/// A joint tree for lifting. Joints are stored parents first; joint 0 is the
/// root (the pelvis) and the only joint without a parent.
#[derive(Debug, Clone, PartialEq)]
pub struct LiftSkeleton {
    /// Joint names.
    pub names: Vec<String>,
    /// Parent of each joint; `None` only for joint 0.
    pub parents: Vec<Option<usize>>,
    /// Rest offset of each joint from its parent, in the parent's frame, in
    /// metres; its norm is the bone's length (zero for the root).
    pub offsets: Vec<Vector3<f64>>,
    /// The body part of each joint, where known.
    pub roles: Vec<Option<Role>>,
    /// Euler limits (radians, about X then Y then Z, relative to the rest
    /// pose) of each joint's local rotation, where known.
    pub limits: Vec<Option<[(f64, f64); 3]>>,
}

impl LiftSkeleton {
    /// The stdlib-style [`Skeleton`] of a character `height` metres tall;
    /// its joint names give the roles and its limits are kept.
    pub fn from_skeleton(skeleton: &Skeleton, height: f64) -> LiftSkeleton {
        let joints = &skeleton.joints;
        LiftSkeleton {
            names: joints.iter().map(|j| j.name.clone()).collect(),
            parents: joints.iter().map(|j| j.parent).collect(),
            offsets: joints
                .iter()
                .map(|j| {
                    if j.parent.is_none() {
                        Vector3::zeros()
                    } else {
                        Vector3::from(j.offset) * height
                    }
                })
                .collect(),
            roles: joints
                .iter()
                .map(|j| Role::from_humanoid(&j.name))
                .collect(),
            limits: joints.iter().map(|j| j.parent.map(|_| j.limits)).collect(),
        }
    }

    /// Number of joints.
    pub fn len(&self) -> usize {
        self.parents.len()
    }

    /// Whether the tree has no joints.
    pub fn is_empty(&self) -> bool {
        self.parents.is_empty()
    }

    /// Length of the bone ending at each joint (0 for the root).
    pub fn lengths(&self) -> Vec<f64> {
        self.offsets.iter().map(|o| o.norm()).collect()
    }

    /// The same tree with every bone scaled to `lengths` (per joint, the
    /// bone ending there); zero-length rest offsets stay zero.
    pub fn with_lengths(&self, lengths: &[f64]) -> LiftSkeleton {
        let mut out = self.clone();
        for (o, &l) in out.offsets.iter_mut().zip(lengths) {
            let n = o.norm();
            if n > 0.0 {
                *o *= l / n;
            }
        }
        out
    }

    /// Children of joint `j`.
    pub fn children(&self, j: usize) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).filter(move |&k| self.parents[k] == Some(j))
    }

    /// Whether joint `j` has a child (its rotation moves something).
    pub fn has_children(&self, j: usize) -> bool {
        self.parents.contains(&Some(j))
    }

    /// The joint with this role, if any.
    pub fn find(&self, role: Role) -> Option<usize> {
        self.roles.iter().position(|r| *r == Some(role))
    }

    /// The left and right hip joints (`thigh.l`, `thigh.r`), which define the
    /// figure's facing.
    pub fn hips(&self) -> Option<(usize, usize)> {
        Some((
            self.find(Role::Thigh(Side::Left))?,
            self.find(Role::Thigh(Side::Right))?,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn humanoid_has_roles_and_lengths() {
        let s = LiftSkeleton::from_skeleton(crate::stdlib::humanoid(), 1.8);
        assert_eq!(s.roles[0], Some(Role::Pelvis));
        assert!(s.hips().is_some());
        let shin = s.find(Role::Shin(Side::Left)).unwrap();
        assert!((s.lengths()[shin] - 0.245 * 1.8).abs() < 1e-12);
        assert!(s.limits[shin].is_some());
    }
}
