//! A pose as the refinement sees it: the root's position and every joint's
//! global rotation, in camera coordinates. Bone lengths are fixed by
//! construction: a child sits at its parent plus the parent's rotation of
//! its rest offset.

use super::skeleton::LiftSkeleton;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// Root position and global joint rotations, in camera coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseState {
    /// The root joint's position.
    pub root: Vector3<f64>,
    /// Each joint's rotation from its rest frame to the camera frame.
    pub global: Vec<UnitQuaternion<f64>>,
}

impl PoseState {
    /// Forward kinematics: every joint's position.
    pub fn positions(&self, skeleton: &LiftSkeleton) -> Vec<Vector3<f64>> {
        let mut out: Vec<Vector3<f64>> = Vec::with_capacity(skeleton.len());
        for j in 0..skeleton.len() {
            match skeleton.parents[j] {
                None => out.push(self.root),
                Some(p) => out.push(out[p] + self.global[p] * skeleton.offsets[j]),
            }
        }
        out
    }

    /// The rotations that carry the rest offsets closest onto the bones of
    /// `positions` (Kabsch per joint over its children; a joint with one
    /// child takes the smallest turn from its parent's frame, one without
    /// children its parent's rotation).
    pub fn fit(skeleton: &LiftSkeleton, positions: &[Vector3<f64>]) -> PoseState {
        let n = skeleton.len();
        let mut global: Vec<UnitQuaternion<f64>> = Vec::with_capacity(n);
        for j in 0..n {
            let reference =
                skeleton.parents[j].map_or_else(UnitQuaternion::identity, |p| global[p]);
            let kids: Vec<usize> = skeleton
                .children(j)
                .filter(|&c| skeleton.offsets[c].norm() > 1e-9)
                .collect();
            let g = match kids.as_slice() {
                [] => reference,
                [c] => {
                    let from = reference * skeleton.offsets[*c];
                    let to = positions[*c] - positions[j];
                    UnitQuaternion::rotation_between(&from, &to)
                        .map_or(reference, |s| s * reference)
                }
                _ => kabsch(
                    kids.iter()
                        .map(|&c| (skeleton.offsets[c], positions[c] - positions[j])),
                    &reference,
                ),
            };
            global.push(g);
        }
        PoseState {
            root: positions[0],
            global,
        }
    }

    /// Local rotations in the world frame of a camera with world-to-camera
    /// rotation `camera`: the root's global rotation, each other joint's
    /// rotation relative to its parent.
    pub fn locals(
        &self,
        skeleton: &LiftSkeleton,
        camera: &Matrix3<f64>,
    ) -> Vec<UnitQuaternion<f64>> {
        let to_world = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
            camera.transpose(),
        ));
        (0..skeleton.len())
            .map(|j| match skeleton.parents[j] {
                None => to_world * self.global[j],
                Some(p) => self.global[p].inverse() * self.global[j],
            })
            .collect()
    }
}

/// The rotation R maximising Σ vᵢ · R oᵢ, nudged towards `reference` so a
/// degenerate set (collinear offsets) still has an answer.
fn kabsch(
    pairs: impl Iterator<Item = (Vector3<f64>, Vector3<f64>)>,
    reference: &UnitQuaternion<f64>,
) -> UnitQuaternion<f64> {
    let mut m: Matrix3<f64> = Matrix3::zeros();
    let mut scale = 0.0;
    for (o, v) in pairs {
        m += v * o.transpose();
        scale += v.norm() * o.norm();
    }
    m += reference.to_rotation_matrix().into_inner() * (1e-9 * scale);
    // Bounded iterations: an unbounded SVD never returns on non-finite input.
    let Some((Some(u), Some(vt))) = m
        .iter()
        .all(|x| x.is_finite())
        .then(|| m.try_svd(true, true, 1e-12, 200))
        .flatten()
        .map(|svd| (svd.u, svd.v_t))
    else {
        return *reference;
    };
    let mut d = Matrix3::identity();
    if (u * vt).determinant() < 0.0 {
        d[(2, 2)] = -1.0;
    }
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(u * d * vt))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_recovers_positions_of_a_rigid_pose() {
        let s = LiftSkeleton::from_skeleton(crate::stdlib::humanoid(), 1.7);
        let mut state = PoseState {
            root: Vector3::new(0.1, 0.2, 3.0),
            global: vec![UnitQuaternion::identity(); s.len()],
        };
        for (j, g) in state.global.iter_mut().enumerate() {
            *g = UnitQuaternion::from_scaled_axis(Vector3::new(0.1 * j as f64, 0.3, -0.2));
        }
        let pos = state.positions(&s);
        let back = PoseState::fit(&s, &pos).positions(&s);
        for (a, b) in pos.iter().zip(&back) {
            assert!((a - b).norm() < 1e-6, "{a} vs {b}");
        }
    }
}
