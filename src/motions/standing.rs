//! Standing: arms hanging at the sides and feet placed on the floor by leg
//! inverse kinematics, the building blocks of every motion that does not
//! travel.

use super::body::{ry, rz, Body};
use nalgebra::Vector3;

/// Lowers both arms from the T-pose to hang at the sides, elbows softly bent;
/// `spread` (degrees) opens them sideways.
pub fn arms_down(b: &mut Body, spread: f64) {
    b.set("upper_arm.l", rz(-78.0 + spread));
    b.set("upper_arm.r", rz(78.0 - spread));
    b.set("forearm.l", ry(-10.0));
    b.set("forearm.r", ry(10.0));
}

/// Where a foot's ankle stands in the rest pose, metres.
pub fn rest_ankle(b: &Body, side: &str) -> Vector3<f64> {
    Body::rest(b.skeleton, b.height).position(&format!("foot.{side}"))
}

/// Places both feet flat on the floor by leg IK: each foot turned by its yaw
/// (degrees, about the stage origin) and lifted by its height (metres), the
/// whole stance moved by `shift`. Knees point over the toes.
pub fn stand_on(b: &mut Body, feet: [(f64, f64); 2], shift: Vector3<f64>) {
    for (side, (yaw, lift)) in ["l", "r"].into_iter().zip(feet) {
        let turn = ry(yaw);
        let ankle = turn * rest_ankle(b, side) + Vector3::new(0.0, lift, 0.0) + shift;
        place_foot(b, side, ankle, yaw, 0.0);
    }
}

/// Puts one foot's ankle at `ankle`, its toes pointing along the heading
/// `yaw` (degrees) and pitched down by `point` degrees.
pub fn place_foot(b: &mut Body, side: &str, ankle: Vector3<f64>, yaw: f64, point: f64) {
    let knee_forward = ry(yaw) * Vector3::new(0.0, 0.0, 1.0);
    b.reach(
        &format!("thigh.{side}"),
        &format!("shin.{side}"),
        &format!("foot.{side}"),
        ankle,
        knee_forward,
    );
    b.set_global(&format!("foot.{side}"), ry(yaw) * super::body::rx(point));
}
