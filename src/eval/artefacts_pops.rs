//! Pops: a joint that moves farther in one frame than the clips the motion
//! is made from move that joint in all but 1 % of their frames.
//!
//! The threshold of a panel comes from the clips its verbs play (a run's
//! from the run clips, a bow's from the bows; [`content_labels`]), never
//! below every clip's (where the character has no verb the in-betweener's
//! search draws on all of them, and a verb of one still clip would allow
//! no motion at all); a frame arriving at a panel's first frame, a
//! join, may move as fast as the clips of either side allow. Pooling every
//! clip for every panel let the slow clips (bows, idles) set the run's
//! threshold, so a run's swinging feet "popped" every stride.
//!
//! Travel is measured in the world, not against the root: a viewer sees
//! world motion, a pop of the whole body (the root jumping) is the worst
//! kind and root-relative travel would not see it, and with per-verb
//! thresholds the root's own speed is part of each verb's clips (a run's
//! feet travel fast in the world because the body does). The library is
//! resampled to the storyboard's frame rate, so a frame's travel compares
//! like with like.
//!
//! [`content_labels`]: crate::synth::storyboard::content_labels

use super::artefacts_motion::{quantile, WorldMotion};
use crate::board::Verb;
use crate::skeleton::Skeleton;
use serde::Serialize;
use std::collections::HashMap;
use std::ops::Range;

/// The quantile of the library's per-frame joint travel above which a
/// frame's travel is a pop.
pub const POP_QUANTILE: f64 = 0.99;

/// Per joint name, the [`POP_QUANTILE`] of the distance the joint travels
/// in one frame over every frame of `clips` (metres, at the clips' scale).
pub fn pop_thresholds(clips: &[WorldMotion], names: &[String]) -> HashMap<String, f64> {
    names
        .iter()
        .enumerate()
        .map(|(j, name)| {
            let steps: Vec<f64> = clips
                .iter()
                .flat_map(|c| {
                    (1..c.frames()).map(move |k| (c.positions[k][j] - c.positions[k - 1][j]).norm())
                })
                .collect();
            (name.clone(), quantile(&steps, POP_QUANTILE))
        })
        .filter(|(_, t)| t.is_finite())
        .collect()
}

/// Per verb (by its name, `runs`) whose content labels have clips in
/// `library`, the [`pop_thresholds`] of those clips (`clips[i]` is the world
/// motion of `labels[i]`'s clip).
pub fn verb_pop_thresholds(
    clips: &[WorldMotion],
    labels: &[Option<String>],
    names: &[String],
) -> HashMap<String, HashMap<String, f64>> {
    Verb::ALL
        .iter()
        .filter_map(|&(name, verb)| {
            let own = crate::synth::storyboard::content_labels(verb);
            let mine: Vec<WorldMotion> = clips
                .iter()
                .zip(labels)
                .filter(|(_, l)| l.as_deref().is_some_and(|l| own.contains(&l)))
                .map(|(c, _)| c.clone())
                .collect();
            (!mine.is_empty()).then(|| (name.to_string(), pop_thresholds(&mine, names)))
        })
        .collect()
}

/// Per joint, the larger of the thresholds in `maps` (a panel of several
/// verbs, a join between two panels); `fallback` where none has the joint.
pub fn widest(maps: &[&HashMap<String, f64>]) -> HashMap<String, f64> {
    let mut out: HashMap<String, f64> = HashMap::new();
    for map in maps {
        for (joint, &t) in map.iter() {
            let e = out.entry(joint.clone()).or_insert(t);
            *e = e.max(t);
        }
    }
    out
}

/// One pop: a frame whose travel of a joint exceeds its threshold.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pop {
    /// When, seconds (the frame the joint arrives at).
    pub time: f64,
    /// The joint that jumped farthest beyond its threshold in that frame.
    pub joint: String,
    /// How far it moved in the frame, cm.
    pub travel_cm: f64,
    /// Its threshold, cm.
    pub threshold_cm: f64,
}

/// The pops of `motion` arriving in `frames` (frame `k` against `k − 1`),
/// one per frame: the joint most over its threshold (`thresholds` scaled by
/// `scale`, the character's height over the library's).
pub fn pops(
    motion: &WorldMotion,
    skeleton: &Skeleton,
    thresholds: &HashMap<String, f64>,
    scale: f64,
    frames: Range<usize>,
) -> Vec<Pop> {
    let mut out = Vec::new();
    for k in frames.start.max(1)..frames.end {
        let mut worst: Option<(f64, Pop)> = None;
        for (j, joint) in skeleton.joints.iter().enumerate() {
            let Some(&t) = thresholds.get(&joint.name) else {
                continue;
            };
            let t = t * scale;
            let travel = (motion.positions[k][j] - motion.positions[k - 1][j]).norm();
            if travel > t && worst.as_ref().is_none_or(|(r, _)| travel / t > *r) {
                worst = Some((
                    travel / t,
                    Pop {
                        time: motion.time(k),
                        joint: joint.name.clone(),
                        travel_cm: travel * 100.0,
                        threshold_cm: t * 100.0,
                    },
                ));
            }
        }
        out.extend(worst.map(|(_, p)| p));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    /// One joint moving `step` m a frame along x for 100 frames.
    fn moving(step: f64) -> WorldMotion {
        WorldMotion {
            fps: 30.0,
            positions: (0..100)
                .map(|k| vec![Vector3::new(step * k as f64, 0.0, 0.0)])
                .collect(),
            rotations: vec![vec![UnitQuaternion::identity()]; 100],
            local: vec![vec![UnitQuaternion::identity()]; 100],
        }
    }

    #[test]
    fn a_verb_gets_the_thresholds_of_its_own_clips_and_a_join_the_wider_side() {
        let names = vec!["pelvis".to_string()];
        let clips = [moving(0.01), moving(0.01), moving(0.10)];
        let labels = [Some("bow".to_string()), None, Some("run".to_string())];
        let verbs = verb_pop_thresholds(&clips, &labels, &names);
        assert!((verbs["runs"]["pelvis"] - 0.10).abs() < 1e-9);
        assert!((verbs["bows"]["pelvis"] - 0.01).abs() < 1e-9);
        assert!(!verbs.contains_key("walks"), "no walk clips");
        let join = widest(&[&verbs["bows"], &verbs["runs"]]);
        assert!((join["pelvis"] - 0.10).abs() < 1e-9);
    }
}
