//! Step 3 of lifting: Levenberg–Marquardt over all joint rotations and the
//! root at once. Residuals: reprojection error under the camera's true
//! projection, the pose prior's whitened distance, the distance to the
//! neighbouring key poses and joint-limit excess. Bone lengths are fixed by
//! construction ([`PoseState`] holds rotations, not points), unless the
//! given lengths are only approximate (`length_sigma > 0`): then each bone,
//! or each left/right pair sharing one length, also gets a log-scale on its
//! given length, held near 0 by a Gaussian prior of that width. A bone's
//! drawing bounds its length from below through the reprojection error.
//!
//! A stated facing adds one row: the sine of the angle between the hips'
//! axis and the axis the stated facing implies (the component of the unit
//! hip axis along the stated forward direction), so the drawing turns the
//! figure only as far as it shows a turn. It is blind to a turn about (the
//! sign search chooses front or back).
//!
//! Increments: each joint with children turns by a rotation vector δ in the
//! camera frame (G ← exp(δ)·G), the root moves in the image plane (its depth
//! is known or meaningless), and the prior's heading ψ is a variable of its
//! own so the prior stays blind to which way the figure faces.

use super::camera::LiftCamera;
use super::lengths::{length_groups, stature_bones};
use super::lm::Problem;
use super::pose::PoseState;
use super::prior::{yaw, PosePrior};
use super::skeleton::LiftSkeleton;
use crate::mocap::euler::decompose;
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, UnitQuaternion, Vector2, Vector3};

mod normal;

/// Weights of the refinement's residuals.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RefineWeights {
    /// Expected reprojection error, metres at the pelvis.
    pub reprojection_sigma: f64,
    /// Weight of the prior's squared Mahalanobis distance.
    pub prior: f64,
    /// Expected distance of unit bone directions to the neighbouring keys'.
    pub temporal_sigma: f64,
    /// Expected excess over a joint limit, radians.
    pub limit_sigma: f64,
    /// Expected log-ratio of the true bone lengths to the given ones; 0
    /// keeps the given lengths exactly.
    pub length_sigma: f64,
    /// Expected relative deviation of the figure's stature (the bones from
    /// the pelvis to the head and to an ankle) from the given lengths'; 0
    /// leaves it free. Only with `length_sigma > 0`.
    pub stature_sigma: f64,
    /// Expected sine of the angle between the lifted facing (from the
    /// hips) and a stated one, where the storyboard states it and the
    /// drawing does not mark the hips; 0 leaves the facing to the drawing.
    #[serde(default)]
    pub facing_sigma: f64,
}

/// A refinement state: the pose and the heading the prior sees it under.
#[derive(Debug, Clone, PartialEq)]
pub struct RefineState {
    /// The pose, camera frame.
    pub pose: PoseState,
    /// The prior's heading variable, radians about world +Y.
    pub heading: f64,
    /// Log-scale of each joint's bone on its given length (all 0 when the
    /// lengths are fixed).
    pub scales: Vec<f64>,
}

impl RefineState {
    /// A state with the given lengths unscaled.
    pub fn new(pose: PoseState, heading: f64) -> RefineState {
        let scales = vec![0.0; pose.global.len()];
        RefineState {
            pose,
            heading,
            scales,
        }
    }

    /// Every joint's position, bones scaled.
    pub fn positions(&self, skeleton: &LiftSkeleton) -> Vec<Vector3<f64>> {
        let mut out: Vec<Vector3<f64>> = Vec::with_capacity(skeleton.len());
        for j in 0..skeleton.len() {
            match skeleton.parents[j] {
                None => out.push(self.pose.root),
                Some(p) => out.push(
                    out[p] + self.pose.global[p] * skeleton.offsets[j] * self.scales[j].exp(),
                ),
            }
        }
        out
    }

    /// Every joint's bone length, scaled (0 at the root).
    pub fn lengths(&self, skeleton: &LiftSkeleton) -> Vec<f64> {
        skeleton
            .offsets
            .iter()
            .zip(&self.scales)
            .map(|(o, s)| o.norm() * s.exp())
            .collect()
    }
}

/// The refinement problem of one figure.
pub struct Refinement<'a> {
    skeleton: &'a LiftSkeleton,
    camera: &'a LiftCamera,
    points: &'a [Option<Vector2<f64>>],
    prior: Option<&'a PosePrior>,
    temporal: &'a [Vector3<f64>],
    weights: RefineWeights,
    /// Parameter column of each joint's rotation (joints with children).
    column: Vec<Option<usize>>,
    root_column: usize,
    heading_column: Option<usize>,
    limited: Vec<usize>,
    /// Length group of each joint, when lengths are free.
    group: Vec<Option<usize>>,
    /// Parameter column of the first length group.
    scale_column: usize,
    /// Number of length groups (0 when lengths are fixed).
    groups: usize,
    /// The bones whose lengths sum to the figure's stature (empty when
    /// lengths are fixed), and their given sum.
    stature: Vec<usize>,
    stature_length: f64,
    /// The stated forward direction (camera frame, unit, horizontal) and
    /// the left and right hip joints, when the facing row is used.
    facing: Option<(Vector3<f64>, usize, usize)>,
    params: usize,
}

/// The matrix of v × ·.
fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

impl<'a> Refinement<'a> {
    /// The problem for a drawing; `temporal` holds per joint the unit
    /// direction (camera frame) of its bone in the neighbouring key poses, or
    /// is empty.
    pub fn new(
        skeleton: &'a LiftSkeleton,
        camera: &'a LiftCamera,
        points: &'a [Option<Vector2<f64>>],
        prior: Option<&'a PosePrior>,
        temporal: &'a [Vector3<f64>],
        weights: RefineWeights,
    ) -> Refinement<'a> {
        let mut column = vec![None; skeleton.len()];
        let mut params = 0;
        for (j, c) in column.iter_mut().enumerate() {
            if skeleton.has_children(j) {
                *c = Some(params);
                params += 3;
            }
        }
        let root_column = params;
        params += 2;
        let heading_column = prior.map(|_| {
            params += 1;
            params - 1
        });
        let (group, groups) = if weights.length_sigma > 0.0 {
            length_groups(skeleton)
        } else {
            (vec![None; skeleton.len()], 0)
        };
        let scale_column = params;
        params += groups;
        let stature = if groups > 0 && weights.stature_sigma > 0.0 {
            stature_bones(skeleton)
        } else {
            Vec::new()
        };
        let stature_length = stature.iter().map(|&j| skeleton.offsets[j].norm()).sum();
        let limited = (0..skeleton.len())
            .filter(|&j| {
                skeleton.limits[j].is_some() && column[j].is_some() && skeleton.parents[j].is_some()
            })
            .collect();
        Refinement {
            skeleton,
            camera,
            points,
            prior,
            temporal,
            weights,
            column,
            root_column,
            heading_column,
            limited,
            group,
            scale_column,
            groups,
            stature,
            stature_length,
            facing: None,
            params,
        }
    }

    /// The problem with the stated forward direction `forward` (camera
    /// frame, unit, horizontal) as a prior of the figure's facing, when
    /// `facing_sigma > 0` and the skeleton has hips.
    pub fn with_facing(mut self, forward: Option<Vector3<f64>>) -> Self {
        self.facing = forward
            .filter(|_| self.weights.facing_sigma > 0.0)
            .and_then(|f| Some((f, self.skeleton.hips()?)))
            .map(|(f, (l, r))| (f, l, r));
        self
    }

    /// The facing row's residual and its derivative by the hip axis l:
    /// r = (l/|l|)·f / σ, ∂r/∂l = (I − u·uᵀ)·f / (|l|·σ).
    fn facing_row(&self, positions: &[Vector3<f64>]) -> Option<(f64, Vector3<f64>)> {
        let (f, l, r) = self.facing?;
        let axis = positions[l] - positions[r];
        let norm = axis.norm().max(1e-9);
        let u = axis / norm;
        let sigma = self.weights.facing_sigma;
        Some((u.dot(&f) / sigma, (f - u * u.dot(&f)) / (norm * sigma)))
    }

    /// The facing row's nonzero Jacobian entries (column, value), columns
    /// possibly repeated: the hip axis moves with every rotation and length
    /// scale on the paths from the hips up to the root.
    fn facing_entries(&self, positions: &[Vector3<f64>]) -> Vec<(usize, f64)> {
        let (Some((_, l, r)), Some((_, d_axis))) = (self.facing, self.facing_row(positions)) else {
            return Vec::new();
        };
        let mut out = Vec::new();
        for (joint, sign) in [(l, 1.0), (r, -1.0)] {
            let mut cur = joint;
            while let Some(a) = self.skeleton.parents[cur] {
                let col = self.column[a].expect("ancestors have children");
                let bone = positions[cur] - positions[a];
                // ∂p/∂δ = −[bone]ₓ, so ∂r/∂δ = −(∂r/∂l)ᵀ[bone]ₓ = (bone × ∂r/∂l)ᵀ.
                let d = bone.cross(&d_axis) * sign;
                for c in 0..3 {
                    out.push((col + c, d[c]));
                }
                if let Some(g) = self.group[cur] {
                    out.push((self.scale_column + g, sign * bone.dot(&d_axis)));
                }
                cur = a;
            }
        }
        out
    }

    /// Number of residual rows.
    fn rows(&self) -> (usize, usize, usize, usize, usize, usize) {
        let reprojection = 2 * self.points.iter().filter(|p| p.is_some()).count();
        let prior = self.prior.map_or(0, |p| p.mean.len());
        let temporal = if self.temporal.is_empty() {
            0
        } else {
            3 * (self.skeleton.len() - 1)
        };
        (
            reprojection,
            prior,
            temporal,
            3 * self.limited.len(),
            self.groups + usize::from(!self.stature.is_empty()),
            usize::from(self.facing.is_some()),
        )
    }

    /// Unit bone direction of joint `j` (camera frame).
    fn direction(&self, positions: &[Vector3<f64>], j: usize) -> Vector3<f64> {
        let p = self.skeleton.parents[j].expect("bones have parents");
        let d = positions[j] - positions[p];
        d / d.norm().max(1e-12)
    }

    /// The camera-to-heading-frame rotation for heading `psi`.
    fn to_heading(&self, psi: f64) -> Matrix3<f64> {
        yaw(-psi).into_inner() * self.camera.rotation.transpose()
    }

    /// Joint-limit excess rows of joint `j`.
    fn limit_rows(&self, state: &RefineState, j: usize) -> [f64; 3] {
        let p = self.skeleton.parents[j].expect("limited joints have parents");
        self.limit_rows_of(&state.pose.global[p], &state.pose.global[j], j)
    }

    /// Joint-limit excess rows of joint `j` with global rotation `child`
    /// under a parent with global rotation `parent`.
    fn limit_rows_of(
        &self,
        parent: &UnitQuaternion<f64>,
        child: &UnitQuaternion<f64>,
        j: usize,
    ) -> [f64; 3] {
        let local = parent.inverse() * child;
        let [z, y, x] = decompose(&local, [2, 1, 0]);
        let limits = self.skeleton.limits[j].expect("limited");
        let mut out = [0.0; 3];
        for (o, (a, (lo, hi))) in out.iter_mut().zip([x, y, z].into_iter().zip(limits)) {
            *o = ((a - hi).max(0.0) + (a - lo).min(0.0)) / self.weights.limit_sigma;
        }
        out
    }

    /// The Jacobian of joint `j`'s limit rows by its own and its parent's
    /// rotation: (parameter column, derivative of the three rows) per
    /// column; `None` where it is 0 (every angle inside its limits).
    ///
    /// With local = R_z(z)·R_y(y)·R_x(x), a turn ω (parent frame) on the
    /// left changes the angles by E⁻¹·ω, E = [R_z·R_y·x̂ | R_z·ŷ | ẑ]; the
    /// joint's own turn δ (camera frame) is ω = R_pᵀ·δ, its parent's
    /// ω = −R_pᵀ·δ. An angle past a limit moves its row by 1/σ per radian.
    /// Near gimbal lock (cos y < 0.1) by central differences instead.
    fn limit_jacobian(&self, state: &RefineState, j: usize) -> Option<[(usize, [f64; 3]); 6]> {
        let p = self.skeleton.parents[j].expect("limited joints have parents");
        let (gp, gj) = (&state.pose.global[p], &state.pose.global[j]);
        let [z, y, x] = decompose(&(gp.inverse() * gj), [2, 1, 0]);
        let limits = self.skeleton.limits[j].expect("limited");
        let slope: [f64; 3] = [x, y, z]
            .into_iter()
            .zip(limits)
            .map(|(a, (lo, hi))| {
                if a > hi || a < lo {
                    1.0 / self.weights.limit_sigma
                } else {
                    0.0
                }
            })
            .collect::<Vec<f64>>()
            .try_into()
            .expect("three angles");
        if slope.iter().all(|s| *s == 0.0) {
            return None;
        }
        if y.cos() < 0.1 {
            return Some(self.limit_differences(state, j));
        }
        let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), z);
        let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), y);
        let e = Matrix3::from_columns(&[rz * (ry * Vector3::x()), rz * Vector3::y(), Vector3::z()]);
        let rates = e.try_inverse()? * gp.to_rotation_matrix().matrix().transpose();
        let own = Matrix3::from_diagonal(&Vector3::from(slope)) * rates;
        let (cj, cp) = (
            self.column[j].expect("limited joints have children"),
            self.column[p].expect("parents have children"),
        );
        let mut out = [(0, [0.0; 3]); 6];
        for axis in 0..3 {
            let d = [own[(0, axis)], own[(1, axis)], own[(2, axis)]];
            out[axis] = (cj + axis, d);
            out[3 + axis] = (cp + axis, d.map(|v| -v));
        }
        Some(out)
    }

    /// [`Self::limit_jacobian`] by central differences of [`LIMIT_STEP`]
    /// over the joint's and its parent's rotation.
    fn limit_differences(&self, state: &RefineState, j: usize) -> [(usize, [f64; 3]); 6] {
        let p = self.skeleton.parents[j].expect("limited");
        let (gp, gj) = (&state.pose.global[p], &state.pose.global[j]);
        let mut out = [(0, [0.0; 3]); 6];
        let mut k = 0;
        for owner in [j, p] {
            let col = self.column[owner].expect("limited joints and their parents have children");
            for axis in 0..3 {
                let h = LIMIT_STEP;
                let turn = |sign: f64| {
                    let mut v = Vector3::zeros();
                    v[axis] = sign * h;
                    let turned = UnitQuaternion::from_scaled_axis(v) * state.pose.global[owner];
                    if owner == j {
                        self.limit_rows_of(gp, &turned, j)
                    } else {
                        self.limit_rows_of(&turned, gj, j)
                    }
                };
                let (plus, minus) = (turn(1.0), turn(-1.0));
                out[k] = (
                    col + axis,
                    [0, 1, 2].map(|c| (plus[c] - minus[c]) / (2.0 * h)),
                );
                k += 1;
            }
        }
        out
    }
}

/// The turn (radians) of the limit rows' central differences.
const LIMIT_STEP: f64 = 1e-6;

impl Problem for Refinement<'_> {
    type State = RefineState;

    fn residuals(&self, state: &RefineState) -> DVector<f64> {
        let (nr, np, nt, nl, ng, nf) = self.rows();
        let mut r = DVector::zeros(nr + np + nt + nl + ng + nf);
        let pos = state.positions(self.skeleton);
        let k = self.camera.metres_per_unit() / self.weights.reprojection_sigma;
        let mut row = 0;
        for (j, p) in self.points.iter().enumerate() {
            if let Some(o) = p {
                let e = (self.camera.project(&pos[j]) - o) * k;
                r[row] = e.x;
                r[row + 1] = e.y;
                row += 2;
            }
        }
        if let Some(prior) = self.prior {
            let q = self.to_heading(state.heading);
            let mut u = DVector::zeros(np);
            for (i, &j) in prior.bones.iter().enumerate() {
                u.fixed_rows_mut::<3>(3 * i)
                    .copy_from(&(q * self.direction(&pos, j)));
            }
            let w = prior.residual(&u) * self.weights.prior.sqrt();
            r.rows_mut(row, np).copy_from(&w);
            row += np;
        }
        if nt > 0 {
            for j in 1..self.skeleton.len() {
                let e = (self.direction(&pos, j) - self.temporal[j]) / self.weights.temporal_sigma;
                r.fixed_rows_mut::<3>(row).copy_from(&e);
                row += 3;
            }
        }
        for &j in &self.limited {
            for v in self.limit_rows(state, j) {
                r[row] = v;
                row += 1;
            }
        }
        for (j, g) in self.group.iter().enumerate() {
            // The first joint of each group carries its scale.
            if let Some(g) = *g {
                if self.group[..j].iter().all(|h| *h != Some(g)) {
                    r[row + g] = state.scales[j] / self.weights.length_sigma;
                }
            }
        }
        if !self.stature.is_empty() {
            let sum: f64 = self
                .stature
                .iter()
                .map(|&j| self.skeleton.offsets[j].norm() * state.scales[j].exp())
                .sum();
            r[row + self.groups] = (sum / self.stature_length - 1.0) / self.weights.stature_sigma;
        }
        if let Some((v, _)) = self.facing_row(&pos) {
            r[row + ng] = v;
        }
        r
    }

    fn linearise(&self, state: &RefineState) -> (DVector<f64>, DMatrix<f64>) {
        let r = self.residuals(state);
        let (nr, np, nt, nl, ng, _) = self.rows();
        let mut jac = DMatrix::zeros(r.len(), self.params);
        let pos = state.positions(self.skeleton);
        let k = self.camera.metres_per_unit() / self.weights.reprojection_sigma;
        let mut row = 0;
        for (j, p) in self.points.iter().enumerate() {
            if p.is_none() {
                continue;
            }
            let jp = self.camera.project_jacobian(&pos[j]);
            let jp = nalgebra::Matrix2x3::new(
                jp[0][0], jp[0][1], jp[0][2], jp[1][0], jp[1][1], jp[1][2],
            ) * k;
            jac.fixed_view_mut::<2, 2>(row, self.root_column)
                .copy_from(&jp.fixed_columns::<2>(0));
            let mut cur = j;
            while let Some(a) = self.skeleton.parents[cur] {
                let col = self.column[a].expect("ancestors have children");
                let bone = pos[cur] - pos[a];
                let block = jp * (-skew(&bone));
                jac.fixed_view_mut::<2, 3>(row, col).copy_from(&block);
                if let Some(g) = self.group[cur] {
                    let mut view = jac.fixed_view_mut::<2, 1>(row, self.scale_column + g);
                    view += jp * bone;
                }
                cur = a;
            }
            row += 2;
        }
        if let Some(prior) = self.prior {
            let q = self.to_heading(state.heading);
            let s = self.weights.prior.sqrt();
            let hc = self.heading_column.expect("a prior has a heading");
            for (i, &j) in prior.bones.iter().enumerate() {
                let p = self.skeleton.parents[j].expect("bones have parents");
                let col = self.column[p].expect("parents have children");
                let u = self.direction(&pos, j);
                let w = prior.whiten.columns(3 * i, 3) * s;
                let d_rot = &w * (q * -skew(&u));
                let mut view = jac.view_mut((row, col), (np, 3));
                view += d_rot;
                let d_psi = &w * (-Vector3::y().cross(&(q * u)));
                let mut view = jac.view_mut((row, hc), (np, 1));
                view += d_psi;
            }
            row += np;
        }
        if nt > 0 {
            for j in 1..self.skeleton.len() {
                let p = self.skeleton.parents[j].expect("non-root");
                let col = self.column[p].expect("parents have children");
                let block = -skew(&self.direction(&pos, j)) / self.weights.temporal_sigma;
                jac.fixed_view_mut::<3, 3>(row, col).copy_from(&block);
                row += 3;
            }
        }
        debug_assert_eq!(row, nr + np + nt);
        for (i, &j) in self.limited.iter().enumerate() {
            for (col, d) in self.limit_jacobian(state, j).into_iter().flatten() {
                for (c, v) in d.into_iter().enumerate() {
                    jac[(row + 3 * i + c, col)] += v;
                }
            }
        }
        let row = row + nl;
        for g in 0..self.groups {
            jac[(row + g, self.scale_column + g)] = 1.0 / self.weights.length_sigma;
        }
        for &j in &self.stature {
            let g = self.group[j].expect("stature bones have lengths");
            jac[(row + self.groups, self.scale_column + g)] += self.skeleton.offsets[j].norm()
                * state.scales[j].exp()
                / self.stature_length
                / self.weights.stature_sigma;
        }
        for (col, v) in self.facing_entries(&pos) {
            jac[(row + ng, col)] += v;
        }
        (r, jac)
    }

    fn normal_equations(&self, state: &RefineState) -> (DVector<f64>, DMatrix<f64>, DVector<f64>) {
        self.structured_normal_equations(state)
    }

    fn apply(&self, state: &RefineState, delta: &DVector<f64>) -> RefineState {
        let mut out = state.clone();
        for (j, c) in self.column.iter().enumerate() {
            if let Some(c) = c {
                let v = Vector3::new(delta[*c], delta[c + 1], delta[c + 2]);
                out.pose.global[j] = UnitQuaternion::from_scaled_axis(v) * out.pose.global[j];
            }
        }
        out.pose.root.x += delta[self.root_column];
        out.pose.root.y += delta[self.root_column + 1];
        if let Some(h) = self.heading_column {
            out.heading += delta[h];
        }
        for (j, g) in self.group.iter().enumerate() {
            if let Some(g) = g {
                out.scales[j] += delta[self.scale_column + g];
            }
        }
        out
    }
}
