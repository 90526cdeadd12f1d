//! Locomotion: walks and runs from a parametric gait cycle, and turns on the
//! spot by stepping.
//!
//! A gait cycle starts at the left heel strike (phase 0); the right leg runs
//! half a cycle behind. Joint angles follow the textbook sagittal curves:
//! the hip extends through stance and flexes in swing, the knee flexes a
//! little at loading and a lot in swing, the ankle keeps the foot flat in
//! mid-stance and pushes off at the end of it. The pelvis is then placed by
//! [`plant_feet`] so a supporting foot never slides.

use super::body::{bump, ease, rx, ry, rz, Body};
use super::standing::{arms_down, stand_on};
use crate::skeleton::Skeleton;
use nalgebra::Vector3;
use std::f64::consts::{PI, TAU};

/// The parameters of a gait, angles in degrees.
#[derive(Debug, Clone, Copy)]
pub struct Gait {
    /// Seconds per cycle (two steps).
    pub period: f64,
    /// Share of the cycle a foot is on the ground.
    pub stance: f64,
    pub push_off: f64,
    pub arm_swing: f64,
    pub elbow: f64,
    /// Forward lean of the trunk.
    pub lean: f64,
    /// Head drop (positive looks down).
    pub head: f64,
    /// Pelvis yaw amplitude.
    pub pelvis_yaw: f64,
    /// Height of the flight phase, metres (0 for a walk).
    pub flight: f64,
    /// Length of one step (half a stride), metres.
    pub step: f64,
    /// Highest lift of the swinging foot, metres.
    pub clearance: f64,
    /// How far the pelvis is lowered so the legs reach the step, metres.
    pub crouch: f64,
    /// Amplitude of the pelvis bob, metres.
    pub bob: f64,
}

impl Gait {
    /// An ordinary walk.
    pub const WALK: Gait = Gait {
        period: 1.1,
        stance: 0.6,
        push_off: 18.0,
        arm_swing: 18.0,
        elbow: 12.0,
        lean: 3.0,
        head: 0.0,
        pelvis_yaw: 5.0,
        flight: 0.0,
        step: 0.55,
        clearance: 0.05,
        crouch: 0.035,
        bob: 0.012,
    };
    /// A tired walk: slower, shorter, bent forward, little arm swing.
    pub const TIRED: Gait = Gait {
        period: 1.35,
        push_off: 10.0,
        arm_swing: 7.0,
        elbow: 8.0,
        lean: 14.0,
        head: 18.0,
        pelvis_yaw: 3.0,
        step: 0.42,
        clearance: 0.03,
        crouch: 0.05,
        ..Gait::WALK
    };
    /// A proud walk: upright, long strides, chest out, wide arm swing.
    pub const PROUD: Gait = Gait {
        period: 1.05,
        arm_swing: 24.0,
        lean: -4.0,
        head: -8.0,
        pelvis_yaw: 7.0,
        step: 0.62,
        crouch: 0.045,
        ..Gait::WALK
    };
    /// An energetic walk: quick, bouncy, big swings.
    pub const ENERGETIC: Gait = Gait {
        period: 0.95,
        push_off: 24.0,
        arm_swing: 30.0,
        elbow: 30.0,
        step: 0.6,
        clearance: 0.07,
        crouch: 0.04,
        bob: 0.02,
        ..Gait::WALK
    };
    /// A run with a flight phase.
    pub const RUN: Gait = Gait {
        period: 0.72,
        stance: 0.38,
        push_off: 28.0,
        arm_swing: 32.0,
        elbow: 85.0,
        lean: 9.0,
        head: 0.0,
        pelvis_yaw: 7.0,
        flight: 0.05,
        step: 0.9,
        clearance: 0.18,
        crouch: 0.08,
        bob: 0.0,
    };
}

/// Where one foot is at a phase of its own cycle (0 = the ball touches
/// down): the ball's forward position in steps of the cycle's stride, its
/// height and the foot's pitch (degrees, positive lifts the heel).
///
/// In stance the ball stays where it touched down while the heel peels off
/// in the last third; in swing it travels one stride forward on an arc.
fn foot_path(g: &Gait, phase: f64) -> (f64, f64, f64) {
    let p = phase.rem_euclid(1.0);
    let cycle = (phase - p).round();
    if p < g.stance {
        let roll = ease((p / g.stance - 0.6) / 0.4);
        (cycle, 0.0, g.push_off * 1.6 * roll)
    } else {
        let u = (p - g.stance) / (1.0 - g.stance);
        let forward = cycle + ease(u);
        let clearance = g.clearance * (std::f64::consts::PI * u).sin();
        (
            forward,
            clearance,
            g.push_off * 1.6 * (1.0 - ease(u / 0.5)) - 8.0 * bump(u, 0.6, 0.2),
        )
    }
}

/// The pose of the gait at time `t`: feet on their paths, the pelvis moving
/// forward at the gait's speed, legs by IK, the upper body swinging.
fn gait_pose<'s>(skeleton: &'s Skeleton, height: f64, g: &Gait, t: f64) -> Body<'s> {
    let mut b = Body::rest(skeleton, height);
    let phase = t / g.period;
    let c = (TAU * phase).cos();
    let speed = 2.0 * g.step / g.period;
    // The pelvis dips at double support and rises at mid-stance (twice a cycle).
    b.root.z = speed * t;
    b.root.y -= g.crouch + g.bob * (2.0 * TAU * phase).cos();
    b.root.x = 0.015 * (TAU * phase).sin();
    if g.flight > 0.0 {
        let p = phase.rem_euclid(0.5);
        if p >= g.stance {
            b.root.y += g.flight * (PI * (p - g.stance) / (0.5 - g.stance)).sin();
        }
    }
    b.local[0] = ry(-g.pelvis_yaw * c) * rz(2.0 * (2.0 * TAU * phase).cos());
    b.set("spine", rx(g.lean * 0.6) * ry(g.pelvis_yaw * 0.6 * c));
    b.set("chest", rx(g.lean * 0.4) * ry(g.pelvis_yaw * 0.6 * c));
    b.set("neck", rx(g.head * 0.5 - g.lean * 0.5));
    b.set("head", rx(g.head * 0.5));
    arms_down(&mut b, 0.0);
    // Arms swing against the legs: the left arm is back when the left foot lands.
    b.turn("upper_arm.l", rx(g.arm_swing * c));
    b.turn("upper_arm.r", rx(-g.arm_swing * c));
    b.set("forearm.l", ry(-(g.elbow + 0.4 * g.arm_swing * (1.0 - c))));
    b.set("forearm.r", ry(g.elbow + 0.4 * g.arm_swing * (1.0 + c)));
    let rest = Body::rest(skeleton, height);
    for (side, shift) in [("l", 0.0), ("r", 0.5)] {
        let (strides, lift, pitch) = foot_path(g, phase + shift);
        // At the left foot's touch-down it is half a step ahead of the pelvis
        // and the right foot half a step behind.
        let first = if side == "l" { 0.5 } else { -0.5 } * g.step;
        let rest_ball = rest.position(&format!("toe.{side}"));
        let rest_ankle = rest.position(&format!("foot.{side}"));
        let centre = 0.5 * (rest_ball.z - rest_ankle.z);
        let ball = Vector3::new(
            rest_ball.x,
            rest_ball.y + lift,
            2.0 * g.step * strides + first + centre,
        );
        let turn = rx(pitch);
        let ankle = ball + turn * (rest_ankle - rest_ball);
        b.reach(
            &format!("thigh.{side}"),
            &format!("shin.{side}"),
            &format!("foot.{side}"),
            ankle,
            Vector3::new(0.0, 0.0, 1.0),
        );
        b.set_global(&format!("foot.{side}"), turn);
        // The toes stay flat on the floor while the heel is up.
        b.set(
            &format!("toe.{side}"),
            rx(-pitch.max(0.0) * (1.0 - lift / g.clearance.max(1e-9)).clamp(0.0, 1.0)),
        );
    }
    b
}

/// `cycles` gait cycles at `fps`, travelling forward (+Z); each foot stays
/// where it lands until it lifts off.
pub fn locomotion<'s>(
    skeleton: &'s Skeleton,
    height: f64,
    g: &Gait,
    cycles: f64,
    fps: f64,
) -> Vec<Body<'s>> {
    let frames = (g.period * cycles * fps).round() as usize;
    (0..frames)
        .map(|k| gait_pose(skeleton, height, g, k as f64 / fps))
        .collect()
}

/// A turn on the spot by `degrees` (positive to the character's left), in
/// two steps: the leading foot steps round, then the other joins it.
pub fn turn_on_the_spot<'s>(
    skeleton: &'s Skeleton,
    height: f64,
    degrees: f64,
    fps: f64,
) -> Vec<Body<'s>> {
    let seconds = 1.6;
    let frames = (seconds * fps).round() as usize;
    let lead = if degrees >= 0.0 { "l" } else { "r" };
    (0..frames)
        .map(|k| {
            let t = k as f64 / (frames - 1) as f64;
            let step = |from: f64| ((t - from) / 0.4).clamp(0.0, 1.0);
            let leading = (degrees * ease(step(0.1)), 0.06 * (PI * step(0.1)).sin());
            let joining = (degrees * ease(step(0.5)), 0.06 * (PI * step(0.5)).sin());
            let feet = if lead == "l" {
                [leading, joining]
            } else {
                [joining, leading]
            };
            let mut b = Body::rest(skeleton, height);
            b.local[0] = ry(0.5 * (feet[0].0 + feet[1].0));
            b.root.y -= 0.02;
            arms_down(&mut b, 0.0);
            stand_on(&mut b, feet, Vector3::zeros());
            b
        })
        .collect()
}
