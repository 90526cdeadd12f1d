//! The library's pose prior: a Gaussian over heading-normalised bone
//! directions (mean and Mahalanobis distance in its PCA basis), plus the
//! library poses themselves for nearest-neighbour search.
//!
//! A pose is described by the unit direction of every bone, pelvis-relative
//! and rotated about +Y so the figure faces +Z (facing = the right-to-left
//! hip vector × up). Bone directions do not depend on the bone lengths, so
//! one prior serves every character with the same joint tree.

use super::skeleton::LiftSkeleton;
use nalgebra::{DMatrix, DVector, Rotation3, SymmetricEigen, Vector3};

/// Settings of [`PosePrior::fit`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PriorOptions {
    /// Smallest variance kept along a principal axis (unit directions live
    /// on spheres, so some axes have none).
    pub variance_floor: f64,
    /// Every how many training poses one is kept for neighbour search.
    pub library_stride: usize,
}

impl Default for PriorOptions {
    fn default() -> PriorOptions {
        PriorOptions {
            variance_floor: 2e-3,
            library_stride: 8,
        }
    }
}

/// A pose prior for one joint tree.
#[derive(Debug, Clone, PartialEq)]
pub struct PosePrior {
    /// The joints whose bones are modelled (every non-root joint with a
    /// non-zero rest offset), in order.
    pub bones: Vec<usize>,
    /// Mean of the stacked heading-normalised bone directions (3 per bone).
    pub mean: DVector<f64>,
    /// Whitening matrix: `whiten · (u − mean)` has unit covariance.
    pub whiten: DMatrix<f64>,
    /// Library poses for neighbour search: per pose, every joint's position
    /// relative to the pelvis in the heading frame, divided by the pose's
    /// summed bone length.
    pub library: Vec<Vec<Vector3<f64>>>,
    /// `whitenᵀ · whiten`, the precision matrix of the directions: the
    /// refinement's normal equations use it instead of the whitened rows.
    precision: DMatrix<f64>,
    /// The rows of `whiten`, row major, largest norm first: the sign
    /// search's energy row by row.
    whiten_rows: Vec<f64>,
}

/// The facing direction (unit, horizontal) of a pose given in a frame where
/// `up` is up, from its hips; `None` when the tree has no hips or they are
/// stacked vertically.
pub fn facing(
    skeleton: &LiftSkeleton,
    positions: &[Vector3<f64>],
    up: &Vector3<f64>,
) -> Option<Vector3<f64>> {
    let (l, r) = skeleton.hips()?;
    let lateral = positions[l] - positions[r];
    let f = lateral.cross(up);
    let f = f - up * f.dot(up);
    (f.norm() > 1e-9).then(|| f.normalize())
}

/// The heading (radians about +Y, 0 facing +Z) of a world-frame pose; 0 when
/// it has no facing.
pub fn heading(skeleton: &LiftSkeleton, world: &[Vector3<f64>]) -> f64 {
    facing(skeleton, world, &Vector3::y()).map_or(0.0, |f| f.x.atan2(f.z))
}

/// The rotation about +Y by `angle`.
pub fn yaw(angle: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::y_axis(), angle)
}

impl PosePrior {
    /// Fits the prior on `poses`, each the world positions (Y up, metres) of
    /// every joint of `skeleton`.
    pub fn fit(
        skeleton: &LiftSkeleton,
        poses: &[Vec<Vector3<f64>>],
        options: &PriorOptions,
    ) -> PosePrior {
        let bones: Vec<usize> = (1..skeleton.len())
            .filter(|&j| skeleton.offsets[j].norm() > 1e-9)
            .collect();
        let dim = 3 * bones.len();
        let mut mean = DVector::zeros(dim);
        let mut second = DMatrix::zeros(dim, dim);
        let mut library = Vec::new();
        for (i, pose) in poses.iter().enumerate() {
            let u = normalised_directions(skeleton, &bones, pose);
            mean += &u;
            second.ger(1.0, &u, &u, 1.0);
            if i % options.library_stride.max(1) == 0 {
                library.push(normalised_positions(skeleton, pose));
            }
        }
        let n = poses.len().max(1) as f64;
        mean /= n;
        let cov = second / n - &mean * mean.transpose();
        let eig = SymmetricEigen::new(cov);
        let mut whiten = eig.eigenvectors.transpose();
        for (mut row, &l) in whiten.row_iter_mut().zip(eig.eigenvalues.iter()) {
            row /= l.max(options.variance_floor).sqrt();
        }
        PosePrior::from_parts(bones, mean, whiten, library)
    }

    /// The prior with these parts (see the fields), for one read back from
    /// a cache.
    pub fn from_parts(
        bones: Vec<usize>,
        mean: DVector<f64>,
        whiten: DMatrix<f64>,
        library: Vec<Vec<Vector3<f64>>>,
    ) -> PosePrior {
        let precision = whiten.transpose() * &whiten;
        // Rows of the largest norm first (the directions the library holds
        // tightest): a sign vector off the library's poses passes the
        // search's bound sooner.
        let mut order: Vec<usize> = (0..whiten.nrows()).collect();
        order.sort_by(|&a, &b| whiten.row(b).norm().total_cmp(&whiten.row(a).norm()));
        let whiten_rows: Vec<f64> = order
            .iter()
            .flat_map(|&r| whiten.row(r).iter().copied().collect::<Vec<f64>>())
            .collect();
        PosePrior {
            bones,
            mean,
            whiten,
            library,
            precision,
            whiten_rows,
        }
    }

    /// `whitenᵀ · whiten`: the squared Mahalanobis distance of `u` is
    /// `(u − mean)ᵀ · precision · (u − mean)`.
    pub fn precision(&self) -> &DMatrix<f64> {
        &self.precision
    }

    /// The whitened residual `whiten · (u − mean)` of stacked
    /// heading-normalised directions `u`.
    pub fn residual(&self, u: &DVector<f64>) -> DVector<f64> {
        // Column by column over the column-major matrix: contiguous axpys,
        // without nalgebra's per-column overhead at these sizes.
        let rows = self.whiten.nrows();
        let mut out = DVector::zeros(rows);
        let w = self.whiten.as_slice();
        for (k, (x, m)) in u.iter().zip(self.mean.iter()).enumerate() {
            let d = x - m;
            for (o, v) in out
                .as_mut_slice()
                .iter_mut()
                .zip(&w[k * rows..(k + 1) * rows])
            {
                *o += v * d;
            }
        }
        out
    }

    /// Squared Mahalanobis distance of a pose given by its positions in a
    /// frame with rotation `to_world` to the world, heading removed.
    pub fn energy(
        &self,
        skeleton: &LiftSkeleton,
        positions: &[Vector3<f64>],
        to_world: &Rotation3<f64>,
    ) -> f64 {
        let world: Vec<Vector3<f64>> = positions.iter().map(|p| to_world * p).collect();
        let u = normalised_directions(skeleton, &self.bones, &world);
        self.residual(&u).norm_squared()
    }
}

impl PosePrior {
    /// [`PosePrior::energy`] where it is below `bound`; else some partial
    /// sum of it that is at least `bound` (the sign search needs no more to
    /// reject a sign vector). Row by row, each row's dot product with
    /// sixteen partial sums, so the value may differ from `energy`'s in the last
    /// bits.
    pub fn energy_below(
        &self,
        skeleton: &LiftSkeleton,
        positions: &[Vector3<f64>],
        to_world: &Rotation3<f64>,
        bound: f64,
    ) -> f64 {
        let world: Vec<Vector3<f64>> = positions.iter().map(|p| to_world * p).collect();
        let u = normalised_directions(skeleton, &self.bones, &world);
        let d: Vec<f64> = u.iter().zip(self.mean.iter()).map(|(a, m)| a - m).collect();
        squares_below(&self.whiten_rows, &d, bound)
    }
}

/// Σᵣ (rowᵣ · d)² over the rows of the row-major `rows` (as long as `d`
/// each), stopping once the sum reaches `bound`; with 4-wide AVX2
/// instructions where the CPU has them (no fused multiply-adds, so both
/// paths give the same bits).
fn squares_below(rows: &[f64], d: &[f64], bound: f64) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2, checked just above.
        return unsafe { squares_below_avx2(rows, d, bound) };
    }
    squares_below_portable(rows, d, bound)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn squares_below_avx2(rows: &[f64], d: &[f64], bound: f64) -> f64 {
    squares_below_portable(rows, d, bound)
}

#[inline(always)]
fn squares_below_portable(rows: &[f64], d: &[f64], bound: f64) -> f64 {
    let mut sum = 0.0;
    if d.is_empty() {
        return sum;
    }
    for row in rows.chunks_exact(d.len()) {
        // Sixteen partial sums: four independent 4-wide accumulators.
        let mut s = [0.0; 16];
        let (cr, cd) = (row.chunks_exact(16), d.chunks_exact(16));
        let mut tail = 0.0;
        for (x, y) in cr.remainder().iter().zip(cd.remainder()) {
            tail += x * y;
        }
        for (x, y) in cr.zip(cd) {
            for k in 0..16 {
                s[k] += x[k] * y[k];
            }
        }
        let mut quarter = [0.0; 4];
        for (k, v) in s.iter().enumerate() {
            quarter[k % 4] += v;
        }
        let x = (quarter[0] + quarter[1]) + (quarter[2] + quarter[3]) + tail;
        sum += x * x;
        if sum >= bound {
            break;
        }
    }
    sum
}

/// Stacked unit directions of `bones`, heading removed, of a world pose.
pub fn normalised_directions(
    skeleton: &LiftSkeleton,
    bones: &[usize],
    world: &[Vector3<f64>],
) -> DVector<f64> {
    let r = yaw(-heading(skeleton, world));
    let mut u = DVector::zeros(3 * bones.len());
    for (i, &j) in bones.iter().enumerate() {
        let p = skeleton.parents[j].expect("bones have parents");
        let d = r * (world[j] - world[p]);
        let d = d / d.norm().max(1e-12);
        u.fixed_rows_mut::<3>(3 * i).copy_from(&d);
    }
    u
}

/// Pelvis-relative positions in the heading frame over the summed bone
/// length of a world pose.
fn normalised_positions(skeleton: &LiftSkeleton, world: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let r = yaw(-heading(skeleton, world));
    let size: f64 = (1..skeleton.len())
        .map(|j| (world[j] - world[skeleton.parents[j].expect("non-root")]).norm())
        .sum::<f64>()
        .max(1e-9);
    world.iter().map(|p| r * (p - world[0]) / size).collect()
}
