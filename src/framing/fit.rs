//! Fitting a camera of fixed orientation to landmarks (issue 14): the
//! nearest placement whose picture holds every framed landmark inside the
//! shot's window, and the ranges of aim that keep them there.
//!
//! With the orientation fixed (right r, up u, forward f) a landmark p is seen
//! from the eye e = s·r + v·u − d·f at camera coordinates (p·r − s, p·u − v,
//! p·f + d), and its picture's height is (p·u − v) / (t (p·f + d)) with
//! t = tan(fov/2): every window bound is linear in (s, v) for a given d, so
//! the least distance is found by bisection on d and the aims are intervals.

use super::shots::{BodyShot, ARMS, WHOLE};
use crate::skeleton::Skeleton;
use nalgebra::Vector3;

/// Width over height of the pictures (the sheet's and glTF's 16:9).
pub const ASPECT: f64 = 16.0 / 9.0;
/// The least distance from the eye to a landmark, metres.
pub const NEAREST: f64 = 0.3;
/// How far inside its band a kept headroom stays (fraction of the
/// frame's height), so that rounding never puts it outside.
pub const BAND_MARGIN: f64 = 0.004;
/// The farthest a framing goes, metres.
pub const FARTHEST: f64 = 5000.0;

/// A camera's fixed axes and lens.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    pub right: Vector3<f64>,
    pub up: Vector3<f64>,
    pub forward: Vector3<f64>,
    /// tan(fov_y / 2).
    pub tan_half: f64,
}

impl View {
    /// The view from `azimuth` and `elevation` (the direction from the
    /// subject to the eye, as [`crate::board::Framing`]) with a vertical
    /// field of view `fov_y`.
    pub fn of(azimuth: f64, elevation: f64, fov_y: f64) -> View {
        let to_eye = Vector3::new(
            elevation.cos() * azimuth.sin(),
            elevation.sin(),
            elevation.cos() * azimuth.cos(),
        );
        View::looking(-to_eye, fov_y)
    }

    /// The view along `forward` (not necessarily unit), no roll.
    pub fn looking(forward: Vector3<f64>, fov_y: f64) -> View {
        let forward = if forward.norm() > 1e-12 {
            forward.normalize()
        } else {
            -Vector3::z()
        };
        let up0 = if forward.y.abs() > 0.999 {
            -Vector3::z()
        } else {
            Vector3::y()
        };
        let right = forward.cross(&up0).normalize();
        View {
            right,
            up: right.cross(&forward),
            forward,
            tan_half: (fov_y / 2.0).tan().max(1e-6),
        }
    }

    /// The eye at aims `s` (right), `v` (up) and distance `d`.
    pub fn eye(&self, s: f64, v: f64, d: f64) -> Vector3<f64> {
        self.right * s + self.up * v - self.forward * d
    }

    /// Where `p` appears from `eye`: normalised device coordinates (x right,
    /// y up; ±1 the frame's edges) and depth; `None` behind the eye.
    pub fn project(&self, eye: &Vector3<f64>, p: &Vector3<f64>) -> Option<[f64; 2]> {
        let q = p - eye;
        let z = q.dot(&self.forward);
        if z <= 1e-9 {
            return None;
        }
        Some([
            q.dot(&self.right) / (z * self.tan_half * ASPECT),
            q.dot(&self.up) / (z * self.tan_half),
        ])
    }
}

/// One landmark's window: its picture height within [`y_min`, `y_max`] and
/// its picture's |x| within `x_max` (normalised device coordinates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    pub point: Vector3<f64>,
    pub y_min: f64,
    pub y_max: f64,
    pub x_max: f64,
}

/// The landmarks of a shot in one pose: those framed, and the cut points.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Landmarks {
    /// Points that must be inside the frame (the headroom is measured above
    /// the highest).
    pub framed: Vec<Vector3<f64>>,
    /// Points the frame's lower edge is placed at.
    pub cut: Vec<Vector3<f64>>,
}

impl Landmarks {
    /// Adds `other`'s points (another subject's).
    pub fn extend(&mut self, other: Landmarks) {
        self.framed.extend(other.framed);
        self.cut.extend(other.cut);
    }
}

/// The landmarks of `shot` on a character of `skeleton` whose joints are at
/// `positions`. On a skeleton without the humanoid's joint names the whole
/// figure is framed.
pub fn landmarks(shot: &BodyShot, skeleton: &Skeleton, positions: &[[f64; 3]]) -> Landmarks {
    let at = |name: &str| {
        skeleton
            .joint(name)
            .and_then(|j| positions.get(j))
            .map(|p| Vector3::from(*p))
    };
    let cut = shot.cut.and_then(|c| {
        let (a, b) = (at(c.from)?, at(c.to)?);
        Some(a + (b - a) * c.blend)
    });
    let mut framed: Vec<Vector3<f64>> = if shot.framed == WHOLE {
        positions.iter().map(|p| Vector3::from(*p)).collect()
    } else {
        shot.framed.iter().filter_map(|n| at(n)).collect()
    };
    if framed.is_empty() || (shot.cut.is_some() && cut.is_none()) {
        // Not the humanoid: the whole figure.
        return Landmarks {
            framed: positions.iter().map(|p| Vector3::from(*p)).collect(),
            cut: Vec::new(),
        };
    }
    if shot.arms && shot.framed != WHOLE {
        let floor = cut.map_or(f64::NEG_INFINITY, |c| c.y);
        framed.extend(ARMS.iter().filter_map(|n| at(n)).filter(|p| p.y >= floor));
    }
    Landmarks {
        framed,
        cut: cut.into_iter().collect(),
    }
}

/// How tight the windows are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tightness {
    /// The shot as composed: headroom as aimed at, a side margin.
    Composed,
    /// What is acceptable: headroom within the band, everything framed
    /// inside the frame.
    Acceptable,
}

/// The windows of `shot`'s landmarks.
pub fn bounds(shot: &BodyShot, marks: &Landmarks, tightness: Tightness) -> Vec<Bound> {
    let (top, x_max, inside) = match tightness {
        Tightness::Composed => (1.0 - 2.0 * shot.headroom, 0.9, shot.cut_y.max(-0.96)),
        Tightness::Acceptable => (1.0 - 2.0 * (shot.band[0] + BAND_MARGIN), 0.98, -0.98),
    };
    let framed_min = if marks.cut.is_empty() && tightness == Tightness::Composed {
        shot.cut_y
    } else {
        inside
    };
    let mut out: Vec<Bound> = marks
        .framed
        .iter()
        .map(|&point| Bound {
            point,
            y_min: framed_min,
            y_max: top,
            x_max,
        })
        .collect();
    if tightness == Tightness::Composed {
        out.extend(marks.cut.iter().map(|&point| Bound {
            point,
            y_min: shot.cut_y,
            y_max: top,
            x_max: f64::INFINITY,
        }));
    }
    out
}

/// The range of vertical aim `v` (lo, hi) keeping every bound at distance
/// `d`; empty when lo > hi.
pub fn vertical_range(view: &View, bounds: &[Bound], d: f64) -> (f64, f64) {
    let t = view.tan_half;
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for b in bounds {
        let (y, z) = (b.point.dot(&view.up), b.point.dot(&view.forward) + d);
        lo = lo.max(y - t * b.y_max * z);
        hi = hi.min(y - t * b.y_min * z);
    }
    (lo, hi)
}

/// The range of horizontal aim `s` (lo, hi) keeping every bound at `d`.
pub fn horizontal_range(view: &View, bounds: &[Bound], d: f64) -> (f64, f64) {
    let tx = view.tan_half * ASPECT;
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for b in bounds.iter().filter(|b| b.x_max.is_finite()) {
        let (x, z) = (b.point.dot(&view.right), b.point.dot(&view.forward) + d);
        lo = lo.max(x - tx * b.x_max * z);
        hi = hi.min(x + tx * b.x_max * z);
    }
    (lo, hi)
}

/// The least distance along the view (from the landmarks' depth origin)
/// at which every bound can be kept.
pub fn required_distance(view: &View, bounds: &[Bound]) -> f64 {
    if bounds.is_empty() {
        return NEAREST;
    }
    let near = bounds
        .iter()
        .map(|b| NEAREST - b.point.dot(&view.forward))
        .fold(f64::NEG_INFINITY, f64::max);
    let fits = |d: f64| {
        let (a, b) = vertical_range(view, bounds, d);
        let (c, e) = horizontal_range(view, bounds, d);
        a <= b && c <= e
    };
    if fits(near) {
        return near;
    }
    let (mut lo, mut hi) = (near, near + FARTHEST);
    if !fits(hi) {
        return hi;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if fits(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// A camera placed by [`compose`]: the eye and its distance along the view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    pub s: f64,
    pub v: f64,
    pub d: f64,
}

/// The composed placement of `bounds`: the least distance, the highest
/// landmark at the composed headroom, centred across.
pub fn compose(view: &View, bounds: &[Bound]) -> Placement {
    let d = required_distance(view, bounds);
    let (v, _) = vertical_range(view, bounds, d);
    let (a, b) = horizontal_range(view, bounds, d);
    let s = if a.is_finite() && b.is_finite() {
        0.5 * (a + b)
    } else {
        0.0
    };
    Placement {
        s,
        v: if v.is_finite() { v } else { 0.0 },
        d,
    }
}

#[cfg(test)]
mod tests {
    use super::super::shots::body_shot;
    use super::*;

    fn standing() -> (Skeleton, Vec<[f64; 3]>) {
        let humanoid = crate::stdlib::humanoid().clone();
        let rest = humanoid.rest_positions(1.7);
        (humanoid, rest)
    }

    #[test]
    fn a_close_up_puts_the_head_top_at_its_headroom_and_the_chest_at_the_edge() {
        let (sk, pos) = standing();
        let shot = body_shot("close-up").unwrap();
        let marks = landmarks(shot, &sk, &pos);
        let view = View::of(0.3, 0.1, 0.47);
        let bounds = bounds(shot, &marks, Tightness::Composed);
        let p = compose(&view, &bounds);
        let eye = view.eye(p.s, p.v, p.d);
        let top = view.project(&eye, &Vector3::from(pos[sk.joint("head_end").unwrap()]));
        let chest = view.project(&eye, &Vector3::from(pos[sk.joint("chest").unwrap()]));
        let (top, chest) = (top.unwrap(), chest.unwrap());
        assert!(
            (top[1] - (1.0 - 2.0 * shot.headroom)).abs() < 1e-6,
            "{top:?}"
        );
        assert!((chest[1] + 1.0).abs() < 0.05, "{chest:?}");
    }

    #[test]
    fn every_shot_frames_its_landmarks_from_every_angle() {
        let (sk, pos) = standing();
        for shot in super::super::shots::BODY_SHOTS {
            for (az, el) in [(0.0, 0.0), (1.2, 0.6), (-2.0, -0.3), (3.1, 1.3)] {
                let view = View::of(az, el, 0.47);
                let marks = landmarks(&shot, &sk, &pos);
                let p = compose(&view, &bounds(&shot, &marks, Tightness::Composed));
                let eye = view.eye(p.s, p.v, p.d);
                for m in &marks.framed {
                    let [x, y] = view.project(&eye, m).unwrap();
                    assert!(
                        x.abs() <= 1.0 + 1e-9 && y.abs() <= 1.0 + 1e-9,
                        "{}",
                        shot.name
                    );
                }
            }
        }
    }

    #[test]
    fn tighter_shots_stand_nearer() {
        let (sk, pos) = standing();
        let view = View::of(0.0, 0.0, 0.47);
        let d: Vec<f64> = super::super::shots::BODY_SHOTS
            .iter()
            .map(|s| {
                // Arms down: the rest pose holds them out sideways.
                let s = BodyShot { arms: false, ..*s };
                let marks = landmarks(&s, &sk, &pos);
                compose(&view, &bounds(&s, &marks, Tightness::Composed)).d
            })
            .collect();
        assert!(d.windows(2).all(|w| w[0] < w[1]), "{d:?}");
    }
}
