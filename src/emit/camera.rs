//! Panel cameras in glTF terms: a node pose (glTF cameras look along their
//! local −Z with +Y up) and a projection.

use crate::board::{Board, Camera, Projection};
use nalgebra::{UnitQuaternion, Vector3};

/// Near and far clipping distances, metres.
pub const ZNEAR: f32 = 0.01;
/// Far clipping distance, metres.
pub const ZFAR: f32 = 1000.0;
/// Width over height assumed for an orthographic view (glTF needs `xmag`).
pub const ASPECT: f32 = 16.0 / 9.0;

/// The rotation of a glTF camera node at `camera.eye` looking at
/// `camera.target`, image up towards +Y (towards −Z when looking straight
/// down or up).
pub fn look_at(camera: &Camera) -> UnitQuaternion<f64> {
    let eye = Vector3::from(camera.eye);
    let dir = Vector3::from(camera.target) - eye;
    if dir.norm() < 1e-9 {
        return UnitQuaternion::identity();
    }
    let dir = dir.normalize();
    let up = if dir.y.abs() > 0.999 {
        -Vector3::z()
    } else {
        Vector3::y()
    };
    // face_towards points local +Z along its argument; the camera's −Z must
    // point at the target.
    UnitQuaternion::face_towards(&-dir, &up)
}

/// A cut of the camera track: the time it starts and the panel it shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cut {
    /// Start time, seconds (as stored: f32).
    pub time: f32,
    /// Index into `Board::panels`.
    pub panel: usize,
}

/// The cuts of the camera track: one per panel, at strictly increasing f32
/// times (of panels starting at the same instant, the last one wins).
pub fn cuts(board: &Board) -> Vec<Cut> {
    let mut out: Vec<Cut> = Vec::with_capacity(board.panels.len());
    for (i, p) in board.panels.iter().enumerate() {
        let time = p.start as f32;
        match out.last_mut() {
            Some(last) if time <= last.time => last.panel = i,
            _ => out.push(Cut { time, panel: i }),
        }
    }
    out
}

/// The glTF camera object of a projection.
pub fn projection(projection: &Projection, name: Option<String>) -> gltf_json::Camera {
    use gltf_json::camera::{Orthographic, Perspective, Type};
    use gltf_json::validation::Checked;
    let (type_, perspective, orthographic) = match *projection {
        Projection::Perspective { fov_y } => (
            Type::Perspective,
            Some(Perspective {
                aspect_ratio: None,
                yfov: fov_y as f32,
                zfar: Some(ZFAR),
                znear: ZNEAR,
                extensions: None,
                extras: None,
            }),
            None,
        ),
        Projection::Orthographic { height } => {
            let ymag = (height / 2.0) as f32;
            (
                Type::Orthographic,
                None,
                Some(Orthographic {
                    xmag: ymag * ASPECT,
                    ymag,
                    zfar: ZFAR,
                    znear: ZNEAR,
                    extensions: None,
                    extras: None,
                }),
            )
        }
    };
    gltf_json::Camera {
        name,
        orthographic,
        perspective,
        type_: Checked::Valid(type_),
        extensions: None,
        extras: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::{FileId, Span};

    fn camera(eye: [f64; 3], target: [f64; 3]) -> Camera {
        Camera {
            eye,
            target,
            projection: Projection::Perspective { fov_y: 0.5 },
            preset: None,
            span: Span::new(FileId(0), 0, 0),
        }
    }

    #[test]
    fn the_camera_looks_along_its_negative_z() {
        for (eye, target) in [
            ([0.0, 1.6, 5.0], [0.0, 1.0, 0.0]),
            ([3.0, 2.0, -1.0], [0.5, 1.0, 0.2]),
            ([0.0, 10.0, 0.0], [0.0, 0.0, 0.0]),
        ] {
            let q = look_at(&camera(eye, target));
            let forward = q * -Vector3::z();
            let want = (Vector3::from(target) - Vector3::from(eye)).normalize();
            assert!((forward - want).norm() < 1e-9, "{forward:?} vs {want:?}");
            // No roll: the camera's right stays horizontal.
            assert!((q * Vector3::x()).y.abs() < 1e-9);
        }
    }
}
