//! Camera moves inside a panel (issue 14): push in and pull out to another
//! shot size, pan, tilt, dolly, truck, crane, zoom and orbit, each eased
//! over its time and applied on top of the panel's framed (or fixed)
//! camera, in the order written. After its end a move holds its end state.

use crate::animation::CameraFrame;
use crate::board::{CameraMove, MoveKind, Projection};
use nalgebra::{Rotation3, Unit, Vector3};

/// The steepest a tilt may turn the view, radians from the horizon.
const STEEPEST: f64 = 89.0 * std::f64::consts::PI / 180.0;

/// The panel's camera framed by another shot size (name, extent), frame by
/// frame.
pub type Reframe<'a> = &'a dyn Fn(&str, [f64; 2]) -> Option<Vec<CameraFrame>>;

/// Applies `moves` to `track`, whose frame `i` is at `start + i / fps`
/// seconds after the panel's start. `reframe(shot, extent)` gives the
/// panel's camera framed by another shot size, frame by frame (`None`:
/// the move is left out; the checker only lets framed panels reframe).
pub fn apply(
    track: &mut [CameraFrame],
    moves: &[CameraMove],
    start: f64,
    fps: f64,
    reframe: Reframe,
) {
    for m in moves {
        let other = match &m.kind {
            MoveKind::Reframe { shot, extent } => match reframe(shot, *extent) {
                Some(t) if t.len() == track.len() => Some(t),
                _ => continue,
            },
            _ => None,
        };
        for (i, frame) in track.iter_mut().enumerate() {
            let t = start + i as f64 / fps;
            let p = progress(m, t);
            *frame = moved(frame, &m.kind, p, other.as_ref().map(|o| &o[i]));
        }
    }
}

/// The eased progress of `m` at `t` seconds after the panel's start.
pub fn progress(m: &CameraMove, t: f64) -> f64 {
    let x = if m.over > 0.0 {
        (t - m.from) / m.over
    } else if t >= m.from {
        1.0
    } else {
        0.0
    };
    m.easing.apply(x)
}

fn lerp(a: Vector3<f64>, b: Vector3<f64>, p: f64) -> Vector3<f64> {
    a + (b - a) * p
}

/// The camera `c` moved by `kind` at progress `p` (`other`: the reframed
/// camera of a push or pull at this frame).
pub fn moved(c: &CameraFrame, kind: &MoveKind, p: f64, other: Option<&CameraFrame>) -> CameraFrame {
    let (mut eye, mut target) = (Vector3::from(c.eye), Vector3::from(c.target));
    let mut projection = c.projection;
    let dir = target - eye;
    let flat_right = {
        let r = dir.cross(&Vector3::y());
        if r.norm() > 1e-9 {
            r.normalize()
        } else {
            Vector3::x()
        }
    };
    let about_y =
        |angle: f64, v: Vector3<f64>| Rotation3::from_axis_angle(&Vector3::y_axis(), angle) * v;
    match kind {
        MoveKind::Reframe { .. } => {
            if let Some(o) = other {
                eye = lerp(eye, Vector3::from(o.eye), p);
                target = lerp(target, Vector3::from(o.target), p);
                projection = blend_projection(c.projection, o.projection, p);
            }
        }
        MoveKind::Pan { angle } => target = eye + about_y(angle * p, dir),
        MoveKind::Tilt { angle } => {
            let now = (dir.y / dir.norm().max(1e-12)).clamp(-1.0, 1.0).asin();
            let to = (now + angle * p).clamp(-STEEPEST, STEEPEST);
            let turn = Rotation3::from_axis_angle(&Unit::new_normalize(flat_right), to - now);
            target = eye + turn * dir;
        }
        MoveKind::Dolly { distance } => {
            let step = dir.try_normalize(1e-12).unwrap_or(-Vector3::z()) * (*distance * p);
            eye += step;
            target += step;
        }
        MoveKind::DollyTo { point } => {
            let to = lerp(eye, Vector3::from(*point), p);
            target += to - eye;
            eye = to;
        }
        MoveKind::Truck { distance } => {
            let step = flat_right * (*distance * p);
            eye += step;
            target += step;
        }
        MoveKind::Crane { distance } => eye.y += distance * p,
        MoveKind::Zoom { fov_y } => {
            projection =
                blend_projection(c.projection, Projection::Perspective { fov_y: *fov_y }, p)
        }
        MoveKind::Orbit { angle } => eye = target + about_y(angle * p, eye - target),
    }
    CameraFrame {
        panel: c.panel,
        eye: eye.into(),
        target: target.into(),
        projection,
    }
}

/// A projection between `a` and `b`: perspective lenses blended by focal
/// length (a zoom's picture grows steadily), otherwise `a` until the end.
fn blend_projection(a: Projection, b: Projection, p: f64) -> Projection {
    match (a, b) {
        (Projection::Perspective { fov_y: x }, Projection::Perspective { fov_y: y }) => {
            let (fa, fb) = (1.0 / (x / 2.0).tan(), 1.0 / (y / 2.0).tan());
            Projection::Perspective {
                fov_y: 2.0 * (1.0 / (fa + (fb - fa) * p)).atan(),
            }
        }
        _ if p >= 1.0 => b,
        _ => a,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::board::Easing;
    use crate::source::{FileId, Span};

    fn start() -> CameraFrame {
        CameraFrame {
            panel: 0,
            eye: [0.0, 1.5, 5.0],
            target: [0.0, 1.2, 0.0],
            projection: Projection::Perspective { fov_y: 0.47 },
        }
    }

    fn run(kind: MoveKind) -> (CameraFrame, CameraFrame) {
        let m = CameraMove {
            kind,
            from: 0.5,
            over: 1.0,
            easing: Easing::EaseInOut,
            span: Span::new(FileId(0), 0, 0),
        };
        let mut track = vec![start(); 90];
        apply(&mut track, &[m], 0.0, 30.0, &|_, _| None);
        (track[15], track[45])
    }

    fn heading(c: &CameraFrame) -> f64 {
        let d = Vector3::from(c.target) - Vector3::from(c.eye);
        d.x.atan2(d.z)
    }

    #[test]
    fn every_move_ends_within_one_percent_of_its_end_state() {
        let rel = |got: f64, want: f64| (got - want).abs() <= 0.01 * want.abs().max(1e-9);
        let (a, b) = run(MoveKind::Pan { angle: 0.5 });
        assert_eq!(a, start(), "before its start the move has not begun");
        let turn = (heading(&b) - heading(&a) + 3.0 * std::f64::consts::PI)
            .rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        assert!(rel(turn, 0.5), "{turn}");
        let (a, b) = run(MoveKind::Orbit { angle: 1.0 });
        let h = |c: &CameraFrame| (c.eye[0] - c.target[0]).atan2(c.eye[2] - c.target[2]);
        assert!(rel(h(&b) - h(&a), 1.0));
        let (a, b) = run(MoveKind::Dolly { distance: 2.0 });
        let gone = (Vector3::from(b.eye) - Vector3::from(a.eye)).norm();
        assert!(rel(gone, 2.0));
        let (_, b) = run(MoveKind::DollyTo {
            point: [1.0, 2.0, 3.0],
        });
        assert!((Vector3::from(b.eye) - Vector3::new(1.0, 2.0, 3.0)).norm() < 0.01);
        let (a, b) = run(MoveKind::Truck { distance: 1.5 });
        assert!(rel(b.eye[0] - a.eye[0], 1.5), "to the camera's right (+x)");
        let (a, b) = run(MoveKind::Crane { distance: 0.8 });
        assert!(rel(b.eye[1] - a.eye[1], 0.8));
        let (a, b) = run(MoveKind::Tilt { angle: 0.2 });
        let el = |c: &CameraFrame| {
            let d = Vector3::from(c.target) - Vector3::from(c.eye);
            (d.y / d.norm()).asin()
        };
        assert!(rel(el(&b) - el(&a), 0.2));
        let (_, b) = run(MoveKind::Zoom { fov_y: 0.2 });
        let Projection::Perspective { fov_y } = b.projection else {
            panic!()
        };
        assert!(rel(fov_y, 0.2));
    }
}
