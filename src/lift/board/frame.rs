//! A panel camera as the lifter sees it, and how a drawing's pixels become
//! points of its image.
//!
//! The camera's axes are those of the storyboard sheet
//! (`sheet::project::through_camera`): it looks from `eye` to `target`,
//! its image right is `forward × Y` (`forward × −Z` looking straight down
//! or up) and its image down is `forward × right`. Lift image coordinates
//! are metres for an orthographic camera and `(x/z, y/z)` (focal length 1)
//! for a pinhole, x right and y down.
//!
//! Drawings written in a storyboard are usually not drawn to the camera's
//! frame (a full figure in a medium shot, an SVG of any size), so by
//! default a drawing is [`DrawingFrame::Fitted`]: its pelvis is put where
//! the camera sees the character's stage position and its size follows
//! from the character's bone lengths. [`DrawingFrame::Panel`] reads the
//! pixels as the camera's picture itself, exactly as the sheet projects
//! poses into it.

use super::super::camera::{LiftCamera, Projection as LiftProjection};
use crate::board::{Camera, Projection};
use nalgebra::{Matrix3, Vector2, Vector3};

/// How a drawing's pixels relate to the panel camera's picture.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum DrawingFrame {
    /// The drawing is placed and scaled to fit: the drawn pelvis is where
    /// the camera sees the character's pelvis at its stage position (rest
    /// height), and the pixels per metre are those at which the drawn bones
    /// fit the character's (the largest ratio of drawn length to bone
    /// length, a limb far longer than all others excepted).
    Fitted,
    /// The drawing is the camera's picture, `width` × `height` pixels (y
    /// down): a point at unit coordinates (u, v) of
    /// `sheet::project::through_camera` (with aspect `width / height`) is
    /// at pixel (u · width, v · height).
    Panel {
        /// Width of the picture, pixels.
        width: f64,
        /// Height of the picture, pixels.
        height: f64,
    },
}

/// A panel camera's pose and projection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PanelView {
    /// The camera centre, stage metres.
    pub eye: Vector3<f64>,
    /// Stage-to-camera rotation: rows are the image right, image down and
    /// viewing direction in stage axes.
    pub rotation: Matrix3<f64>,
    /// The panel's projection.
    pub projection: Projection,
}

impl PanelView {
    /// The view of a panel camera (axes as the sheet's).
    pub fn of(camera: &Camera) -> PanelView {
        let eye = Vector3::from(camera.eye);
        let [right, up, forward] = camera.axes();
        let down = -up;
        PanelView {
            eye,
            rotation: Matrix3::from_rows(&[
                right.transpose(),
                down.transpose(),
                forward.transpose(),
            ]),
            projection: camera.projection,
        }
    }

    /// A stage point in camera coordinates.
    pub fn to_camera(&self, stage: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * (stage - self.eye)
    }

    /// A camera-frame point in stage coordinates.
    pub fn to_stage(&self, camera: &Vector3<f64>) -> Vector3<f64> {
        self.eye + self.rotation.transpose() * camera
    }

    /// The lift camera for a figure whose pelvis is `pelvis_depth` metres in
    /// front of the camera (used by the pinhole only).
    pub fn lift_camera(&self, pelvis_depth: f64) -> LiftCamera {
        LiftCamera {
            rotation: self.rotation,
            projection: match self.projection {
                Projection::Perspective { .. } => LiftProjection::Pinhole {
                    focal: 1.0,
                    pelvis_depth,
                },
                Projection::Orthographic { .. } => LiftProjection::Orthographic { scale: 1.0 },
            },
        }
    }

    /// The lift image point of a camera-frame point.
    pub fn image_of(&self, p: &Vector3<f64>) -> Vector2<f64> {
        match self.projection {
            Projection::Perspective { .. } => Vector2::new(p.x / p.z, p.y / p.z),
            Projection::Orthographic { .. } => Vector2::new(p.x, p.y),
        }
    }
}

/// Pixels to lift image points: `image = anchor_image + (q − anchor_pixel) · per_pixel`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelMap {
    /// The pixel that maps to `anchor_image`.
    pub anchor_pixel: Vector2<f64>,
    /// Its image point.
    pub anchor_image: Vector2<f64>,
    /// Image units per pixel (the same across and down).
    pub per_pixel: f64,
}

impl PixelMap {
    /// The image point of pixel `q`.
    pub fn image(&self, q: &Vector2<f64>) -> Vector2<f64> {
        self.anchor_image + (q - self.anchor_pixel) * self.per_pixel
    }

    /// The pixel of image point `image` (the inverse of [`PixelMap::image`]).
    pub fn pixel(&self, image: &Vector2<f64>) -> Vector2<f64> {
        self.anchor_pixel + (image - self.anchor_image) / self.per_pixel
    }

    /// The map of a drawing that is the camera's `width` × `height` picture.
    pub fn panel(view: &PanelView, width: f64, height: f64) -> PixelMap {
        let per_pixel = match view.projection {
            Projection::Perspective { fov_y } => 2.0 * (fov_y / 2.0).tan().max(1e-6) / height,
            Projection::Orthographic { height: h } => h.max(2e-6) / height,
        };
        PixelMap {
            anchor_pixel: Vector2::new(width / 2.0, height / 2.0),
            anchor_image: Vector2::zeros(),
            per_pixel,
        }
    }

    /// The map of a fitted drawing: `pelvis_pixel` goes to the image of the
    /// camera-frame point `pelvis`, `pixels_per_metre` at its depth.
    pub fn fitted(
        view: &PanelView,
        pelvis_pixel: Vector2<f64>,
        pelvis: &Vector3<f64>,
        pixels_per_metre: f64,
    ) -> PixelMap {
        let metres_per_unit = match view.projection {
            Projection::Perspective { .. } => pelvis.z,
            Projection::Orthographic { .. } => 1.0,
        };
        PixelMap {
            anchor_pixel: pelvis_pixel,
            anchor_image: view.image_of(pelvis),
            per_pixel: 1.0 / (pixels_per_metre * metres_per_unit),
        }
    }
}

/// One drawn distance the scale is read from: two joints with points, the
/// second below the first in the tree, their distance in pixels, the
/// length of the path between them on the character (metres) and the
/// stroke that drew it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrawnBone {
    /// The upper joint (nearest ancestor with a point).
    pub from: usize,
    /// The lower joint.
    pub to: usize,
    /// Drawn length, pixels.
    pub pixels: f64,
    /// Length on the character, metres.
    pub metres: f64,
    /// The stroke that drew it, if known.
    pub stroke: Option<usize>,
}

/// How much longer than every other stroke allows a stroke must be drawn
/// before the fitted scale ignores it (and its bones are reported).
pub const OUTLIER_RATIO: f64 = 1.15;

/// Pixels per metre of a fitted drawing from its bones (each weighed by
/// `depth_factor`, its depth over the pelvis depth, 1 under orthography):
/// the largest ratio of drawn to true length, but the second largest
/// stroke's when the largest is more than [`OUTLIER_RATIO`] above it.
/// `None` without a bone of any length.
pub fn fitted_scale(bones: &[DrawnBone], depth_factor: impl Fn(&DrawnBone) -> f64) -> Option<f64> {
    let mut per_stroke: Vec<(Option<usize>, f64)> = Vec::new();
    for b in bones {
        let r = b.pixels / b.metres * depth_factor(b);
        if !(r.is_finite() && r > 0.0) {
            continue;
        }
        match per_stroke.iter_mut().find(|(s, _)| *s == b.stroke) {
            Some(entry) => entry.1 = entry.1.max(r),
            None => per_stroke.push((b.stroke, r)),
        }
    }
    per_stroke.sort_by(|a, b| b.1.total_cmp(&a.1));
    match per_stroke.as_slice() {
        [] => None,
        [(_, only)] => Some(*only),
        [(_, first), (_, second), ..] => Some(if *first > OUTLIER_RATIO * second {
            *second
        } else {
            *first
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::{FileId, Span};

    fn camera(projection: Projection, eye: [f64; 3], target: [f64; 3]) -> Camera {
        Camera {
            eye,
            target,
            projection,
            preset: None,
            span: Span::new(FileId(0), 0, 0),
        }
    }

    #[test]
    fn panel_pixels_invert_the_sheet_projection() {
        use crate::sheet::project::{through_camera, Pose};
        let (w, h) = (1280.0, 720.0);
        for projection in [
            Projection::Perspective { fov_y: 0.6 },
            Projection::Orthographic { height: 3.0 },
        ] {
            for (eye, target) in [
                ([1.0, 1.6, 5.0], [0.0, 1.0, 0.0]),
                ([0.0, 9.0, 0.1], [0.0, 0.0, 0.0]),
            ] {
                let cam = camera(projection, eye, target);
                let p = [0.3, 1.2, -0.4];
                let sheet = through_camera(
                    &cam,
                    &[Pose {
                        character: 0,
                        joints: vec![p],
                        bones: vec![],
                    }],
                    w / h,
                );
                let [u, v] = sheet.figures[0].points[0].expect("in front");
                let view = PanelView::of(&cam);
                let map = PixelMap::panel(&view, w, h);
                let image = map.image(&Vector2::new(u * w, v * h));
                let want = view.image_of(&view.to_camera(&Vector3::from(p)));
                assert!((image - want).norm() < 1e-9, "{image} vs {want}");
            }
        }
    }

    #[test]
    fn the_camera_is_a_rotation_and_round_trips() {
        let view = PanelView::of(&camera(
            Projection::Perspective { fov_y: 0.5 },
            [3.0, 2.0, 4.0],
            [0.0, 1.0, 0.0],
        ));
        assert!((view.rotation.determinant() - 1.0).abs() < 1e-12);
        let p = Vector3::new(0.2, 0.9, -0.3);
        assert!((view.to_stage(&view.to_camera(&p)) - p).norm() < 1e-12);
        // The target is straight ahead, stage up is image up.
        let t = view.to_camera(&Vector3::new(0.0, 1.0, 0.0));
        assert!(t.x.abs() < 1e-12 && t.y.abs() < 1e-12 && t.z > 0.0);
        assert!(view.to_camera(&Vector3::new(0.0, 2.0, 0.0)).y < t.y);
    }

    #[test]
    fn a_stroke_far_longer_than_the_others_does_not_set_the_scale() {
        let bone = |stroke, pixels| DrawnBone {
            from: 0,
            to: 1,
            pixels,
            metres: 1.0,
            stroke: Some(stroke),
        };
        let bones = [bone(0, 100.0), bone(1, 98.0), bone(2, 60.0)];
        assert_eq!(fitted_scale(&bones, |_| 1.0), Some(100.0));
        let bones = [bone(0, 150.0), bone(1, 98.0), bone(1, 50.0)];
        assert_eq!(fitted_scale(&bones, |_| 1.0), Some(98.0));
        assert_eq!(fitted_scale(&[], |_| 1.0), None);
    }
}
