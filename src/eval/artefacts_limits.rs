//! Joints past their limits: knees and elbows bent backwards past the
//! straight limb (hyperextension), and any joint rotated well beyond the
//! range its skeleton declares.

use super::artefacts_motion::{euler_xyz, WorldMotion};
use crate::skeleton::Skeleton;
use serde::Serialize;
use std::ops::Range;

/// How far (radians) a hinge may pass its straight end before a frame
/// counts as hyperextended: numerical noise of a straight limb.
pub const HINGE_TOLERANCE: f64 = 1.0_f64 * std::f64::consts::PI / 180.0;
/// How far (radians) any other joint may pass a declared limit before the
/// frame counts: the limits are a lifting prior, not a hard law of motion.
pub const LIMIT_TOLERANCE: f64 = 10.0_f64 * std::f64::consts::PI / 180.0;

/// A hinge joint: the joint whose rotation about one axis bends the limb,
/// and which sign of that rotation bends it the natural way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hinge {
    /// The joint index.
    pub joint: usize,
    /// The axis (0 X, 1 Y, 2 Z) it bends about.
    pub axis: usize,
    /// +1 when the limb bends with positive angles, −1 with negative.
    pub sign: f64,
}

/// The knees and elbows of `skeleton`: joints named `shin.*` or
/// `forearm.*` whose limit on one axis has its straight end at zero.
pub fn hinges(skeleton: &Skeleton) -> Vec<Hinge> {
    skeleton
        .joints
        .iter()
        .enumerate()
        .filter(|(_, j)| j.name.starts_with("shin.") || j.name.starts_with("forearm."))
        .filter_map(|(i, j)| {
            // The bending axis: the widest range with one end at zero.
            let (axis, sign, _) = j
                .limits
                .iter()
                .enumerate()
                .filter_map(|(axis, &(lo, hi))| {
                    if lo.abs() < 1e-9 && hi > 0.0 {
                        Some((axis, 1.0, hi))
                    } else if hi.abs() < 1e-9 && lo < 0.0 {
                        Some((axis, -1.0, -lo))
                    } else {
                        None
                    }
                })
                .max_by(|a, b| a.2.total_cmp(&b.2))?;
            Some(Hinge {
                joint: i,
                axis,
                sign,
            })
        })
        .collect()
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_humanoid_has_two_knees_and_two_elbows() {
        let sk = crate::stdlib::humanoid();
        let hinges = hinges(sk);
        let names: Vec<&str> = hinges
            .iter()
            .map(|h| sk.joints[h.joint].name.as_str())
            .collect();
        assert_eq!(names, ["forearm.l", "forearm.r", "shin.l", "shin.r"]);
        assert_eq!((hinges[0].axis, hinges[0].sign), (1, -1.0));
        assert_eq!((hinges[2].axis, hinges[2].sign), (0, 1.0));
    }
}
