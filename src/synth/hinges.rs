//! Knees and elbows bend one way: a last pass over the synthesised motion
//! that unfolds every hinge bent backwards past straight into the same bend
//! the natural way, keeping the hand or foot where it was and as it was
//! turned (the limb's plane is mirrored about the line from its root to its
//! end); and toes that bend up where their tips would go into the floor.

use super::track_pose::Pose;
use crate::animation::{Animation, Track};
use crate::board::Board;
use crate::skeleton::Skeleton;
use nalgebra::{UnitQuaternion, Vector3};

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
/// `forearm.*` with a limit that has its straight end at zero (the widest
/// such range is the bending axis).
pub fn hinges(skeleton: &Skeleton) -> Vec<Hinge> {
    skeleton
        .joints
        .iter()
        .enumerate()
        .filter(|(_, j)| j.name.starts_with("shin.") || j.name.starts_with("forearm."))
        .filter_map(|(i, j)| {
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

/// X-Y-Z Euler angles (radians) of a rotation `R = Rx(a) · Ry(b) · Rz(c)`,
/// the convention of the skeleton's joint limits.
pub fn euler_xyz(q: &UnitQuaternion<f64>) -> [f64; 3] {
    let m = q.to_rotation_matrix();
    let m = m.matrix();
    let b = m[(0, 2)].clamp(-1.0, 1.0).asin();
    let a = (-m[(1, 2)]).atan2(m[(2, 2)]);
    let c = (-m[(0, 1)]).atan2(m[(0, 0)]);
    [a, b, c]
}

/// The final passes over every track of `animation`, each on its
/// character's skeleton in `board`: waiting characters held near their
/// place ([`super::waiting`]), planted feet locked ([`super::foot_lock`]),
/// backward hinges unfolded and toe tips lifted out of the floor (y = 0),
/// and the body raised onto its soles ([`super::floor`]). Hinges, toes and
/// floor are done once before the feet are locked too, so that the plants
/// are found at the height the feet will stand at.
pub fn respect_hinges_and_floor(animation: &mut Animation, board: &Board) {
    let fps = animation.fps as f64;
    for track in &mut animation.tracks {
        if let Some(character) = board.cast.get(track.character) {
            let (skeleton, height) = (&character.skeleton, character.height);
            if track.joints != skeleton.joints.len() {
                continue;
            }
            super::waiting::hold_waiting(track, board);
            respect_track(track, skeleton, height);
            super::floor::stand_on_floor(track, skeleton, height, fps);
            let floor = toe_floor(track, skeleton, height);
            let keys: Vec<usize> = board
                .panels
                .iter()
                .filter(|p| p.figures.iter().any(|f| f.character == track.character))
                .map(|p| p.start_frame as usize)
                .collect();
            super::foot_lock::lock_feet(track, skeleton, height, fps, floor, &keys);
            respect_track(track, skeleton, height);
            super::floor::stand_on_floor(track, skeleton, height, fps);
        }
    }
}

/// Where a track's toes meet its floor: the 2nd percentile of both toe
/// joints' heights over every frame, m (0 without toes).
fn toe_floor(track: &Track, skeleton: &Skeleton, height: f64) -> f64 {
    let toes: Vec<usize> = ["toe.l", "toe.r"]
        .iter()
        .filter_map(|n| skeleton.joint(n))
        .collect();
    let mut heights: Vec<f64> = (0..track.root.len())
        .flat_map(|k| {
            let pose = Pose::of(track, skeleton, height, k);
            toes.iter()
                .map(|&t| pose.positions[t].y)
                .collect::<Vec<_>>()
        })
        .collect();
    if heights.is_empty() {
        return 0.0;
    }
    crate::stats::quantile(&mut heights, 0.02)
}

/// [`respect_hinges_and_floor`] for one track on `skeleton` at `height`.
pub fn respect_track(track: &mut Track, skeleton: &Skeleton, height: f64) {
    if track.joints != skeleton.joints.len() {
        return;
    }
    let hinges = hinges(skeleton);
    let toes: Vec<(usize, usize)> = ["toe.l", "toe.r"]
        .iter()
        .filter_map(|n| {
            let toe = skeleton.joint(n)?;
            Some((toe, skeleton.children(toe).next()?))
        })
        .collect();
    for k in 0..track.root.len() {
        let mut pose = Pose::of(track, skeleton, height, k);
        for h in &hinges {
            unfold(&mut pose, skeleton, h);
        }
        for &(toe, tip) in &toes {
            lift_toe(&mut pose, toe, tip);
        }
        pose.write(track, k);
    }
}

/// Mirrors hinge `h` bent backwards into the same bend forwards, then turns
/// the limb's root joint so that the limb's end is where it was, and gives
/// the end its old world rotation.
fn unfold(pose: &mut Pose<'_>, skeleton: &Skeleton, h: &Hinge) {
    let mut angles = euler_xyz(&pose.local[h.joint]);
    if angles[h.axis] * h.sign >= 0.0 {
        return;
    }
    let Some(root) = skeleton.joints[h.joint].parent else {
        return;
    };
    let Some(end) = skeleton.children(h.joint).next() else {
        return;
    };
    let (end_at, end_world) = (pose.positions[end], pose.world[end]);
    angles[h.axis] = -angles[h.axis];
    pose.local[h.joint] = crate::synth::keyframes::euler_xyz(angles);
    pose.forward();
    let from = pose.positions[end] - pose.positions[root];
    let to = end_at - pose.positions[root];
    if let Some(turn) = UnitQuaternion::rotation_between(&from, &to) {
        pose.set_world(root, turn * pose.world[root]);
    }
    pose.set_world(end, end_world);
}

/// Bends the toe up about its joint when its tip is below the floor: until
/// the tip is on the floor, or level with the toe joint when that is in
/// the floor itself (a toe never bends up past level).
fn lift_toe(pose: &mut Pose<'_>, toe: usize, tip: usize) {
    let (t, e) = (pose.positions[toe], pose.positions[tip]);
    let level = t.y.min(0.0);
    if e.y >= level - 1e-4 {
        return;
    }
    let d = e - t;
    let length = d.norm();
    let Some(flat) = Vector3::new(d.x, 0.0, d.z).try_normalize(1e-9) else {
        return;
    };
    let rise = (level - t.y).clamp(-length, 0.0);
    let target = flat * (length * length - rise * rise).sqrt() + Vector3::y() * rise;
    if let Some(turn) = UnitQuaternion::rotation_between(&d, &target) {
        pose.set_world(toe, turn * pose.world[toe]);
    }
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

    #[test]
    fn a_knee_bent_backwards_bends_forwards_with_the_foot_kept() {
        let sk = crate::stdlib::humanoid();
        let n = sk.joints.len();
        let shin = sk.joint("shin.l").unwrap();
        let foot = sk.joint("foot.l").unwrap();
        let mut rotations = vec![[0.0, 0.0, 0.0, 1.0]; n];
        let back = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -0.5).into_inner();
        rotations[shin] = [back.i, back.j, back.k, back.w];
        let mut track = Track {
            character: 0,
            joints: n,
            root: vec![[0.0, 1.0, 0.0]],
            rotations,
        };
        let before = Pose::of(&track, sk, 1.7, 0);
        respect_track(&mut track, sk, 1.7);
        let after = Pose::of(&track, sk, 1.7, 0);
        let bend = euler_xyz(&after.local[shin])[0];
        assert!((bend - 0.5).abs() < 1e-6, "{bend}");
        assert!((after.positions[foot] - before.positions[foot]).norm() < 1e-6);
        assert!(after.world[foot].angle_to(&before.world[foot]) < 1e-6);
    }

    #[test]
    fn euler_angles_invert_the_limits_convention() {
        let angles = [0.3, -0.4, 0.5];
        let q = crate::synth::keyframes::euler_xyz(angles);
        let back = euler_xyz(&q);
        for (a, b) in angles.iter().zip(back) {
            assert!((a - b).abs() < 1e-9, "{angles:?} vs {back:?}");
        }
    }
}
