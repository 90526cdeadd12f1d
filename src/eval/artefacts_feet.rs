//! Feet on the floor: the plants of each toe and how far a planted toe
//! slides, and how deep the body's lowest vertex goes into the floor.

use super::artefacts_motion::{horizontal, quantile, WorldMotion};
use crate::emit::body::Body;
use nalgebra::Vector3;
use serde::Serialize;
use std::ops::Range;

pub use crate::synth::plants::{PLANT_FRAMES, PLANT_HEIGHT, PLANT_SPEED};

/// One plant: a run of frames where a toe is low and slow.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Plant {
    /// 0 left, 1 right.
    pub side: usize,
    /// First frame and one past the last.
    pub frames: (usize, usize),
    /// When it starts, seconds.
    pub start: f64,
    /// How far the toe travels horizontally while planted, cm.
    pub slide_cm: f64,
}

/// The floor of a motion's toes: the 2nd percentile of both toes' heights
/// over all frames (the motion judged on its own heights, a few frames deep
/// in the floor not moving it).
pub fn toe_floor(motion: &WorldMotion, toes: [usize; 2]) -> f64 {
    let heights: Vec<f64> = motion
        .positions
        .iter()
        .flat_map(|p| toes.map(|t| p[t].y))
        .collect();
    quantile(&heights, 0.02)
}

/// Every plant of the toes `toes` in `motion` over its floor `floor`, by
/// the synthesis's own rule ([`crate::synth::plants::plants`]), in order of
/// their first frames.
pub fn plants(motion: &WorldMotion, toes: [usize; 2], floor: f64) -> Vec<Plant> {
    let mut out = Vec::new();
    for (side, &toe) in toes.iter().enumerate() {
        let at: Vec<Vector3<f64>> = motion.positions.iter().map(|p| p[toe]).collect();
        for (start, last) in crate::synth::plants::plants(&at, floor, motion.fps) {
            let slide: f64 = (start + 1..=last)
                .map(|f| horizontal(at[f], at[f - 1]))
                .sum();
            out.push(Plant {
                side,
                frames: (start, last + 1),
                start: motion.time(start),
                slide_cm: slide * 100.0,
            });
        }
    }
    out.sort_by_key(|p| p.frames.0);
    out
}

/// The deepest the body goes below the floor at y = 0.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Penetration {
    /// How deep its lowest vertex goes, cm (0 when it never does).
    pub depth_cm: f64,
    /// When, seconds.
    pub time: Option<f64>,
    /// The joint that vertex follows.
    pub joint: Option<usize>,
}

/// Deepest the body's lowest vertex goes below the floor at y = 0 over
/// `frames`. Each vertex follows its one joint rigidly from the rest pose.
pub fn penetration(
    motion: &WorldMotion,
    body: &Body,
    rest: &[[f64; 3]],
    frames: Range<usize>,
) -> Penetration {
    let mut worst = Penetration::default();
    let offsets = crate::synth::floor::vertex_offsets(body, rest);
    for k in frames {
        let (lowest, joint) = offsets
            .iter()
            .map(|&(j, d)| ((motion.positions[k][j] + motion.rotations[k][j] * d).y, j))
            .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a });
        let depth = (-lowest * 100.0).max(0.0);
        if depth > worst.depth_cm {
            worst = Penetration {
                depth_cm: depth,
                time: Some(motion.time(k)),
                joint: Some(joint),
            };
        }
    }
    worst
}
