//! Foot contacts: detected in the sample clips by toe height and speed, and
//! kept after synthesis by a two-bone leg IK that holds each planted toe
//! where it landed (brief, "Synthesis": keep feet planted).

use crate::mocap::{Clip, ClipSkeleton};
use nalgebra::{Unit, UnitQuaternion, Vector3};

/// Height above the clip's lowest toe under which a toe may be planted, m.
pub const CONTACT_HEIGHT: f64 = 0.025;
/// Fastest horizontal toe speed of a planted toe, m/s.
pub const CONTACT_SPEED: f64 = 0.3;
/// Frames over which a correction fades in and out around a contact.
const FADE: usize = 4;

/// The joints of one leg, hip to toe.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Leg {
    /// The thigh's joint (the hip).
    pub hip: usize,
    /// The shin's joint (the knee).
    pub knee: usize,
    /// The foot's joint (the ankle).
    pub ankle: usize,
    /// The toe joint.
    pub toe: usize,
}

/// Finds the left and right legs by their toe joints' names (Bandai Namco,
/// CMU or stdlib spellings), walking up three parents from each toe.
pub fn find_legs(skeleton: &ClipSkeleton) -> Option<[Leg; 2]> {
    let toe = |names: &[&str]| names.iter().find_map(|n| skeleton.joint(n));
    let leg = |t: usize| -> Option<Leg> {
        let ankle = skeleton.joints[t].parent?;
        let knee = skeleton.joints[ankle].parent?;
        let hip = skeleton.joints[knee].parent?;
        Some(Leg {
            hip,
            knee,
            ankle,
            toe: t,
        })
    };
    let l = toe(&["Toes_L", "LeftToe", "LeftToeBase", "toe.l"])?;
    let r = toe(&["Toes_R", "RightToe", "RightToeBase", "toe.r"])?;
    Some([leg(l)?, leg(r)?])
}

/// Per frame, whether each toe of `legs` is planted: within
/// [`CONTACT_HEIGHT`] of the clip's lowest toe and slower than
/// [`CONTACT_SPEED`] (a clip in metres).
pub fn detect(clip: &Clip, legs: &[Leg; 2]) -> Vec<[bool; 2]> {
    detect_above(clip, legs, f64::NAN, CONTACT_SPEED)
}

/// [`detect`] with the floor at `floor` (NaN: the clip's lowest toe) and
/// the fastest planted toe at `speed` m/s.
pub fn detect_above(clip: &Clip, legs: &[Leg; 2], floor: f64, speed: f64) -> Vec<[bool; 2]> {
    let top_speed = speed;
    let toes: Vec<[Vector3<f64>; 2]> = (0..clip.frames())
        .map(|f| {
            let p = clip.global_pose(f);
            [p.positions[legs[0].toe], p.positions[legs[1].toe]]
        })
        .collect();
    let lowest = toes
        .iter()
        .flat_map(|t| t.iter().map(|p| p.y))
        .fold(f64::INFINITY, f64::min);
    let lowest = if floor.is_nan() { lowest } else { floor };
    let fps = clip.fps();
    (0..toes.len())
        .map(|f| {
            let (a, b) = (f.saturating_sub(1), (f + 1).min(toes.len() - 1));
            let span = (b - a).max(1) as f64;
            [0, 1].map(|s| {
                let d = toes[b][s] - toes[a][s];
                let speed = (d.x * d.x + d.z * d.z).sqrt() * fps / span;
                toes[f][s].y < lowest + CONTACT_HEIGHT && speed < top_speed
            })
        })
        .collect()
}

/// Moves the leg of `clip` in frame `f` so that its ankle goes by
/// `shift` while the foot keeps its world rotation (two-bone IK in the
/// plane of the leg; Holden's analytic solution).
pub fn reach(clip: &mut Clip, f: usize, leg: &Leg, shift: Vector3<f64>) {
    let pose = clip.global_pose(f);
    let (a, b, c) = (
        pose.positions[leg.hip],
        pose.positions[leg.knee],
        pose.positions[leg.ankle],
    );
    let t = c + shift;
    let (lab, lcb) = ((b - a).norm(), (b - c).norm());
    let eps = 1e-4;
    let lat = (t - a).norm().clamp(eps, lab + lcb - eps);
    let angle = |u: Vector3<f64>, v: Vector3<f64>| {
        u.normalize().dot(&v.normalize()).clamp(-1.0, 1.0).acos()
    };
    let ac_ab_0 = angle(c - a, b - a);
    let ba_bc_0 = angle(a - b, c - b);
    let ac_at_0 = angle(c - a, t - a);
    let ac_ab_1 = ((lcb * lcb - lab * lab - lat * lat) / (-2.0 * lab * lat))
        .clamp(-1.0, 1.0)
        .acos();
    let ba_bc_1 = ((lat * lat - lab * lab - lcb * lcb) / (-2.0 * lab * lcb))
        .clamp(-1.0, 1.0)
        .acos();
    let (Some(axis0), Some(axis1)) = (
        Unit::try_new((c - a).cross(&(b - a)), 1e-12),
        Unit::try_new((c - a).cross(&(t - a)), 1e-12),
    ) else {
        return;
    };
    let (ga, gb) = (pose.rotations[leg.hip], pose.rotations[leg.knee]);
    let local = |g: &UnitQuaternion<f64>, axis: &Unit<Vector3<f64>>, angle: f64| {
        UnitQuaternion::from_axis_angle(
            &Unit::new_normalize(g.inverse() * axis.into_inner()),
            angle,
        )
    };
    let r0 = local(&ga, &axis0, ac_ab_1 - ac_ab_0);
    let r1 = local(&gb, &axis0, ba_bc_1 - ba_bc_0);
    let r2 = local(&ga, &axis1, ac_at_0);
    let n = clip.joint_count();
    let hip_local = clip.rotation(f, leg.hip) * r0 * r2;
    let knee_local = clip.rotation(f, leg.knee) * r1;
    let parent = ga * clip.rotation(f, leg.hip).inverse();
    let knee_global = parent * hip_local * knee_local;
    clip.rotations[f * n + leg.hip] = hip_local;
    clip.rotations[f * n + leg.knee] = knee_local;
    clip.rotations[f * n + leg.ankle] = knee_global.inverse() * pose.rotations[leg.ankle];
}

/// Holds every planted toe of `clip` still (horizontally) during its contact
/// runs between consecutive `keys`, fading the correction in and out; key
/// frames are never changed. `contacts` has one entry per frame of `clip`.
pub fn plant(clip: &mut Clip, legs: &[Leg; 2], contacts: &[[bool; 2]], keys: &[usize]) {
    for w in keys.windows(2) {
        let (a, b) = (w[0], w[1]);
        for (s, leg) in legs.iter().enumerate() {
            let toe = |clip: &Clip, f: usize| clip.global_pose(f).positions[leg.toe];
            let mut f = a;
            while f <= b {
                if !contacts.get(f).is_some_and(|c| c[s]) {
                    f += 1;
                    continue;
                }
                let start = f;
                while f < b && contacts.get(f + 1).is_some_and(|c| c[s]) {
                    f += 1;
                }
                let end = f;
                f += 1;
                // Anchor at a key the run touches (keys stay as given),
                // else where the toe landed.
                let (pa, pb) = (toe(clip, start), toe(clip, end));
                let anchor = |g: usize| -> Vector3<f64> {
                    match (start == a, end == b) {
                        (true, true) => {
                            pa.lerp(&pb, (g - start) as f64 / (end - start).max(1) as f64)
                        }
                        (true, false) => pa,
                        (false, true) => pb,
                        (false, false) => pa,
                    }
                };
                let anchors: Vec<Vector3<f64>> = (start..=end).map(anchor).collect();
                let shift = |clip: &Clip, g: usize, p: &Vector3<f64>| {
                    let d = p - toe(clip, g);
                    Vector3::new(d.x, 0.0, d.z)
                };
                let first = shift(clip, start, &anchors[0]);
                let last = shift(clip, end, &anchors[anchors.len() - 1]);
                for (i, g) in (start..=end).enumerate() {
                    if g != a && g != b {
                        let d = shift(clip, g, &anchors[i]);
                        reach(clip, g, leg, d);
                    }
                }
                for k in 1..=FADE {
                    let wgt = 1.0 - k as f64 / (FADE + 1) as f64;
                    if start > a + k {
                        reach(clip, start - k, leg, first * wgt);
                    }
                    if end + k < b {
                        reach(clip, end + k, leg, last * wgt);
                    }
                }
            }
        }
    }
}
