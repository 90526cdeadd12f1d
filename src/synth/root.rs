//! The root's state on the floor and the clip's root path (brief,
//! "Synthesis": follow the clip's root velocity in the heading frame, bent to
//! reach the keys' root positions and headings).

use crate::mocap::posture::{heading, yaw};
use crate::mocap::Clip;
use nalgebra::{Vector2, Vector3};

/// Where the root is on the floor and which way it faces.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RootState {
    /// Horizontal position (x, z), metres.
    pub position: Vector2<f64>,
    /// Heading about +Y, radians (0 faces +Z); unwrapped along a motion.
    pub heading: f64,
}

impl RootState {
    /// The state as the three channels (x, z, heading) the displacement acts on.
    pub fn channels(&self) -> [f64; 3] {
        [self.position.x, self.position.y, self.heading]
    }

    /// The state of three channels (x, z, heading).
    pub fn from_channels(c: [f64; 3]) -> RootState {
        RootState {
            position: Vector2::new(c[0], c[1]),
            heading: c[2],
        }
    }

    /// Linear interpolation (heading unwrapped).
    pub fn lerp(&self, other: &RootState, u: f64) -> RootState {
        RootState {
            position: self.position.lerp(&other.position, u),
            heading: self.heading + (other.heading - self.heading) * u,
        }
    }
}

/// The root states of every frame of `clip`, headings unwrapped so that
/// they change continuously; `forward` is the root's forward axis.
pub fn root_path(clip: &Clip, forward: &Vector3<f64>) -> Vec<RootState> {
    let mut out: Vec<RootState> = Vec::with_capacity(clip.frames());
    for f in 0..clip.frames() {
        let p = clip.root_translation[f];
        let mut psi = heading(&clip.rotation(f, 0), forward);
        if let Some(prev) = out.last() {
            psi = nearest_turn(psi, prev.heading);
        }
        out.push(RootState {
            position: Vector2::new(p.x, p.z),
            heading: psi,
        });
    }
    out
}

/// `angle` plus the whole number of turns that brings it nearest `reference`.
pub fn nearest_turn(angle: f64, reference: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    angle - ((angle - reference) / tau).round() * tau
}

/// The path `path` moved rigidly (a turn about +Y and a shift on the floor)
/// so that its first state sits at `start` with heading `start.heading + turn`
/// applied to the whole path.
pub fn place(path: &[RootState], start: &RootState, turn: f64) -> Vec<RootState> {
    let Some(first) = path.first() else {
        return Vec::new();
    };
    let r = yaw(turn);
    path.iter()
        .map(|s| {
            let d = s.position - first.position;
            let v = r * Vector3::new(d.x, 0.0, d.y);
            RootState {
                position: start.position + Vector2::new(v.x, v.z),
                heading: s.heading + turn,
            }
        })
        .collect()
}

/// Where `to` is seen from `from`: the displacement in `from`'s heading
/// frame (x left, z forward) and the change of heading.
pub fn relative(from: &RootState, to: &RootState) -> [f64; 3] {
    let h = from.heading;
    relative_turned(from, (h.cos(), h.sin()), to)
}

/// [`relative`] with the cosine and sine of `from`'s heading given (the
/// piece search caches them per clip frame): the displacement turned by
/// −heading about +Y.
pub fn relative_turned(from: &RootState, (cos, sin): (f64, f64), to: &RootState) -> [f64; 3] {
    let d = to.position - from.position;
    [
        cos * d.x - sin * d.y,
        sin * d.x + cos * d.y,
        to.heading - from.heading,
    ]
}

/// A map of the floor that takes a path's chord (the segment from its first
/// to its last position) onto a target chord: a turn that aligns the two,
/// then a stretch along the target chord only, so the path ends exactly on
/// the target while its sideways sway keeps its size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChordMap {
    from: Vector2<f64>,
    to: Vector2<f64>,
    /// cos and sin of the turn.
    turn: (f64, f64),
    /// Unit direction of the target chord.
    along: Vector2<f64>,
    /// Stretch along it.
    stretch: f64,
}

impl ChordMap {
    /// The map of chord `from.0 → from.1` onto `to.0 → to.1`, or `None`
    /// when either is shorter than `shortest` (no direction to align).
    pub fn new(
        from: (Vector2<f64>, Vector2<f64>),
        to: (Vector2<f64>, Vector2<f64>),
        shortest: f64,
    ) -> Option<ChordMap> {
        let (c, k) = (from.1 - from.0, to.1 - to.0);
        let (lc, lk) = (c.norm(), k.norm());
        if lc < shortest || lk < shortest {
            return None;
        }
        let (cu, ku) = (c / lc, k / lk);
        Some(ChordMap {
            from: from.0,
            to: to.0,
            turn: (cu.dot(&ku), cu.x * ku.y - cu.y * ku.x),
            along: ku,
            stretch: lk / lc,
        })
    }

    /// Where the map takes the point `p`.
    pub fn apply(&self, p: Vector2<f64>) -> Vector2<f64> {
        let d = p - self.from;
        let (c, s) = self.turn;
        let r = Vector2::new(c * d.x - s * d.y, s * d.x + c * d.y);
        let a = r.dot(&self.along);
        self.to + r + self.along * (a * (self.stretch - 1.0))
    }
}
