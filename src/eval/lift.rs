//! `ekonte eval lift`: the lifting benchmark (brief, "Evaluation" →
//! Lifting; conventions of bench/README.md).
//!
//! Poses: frames 0, 10, 20, … of every test clip in sorted order, the joints
//! from the pelvis down. Views: one seeded generator draws, in this order,
//! every azimuth (uniform in [0°, 360°)), every elevation (uniform in
//! [−10°, 30°]) and every unit noise value; the same views and noise serve
//! both cameras (orthographic in metres; pinhole 4 m from the pelvis,
//! normalised image points) and all noise levels (σ = k · the clean figure's
//! image height). Every method lifts the same figures.

use super::lift_baselines::{flat, greedy, gt_depth, oracle};
use super::lift_data::{clip_files, load_tree, stdlib_lengths, ClipTree, Split};
use super::lift_report::{Condition, LiftReport, MethodScore};
use super::metrics::{depth_order, mpjpe, pa_mpjpe};
use super::rng::Rng;
use crate::diag::{Diagnostic, Diagnostics};
use crate::lift::{lift, LiftCamera, LiftInput, LiftSkeleton, PosePrior, Projection};
use crate::source::SourceMap;
use nalgebra::{Vector2, Vector3};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

/// The noise levels, as fractions of the figure's image height.
pub const NOISE_LEVELS: [f64; 3] = [0.0, 0.02, 0.05];
/// Views per pose.
pub const VIEWS: usize = 4;
/// Frames between test poses.
pub const POSE_STRIDE: usize = 10;
/// Distance of the pinhole camera from the pelvis, metres.
pub const PINHOLE_DISTANCE: f64 = 4.0;
/// Bones whose true depth difference is at most this are not ordered.
pub const DEPTH_GAP: f64 = 0.01;

/// What to run.
#[derive(Debug, Clone)]
pub struct LiftEvalConfig {
    /// Folder of the clips the pose prior is built from.
    pub library: PathBuf,
    /// Folder of the test clips.
    pub test: PathBuf,
    /// Which clips of the folders each side takes.
    pub split: Split,
    /// Seed of the view generator.
    pub seed: u64,
    /// Run the ekonte lifter (else only the baselines, without a library).
    pub ekonte: bool,
    /// Lifter and prior settings ([`crate::lift::settings::Settings::benchmark`]
    /// unless overridden); the board and body knobs are not used here.
    pub settings: crate::lift::settings::Settings,
    /// Score only every n-th test pose (1: all), for quick runs; the views
    /// are drawn for all poses, so a pose keeps its views.
    pub every: usize,
}

/// One test pose: its clip and true world positions.
struct TestPose {
    clip: usize,
    world: Vec<Vector3<f64>>,
}

/// One view of a pose.
struct View {
    azimuth: f64,
    elevation: f64,
    /// Unit noise per joint.
    noise: Vec<Vector2<f64>>,
}

/// Draws the views of `poses` poses of `joints` joints in the protocol's
/// order.
fn draw_views(poses: usize, joints: usize, seed: u64) -> Vec<View> {
    let mut rng = Rng::new(seed);
    let count = poses * VIEWS;
    let az: Vec<f64> = (0..count)
        .map(|_| rng.uniform(0.0, 360.0).to_radians())
        .collect();
    let el: Vec<f64> = (0..count)
        .map(|_| rng.uniform(-10.0, 30.0).to_radians())
        .collect();
    (0..count)
        .map(|i| View {
            azimuth: az[i],
            elevation: el[i],
            noise: (0..joints)
                .map(|_| {
                    let x = rng.normal();
                    Vector2::new(x, rng.normal())
                })
                .collect(),
        })
        .collect()
}

/// Running sums of one method in one condition.
#[derive(Default)]
struct Tally {
    mpjpe: f64,
    pa: f64,
    right: usize,
    counted: usize,
    figures: usize,
    ms: Vec<f64>,
}

impl Tally {
    fn add(
        &mut self,
        pred: &[Vector3<f64>],
        truth: &[Vector3<f64>],
        parents: &[Option<usize>],
        ms: f64,
    ) {
        self.mpjpe += mpjpe(pred, truth);
        self.pa += pa_mpjpe(pred, truth);
        let (r, c) = depth_order(pred, truth, parents, DEPTH_GAP);
        self.right += r;
        self.counted += c;
        self.figures += 1;
        self.ms.push(ms);
    }

    fn score(mut self) -> MethodScore {
        let n = self.figures.max(1) as f64;
        self.ms.sort_by(f64::total_cmp);
        MethodScore {
            mpjpe_mm: 1000.0 * self.mpjpe / n,
            pa_mpjpe_mm: 1000.0 * self.pa / n,
            depth_order: self.right as f64 / self.counted.max(1) as f64,
            ms_per_figure: self.ms.iter().sum::<f64>() / n,
            median_ms: self.ms.get(self.ms.len() / 2).copied().unwrap_or(0.0),
        }
    }
}

/// Reads the test clips and their poses.
fn test_poses(
    config: &LiftEvalConfig,
    sources: &mut SourceMap,
) -> Result<(Vec<ClipTree>, Vec<TestPose>), Diagnostics> {
    let files = clip_files(&config.test, config.split, true)?;
    if files.is_empty() {
        return Err(vec![Diagnostic::error(
            "E0530",
            format!("no test clips in `{}`", config.test.display()),
        )]);
    }
    let mut trees = Vec::new();
    let mut poses = Vec::new();
    for path in &files {
        let tree = load_tree(path, sources)?;
        for f in (0..tree.clip.frames()).step_by(POSE_STRIDE) {
            poses.push(TestPose {
                clip: trees.len(),
                world: tree.positions(f),
            });
        }
        trees.push(tree);
    }
    Ok((trees, poses))
}

/// Builds the pose prior from every `prior_stride`-th frame of the library
/// clips (every frame in the benchmark preset), on the joint tree of `like`
/// (joints matched by name).
fn build_prior(
    config: &LiftEvalConfig,
    like: &LiftSkeleton,
    sources: &mut SourceMap,
) -> Result<PosePrior, Diagnostics> {
    let files = clip_files(&config.library, config.split, false)?;
    let mut poses = Vec::new();
    for path in &files {
        let tree = load_tree(path, sources)?;
        let index: Option<Vec<usize>> = like
            .names
            .iter()
            .map(|n| tree.skeleton.names.iter().position(|m| m == n))
            .collect();
        let Some(index) = index else { continue };
        for f in (0..tree.clip.frames()).step_by(config.settings.prior_stride.max(1)) {
            let world = tree.positions(f);
            poses.push(index.iter().map(|&i| world[i]).collect());
        }
    }
    if poses.is_empty() {
        return Err(vec![Diagnostic::error(
            "E0530",
            format!(
                "no library clips with the test skeleton in `{}`",
                config.library.display()
            ),
        )]);
    }
    Ok(PosePrior::fit(like, &poses, &config.settings.prior))
}

/// The camera of a view.
fn camera(view: &View, pinhole: bool) -> LiftCamera {
    let projection = if pinhole {
        Projection::Pinhole {
            focal: 1.0,
            pelvis_depth: PINHOLE_DISTANCE,
        }
    } else {
        Projection::Orthographic { scale: 1.0 }
    };
    LiftCamera::orbit(view.azimuth, view.elevation, projection)
}

/// Runs the benchmark.
pub fn run(config: &LiftEvalConfig) -> Result<LiftReport, Diagnostics> {
    let mut sources = SourceMap::new();
    let (trees, poses) = test_poses(config, &mut sources)?;
    let joints = trees[0].skeleton.len();
    if trees.iter().any(|t| t.skeleton.len() != joints) {
        return Err(vec![Diagnostic::error(
            "E0530",
            "the test clips do not share one joint tree below the pelvis",
        )]);
    }
    let prior = if config.ekonte {
        Some(build_prior(config, &trees[0].skeleton, &mut sources)?)
    } else {
        None
    };
    let stdlib: Vec<Vec<f64>> = trees.iter().map(stdlib_lengths).collect();
    let views = draw_views(poses.len(), joints, config.seed);
    let mut conditions = Vec::new();
    for proportions in ["exact", "stdlib"] {
        for pinhole in [false, true] {
            for noise in NOISE_LEVELS {
                let mut tallies: BTreeMap<&'static str, Tally> = BTreeMap::new();
                for (i, view) in views.iter().enumerate() {
                    if !(i / VIEWS).is_multiple_of(config.every.max(1)) {
                        continue;
                    }
                    let pose = &poses[i / VIEWS];
                    let tree = &trees[pose.clip];
                    let parents = &tree.skeleton.parents;
                    let cam = camera(view, pinhole);
                    let base = pose.world[0];
                    let truth: Vec<Vector3<f64>> = pose
                        .world
                        .iter()
                        .map(|x| cam.rotation * (x - base) + Vector3::z() * cam.pelvis_depth())
                        .collect();
                    let clean: Vec<Vector2<f64>> = truth.iter().map(|p| cam.project(p)).collect();
                    let (lo, hi) = clean
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                            (lo.min(p.y), hi.max(p.y))
                        });
                    let sigma = noise * (hi - lo);
                    let points: Vec<Vector2<f64>> = clean
                        .iter()
                        .zip(&view.noise)
                        .map(|(p, n)| p + n * sigma)
                        .collect();
                    let lengths: Vec<f64> = if proportions == "exact" {
                        (0..joints)
                            .map(|j| parents[j].map_or(0.0, |p| (truth[j] - truth[p]).norm()))
                            .collect()
                    } else {
                        stdlib[pose.clip].clone()
                    };
                    let skeleton = tree.skeleton.with_lengths(&lengths);
                    let options = if proportions == "exact" {
                        config.settings.figure
                    } else {
                        config.settings.figure.with_approximate_lengths()
                    };
                    let mut timed =
                        |name: &'static str, f: &mut dyn FnMut() -> Vec<Vector3<f64>>| {
                            let t = Instant::now();
                            let pred = f();
                            let ms = t.elapsed().as_secs_f64() * 1000.0;
                            tallies
                                .entry(name)
                                .or_default()
                                .add(&pred, &truth, parents, ms);
                        };
                    timed("flat", &mut || flat(&cam, &points));
                    timed("greedy", &mut || greedy(&skeleton, &cam, &points));
                    timed("oracle", &mut || {
                        oracle(&skeleton, &lengths, &cam, &points, &truth)
                    });
                    timed("gt_depth", &mut || gt_depth(&cam, &points, &truth));
                    if let Some(prior) = &prior {
                        let drawn: Vec<Option<Vector2<f64>>> =
                            points.iter().map(|p| Some(*p)).collect();
                        timed("ekonte", &mut || {
                            let input = LiftInput {
                                skeleton: &skeleton,
                                camera: &cam,
                                points: &drawn,
                                marked: &[],
                                prior: Some(prior),
                                neighbours: &[],
                                facing: None,
                            };
                            lift(&input, &options).positions
                        });
                    }
                }
                conditions.push(Condition {
                    camera: if pinhole { "pinhole" } else { "ortho" },
                    noise,
                    proportions,
                    methods: tallies
                        .into_iter()
                        .map(|(k, t)| (k.to_string(), t.score()))
                        .collect(),
                });
            }
        }
    }
    Ok(LiftReport {
        clips: trees.len(),
        poses: poses.len(),
        figures: views.len().div_ceil(VIEWS * config.every.max(1)) * VIEWS,
        conditions,
    })
}
