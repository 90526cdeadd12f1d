//! The stdlib's default motion library, authored procedurally: walks in
//! several styles, a run, idling, turns, gestures, a jump, sitting and
//! standing, conducting patterns and ballet elements, all on the stdlib
//! humanoid with its feet planted where they bear weight.
//!
//! These motions are synthetic: good enough that storyboards look like
//! people on a fresh clone, no substitute for captured motion. They are
//! written to `stdlib/motions/` as BVH by [`write_library`]; the test
//! `stdlib_motions` checks that the committed files are what this code makes.

mod ballet;
mod body;
mod gait;
mod gestures;
mod standing;
mod whole_body;

pub use body::Body;

use crate::mocap::clip::Clip;
use crate::mocap::rig::rig;
use crate::skeleton::Skeleton;
use std::path::Path;

/// Frame rate of the authored clips.
pub const FPS: f64 = 30.0;
/// Height of the humanoid the clips are authored on, metres.
pub const HEIGHT: f64 = 1.7;

/// One authored clip with its labels.
pub struct Motion {
    /// What it is, e.g. `walk` (the label an action verb looks for).
    pub content: &'static str,
    /// How it is done, e.g. `tired`.
    pub style: &'static str,
    pub clip: Clip,
}

impl Motion {
    /// The file name: `ekonte_{content}_{style}_001.bvh`, so the labels
    /// can be read back from it.
    pub fn file_name(&self) -> String {
        format!("ekonte_{}_{}_001.bvh", self.content, self.style)
    }
}

/// Every motion of the default library, in a fixed order.
pub fn library(humanoid: &Skeleton) -> Vec<Motion> {
    use gait::Gait;
    let h = HEIGHT;
    let f = FPS;
    let mut out = Vec::new();
    let mut add = |content, style, frames: Vec<Body>| {
        out.push(Motion {
            content,
            style,
            clip: to_clip(humanoid, &frames),
        })
    };
    add(
        "walk",
        "normal",
        gait::locomotion(humanoid, h, &Gait::WALK, 4.0, f),
    );
    add(
        "walk",
        "tired",
        gait::locomotion(humanoid, h, &Gait::TIRED, 4.0, f),
    );
    add(
        "walk",
        "proud",
        gait::locomotion(humanoid, h, &Gait::PROUD, 4.0, f),
    );
    add(
        "walk",
        "energetic",
        gait::locomotion(humanoid, h, &Gait::ENERGETIC, 4.0, f),
    );
    add(
        "run",
        "normal",
        gait::locomotion(humanoid, h, &Gait::RUN, 5.0, f),
    );
    add("idle", "normal", gestures::idle(humanoid, h, f));
    add("turn", "left", gait::turn_on_the_spot(humanoid, h, 90.0, f));
    add(
        "turn",
        "right",
        gait::turn_on_the_spot(humanoid, h, -90.0, f),
    );
    add(
        "turn",
        "around",
        gait::turn_on_the_spot(humanoid, h, 180.0, f),
    );
    add("wave", "normal", gestures::wave(humanoid, h, f));
    add("bow", "normal", gestures::bow(humanoid, h, f));
    add("reach", "normal", gestures::reach(humanoid, h, f));
    add("jump", "normal", whole_body::jump(humanoid, h, f));
    add("sit", "normal", whole_body::sit(humanoid, h, f, true));
    add("stand", "normal", whole_body::sit(humanoid, h, f, false));
    add(
        "conduct",
        "two-four",
        gestures::conduct(humanoid, h, 2, 90.0, 4, f),
    );
    add(
        "conduct",
        "three-four",
        gestures::conduct(humanoid, h, 3, 90.0, 4, f),
    );
    add(
        "conduct",
        "four-four",
        gestures::conduct(humanoid, h, 4, 90.0, 4, f),
    );
    add("plie", "classical", ballet::plie(humanoid, h, f));
    add("releve", "classical", ballet::releve(humanoid, h, f));
    add("arabesque", "classical", ballet::arabesque(humanoid, h, f));
    add("pirouette", "classical", ballet::pirouette(humanoid, h, f));
    out
}

/// Frames of an authored motion as a clip of the humanoid's BVH rig.
pub fn to_clip(humanoid: &Skeleton, frames: &[Body]) -> Clip {
    let r = rig(humanoid, HEIGHT);
    let mut clip = Clip::rest(r.skeleton.clone(), 1.0 / FPS, frames.len());
    let n = clip.joint_count();
    for (k, body) in frames.iter().enumerate() {
        clip.root_translation[k] = body.root;
        for (i, q) in body.local.iter().enumerate() {
            if let Some(c) = r.clip_index[i] {
                clip.rotations[k * n + c] = *q;
            }
        }
    }
    clip
}

/// Writes every motion to `dir` as BVH.
pub fn write_library(humanoid: &Skeleton, dir: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    for m in library(humanoid) {
        let text = crate::mocap::bvh_write::write_bvh(&m.clip);
        crate::disk::write_file(&dir.join(m.file_name()), text.as_bytes())?;
    }
    Ok(())
}
