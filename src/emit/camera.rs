//! Panel cameras in glTF terms: a node pose (glTF cameras look along their
//! local −Z with +Y up) and a projection.

use crate::animation::CameraFrame;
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

/// How long before a cut the outgoing shot's last pose is held, seconds: a
/// linear sampler then jumps at the cut instead of sliding into it.
pub const CUT_HOLD: f64 = 1e-3;

/// One glTF camera node's animation: keys at strictly increasing f32 times.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraKeys {
    /// The panels (indices into `Board::panels`) the node shows, in order.
    pub panels: Vec<usize>,
    /// The projection of the node's camera object.
    pub projection: Projection,
    /// When the node is the one to look through, seconds: [start, end).
    pub span: [f64; 2],
    pub times: Vec<f32>,
    pub translations: Vec<[f32; 3]>,
    /// Unit quaternions [x, y, z, w], each in the hemisphere of the one
    /// before.
    pub rotations: Vec<[f32; 4]>,
    /// The vertical field of view at each key, for a zoom that core glTF
    /// cannot animate (written to the node's `extras`).
    pub fov: Vec<f32>,
}

/// The camera nodes of a framed camera track: one node when every frame
/// has the same projection, otherwise one per cut (core glTF cannot animate
/// a projection). Keys at every frame, and at each cut the outgoing pose
/// held until just before it.
pub fn keyed(track: &[CameraFrame], fps: u32) -> Vec<CameraKeys> {
    if track.is_empty() {
        return Vec::new();
    }
    let fps = f64::from(fps.max(1));
    let end = track.len() as f64 / fps;
    let one = track.iter().all(|c| c.projection == track[0].projection);
    // Runs of frames showing one panel.
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for (k, c) in track.iter().enumerate() {
        match runs.last_mut() {
            Some((start, _)) if track[*start].panel == c.panel => {}
            _ => runs.push((k, c.panel)),
        }
    }
    let bounds: Vec<(usize, usize)> = runs
        .iter()
        .enumerate()
        .map(|(i, &(start, _))| (start, runs.get(i + 1).map_or(track.len(), |r| r.0)))
        .collect();
    let groups: Vec<Vec<(usize, usize)>> = if one {
        vec![bounds]
    } else {
        bounds.into_iter().map(|b| vec![b]).collect()
    };
    groups
        .into_iter()
        .map(|runs| {
            let mut keys = CameraKeys {
                panels: runs.iter().map(|&(a, _)| track[a].panel).collect(),
                projection: track[runs[0].0].projection,
                span: [
                    runs[0].0 as f64 / fps,
                    runs.last().map_or(end, |r| r.1 as f64 / fps),
                ],
                times: Vec::new(),
                translations: Vec::new(),
                rotations: Vec::new(),
                fov: Vec::new(),
            };
            let mut previous = [0.0f32, 0.0, 0.0, 1.0];
            for (i, &(a, b)) in runs.iter().enumerate() {
                if i > 0 {
                    let held = keys.translations.len().checked_sub(1);
                    if let Some(h) = held {
                        let (t, r, f) = (keys.translations[h], keys.rotations[h], keys.fov[h]);
                        keys.push((a as f64 / fps - CUT_HOLD) as f32, t, r, f);
                    }
                }
                for (k, c) in track.iter().enumerate().take(b).skip(a) {
                    let q = look_at_points(c.eye, c.target).into_inner().coords;
                    let q = hemisphere([q.x, q.y, q.z, q.w], previous);
                    previous = q;
                    let fov = match c.projection {
                        Projection::Perspective { fov_y } => fov_y as f32,
                        Projection::Orthographic { .. } => 0.0,
                    };
                    keys.push((k as f64 / fps) as f32, c.eye.map(|v| v as f32), q, fov);
                }
            }
            keys
        })
        .collect()
}

impl CameraKeys {
    /// Adds a key unless it would not come strictly after the last.
    fn push(&mut self, time: f32, t: [f32; 3], r: [f32; 4], fov: f32) {
        if self.times.last().is_some_and(|&last| time <= last) {
            return;
        }
        self.times.push(time);
        self.translations.push(t);
        self.rotations.push(r);
        self.fov.push(fov);
    }
}

/// `q` as f32, unit length, on the side of `previous`.
fn hemisphere(q: [f64; 4], previous: [f32; 4]) -> [f32; 4] {
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-12);
    let dot: f64 = q.iter().zip(previous).map(|(a, b)| a * f64::from(b)).sum();
    let s = if dot < 0.0 { -1.0 } else { 1.0 };
    q.map(|v| (s * v / n) as f32)
}

/// [`look_at`] of an eye and a target.
pub fn look_at_points(eye: [f64; 3], target: [f64; 3]) -> UnitQuaternion<f64> {
    look_at(&Camera {
        eye,
        target,
        projection: Projection::Perspective { fov_y: 0.5 },
        preset: None,
        span: crate::source::Span::new(crate::source::FileId(0), 0, 0),
    })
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
