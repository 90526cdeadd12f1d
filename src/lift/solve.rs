//! Lifting one drawn figure: Taylor depths, sign search, Levenberg–Marquardt
//! (brief, "Lifting"; paper section 2.2, the geometric-constraint method).

use super::camera::LiftCamera;
use super::knn::{nearest, FacingPrior, Neighbour};
use super::lm::{minimise, LmOptions, LmReport, Problem};
use super::pose::PoseState;
use super::prior::{heading, yaw, PosePrior};
use super::refine::{RefineState, RefineWeights, Refinement};
use super::signs::{SignProblem, SignWeights};
use super::skeleton::LiftSkeleton;
use super::taylor::{place, ray_distance2, signs_of, solutions};
use nalgebra::{Rotation3, UnitQuaternion, Vector2, Vector3};

/// What is known about one figure.
#[derive(Debug, Clone, Copy)]
pub struct LiftInput<'a> {
    /// The joint tree with the character's bone lengths (metres).
    pub skeleton: &'a LiftSkeleton,
    /// The camera the figure was drawn through.
    pub camera: &'a LiftCamera,
    /// The drawn image point of every joint, `None` where not drawn; joint 0
    /// (the pelvis) must be drawn for the root to be placed.
    pub points: &'a [Option<Vector2<f64>>],
    /// Which drawn joints have a point of their own (a stroke's end, one
    /// point per joint) rather than one placed along a chain stroke; empty
    /// when every drawn joint does.
    pub marked: &'a [bool],
    /// The library's pose prior, if any.
    pub prior: Option<&'a PosePrior>,
    /// Neighbouring key poses (world positions of every joint), for
    /// temporal coherence; may be empty.
    pub neighbours: &'a [Vec<Vector3<f64>>],
    /// The direction the figure is known to face (camera frame, unit,
    /// horizontal), if the storyboard says: a prior of the sign search.
    pub facing: Option<Vector3<f64>>,
}

/// Settings of [`lift`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LiftOptions {
    /// Library poses the sign search starts from.
    pub candidates: usize,
    /// Library poses nearest to the drawing whose bone directions the sign
    /// score's library term measures against (see [`SignWeights::library`]).
    pub library_poses: usize,
    /// Weight of the stated facing in the search for the library pose that
    /// places the undrawn bones of a figure whose hips are not marked (see
    /// [`FacingPrior::weight`]); 0 leaves the search to the drawing alone.
    pub neighbour_facing: f64,
    /// Weights of the sign score.
    pub signs: SignWeights,
    /// Weights of the refinement; `reprojection_sigma` is a floor when
    /// `estimate_noise` is set.
    pub refine: RefineWeights,
    /// Estimate the drawing's noise from bones drawn longer than they are
    /// and weigh the reprojection error by it.
    pub estimate_noise: bool,
    /// The Levenberg–Marquardt settings.
    pub lm: LmOptions,
    /// How loosely lengths known only approximately hold, for
    /// [`LiftOptions::with_approximate_lengths`].
    pub approximate: ApproximateLengths,
}

/// The refinement's spread of bone lengths that are only proportions.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ApproximateLengths {
    /// 1σ of the log-ratio of a true bone length to the given one
    /// ([`APPROXIMATE_LENGTH_SIGMA`]).
    pub length_sigma: f64,
    /// 1σ, relative, of the figure's stature ([`APPROXIMATE_STATURE_SIGMA`]).
    pub stature_sigma: f64,
}

impl Default for LiftOptions {
    fn default() -> LiftOptions {
        LiftOptions {
            candidates: 6,
            library_poses: 6,
            neighbour_facing: NEIGHBOUR_FACING,
            signs: SignWeights {
                rules: 20.0,
                prior: 1.0,
                temporal: 5.0,
                facing: FACING_WEIGHT,
                library: LIBRARY_WEIGHT,
            },
            refine: RefineWeights {
                reprojection_sigma: 0.002,
                prior: 1.0,
                // Chosen on the DEV-TRAIN validation split (fixed, exact
                // and sketch, N15 and N30, mean panel + in-between MPJPE):
                // 0.3 gave 706.2 mm summed, 0.6 691.1, 1.2 704.1.
                temporal_sigma: 0.6,
                limit_sigma: 0.05,
                length_sigma: 0.0,
                stature_sigma: 0.0,
                // Chosen on the storyboard validation split (see the
                // settings' provenance).
                facing_sigma: 0.05,
            },
            estimate_noise: true,
            lm: LmOptions::default(),
            approximate: ApproximateLengths {
                length_sigma: APPROXIMATE_LENGTH_SIGMA,
                stature_sigma: APPROXIMATE_STATURE_SIGMA,
            },
        }
    }
}

/// Weight of the stated facing in the search for the library poses that
/// seed the signs and place undrawn bones (a figure drawn with its hips or
/// shoulders on one point shows no facing of its own). Only for figures
/// whose hips are not marked. Chosen on the DEV-TRAIN validation split:
/// summed panel + in-between MPJPE of fixed exact and sketch N15+N30 693.9 mm
/// with 0, 688.4 with 4 (see the settings' provenance).
pub const NEIGHBOUR_FACING: f64 = 4.0;

/// Weight of the stated facing in the sign score, per squared distance of
/// the unit forward directions (4 for a figure turned about): set by hand
/// (not tuned) so that turning a figure about costs as much as two broken
/// anatomical rules, while the ±20° a walk's pelvis swings costs little.
pub const FACING_WEIGHT: f64 = 10.0;

/// Weight of the summed squared distance of the unit bone directions to
/// the nearest of the library poses the sign search starts from. Chosen on
/// the DEV-TRAIN validation split of `eval lift` (library without the
/// sad/old/active styles, test those 33 clips, `--every 4`): stdlib
/// proportions at 2 % noise 80.7 / 76.6 mm (ortho / pinhole) with 0, 80.1 /
/// 76.5 with 2, 79.7 / 74.6 with 10, 78.8 / 74.9 with 30 (which worsens
/// exact clean drawings 9.3 → 10.5 mm); see the settings' provenance.
pub const LIBRARY_WEIGHT: f64 = 10.0;

/// How far (1σ of the log-ratio) the true bone lengths may lie from given
/// lengths that are only proportions, such as the stdlib humanoid's scaled to
/// the character's height. Wide: rigs place the shoulder and spine joints
/// very differently (Bandai Namco's upper-arm bone is a third of the
/// humanoid's, its lower spine bone nearly twice).
pub const APPROXIMATE_LENGTH_SIGMA: f64 = 1.0;

/// How far (1σ, relative) the figure's stature may lie from the given
/// lengths' when those are proportions scaled to the character's height:
/// the height is known, how it divides among the bones is not.
pub const APPROXIMATE_STATURE_SIGMA: f64 = 0.02;

impl LiftOptions {
    /// These options for bone lengths known only approximately (for instance
    /// the stdlib humanoid's proportions scaled to the character's height):
    /// the refinement fits every bone's length, left and right alike, near
    /// the given one, their stature near the given stature.
    pub fn with_approximate_lengths(mut self) -> LiftOptions {
        self.refine.length_sigma = self.approximate.length_sigma;
        self.refine.stature_sigma = self.approximate.stature_sigma;
        self
    }
}

/// A lifted figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Lifted {
    /// Every joint's position in camera coordinates (metres; x right, y
    /// down, z forward; under orthography depth is relative to the pelvis).
    pub positions: Vec<Vector3<f64>>,
    /// Every joint's local rotation: the root's relative to the world, the
    /// others relative to their parent.
    pub local_rotations: Vec<UnitQuaternion<f64>>,
    /// The root's position in camera coordinates.
    pub root: Vector3<f64>,
    /// How well the result explains the drawing and the prior, in (0, 1].
    pub confidence: f64,
    /// Joints whose bone was drawn longer than it is (clamped depth), for a
    /// warning that points at the stroke.
    pub clamped: Vec<usize>,
    /// The depth sign chosen for every bone (+1: child deeper).
    pub signs: Vec<i8>,
    /// Every joint's bone length as lifted (0 at the root): the given
    /// lengths, unless the options let them vary.
    pub lengths: Vec<f64>,
}

impl Lifted {
    /// The positions in world axes (Y up), relative to the camera centre for
    /// a pinhole.
    pub fn world_positions(&self, camera: &LiftCamera) -> Vec<Vector3<f64>> {
        let r = camera.rotation.transpose();
        self.positions.iter().map(|p| r * p).collect()
    }
}

/// Lifts one figure to 3D.
pub fn lift(input: &LiftInput, options: &LiftOptions) -> Lifted {
    let skeleton = input.skeleton;
    let camera = input.camera;
    let temporal = temporal_directions(skeleton, camera, input.neighbours);
    // A stated facing holds the hips only where the drawing does not show
    // them: a drawing that marks them keeps its own reading.
    let stated_facing = input.facing.filter(|_| !shows_facing(input, skeleton));
    let mut weights = options.refine;
    if options.estimate_noise {
        weights.reprojection_sigma =
            weights
                .reprojection_sigma
                .max(noise_estimate(skeleton, camera, input.points));
    }
    let problem = Refinement::new(
        skeleton,
        camera,
        input.points,
        input.prior,
        &temporal,
        weights,
    )
    .with_facing(stated_facing);
    let unscaled = vec![0.0; skeleton.len()];
    let (mut starts, fallback, library) = starts(input, skeleton, options);
    let mut search = SignProblem {
        skeleton,
        camera,
        points: input.points,
        fallback: &fallback,
        prior: input.prior,
        temporal: &temporal,
        facing: input.facing,
        library: &library,
        weights: options.signs,
    };
    let (mut state, mut report) = pass(&search, &starts, &problem, &unscaled, None, &options.lm);
    if weights.length_sigma > 0.0 {
        // The signs were searched with the given lengths; search again with
        // the fitted ones and keep the better fit.
        let fitted = skeleton.with_lengths(&state.lengths(skeleton));
        let mut w2 = weights;
        if options.estimate_noise {
            w2.reprojection_sigma = options.refine.reprojection_sigma.max(noise_estimate(
                &fitted,
                camera,
                input.points,
            ));
        }
        let problem = Refinement::new(skeleton, camera, input.points, input.prior, &temporal, w2)
            .with_facing(stated_facing);
        report.cost = 0.5 * problem.residuals(&state).norm_squared();
        search.skeleton = &fitted;
        let signs = signs_of(skeleton, &state.positions(skeleton));
        starts.insert(0, signs.clone());
        let (again, again_report) = pass(
            &search,
            &starts,
            &problem,
            &state.scales,
            Some((&state, &signs)),
            &options.lm,
        );
        if again_report.cost < report.cost {
            (state, report) = (again, again_report);
        }
    }
    let positions = state.positions(skeleton);
    let rows = 2 * input.points.iter().filter(|p| p.is_some()).count()
        + input.prior.map_or(0, |p| p.mean.len());
    Lifted {
        signs: signs_of(skeleton, &positions),
        local_rotations: state.pose.locals(skeleton, &camera.rotation),
        root: state.pose.root,
        confidence: (-report.cost / rows.max(1) as f64).exp(),
        clamped: clamped(skeleton, camera, input.points, &positions),
        lengths: state.lengths(skeleton),
        positions,
    }
}

/// One sign search from `starts` and a refinement from its result, with
/// log-scales `scales` on the input's lengths; the search places the bones
/// with its own tree's lengths. A `warm` state with its signs is refined
/// further instead when the search picks the same signs.
fn pass(
    search: &SignProblem,
    starts: &[Vec<i8>],
    problem: &Refinement,
    scales: &[f64],
    warm: Option<(&RefineState, &[i8])>,
    lm: &LmOptions,
) -> (RefineState, LmReport) {
    let choice = search.search(starts);
    let lengths = search.skeleton;
    let agrees = |signs: &[i8]| {
        choice
            .signs
            .iter()
            .zip(signs)
            .all(|(a, b)| *a == 0 || a == b)
    };
    let start = match warm {
        // The search chose the signs the warm state has: go on from there.
        Some((state, signs)) if agrees(signs) => state.clone(),
        _ => {
            let mut start = RefineState::new(
                PoseState::fit(lengths, &choice.placement.positions),
                heading(lengths, &world(search.camera, &choice.placement.positions)),
            );
            start.scales = scales.to_vec();
            start
        }
    };
    let (refined, report) = minimise(problem, start.clone(), lm);
    let finite = |s: &RefineState| {
        s.positions(lengths)
            .iter()
            .all(|p| p.iter().all(|x| x.is_finite()))
    };
    if finite(&refined) {
        (refined, report)
    } else {
        let cost = 0.5 * problem.residuals(&start).norm_squared();
        (start, LmReport { cost, ..report })
    }
}

/// Whether the drawing shows which way the figure faces: both hips have
/// points of their own (not placed along a chain stroke, nor left to the
/// pelvis).
fn shows_facing(input: &LiftInput, skeleton: &LiftSkeleton) -> bool {
    let own_point =
        |j: usize| input.points[j].is_some() && input.marked.get(j).copied().unwrap_or(true);
    skeleton
        .hips()
        .is_some_and(|(l, r)| own_point(l) && own_point(r))
}

/// What [`starts`] gives: sign vectors, undrawn bones' directions and the
/// nearest library poses' bone directions.
type Starts = (Vec<Vec<i8>>, Vec<Vector3<f64>>, Vec<Vec<Vector3<f64>>>);

/// The sign vectors the search starts from (those of the `candidates`
/// nearest library poses, all far and all near), the directions of
/// undrawn bones (the nearest pose's, else the rest pose's), for a tree
/// with the bone lengths of `skeleton`, and the unit bone directions of
/// those nearest poses (camera frame).
fn starts(input: &LiftInput, skeleton: &LiftSkeleton, options: &LiftOptions) -> Starts {
    let camera = input.camera;
    let n = skeleton.len();
    let size: f64 = skeleton.lengths().iter().sum();
    let to_camera = camera.rotation;
    let facing = input
        .facing
        .filter(|_| options.neighbour_facing > 0.0)
        .map(|f| {
            let world = camera.rotation.transpose() * f;
            FacingPrior {
                heading: world.x.atan2(world.z),
                weight: options.neighbour_facing,
            }
        });
    // The drawing's own neighbours seed the signs. Where the hips have no
    // points of their own (legs drawn from the pelvis, or placed along a
    // chain stroke), the drawing hardly shows a facing: the nearest pose
    // turned toward the stated one places the undrawn bones. A drawing
    // with its hips marked keeps its own reading.
    let search = |facing, k| {
        input.prior.map_or_else(Vec::new, |prior| {
            nearest(prior, size, camera, input.points, k, facing)
        })
    };
    let directions = |nb: &Neighbour| -> Vec<Vector3<f64>> {
        let pose = &input.prior.expect("neighbours come from a prior").library[nb.index];
        let r = to_camera * yaw(nb.yaw).into_inner();
        (0..n)
            .map(|j| match skeleton.parents[j] {
                None => Vector3::zeros(),
                Some(p) => (r * (pose[j] - pose[p]))
                    .try_normalize(1e-12)
                    .unwrap_or_else(Vector3::zeros),
            })
            .collect()
    };
    let pool = if options.signs.library > 0.0 {
        options.library_poses
    } else {
        0
    };
    let mut candidate_dirs: Vec<Vec<Vector3<f64>>> = search(None, options.candidates.max(pool))
        .iter()
        .map(directions)
        .collect();
    let library: Vec<Vec<Vector3<f64>>> = candidate_dirs.iter().take(pool).cloned().collect();
    candidate_dirs.truncate(options.candidates);
    let faced = facing
        .filter(|_| !shows_facing(input, skeleton))
        .and_then(|_| search(facing, 1).first().map(directions));
    let fallback: Vec<Vector3<f64>> = faced
        .or_else(|| candidate_dirs.first().cloned())
        .unwrap_or_else(|| {
            skeleton
                .offsets
                .iter()
                .map(|o| {
                    (to_camera * o)
                        .try_normalize(1e-12)
                        .unwrap_or_else(Vector3::zeros)
                })
                .collect()
        });
    let mut starts: Vec<Vec<i8>> = candidate_dirs
        .iter()
        .map(|dirs| {
            (0..n)
                .map(|j| {
                    if j == 0 {
                        0
                    } else if dirs[j].z >= 0.0 {
                        1
                    } else {
                        -1
                    }
                })
                .collect()
        })
        .collect();
    starts.push(vec![1; n]);
    starts.push(vec![-1; n]);
    (starts, fallback, library)
}

/// The drawn bones whose child's image ray misses the sphere of the bone's
/// length around the lifted parent: drawn longer than the bone allows.
fn clamped(
    skeleton: &LiftSkeleton,
    camera: &LiftCamera,
    points: &[Option<Vector2<f64>>],
    positions: &[Vector3<f64>],
) -> Vec<usize> {
    let lengths = skeleton.lengths();
    (1..skeleton.len())
        .filter(|&j| {
            let p = skeleton.parents[j].expect("non-root");
            match (points[j], points[p]) {
                (Some(uv), Some(_)) => solutions(camera, &positions[p], &uv, lengths[j])
                    .1
                    .is_none(),
                _ => false,
            }
        })
        .collect()
}

/// Camera-frame positions turned to world axes.
fn world(camera: &LiftCamera, positions: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let r = Rotation3::from_matrix_unchecked(camera.rotation.transpose());
    positions.iter().map(|p| r * p).collect()
}

/// The mean unit bone direction of the neighbouring key poses, per joint,
/// in camera coordinates; empty without neighbours.
fn temporal_directions(
    skeleton: &LiftSkeleton,
    camera: &LiftCamera,
    neighbours: &[Vec<Vector3<f64>>],
) -> Vec<Vector3<f64>> {
    if neighbours.is_empty() {
        return Vec::new();
    }
    (0..skeleton.len())
        .map(|j| {
            let Some(p) = skeleton.parents[j] else {
                return Vector3::zeros();
            };
            let sum: Vector3<f64> = neighbours
                .iter()
                .filter_map(|pose| (pose[j] - pose[p]).try_normalize(1e-12))
                .sum();
            (camera.rotation * sum)
                .try_normalize(1e-12)
                .unwrap_or_else(Vector3::zeros)
        })
        .collect()
}

/// The drawing's noise (metres, per coordinate) suggested by bones drawn
/// longer than they are: a bone drawn ℓ long with noise σ on both ends has
/// E[ℓ²] = ℓ_true² + 4σ², and ℓ_true ≤ L. Under a pinhole ℓ is measured at
/// the bone's depth (the distance from its parent, placed at the middle of
/// its two depth solutions, to its child's image ray), so perspective alone
/// does not look like noise.
pub fn noise_estimate(
    skeleton: &LiftSkeleton,
    camera: &LiftCamera,
    points: &[Option<Vector2<f64>>],
) -> f64 {
    let lengths = skeleton.lengths();
    let n = skeleton.len();
    let middle = place(
        skeleton,
        camera,
        points,
        &vec![Vector3::zeros(); n],
        &vec![0; n],
    );
    let mut excess = 0.0;
    let mut count = 0usize;
    for j in 1..n {
        let p = skeleton.parents[j].expect("non-root");
        if let (Some(uv), Some(_)) = (points[j], points[p]) {
            let l2 = ray_distance2(camera, &middle.positions[p], &uv);
            excess += (l2 - lengths[j].powi(2)).max(0.0);
            count += 1;
        }
    }
    if count == 0 {
        return 0.0;
    }
    // A heuristic, not tuned: only bones drawn too long show the noise, so
    // the mean excess over all drawn bones understates 4σ²; half of it (not
    // a quarter) makes up for that roughly.
    (excess / count as f64 / 2.0).sqrt()
}
