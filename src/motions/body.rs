//! A humanoid pose being authored: the pelvis placement and every joint's
//! local rotation, with forward kinematics and the two inverse-kinematics
//! moves the authored motions need (place a hand or a foot, plant the feet).

use crate::skeleton::Skeleton;
use nalgebra::{UnitQuaternion, Vector3};

/// One frame of an authored motion on the stdlib humanoid.
#[derive(Debug, Clone)]
pub struct Body<'s> {
    pub skeleton: &'s Skeleton,
    pub height: f64,
    /// World position of the pelvis.
    pub root: Vector3<f64>,
    /// Local rotation of each joint relative to the rest (T-)pose; for the
    /// pelvis, its world rotation.
    pub local: Vec<UnitQuaternion<f64>>,
}

/// A rotation of `deg` degrees about a unit axis.
pub fn rot(axis: Vector3<f64>, deg: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), deg.to_radians())
}

/// Rotations about X, Y and Z by degrees.
pub fn rx(deg: f64) -> UnitQuaternion<f64> {
    rot(Vector3::x(), deg)
}
/// See [`rx`].
pub fn ry(deg: f64) -> UnitQuaternion<f64> {
    rot(Vector3::y(), deg)
}
/// See [`rx`].
pub fn rz(deg: f64) -> UnitQuaternion<f64> {
    rot(Vector3::z(), deg)
}

/// The shortest rotation taking direction `from` to direction `to`.
pub fn swing(from: &Vector3<f64>, to: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(from, to).unwrap_or_else(|| {
        // Opposite directions: turn half way round any perpendicular axis.
        let axis = from.cross(&Vector3::x());
        let axis = if axis.norm() < 1e-9 {
            from.cross(&Vector3::y())
        } else {
            axis
        };
        UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), std::f64::consts::PI)
    })
}

impl<'s> Body<'s> {
    /// The rest pose standing at the stage origin.
    pub fn rest(skeleton: &'s Skeleton, height: f64) -> Body<'s> {
        let o = skeleton.joints[0].offset;
        Body {
            skeleton,
            height,
            root: Vector3::new(o[0], o[1], o[2]) * height,
            local: vec![UnitQuaternion::identity(); skeleton.joints.len()],
        }
    }

    /// Index of a joint of the humanoid (the stdlib names are fixed).
    pub fn index(&self, name: &str) -> usize {
        self.skeleton
            .joint(name)
            .unwrap_or_else(|| panic!("the humanoid has a joint `{name}`"))
    }

    /// Sets a joint's local rotation.
    pub fn set(&mut self, joint: &str, q: UnitQuaternion<f64>) {
        let i = self.index(joint);
        self.local[i] = q;
    }

    /// Applies `q` after a joint's current local rotation, in its parent's frame.
    pub fn turn(&mut self, joint: &str, q: UnitQuaternion<f64>) {
        let i = self.index(joint);
        self.local[i] = q * self.local[i];
    }

    /// A joint's rest offset from its parent, metres.
    fn offset(&self, i: usize) -> Vector3<f64> {
        Vector3::from(self.skeleton.joints[i].offset) * self.height
    }

    /// World positions and rotations of every joint.
    pub fn globals(&self) -> (Vec<Vector3<f64>>, Vec<UnitQuaternion<f64>>) {
        let n = self.skeleton.joints.len();
        let mut pos = Vec::with_capacity(n);
        let mut rots: Vec<UnitQuaternion<f64>> = Vec::with_capacity(n);
        for (i, j) in self.skeleton.joints.iter().enumerate() {
            match j.parent {
                None => {
                    pos.push(self.root);
                    rots.push(self.local[i]);
                }
                Some(p) => {
                    pos.push(pos[p] + rots[p] * self.offset(i));
                    rots.push(rots[p] * self.local[i]);
                }
            }
        }
        (pos, rots)
    }

    /// World position of one joint.
    pub fn position(&self, joint: &str) -> Vector3<f64> {
        self.globals().0[self.index(joint)]
    }

    /// Gives a joint the world rotation `q` by changing its local rotation.
    pub fn set_global(&mut self, joint: &str, q: UnitQuaternion<f64>) {
        let i = self.index(joint);
        let parent = match self.skeleton.joints[i].parent {
            Some(p) => self.globals().1[p],
            None => UnitQuaternion::identity(),
        };
        self.local[i] = parent.inverse() * q;
    }

    /// Two-bone inverse kinematics: bends `upper` and `lower` so that the
    /// joint `end` reaches `target`, the middle joint (knee, elbow) bending
    /// towards `pole`. Targets out of reach are approached along the line.
    pub fn reach(
        &mut self,
        upper: &str,
        lower: &str,
        end: &str,
        target: Vector3<f64>,
        pole: Vector3<f64>,
    ) {
        let (u, l, e) = (self.index(upper), self.index(lower), self.index(end));
        let a = self.offset(l).norm();
        let b = self.offset(e).norm();
        let (pos, rots) = self.globals();
        let s = pos[u];
        let to = target - s;
        let d = to.norm().clamp((a - b).abs() + 1e-6, a + b - 1e-6);
        let n = to.normalize();
        let side = pole - n * pole.dot(&n);
        let m = if side.norm() < 1e-9 {
            n.cross(&Vector3::x()).normalize()
        } else {
            side.normalize()
        };
        let cos_a = ((a * a + d * d - b * b) / (2.0 * a * d)).clamp(-1.0, 1.0);
        let elbow = s + (n * cos_a + m * (1.0 - cos_a * cos_a).sqrt()) * a;
        let hand = s + n * d;
        let now = rots[u] * self.offset(l).normalize();
        let q = swing(&now, &((elbow - s) / a)) * rots[u];
        self.set_global(upper, q);
        let (_, rots) = self.globals();
        let now = rots[l] * self.offset(e).normalize();
        let q = swing(&now, &((hand - elbow) / b)) * rots[l];
        self.set_global(lower, q);
    }

    /// The lowest point of each foot (foot, ball and toe tip), left then right.
    pub fn foot_points(&self) -> [Vector3<f64>; 2] {
        let (pos, _) = self.globals();
        let lowest = |names: [&str; 3]| {
            names
                .iter()
                .map(|n| pos[self.index(n)])
                .min_by(|p, q| p.y.total_cmp(&q.y))
                .expect("three points")
        };
        [
            lowest(["foot.l", "toe.l", "toe_end.l"]),
            lowest(["foot.r", "toe.r", "toe_end.r"]),
        ]
    }
}

/// A smooth step from 0 to 1 as `t` goes from 0 to 1.
pub fn ease(t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// A smooth periodic bump of width `w` centred on phase `c` (phases in [0, 1)).
pub fn bump(phase: f64, c: f64, w: f64) -> f64 {
    let mut d = (phase - c).rem_euclid(1.0);
    if d > 0.5 {
        d -= 1.0;
    }
    (-(d / w).powi(2)).exp()
}

/// Linear interpolation.
pub fn mix(a: f64, b: f64, t: f64) -> f64 {
    a + (b - a) * t
}
