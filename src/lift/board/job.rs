//! Lifting one drawn figure of a panel: its strokes to 2D joints, into the
//! camera's image, through the lifter, back to stage terms.

use super::frame::{fitted_scale, DrawingFrame, DrawnBone, PanelView, PixelMap};
use super::report;
use super::{BoardLiftOptions, KeyPose};
use crate::board::{Camera, Figure, Panel, Projection, Stroke};
use crate::diag::{Diagnostic, Warned};
use crate::lift::camera::{LiftCamera, Projection as LiftProjection};
use crate::lift::figure::{joint_points, path_length, FigurePoints};
use crate::lift::prior::{facing, PosePrior};
use crate::lift::skeleton::LiftSkeleton;
use crate::lift::solve::{lift, LiftInput, Lifted};
use crate::skeleton::Skeleton;
use nalgebra::{Vector2, Vector3};

/// Bones shorter than this share of the character's height do not set a
/// fitted drawing's scale (their drawn length is mostly the pen's wobble).
const SHORTEST_SCALE_BONE: f64 = 0.04;
/// A bone drawn this much longer than it is (as a fraction) is reported:
/// hand-drawn figures are seldom truer than that.
const OVERLONG: f64 = 0.10;
/// Nearest a pelvis may be in front of a pinhole camera, metres.
const NEAREST_DEPTH: f64 = 0.1;
/// A lifted figure facing more than this many degrees away from the stated
/// facing is reported (W0407).
const FACING_CONTRADICTION: f64 = 60.0;
/// Largest drawing, as a multiple of a [`DrawingFrame::Panel`]'s size.
const LARGEST_DRAWING: f64 = 1000.0;

/// One figure to lift and everything it needs.
pub(super) struct FigureJob<'a> {
    pub(super) panel: &'a Panel,
    pub(super) figure: &'a Figure,
    pub(super) strokes: &'a [Stroke],
    pub(super) skeleton: &'a LiftSkeleton,
    pub(super) character: &'a Skeleton,
    /// The bone lengths a stroke places unmarked joints by: the character's,
    /// or the library performers' where the library shows them.
    pub(super) placement: &'a Skeleton,
    pub(super) name: &'a str,
    pub(super) height: f64,
    pub(super) prior: Option<&'a PosePrior>,
    pub(super) neighbours: &'a [Vec<Vector3<f64>>],
    pub(super) previous: Option<&'a Anchor>,
    pub(super) options: &'a BoardLiftOptions,
}

/// How a character's last lifted drawing was placed: a later figure of the
/// character without a pelvis, through the same camera, is read in the
/// same frame.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Anchor {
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
    pub(super) fn lift(&self) -> Warned<Option<(KeyPose, Anchor)>> {
        let drawn = joint_points(self.strokes, self.placement);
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
        warnings.extend(self.contradicted_facing(&lifted, &camera));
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
        let drawn_lengths = self.drawn_lengths(&points, &lifted, &camera);
        let pose = KeyPose {
            panel: 0,
            character: self.figure.character,
            frame: 0,
            rotations: lifted.local_rotations,
            root,
            drawn: figure.drawn,
            marked: figure.marked,
            confidence: lifted.confidence,
            drawn_lengths,
            lengths: lifted.lengths,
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

    /// The stage direction the character faces at the panel's start, when
    /// the storyboard states it.
    fn stated_facing(&self) -> Option<Vector3<f64>> {
        let stage = self
            .panel
            .stage
            .iter()
            .find(|s| s.character == self.figure.character && s.facing_stated)?;
        Some(Vector3::new(stage.facing.sin(), 0.0, stage.facing.cos()))
    }

    /// W0407 when the lifted figure faces more than [`FACING_CONTRADICTION`]
    /// away from the stated facing.
    fn contradicted_facing(&self, lifted: &Lifted, camera: &LiftCamera) -> Option<Diagnostic> {
        let stated = self.stated_facing()?;
        let world = lifted.world_positions(camera);
        let forward = facing(self.skeleton, &world, &Vector3::y())?;
        let angle = forward.dot(&stated).clamp(-1.0, 1.0).acos().to_degrees();
        (angle > FACING_CONTRADICTION)
            .then(|| report::facing_contradicted(self.name, self.figure.span, self.panel, angle))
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
            marked: &figure.marked,
            prior: self.prior,
            neighbours: self.neighbours,
            facing: self.stated_facing().map(|f| camera.rotation * f),
        };
        let lifted = lift(&input, &self.options.lift);
        (points, lifted)
    }

    /// Every bone drawn with both its ends, in metres at its lifted depth.
    fn drawn_lengths(
        &self,
        points: &[Option<Vector2<f64>>],
        lifted: &Lifted,
        camera: &LiftCamera,
    ) -> Vec<Option<f64>> {
        (0..self.skeleton.len())
            .map(|j| {
                let p = self.skeleton.parents[j]?;
                let (a, b) = (points[p]?, points[j]?);
                Some((b - a).norm() * metres_per_unit(camera, lifted, p, j))
            })
            .collect()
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
            let drawn = (q - p).norm() * metres_per_unit(camera, lifted, b.from, b.to);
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

/// Metres per lift image unit at the mean lifted depth of joints `a` and `b`.
fn metres_per_unit(camera: &LiftCamera, lifted: &Lifted, a: usize, b: usize) -> f64 {
    match camera.projection {
        LiftProjection::Orthographic { scale } => 1.0 / scale,
        LiftProjection::Pinhole { focal, .. } => {
            (lifted.positions[a].z + lifted.positions[b].z) / 2.0 / focal
        }
    }
}
