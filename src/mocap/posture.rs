//! Posture vectors θ(t): the parameters the ICA feature space is fitted on
//! (brief, "ICA"; paper section 3.1).
//!
//! Layout of one frame, `4 + 3 · joints` numbers:
//!
//! | index | meaning |
//! |---|---|
//! | 0 | root height above the floor, metres |
//! | 1, 2 | root velocity along the heading frame's X (left) and Z (forward), m/s |
//! | 3 | yaw rate, rad/s |
//! | 4 + 3j .. 7 + 3j | joint j's rotation as the exponential map of `mean_j⁻¹ · q_j` |
//!
//! For the root, `q` is its rotation with the heading removed. Taking each
//! rotation relative to its mean over the library keeps the exponential map
//! far from its flip at 180° (thighs of rigs whose bones run along +X sit
//! near 180° from their rest), so θ is continuous and near-linear.

use super::clip::{Clip, ClipSkeleton};
use super::resample::slerp;
use nalgebra::{Unit, UnitQuaternion, Vector3};
use ndarray::{Array2, ArrayView1, ArrayView2};

/// Numbers of θ before the joints' rotations.
pub const ROOT_PARAMS: usize = 4;

/// The fitted parametrisation: each joint's mean rotation.
#[derive(Debug, Clone, PartialEq)]
pub struct PostureSpace {
    /// Names of the joints, in clip order.
    pub joints: Vec<String>,
    /// Mean local rotation of each joint (the root's without heading).
    pub means: Vec<UnitQuaternion<f64>>,
    /// The root's forward axis in its own frame (+Z for the humanoid).
    pub forward: Vector3<f64>,
}

/// Where a decoded motion starts on the floor.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RootStart {
    /// Horizontal start position (x, z) in metres.
    pub position: [f64; 2],
    /// Start heading in radians (0 faces +Z).
    pub heading: f64,
}

/// The heading (yaw about +Y, 0 facing +Z) of a root rotation.
pub fn heading(q: &UnitQuaternion<f64>, forward: &Vector3<f64>) -> f64 {
    let f = q * forward;
    f.x.atan2(f.z)
}

/// A rotation about +Y by `angle`.
pub fn yaw(angle: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::y_axis(), angle)
}

/// The angle `a` wrapped into (−π, π].
fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let r = a.rem_euclid(t);
    if r > std::f64::consts::PI {
        r - t
    } else {
        r
    }
}

/// The exponential-map vector (axis × angle, angle ≤ π) of `q`.
pub fn log(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (w, v) = if q.w < 0.0 {
        (-q.w, -q.imag())
    } else {
        (q.w, q.imag())
    };
    let s = v.norm();
    if s < 1e-300 {
        return Vector3::zeros();
    }
    v * (2.0 * s.atan2(w) / s)
}

/// Of `v` and the other vector naming the same rotation (`v` shortened by a
/// full turn, pointing the other way), the one closer to `previous`.
///
/// A rotation more than half a turn from the mean crosses the exponential
/// map's seam at π, where its vector would jump to the far side; unwrapping
/// keeps θ continuous along a clip (and lets it exceed π there).
pub fn unwrap(v: Vector3<f64>, previous: &Vector3<f64>) -> Vector3<f64> {
    let angle = v.norm();
    if angle < 1e-12 {
        return v;
    }
    let turn = v * (std::f64::consts::TAU / angle);
    [v, v - turn, v + turn]
        .into_iter()
        .min_by(|a, b| (a - previous).norm().total_cmp(&(b - previous).norm()))
        .unwrap_or(v)
}

/// The rotation whose exponential-map vector is `v`.
pub fn exp(v: &Vector3<f64>) -> UnitQuaternion<f64> {
    match Unit::try_new_and_get(*v, 1e-300) {
        Some((axis, angle)) => UnitQuaternion::from_axis_angle(&axis, angle),
        None => UnitQuaternion::identity(),
    }
}

/// The mean of rotations with every sample brought into the hemisphere of a
/// running reference, so that q and −q count as the same rotation.
pub fn mean_rotation(
    samples: impl Iterator<Item = UnitQuaternion<f64>> + Clone,
) -> UnitQuaternion<f64> {
    let mut reference = match samples.clone().next() {
        Some(q) => q,
        None => return UnitQuaternion::identity(),
    };
    for _ in 0..3 {
        let sum = samples.clone().fold(nalgebra::Vector4::zeros(), |acc, q| {
            let c = q.coords;
            if c.dot(&reference.coords) < 0.0 {
                acc - c
            } else {
                acc + c
            }
        });
        match sum.try_normalize(1e-300) {
            Some(n) => reference = UnitQuaternion::new_unchecked(nalgebra::Quaternion::from(n)),
            None => break,
        }
    }
    reference
}

impl PostureSpace {
    /// Fits the mean rotations on every frame of `clips` (which share one
    /// skeleton); `forward` is the root's forward axis.
    pub fn fit(clips: &[&Clip], forward: Vector3<f64>) -> PostureSpace {
        let Some(first) = clips.first() else {
            return PostureSpace {
                joints: Vec::new(),
                means: Vec::new(),
                forward,
            };
        };
        let joints: Vec<String> = first
            .skeleton
            .joints
            .iter()
            .map(|j| j.name.clone())
            .collect();
        let frames = || {
            clips
                .iter()
                .flat_map(|c| (0..c.frames()).map(move |f| (*c, f)))
        };
        let means = (0..joints.len())
            .map(|j| {
                let samples = frames().map(move |(c, f)| {
                    let q = c.rotation(f, j);
                    if j == 0 {
                        yaw(-heading(&q, &forward)) * q
                    } else {
                        q
                    }
                });
                mean_rotation(samples)
            })
            .collect();
        PostureSpace {
            joints,
            means,
            forward,
        }
    }

    /// Length of θ.
    pub fn dim(&self) -> usize {
        ROOT_PARAMS + 3 * self.joints.len()
    }

    /// A readable name for each parameter of θ (`root.height`, `thigh.l.x`, …).
    pub fn parameter_names(&self) -> Vec<String> {
        let mut names: Vec<String> = [
            "root.height",
            "root.velocity.x",
            "root.velocity.z",
            "root.yaw_rate",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        for j in &self.joints {
            names.extend(["x", "y", "z"].iter().map(|a| format!("{j}.{a}")));
        }
        names
    }

    /// θ of every frame of `clip` (T × [`dim`](Self::dim)).
    pub fn encode(&self, clip: &Clip) -> Array2<f64> {
        let t = clip.frames();
        let n = self.joints.len().min(clip.joint_count());
        let mut out = Array2::zeros((t, self.dim()));
        let dt = clip.frame_time;
        // The previous frame's rotation vectors, to keep θ continuous.
        let mut row_prev = vec![0.0; 3 * n];
        for f in 0..t {
            let q0 = clip.rotation(f, 0);
            let psi = heading(&q0, &self.forward);
            let p = clip.root_translation[f];
            // Forward differences, so that decoding integrates back exactly;
            // the last frame repeats the one before.
            let g = if t < 2 { f } else { f.min(t - 2) };
            let (a, b) = (g, (g + 1).min(t - 1));
            let v = clip.root_translation[b] - clip.root_translation[a];
            let local_v = yaw(-heading(&clip.rotation(a, 0), &self.forward)) * v / dt;
            let turn = wrap(
                heading(&clip.rotation(b, 0), &self.forward)
                    - heading(&clip.rotation(a, 0), &self.forward),
            );
            let mut row = out.row_mut(f);
            row[0] = p.y;
            row[1] = local_v.x;
            row[2] = local_v.z;
            row[3] = turn / dt;
            for j in 0..n {
                let q = if j == 0 {
                    yaw(-psi) * q0
                } else {
                    clip.rotation(f, j)
                };
                let mut e = log(&(self.means[j].inverse() * q));
                if f > 0 {
                    let prev =
                        Vector3::new(row_prev[3 * j], row_prev[3 * j + 1], row_prev[3 * j + 2]);
                    e = unwrap(e, &prev);
                }
                for k in 0..3 {
                    row_prev[3 * j + k] = e[k];
                    row[ROOT_PARAMS + 3 * j + k] = e[k];
                }
            }
        }
        out
    }

    /// Local rotations (the root's without heading) and root height of one θ.
    pub fn decode_pose(&self, theta: ArrayView1<f64>) -> (Vec<UnitQuaternion<f64>>, f64) {
        let rotations = (0..self.joints.len())
            .map(|j| {
                let i = ROOT_PARAMS + 3 * j;
                let e = Vector3::new(theta[i], theta[i + 1], theta[i + 2]);
                self.means[j] * exp(&e)
            })
            .collect();
        (rotations, theta[0])
    }

    /// The motion whose θ is `theta`, on `skeleton`, integrating the root's
    /// velocity and yaw rate from `start`.
    pub fn decode(
        &self,
        theta: ArrayView2<f64>,
        skeleton: &ClipSkeleton,
        frame_time: f64,
        start: RootStart,
    ) -> Clip {
        let t = theta.nrows();
        let mut clip = Clip::rest(skeleton.clone(), frame_time, t);
        let n = clip.joint_count().min(self.joints.len());
        let joints = clip.joint_count();
        let mut psi = start.heading;
        let mut x = start.position[0];
        let mut z = start.position[1];
        for f in 0..t {
            let row = theta.row(f);
            let (rotations, height) = self.decode_pose(row);
            for (j, q) in rotations.iter().enumerate().take(n) {
                clip.rotations[f * joints + j] = if j == 0 { yaw(psi) * q } else { *q };
            }
            clip.root_translation[f] = Vector3::new(x, height, z);
            let v = yaw(psi) * Vector3::new(row[1], 0.0, row[2]) * frame_time;
            x += v.x;
            z += v.z;
            psi += row[3] * frame_time;
        }
        clip
    }

    /// θ interpolated between two frames, for callers that resample in θ:
    /// rotations by slerp on the manifold, the rest linearly.
    pub fn interpolate(&self, a: ArrayView1<f64>, b: ArrayView1<f64>, u: f64) -> Vec<f64> {
        let (qa, _) = self.decode_pose(a);
        let (qb, _) = self.decode_pose(b);
        let mut out: Vec<f64> = (0..ROOT_PARAMS).map(|i| a[i] + (b[i] - a[i]) * u).collect();
        for j in 0..self.joints.len() {
            let q = slerp(&qa[j], &qb[j], u);
            out.extend(log(&(self.means[j].inverse() * q)).iter());
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_and_exp_are_inverse_and_hemisphere_free() {
        let q = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 2.5);
        assert!(exp(&log(&q)).angle_to(&q) < 1e-12);
        let neg = UnitQuaternion::new_unchecked(-q.into_inner());
        assert!((log(&neg) - log(&q)).norm() < 1e-12);
    }

    #[test]
    fn unwrapping_crosses_the_seam_smoothly() {
        let near = Vector3::new(0.0, 3.1, 0.0);
        let across = log(&exp(&Vector3::new(0.0, 3.2, 0.0)));
        assert!(across.y < 0.0);
        let u = unwrap(across, &near);
        assert!((u.y - 3.2).abs() < 1e-12);
        assert!(exp(&u).angle_to(&exp(&across)) < 1e-12);
    }

    #[test]
    fn mean_ignores_quaternion_sign() {
        let a = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.2);
        let b = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.4);
        let b_neg = UnitQuaternion::new_unchecked(-b.into_inner());
        let m = mean_rotation([a, b_neg].into_iter());
        assert!((m.angle() - 0.3).abs() < 1e-9);
    }

    #[test]
    fn heading_of_a_yaw_is_its_angle() {
        assert!((heading(&yaw(0.7), &Vector3::z()) - 0.7).abs() < 1e-12);
        assert!((wrap(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
    }
}
