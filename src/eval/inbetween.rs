//! The in-betweening benchmark (brief, "Evaluation" → In-betweening, and
//! `bench/README.md` for the conventions).
//!
//! For a gap N and each test clip and phase o ∈ {0, N/3, 2N/3}, the keys are
//! frames o, o+N+1, o+2(N+1), … given as full poses; the N frames strictly
//! between two keys are generated and scored. Metrics, averaged over the
//! generated frames of all windows (NPSS over windows): L2Q, L2P, MPJPE (cm),
//! NPSS and foot skate, on every joint of the test clip's own skeleton.

use crate::diag::{Diagnostic, Diagnostics};
use crate::mocap::posture::yaw;
use crate::mocap::{read_bvh, Clip, GlobalPose};
use crate::source::SourceMap;
use nalgebra::{UnitQuaternion, Vector3, Vector4};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Styles of the DEV-TEST clips of the Bandai Namco set (`mocap/README.md`).
pub const DEV_TEST_STYLES: &[&str] = &["happy", "tired", "proud"];

/// The gaps of the protocol.
pub const DEFAULT_GAPS: &[usize] = &[5, 15, 30, 45];

/// Height above the clip's lowest toe height under which a toe counts as on
/// the floor, metres (2 cm).
const CONTACT_HEIGHT: f64 = 0.02;

/// A clip read for the benchmark, with its file stem.
#[derive(Debug, Clone)]
pub struct NamedClip {
    /// The file stem.
    pub name: String,
    /// The clip as the BVH gives it.
    pub clip: Clip,
}

/// An in-betweener under test: from a clip and its key frames, a clip of the
/// same length whose frames strictly between the keys are generated from the
/// keys alone (the other frames are ignored).
pub type Method<'a> = Box<dyn Fn(&Clip, &[usize]) -> Clip + 'a>;

/// The DEV split of a Bandai Namco folder: (DEV-TRAIN, DEV-TEST) in sorted
/// file order; DEV-TEST are the clips whose style is happy, tired or proud.
pub fn dev_split(dir: &Path) -> Result<(Vec<PathBuf>, Vec<PathBuf>), Diagnostic> {
    let files = bvh_files(dir)?;
    let is_test = |p: &PathBuf| {
        let stem = p.file_stem().map(|s| s.to_string_lossy().into_owned());
        let style = stem.as_deref().and_then(|s| s.split('_').nth(2));
        style.is_some_and(|s| DEV_TEST_STYLES.contains(&s))
    };
    let (test, train) = files.into_iter().partition(is_test);
    Ok((train, test))
}

/// The `.bvh` files of `dir`, sorted by name.
pub fn bvh_files(dir: &Path) -> Result<Vec<PathBuf>, Diagnostic> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| Diagnostic::error("E0530", format!("cannot read `{}`: {e}", dir.display())))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x.eq_ignore_ascii_case("bvh")))
        .collect();
    files.sort();
    Ok(files)
}

/// Reads every file of `paths`; all errors are reported together.
pub fn read_clips(
    paths: &[PathBuf],
    sources: &mut SourceMap,
) -> Result<Vec<NamedClip>, Diagnostics> {
    let mut clips = Vec::new();
    let mut errors = Vec::new();
    for path in paths {
        match read_bvh(path, sources) {
            Ok((_, clip)) => clips.push(NamedClip {
                name: path
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                clip,
            }),
            Err(d) => errors.extend(d),
        }
    }
    if errors.is_empty() {
        Ok(clips)
    } else {
        Err(errors)
    }
}

/// The joints the conventions name, found by name in a clip's skeleton.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Roles {
    /// The pelvis (`Hips`).
    pub pelvis: usize,
    /// The left and right hip joints (children of the pelvis).
    pub hips: [usize; 2],
    /// The left and right toe joints.
    pub toes: [usize; 2],
}

impl Roles {
    /// Finds the roles in a skeleton with the Bandai Namco names (`Hips`,
    /// `UpperLeg_L/R`, `Toes_L/R`), the CMU ones (`Hips`, `LeftUpLeg`/
    /// `LHipJoint`, `LeftToe`…) or the stdlib humanoid's (`pelvis`,
    /// `thigh.l`, `toe.l`…).
    pub fn find(clip: &Clip) -> Result<Roles, Diagnostic> {
        let s = &clip.skeleton;
        let any = |names: &[&str]| names.iter().find_map(|n| s.joint(n));
        let missing = |what: &str| {
            Diagnostic::error(
                "E0840",
                format!("the clip's skeleton has no joint for the {what}"),
            )
            .with_help(
                "the benchmark knows Bandai Namco (`Hips`, `UpperLeg_L`, `Toes_L`) and CMU names",
            )
        };
        let pelvis = any(&["Hips", "hips", "pelvis"]).ok_or_else(|| missing("pelvis"))?;
        let hip_l = any(&["UpperLeg_L", "LeftUpLeg", "LHipJoint", "LeftHip", "thigh.l"]);
        let hip_r = any(&[
            "UpperLeg_R",
            "RightUpLeg",
            "RHipJoint",
            "RightHip",
            "thigh.r",
        ]);
        let toe_l = any(&["Toes_L", "LeftToe", "LeftToeBase", "toe.l"]);
        let toe_r = any(&["Toes_R", "RightToe", "RightToeBase", "toe.r"]);
        Ok(Roles {
            pelvis,
            hips: [
                hip_l.ok_or_else(|| missing("left hip"))?,
                hip_r.ok_or_else(|| missing("right hip"))?,
            ],
            toes: [
                toe_l.ok_or_else(|| missing("left toe"))?,
                toe_r.ok_or_else(|| missing("right toe"))?,
            ],
        })
    }

    /// The heading frame of a pose: the rotation about +Y that makes the
    /// character face +Z and the pelvis's floor point, so that a world point
    /// p is `r * (p − origin)` in it. The lateral axis is the pelvis rotation
    /// applied to its right-to-left hip direction; forward = lateral × up.
    pub fn heading_frame(
        &self,
        clip: &Clip,
        f: usize,
        pose: &GlobalPose,
    ) -> (UnitQuaternion<f64>, Vector3<f64>) {
        let local = clip.translation(f, self.hips[0]) - clip.translation(f, self.hips[1]);
        let lateral = pose.rotations[self.pelvis] * local;
        let forward = lateral.cross(&Vector3::y());
        let psi = forward.x.atan2(forward.z);
        let p = pose.positions[self.pelvis];
        (yaw(-psi), Vector3::new(p.x, 0.0, p.z))
    }
}

/// Per-coordinate standard deviations of the training joint positions in
/// their heading frames, for L2P; `None` marks a coordinate left out (std 0).
#[derive(Debug, Clone, PartialEq)]
pub struct PositionScale {
    /// One entry per joint coordinate (`3 · joint + axis`).
    pub std: Vec<Option<f64>>,
}

impl PositionScale {
    /// Fits the scale on every frame of the training clips.
    pub fn fit(train: &[NamedClip], roles: &Roles) -> PositionScale {
        let Some(first) = train.first() else {
            return PositionScale { std: Vec::new() };
        };
        let dim = 3 * first.clip.joint_count();
        let mut sum = vec![0.0; dim];
        let mut sq = vec![0.0; dim];
        let mut count = 0.0;
        for c in train.iter().filter(|c| 3 * c.clip.joint_count() == dim) {
            for f in 0..c.clip.frames() {
                let pose = c.clip.global_pose(f);
                let (r, o) = roles.heading_frame(&c.clip, f, &pose);
                for (j, p) in pose.positions.iter().enumerate() {
                    let q = r * (p - o);
                    for k in 0..3 {
                        sum[3 * j + k] += q[k];
                        sq[3 * j + k] += q[k] * q[k];
                    }
                }
                count += 1.0;
            }
        }
        let std = (0..dim)
            .map(|i| {
                let m = sum[i] / count;
                let v = (sq[i] / count - m * m).max(0.0).sqrt();
                (v > 1e-6).then_some(v)
            })
            .collect();
        PositionScale { std }
    }
}

/// One method's numbers, one entry per gap.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Scores {
    /// Global-quaternion L2 error.
    pub l2q: Vec<f64>,
    /// Normalised global-position L2 error.
    pub l2p: Vec<f64>,
    /// Normalised power spectrum similarity of global quaternions.
    pub npss: Vec<f64>,
    /// Mean per-joint position error, cm.
    pub mpjpe_cm: Vec<f64>,
    /// Mean horizontal toe speed in contact, cm/s.
    pub foot_skate: Vec<f64>,
}

/// The benchmark's result, in the JSON shape of the brief.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Report {
    /// The gaps N.
    pub gaps: Vec<usize>,
    /// Scores per method name.
    pub methods: BTreeMap<String, Scores>,
    /// Foot skate of the ground truth per gap.
    pub foot_skate_gt: Vec<f64>,
    /// Windows scored per gap.
    pub windows: Vec<usize>,
    /// Generated frames scored per gap.
    pub frames: Vec<usize>,
    /// Seconds each method spent generating, summed over gaps.
    pub seconds: BTreeMap<String, f64>,
}

/// Sums of one method's metrics over the windows of one gap.
#[derive(Debug, Clone, Default)]
struct Sums {
    l2q: f64,
    l2p: f64,
    mpjpe: f64,
    npss: f64,
    skate: f64,
    skate_samples: usize,
}

/// The key frames of a clip of `frames` frames for gap `gap` and phase `o`.
pub fn key_frames(frames: usize, gap: usize, phase: usize) -> Vec<usize> {
    (phase..frames).step_by(gap + 1).collect()
}

/// The phases {0, N/3, 2N/3} of gap N.
pub fn phases(gap: usize) -> [usize; 3] {
    [0, gap / 3, 2 * gap / 3]
}

/// Everything the scorer needs about one test clip, computed once.
struct Truth {
    poses: Vec<GlobalPose>,
    contact_height: f64,
    /// Centimetres per unit of the clip (by its height: 1 for Bandai
    /// Namco's centimetres, 100 for clips in metres).
    cm: f64,
}

fn truth(clip: &Clip, roles: &Roles) -> Truth {
    let poses: Vec<GlobalPose> = (0..clip.frames()).map(|f| clip.global_pose(f)).collect();
    let lowest = poses
        .iter()
        .flat_map(|p| roles.toes.map(|t| p.positions[t].y))
        .fold(f64::INFINITY, f64::min);
    let metres = crate::mocap::normalise::infer_unit(crate::mocap::normalise::extent(clip).y)
        .map_or(0.01, |u| u.metres());
    Truth {
        poses,
        contact_height: lowest + CONTACT_HEIGHT / metres,
        cm: 100.0 * metres,
    }
}

/// Horizontal speeds (cm/s) of the toes on frames `a+1..b` while each is
/// below `height`, judged on `poses`' own heights (`cm` per unit).
#[allow(clippy::too_many_arguments)]
fn skate(
    poses: &[GlobalPose],
    roles: &Roles,
    a: usize,
    b: usize,
    height: f64,
    sums: &mut Sums,
    fps: f64,
    cm: f64,
) {
    for f in a + 1..b {
        for t in roles.toes {
            let p = poses[f].positions[t];
            if p.y <= height {
                let q = poses[f - 1].positions[t];
                sums.skate += ((p.x - q.x).powi(2) + (p.z - q.z).powi(2)).sqrt() * fps * cm;
                sums.skate_samples += 1;
            }
        }
    }
}

/// LaFAN1's `fast_npss` of one window: `gt` and `pred` are T×D (frames ×
/// dimensions); the earth mover's distance between the normalised power
/// spectra (real parts of the DFT, squared) per dimension, averaged with the
/// ground truth's total power as weights (dimensions of zero power weigh 0).
pub fn fast_npss(gt: &[Vec<f64>], pred: &[Vec<f64>]) -> f64 {
    let t = gt.len();
    let Some(d) = gt.first().map(Vec::len) else {
        return 0.0;
    };
    let power = |x: &[Vec<f64>], k: usize| -> Vec<f64> {
        (0..t)
            .map(|freq| {
                let re: f64 = (0..t)
                    .map(|n| {
                        let angle = std::f64::consts::TAU * (freq * n) as f64 / t as f64;
                        x[n][k] * angle.cos()
                    })
                    .sum();
                re * re
            })
            .collect()
    };
    let (mut weighted, mut total) = (0.0, 0.0);
    for k in 0..d {
        let pg = power(gt, k);
        let pp = power(pred, k);
        let (sg, sp): (f64, f64) = (pg.iter().sum(), pp.iter().sum());
        if sg <= 0.0 {
            continue;
        }
        let (mut cg, mut cp, mut emd) = (0.0, 0.0, 0.0);
        for i in 0..t {
            cg += pg[i] / sg;
            cp += if sp > 0.0 { pp[i] / sp } else { 0.0 };
            emd += (cp - cg).abs();
        }
        weighted += emd * sg;
        total += sg;
    }
    if total > 0.0 {
        weighted / total
    } else {
        0.0
    }
}

/// Scores one window `a..b` (keys a and b) of a prediction into `sums`.
///
/// L2P divides the difference of the global positions (both in the ground
/// truth's world frame) by the heading-frame training std, as the reference
/// implementation does; L2Q flips each predicted quaternion to the ground
/// truth's hemisphere.
fn score_window(
    pred: &[GlobalPose],
    truth: &Truth,
    scale: &PositionScale,
    a: usize,
    b: usize,
    sums: &mut Sums,
) {
    let mut gt_q: Vec<Vec<f64>> = Vec::with_capacity(b - a - 1);
    let mut pred_q = Vec::with_capacity(b - a - 1);
    for (g, p) in truth.poses[a + 1..b].iter().zip(&pred[a + 1..b]) {
        let (mut l2q, mut l2p, mut mpjpe) = (0.0, 0.0, 0.0);
        let mut gq = Vec::with_capacity(4 * g.rotations.len());
        let mut pq = Vec::with_capacity(4 * g.rotations.len());
        for j in 0..g.positions.len() {
            let mut qg = g.rotations[j].coords;
            // NPSS needs the ground truth sign-continuous along the window.
            if let Some(prev) = gt_q.last() {
                let prev = Vector4::from_column_slice(&prev[4 * j..4 * j + 4]);
                if prev.dot(&qg) < 0.0 {
                    qg = -qg;
                }
            }
            let mut qp = p.rotations[j].coords;
            if qp.dot(&qg) < 0.0 {
                qp = -qp;
            }
            l2q += (qp - qg).norm_squared();
            gq.extend(qg.iter());
            pq.extend(qp.iter());
            let dp = p.positions[j] - g.positions[j];
            mpjpe += dp.norm();
            for k in 0..3 {
                if let Some(s) = scale.std.get(3 * j + k).copied().flatten() {
                    l2p += (dp[k] / s).powi(2);
                }
            }
        }
        sums.l2q += l2q.sqrt();
        sums.l2p += l2p.sqrt();
        sums.mpjpe += mpjpe / g.positions.len() as f64 * truth.cm;
        gt_q.push(gq);
        pred_q.push(pq);
    }
    sums.npss += fast_npss(&gt_q, &pred_q);
}

/// Runs the benchmark: every method on the same windows of every test clip.
/// `train` only gives the L2P scale (the methods bring their own training).
pub fn evaluate(
    train: &[NamedClip],
    test: &[NamedClip],
    gaps: &[usize],
    methods: &[(&str, Method<'_>)],
) -> Result<Report, Diagnostic> {
    let first = test
        .first()
        .or(train.first())
        .ok_or_else(|| Diagnostic::error("E0841", "no clips to evaluate on"))?;
    let roles = Roles::find(&first.clip)?;
    let scale = PositionScale::fit(train, &roles);
    let truths: Vec<Truth> = test.iter().map(|c| truth(&c.clip, &roles)).collect();
    let mut report = Report {
        gaps: gaps.to_vec(),
        ..Report::default()
    };
    let mut gt_skate = Vec::new();
    let mut all: Vec<Vec<Sums>> = vec![Vec::new(); methods.len()];
    for &gap in gaps {
        let (mut windows, mut frames) = (0, 0);
        let mut gt = Sums::default();
        let mut sums = vec![Sums::default(); methods.len()];
        for (c, t) in test.iter().zip(&truths) {
            for phase in phases(gap) {
                let keys = key_frames(c.clip.frames(), gap, phase);
                if keys.len() < 2 {
                    continue;
                }
                windows += keys.len() - 1;
                frames += (keys.len() - 1) * gap;
                for w in keys.windows(2) {
                    skate(
                        &t.poses,
                        &roles,
                        w[0],
                        w[1],
                        t.contact_height,
                        &mut gt,
                        c.clip.fps(),
                        t.cm,
                    );
                }
                for (m, (name, method)) in methods.iter().enumerate() {
                    let start = std::time::Instant::now();
                    let out = method(&c.clip, &keys);
                    *report.seconds.entry(name.to_string()).or_default() +=
                        start.elapsed().as_secs_f64();
                    let pred: Vec<GlobalPose> =
                        (0..out.frames()).map(|f| out.global_pose(f)).collect();
                    for w in keys.windows(2) {
                        score_window(&pred, t, &scale, w[0], w[1], &mut sums[m]);
                        skate(
                            &pred,
                            &roles,
                            w[0],
                            w[1],
                            t.contact_height,
                            &mut sums[m],
                            c.clip.fps(),
                            t.cm,
                        );
                    }
                }
            }
        }
        report.windows.push(windows);
        report.frames.push(frames);
        gt_skate.push(gt.skate / gt.skate_samples.max(1) as f64);
        for (m, s) in sums.into_iter().enumerate() {
            let mut s = s;
            let nf = frames.max(1) as f64;
            s.l2q /= nf;
            s.l2p /= nf;
            s.mpjpe /= nf;
            s.npss /= windows.max(1) as f64;
            s.skate /= s.skate_samples.max(1) as f64;
            all[m].push(s);
        }
    }
    report.foot_skate_gt = gt_skate;
    for ((name, _), sums) in methods.iter().zip(all) {
        report.methods.insert(
            name.to_string(),
            Scores {
                l2q: sums.iter().map(|s| s.l2q).collect(),
                l2p: sums.iter().map(|s| s.l2p).collect(),
                npss: sums.iter().map(|s| s.npss).collect(),
                mpjpe_cm: sums.iter().map(|s| s.mpjpe).collect(),
                foot_skate: sums.iter().map(|s| s.skate).collect(),
            },
        );
    }
    Ok(report)
}

/// The report as a Markdown table in the layout of `bench/README.md`.
pub fn table(report: &Report) -> String {
    use std::fmt::Write;
    let mut out = String::from("| metric | method |");
    for g in &report.gaps {
        let _ = write!(out, " N={g} |");
    }
    out.push_str("\n|---|---|");
    out.push_str(&"---|".repeat(report.gaps.len()));
    out.push('\n');
    type Getter = fn(&Scores) -> &Vec<f64>;
    let metrics: [(&str, Getter, usize); 5] = [
        ("L2Q", |s| &s.l2q, 3),
        ("L2P", |s| &s.l2p, 2),
        ("MPJPE cm", |s| &s.mpjpe_cm, 2),
        ("NPSS", |s| &s.npss, 4),
        ("foot skate cm/s", |s| &s.foot_skate, 1),
    ];
    for (label, get, digits) in metrics {
        for (name, s) in &report.methods {
            let _ = write!(out, "| {label} | {} |", name.to_uppercase());
            for v in get(s) {
                let _ = write!(out, " {v:.digits$} |");
            }
            out.push('\n');
        }
    }
    let _ = write!(out, "| foot skate cm/s | ground truth |");
    for v in &report.foot_skate_gt {
        let _ = write!(out, " {v:.1} |");
    }
    let _ = write!(out, "\n| windows | — |");
    for v in &report.windows {
        let _ = write!(out, " {v} |");
    }
    out.push('\n');
    out
}
