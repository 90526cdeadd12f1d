//! BVH output: a character's track as a [`Clip`] on the skeleton's BVH rig
//! (joints without children become End Sites), written by the mocap stage's
//! writer. Lengths are in metres, as everywhere in ekonte.

use crate::animation::Track;
use crate::board::Character;
use crate::mocap::{rig, write_bvh, Clip};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// The clip of `track` for `character`, at `fps` frames per second.
pub fn clip(character: &Character, track: &Track, fps: u32) -> Clip {
    let rig = rig(&character.skeleton, character.height);
    let n = rig.skeleton.joints.len();
    let frames = track.root.len();
    let mut rotations = vec![UnitQuaternion::identity(); frames * n];
    for k in 0..frames {
        for (j, ci) in rig.clip_index.iter().enumerate() {
            if let Some(ci) = ci {
                let [x, y, z, w] = track.rotation(k, j);
                rotations[k * n + ci] =
                    UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
            }
        }
    }
    Clip {
        skeleton: rig.skeleton,
        frame_time: 1.0 / f64::from(fps.max(1)),
        root_translation: track.root.iter().map(|&p| Vector3::from(p)).collect(),
        rotations,
        translations: None,
    }
}

/// The BVH text of `track` for `character`.
pub fn bvh(character: &Character, track: &Track, fps: u32) -> String {
    write_bvh(&clip(character, track, fps))
}
