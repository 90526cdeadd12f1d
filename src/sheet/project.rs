//! The synthesised poses at one frame, projected to 2D: through a panel
//! camera (perspective or orthographic) and from the side.

use crate::animation::Animation;
use crate::board::{Board, Camera};

/// One character's joint world positions at a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    /// Index into `Board::cast`.
    pub character: usize,
    /// World position of every joint, metres.
    pub joints: Vec<[f64; 3]>,
    /// Bones as (parent, child) joint indices.
    pub bones: Vec<(usize, usize)>,
}

/// A projected stick figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure2d {
    /// Index into `Board::cast`.
    pub character: usize,
    /// Every joint in unit coordinates of the view (0..1 across, 0..1 down);
    /// `None` behind the camera.
    pub points: Vec<Option<[f64; 2]>>,
    /// Bones as (parent, child) joint indices.
    pub bones: Vec<(usize, usize)>,
}

/// A 2D view of the cast.
#[derive(Debug, Clone, PartialEq)]
pub struct View {
    /// The figures, in cast order.
    pub figures: Vec<Figure2d>,
    /// The height of the floor in unit coordinates, when the view shows it
    /// as a line.
    pub floor: Option<f64>,
}

/// The pose of every character of `anim` at frame `k`.
pub fn poses(board: &Board, anim: &Animation, k: usize) -> Vec<Pose> {
    anim.tracks
        .iter()
        .filter(|t| k < anim.frames && t.root.len() > k)
        .filter_map(|t| {
            let c = board.cast.get(t.character)?;
            Some(Pose {
                character: t.character,
                joints: t.world_positions(&c.skeleton, c.height, k),
                bones: bones(&c.skeleton),
            })
        })
        .collect()
}

/// Every bone of `skeleton` as a (parent, child) pair.
pub fn bones(skeleton: &crate::skeleton::Skeleton) -> Vec<(usize, usize)> {
    skeleton
        .joints
        .iter()
        .enumerate()
        .filter_map(|(j, joint)| joint.parent.map(|p| (p, j)))
        .collect()
}

/// `poses` as the panel camera sees them, in a view of this width/height.
pub fn through_camera(camera: &Camera, poses: &[Pose], aspect: f64) -> View {
    let project = |p: &[f64; 3]| camera.picture(aspect, *p);
    View {
        figures: poses
            .iter()
            .map(|pose| Figure2d {
                character: pose.character,
                points: pose.joints.iter().map(project).collect(),
                bones: pose.bones.clone(),
            })
            .collect(),
        floor: None,
    }
}

/// `poses` seen from the side (from stage left, −X, the audience to the
/// right: across is +Z, up is +Y), orthographic, fitted with the floor into
/// a 16:9 view.
pub fn from_side(poses: &[Pose]) -> View {
    let (mut lo_z, mut hi_z) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut lo_y, mut hi_y) = (0.0f64, 0.0f64);
    for p in poses.iter().flat_map(|p| &p.joints) {
        lo_z = lo_z.min(p[2]);
        hi_z = hi_z.max(p[2]);
        lo_y = lo_y.min(p[1]);
        hi_y = hi_y.max(p[1]);
    }
    if lo_z > hi_z {
        return View {
            figures: Vec::new(),
            floor: Some(0.9),
        };
    }
    // A little room around the figures, and at least 2 m of height.
    let span_y = (hi_y - lo_y).max(2.0) * 1.15;
    let span_z = (hi_z - lo_z) * 1.15;
    let aspect = 16.0 / 9.0;
    let scale = (1.0 / span_y).min(aspect / span_z.max(1e-9));
    let cz = (lo_z + hi_z) / 2.0;
    let cy = (lo_y + hi_y.max(lo_y + 2.0)) / 2.0;
    let unit = |z: f64, y: f64| [0.5 + (z - cz) * scale / aspect, 0.5 - (y - cy) * scale];
    View {
        figures: poses
            .iter()
            .map(|pose| Figure2d {
                character: pose.character,
                points: pose.joints.iter().map(|p| Some(unit(p[2], p[1]))).collect(),
                bones: pose.bones.clone(),
            })
            .collect(),
        floor: Some(unit(0.0, 0.0)[1]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::board::Projection;

    fn camera(projection: Projection) -> Camera {
        Camera {
            eye: [0.0, 1.0, 5.0],
            target: [0.0, 1.0, 0.0],
            projection,
            preset: None,
            span: crate::source::Span::new(crate::source::FileId(0), 0, 0),
        }
    }

    fn point(p: [f64; 3]) -> Vec<Pose> {
        vec![Pose {
            character: 0,
            joints: vec![p],
            bones: vec![],
        }]
    }

    #[test]
    fn the_target_is_in_the_middle_and_up_is_up() {
        for proj in [
            Projection::Perspective { fov_y: 0.8 },
            Projection::Orthographic { height: 3.0 },
        ] {
            let v = through_camera(&camera(proj), &point([0.0, 1.0, 0.0]), 16.0 / 9.0);
            assert_eq!(v.figures[0].points[0], Some([0.5, 0.5]));
            let v = through_camera(&camera(proj), &point([0.5, 1.5, 0.0]), 16.0 / 9.0);
            let [u, w] = v.figures[0].points[0].unwrap();
            assert!(u > 0.5 && w < 0.5, "{u} {w}");
        }
    }

    #[test]
    fn points_behind_a_perspective_camera_are_dropped() {
        let cam = camera(Projection::Perspective { fov_y: 0.8 });
        let v = through_camera(&cam, &point([0.0, 1.0, 6.0]), 1.0);
        assert_eq!(v.figures[0].points[0], None);
    }
}
