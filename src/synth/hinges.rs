//! Knees and elbows bend one way: a last pass over the synthesised motion
//! that unfolds every hinge bent backwards past straight into the same bend
//! the natural way, keeping the hand or foot where it was and as it was
//! turned (the limb's plane is mirrored about the line from its root to its
//! end); and toes that bend up where their tips would go into the floor.

use crate::animation::{Animation, Track};
use crate::board::Board;
use crate::skeleton::Skeleton;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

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

/// Unfolds the backward hinges and lifts the toe tips out of the floor
/// (y = 0) of every track of `animation`, each on its character's skeleton
/// in `board`.
pub fn respect_hinges_and_floor(animation: &mut Animation, board: &Board) {
    for track in &mut animation.tracks {
        if let Some(character) = board.cast.get(track.character) {
            respect_track(track, &character.skeleton, character.height);
        }
    }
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

/// One frame of a track: local rotations, and world positions and
/// rotations recomputed from them.
struct Pose<'a> {
    skeleton: &'a Skeleton,
    height: f64,
    root: Vector3<f64>,
    local: Vec<UnitQuaternion<f64>>,
    world: Vec<UnitQuaternion<f64>>,
    positions: Vec<Vector3<f64>>,
}

impl<'a> Pose<'a> {
    fn of(track: &Track, skeleton: &'a Skeleton, height: f64, k: usize) -> Pose<'a> {
        let local = (0..skeleton.joints.len())
            .map(|j| {
                let [x, y, z, w] = track.rotation(k, j);
                UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z))
            })
            .collect();
        let mut pose = Pose {
            skeleton,
            height,
            root: Vector3::from(track.root[k]),
            local,
            world: Vec::new(),
            positions: Vec::new(),
        };
        pose.forward();
        pose
    }

    /// Recomputes the world rotations and positions.
    fn forward(&mut self) {
        self.world.clear();
        self.positions.clear();
        for (j, joint) in self.skeleton.joints.iter().enumerate() {
            match joint.parent {
                None => {
                    self.world.push(self.local[j]);
                    self.positions.push(self.root);
                }
                Some(p) => {
                    let offset = Vector3::from(joint.offset) * self.height;
                    self.positions
                        .push(self.positions[p] + self.world[p] * offset);
                    self.world.push(self.world[p] * self.local[j]);
                }
            }
        }
    }

    /// Sets joint `j`'s world rotation to `g` (its children's locals kept).
    fn set_world(&mut self, j: usize, g: UnitQuaternion<f64>) {
        let parent = self.skeleton.joints[j]
            .parent
            .map_or(UnitQuaternion::identity(), |p| self.world[p]);
        self.local[j] = parent.inverse() * g;
        self.forward();
    }

    fn write(&self, track: &mut Track, k: usize) {
        for (j, q) in self.local.iter().enumerate() {
            let q = q.into_inner();
            track.rotations[k * track.joints + j] = [q.i, q.j, q.k, q.w];
        }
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
