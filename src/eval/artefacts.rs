//! `ekonte eval artefacts`: what a viewer shows at once, measured per
//! character and panel of a built animation (brief, "What a viewer shows";
//! issue 13): knees and elbows bent backwards and other joints past their
//! limits, planted feet that slide, pops beyond the library's own joint
//! speeds, waiting characters that drift, the body sinking into the floor,
//! and verbs that do not read by their rules ([`super::artefacts_verbs`]).

use super::artefacts_feet::{penetration, plants, toe_floor, Plant};
use super::artefacts_limits::{hyperextension, limit_violations, Worst};
use super::artefacts_motion::{quantile, WorldMotion};
use super::artefacts_pops::{pop_thresholds, pops, verb_pop_thresholds, widest, Pop};
use super::artefacts_verbs::{check_bow_pose, check_speaking, check_verb, drift, Mover, VerbCheck};
use crate::animation::Animation;
use crate::board::{Board, FigureSource};
use crate::synth::library::MotionLibrary;
use serde::Serialize;
use std::collections::HashMap;

/// What the motion library's own clips show, to measure against.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LibraryReference {
    /// Height (m) of the humanoid the clips are on.
    pub height: f64,
    /// Per joint, the 99th percentile of its travel in one frame over every
    /// clip, m: the pop threshold where a character has no verb.
    pub pop_thresholds: HashMap<String, f64>,
    /// Per verb with clips (`runs`), per joint, the 99th percentile of its
    /// travel in one frame over that verb's clips, m: the pop threshold of a
    /// panel where the character does that verb
    /// ([`super::artefacts_pops`]).
    pub verb_pop_thresholds: HashMap<String, HashMap<String, f64>>,
    /// Median slide of a planted toe in the clips, cm.
    pub plant_slide_median_cm: f64,
    /// Number of plants in the clips.
    pub plants: usize,
}

impl LibraryReference {
    /// The reference of `library`'s clips.
    pub fn of(library: &MotionLibrary) -> LibraryReference {
        let clips: Vec<WorldMotion> = library
            .library
            .clips
            .iter()
            .map(|c| WorldMotion::of_clip(&c.clip, 1.0))
            .collect();
        let names: Vec<String> = library
            .library
            .clips
            .first()
            .map(|c| {
                c.clip
                    .skeleton
                    .joints
                    .iter()
                    .map(|j| j.name.clone())
                    .collect()
            })
            .unwrap_or_default();
        let labels: Vec<Option<String>> = library
            .library
            .clips
            .iter()
            .map(|c| c.labels.content.clone())
            .collect();
        let toe = |n: &str| names.iter().position(|x| x == n);
        let mut slides = Vec::new();
        if let (Some(l), Some(r)) = (toe("toe.l"), toe("toe.r")) {
            for c in &clips {
                let floor = toe_floor(c, [l, r]);
                slides.extend(plants(c, [l, r], floor).into_iter().map(|p| p.slide_cm));
            }
        }
        LibraryReference {
            height: library.height,
            pop_thresholds: pop_thresholds(&clips, &names),
            verb_pop_thresholds: verb_pop_thresholds(&clips, &labels, &names),
            plant_slide_median_cm: quantile(&slides, 0.5),
            plants: slides.len(),
        }
    }
}

/// The artefacts of one character in one panel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PanelArtefacts {
    /// The character's name.
    pub character: String,
    /// The panel's name, or its number from 1.
    pub panel: String,
    /// The panel's start and end, seconds.
    pub start: f64,
    pub end: f64,
    /// Knees and elbows bent backwards past straight.
    pub hyperextension: Worst,
    /// Other joints past their declared limits.
    pub limits: Worst,
    /// The plants that start in the panel.
    pub plants: Vec<Plant>,
    /// Frames arriving in the panel with a joint beyond the library's 99th
    /// percentile travel.
    pub pops: Vec<Pop>,
    /// For a character waiting in the panel (on stage, no verb, no new
    /// drawing or pose): how far its pelvis drifts, cm.
    pub drift_cm: Option<f64>,
    /// The height of the character's planted toes over the whole motion
    /// (the 2nd percentile of its toe joints' heights), cm: where its feet
    /// meet the floor, 0 when they meet it at y = 0.
    pub toe_floor_cm: f64,
    /// Deepest the body's lowest vertex goes below the floor, cm.
    pub penetration_cm: f64,
    /// When it is deepest, seconds.
    pub penetration_time: Option<f64>,
    /// The joint the deepest vertex follows.
    pub penetration_joint: Option<String>,
    /// Each verb (and named bow) of the character in the panel, by its rule.
    pub verbs: Vec<VerbCheck>,
}

/// The artefacts of every character on stage in every panel of `board`'s
/// built `animation`, against the library's `reference`.
pub fn measure(
    board: &Board,
    animation: &Animation,
    reference: &LibraryReference,
) -> Vec<PanelArtefacts> {
    let fps = animation.fps as f64;
    let motions: Vec<WorldMotion> = animation
        .tracks
        .iter()
        .map(|t| {
            let c = &board.cast[t.character];
            WorldMotion::of_track(t, &c.skeleton, c.height, fps)
        })
        .collect();
    let mut out = Vec::new();
    for (t, track) in animation.tracks.iter().enumerate() {
        let character = &board.cast[track.character];
        let skeleton = &character.skeleton;
        let motion = &motions[t];
        let (Some(l), Some(r)) = (skeleton.joint("toe.l"), skeleton.joint("toe.r")) else {
            continue;
        };
        let floor = toe_floor(motion, [l, r]);
        let all_plants = plants(motion, [l, r], floor);
        let body = crate::emit::body::body(skeleton, character.height, [1.0; 3]);
        let rest = skeleton.rest_positions(character.height);
        let scale = character.height / reference.height;
        let mover = Mover {
            motion,
            skeleton,
            height: character.height,
            floor,
            plants: &all_plants,
        };
        let other = |c: usize, k: usize| {
            let t = animation.tracks.iter().position(|t| t.character == c)?;
            motions[t].positions.get(k).map(|p| p[0])
        };
        let c = track.character;
        let thresholds: Vec<HashMap<String, f64>> = board
            .panels
            .iter()
            .map(|panel| panel_pop_thresholds(panel, c, reference))
            .collect();
        for (p, panel) in board.panels.iter().enumerate() {
            if !panel.stage.iter().any(|s| s.character == c) {
                continue;
            }
            let frames = (panel.start_frame as usize).min(motion.frames())
                ..(panel.end_frame as usize).min(motion.frames());
            if frames.is_empty() {
                continue;
            }
            let acts: Vec<_> = panel.actions.iter().filter(|a| a.character == c).collect();
            let drawn: Vec<_> = panel.figures.iter().filter(|f| f.character == c).collect();
            let mut verbs: Vec<VerbCheck> = acts
                .iter()
                .map(|a| check_verb(&mover, a.verb, a.target.as_ref(), frames.clone(), &other))
                .collect();
            verbs.extend(
                drawn
                    .iter()
                    .filter(
                        |f| matches!(&f.source, FigureSource::Pose { name, .. } if name == "bow"),
                    )
                    .map(|_| check_bow_pose(&mover, frames.clone())),
            );
            // A walk is talked through; anything else waits for the line.
            let moves = acts
                .iter()
                .any(|a| matches!(a.verb, crate::board::Verb::Walks | crate::board::Verb::Runs));
            if let Some(lines) = speaking(panel, c, fps).filter(|_| !moves) {
                let end = (frames.start + lines).min(frames.end);
                if end > frames.start + 1 {
                    verbs.push(check_speaking(&mover, frames.start..end));
                }
            }
            let waiting = acts.is_empty() && drawn.is_empty();
            let sunk = penetration(motion, &body, &rest, frames.clone());
            out.push(PanelArtefacts {
                character: character.name.clone(),
                panel: panel.name.clone().unwrap_or_else(|| (p + 1).to_string()),
                start: panel.start,
                end: panel.end,
                hyperextension: hyperextension(motion, skeleton, frames.clone()),
                limits: limit_violations(motion, skeleton, frames.clone()),
                plants: all_plants
                    .iter()
                    .filter(|pl| frames.contains(&pl.frames.0))
                    .cloned()
                    .collect(),
                pops: panel_pops(motion, skeleton, &thresholds, p, scale, frames.clone()),
                drift_cm: waiting.then(|| drift(motion, frames.clone()) * 100.0),
                toe_floor_cm: floor * 100.0,
                penetration_cm: sunk.depth_cm,
                penetration_time: sunk.time,
                penetration_joint: sunk.joint.map(|j| skeleton.joints[j].name.clone()),
                verbs,
            });
        }
    }
    out
}

/// The pop thresholds of character `c` in `panel`: per joint the widest of
/// every clip's ([`LibraryReference::pop_thresholds`]) and its verbs' clips'
/// ([`LibraryReference::verb_pop_thresholds`]). A verb's clips raise the
/// threshold (a run's feet swing faster than the library's average joint)
/// but never lower it: one clip of a verb whose pelvis stands still (the
/// default library's bow) has a 99th percentile near zero, and a body
/// settling into that verb would pop at every frame.
fn panel_pop_thresholds(
    panel: &crate::board::Panel,
    c: usize,
    reference: &LibraryReference,
) -> HashMap<String, f64> {
    let verbs: Vec<&HashMap<String, f64>> = panel
        .actions
        .iter()
        .filter(|a| a.character == c)
        .filter_map(|a| {
            let name = crate::board::Verb::ALL
                .iter()
                .find(|(_, v)| *v == a.verb)?
                .0;
            reference.verb_pop_thresholds.get(name)
        })
        .collect();
    let mut maps = vec![&reference.pop_thresholds];
    maps.extend(verbs);
    widest(&maps)
}

/// The pops of panel `p` over `frames`: its first frame, the join, against
/// the wider of its own and the previous panel's thresholds.
fn panel_pops(
    motion: &WorldMotion,
    skeleton: &crate::skeleton::Skeleton,
    thresholds: &[HashMap<String, f64>],
    p: usize,
    scale: f64,
    frames: std::ops::Range<usize>,
) -> Vec<Pop> {
    let own = &thresholds[p];
    let join = match p.checked_sub(1) {
        Some(q) => widest(&[own, &thresholds[q]]),
        None => own.clone(),
    };
    let first = frames.start..(frames.start + 1).min(frames.end);
    let mut out = pops(motion, skeleton, &join, scale, first);
    out.extend(pops(
        motion,
        skeleton,
        own,
        scale,
        frames.start + 1..frames.end,
    ));
    out
}

/// How many frames the lines of character `c` in `panel` take when spoken
/// at the synthesis's rate ([`StoryboardOptions::line_words_per_second`]),
/// leaving the synthesis's [`StoryboardOptions::after_line`] to act in;
/// `None` when it does not speak there.
///
/// [`StoryboardOptions::line_words_per_second`]: crate::synth::settings::StoryboardOptions::line_words_per_second
/// [`StoryboardOptions::after_line`]: crate::synth::settings::StoryboardOptions::after_line
fn speaking(panel: &crate::board::Panel, c: usize, fps: f64) -> Option<usize> {
    let options = crate::synth::settings::StoryboardOptions::default();
    let words: usize = panel
        .dialogue
        .iter()
        .filter(|l| l.speaker == c)
        .map(|l| l.text.split_whitespace().count())
        .sum();
    if words == 0 {
        return None;
    }
    let line = (words as f64 / options.line_words_per_second * fps).round() as usize;
    let room = (panel.end_frame - panel.start_frame) as usize;
    let left = room.saturating_sub((options.after_line * fps).round() as usize);
    Some(line.min(left))
}
