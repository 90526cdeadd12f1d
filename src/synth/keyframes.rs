//! The fallback synthesis: key-pose interpolation, used until the
//! example-based method (ICA feature space, sample clips) lands.
//!
//! What it does, and no more:
//!
//! - **Stage**: each character starts a panel where the Board's stage puts it
//!   and moves linearly to where the panel's `walks`/`runs`/`jumps to`
//!   action leaves it, arriving at the panel's end. Its facing turns along
//!   the shorter way with an ease in and out: over the whole panel for
//!   `turns`, over the first [`TURN_SECONDS`] otherwise. Between panels (and
//!   after the last) it holds still.
//! - **Body**: a named pose (`aki pose bow`) is a key reached at its panel's
//!   start; joints the pose does not name are at rest, as the stdlib poses
//!   say. Consecutive keys are joined by an eased slerp of every joint; the
//!   first key is approached from the relaxed standing pose over
//!   [`LEAD_SECONDS`] before it; the last key is held. A character without
//!   keys stands relaxed (the stdlib `stand` pose: arms down).
//! - **Floor**: every frame the pelvis height is set so that the lowest joint
//!   is as high as in the rest pose (the feet stay on the floor when the
//!   character bows or sits).
//!
//! What it does not do: drawn and sketched figures are not keys (that needs
//! the lift stage), verbs other than moving and turning do not move the
//! body, and walking is a glide without steps.

use crate::animation::{Animation, Track};
use crate::board::{ActionTarget, Board, FigureSource, Panel, StagePose, Verb};
use crate::skeleton::Skeleton;
use nalgebra::{UnitQuaternion, Vector3};
use std::f64::consts::PI;

/// How long a character takes to turn to a new heading when the panel is
/// not a `turns` action, in seconds.
pub const TURN_SECONDS: f64 = 0.5;

/// How long before its panel the first pose key starts to be approached, in
/// seconds.
pub const LEAD_SECONDS: f64 = 0.5;

/// The relaxed standing pose (the stdlib `stand`): joint name and X, Y, Z
/// Euler angles in degrees.
const RELAXED: [(&str, [f64; 3]); 4] = [
    ("upper_arm.l", [0.0, 0.0, -75.0]),
    ("upper_arm.r", [0.0, 0.0, 75.0]),
    ("forearm.l", [0.0, -10.0, 0.0]),
    ("forearm.r", [0.0, 10.0, 0.0]),
];

/// The key-pose interpolation of `board`, `board.frames` frames long.
///
/// The caller bounds the size (see [`super::synthesize`]).
pub fn interpolate(board: &Board) -> Animation {
    let frames = board.frames as usize;
    let tracks = (0..board.cast.len())
        .map(|c| track(board, c, frames))
        .collect();
    Animation {
        fps: board.fps,
        frames,
        tracks,
        camera: Vec::new(),
    }
}

/// The rotation of X-Y-Z Euler angles (radians) as a named pose gives them:
/// `R = Rx(a) · Ry(b) · Rz(c)`, the order of the joint's rotation channels.
pub fn euler_xyz(angles: [f64; 3]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), angles[0])
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), angles[1])
        * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angles[2])
}

/// A body pose: one local rotation per joint.
type Pose = Vec<UnitQuaternion<f64>>;

pub(crate) fn track(board: &Board, c: usize, frames: usize) -> Track {
    let character = &board.cast[c];
    let skeleton = &character.skeleton;
    let n = skeleton.joints.len();
    let relaxed = relaxed_pose(skeleton);
    let keys = pose_keys(board, c, n);
    let lead = (LEAD_SECONDS * board.fps as f64).round() as usize;
    let rest_lowest = skeleton
        .rest_positions(character.height)
        .iter()
        .map(|p| p[1])
        .fold(f64::INFINITY, f64::min);
    let mut root = Vec::with_capacity(frames);
    let mut rotations = Vec::with_capacity(frames * n);
    let mut pose = relaxed.clone();
    for k in 0..frames {
        body_pose(&keys, &relaxed, lead, k, &mut pose);
        let (position, facing) = stage_at(board, c, k);
        let heading = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), facing);
        for (j, joint) in skeleton.joints.iter().enumerate() {
            if joint.parent.is_none() {
                pose[j] = heading * pose[j];
            }
        }
        let lowest = lowest_joint(skeleton, character.height, &pose);
        root.push([position[0], rest_lowest - lowest, position[1]]);
        rotations.extend(pose.iter().map(|q| {
            let q = q.quaternion();
            [q.i, q.j, q.k, q.w]
        }));
    }
    Track {
        character: c,
        joints: n,
        root,
        rotations,
    }
}

/// The relaxed standing pose for `skeleton` (joints it lacks stay at rest).
pub(crate) fn relaxed_pose(skeleton: &Skeleton) -> Pose {
    let mut pose = vec![UnitQuaternion::identity(); skeleton.joints.len()];
    for (name, degrees) in RELAXED {
        if let Some(j) = skeleton.joint(name) {
            pose[j] = euler_xyz(degrees.map(f64::to_radians));
        }
    }
    pose
}

/// The named-pose keys of character `c`: frame and full pose, by frame, one
/// per frame (a later pose in the same panel wins).
fn pose_keys(board: &Board, c: usize, n: usize) -> Vec<(usize, Pose)> {
    let mut keys: Vec<(usize, Pose)> = Vec::new();
    for panel in &board.panels {
        for figure in panel.figures.iter().filter(|f| f.character == c) {
            let FigureSource::Pose { joints, .. } = &figure.source else {
                continue;
            };
            let mut pose = vec![UnitQuaternion::identity(); n];
            for r in joints.iter().filter(|r| r.joint < n) {
                pose[r.joint] = euler_xyz(r.angles);
            }
            let frame = panel.start_frame as usize;
            match keys.last_mut() {
                Some(last) if last.0 == frame => last.1 = pose,
                _ => keys.push((frame, pose)),
            }
        }
    }
    keys.sort_by_key(|k| k.0);
    keys
}

/// Writes the body pose of frame `k` into `out`.
fn body_pose(keys: &[(usize, Pose)], relaxed: &Pose, lead: usize, k: usize, out: &mut Pose) {
    let next = keys.partition_point(|(f, _)| *f <= k);
    let (from, to, u) = match (next.checked_sub(1).map(|i| &keys[i]), keys.get(next)) {
        (None, None) => (relaxed, relaxed, 0.0),
        (Some((_, a)), None) => (a, a, 0.0),
        (None, Some((f, b))) => {
            let lead = lead.min(*f).max(1);
            let u = 1.0 - (f - k) as f64 / lead as f64;
            (relaxed, b, u.max(0.0))
        }
        (Some((fa, a)), Some((fb, b))) => (a, b, (k - fa) as f64 / (fb - fa) as f64),
    };
    let u = smoothstep(u);
    for (o, (a, b)) in out.iter_mut().zip(from.iter().zip(to)) {
        *o = slerp(a, b, u);
    }
}

/// Where character `c` stands at frame `k`: floor position (x, z) and facing.
fn stage_at(board: &Board, c: usize, k: usize) -> ([f64; 2], f64) {
    let k = k as u64;
    let p = board.panels.partition_point(|p| p.start_frame <= k);
    let Some(panel) = p.checked_sub(1).map(|i| &board.panels[i]) else {
        return board
            .panels
            .first()
            .and_then(|p| stage_of(p, c))
            .map_or(([0.0, 0.0], 0.0), |s| (s.position, s.facing));
    };
    let Some(start) = stage_of(panel, c) else {
        return ([0.0, 0.0], 0.0);
    };
    let (end, turns) = end_of(panel, start);
    let length = panel.end - panel.start;
    let t = (k as f64 / board.fps as f64).clamp(panel.start, panel.end) - panel.start;
    let u = if length > 0.0 { t / length } else { 1.0 };
    let turn_time = if turns {
        length
    } else {
        TURN_SECONDS.min(length)
    };
    let v = if turn_time > 0.0 {
        smoothstep((t / turn_time).min(1.0))
    } else {
        1.0
    };
    let position = [
        start.position[0] + (end.position[0] - start.position[0]) * u,
        start.position[1] + (end.position[1] - start.position[1]) * u,
    ];
    let facing = start.facing + wrap_angle(end.facing - start.facing) * v;
    (position, facing)
}

pub(crate) fn stage_of(panel: &Panel, c: usize) -> Option<&StagePose> {
    panel.stage.iter().find(|s| s.character == c)
}

/// Where the panel's actions leave a character that starts at `start`, and
/// whether one of them is a `turns`.
pub(crate) fn end_of(panel: &Panel, start: &StagePose) -> (StagePose, bool) {
    let c = start.character;
    let mut end = start.clone();
    let mut turns = false;
    for a in panel.actions.iter().filter(|a| a.character == c) {
        turns |= a.verb == Verb::Turns;
        match (a.verb, &a.target) {
            (Verb::Walks | Verb::Runs | Verb::Jumps, Some(ActionTarget::Point { position })) => {
                end.facing = heading_to(end.position, *position, end.facing);
                end.position = *position;
            }
            (
                Verb::Walks | Verb::Runs | Verb::Turns,
                Some(ActionTarget::Character { character }),
            ) => {
                if let Some(other) = stage_of(panel, *character) {
                    end.facing = heading_to(end.position, other.position, end.facing);
                }
            }
            (Verb::Turns, Some(ActionTarget::Point { position })) => {
                end.facing = heading_to(end.position, *position, end.facing);
            }
            (_, Some(ActionTarget::Heading { facing })) => end.facing = *facing,
            _ => {}
        }
    }
    (end, turns)
}

/// The heading from one floor point towards another, as [`StagePose::facing`]
/// measures it (or `fallback` when they coincide).
fn heading_to(from: [f64; 2], to: [f64; 2], fallback: f64) -> f64 {
    let (dx, dz) = (to[0] - from[0], to[1] - from[1]);
    if dx.hypot(dz) < 1e-6 {
        fallback
    } else {
        dx.atan2(dz)
    }
}

/// An angle in (-π, π].
pub(crate) fn wrap_angle(a: f64) -> f64 {
    let x = a.rem_euclid(2.0 * PI);
    if x > PI {
        x - 2.0 * PI
    } else {
        x
    }
}

fn smoothstep(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * (3.0 - 2.0 * u)
}

/// Slerp along the shorter arc.
fn slerp(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>, u: f64) -> UnitQuaternion<f64> {
    let b = if a.coords.dot(&b.coords) < 0.0 {
        UnitQuaternion::new_unchecked(-b.into_inner())
    } else {
        *b
    };
    a.try_slerp(&b, u, 1e-9).unwrap_or(b)
}

/// The height of the lowest joint relative to the root for a pose.
fn lowest_joint(skeleton: &Skeleton, height: f64, pose: &Pose) -> f64 {
    let mut world: Vec<(Vector3<f64>, UnitQuaternion<f64>)> = Vec::with_capacity(pose.len());
    let mut lowest = 0.0f64;
    for (j, joint) in skeleton.joints.iter().enumerate() {
        let (p, r) = match joint.parent {
            None => (Vector3::zeros(), pose[j]),
            Some(parent) => {
                let (pp, pr) = world[parent];
                (
                    pp + pr * (Vector3::from(joint.offset) * height),
                    pr * pose[j],
                )
            }
        };
        lowest = lowest.min(p.y);
        world.push((p, r));
    }
    lowest
}

#[cfg(test)]
mod tests {
    use super::*;

    fn board(text: &str) -> Board {
        let checked = crate::check::check_text(std::path::Path::new("t.ekonte"), text);
        checked.result.expect("checks").value
    }

    const WALK: &str = "fps 10\ncast {\n  a: humanoid(height: 1.7m)\n}\n\
        panel 1s {\n  a at (0m, 0m) facing front\n  a walks to (2m, 0m)\n}\n\
        panel 1s {\n  a pose bow\n}\n";

    #[test]
    fn walks_linearly_to_the_target_and_faces_it() {
        let b = board(WALK);
        let anim = interpolate(&b);
        assert_eq!(anim.frames, 20);
        let t = &anim.tracks[0];
        assert!((t.root[5][0] - 1.0).abs() < 1e-9, "{:?}", t.root[5]);
        assert!((t.root[10][0] - 2.0).abs() < 1e-9);
        assert!((t.root[19][0] - 2.0).abs() < 1e-9);
        // Facing +X after the turn: the root's +Z axis points along +X.
        let [x, y, z, w] = t.rotation(9, 0);
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        let fwd = q * Vector3::z();
        assert!((fwd - Vector3::x()).norm() < 1e-9, "{fwd:?}");
    }

    #[test]
    fn a_pose_key_is_reached_at_its_panel_start_and_keeps_feet_on_the_floor() {
        let b = board(WALK);
        let anim = interpolate(&b);
        let t = &anim.tracks[0];
        let sk = &b.cast[0].skeleton;
        let spine = sk.joint("spine").unwrap();
        let [x, y, z, w] = t.rotation(10, spine);
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        assert!((q.angle() - 35f64.to_radians()).abs() < 1e-9);
        // Before the lead, the relaxed pose: spine straight.
        let [x, y, z, w] = t.rotation(2, spine);
        assert!((w.abs() - 1.0).abs() < 1e-12 && x == 0.0 && y == 0.0 && z == 0.0);
        for k in [0, 7, 10, 15] {
            let lowest = t
                .world_positions(sk, b.cast[0].height, k)
                .iter()
                .map(|p| p[1])
                .fold(f64::INFINITY, f64::min);
            let rest = sk
                .rest_positions(b.cast[0].height)
                .iter()
                .map(|p| p[1])
                .fold(f64::INFINITY, f64::min);
            assert!(
                (lowest - rest).abs() < 1e-9,
                "frame {k}: {lowest} vs {rest}"
            );
        }
    }

    #[test]
    fn rotations_are_unit_and_the_result_is_deterministic() {
        let b = board(WALK);
        let a = interpolate(&b);
        assert_eq!(a, interpolate(&b));
        for q in &a.tracks[0].rotations {
            let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
            assert!((n - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn turns_are_eased_the_short_way() {
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert_eq!(smoothstep(0.5), 0.5);
        let text = "fps 10\ncast {\n  a: humanoid(height: 1.7m)\n}\n\
            panel 1s {\n  a at (0m, 0m) facing front\n  a turns left\n}\n";
        let b = board(text);
        let t = &interpolate(&b).tracks[0];
        let heading = |k: usize| {
            let [x, y, z, w] = t.rotation(k, 0);
            let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
            let f = q * Vector3::z();
            f.x.atan2(f.z)
        };
        assert!(heading(0).abs() < 1e-12);
        assert!((heading(5) - PI / 4.0).abs() < 1e-9);
        assert!(heading(9) > heading(8));
    }
}
