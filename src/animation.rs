//! The synthesised motion: what the synth stage produces and the emitters
//! (glTF, BVH, the preview) write.
//!
//! Conventions (those of [`crate::skeleton`]): metres, Y up, stage +Z towards
//! the audience. Joint `j`'s world transform is
//! `G_j = G_parent · T(offset_j · height) · R_j`, where `R_j` is its local
//! rotation relative to the rest (T-)pose; for the root,
//! `G_root = T(root) · R_root`: the root track is the pelvis position itself.

use serde::Serialize;

/// The motion of every character of a Board, sampled at its fps.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Animation {
    pub fps: u32,
    /// Number of frames; frame `k` is at time `k / fps`.
    pub frames: usize,
    /// One track per cast member, in cast order.
    pub tracks: Vec<Track>,
    /// The storyboard camera at every frame, framing and following the
    /// panels' subjects and moving as the panels say (`crate::framing`);
    /// empty until framed: the panels' cameras then stand still.
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    pub camera: Vec<CameraFrame>,
}

/// The storyboard camera at one frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CameraFrame {
    /// Index into `Board::panels` of the panel shown.
    pub panel: usize,
    /// Eye and the point looked at, stage metres.
    pub eye: [f64; 3],
    pub target: [f64; 3],
    pub projection: crate::board::Projection,
}

/// One character's motion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Track {
    /// Index into `Board::cast`.
    pub character: usize,
    /// Number of joints of the character's skeleton.
    pub joints: usize,
    /// Pelvis position per frame, metres.
    pub root: Vec<[f64; 3]>,
    /// Local rotations relative to the rest pose as unit quaternions
    /// `[x, y, z, w]`, frame-major: joint `j` of frame `k` is at
    /// `k * joints + j`.
    pub rotations: Vec<[f64; 4]>,
}

impl Track {
    /// The local rotation of joint `j` at frame `k`.
    pub fn rotation(&self, k: usize, j: usize) -> [f64; 4] {
        self.rotations[k * self.joints + j]
    }

    /// World positions of every joint at frame `k` for a skeleton scaled to
    /// `height`.
    pub fn world_positions(
        &self,
        skeleton: &crate::skeleton::Skeleton,
        height: f64,
        k: usize,
    ) -> Vec<[f64; 3]> {
        use nalgebra::{Quaternion, UnitQuaternion, Vector3};
        let mut rot: Vec<UnitQuaternion<f64>> = Vec::with_capacity(skeleton.joints.len());
        let mut pos: Vec<Vector3<f64>> = Vec::with_capacity(skeleton.joints.len());
        for (j, joint) in skeleton.joints.iter().enumerate() {
            let [x, y, z, w] = self.rotation(k, j);
            let local = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
            match joint.parent {
                None => {
                    let r = self.root[k];
                    pos.push(Vector3::new(r[0], r[1], r[2]));
                    rot.push(local);
                }
                Some(p) => {
                    let o =
                        Vector3::new(joint.offset[0], joint.offset[1], joint.offset[2]) * height;
                    pos.push(pos[p] + rot[p] * o);
                    rot.push(rot[p] * local);
                }
            }
        }
        pos.iter().map(|v| [v.x, v.y, v.z]).collect()
    }
}
