//! Motions on the spot: idling, waving, bowing, reaching and conducting.
//! The feet stay planted (leg IK); arms move by placing the hands (arm IK).

use super::body::{ease, mix, rx, ry, Body};
use super::standing::{arms_down, stand_on};
use crate::skeleton::Skeleton;
use nalgebra::Vector3;
use std::f64::consts::{PI, TAU};

/// A standing body with relaxed knees and hanging arms, the pelvis moved by
/// `shift` over planted feet.
fn standing<'s>(skeleton: &'s Skeleton, height: f64, shift: Vector3<f64>) -> Body<'s> {
    let mut b = Body::rest(skeleton, height);
    b.root += shift + Vector3::new(0.0, -0.01, 0.0);
    arms_down(&mut b, 0.0);
    stand_on(&mut b, [(0.0, 0.0), (0.0, 0.0)], Vector3::zeros());
    b
}

/// `seconds` of frames at `fps`, each made by `pose(t)` with `t` in [0, 1].
fn frames<'s>(seconds: f64, fps: f64, pose: impl Fn(f64) -> Body<'s>) -> Vec<Body<'s>> {
    let n = (seconds * fps).round().max(2.0) as usize;
    (0..n).map(|k| pose(k as f64 / (n - 1) as f64)).collect()
}

/// A rise from 0 to 1, a hold, and a fall back, over [0, 1].
fn envelope(t: f64, rise: f64, fall: f64) -> f64 {
    ease(t / rise) * (1.0 - ease((t - (1.0 - fall)) / fall))
}

/// Standing still and breathing, the weight shifting from foot to foot.
pub fn idle(skeleton: &Skeleton, height: f64, fps: f64) -> Vec<Body<'_>> {
    let seconds = 4.0;
    frames(seconds, fps, |t| {
        let s = t * seconds;
        let sway = 0.015 * (TAU * s / 4.0).sin();
        let mut b = standing(skeleton, height, Vector3::new(sway, 0.0, 0.0));
        b.turn("chest", rx(1.2 * (TAU * s / 3.3).sin()));
        b.turn("head", ry(6.0 * (TAU * s / 4.0 + 1.0).sin()));
        stand_on(&mut b, [(0.0, 0.0), (0.0, 0.0)], Vector3::zeros());
        b
    })
}

/// A wave of the right hand above the shoulder.
pub fn wave(skeleton: &Skeleton, height: f64, fps: f64) -> Vec<Body<'_>> {
    let seconds = 3.0;
    frames(seconds, fps, |t| {
        let mut b = standing(skeleton, height, Vector3::zeros());
        let up = envelope(t, 0.25, 0.25);
        let shoulder = b.position("upper_arm.r");
        let down = b.position("hand.r");
        let wag = 0.09 * (TAU * 1.8 * t * seconds).sin() * up;
        let raised = shoulder + Vector3::new(-0.22 + wag, 0.32, 0.12);
        let target = down.lerp(&raised, up);
        b.reach(
            "upper_arm.r",
            "forearm.r",
            "hand.r",
            target,
            Vector3::new(-0.5, -1.0, -0.2),
        );
        b.turn("head", ry(-10.0 * up));
        b
    })
}

/// A bow from the waist, arms hanging, the pelvis easing back for balance.
pub fn bow(skeleton: &Skeleton, height: f64, fps: f64) -> Vec<Body<'_>> {
    frames(2.5, fps, |t| {
        let e = envelope(t, 0.3, 0.35);
        let mut b = standing(skeleton, height, Vector3::new(0.0, -0.01 * e, -0.06 * e));
        b.set("spine", rx(35.0 * e));
        b.set("chest", rx(12.0 * e));
        b.set("neck", rx(8.0 * e));
        // Arms hang straight down whatever the trunk does.
        for (side, x) in [("l", 0.12_f64), ("r", -0.12)] {
            b.set_global(
                &format!("upper_arm.{side}"),
                super::body::swing(
                    &Vector3::new(x.signum(), 0.0, 0.0),
                    &Vector3::new(x, -1.0, 0.05 * e),
                ),
            );
            b.set(&format!("forearm.{side}"), ry(-x.signum() * 8.0));
        }
        stand_on(&mut b, [(0.0, 0.0), (0.0, 0.0)], Vector3::zeros());
        b
    })
}

/// A reach of the right hand to a point in front at chest height, and back.
pub fn reach(skeleton: &Skeleton, height: f64, fps: f64) -> Vec<Body<'_>> {
    frames(2.5, fps, |t| {
        let e = envelope(t, 0.4, 0.35);
        let mut b = standing(skeleton, height, Vector3::new(0.0, 0.0, 0.03 * e));
        b.set("spine", rx(10.0 * e));
        let rest_hand = b.position("hand.r");
        let target = Vector3::new(-0.15, 0.75 * height, 0.55);
        b.reach(
            "upper_arm.r",
            "forearm.r",
            "hand.r",
            rest_hand.lerp(&target, e),
            Vector3::new(-1.0, -0.6, 0.0),
        );
        stand_on(&mut b, [(0.0, 0.0), (0.0, 0.0)], Vector3::zeros());
        b
    })
}

/// The beat points of a conducting pattern in the plane in front of the
/// conductor (x towards the conductor's left, y up, metres), one per beat:
/// the ictus where the beat falls.
fn pattern(beats: usize) -> Vec<[f64; 2]> {
    match beats {
        2 => vec![[0.0, -0.22], [0.04, 0.12]],
        3 => vec![[0.0, -0.22], [-0.22, -0.12], [0.05, 0.12]],
        _ => vec![[0.0, -0.22], [0.2, -0.14], [-0.24, -0.14], [0.04, 0.1]],
    }
}

/// A uniform Catmull-Rom point on the closed loop through `p` at `u` in [0, n).
fn loop_point(p: &[[f64; 2]], u: f64) -> [f64; 2] {
    let n = p.len() as isize;
    let i = u.floor() as isize;
    let f = u - i as f64;
    let at = |k: isize| p[k.rem_euclid(n) as usize];
    let (p0, p1, p2, p3) = (at(i - 1), at(i), at(i + 1), at(i + 2));
    let mut out = [0.0; 2];
    for d in 0..2 {
        out[d] = 0.5
            * (2.0 * p1[d]
                + (-p0[d] + p2[d]) * f
                + (2.0 * p0[d] - 5.0 * p1[d] + 4.0 * p2[d] - p3[d]) * f * f
                + (-p0[d] + 3.0 * p1[d] - 3.0 * p2[d] + p3[d]) * f * f * f);
    }
    out
}

/// Conducting `bars` bars of a `beats`-beat pattern at `bpm` with the right
/// hand; the left hand marks the downbeats; the body follows a little.
pub fn conduct(
    skeleton: &Skeleton,
    height: f64,
    beats: usize,
    bpm: f64,
    bars: usize,
    fps: f64,
) -> Vec<Body<'_>> {
    let points = pattern(beats);
    let seconds = bars as f64 * beats as f64 * 60.0 / bpm;
    frames(seconds, fps, |t| {
        let beat = t * (bars * beats) as f64;
        // The hand lingers at each ictus and moves fast between them.
        let within = beat.fract();
        let u = beat.floor() + ease(within) * 0.85 + 0.15 * within;
        let p = loop_point(&points, u);
        let start = envelope(t, 0.08, 0.08);
        let mut b = standing(
            skeleton,
            height,
            Vector3::new(0.0, -0.01 * (TAU * beat).cos().abs(), 0.0),
        );
        // The trunk first: the hands are placed relative to where it is.
        b.turn("chest", ry(mix(0.0, -6.0 * p[0] / 0.24, start)));
        b.turn("head", rx(-4.0 * start));
        let chest = b.position("chest");
        let centre = chest + Vector3::new(-0.12, 0.12, 0.38);
        let rest_hand = b.position("hand.r");
        let target = centre + Vector3::new(p[0], p[1], 0.04 * (PI * within).sin());
        b.reach(
            "upper_arm.r",
            "forearm.r",
            "hand.r",
            rest_hand.lerp(&target, start),
            Vector3::new(-1.0, -0.8, 0.0),
        );
        let down = (1.0 - (beat.fract() * PI).sin())
            * if (beat as usize).is_multiple_of(beats) {
                1.0
            } else {
                0.3
            };
        let left = chest + Vector3::new(0.22, 0.05 + 0.05 * down, 0.3);
        let rest_left = b.position("hand.l");
        b.reach(
            "upper_arm.l",
            "forearm.l",
            "hand.l",
            rest_left.lerp(&left, start),
            Vector3::new(1.0, -0.8, 0.0),
        );
        b
    })
}
