//! Staging for several characters (issue 14): the line of action between
//! two characters, the side of it a camera stands on, the angles that keep
//! to one side (`two-shot`, `over-the-shoulder X`, `reverse`) and the
//! warning W0431 when consecutive cuts cross the line.
//!
//! The line of action of a panel joins the two characters it is staged on:
//! the first two it frames (with the one whose shoulder is in the
//! foreground), or the only two of the cast. A camera's side of it is the
//! sign of the cross product of the line (from the character listed first
//! in the cast to the other) with the direction to the camera's eye on the
//! floor. The side established is that of the last panel staged on the
//! same line; before any, the audience's (+z).

use super::Checker;
use crate::animation::CameraFrame;
use crate::board::{Panel, StagePose};
use crate::diag::Diagnostic;

/// An eye nearer the line than this (metres) stands on it, on neither side.
pub const ON_THE_LINE: f64 = 0.25;

/// Where the foreground shoulder of an over-the-shoulder shot appears:
/// the centre of that character at this normalised horizontal position.
pub const SHOULDER_X: f64 = 0.8;
/// Where the partner of a reverse (clean single) is: out of frame.
pub const REVERSE_X: f64 = 1.7;
/// The least angle a reverse turns off the line, radians (30°): with the
/// preset lens the camera often stands between the two, the partner
/// behind it.
pub const REVERSE_TURN: f64 = std::f64::consts::PI / 6.0;
/// The least angle an over-the-shoulder camera turns off the line.
pub const SHOULDER_TURN: f64 = 0.05;
/// How far behind the foreground character an over-the-shoulder camera
/// stands at least, metres (the lens is lengthened to keep the shot size).
pub const BEHIND: f64 = 0.8;

/// The angles that are placed by the line of action, not by a fixed
/// azimuth.
pub const STAGED_ANGLES: [&str; 3] = ["two-shot", "over-the-shoulder", "reverse"];

/// The two characters (indices into the cast, in cast order) whose line
/// of action `panel` is staged on, if any.
pub fn line_of(panel: &Panel, cast: usize) -> Option<(usize, usize)> {
    let mut who: Vec<usize> = Vec::new();
    if let Some(f) = &panel.framing {
        for c in f.subjects.iter().chain(f.shoulder.iter()) {
            if !who.contains(c) {
                who.push(*c);
            }
        }
    }
    match who.as_slice() {
        [a, b, ..] => Some((*a.min(b), *a.max(b))),
        _ if cast == 2 => Some((0, 1)),
        _ => None,
    }
}

fn cross(u: [f64; 2], w: [f64; 2]) -> f64 {
    u[0] * w[1] - u[1] * w[0]
}

fn place(stage: &[StagePose], c: usize) -> Option<[f64; 2]> {
    stage.iter().find(|p| p.character == c).map(|p| p.position)
}

/// The unit normal of the line from `a` to `b` on its positive side
/// (`None` when they stand at one place).
pub fn normal(a: [f64; 2], b: [f64; 2]) -> Option<[f64; 2]> {
    let u = [b[0] - a[0], b[1] - a[1]];
    let n = u[0].hypot(u[1]);
    (n > 1e-6).then(|| [-u[1] / n, u[0] / n])
}

/// The signed distance (metres) of `eye` from the line of `line` on
/// `stage`: positive on its positive side.
pub fn side(stage: &[StagePose], line: (usize, usize), eye: [f64; 3]) -> Option<f64> {
    let (a, b) = (place(stage, line.0)?, place(stage, line.1)?);
    let n = normal(a, b)?;
    Some((eye[0] - a[0]) * n[0] + (eye[2] - a[1]) * n[1])
}

/// The audience's side of the line (+z; +x for a line across the stage's
/// depth), as a sign.
pub fn audience_side(stage: &[StagePose], line: (usize, usize)) -> f64 {
    let (Some(a), Some(b)) = (place(stage, line.0), place(stage, line.1)) else {
        return 1.0;
    };
    let u = [b[0] - a[0], b[1] - a[1]];
    let s = cross(u, [0.0, 1.0]);
    if s.abs() > 1e-6 * u[0].hypot(u[1]) {
        s.signum()
    } else {
        cross(u, [1.0, 0.0]).signum()
    }
}

/// The eye of `panel`'s camera after its moves (push and pull left out:
/// they keep the angle).
pub fn end_eye(panel: &Panel) -> [f64; 3] {
    let c = &panel.camera;
    let mut frame = CameraFrame {
        panel: 0,
        eye: c.eye,
        target: c.target,
        projection: c.projection,
    };
    for m in &panel.moves {
        frame = crate::framing::moves::moved(&frame, &m.kind, 1.0, None);
    }
    frame.eye
}

/// The side (a sign) of `line` that the panels before have established:
/// that of the last one staged on the same line with its camera off it,
/// else the audience's.
pub fn established_side(
    before: &[Panel],
    cast: usize,
    line: (usize, usize),
    stage: &[StagePose],
) -> f64 {
    before
        .iter()
        .rev()
        .filter(|p| line_of(p, cast) == Some(line))
        .find_map(|p| side(&p.stage, line, end_eye(p)).filter(|s| s.abs() > ON_THE_LINE))
        .map_or_else(|| audience_side(stage, line), f64::signum)
}

/// The azimuth (as [`crate::board::Framing::azimuth`]) of a camera on
/// the perpendicular of the line from `a` to `b`, on side `sign`.
pub fn two_shot_azimuth(a: [f64; 2], b: [f64; 2], sign: f64) -> Option<f64> {
    let n = normal(a, b)?;
    Some((sign * n[0]).atan2(sign * n[1]))
}

/// The azimuth of a camera looking at `subject` from beside `partner`
/// (the line of action from `a` to `b`, on side `sign`), turned off the
/// line just enough for `partner` to appear at `x` (normalised device
/// coordinates, positive or negative alike) when the camera stands
/// `distance` metres from `subject` with `tan_x` the tangent of half the
/// horizontal field of view; turned at least `least` radians.
pub fn beside_azimuth(
    subject: [f64; 2],
    partner: [f64; 2],
    line: ([f64; 2], [f64; 2]),
    sign: f64,
    distance: f64,
    tan_x: f64,
    least: f64,
) -> Option<f64> {
    let n = normal(line.0, line.1)?;
    let d = [partner[0] - subject[0], partner[1] - subject[1]];
    let l = d[0].hypot(d[1]);
    if l < 1e-6 {
        return None;
    }
    let d = [d[0] / l, d[1] / l];
    // tan α = L sin θ / (D − L cos θ) = k  ⇔  sin(θ + φ) = k D / (L √(1 + k²)).
    let k = tan_x;
    let phi = k.atan();
    let s = (k * distance / (l * (1.0 + k * k).sqrt())).min(1.0);
    let theta = (s.asin() - phi).clamp(least, 1.2);
    // Turned towards side `sign` of the line.
    let across = if (d[0] * n[0] + d[1] * n[1]).abs() > 0.99 {
        n
    } else {
        let along = d[0] * n[0] + d[1] * n[1];
        let m = [n[0] - along * d[0], n[1] - along * d[1]];
        let norm = m[0].hypot(m[1]);
        [m[0] / norm, m[1] / norm]
    };
    let w = [
        theta.cos() * d[0] + sign * theta.sin() * across[0],
        theta.cos() * d[1] + sign * theta.sin() * across[1],
    ];
    Some(w[0].atan2(w[1]))
}

impl Checker<'_> {
    /// W0431 for every cut between consecutive panels staged on the same
    /// line of action whose cameras stand on opposite sides of it.
    pub(crate) fn line_crossings(&mut self, panels: &[Panel]) {
        let cast = self.cast.len();
        for pair in panels.windows(2) {
            let (before, after) = (&pair[0], &pair[1]);
            let Some(line) = line_of(after, cast) else {
                continue;
            };
            if line_of(before, cast) != Some(line) {
                continue;
            }
            let (Some(s0), Some(s1)) = (
                side(&before.stage, line, end_eye(before)),
                side(&after.stage, line, after.camera.eye),
            ) else {
                continue;
            };
            if s0.abs() <= ON_THE_LINE || s1.abs() <= ON_THE_LINE || s0.signum() == s1.signum() {
                continue;
            }
            let name = |p: &Panel| {
                p.name
                    .as_ref()
                    .map_or_else(|| "the panel".to_string(), |n| format!("\"{n}\""))
            };
            let who = |c: usize| self.cast.get(c).map_or("?", |c| c.name.as_str());
            let (a, b) = (who(line.0).to_string(), who(line.1).to_string());
            self.error(
                Diagnostic::warning(
                    "W0431",
                    format!(
                        "the cut from {} to {} crosses the line of action between {a} and {b}",
                        name(before),
                        name(after)
                    ),
                )
                .at(after.camera.span, format!("this camera is on the other side of the line ({:.1}m off it)", s1.abs()))
                .at(before.camera.span, format!("{}'s camera ({:.1}m off the line)", name(before), s0.abs()))
                .with_help(format!(
                    "keep both cameras on one side of the line joining {a} and {b} (screen direction flips otherwise): pick the mirrored angle (`three-quarter` / `three-quarter.r`), or use `two-shot`, `over-the-shoulder {b}` or `reverse`, which keep to the side established"
                )),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stage(a: [f64; 2], b: [f64; 2]) -> Vec<StagePose> {
        [a, b]
            .iter()
            .enumerate()
            .map(|(i, &position)| StagePose {
                character: i,
                position,
                facing: 0.0,
                facing_stated: false,
            })
            .collect()
    }

    #[test]
    fn the_audience_is_on_one_side_of_a_line_across_the_stage() {
        let s = stage([-1.0, 0.0], [1.0, 0.0]);
        let sign = audience_side(&s, (0, 1));
        let front = side(&s, (0, 1), [0.0, 1.6, 5.0]).unwrap();
        let behind = side(&s, (0, 1), [0.0, 1.6, -5.0]).unwrap();
        assert_eq!(front.signum(), sign);
        assert_eq!(behind.signum(), -sign);
        assert!((front - 5.0 * sign).abs() < 1e-12);
    }

    #[test]
    fn a_two_shot_looks_across_the_line_from_its_side() {
        let (a, b) = ([-1.0, 0.0], [1.0, 0.0]);
        let s = stage(a, b);
        for sign in [1.0, -1.0] {
            let az = two_shot_azimuth(a, b, sign).unwrap();
            let eye = [3.0 * az.sin(), 1.6, 3.0 * az.cos()];
            let d = side(&s, (0, 1), eye).unwrap();
            assert!((d - 3.0 * sign).abs() < 1e-9, "{d}");
        }
    }

    #[test]
    fn an_over_the_shoulder_camera_keeps_to_its_side_and_shows_the_shoulder_where_asked() {
        let (a, b) = ([-1.0, 0.0], [1.0, 0.0]);
        let s = stage(a, b);
        let (distance, tan_x) = (3.0, 0.4);
        for sign in [1.0, -1.0] {
            // On `a`, over `b`'s shoulder.
            let az = beside_azimuth(
                a,
                b,
                (a, b),
                sign,
                distance,
                tan_x * SHOULDER_X,
                SHOULDER_TURN,
            )
            .unwrap();
            let eye = [a[0] + distance * az.sin(), 1.6, a[1] + distance * az.cos()];
            assert_eq!(side(&s, (0, 1), eye).unwrap().signum(), sign);
            // The angle at the eye between the subject and the partner.
            let to = |p: [f64; 2]| [p[0] - eye[0], p[1] - eye[2]];
            let (u, w) = (to(a), to(b));
            let angle = cross(u, w).abs().atan2(u[0] * w[0] + u[1] * w[1]);
            assert!((angle.tan() - tan_x * SHOULDER_X).abs() < 1e-9, "{angle}");
        }
    }
}
