//! Ballet elements for the paper's first experiment: plié, relevé,
//! arabesque and pirouette, from first position (heels together, feet
//! turned out).

use super::body::{ease, mix, rx, ry, rz, Body};
use super::standing::{place_foot, rest_ankle};
use crate::skeleton::Skeleton;
use nalgebra::Vector3;

/// How far each foot is turned out, degrees.
const TURNOUT: f64 = 55.0;

/// Arms in second position: open to the sides, a little forward, rounded.
fn second_position(b: &mut Body) {
    b.set("upper_arm.l", ry(-18.0) * rz(-25.0));
    b.set("upper_arm.r", ry(18.0) * rz(25.0));
    b.set("forearm.l", ry(-20.0));
    b.set("forearm.r", ry(20.0));
}

/// Arms in first position: rounded in front of the stomach.
fn first_position(b: &mut Body) {
    b.set("upper_arm.l", ry(-55.0) * rz(-45.0));
    b.set("upper_arm.r", ry(55.0) * rz(45.0));
    b.set("forearm.l", ry(-55.0));
    b.set("forearm.r", ry(55.0));
}

/// Both feet in first position, heels `apart` metres from the centre line,
/// pointed down by `point` degrees (a relevé), turned with the body by `yaw`.
fn first_feet(b: &mut Body, apart: f64, rise: f64, point: f64, yaw: f64) {
    for (side, sign) in [("l", 1.0), ("r", -1.0)] {
        let mut ankle = rest_ankle(b, side);
        ankle.x = sign * apart;
        ankle.y += rise;
        let ankle = ry(yaw) * ankle;
        place_foot(b, side, ankle, yaw + sign * TURNOUT, point);
    }
}

/// How far the ankle rises when the foot points down by `point` degrees
/// with the ball of the foot on the floor.
fn rise_for(skeleton: &Skeleton, height: f64, point: f64) -> f64 {
    let toe = skeleton.joints[skeleton.joint("toe.l").expect("the humanoid has toes")].offset;
    let ball = height * toe[2].hypot(toe[1]);
    let rest_angle = (-toe[1]).atan2(toe[2]);
    ball * ((rest_angle + point.to_radians()).sin() - rest_angle.sin())
}

fn frames<'s>(seconds: f64, fps: f64, pose: impl Fn(f64) -> Body<'s>) -> Vec<Body<'s>> {
    let n = (seconds * fps).round().max(2.0) as usize;
    (0..n)
        .map(|k| pose(k as f64 / (n - 1) as f64 * seconds))
        .collect()
}

/// Two demi-pliés in first position, arms in second.
pub fn plie(skeleton: &Skeleton, height: f64, fps: f64) -> Vec<Body<'_>> {
    frames(4.0, fps, |s| {
        let depth = 0.1 * (0.5 - 0.5 * (std::f64::consts::TAU * s / 2.0).cos());
        let mut b = Body::rest(skeleton, height);
        b.root.y -= 0.01 + depth;
        second_position(&mut b);
        first_feet(&mut b, 0.03, 0.0, 0.0, 0.0);
        b
    })
}

/// A rise onto the balls of the feet and down again, arms in second.
pub fn releve(skeleton: &Skeleton, height: f64, fps: f64) -> Vec<Body<'_>> {
    frames(3.0, fps, |s| {
        let up = ease(s / 0.8) * (1.0 - ease((s - 2.0) / 0.8));
        // Heels rise while the balls of the feet stay on the floor.
        let point = 45.0 * up;
        let rise = rise_for(skeleton, height, point);
        let mut b = Body::rest(skeleton, height);
        b.root.y += rise - 0.01;
        second_position(&mut b);
        first_feet(&mut b, 0.03, rise, point, 0.0);
        for side in ["l", "r"] {
            b.set(&format!("toe.{side}"), rx(-point));
        }
        b
    })
}

/// An arabesque on the left leg: the right leg lifted behind, the trunk
/// tipping forward to balance, the left arm reaching forward.
pub fn arabesque(skeleton: &Skeleton, height: f64, fps: f64) -> Vec<Body<'_>> {
    // Where the lifted ankle ends up, so the leg can travel there above the floor.
    let top = arabesque_pose(skeleton, height, 1.0).position("foot.r");
    frames(3.5, fps, |s| {
        let e = ease(s / 1.2) * (1.0 - ease((s - 2.5) / 1.0));
        let mut b = arabesque_pose(skeleton, height, e);
        let start = rest_ankle(&b, "r");
        let path =
            start.lerp(&top, e) + Vector3::new(0.0, 0.12 * (std::f64::consts::PI * e).sin(), 0.0);
        b.reach(
            "thigh.r",
            "shin.r",
            "foot.r",
            path,
            Vector3::new(0.0, -0.3, -1.0),
        );
        b.set_global("foot.r", ry(-25.0 * e) * rx(45.0 * e));
        b
    })
}

/// The arabesque `e` of the way in (0 standing, 1 the full position).
fn arabesque_pose(skeleton: &Skeleton, height: f64, e: f64) -> Body<'_> {
    {
        let mut b = Body::rest(skeleton, height);
        let over = rest_ankle(&b, "l");
        b.root.x = mix(0.0, over.x, e);
        b.root.y -= 0.01 + 0.02 * e;
        b.local[0] = rx(30.0 * e) * ry(-10.0 * e);
        b.set("spine", rx(-18.0 * e));
        b.set("chest", rx(-8.0 * e));
        b.set("neck", rx(-12.0 * e));
        b.set("thigh.r", rx(30.0 * e) * ry(-25.0 * e));
        b.set("foot.r", rx(45.0 * e));
        b.set("toe.r", rx(15.0 * e));
        b.set(
            "upper_arm.l",
            rx(-70.0 * e) * ry(-60.0 * e) * rz(-70.0 * (1.0 - e)),
        );
        b.set(
            "upper_arm.r",
            ry(25.0 * e) * rz(78.0 * (1.0 - e) + 10.0 * e),
        );
        b.set("forearm.l", ry(-10.0));
        b.set("forearm.r", ry(15.0));
        place_foot(&mut b, "l", over, TURNOUT * 0.6 * e, 0.0);
        b
    }
}

/// A single pirouette en dehors: plié, rise onto the left foot with the right
/// in passé, one turn, and down into first position.
pub fn pirouette(skeleton: &Skeleton, height: f64, fps: f64) -> Vec<Body<'_>> {
    frames(3.0, fps, |s| {
        let plie = 0.08 * ease(s / 0.6) * (1.0 - ease((s - 0.6) / 0.2))
            + 0.06 * ease((s - 2.0) / 0.3) * (1.0 - ease((s - 2.4) / 0.5));
        let up = ease((s - 0.65) / 0.2) * (1.0 - ease((s - 1.85) / 0.2));
        let spin = 360.0 * ease((s - 0.85) / 1.0);
        let mut b = Body::rest(skeleton, height);
        let over = rest_ankle(&b, "l");
        let point = 45.0 * up;
        let rise = rise_for(skeleton, height, point);
        b.root.x = mix(0.0, over.x, up);
        b.root.y += rise - plie - 0.01;
        b.local[0] = ry(spin);
        first_position(&mut b);
        // Passé: the right toes at the left knee, the knee open to the side.
        b.set("thigh.r", ry(-45.0 * up) * rx(-75.0 * up));
        b.set("shin.r", rx(120.0 * up));
        b.set("foot.r", rx(40.0 * up));
        let support = ry(spin) * (over - Vector3::new(b.root.x, 0.0, 0.0))
            + Vector3::new(b.root.x, rise, 0.0);
        let support = Vector3::new(support.x, over.y + rise, support.z);
        place_foot(&mut b, "l", support, spin + TURNOUT * (1.0 - up), point);
        b.set("toe.l", rx(-point));
        // The working foot travels from the floor to the passé above it.
        let (passe, passe_rot) = {
            let (pos, rots) = b.globals();
            let i = b.index("foot.r");
            (pos[i], rots[i])
        };
        let mut floor = rest_ankle(&b, "r");
        floor.x = -0.03;
        let floor = ry(spin) * floor;
        let target = floor.lerp(&passe, up)
            + Vector3::new(0.0, 0.05 * (std::f64::consts::PI * up).sin(), 0.0);
        b.reach(
            "thigh.r",
            "shin.r",
            "foot.r",
            target,
            ry(spin - 45.0) * Vector3::new(0.0, 0.0, 1.0),
        );
        let flat = ry(spin - TURNOUT);
        b.set_global("foot.r", flat.slerp(&passe_rot, up));
        b
    })
}
