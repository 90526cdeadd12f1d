//! Lifting a storyboard's drawn figures to key poses (brief, "Lifting").
//!
//! Every figure drawn with strokes (`draws { … }`) or as an SVG sketch is
//! turned into 2D joints ([`crate::lift::figure`]), mapped into the image of
//! its panel's camera ([`frame`]) and lifted ([`crate::lift::lift`]) with
//! the character's bone lengths, the library's pose prior ([`clips`]) and
//! the key pose lifted for the same character in an earlier panel nearby
//! (one figure at a time: `job`). A figure without a pelvis (only the arms
//! drawn) is read in the frame of the character's previous drawing through
//! the same camera, its pelvis where that one's was lifted. Figures given
//! as named poses are not drawings and are skipped. Figures that cannot be
//! lifted are skipped with a warning ([`report`]).
//!
//! The result is in stage terms: local rotations relative to the rest pose
//! (the convention of [`crate::animation::Track`]), the root's in stage axes
//! (Y up, +Z to the audience) with the figure's facing, and the pelvis in
//! stage metres: under a pinhole on the drawn pelvis's ray at the depth of
//! the character's stage position, under orthography on the ray through
//! the drawn pelvis at that depth.

pub mod body;
pub mod clips;
pub mod frame;
mod job;
pub mod report;

pub use body::fit_bodies;
pub use clips::{prior_from_clips, prior_from_clips_with};

use super::prior::PosePrior;
use super::skeleton::LiftSkeleton;
use super::solve::LiftOptions;
use crate::animation::Track;
use crate::board::{Board, FigureSource, Panel};
use crate::diag::Warned;
use crate::mocap::proportions::Proportions;
use crate::skeleton::Skeleton;
use frame::DrawingFrame;
use job::{Anchor, FigureJob};
use nalgebra::{UnitQuaternion, Vector3};

/// A key pose lifted from one drawn figure.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyPose {
    /// Index into `board.panels`.
    pub panel: usize,
    /// Index into `board.cast`.
    pub character: usize,
    /// The panel's start frame.
    pub frame: u64,
    /// Local rotation of every joint of the character's skeleton relative
    /// to its rest pose (the convention of [`crate::animation::Track`]);
    /// the root's is in stage axes (Y up, +Z to the audience) and includes
    /// the figure's facing.
    pub rotations: Vec<UnitQuaternion<f64>>,
    /// The pelvis position in stage coordinates, metres.
    pub root: Vector3<f64>,
    /// Which joints were drawn.
    pub drawn: Vec<bool>,
    /// Which drawn joints the drawing marked with a point of their own
    /// (see [`crate::lift::figure::FigurePoints::marked`]).
    pub marked: Vec<bool>,
    /// How well the pose explains the drawing and the prior, in (0, 1].
    pub confidence: f64,
    /// Every joint's bone length as lifted, metres (0 at the root): the
    /// character's, unless the lengths were fitted to the drawing.
    pub lengths: Vec<f64>,
    /// Every joint's bone as drawn, metres at its lifted depth (`None`
    /// where the joint or its parent has no point): a bone is at least as
    /// long as it is drawn, and as long where it is drawn across the view.
    pub drawn_lengths: Vec<Option<f64>>,
}

impl KeyPose {
    /// World position (stage metres) of every joint, for the character's
    /// `skeleton` scaled to `height` (as [`crate::animation::Track::world_positions`]).
    pub fn positions(&self, skeleton: &Skeleton, height: f64) -> Vec<Vector3<f64>> {
        let n = skeleton.joints.len();
        let track = Track {
            character: self.character,
            joints: n,
            root: vec![[self.root.x, self.root.y, self.root.z]],
            rotations: (0..n)
                .map(|j| {
                    let q = self
                        .rotations
                        .get(j)
                        .copied()
                        .unwrap_or_else(UnitQuaternion::identity);
                    [q.i, q.j, q.k, q.w]
                })
                .collect(),
        };
        track
            .world_positions(skeleton, height, 0)
            .into_iter()
            .map(Vector3::from)
            .collect()
    }
}

/// Settings of [`lift_board_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoardLiftOptions {
    /// How drawings relate to the camera's picture.
    pub frame: DrawingFrame,
    /// The lifter's settings.
    pub lift: LiftOptions,
    /// A character's key pose lifted at most this many seconds before a
    /// panel starts is passed to the lifter as a neighbour.
    pub coherence_seconds: f64,
    /// Fit the bone lengths of figures drawn on a canvas (near the
    /// character's proportions and stature) instead of holding them.
    pub fit_lengths: bool,
    /// How one body is fitted per character from the first lift.
    pub body: body::BodyFitOptions,
}

impl Default for BoardLiftOptions {
    fn default() -> BoardLiftOptions {
        BoardLiftOptions {
            frame: DrawingFrame::Fitted,
            lift: LiftOptions::default(),
            coherence_seconds: 4.0,
            fit_lengths: true,
            body: body::BodyFitOptions::default(),
        }
    }
}

/// Lifts every drawn figure of `board` with the default settings.
pub fn lift_board(board: &Board, prior: Option<&PosePrior>) -> Warned<Vec<KeyPose>> {
    lift_board_with(board, prior, &BoardLiftOptions::default())
}

/// A board whose characters have the bodies fitted to their drawings, and
/// the key poses lifted with those bodies.
#[derive(Debug, Clone, PartialEq)]
pub struct FittedBoard {
    /// The board with the fitted skeletons (the input's where nothing was
    /// fitted).
    pub board: Board,
    /// The key poses, lifted with `board`'s skeletons.
    pub keys: Vec<KeyPose>,
}

/// Lifts every drawn figure of `board`, fitting one body per character
/// drawn on a canvas ([`body`]): a first lift with free lengths, the
/// lengths pooled over the character's drawings, and a second lift with
/// the pooled lengths held.
///
/// With the library performers' `proportions`, strokes place the joints
/// they do not mark by those bone lengths (in both passes). The lifted
/// bones keep the character's lengths in the first pass; the fitted body
/// has the performers' shape where the drawings mark enough bones (see
/// [`body`]). (Giving sketched bones the performers' lengths in the first
/// pass was tried and was worse on the DEV-TRAIN validation split: sketch
/// N30 panel 132.0 mm against 108.2.)
pub fn lift_board_fitted(
    board: &Board,
    prior: Option<&PosePrior>,
    proportions: Option<&Proportions>,
    options: &BoardLiftOptions,
) -> Warned<FittedBoard> {
    let free = vec![first_pass_sigma(options); board.cast.len()];
    let placed = placement(board, proportions);
    let first = lift_board_in_context(board, prior, options, None, &placed, &free);
    let on_canvas = board.panels.iter().any(|p| p.canvas.is_some());
    if !(options.fit_lengths && on_canvas) {
        return Warned {
            value: FittedBoard {
                board: board.clone(),
                keys: first.value,
            },
            warnings: first.warnings,
        };
    }
    let (fitted, which) = fit_bodies(board, &first.value, proportions, &options.body)
        .unwrap_or_else(|| (board.clone(), vec![false; board.cast.len()]));
    // A character with a fitted body is lifted again with it held; one
    // whose drawings mark too few bones (sketches) keeps fitting each
    // figure's lengths, closer to the declared ones
    // ([`body::BodyFitOptions::unfitted_length_sigma`]).
    // A character drawn fewer times than a body needs keeps its declared
    // lengths, as a single drawing always has.
    let drawings = |c: usize| body::canvas_keys(board, &first.value, c).count();
    let free: Vec<Option<f64>> = which
        .iter()
        .enumerate()
        .map(|(c, &fitted)| {
            (!fitted && drawings(c) >= options.body.min_drawings)
                .then_some(options.body.unfitted_length_sigma)
        })
        .collect();
    // The second pass sees each figure's next key of the first pass beside
    // its previous one, so a sign is chosen between both neighbours.
    let placed = placement(&fitted, proportions);
    let second = lift_board_in_context(&fitted, prior, options, Some(&first.value), &placed, &free);
    Warned {
        value: FittedBoard {
            board: fitted,
            keys: second.value,
        },
        warnings: second.warnings,
    }
}

/// Lifts every drawn figure of `board`, in panel order. The prior is used
/// for characters whose joint tree it was fitted on.
pub fn lift_board_with(
    board: &Board,
    prior: Option<&PosePrior>,
    options: &BoardLiftOptions,
) -> Warned<Vec<KeyPose>> {
    let free = vec![first_pass_sigma(options); board.cast.len()];
    lift_board_in_context(board, prior, options, None, &placement(board, None), &free)
}

/// How loosely the first pass holds the bone lengths of figures on a
/// canvas: the approximate lengths' spread, `None` (held) when lengths are
/// not fitted.
fn first_pass_sigma(options: &BoardLiftOptions) -> Option<f64> {
    options
        .fit_lengths
        .then_some(options.lift.approximate.length_sigma)
}

/// Per character, the skeleton its strokes place unmarked joints by: its
/// own, with the bones `proportions` shows at the performers' lengths.
fn placement(board: &Board, proportions: Option<&Proportions>) -> Vec<Skeleton> {
    board
        .cast
        .iter()
        .map(|c| match proportions {
            Some(p) => p.apply(&c.skeleton, crate::stdlib::humanoid()),
            None => c.skeleton.clone(),
        })
        .collect()
}

/// [`lift_board_with`], each figure also given the first of `context`'s
/// keys of its character in a later panel (within the coherence window) as
/// a neighbour, its strokes' unmarked joints placed by the bone lengths of
/// the character's `placement` skeleton, the bone lengths of each character
/// with a spread in `free` (1σ log-ratio) fitted to each drawing on a
/// canvas.
fn lift_board_in_context(
    board: &Board,
    prior: Option<&PosePrior>,
    options: &BoardLiftOptions,
    context: Option<&[KeyPose]>,
    placement: &[Skeleton],
    free: &[Option<f64>],
) -> Warned<Vec<KeyPose>> {
    let skeletons: Vec<LiftSkeleton> = board
        .cast
        .iter()
        .map(|c| LiftSkeleton::from_skeleton(&c.skeleton, c.height))
        .collect();
    // The last key pose of each character: its panel's start and positions.
    let mut last: Vec<Option<(f64, Vec<Vector3<f64>>)>> = vec![None; board.cast.len()];
    let mut anchors: Vec<Option<Anchor>> = vec![None; board.cast.len()];
    let mut poses = Vec::new();
    let mut warnings = Vec::new();
    for (index, panel) in board.panels.iter().enumerate() {
        for figure in &panel.figures {
            let free = free.get(figure.character).copied().flatten();
            let options = &panel_options(panel, options, free);
            let strokes = match &figure.source {
                FigureSource::Strokes { strokes } | FigureSource::Sketch { strokes, .. } => strokes,
                FigureSource::Pose { .. } => continue,
            };
            let Some(character) = board.cast.get(figure.character) else {
                continue;
            };
            let skeleton = &skeletons[figure.character];
            let prior = prior.filter(|p| prior_fits(p, skeleton));
            let next = context.and_then(|keys| {
                keys.iter().find(|k| {
                    let later = &board.panels[k.panel];
                    k.character == figure.character
                        && k.panel > index
                        && later.start - panel.start <= options.coherence_seconds
                })
            });
            let neighbours: Vec<Vec<Vector3<f64>>> = last[figure.character]
                .iter()
                .filter(|(start, _)| panel.start - start <= options.coherence_seconds)
                .map(|(_, p)| p.clone())
                .chain(next.map(|k| k.positions(&character.skeleton, character.height)))
                .collect();
            let job = FigureJob {
                panel,
                figure,
                strokes,
                skeleton,
                character: &character.skeleton,
                placement: placement
                    .get(figure.character)
                    .unwrap_or(&character.skeleton),
                name: &character.name,
                height: character.height,
                prior,
                neighbours: &neighbours,
                previous: anchors[figure.character].as_ref(),
                options,
            };
            let lifted = job.lift();
            warnings.extend(lifted.warnings);
            if let Some((pose, anchor)) = lifted.value {
                anchors[figure.character] = Some(anchor);
                let key = KeyPose {
                    panel: index,
                    character: figure.character,
                    frame: panel.start_frame,
                    ..pose
                };
                last[figure.character] = Some((
                    panel.start,
                    key.positions(&character.skeleton, character.height),
                ));
                poses.push(key);
            }
        }
    }
    Warned {
        value: poses,
        warnings,
    }
}

/// The settings for the figures of `panel`: a panel with a canvas is read
/// through its camera's picture, where the drawing's size says how tall the
/// figure is, so the bone lengths are fitted to it (near the character's
/// proportions and stature, 1σ log-ratio `free`) instead of held.
fn panel_options(panel: &Panel, options: &BoardLiftOptions, free: Option<f64>) -> BoardLiftOptions {
    match panel.canvas {
        Some([width, height]) => BoardLiftOptions {
            frame: DrawingFrame::Panel { width, height },
            lift: match free {
                Some(sigma) => {
                    let mut lift = options.lift.with_approximate_lengths();
                    lift.refine.length_sigma = sigma;
                    lift
                }
                None => options.lift,
            },
            ..*options
        },
        None => *options,
    }
}

/// Whether `prior` was fitted on a joint tree like `skeleton`'s: the same
/// bones, and library poses of as many joints.
pub(crate) fn prior_fits(prior: &PosePrior, skeleton: &LiftSkeleton) -> bool {
    let n = skeleton.len();
    let bones: Vec<usize> = (1..n)
        .filter(|&j| skeleton.offsets[j].norm() > 1e-9)
        .collect();
    prior.bones == bones
        && prior.mean.len() == 3 * bones.len()
        && prior.whiten.nrows() == prior.mean.len()
        && prior.whiten.ncols() == prior.mean.len()
        && prior.library.iter().all(|p| p.len() == n)
}
