//! Motions of the whole body on the spot: a jump, sitting down and standing up.

use super::body::{ease, mix, rx, Body};
use super::standing::{arms_down, stand_on};
use crate::skeleton::Skeleton;
use nalgebra::Vector3;

/// A vertical jump: crouch, take off with an arm swing, fly, land, recover.
pub fn jump(skeleton: &Skeleton, height: f64, fps: f64) -> Vec<Body<'_>> {
    let seconds = 2.2;
    let n = (seconds * fps).round() as usize;
    (0..n)
        .map(|k| {
            let s = k as f64 / fps;
            let crouch = 0.16 * ease(s / 0.5) * (1.0 - ease((s - 0.5) / 0.15))
                + 0.13 * ease((s - 1.05) / 0.15) * (1.0 - ease((s - 1.3) / 0.6));
            // Flight from 0.65 s to 1.05 s: a parabola 0.22 m high.
            let f = ((s - 0.65) / 0.4).clamp(0.0, 1.0);
            let flight = if s > 0.65 && s < 1.05 {
                0.22 * 4.0 * f * (1.0 - f)
            } else {
                0.0
            };
            let arms = mix(35.0, -150.0, ease((s - 0.45) / 0.25)) * (1.0 - ease((s - 1.05) / 0.5));
            let mut b = Body::rest(skeleton, height);
            b.root.y += flight - crouch - 0.01;
            b.root.z -= 0.3 * crouch;
            b.set("spine", rx(90.0 * crouch));
            b.set("neck", rx(-60.0 * crouch));
            arms_down(&mut b, 0.0);
            b.turn("upper_arm.l", rx(arms));
            b.turn("upper_arm.r", rx(arms));
            if flight > 0.0 {
                // In the air the legs hang, feet pointed, knees a little bent.
                for side in ["l", "r"] {
                    b.set(&format!("thigh.{side}"), rx(-12.0));
                    b.set(&format!("shin.{side}"), rx(20.0));
                    b.set(&format!("foot.{side}"), rx(35.0));
                }
                // The lowest toe is as high as the flight has carried the body.
                let lowest = b
                    .foot_points()
                    .iter()
                    .map(|p| p.y)
                    .fold(f64::INFINITY, f64::min);
                b.root.y += flight - lowest;
            } else {
                stand_on(&mut b, [(0.0, 0.0), (0.0, 0.0)], Vector3::zeros());
            }
            b
        })
        .collect()
}

/// Sitting down on a chair behind the character (`sit = true`), or the same
/// motion backwards: standing up from it.
pub fn sit(skeleton: &Skeleton, height: f64, fps: f64, sit: bool) -> Vec<Body<'_>> {
    let seconds = 2.4;
    let n = (seconds * fps).round() as usize;
    let standing = Body::rest(skeleton, height).root;
    let seated = Vector3::new(0.0, 0.29 * height, -0.24 * height);
    (0..n)
        .map(|k| {
            let t = k as f64 / (n - 1) as f64;
            let t = if sit { t } else { 1.0 - t };
            let e = ease(t);
            let mut b = Body::rest(skeleton, height);
            b.root = standing.lerp(&seated, e) + Vector3::new(0.0, -0.01, 0.0);
            // The trunk leans forward most half way down, to keep the weight over the feet.
            let lean = 40.0 * (std::f64::consts::PI * e).sin() + 8.0 * e;
            b.set("spine", rx(lean * 0.7));
            b.set("chest", rx(lean * 0.3));
            b.set("neck", rx(-lean * 0.4));
            arms_down(&mut b, 0.0);
            b.turn("upper_arm.l", rx(-35.0 * e));
            b.turn("upper_arm.r", rx(-35.0 * e));
            stand_on(&mut b, [(0.0, 0.0), (0.0, 0.0)], Vector3::zeros());
            b
        })
        .collect()
}
