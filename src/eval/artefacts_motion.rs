//! A character's built motion as world poses, frame by frame: what the
//! artefact metrics (`ekonte eval artefacts`) measure. Joint `j`'s world
//! transform is `G_j = G_parent · T(offset_j · height) · R_j`
//! ([`crate::animation`]); the rest pose has every world rotation the
//! identity, so a point `v` bound rigidly to joint `j` in the rest pose is at
//! `p_j + Q_j (v − rest_j)`.

use crate::animation::Track;
use crate::mocap::Clip;
use crate::skeleton::Skeleton;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// World positions and rotations of every joint, every frame.
#[derive(Debug, Clone)]
pub struct WorldMotion {
    /// Frames per second.
    pub fps: f64,
    /// `positions[k][j]`: joint `j` at frame `k`, metres.
    pub positions: Vec<Vec<Vector3<f64>>>,
    /// `rotations[k][j]`: joint `j`'s world rotation at frame `k`.
    pub rotations: Vec<Vec<UnitQuaternion<f64>>>,
    /// `local[k][j]`: joint `j`'s rotation relative to its rest pose.
    pub local: Vec<Vec<UnitQuaternion<f64>>>,
}

impl WorldMotion {
    /// The world motion of `track` for `skeleton` scaled to `height`.
    pub fn of_track(track: &Track, skeleton: &Skeleton, height: f64, fps: f64) -> WorldMotion {
        let frames = track.root.len();
        let mut out = WorldMotion::empty(fps, frames);
        for k in 0..frames {
            let local: Vec<UnitQuaternion<f64>> = (0..skeleton.joints.len())
                .map(|j| {
                    let [x, y, z, w] = track.rotation(k, j);
                    UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z))
                })
                .collect();
            let mut pos: Vec<Vector3<f64>> = Vec::with_capacity(local.len());
            let mut rot: Vec<UnitQuaternion<f64>> = Vec::with_capacity(local.len());
            for (j, joint) in skeleton.joints.iter().enumerate() {
                match joint.parent {
                    None => {
                        pos.push(Vector3::from(track.root[k]));
                        rot.push(local[j]);
                    }
                    Some(p) => {
                        let offset = Vector3::from(joint.offset) * height;
                        pos.push(pos[p] + rot[p] * offset);
                        rot.push(rot[p] * local[j]);
                    }
                }
            }
            out.positions.push(pos);
            out.rotations.push(rot);
            out.local.push(local);
        }
        out
    }

    /// The world motion of a library clip, its positions scaled by `scale`
    /// (the character's height over the library's).
    pub fn of_clip(clip: &Clip, scale: f64) -> WorldMotion {
        let frames = clip.frames();
        let mut out = WorldMotion::empty(clip.fps(), frames);
        for f in 0..frames {
            let pose = clip.global_pose(f);
            out.positions
                .push(pose.positions.iter().map(|p| p * scale).collect());
            out.rotations.push(pose.rotations);
            out.local.push(
                (0..clip.joint_count())
                    .map(|j| clip.rotation(f, j))
                    .collect(),
            );
        }
        out
    }

    fn empty(fps: f64, frames: usize) -> WorldMotion {
        WorldMotion {
            fps,
            positions: Vec::with_capacity(frames),
            rotations: Vec::with_capacity(frames),
            local: Vec::with_capacity(frames),
        }
    }

    /// Number of frames.
    pub fn frames(&self) -> usize {
        self.positions.len()
    }

    /// Seconds of frame `k`.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 / self.fps
    }
}

/// The horizontal (x, z) distance between two points.
pub fn horizontal(a: Vector3<f64>, b: Vector3<f64>) -> f64 {
    (a.x - b.x).hypot(a.z - b.z)
}

/// The `p`-quantile (0 to 1) of `values` (NaN when empty), nearest rank.
pub fn quantile(values: &[f64], p: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * p).round() as usize]
}
