//! Pops: a joint that moves farther in one frame than the motion library
//! itself moves that joint in all but 1 % of its frames.

use super::artefacts_motion::{quantile, WorldMotion};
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
