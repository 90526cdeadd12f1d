//! Whether a verb reads: for each verb a stated rule measured on the built
//! motion over the verb's panel. The rules are what a person sees at a
//! glance (a bow bends the trunk, a wave raises a hand, a walk arrives
//! stepping), with thresholds written here so that they can be argued with.

use super::artefacts_feet::Plant;
use super::artefacts_motion::{horizontal, WorldMotion};
use crate::board::{ActionTarget, Verb};
use crate::skeleton::Skeleton;
use nalgebra::Vector3;
use serde::Serialize;
use std::f64::consts::PI;
use std::ops::Range;

/// Least trunk lean (pelvis to neck, from the vertical) at a bow's peak.
pub const BOW_LEAN_DEG: f64 = 25.0;
/// Least share of a wave's frames with a hand above its shoulder.
pub const WAVE_SHARE: f64 = 0.3;
/// Farthest a walk or run may end from its target, m.
pub const ARRIVAL: f64 = 0.05;
/// Farthest a turn may end from its heading, degrees.
pub const TURN_DEG: f64 = 15.0;
/// Highest the pelvis of a sitter comes down to, as a share of its standing
/// height: a 0.25 h seat plus the 0.08 h from the seat to the hip joints,
/// over the 0.55 h of a standing pelvis.
pub const SEAT_SHARE: f64 = 0.6;
/// Least pelvis height at the end of a stand, as a share of standing.
pub const STAND_SHARE: f64 = 0.9;
/// Least height of both toes over the floor in a jump's flight, m.
pub const FLIGHT: f64 = 0.05;
/// Least extension (hand to shoulder over the arm's length) of a reach.
pub const REACH_SHARE: f64 = 0.85;
/// Least mean speed of a hand relative to the chest while conducting, and
/// of hands and feet relative to the pelvis while dancing, m/s.
pub const GESTURE_SPEED: f64 = 0.3;
/// Farthest an idling pelvis moves from where it starts, m.
pub const IDLE_DRIFT: f64 = 0.05;

/// Farthest a speaker's joints may move against its pelvis (cm, as m)
/// from where they are at the panel's start while its lines last: a
/// character acts after its line (issue 13), not while it speaks.
pub const SPEAKING_STILL: f64 = 0.1;

/// A verb's rule, what was measured and whether it holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VerbCheck {
    /// The verb as written (`bows`), or `pose NAME` for a named pose.
    pub verb: String,
    /// The rule, in words.
    pub rule: String,
    /// The measured value the rule compares (unit in the rule).
    pub measured: f64,
    /// Whether the verb is visible by its rule.
    pub visible: bool,
}

/// What a verb rule needs to know about a character.
pub struct Mover<'a> {
    /// The character's world motion.
    pub motion: &'a WorldMotion,
    /// Its skeleton.
    pub skeleton: &'a Skeleton,
    /// Its height, m.
    pub height: f64,
    /// Its toes' floor, m.
    pub floor: f64,
    /// Its plants over the whole motion.
    pub plants: &'a [Plant],
}

impl Mover<'_> {
    fn joint(&self, name: &str) -> usize {
        self.skeleton.joint(name).unwrap_or(0)
    }
    fn at(&self, k: usize, name: &str) -> Vector3<f64> {
        self.motion.positions[k][self.joint(name)]
    }
    /// The facing of the pelvis at frame `k`, radians, 0 towards +Z,
    /// positive to the character's left.
    fn heading(&self, k: usize) -> f64 {
        let f = self.motion.rotations[k][0] * Vector3::z();
        f.x.atan2(f.z)
    }
    fn rest_pelvis(&self) -> f64 {
        self.skeleton.rest_positions(self.height)[0][1]
    }
}

/// The angle between two headings, radians in [0, π].
fn heading_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

/// Checks `verb` (with its target) over `frames`. `others` gives the
/// pelvis of another character at a frame, for `toward NAME`.
pub fn check_verb(
    m: &Mover<'_>,
    verb: Verb,
    target: Option<&ActionTarget>,
    frames: Range<usize>,
    other: &dyn Fn(usize, usize) -> Option<Vector3<f64>>,
) -> VerbCheck {
    let name = Verb::ALL
        .iter()
        .find(|(_, v)| *v == verb)
        .map_or("?", |(n, _)| n)
        .to_string();
    let last = frames.end.saturating_sub(1).max(frames.start);
    let ks = || frames.clone();
    let n = frames.len().max(1) as f64;
    let (rule, measured, visible) = match verb {
        Verb::Bows => {
            let lean = peak_lean(m, frames.clone());
            (
                format!("trunk lean >= {BOW_LEAN_DEG} deg at the peak"),
                lean,
                lean >= BOW_LEAN_DEG,
            )
        }
        Verb::Waves => {
            let share = ["l", "r"]
                .iter()
                .map(|s| {
                    ks().filter(|&k| {
                        m.at(k, &format!("hand.{s}")).y > m.at(k, &format!("upper_arm.{s}")).y
                    })
                    .count() as f64
                        / n
                })
                .fold(0.0, f64::max);
            (
                format!(
                    "a hand above its shoulder for >= {:.0} % of the verb (%)",
                    WAVE_SHARE * 100.0
                ),
                share * 100.0,
                share >= WAVE_SHARE,
            )
        }
        Verb::Walks | Verb::Runs => {
            let steps = steps(m, frames.clone());
            let repeats = steps.windows(2).filter(|w| w[0] == w[1]).count();
            let alternates = steps.windows(2).count() - repeats;
            let stepping = alternates >= 1 && repeats == 0;
            match target {
                Some(ActionTarget::Point { position }) => {
                    let p = m.at(last, "pelvis");
                    let miss = (p.x - position[0]).hypot(p.z - position[1]);
                    (
                        format!(
                            "ends within {:.0} cm of the target (cm), plants alternating ({alternates} alternations, {repeats} repeats)",
                            ARRIVAL * 100.0
                        ),
                        miss * 100.0,
                        miss <= ARRIVAL && stepping,
                    )
                }
                _ => (
                    format!("plants alternating (alternations; {repeats} repeats)"),
                    alternates as f64,
                    stepping,
                ),
            }
        }
        Verb::Turns => {
            let goal = match target {
                Some(ActionTarget::Heading { facing }) => Some(*facing),
                Some(ActionTarget::Character { character }) => other(*character, last).map(|o| {
                    let p = m.at(last, "pelvis");
                    (o.x - p.x).atan2(o.z - p.z)
                }),
                _ => None,
            };
            match goal {
                Some(g) => {
                    let gap = heading_gap(m.heading(last), g).to_degrees();
                    (
                        format!("ends facing within {TURN_DEG} deg of the heading (deg)"),
                        gap,
                        gap <= TURN_DEG,
                    )
                }
                None => ("a heading to turn to".to_string(), f64::NAN, false),
            }
        }
        Verb::Sits => {
            let lowest = ks()
                .map(|k| m.at(k, "pelvis").y)
                .fold(f64::INFINITY, f64::min);
            let share = lowest / m.rest_pelvis();
            (
                format!(
                    "pelvis down to seat height, <= {:.0} % of standing (%)",
                    SEAT_SHARE * 100.0
                ),
                share * 100.0,
                share <= SEAT_SHARE,
            )
        }
        Verb::Stands => {
            let share = m.at(last, "pelvis").y / m.rest_pelvis();
            (
                format!(
                    "pelvis at the end >= {:.0} % of standing (%)",
                    STAND_SHARE * 100.0
                ),
                share * 100.0,
                share >= STAND_SHARE,
            )
        }
        Verb::Jumps => {
            let flight = ks()
                .filter(|&k| m.at(k, "toe.l").y.min(m.at(k, "toe.r").y) >= m.floor + FLIGHT)
                .count();
            (
                format!(
                    "both toes >= {:.0} cm off the floor for >= 2 frames (frames)",
                    FLIGHT * 100.0
                ),
                flight as f64,
                flight >= 2,
            )
        }
        Verb::Reaches => {
            let share = ["l", "r"]
                .iter()
                .map(|s| {
                    let shoulder = format!("upper_arm.{s}");
                    let hand = format!("hand.{s}");
                    let rest = m.skeleton.rest_positions(m.height);
                    let arm = (Vector3::from(rest[m.joint(&hand)])
                        - Vector3::from(rest[m.joint(&shoulder)]))
                    .norm();
                    ks().map(|k| (m.at(k, &hand) - m.at(k, &shoulder)).norm() / arm)
                        .fold(0.0, f64::max)
                })
                .fold(0.0, f64::max);
            (
                format!(
                    "an arm extended to >= {:.0} % of its length (%)",
                    REACH_SHARE * 100.0
                ),
                share * 100.0,
                share >= REACH_SHARE,
            )
        }
        Verb::Conducts => {
            let speed = ["l", "r"]
                .iter()
                .map(|s| relative_speed(m, &format!("hand.{s}"), "chest", frames.clone()))
                .fold(0.0, f64::max);
            (
                format!("a hand moving >= {GESTURE_SPEED} m/s against the chest (m/s)"),
                speed,
                speed >= GESTURE_SPEED,
            )
        }
        Verb::Dances => {
            let ends = ["hand.l", "hand.r", "toe.l", "toe.r"];
            let speed = ends
                .iter()
                .map(|e| relative_speed(m, e, "pelvis", frames.clone()))
                .sum::<f64>()
                / ends.len() as f64;
            (
                format!("hands and toes moving >= {GESTURE_SPEED} m/s against the pelvis (m/s)"),
                speed,
                speed >= GESTURE_SPEED,
            )
        }
        Verb::Idles => {
            let drift = drift(m.motion, frames.clone());
            (
                format!(
                    "pelvis within {:.0} cm of its start (cm)",
                    IDLE_DRIFT * 100.0
                ),
                drift * 100.0,
                drift <= IDLE_DRIFT,
            )
        }
    };
    VerbCheck {
        verb: name,
        rule,
        measured,
        visible,
    }
}

/// Longest break (s) between two plants of one toe, with no plant of the
/// other between, that still counts as one plant: a toe that lifts for a
/// moment has not stepped.
pub const PLANT_BREAK: f64 = 0.2;

/// The sides (0 left, 1 right) of the plants starting in `frames`, in
/// order, a plant broken for at most [`PLANT_BREAK`] counted once.
fn steps(m: &Mover<'_>, frames: Range<usize>) -> Vec<usize> {
    let gap = (PLANT_BREAK * m.motion.fps).round() as usize;
    let mut out: Vec<(usize, usize)> = Vec::new();
    for p in m.plants.iter().filter(|p| frames.contains(&p.frames.0)) {
        match out.last_mut() {
            Some((side, end)) if *side == p.side && p.frames.0 <= *end + gap => *end = p.frames.1,
            _ => out.push((p.side, p.frames.1)),
        }
    }
    out.into_iter().map(|(side, _)| side).collect()
}

/// The rule of a character speaking over `frames` (the panel's start to
/// the end of its lines there): its joints stay within [`SPEAKING_STILL`]
/// of where they are at the first frame, measured from the pelvis in the
/// pelvis's axes at that first frame (so a turn while speaking counts).
pub fn check_speaking(m: &Mover<'_>, frames: Range<usize>) -> VerbCheck {
    let start = frames.start;
    let turn = m.motion.rotations[start][0].inverse();
    let local = |k: usize, j: usize| turn * (m.motion.positions[k][j] - m.motion.positions[k][0]);
    let moved = frames
        .flat_map(|k| (0..m.skeleton.joints.len()).map(move |j| (k, j)))
        .map(|(k, j)| (local(k, j) - local(start, j)).norm())
        .fold(0.0, f64::max);
    VerbCheck {
        verb: "says".to_string(),
        rule: format!(
            "joints within {:.0} cm of the panel start (against the pelvis) while the line lasts, acting after it (cm)",
            SPEAKING_STILL * 100.0
        ),
        measured: moved * 100.0,
        visible: moved <= SPEAKING_STILL,
    }
}

/// The bow rule applied to a named pose `bow` held in a panel.
pub fn check_bow_pose(m: &Mover<'_>, frames: Range<usize>) -> VerbCheck {
    let lean = peak_lean(m, frames);
    VerbCheck {
        verb: "pose bow".to_string(),
        rule: format!("trunk lean >= {BOW_LEAN_DEG} deg at the peak"),
        measured: lean,
        visible: lean >= BOW_LEAN_DEG,
    }
}

/// The largest angle (degrees) of the pelvis-to-neck line from the
/// vertical over `frames`.
fn peak_lean(m: &Mover<'_>, frames: Range<usize>) -> f64 {
    frames
        .map(|k| {
            let d = m.at(k, "neck") - m.at(k, "pelvis");
            d.y.clamp(-d.norm(), d.norm())
                .atan2(d.x.hypot(d.z))
                .to_degrees()
        })
        .map(|elevation| 90.0 - elevation)
        .fold(0.0, f64::max)
}

/// Mean speed (m/s) of joint `a` relative to joint `b` over `frames`.
fn relative_speed(m: &Mover<'_>, a: &str, b: &str, frames: Range<usize>) -> f64 {
    let ks: Vec<usize> = frames.collect();
    if ks.len() < 2 {
        return 0.0;
    }
    let rel = |k: usize| m.at(k, a) - m.at(k, b);
    let path: f64 = ks.windows(2).map(|w| (rel(w[1]) - rel(w[0])).norm()).sum();
    path / ((ks.len() - 1) as f64 / m.motion.fps)
}

/// Farthest (m) the pelvis moves horizontally from where it is at the
/// first of `frames`.
pub fn drift(motion: &WorldMotion, frames: Range<usize>) -> f64 {
    let start = frames.start;
    frames
        .map(|k| horizontal(motion.positions[k][0], motion.positions[start][0]))
        .fold(0.0, f64::max)
}
