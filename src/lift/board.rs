//! Lifting a storyboard's drawn figures to key poses (brief, "Lifting").
//!
//! Every figure drawn with strokes (`draws { … }`) or as an SVG sketch is
//! turned into 2D joints ([`crate::lift::figure`]), mapped into the image of
//! its panel's camera ([`frame`]) and lifted ([`crate::lift::lift`]) with
//! the character's bone lengths, the library's pose prior and the key pose
//! lifted for the same character in an earlier panel nearby. Figures given
//! as named poses are not drawings and are skipped. Figures that cannot be
//! lifted are skipped with a warning ([`report`]).
//!
//! The result is in stage terms: local rotations relative to the rest pose
//! (the convention of [`crate::animation::Track`]), the root's in stage axes
//! (Y up, +Z to the audience) with the figure's facing, and the pelvis in
//! stage metres: under a pinhole on the drawn pelvis's ray at the depth of
//! the character's stage position, under orthography on the ray through
//! the drawn pelvis at that depth.

pub mod frame;
pub mod report;

use super::camera::{LiftCamera, Projection as LiftProjection};
use super::figure::{joint_points, path_length, FigurePoints};
use super::prior::{PosePrior, PriorOptions};
use super::skeleton::LiftSkeleton;
use super::solve::{lift, LiftInput, LiftOptions, Lifted};
use crate::animation::Track;
use crate::board::{Board, Camera, Figure, FigureSource, Panel, Projection, Stroke};
use crate::diag::{Diagnostic, Warned};
use crate::mocap::Clip;
use crate::skeleton::Skeleton;
use frame::{fitted_scale, DrawingFrame, DrawnBone, PanelView, PixelMap};
use nalgebra::{UnitQuaternion, Vector2, Vector3};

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
    /// How well the pose explains the drawing and the prior, in (0, 1].
    pub confidence: f64,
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
}

impl Default for BoardLiftOptions {
    fn default() -> BoardLiftOptions {
        BoardLiftOptions {
            frame: DrawingFrame::Fitted,
            lift: LiftOptions::default(),
            coherence_seconds: 4.0,
        }
    }
}

/// Bones shorter than this share of the character's height do not set a
/// fitted drawing's scale (their drawn length is mostly the pen's wobble).
const SHORTEST_SCALE_BONE: f64 = 0.04;
/// A bone drawn this much longer than it is (as a fraction) is reported:
/// hand-drawn figures are seldom truer than that.
const OVERLONG: f64 = 0.10;
/// Nearest a pelvis may be in front of a pinhole camera, metres.
const NEAREST_DEPTH: f64 = 0.1;
/// Largest drawing, as a multiple of a [`DrawingFrame::Panel`]'s size.
const LARGEST_DRAWING: f64 = 1000.0;

/// Lifts every drawn figure of `board` with the default settings.
pub fn lift_board(board: &Board, prior: Option<&PosePrior>) -> Warned<Vec<KeyPose>> {
    lift_board_with(board, prior, &BoardLiftOptions::default())
}

/// Lifts every drawn figure of `board`, in panel order. The prior is used
/// for characters whose joint tree it was fitted on.
pub fn lift_board_with(
    board: &Board,
    prior: Option<&PosePrior>,
    options: &BoardLiftOptions,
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
            let strokes = match &figure.source {
                FigureSource::Strokes { strokes } | FigureSource::Sketch { strokes, .. } => strokes,
                FigureSource::Pose { .. } => continue,
            };
            let Some(character) = board.cast.get(figure.character) else {
                continue;
            };
            let skeleton = &skeletons[figure.character];
            let prior = prior.filter(|p| prior_fits(p, skeleton));
            let neighbours: Vec<Vec<Vector3<f64>>> = last[figure.character]
                .iter()
                .filter(|(start, _)| panel.start - start <= options.coherence_seconds)
                .map(|(_, p)| p.clone())
                .collect();
            let job = FigureJob {
                panel,
                figure,
                strokes,
                skeleton,
                character: &character.skeleton,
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

/// Whether `prior` was fitted on a joint tree like `skeleton`'s.
fn prior_fits(prior: &PosePrior, skeleton: &LiftSkeleton) -> bool {
    let n = skeleton.len();
    prior.mean.len() == 3 * prior.bones.len()
        && prior.whiten.nrows() == prior.mean.len()
        && prior.whiten.ncols() == prior.mean.len()
        && prior
            .bones
            .iter()
            .all(|&j| j < n && skeleton.parents[j].is_some())
        && prior.library.iter().all(|p| p.len() == n)
}

/// One figure to lift and everything it needs.
struct FigureJob<'a> {
    panel: &'a Panel,
    figure: &'a Figure,
    strokes: &'a [Stroke],
    skeleton: &'a LiftSkeleton,
    character: &'a Skeleton,
    name: &'a str,
    height: f64,
    prior: Option<&'a PosePrior>,
    neighbours: &'a [Vec<Vector3<f64>>],
    previous: Option<&'a Anchor>,
    options: &'a BoardLiftOptions,
}

/// How a character's last lifted drawing was placed: a later figure of the
/// character without a pelvis, through the same camera, is read in the
/// same frame.
#[derive(Debug, Clone, PartialEq)]
struct Anchor {
    /// The panel camera it was drawn through.
    camera: Camera,
    /// Its pixels to the camera's image.
    map: PixelMap,
    /// Its lifted pelvis, stage metres.
    root: Vector3<f64>,
}

impl Anchor {
    /// Whether `camera` sees the stage as this drawing's camera did.
    fn camera_matches(&self, camera: &Camera) -> bool {
        self.camera.eye == camera.eye
            && self.camera.target == camera.target
            && self.camera.projection == camera.projection
    }
}

impl FigureJob<'_> {
    /// The key pose (panel, character and frame left for the caller) and
    /// how its drawing was placed, or `None` with the warning that says
    /// why not.
    fn lift(&self) -> Warned<Option<(KeyPose, Anchor)>> {
        let drawn = joint_points(self.strokes, self.character);
        let mut warnings = drawn.warnings;
        let value = match self.lift_points(&drawn.value, &mut warnings) {
            Ok(done) => Some(done),
            Err(d) => {
                warnings.push(d);
                None
            }
        };
        Warned { value, warnings }
    }

    fn lift_points(
        &self,
        figure: &FigurePoints,
        warnings: &mut Vec<Diagnostic>,
    ) -> Result<(KeyPose, Anchor), Diagnostic> {
        let span = self.figure.span;
        let n = self.skeleton.len();
        let well_formed = n > 0
            && figure.points.len() == n
            && self.character.joints[0].parent.is_none()
            && (1..n).all(|j| self.skeleton.parents[j].is_some_and(|p| p < j));
        if !well_formed {
            return Err(report::unusable(
                self.name,
                span,
                "its skeleton has no single root",
            ));
        }
        self.check_size(figure)?;
        let view = PanelView::of(&self.panel.camera);
        let mut figure = figure.clone();
        // The pelvis: drawn, or for a figure without one where the frame
        // puts the stage position, or where the character's previous
        // drawing through the same camera put it (its map reused).
        let synthetic = figure.points[0].is_none();
        let (pelvis, known_map) = match (figure.points[0], self.options.frame, self.previous) {
            (Some(_), _, _) => (view.to_camera(&self.stage_pelvis()), None),
            (None, DrawingFrame::Panel { width, height }, _) => {
                let pelvis = view.to_camera(&self.stage_pelvis());
                (pelvis, Some(PixelMap::panel(&view, width, height)))
            }
            (None, DrawingFrame::Fitted, Some(previous))
                if previous.camera_matches(&self.panel.camera) =>
            {
                (view.to_camera(&previous.root), Some(previous.map))
            }
            (None, DrawingFrame::Fitted, _) => return Err(report::no_pelvis(self.name, span)),
        };
        let perspective = matches!(view.projection, Projection::Perspective { .. });
        let in_front = pelvis.z.is_finite() && pelvis.z >= NEAREST_DEPTH;
        if perspective && !in_front {
            return Err(report::behind_camera(
                self.name,
                span,
                self.panel.camera.span,
            ));
        }
        if let (true, Some(map)) = (synthetic, known_map) {
            figure.points[0] = Some(map.pixel(&view.image_of(&pelvis)));
        }
        let Some(pelvis_pixel) = figure.points[0] else {
            return Err(report::no_pelvis(self.name, span));
        };
        let camera = view.lift_camera(pelvis.z);
        let bones = self.drawn_bones(&figure, synthetic);
        let mut map = match (known_map, self.options.frame) {
            (Some(map), _) => map,
            (None, DrawingFrame::Panel { width, height }) => PixelMap::panel(&view, width, height),
            (None, DrawingFrame::Fitted) => {
                let scale = fitted_scale(&bones, |_| 1.0).ok_or_else(|| {
                    report::unusable(
                        self.name,
                        span,
                        "no drawn bone is long enough to size it by",
                    )
                })?;
                PixelMap::fitted(&view, pelvis_pixel, &pelvis, scale)
            }
        };
        let (mut points, mut lifted) = self.lift_with(&figure, &map, &camera);
        if perspective && self.options.frame == DrawingFrame::Fitted && known_map.is_none() {
            // Nearer bones look longer: size the drawing again with every
            // bone's lifted depth, and lift it again.
            let depth = |b: &DrawnBone| {
                (lifted.positions[b.from].z + lifted.positions[b.to].z) / 2.0 / pelvis.z
            };
            if let Some(scale) = fitted_scale(&bones, depth).filter(|s| s.is_finite()) {
                map = PixelMap::fitted(&view, pelvis_pixel, &pelvis, scale);
                (points, lifted) = self.lift_with(&figure, &map, &camera);
            }
        }
        let finite = lifted
            .positions
            .iter()
            .chain(std::iter::once(&lifted.root))
            .all(|p| p.iter().all(|x| x.is_finite()))
            && lifted
                .local_rotations
                .iter()
                .all(|q| q.coords.iter().all(|x| x.is_finite()));
        if !finite || lifted.local_rotations.len() != n {
            return Err(report::unusable(
                self.name,
                span,
                "lifting it gave no finite pose",
            ));
        }
        warnings.extend(self.overlong(&bones, &points, &lifted, &camera));
        let root = match camera.projection {
            LiftProjection::Orthographic { .. } => {
                Vector3::new(lifted.root.x, lifted.root.y, pelvis.z)
            }
            LiftProjection::Pinhole { .. } => lifted.root,
        };
        let root = view.to_stage(&root);
        let anchor = Anchor {
            camera: self.panel.camera.clone(),
            map,
            root,
        };
        let pose = KeyPose {
            panel: 0,
            character: self.figure.character,
            frame: 0,
            rotations: lifted.local_rotations,
            root,
            drawn: figure.drawn,
            confidence: lifted.confidence,
        };
        Ok((pose, anchor))
    }

    /// Refuses figures without a size, or too large to be meant.
    fn check_size(&self, figure: &FigurePoints) -> Result<(), Diagnostic> {
        let span = self.figure.span;
        let all = figure.points.iter().flatten();
        if all.clone().any(|p| !p.iter().all(|x| x.is_finite())) {
            return Err(report::unusable(
                self.name,
                span,
                "it has points that are not numbers",
            ));
        }
        let size = figure.size();
        let reach = all.map(|p| p.amax()).fold(0.0, f64::max);
        let sized = size.is_finite() && size > 1e-9 * reach.max(1.0);
        if !sized {
            return Err(report::unusable(
                self.name,
                span,
                "all its points are at one place",
            ));
        }
        if let DrawingFrame::Panel { width, height } = self.options.frame {
            let panel = width.min(height);
            if !(panel.is_finite() && panel > 0.0) {
                return Err(report::unusable(self.name, span, "the panel has no size"));
            }
            if size > LARGEST_DRAWING * width.max(height) {
                return Err(report::unusable(
                    self.name,
                    span,
                    &format!(
                        "it is drawn {:.0} times larger than the panel",
                        size / width.max(height)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The character's pelvis at its stage position in this panel, at its
    /// rest height.
    fn stage_pelvis(&self) -> Vector3<f64> {
        let position = self
            .panel
            .stage
            .iter()
            .find(|s| s.character == self.figure.character)
            .map_or([0.0, 0.0], |s| s.position);
        let height = self.character.joints[0].offset[1] * self.height;
        Vector3::new(position[0], height, position[1])
    }

    /// Every drawn joint with its nearest drawn ancestor, where the path
    /// between them is long enough to size the drawing by (not from a
    /// pelvis that was not drawn but placed from the stage).
    fn drawn_bones(&self, figure: &FigurePoints, synthetic_pelvis: bool) -> Vec<DrawnBone> {
        let mut out = Vec::new();
        for j in 1..self.skeleton.len() {
            let Some(q) = figure.points[j] else { continue };
            let mut a = self.skeleton.parents[j];
            while let Some(p) = a {
                if figure.points[p].is_some() {
                    break;
                }
                a = self.skeleton.parents[p];
            }
            let Some(a) = a.filter(|&a| a != 0 || !synthetic_pelvis) else {
                continue;
            };
            let metres = path_length(self.character, a, j) * self.height;
            let Some(qa) = figure.points[a] else { continue };
            if metres < SHORTEST_SCALE_BONE * self.height {
                continue;
            }
            out.push(DrawnBone {
                from: a,
                to: j,
                pixels: (q - qa).norm(),
                metres,
                stroke: figure.stroke_of_bone(self.strokes, a, j),
            });
        }
        out
    }

    /// Lifts the figure's points mapped by `map`.
    fn lift_with(
        &self,
        figure: &FigurePoints,
        map: &PixelMap,
        camera: &LiftCamera,
    ) -> (Vec<Option<Vector2<f64>>>, Lifted) {
        let points: Vec<Option<Vector2<f64>>> = figure
            .points
            .iter()
            .map(|p| p.map(|q| map.image(&q)))
            .collect();
        let input = LiftInput {
            skeleton: self.skeleton,
            camera,
            points: &points,
            prior: self.prior,
            neighbours: self.neighbours,
        };
        let lifted = lift(&input, &self.options.lift);
        (points, lifted)
    }

    /// W0402 for every stroke with a bone drawn longer than it is (its
    /// worst bone), measured at the lifted depth.
    fn overlong(
        &self,
        bones: &[DrawnBone],
        points: &[Option<Vector2<f64>>],
        lifted: &Lifted,
        camera: &LiftCamera,
    ) -> Vec<Diagnostic> {
        let mut worst: Vec<(usize, &DrawnBone, f64)> = Vec::new();
        for b in bones {
            let (Some(stroke), Some(p), Some(q)) = (b.stroke, points[b.from], points[b.to]) else {
                continue;
            };
            let metres_per_unit = match camera.projection {
                LiftProjection::Orthographic { scale } => 1.0 / scale,
                LiftProjection::Pinhole { focal, .. } => {
                    (lifted.positions[b.from].z + lifted.positions[b.to].z) / 2.0 / focal
                }
            };
            let drawn = (q - p).norm() * metres_per_unit;
            if drawn <= b.metres * (1.0 + OVERLONG) {
                continue;
            }
            match worst.iter_mut().find(|(s, _, _)| *s == stroke) {
                Some(w) if w.2 / w.1.metres < drawn / b.metres => *w = (stroke, b, drawn),
                Some(_) => {}
                None => worst.push((stroke, b, drawn)),
            }
        }
        worst
            .into_iter()
            .filter_map(|(stroke, b, drawn)| {
                let s = self.strokes.get(stroke)?;
                Some(report::overlong(
                    self.name,
                    &s.limb,
                    &self.character.joints[b.to].name,
                    drawn,
                    b.metres,
                    s.span,
                ))
            })
            .collect()
    }
}

/// The pose prior of `skeleton` fitted on every `stride`-th frame of
/// `clips`, motion already on the character's joint tree (as a
/// [`crate::mocap::Library`] holds it: joints named as the skeleton's, the
/// joints without children as End Sites of their parents). Clips missing a
/// joint are left out.
pub fn prior_from_clips(skeleton: &LiftSkeleton, clips: &[&Clip], stride: usize) -> PosePrior {
    let mut poses: Vec<Vec<Vector3<f64>>> = Vec::new();
    for clip in clips {
        let Some(index) = joint_sources(skeleton, clip) else {
            continue;
        };
        for f in (0..clip.frames()).step_by(stride.max(1)) {
            let pose = clip.global_pose(f);
            let ends = clip.end_site_positions(&pose);
            poses.push(
                index
                    .iter()
                    .map(|source| match *source {
                        Source::Joint(i) => pose.positions[i],
                        Source::EndSite(k) => ends[k].1,
                    })
                    .collect(),
            );
        }
    }
    PosePrior::fit(skeleton, &poses, &PriorOptions::default())
}

/// Where a clip has a skeleton joint's position.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Source {
    /// The clip joint of that index.
    Joint(usize),
    /// The end site of that index in [`Clip::end_site_positions`].
    EndSite(usize),
}

/// Where `clip` has each joint of `skeleton`: the joint of the same name,
/// else the only end site of its parent's.
fn joint_sources(skeleton: &LiftSkeleton, clip: &Clip) -> Option<Vec<Source>> {
    let joints = &clip.skeleton.joints;
    let mut first_end = Vec::with_capacity(joints.len());
    let mut count = 0;
    for j in joints {
        first_end.push(count);
        count += j.end_sites.len();
    }
    (0..skeleton.len())
        .map(|j| {
            if let Some(i) = clip.skeleton.joint(&skeleton.names[j]) {
                return Some(Source::Joint(i));
            }
            let parent = clip.skeleton.joint(&skeleton.names[skeleton.parents[j]?])?;
            (joints[parent].end_sites.len() == 1).then(|| Source::EndSite(first_end[parent]))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_prior_from_humanoid_clips_keeps_every_joint() {
        let humanoid = crate::stdlib::humanoid();
        let rig = crate::mocap::rig::rig(humanoid, 1.7);
        let clip = Clip::rest(rig.skeleton, 1.0 / 30.0, 10);
        let skeleton = LiftSkeleton::from_skeleton(humanoid, 1.7);
        let sources = joint_sources(&skeleton, &clip).expect("every joint found");
        assert_eq!(sources.len(), skeleton.len());
        let prior = prior_from_clips(&skeleton, &[&clip], 3);
        assert!(prior_fits(&prior, &skeleton));
        // Frames 0, 3, 6, 9 with the default library stride of 8: 1 kept.
        assert_eq!(prior.library.len(), 1);
        let head_end = skeleton.names.iter().position(|n| n == "head_end").unwrap();
        let rest = humanoid.rest_positions(1.7);
        let p = prior.library[0][head_end];
        assert!(p.iter().all(|x| x.is_finite()));
        assert!(rest[head_end][1] > rest[0][1] && p.y > 0.0);
    }
}
