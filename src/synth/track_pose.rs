//! One frame of a built track as a pose to edit: local rotations with the
//! world positions and rotations recomputed from them, and the two-bone IK
//! that moves a limb's end (the final passes of [`super::hinges`],
//! [`super::foot_lock`] and [`super::floor`] work on it).

use crate::animation::Track;
use crate::skeleton::Skeleton;
use nalgebra::{Quaternion, Unit, UnitQuaternion, Vector3};

/// One frame of a track: local rotations, and world positions and
/// rotations recomputed from them.
pub struct Pose<'a> {
    skeleton: &'a Skeleton,
    height: f64,
    /// The root's position, m.
    pub root: Vector3<f64>,
    /// Local rotations relative to the rest pose.
    pub local: Vec<UnitQuaternion<f64>>,
    /// World rotations.
    pub world: Vec<UnitQuaternion<f64>>,
    /// World positions, m.
    pub positions: Vec<Vector3<f64>>,
}

impl<'a> Pose<'a> {
    /// Frame `k` of `track` on `skeleton` at `height` metres.
    pub fn of(track: &Track, skeleton: &'a Skeleton, height: f64, k: usize) -> Pose<'a> {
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
    pub fn forward(&mut self) {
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
    pub fn set_world(&mut self, j: usize, g: UnitQuaternion<f64>) {
        let parent = self.skeleton.joints[j]
            .parent
            .map_or(UnitQuaternion::identity(), |p| self.world[p]);
        self.local[j] = parent.inverse() * g;
        self.forward();
    }

    /// Writes the local rotations and the root back into frame `k`.
    pub fn write(&self, track: &mut Track, k: usize) {
        for (j, q) in self.local.iter().enumerate() {
            let q = q.into_inner();
            track.rotations[k * track.joints + j] = [q.i, q.j, q.k, q.w];
        }
        track.root[k] = self.root.into();
    }

    /// Moves the end (`end`, child of `mid`, child of `top`) of a two-bone
    /// limb towards `target` while it keeps its world rotation: the middle
    /// joint bends or unbends in the limb's own plane (so a knee keeps the
    /// side it bends to) and the top joint turns the limb onto the target
    /// (the law of cosines; Holden's analytic two-bone IK). A target out of
    /// reach leaves the limb straightened towards it.
    pub fn reach(&mut self, top: usize, mid: usize, end: usize, target: Vector3<f64>) {
        let (a, b, c) = (
            self.positions[top],
            self.positions[mid],
            self.positions[end],
        );
        let end_world = self.world[end];
        let (lab, lbc) = ((b - a).norm(), (c - b).norm());
        if lab < 1e-9 || lbc < 1e-9 {
            return;
        }
        let eps = 1e-4 * (lab + lbc);
        let lat = (target - a)
            .norm()
            .clamp((lab - lbc).abs() + eps, lab + lbc - eps);
        let angle = |u: Vector3<f64>, v: Vector3<f64>| {
            u.normalize().dot(&v.normalize()).clamp(-1.0, 1.0).acos()
        };
        // The bend's axis: the limb's plane, or (straight) the one it had.
        let Some(axis) = Unit::try_new((c - a).cross(&(b - a)), 1e-12) else {
            return;
        };
        let now_a = angle(c - a, b - a);
        let now_b = angle(a - b, c - b);
        let want_a = ((lbc * lbc - lab * lab - lat * lat) / (-2.0 * lab * lat))
            .clamp(-1.0, 1.0)
            .acos();
        let want_b = ((lat * lat - lab * lab - lbc * lbc) / (-2.0 * lab * lbc))
            .clamp(-1.0, 1.0)
            .acos();
        let bend_top = UnitQuaternion::from_axis_angle(&axis, want_a - now_a);
        let bend_mid = UnitQuaternion::from_axis_angle(&axis, want_b - now_b);
        self.set_world(mid, bend_mid * self.world[mid]);
        self.set_world(top, bend_top * self.world[top]);
        let reached = self.positions[end] - self.positions[top];
        if let Some(turn) = UnitQuaternion::rotation_between(&reached, &(target - a)) {
            self.set_world(top, turn * self.world[top]);
        }
        self.set_world(end, end_world);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn standing(sk: &Skeleton) -> Track {
        let n = sk.joints.len();
        let mut rotations = vec![[0.0, 0.0, 0.0, 1.0]; n];
        let shin = sk.joint("shin.l").unwrap();
        let bent = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.4).into_inner();
        rotations[shin] = [bent.i, bent.j, bent.k, bent.w];
        Track {
            character: 0,
            joints: n,
            root: vec![[0.0, 0.9, 0.0]],
            rotations,
        }
    }

    #[test]
    fn a_foot_reaches_its_target_keeping_its_turn_and_the_knee_its_side() {
        let sk = crate::stdlib::humanoid();
        let track = standing(sk);
        let (thigh, shin, foot) = (
            sk.joint("thigh.l").unwrap(),
            sk.joint("shin.l").unwrap(),
            sk.joint("foot.l").unwrap(),
        );
        let mut pose = Pose::of(&track, sk, 1.7, 0);
        let before = pose.world[foot];
        let knee_before = crate::synth::hinges::euler_xyz(&pose.local[shin])[0];
        let target = pose.positions[foot] + Vector3::new(0.04, 0.02, 0.06);
        pose.reach(thigh, shin, foot, target);
        assert!((pose.positions[foot] - target).norm() < 1e-6);
        assert!(pose.world[foot].angle_to(&before) < 1e-9);
        let knee_after = crate::synth::hinges::euler_xyz(&pose.local[shin])[0];
        assert!(
            knee_after * knee_before > 0.0,
            "{knee_before} -> {knee_after}"
        );
    }

    #[test]
    fn a_target_out_of_reach_straightens_the_leg_towards_it() {
        let sk = crate::stdlib::humanoid();
        let track = standing(sk);
        let (thigh, shin, foot) = (
            sk.joint("thigh.l").unwrap(),
            sk.joint("shin.l").unwrap(),
            sk.joint("foot.l").unwrap(),
        );
        let mut pose = Pose::of(&track, sk, 1.7, 0);
        let hip = pose.positions[thigh];
        let target = hip + Vector3::new(0.0, -5.0, 0.0);
        pose.reach(thigh, shin, foot, target);
        let leg = pose.positions[foot] - hip;
        assert!(leg.normalize().dot(&-Vector3::y()) > 0.999);
        assert!(leg.norm() < 5.0);
    }
}
