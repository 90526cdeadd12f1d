//! Joints past their limits: knees and elbows bent backwards past the
//! straight limb (hyperextension), and any joint rotated well beyond the
//! range its skeleton declares.

use super::artefacts_motion::WorldMotion;
use crate::skeleton::Skeleton;
use crate::synth::hinges::{euler_xyz, hinges};
use serde::Serialize;
use std::ops::Range;

/// How far (radians) a hinge may pass its straight end before a frame
/// counts as hyperextended: numerical noise of a straight limb.
pub const HINGE_TOLERANCE: f64 = 1.0_f64 * std::f64::consts::PI / 180.0;
/// How far (radians) any other joint may pass a declared limit before the
/// frame counts: the limits are a lifting prior, not a hard law of motion.
pub const LIMIT_TOLERANCE: f64 = 10.0_f64 * std::f64::consts::PI / 180.0;

/// The worst case of a measure over a span of frames.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Worst {
    /// Frames where it happened.
    pub frames: usize,
    /// The worst amount, degrees.
    pub worst_deg: f64,
    /// The joint where it was worst.
    pub joint: Option<String>,
    /// When it was worst, seconds.
    pub time: Option<f64>,
}

impl Worst {
    fn note(&mut self, amount_deg: f64, joint: &str, time: f64) {
        if self.joint.is_none() || amount_deg > self.worst_deg {
            self.worst_deg = amount_deg;
            self.joint = Some(joint.to_string());
            self.time = Some(time);
        }
    }
}

/// Hyperextension of knees and elbows over `frames`: the frames where some
/// hinge bends backwards past its straight end by more than
/// [`HINGE_TOLERANCE`], and the worst backward angle.
pub fn hyperextension(motion: &WorldMotion, skeleton: &Skeleton, frames: Range<usize>) -> Worst {
    let hinges = hinges(skeleton);
    let mut worst = Worst::default();
    for k in frames {
        let mut bad = false;
        for h in &hinges {
            let angle = euler_xyz(&motion.local[k][h.joint])[h.axis] * h.sign;
            if angle < -HINGE_TOLERANCE {
                bad = true;
                worst.note(
                    -angle.to_degrees(),
                    &skeleton.joints[h.joint].name,
                    motion.time(k),
                );
            }
        }
        worst.frames += usize::from(bad);
    }
    worst
}

/// Other joint-limit violations over `frames`: frames where a joint with
/// declared limits (not the root, not a hinge's bending axis, which
/// [`hyperextension`] measures) passes one by more than
/// [`LIMIT_TOLERANCE`]; the worst excess beyond the limit.
pub fn limit_violations(motion: &WorldMotion, skeleton: &Skeleton, frames: Range<usize>) -> Worst {
    let hinges = hinges(skeleton);
    let mut worst = Worst::default();
    let limited: Vec<usize> = (0..skeleton.joints.len())
        .filter(|&j| skeleton.joints[j].parent.is_some())
        .filter(|&j| skeleton.joints[j].limits.iter().any(|(lo, hi)| hi > lo))
        .collect();
    for k in frames {
        let mut bad = false;
        for &j in &limited {
            let angles = euler_xyz(&motion.local[k][j]);
            for (axis, (&a, &(lo, hi))) in angles.iter().zip(&skeleton.joints[j].limits).enumerate()
            {
                if hinges.iter().any(|h| h.joint == j && h.axis == axis) {
                    continue;
                }
                let excess = (lo - a).max(a - hi);
                if excess > LIMIT_TOLERANCE {
                    bad = true;
                    worst.note(
                        excess.to_degrees(),
                        &skeleton.joints[j].name,
                        motion.time(k),
                    );
                }
            }
        }
        worst.frames += usize::from(bad);
    }
    worst
}
