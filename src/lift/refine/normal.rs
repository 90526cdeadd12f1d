//! The refinement's normal equations JᵀJ and Jᵀr from the structure of its
//! Jacobian, without forming it: a drawn joint's two rows touch only the
//! root, its ancestors' rotations and their length scales; a bone's
//! temporal rows only its parent's rotation; a limited joint's rows only
//! its own and its parent's. The prior's rows are dense, but they are the
//! whitening W times a block-sparse D (each bone direction depends on its
//! parent's rotation and the heading alone), so their share is
//! s²·Dᵀ(WᵀW)D with the prior's precision WᵀW computed once per prior.
//!
//! The values are those of [`Refinement::linearise`]'s Jacobian; only the
//! order of the sums differs.

use super::{skew, RefineState, Refinement};
use crate::lift::lm::Problem;
use nalgebra::{DMatrix, DVector, Matrix2x3, Matrix3, Vector3};

/// Adds to the lower triangle of JᵀJ (column major, `n` × `n`) and to Jᵀr
/// the `R` rows whose nonzero columns are `entries` (column, the rows'
/// values there; columns distinct) and whose residuals are `e`.
fn add_rows<const R: usize>(
    jtj: &mut [f64],
    n: usize,
    g: &mut DVector<f64>,
    entries: &[(usize, [f64; R])],
    e: &[f64; R],
) {
    for (i, &(a, va)) in entries.iter().enumerate() {
        g[a] += (0..R).map(|k| va[k] * e[k]).sum::<f64>();
        for &(b, vb) in &entries[..=i] {
            let (hi, lo) = if a >= b { (a, b) } else { (b, a) };
            jtj[lo * n + hi] += (0..R).map(|k| va[k] * vb[k]).sum::<f64>();
        }
    }
}

/// Adds `value` at column `col` of a sparse row list, merging a column
/// already listed.
fn push<const R: usize>(entries: &mut Vec<(usize, [f64; R])>, col: usize, value: [f64; R]) {
    match entries.iter_mut().find(|(c, _)| *c == col) {
        Some((_, v)) => {
            for k in 0..R {
                v[k] += value[k];
            }
        }
        None => entries.push((col, value)),
    }
}

impl Refinement<'_> {
    /// Residuals, JᵀJ and Jᵀr at `state` (see the module documentation).
    pub(super) fn structured_normal_equations(
        &self,
        state: &RefineState,
    ) -> (DVector<f64>, DMatrix<f64>, DVector<f64>) {
        let r = self.residuals(state);
        let (nr, np, nt, nl, ng, nf) = self.rows();
        let n = self.params;
        let mut jtj: DMatrix<f64> = DMatrix::zeros(n, n);
        let lower = jtj.as_mut_slice();
        let mut g = DVector::zeros(n);
        let pos = state.positions(self.skeleton);
        let k = self.camera.metres_per_unit() / self.weights.reprojection_sigma;
        let mut row = 0;
        let mut entries: Vec<(usize, [f64; 2])> = Vec::new();
        for (j, p) in self.points.iter().enumerate() {
            if p.is_none() {
                continue;
            }
            let jp = self.camera.project_jacobian(&pos[j]);
            let jp = Matrix2x3::new(jp[0][0], jp[0][1], jp[0][2], jp[1][0], jp[1][1], jp[1][2]) * k;
            entries.clear();
            entries.push((self.root_column, [jp[(0, 0)], jp[(1, 0)]]));
            entries.push((self.root_column + 1, [jp[(0, 1)], jp[(1, 1)]]));
            let mut cur = j;
            while let Some(a) = self.skeleton.parents[cur] {
                let col = self.column[a].expect("ancestors have children");
                let bone = pos[cur] - pos[a];
                let block = jp * (-skew(&bone));
                for c in 0..3 {
                    push(&mut entries, col + c, [block[(0, c)], block[(1, c)]]);
                }
                if let Some(gr) = self.group[cur] {
                    let d = jp * bone;
                    push(&mut entries, self.scale_column + gr, [d.x, d.y]);
                }
                cur = a;
            }
            add_rows(lower, n, &mut g, &entries, &[r[row], r[row + 1]]);
            row += 2;
        }
        if let Some(prior) = self.prior {
            self.add_prior(prior, state, &pos, &r.rows(row, np), lower, &mut g);
            row += np;
        }
        if nt > 0 {
            for j in 1..self.skeleton.len() {
                let p = self.skeleton.parents[j].expect("non-root");
                let col = self.column[p].expect("parents have children");
                let block = -skew(&self.direction(&pos, j)) / self.weights.temporal_sigma;
                let columns: [(usize, [f64; 3]); 3] =
                    [0, 1, 2].map(|c| (col + c, [block[(0, c)], block[(1, c)], block[(2, c)]]));
                add_rows(
                    lower,
                    n,
                    &mut g,
                    &columns,
                    &[r[row], r[row + 1], r[row + 2]],
                );
                row += 3;
            }
        }
        debug_assert_eq!(row, nr + np + nt);
        for (i, &j) in self.limited.iter().enumerate() {
            if let Some(columns) = self.limit_jacobian(state, j) {
                let at = row + 3 * i;
                add_rows(lower, n, &mut g, &columns, &[r[at], r[at + 1], r[at + 2]]);
            }
        }
        let row = row + nl;
        for gr in 0..self.groups {
            let col = self.scale_column + gr;
            add_rows(
                lower,
                n,
                &mut g,
                &[(col, [1.0 / self.weights.length_sigma])],
                &[r[row + gr]],
            );
        }
        if !self.stature.is_empty() {
            let mut columns: Vec<(usize, [f64; 1])> = Vec::new();
            for &j in &self.stature {
                let gr = self.group[j].expect("stature bones have lengths");
                let v = self.skeleton.offsets[j].norm() * state.scales[j].exp()
                    / self.stature_length
                    / self.weights.stature_sigma;
                push(&mut columns, self.scale_column + gr, [v]);
            }
            add_rows(lower, n, &mut g, &columns, &[r[row + self.groups]]);
        }
        if nf > 0 {
            let mut columns: Vec<(usize, [f64; 1])> = Vec::new();
            for (col, v) in self.facing_entries(&pos) {
                push(&mut columns, col, [v]);
            }
            add_rows(lower, n, &mut g, &columns, &[r[row + ng]]);
        }
        jtj.fill_upper_triangle_with_lower_triangle();
        (r, jtj, g)
    }

    /// Adds the prior rows' share, s²·Dᵀ·(WᵀW)·D to the lower triangle of
    /// JᵀJ (column major, `params` × `params`) and s·Dᵀ·Wᵀ·r_p to Jᵀr, D
    /// holding per bone the derivative of its heading-frame direction by
    /// its parent's rotation and by the heading.
    fn add_prior(
        &self,
        prior: &crate::lift::PosePrior,
        state: &RefineState,
        pos: &[Vector3<f64>],
        residuals: &nalgebra::DVectorView<f64>,
        jtj: &mut [f64],
        g: &mut DVector<f64>,
    ) {
        let q = self.to_heading(state.heading);
        let hc = self.heading_column.expect("a prior has a heading");
        let np = prior.mean.len();
        let n = self.params;
        // Per bone: its parent's rotation column, ∂u/∂δ and ∂u/∂ψ.
        let blocks: Vec<(usize, Matrix3<f64>, Vector3<f64>)> = prior
            .bones
            .iter()
            .map(|&j| {
                let p = self.skeleton.parents[j].expect("bones have parents");
                let col = self.column[p].expect("parents have children");
                let u = self.direction(pos, j);
                (col, q * -skew(&u), -Vector3::y().cross(&(q * u)))
            })
            .collect();
        let mut touched: Vec<usize> = vec![hc];
        for (col, _, _) in &blocks {
            if !touched.contains(col) {
                touched.extend([*col, col + 1, col + 2]);
            }
        }
        // T = (WᵀW)·D (column major, np × params), on the touched columns.
        let m = prior.precision().as_slice();
        let mut t = vec![0.0; np * n];
        for (i, (col, b, d)) in blocks.iter().enumerate() {
            let m0 = &m[3 * i * np..(3 * i + 1) * np];
            let m1 = &m[(3 * i + 1) * np..(3 * i + 2) * np];
            let m2 = &m[(3 * i + 2) * np..(3 * i + 3) * np];
            let targets = [
                (*col, b[(0, 0)], b[(1, 0)], b[(2, 0)]),
                (col + 1, b[(0, 1)], b[(1, 1)], b[(2, 1)]),
                (col + 2, b[(0, 2)], b[(1, 2)], b[(2, 2)]),
                (hc, d.x, d.y, d.z),
            ];
            for (c, b0, b1, b2) in targets {
                let out = &mut t[c * np..(c + 1) * np];
                for (r, o) in out.iter_mut().enumerate() {
                    *o += m0[r] * b0 + m1[r] * b1 + m2[r] * b2;
                }
            }
        }
        // JᵀJ += s²·Dᵀ·T; Jᵀr += s·Dᵀ·(Wᵀ·r_p).
        let s2 = self.weights.prior;
        let s = s2.sqrt();
        let v = prior.whiten.tr_mul(residuals);
        for (i, (col, b, d)) in blocks.iter().enumerate() {
            let rows: [usize; 4] = [*col, col + 1, col + 2, hc];
            let weights: [Vector3<f64>; 4] = [
                b.column(0).into_owned(),
                b.column(1).into_owned(),
                b.column(2).into_owned(),
                *d,
            ];
            for (&a, w) in rows.iter().zip(&weights) {
                for &c in touched.iter().filter(|&&c| c <= a) {
                    let tc = &t[c * np + 3 * i..c * np + 3 * i + 3];
                    jtj[c * n + a] += s2 * (w.x * tc[0] + w.y * tc[1] + w.z * tc[2]);
                }
                g[a] += s * (w.x * v[3 * i] + w.y * v[3 * i + 1] + w.z * v[3 * i + 2]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lift::camera::{LiftCamera, Projection};
    use crate::lift::pose::PoseState;
    use crate::lift::prior::{yaw, PosePrior, PriorOptions};
    use crate::lift::refine::RefineWeights;
    use crate::lift::skeleton::LiftSkeleton;
    use nalgebra::{UnitQuaternion, Vector2};

    /// The humanoid rest pose with every joint turned a little differently.
    fn pose(skeleton: &LiftSkeleton, seed: f64) -> Vec<Vector3<f64>> {
        let mut out: Vec<Vector3<f64>> = Vec::new();
        for j in 0..skeleton.len() {
            let at = skeleton.parents[j].map_or_else(Vector3::zeros, |p| out[p]);
            let k = seed + j as f64 * 0.7;
            let turn = UnitQuaternion::from_scaled_axis(Vector3::new(
                0.4 * k.sin(),
                0.6 * (1.3 * k).cos(),
                0.3 * (0.9 * k).sin(),
            ));
            out.push(at + turn * skeleton.offsets[j]);
        }
        out
    }

    #[test]
    fn the_structured_normal_equations_are_those_of_the_dense_jacobian() {
        let skeleton = LiftSkeleton::from_skeleton(crate::stdlib::humanoid(), 1.75);
        let library: Vec<Vec<Vector3<f64>>> = (0..40)
            .map(|i| {
                let turn = yaw(0.3 * i as f64);
                pose(&skeleton, i as f64)
                    .into_iter()
                    .map(|p| turn * p)
                    .collect()
            })
            .collect();
        let options = PriorOptions {
            library_stride: 1,
            ..PriorOptions::default()
        };
        let prior = PosePrior::fit(&skeleton, &library, &options);
        let truth = pose(&skeleton, 100.0);
        for projection in [
            Projection::Orthographic { scale: 2.0 },
            Projection::Pinhole {
                focal: 1.5,
                pelvis_depth: 4.0,
            },
        ] {
            let camera = LiftCamera::orbit(0.5, 0.2, projection);
            let depth = camera.pelvis_depth();
            let seen: Vec<Vector3<f64>> = truth
                .iter()
                .map(|p| camera.rotation * p + Vector3::z() * depth)
                .collect();
            let points: Vec<Option<Vector2<f64>>> = seen
                .iter()
                .enumerate()
                .map(|(j, p)| (j % 5 != 4).then(|| camera.project(p)))
                .collect();
            let temporal: Vec<Vector3<f64>> = (0..skeleton.len())
                .map(|j| match skeleton.parents[j] {
                    None => Vector3::zeros(),
                    Some(p) => (seen[j] - seen[p]).normalize(),
                })
                .collect();
            for length_sigma in [0.0, 0.5] {
                let weights = RefineWeights {
                    reprojection_sigma: 0.01,
                    prior: 1.0,
                    temporal_sigma: 0.6,
                    limit_sigma: 0.05,
                    length_sigma,
                    stature_sigma: if length_sigma > 0.0 { 0.02 } else { 0.0 },
                    facing_sigma: 0.1,
                };
                let problem = Refinement::new(
                    &skeleton,
                    &camera,
                    &points,
                    Some(&prior),
                    &temporal,
                    weights,
                )
                .with_facing(Some(
                    (camera.rotation * Vector3::new(0.6, 0.0, 0.8)).normalize(),
                ));
                assert_eq!(problem.rows().5, 1);
                // Start from a pose unlike the drawn one, some joints past
                // their limits.
                let other: Vec<Vector3<f64>> = pose(&skeleton, 7.0)
                    .iter()
                    .map(|p| camera.rotation * p + Vector3::z() * depth)
                    .collect();
                let mut state = RefineState::new(PoseState::fit(&skeleton, &other), 0.4);
                for (j, s) in state.scales.iter_mut().enumerate() {
                    *s = if length_sigma > 0.0 {
                        0.05 * (j as f64).sin()
                    } else {
                        0.0
                    };
                }
                let (r, jac) = problem.linearise(&state);
                let (r2, jtj, g) = problem.normal_equations(&state);
                assert_eq!(r, r2);
                let want = jac.transpose() * &jac;
                let want_g = jac.transpose() * &r;
                let scale = want.amax();
                assert!(
                    (&jtj - &want).amax() <= 1e-10 * scale,
                    "JᵀJ off by {}",
                    (&jtj - &want).amax()
                );
                assert!((&g - &want_g).amax() <= 1e-10 * want_g.amax().max(1.0));
                // The facing row (the last) is that of central differences.
                let last = r.len() - 1;
                assert!(r[last].abs() > 0.1, "the start faces elsewhere");
                for col in 0..problem.params {
                    let at = |h: f64| {
                        let mut d = DVector::zeros(problem.params);
                        d[col] = h;
                        problem.residuals(&problem.apply(&state, &d))[last]
                    };
                    let want = (at(1e-6) - at(-1e-6)) / 2e-6;
                    let got = jac[(last, col)];
                    assert!(
                        (got - want).abs() <= 1e-5 * (1.0 + want.abs()),
                        "column {col}: {got} vs {want}"
                    );
                }
                // Some limits are exceeded, and their rows' derivatives are
                // those of central differences.
                let mut exceeded = 0;
                for &j in &problem.limited {
                    let Some(analytic) = problem.limit_jacobian(&state, j) else {
                        continue;
                    };
                    exceeded += 1;
                    for ((ca, a), (cd, d)) in
                        analytic.iter().zip(problem.limit_differences(&state, j))
                    {
                        assert_eq!(*ca, cd);
                        for (x, y) in a.iter().zip(d) {
                            assert!((x - y).abs() <= 1e-5 * (1.0 + y.abs()), "{a:?} vs {d:?}");
                        }
                    }
                }
                assert!(exceeded > 0);
            }
        }
    }
}
