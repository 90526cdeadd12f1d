//! A storyboard's motion from the library (brief, "Synthesis"): per
//! character, key poses at the panels' starts — lifted from the drawings or
//! named poses — and the stage positions, joined by the example-based
//! in-betweener ([`super::inbetween`]); verbs pick clips by content label,
//! styles edit the component curves, and the feet are planted.
//!
//! Keys the storyboard leaves open are taken from the clips themselves: a
//! panel where a character `walks` follows a walk clip, played at the pace
//! that covers the stage distance, with a key every stretch of the clip (and
//! a loop back to a similar frame where the clip ends), so that the
//! in-betweener finds the walk and bends it through the drawn poses.

use super::action::choose as choose_action;
use super::contact::{detect_above, plant};
use super::inbetween::{synthesize_guided as inbetween, Guide, Key, Synthesis};
use super::keyframes::{end_of, euler_xyz, relaxed_pose, stage_of};
use super::library::{missing_content, MotionLibrary};
use super::matching::MotionDatabase;
use super::root::{nearest_turn, RootState};
use super::settings::{Settings, StoryboardOptions};
use super::style::apply_style;
use super::timewarp::sample_row;
use crate::animation::{Animation, Track};
use crate::board::{Board, FigureSource, StyleEdit, Verb};
use crate::diag::{Diagnostic, Warned};
use crate::mocap::posture::{heading, yaw, ROOT_PARAMS};
use crate::mocap::Clip;
use nalgebra::{UnitQuaternion, Vector2, Vector3};
use ndarray::{s, Array1, Array2, Axis};

/// Panels examined to find the panel holding a frame, since the program
/// started: a work counter that tests/synth_scaling.rs reads to keep
/// synthesis linear in the panels (issue 15, defect 17).
pub static PANELS_EXAMINED: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// A pose drawn for a character in a panel and lifted to 3D.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawnPose {
    /// Index into `Board::panels`.
    pub panel: usize,
    /// Index into `Board::cast`.
    pub character: usize,
    /// Local rotations relative to the rest pose; the root's in stage axes,
    /// facing included.
    pub rotations: Vec<UnitQuaternion<f64>>,
}

/// The animation of `board` with `motions`; characters whose skeleton is not
/// the library's humanoid are animated by key-pose interpolation (with a
/// warning).
pub fn animate(
    board: &Board,
    motions: &MotionLibrary,
    drawn: &[DrawnPose],
    settings: &Settings,
) -> Warned<Animation> {
    let frames = board.frames as usize;
    let mut warnings = Vec::new();
    let mut tracks = Vec::with_capacity(board.cast.len());
    for (c, character) in board.cast.iter().enumerate() {
        let joints = joint_map(&character.skeleton, motions);
        if joints.is_none() || frames == 0 {
            if frames > 0 {
                warnings.push(
                    Diagnostic::warning(
                        "W0503",
                        format!(
                            "`{}` has a skeleton the motion library was not retargeted to; its motion is interpolated between its poses",
                            character.name
                        ),
                    )
                    .at(character.span, "this character")
                    .with_help("give the character the stdlib `humanoid` skeleton to animate it from the clips"),
                );
            }
            tracks.push(super::keyframes::track(board, c, frames));
            continue;
        }
        let joints = joints.expect("checked above");
        let Warned { value, warnings: w } =
            CharacterMotion::new(board, motions, c, joints, settings).track(drawn);
        warnings.extend(w);
        tracks.push(value);
    }
    Warned {
        value: Animation {
            fps: board.fps,
            frames,
            tracks,
            camera: Vec::new(),
        },
        warnings,
    }
}

/// What is known of one character at one panel boundary.
struct Boundary {
    frame: usize,
    root: RootState,
    /// The full pose, when drawn or named.
    pose: Option<Vec<UnitQuaternion<f64>>>,
    label: String,
}

/// The synthesis of one character.
struct CharacterMotion<'a> {
    board: &'a Board,
    motions: &'a MotionLibrary,
    character: usize,
    db: &'a MotionDatabase,
    /// For each joint of the character, its joint in the library's clips.
    joints: Vec<Option<usize>>,
    /// Scale from library metres to the character's.
    scale: f64,
    /// The library's floor height.
    floor: f64,
    /// The synthesis settings.
    settings: &'a Settings,
}

impl<'a> CharacterMotion<'a> {
    fn new(
        board: &'a Board,
        motions: &'a MotionLibrary,
        character: usize,
        joints: Vec<Option<usize>>,
        settings: &'a Settings,
    ) -> CharacterMotion<'a> {
        CharacterMotion {
            board,
            motions,
            character,
            joints,
            db: &motions.all,
            scale: board.cast[character].height / motions.height,
            floor: motions.floor,
            settings,
        }
    }

    fn track(&self, drawn: &[DrawnPose]) -> Warned<Track> {
        let mut warnings = Vec::new();
        let boundaries = self.boundaries(drawn);
        let (keys, guides) = self.keys(&boundaries, &mut warnings);
        let Warned {
            value: mut synthesis,
            warnings: w,
        } = inbetween(self.db, &keys, &self.settings.inbetween, &guides);
        warnings.extend(w.into_iter().map(|d| self.locate(d)));
        self.style(&mut synthesis, keys[0].frame);
        let key_frames: Vec<usize> = keys.iter().map(|k| k.frame).collect();
        let clip = self.decode(&synthesis, &key_frames);
        Warned {
            value: self.to_track(&clip, keys[0].frame),
            warnings,
        }
    }

    /// A synthesis warning pointed at the panel whose key it names first.
    fn locate(&self, d: Diagnostic) -> Diagnostic {
        if d.span().is_some() {
            return d;
        }
        let first = (0..self.board.panels.len())
            .filter_map(|p| {
                let at = d
                    .message
                    .find(&format!("of {}", panel_label(self.board, p)))?;
                Some((at, p))
            })
            .min();
        match first {
            Some((_, p)) => {
                let span = self.board.panels[p].span;
                d.at(span, "the motion from this panel on")
            }
            None => d,
        }
    }

    /// Root and known pose at every panel start and at the last frame.
    fn boundaries(&self, drawn: &[DrawnPose]) -> Vec<Boundary> {
        let c = self.character;
        let board = self.board;
        let mut out: Vec<Boundary> = Vec::new();
        let mut last_stage = None;
        // The character's last lifted drawing of each panel, found once.
        let mut drawn_in: std::collections::HashMap<usize, &DrawnPose> = Default::default();
        for d in drawn.iter().filter(|d| d.character == c) {
            drawn_in.insert(d.panel, d);
        }
        for (p, panel) in board.panels.iter().enumerate() {
            let Some(stage) = stage_of(panel, c) else {
                continue;
            };
            last_stage = Some((p, stage.clone()));
            let named = panel.figures.iter().rev().find_map(|f| match &f.source {
                FigureSource::Pose { joints, .. } if f.character == c => {
                    let n = board.cast[c].skeleton.joints.len();
                    let mut pose = vec![UnitQuaternion::identity(); n];
                    for r in joints.iter().filter(|r| r.joint < n) {
                        pose[r.joint] = euler_xyz(r.angles);
                    }
                    pose[0] = yaw(stage.facing) * pose[0];
                    Some(pose)
                }
                _ => None,
            });
            let lifted = drawn_in.get(&p).map(|d| d.rotations.clone());
            let pose = lifted.or(named);
            let root = RootState {
                position: Vector2::new(stage.position[0], stage.position[1]),
                heading: pose
                    .as_ref()
                    .map_or(stage.facing, |q| heading(&q[0], &Vector3::z())),
            };
            let frame = panel.start_frame as usize;
            let label = panel_label(board, p);
            match out.last_mut() {
                Some(b) if b.frame == frame => {
                    *b = Boundary {
                        frame,
                        root,
                        pose,
                        label,
                    }
                }
                _ => out.push(Boundary {
                    frame,
                    root,
                    pose,
                    label,
                }),
            }
        }
        let end = (board.frames as usize).saturating_sub(1);
        if let Some((p, stage)) = last_stage {
            if out.last().is_none_or(|b| b.frame < end) {
                let (stop, _) = end_of(&board.panels[p], &stage);
                out.push(Boundary {
                    frame: end,
                    root: RootState {
                        position: Vector2::new(stop.position[0], stop.position[1]),
                        heading: stop.facing,
                    },
                    pose: None,
                    label: format!("the end of {}", panel_label(board, p)),
                });
            }
        }
        if out.is_empty() {
            out.push(Boundary {
                frame: 0,
                root: RootState::default(),
                pose: None,
                label: "the start".into(),
            });
        }
        // Headings unwrapped along the timeline, and the end's facing: after
        // a move the character faces where it went.
        for i in 1..out.len() {
            let prev = out[i - 1].root.heading;
            out[i].root.heading = nearest_turn(out[i].root.heading, prev);
        }
        out
    }

    /// The in-betweener's keys: the boundaries, with open poses taken from
    /// the clips of each panel's verb; and per gap between two keys how its
    /// piece is found. A verb's panel too short for keys from its clip
    /// ([`Self::follow_clip`]) next to a drawn or named pose gets its piece
    /// from the verb's clips: a one-shot verb's action ([`choose_action`]),
    /// a repeating one's best piece among its clips ([`Guide::Among`]).
    fn keys(
        &self,
        boundaries: &[Boundary],
        warnings: &mut Vec<Diagnostic>,
    ) -> (Vec<Key>, Vec<Guide>) {
        let c = self.character;
        let mut keys: Vec<Key> = Vec::new();
        // (first frame, last frame, the verb's clips, whether it repeats) of
        // the gaps the verb's clips fill.
        let mut verb_gaps: Vec<(usize, usize, Vec<usize>, bool)> = Vec::new();
        // (first frame, last frame) of the gaps a speaker holds still.
        let mut holds: Vec<(usize, usize)> = Vec::new();
        // Whether the character walked or ran up to this boundary.
        let mut moved = false;
        for (i, b) in boundaries.iter().enumerate() {
            let panel = self.panel_at(b.frame);
            let verb = panel.and_then(|p| main_action(&self.board.panels[p], c));
            let theta = match &b.pose {
                Some(pose) => self.theta_of(pose),
                // A walk or run that ends comes to a stop standing, not
                // frozen in its last stride with a foot in the air (issue
                // 13: a speaker held in that stride put its foot down while
                // it spoke).
                None if moved && !moves(verb) => self.stop_theta(),
                None => match keys.last() {
                    Some(k) => k.theta.clone(),
                    None => self.opening_theta(verb.map(|v| v.0)),
                },
            };
            moved = moves(verb);
            keys.push(Key {
                theta,
                root: b.root,
                frame: b.frame,
                label: b.label.clone(),
            });
            let Some(next) = boundaries.get(i + 1) else {
                break;
            };
            if let Some(hold) = panel.and_then(|p| self.after_lines(p, b, next, verb)) {
                let held = keys.last().expect("pushed above").clone();
                holds.push((held.frame, hold));
                keys.push(Key {
                    frame: hold,
                    label: format!("{} after the line", held.label),
                    ..held
                });
            }
            let Some((verb, span)) = verb else { continue };
            let clips = self.clips_of(verb);
            if verb == Verb::Idles && clips.is_empty() {
                continue;
            }
            if clips.is_empty() {
                warnings.push(missing_content(verb.label(), span));
                continue;
            }
            let from = keys.last().expect("pushed above").clone();
            let label = panel.map_or_else(|| b.label.clone(), |p| panel_label(self.board, p));
            let (follow, followed) = self.follow_clip(&clips, verb, &from, next, &label);
            if follow.is_empty() {
                verb_gaps.push((from.frame, next.frame, clips, cyclic(verb)));
            } else if !cyclic(verb) {
                // A one-shot verb's keys taken from its clip are joined by
                // pieces of that clip (a searched piece between a jump's
                // crouch and its landing need not fly, and a blend of
                // several bows leans less than each); after its last key
                // the clip has ended, and the search finds the rest.
                let mut at = from.frame;
                for k in &follow {
                    verb_gaps.push((at, k.frame, vec![followed], true));
                    at = k.frame;
                }
            }
            keys.extend(follow);
        }
        // A drawn pose at the end replaces the clip's pose there.
        keys.dedup_by(|b, a| {
            if a.frame == b.frame {
                *a = b.clone();
                true
            } else {
                false
            }
        });
        let mut guides = vec![Guide::Search; keys.len().saturating_sub(1)];
        for (from, to) in holds {
            if let Some(k) = keys
                .windows(2)
                .position(|w| w[0].frame == from && w[1].frame == to)
            {
                guides[k] = Guide::Hold;
            }
        }
        for (from, to, clips, repeats) in verb_gaps {
            let Some(k) = keys
                .windows(2)
                .position(|w| w[0].frame == from && w[1].frame == to)
            else {
                continue;
            };
            guides[k] = if repeats {
                Guide::Among(clips)
            } else {
                let (ya, yb) = (
                    self.db.project(keys[k].theta.view()),
                    self.db.project(keys[k + 1].theta.view()),
                );
                match choose_action(self.db, &clips, ya.view(), yb.view(), to - from) {
                    Some(action) => Guide::Action(action),
                    None => Guide::Among(clips),
                }
            };
        }
        (keys, guides)
    }

    /// The frame a character who speaks in panel `p` (from boundary `b` to
    /// `next`) holds its pose to before it acts: the time its lines there
    /// take at [`StoryboardOptions::line_words_per_second`], leaving at
    /// least [`StoryboardOptions::after_line`] before `next`. `None` when it
    /// does not speak there, when it moves across the stage (a walk is
    /// talked through), or when no time is left.
    fn after_lines(
        &self,
        p: usize,
        b: &Boundary,
        next: &Boundary,
        verb: Option<(Verb, crate::source::Span)>,
    ) -> Option<usize> {
        let panel = &self.board.panels[p];
        let words: usize = panel
            .dialogue
            .iter()
            .filter(|l| l.speaker == self.character)
            .map(|l| l.text.split_whitespace().count())
            .sum();
        let moves = matches!(verb, Some((Verb::Walks | Verb::Runs, _)));
        if words == 0 || moves || b.frame != panel.start_frame as usize {
            return None;
        }
        let fps = self.board.fps as f64;
        let options = &self.settings.storyboard;
        let line = (words as f64 / options.line_words_per_second * fps).round() as usize;
        let latest = next
            .frame
            .checked_sub((options.after_line * fps).round() as usize)?;
        let hold = (b.frame + line).min(latest);
        (hold >= b.frame + 2).then_some(hold)
    }

    /// Indices (in the database) of the clips of `verb`.
    fn clips_of(&self, verb: Verb) -> Vec<usize> {
        let labels = content_labels(verb);
        (0..self.db.clips.len())
            .filter(|&i| {
                self.db.clips[i]
                    .content
                    .as_deref()
                    .is_some_and(|c| labels.contains(&c))
            })
            .collect()
    }

    /// The panel whose time range holds `frame`.
    fn panel_at(&self, frame: usize) -> Option<usize> {
        let f = frame as u64;
        let panels = &self.board.panels;
        let holds =
            |p: &crate::board::Panel| p.start_frame <= f && f < p.end_frame.max(p.start_frame + 1);
        // Panels are in time order without overlap (check's E0404), so a
        // binary search finds the one panel holding `f`; a linear search per
        // key made 99,999 one-frame panels quadratic (issue 15, defect 17).
        let after = panels.partition_point(|p| p.start_frame <= f);
        match after.checked_sub(1) {
            Some(i) if holds(&panels[i]) => {
                PANELS_EXAMINED.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                Some(i)
            }
            _ => {
                PANELS_EXAMINED
                    .fetch_add(panels.len() as u64, std::sync::atomic::Ordering::Relaxed);
                panels.iter().position(holds)
            }
        }
    }

    /// θ of the first frame of the first clip of the verb, else of an idle
    /// clip, else of a clip of the character's first verb in the
    /// storyboard (a library without idles still stands as it was
    /// captured, not with the straight legs of the relaxed pose, which its
    /// clips' stance is out of a leg's reach from), or the relaxed
    /// standing pose.
    fn opening_theta(&self, verb: Option<Verb>) -> Array1<f64> {
        let first = || {
            let c = self.character;
            self.board
                .panels
                .iter()
                .filter_map(|p| main_action(p, c))
                .find_map(|(v, _)| self.clips_of(v).first().copied())
        };
        let clip = verb
            .and_then(|v| self.clips_of(v).first().copied())
            .or_else(|| self.clips_of(Verb::Idles).first().copied())
            .or_else(first);
        match clip {
            Some(i) => self.db.clips[i].theta.row(0).to_owned(),
            None => {
                let pose = relaxed_pose(&self.board.cast[self.character].skeleton);
                self.theta_of(&pose)
            }
        }
    }

    /// θ of a character that has stopped walking or running: an idle
    /// clip's first frame; in a library without idles the stillest frame
    /// with both feet planted of the clips of the verb it moved by (a
    /// capture's first frame may already be stepping off), else the
    /// opening pose.
    fn stop_theta(&self) -> Array1<f64> {
        if let Some(&i) = self.clips_of(Verb::Idles).first() {
            return self.db.clips[i].theta.row(0).to_owned();
        }
        let c = self.character;
        let clips: Vec<usize> = self
            .board
            .panels
            .iter()
            .filter_map(|p| main_action(p, c))
            .filter(|&(v, _)| matches!(v, Verb::Walks | Verb::Runs))
            .flat_map(|(v, _)| self.clips_of(v))
            .collect();
        match standing_frame(self.db, &clips, self.settings.storyboard.standing_half) {
            Some((i, f)) => {
                let mut theta = self.db.clips[i].theta.row(f).to_owned();
                theta.slice_mut(s![1..ROOT_PARAMS]).fill(0.0);
                theta
            }
            None => self.opening_theta(None),
        }
    }

    /// Keys following the best of `clips` from key `from` to boundary `to`
    /// (exclusive of both), and that clip: it is played at the pace that
    /// covers the stage distance, looping where it ends.
    fn follow_clip(
        &self,
        clips: &[usize],
        verb: Verb,
        from: &Key,
        to: &Boundary,
        label: &str,
    ) -> (Vec<Key>, usize) {
        let cyclic = cyclic(verb);
        let gap = to.frame.saturating_sub(from.frame);
        if gap < 2 {
            return (Vec::new(), clips[0]);
        }
        let y = self.db.project(from.theta.view());
        // A one-shot motion (a bow, a wave) is played from its beginning.
        let opening = if cyclic { 1.0 } else { 0.25 };
        let (clip, mut t) = nearest_frame(self.db, clips, &y, opening);
        let rows = &self.db.clips[clip].theta;
        let len = rows.nrows();
        let distance = (to.root.position - from.root.position).norm();
        let rate = match clip_speed(&self.db.clips[clip].root) {
            s if s > 0.05 && distance > 0.05 => {
                (distance / gap as f64 / (s * self.scale)).clamp(0.5, 2.0)
            }
            _ => 1.0,
        };
        let StoryboardOptions {
            min_stretch,
            max_stretch,
            ..
        } = self.settings.storyboard;
        // A one-shot motion's peak (a bow's deepest bend) is one of its
        // keys, so that the bend through the panel's first pose cannot
        // blend it away; not a turn's, whose middle is no pose to hold (a
        // key there bent the legs past their limits: turn-left 20 -> 68
        // frames in `eval artefacts --suite`).
        let peak = (!cyclic && verb != Verb::Turns).then(|| peak_frame(self.db, clip, t as usize));
        let mut keys = Vec::new();
        let mut f = from.frame;
        let mut loops = 0;
        while f < to.frame {
            let room = ((len - 1) as f64 - t) / rate;
            if room < min_stretch as f64 {
                if !cyclic || loops > 64 {
                    break;
                }
                loops += 1;
                t = loop_point(rows, t, min_stretch as f64 * rate + 1.0);
                continue;
            }
            let mut step = (room.floor() as usize).min(max_stretch).min(to.frame - f);
            if let Some(p) = peak.filter(|&p| p as f64 > t) {
                let to_peak = ((p as f64 - t) / rate).round() as usize;
                if to_peak >= 2 && to_peak < step {
                    step = to_peak;
                }
            }
            f += step;
            t += step as f64 * rate;
            if f >= to.frame || to.frame - f < min_stretch / 2 {
                break;
            }
            let u = (f - from.frame) as f64 / gap as f64;
            let mut theta = Array1::from(sample_row(rows.view(), t));
            theta.slice_mut(s![1..ROOT_PARAMS]).fill(0.0);
            keys.push(Key {
                theta,
                root: RootState {
                    position: from.root.position.lerp(&to.root.position, u),
                    heading: to.root.heading,
                },
                frame: f,
                label: format!("{label} at {:.2} s", f as f64 / self.board.fps as f64),
            });
        }
        (keys, clip)
    }

    /// θ of a pose (one rotation per humanoid joint, the root's in stage axes)
    /// standing on the floor.
    fn theta_of(&self, pose: &[UnitQuaternion<f64>]) -> Array1<f64> {
        let skeleton = &self.motions.library.clips[0].clip.skeleton;
        let mut clip = Clip::rest(skeleton.clone(), 1.0 / self.board.fps as f64, 1);
        for (q, k) in pose.iter().zip(&self.joints) {
            if let Some(k) = *k {
                clip.rotations[k] = *q;
            }
        }
        clip.root_translation[0] = Vector3::zeros();
        let lowest = clip
            .global_pose(0)
            .positions
            .iter()
            .map(|p| p.y)
            .fold(f64::INFINITY, f64::min);
        clip.root_translation[0].y = self.floor - lowest;
        self.motions.library.posture.encode(&clip).row(0).to_owned()
    }

    /// Applies the character's styles to the synthesised θ, each from its
    /// panel to the next style of the character.
    fn style(&self, synthesis: &mut Synthesis, first: usize) {
        let c = self.character;
        let uses: Vec<(usize, &[StyleEdit])> = self
            .board
            .panels
            .iter()
            .flat_map(|p| {
                p.styles
                    .iter()
                    .filter(move |s| s.character == c)
                    .map(move |s| (p.start_frame as usize, s.edits.as_slice()))
            })
            .collect();
        let total = synthesis.theta.nrows();
        for (i, (start, edits)) in uses.iter().enumerate() {
            let end = uses.get(i + 1).map_or(first + total, |u| u.0);
            let (a, b) = (
                start.saturating_sub(first).min(total),
                end.saturating_sub(first).min(total),
            );
            if b <= a + 1 || edits.is_empty() {
                continue;
            }
            // The pose features (`matching::pose_features`): θ without the root's rates.
            let mut rows = synthesis.theta.slice_mut(s![a..b, ..]);
            let features = ndarray::concatenate(
                Axis(1),
                &[rows.slice(s![.., ..1]), rows.slice(s![.., ROOT_PARAMS..])],
            )
            .expect("the same number of rows");
            let edited = apply_style(&self.db.features, features.view(), edits);
            rows.slice_mut(s![.., ..1])
                .assign(&edited.slice(s![.., ..1]));
            rows.slice_mut(s![.., ROOT_PARAMS..])
                .assign(&edited.slice(s![.., 1..]));
        }
    }

    /// The synthesis as a clip on the humanoid, feet planted.
    fn decode(&self, synthesis: &Synthesis, keys: &[usize]) -> Clip {
        let skeleton = &self.motions.library.clips[0].clip.skeleton;
        let frames = synthesis.theta.nrows();
        let mut clip = Clip::rest(skeleton.clone(), 1.0 / self.board.fps as f64, frames);
        for f in 0..frames {
            synthesis.write_frame(&self.motions.library.posture, f, &mut clip, f);
        }
        if let Some(legs) = &self.motions.legs {
            let first = keys[0];
            let local: Vec<usize> = keys.iter().map(|k| k - first).collect();
            let mut contacts = synthesis.contacts.clone();
            contacts.resize(frames, [false; 2]);
            let feet = &self.settings.storyboard;
            let own = detect_above(&clip, legs, self.floor, feet.contact_speed);
            for (c, o) in contacts.iter_mut().zip(own) {
                c[0] |= o[0];
                c[1] |= o[1];
            }
            drop_sliding_runs(&clip, legs, &local, &mut contacts, feet);
            plant(&mut clip, legs, &contacts, &local);
            keep_above_floor(&mut clip, legs, self.floor, feet.floor_window);
        }
        clip
    }

    /// The clip as the character's track over the whole timeline (held
    /// before the first key), heights scaled to the character.
    fn to_track(&self, clip: &Clip, first: usize) -> Track {
        let frames = self.board.frames as usize;
        let n = self.joints.len();
        let mut root = Vec::with_capacity(frames);
        let mut rotations = Vec::with_capacity(frames * n);
        let last = clip.frames().saturating_sub(1);
        for k in 0..frames {
            let f = k.saturating_sub(first).min(last);
            let p = clip.root_translation[f];
            root.push([p.x, p.y * self.scale, p.z]);
            for j in &self.joints {
                let q = j.map_or(UnitQuaternion::identity(), |j| clip.rotation(f, j));
                let q = q.into_inner();
                rotations.push([q.i, q.j, q.k, q.w]);
            }
        }
        Track {
            character: self.character,
            joints: n,
            root,
            rotations,
        }
    }
}

/// For each joint of `skeleton`, the library clips' joint of that name; `None`
/// when some joint of the clips is missing from the skeleton or has another
/// parent (the library cannot animate it).
fn joint_map(
    skeleton: &crate::skeleton::Skeleton,
    motions: &MotionLibrary,
) -> Option<Vec<Option<usize>>> {
    let clip = &motions.library.clips.first()?.clip.skeleton;
    let map: Vec<Option<usize>> = skeleton
        .joints
        .iter()
        .map(|j| clip.joint(&j.name))
        .collect();
    let found = map.iter().flatten().count();
    let parents_agree = skeleton.joints.iter().zip(&map).all(|(j, k)| match k {
        None => true,
        Some(k) => {
            clip.joints[*k].parent.map(|p| clip.joints[p].name.as_str())
                == j.parent.map(|p| skeleton.joints[p].name.as_str())
        }
    });
    (found == clip.joints.len() && parents_agree).then_some(map)
}

/// Raises the root wherever a toe would sink below `floor`, smoothly: the
/// lift of a frame is the mean over ±`window` frames of the largest need
/// within ±`window`, which is never less than its own need.
fn keep_above_floor(clip: &mut Clip, legs: &[super::contact::Leg; 2], floor: f64, window: usize) {
    let half = window;
    let frames = clip.frames();
    let need: Vec<f64> = (0..frames)
        .map(|f| {
            let p = clip.global_pose(f).positions;
            let lowest = legs
                .iter()
                .map(|l| p[l.toe].y)
                .fold(f64::INFINITY, f64::min);
            (floor - lowest).max(0.0)
        })
        .collect();
    if need.iter().all(|&n| n == 0.0) {
        return;
    }
    let window = |f: usize| f.saturating_sub(half)..(f + half + 1).min(frames);
    let peak: Vec<f64> = (0..frames)
        .map(|f| need[window(f)].iter().copied().fold(0.0, f64::max))
        .collect();
    for f in 0..frames {
        let w = window(f);
        let lift = peak[w.clone()].iter().sum::<f64>() / w.len() as f64;
        clip.root_translation[f].y += lift;
    }
}

/// Clears the contact runs that end just before a key or start just after
/// one (within `key_margin` frames: too near it to fade the correction out)
/// while their toe travels more than `max_plant_travel` in the unplanted
/// result ([`StoryboardOptions`]): there the bend through
/// the key has moved the clip's planted foot, and holding it would stretch
/// the leg and snap back at the key.
fn drop_sliding_runs(
    clip: &Clip,
    legs: &[super::contact::Leg; 2],
    keys: &[usize],
    contacts: &mut [[bool; 2]],
    feet: &StoryboardOptions,
) {
    let (margin, travel) = (feet.key_margin, feet.max_plant_travel);
    let toes: Vec<[Vector3<f64>; 2]> = (0..contacts.len().min(clip.frames()))
        .map(|f| {
            let p = clip.global_pose(f).positions;
            [p[legs[0].toe], p[legs[1].toe]]
        })
        .collect();
    let near_key = |start: usize, end: usize| {
        keys.iter()
            .any(|&k| (end < k && k - end <= margin) || (start > k && start - k <= margin))
    };
    for s in 0..2 {
        let mut f = 0;
        while f < toes.len() {
            if !contacts[f][s] {
                f += 1;
                continue;
            }
            let start = f;
            while f + 1 < toes.len() && contacts[f + 1][s] {
                f += 1;
            }
            let (a, b) = (toes[start][s], toes[f][s]);
            if near_key(start, f) && (a.x - b.x).hypot(a.z - b.z) > travel {
                for c in &mut contacts[start..=f] {
                    c[s] = false;
                }
            }
            f += 1;
        }
    }
}

/// How warnings name panel `p`.
fn panel_label(board: &Board, p: usize) -> String {
    match &board.panels[p].name {
        Some(name) => format!("panel \"{name}\""),
        None => format!("panel {}", p + 1),
    }
}

/// The action that sets a character's motion in a panel: a move to a point
/// if there is one (a turn on the way is part of it), else the first.
fn main_action(panel: &crate::board::Panel, c: usize) -> Option<(Verb, crate::source::Span)> {
    let mine = || panel.actions.iter().filter(|a| a.character == c);
    mine()
        .find(|a| matches!(a.verb, Verb::Walks | Verb::Runs | Verb::Jumps) && a.target.is_some())
        .or_else(|| mine().next())
        .map(|a| (a.verb, a.span))
}

/// Whether a panel's main action moves the character across the stage.
fn moves(verb: Option<(Verb, crate::source::Span)>) -> bool {
    matches!(verb, Some((Verb::Walks | Verb::Runs, _)))
}

/// The content labels whose clips a verb plays: its own (`wave`) and the
/// names public mocap sets use for the same motion (Bandai Namco's `bye`).
pub fn content_labels(verb: Verb) -> &'static [&'static str] {
    match verb {
        Verb::Waves => &["wave", "bye", "byebye"],
        Verb::Dances => &["dance", "dance-short", "dance-long"],
        Verb::Idles => &["idle"],
        Verb::Walks => &["walk"],
        Verb::Runs => &["run"],
        Verb::Turns => &["turn"],
        Verb::Bows => &["bow"],
        Verb::Jumps => &["jump"],
        Verb::Sits => &["sit"],
        Verb::Stands => &["stand"],
        Verb::Reaches => &["reach"],
        Verb::Conducts => &["conduct"],
    }
}

/// Whether a verb's clips repeat (and may loop) rather than play once.
fn cyclic(verb: Verb) -> bool {
    matches!(
        verb,
        Verb::Walks | Verb::Runs | Verb::Idles | Verb::Conducts | Verb::Dances
    )
}

/// The frame of `clips`, within the first `share` of each, nearest sources
/// `y`: (clip, frame).
fn nearest_frame(
    db: &MotionDatabase,
    clips: &[usize],
    y: &Array1<f64>,
    share: f64,
) -> (usize, f64) {
    let mut best = (f64::INFINITY, clips[0], 0usize);
    for &c in clips {
        let rows = db.clips[c].y.nrows();
        let take = ((rows as f64 * share).ceil() as usize).clamp(1, rows.max(1));
        for (f, row) in db.clips[c].y.rows().into_iter().enumerate().take(take) {
            let d: f64 = row
                .iter()
                .zip(y.iter())
                .map(|(a, b)| (a - b) * (a - b))
                .sum();
            if d < best.0 {
                best = (d, c, f);
            }
        }
    }
    (best.1, best.2 as f64)
}

/// The frame of clip `c` (database index), from `start` on, farthest from
/// its rest ([`super::action::action_profile`] between `start` and the
/// clip's last frame): a one-shot motion's peak.
fn peak_frame(db: &MotionDatabase, c: usize, start: usize) -> usize {
    let last = db.clips[c].y.nrows().saturating_sub(1);
    let start = start.min(last);
    let profile = super::action::action_profile(db, c, (start, last));
    (start..=last)
        .max_by(|&a, &b| profile[a].total_cmp(&profile[b]))
        .unwrap_or(start)
}

/// The frame of `clips` (database indices) where the root moves least over
/// ±`h` frames ([`StoryboardOptions::standing_half`]) with both toes
/// planted throughout: (clip, frame); `None` when no clip has such a frame.
fn standing_frame(db: &MotionDatabase, clips: &[usize], h: usize) -> Option<(usize, usize)> {
    let mut best: Option<(f64, usize, usize)> = None;
    for &c in clips {
        let clip = &db.clips[c];
        let n = clip.root.len().min(clip.contacts.len());
        for f in h..n.saturating_sub(h) {
            if !clip.contacts[f - h..=f + h].iter().all(|k| k[0] && k[1]) {
                continue;
            }
            let travel = (clip.root[f + h].position - clip.root[f - h].position).norm();
            if best.is_none_or(|b| travel < b.0) {
                best = Some((travel, c, f));
            }
        }
    }
    best.map(|(_, c, f)| (c, f))
}

/// Where a clip at time `t` near its end continues: the frame at least
/// `room` frames before the end whose θ is nearest θ(t).
fn loop_point(rows: &Array2<f64>, t: f64, room: f64) -> f64 {
    let here = Array1::from(sample_row(rows.view(), t));
    let last = (rows.nrows() as f64 - 1.0 - room).max(0.0) as usize;
    let mut best = (f64::INFINITY, 0usize);
    for f in 0..=last {
        let d: f64 = rows
            .row(f)
            .iter()
            .zip(here.iter())
            .skip(ROOT_PARAMS)
            .map(|(a, b)| (a - b) * (a - b))
            .sum();
        if d < best.0 {
            best = (d, f);
        }
    }
    best.1 as f64
}

/// Mean horizontal speed of a clip's root path, metres per frame (the
/// library is resampled to the storyboard's frame rate).
fn clip_speed(root: &[RootState]) -> f64 {
    if root.len() < 2 {
        return 0.0;
    }
    let path: f64 = root
        .windows(2)
        .map(|w| (w[1].position - w[0].position).norm())
        .sum();
    path / (root.len() - 1) as f64
}
