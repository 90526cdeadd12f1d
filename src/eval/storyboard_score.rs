//! The storyboard benchmark's scorer (`bench/storyboard-dev/README.md`,
//! "Scoring"): an output clip's joint positions against the truth's, per
//! frame set (panel, in-between, tail, all), under a translation and a rigid
//! (Kabsch) alignment: MPJPE, pelvis path, facing, NPSS, and toe skate.

use crate::mocap::Clip;
use nalgebra::{Matrix3, Vector3};
use serde::Serialize;
use std::path::Path;

/// The truth's joints, in its order.
pub const TRUTH_JOINTS: [&str; 21] = [
    "Hips",
    "Spine",
    "Chest",
    "Neck",
    "Head",
    "Shoulder_L",
    "UpperArm_L",
    "LowerArm_L",
    "Hand_L",
    "Shoulder_R",
    "UpperArm_R",
    "LowerArm_R",
    "Hand_R",
    "UpperLeg_L",
    "LowerLeg_L",
    "Foot_L",
    "Toes_L",
    "UpperLeg_R",
    "LowerLeg_R",
    "Foot_R",
    "Toes_R",
];

/// The stdlib humanoid's joint for each of [`TRUTH_JOINTS`].
pub const HUMANOID_JOINTS: [&str; 21] = [
    "pelvis",
    "spine",
    "chest",
    "neck",
    "head",
    "shoulder.l",
    "upper_arm.l",
    "forearm.l",
    "hand.l",
    "shoulder.r",
    "upper_arm.r",
    "forearm.r",
    "hand.r",
    "thigh.l",
    "shin.l",
    "foot.l",
    "toe.l",
    "thigh.r",
    "shin.r",
    "foot.r",
    "toe.r",
];

/// Height above the sequence's lowest toe under which a toe is on the
/// floor, cm.
pub const SKATE_THRESHOLD_CM: f64 = 2.0;

/// Joint positions per frame (frames × joints), metres.
pub type Positions = Vec<Vec<Vector3<f64>>>;

/// The frame rate everything is compared at.
const FPS: f64 = 30.0;

fn idx(name: &str) -> usize {
    TRUTH_JOINTS.iter().position(|n| *n == name).unwrap_or(0)
}

/// A case's truth: positions (frames × 21 joints, metres) and panel starts.
#[derive(Debug, Clone)]
pub struct Truth {
    /// Per frame, the 21 joints' global positions.
    pub positions: Vec<Vec<Vector3<f64>>>,
    /// The panels' start frames.
    pub panel_frames: Vec<usize>,
}

#[derive(serde::Deserialize)]
struct TruthJson {
    joint_names: Vec<String>,
    panel_frames: Vec<usize>,
}

/// Reads `{clip}_N{N}.truth.npy` and its `.truth.json` beside it.
pub fn read_truth(npy: &Path) -> Result<Truth, String> {
    let name = npy.to_string_lossy();
    let json_path = match name.strip_suffix(".npy") {
        Some(stem) => std::path::PathBuf::from(format!("{stem}.json")),
        None => return Err(format!("`{name}` is not a .npy file")),
    };
    let text = std::fs::read_to_string(&json_path)
        .map_err(|e| format!("cannot read `{}`: {e}", json_path.display()))?;
    let meta: TruthJson = serde_json::from_str(&text)
        .map_err(|e| format!("`{}` is not a truth file: {e}", json_path.display()))?;
    if meta.joint_names != TRUTH_JOINTS {
        return Err(format!(
            "`{}` names other joints than the benchmark's 21",
            json_path.display()
        ));
    }
    let array: ndarray::Array3<f64> =
        ndarray_npy::read_npy(npy).map_err(|e| format!("cannot read `{name}`: {e}"))?;
    let shape = array.shape();
    if shape[1] != 21 || shape[2] != 3 || shape[0] == 0 {
        return Err(format!("`{name}` has shape {shape:?}, not (F, 21, 3)"));
    }
    let positions = (0..shape[0])
        .map(|f| {
            (0..21)
                .map(|j| Vector3::new(array[[f, j, 0]], array[[f, j, 1]], array[[f, j, 2]]))
                .collect()
        })
        .collect();
    Ok(Truth {
        positions,
        panel_frames: meta.panel_frames,
    })
}

/// For each truth joint, the clip joint of the same role: the humanoid's
/// name or the truth's own name.
pub fn match_joints(clip: &Clip) -> Vec<Option<usize>> {
    (0..21)
        .map(|j| {
            clip.skeleton
                .joint(HUMANOID_JOINTS[j])
                .or_else(|| clip.skeleton.joint(TRUTH_JOINTS[j]))
        })
        .collect()
}

/// The README's body size: pelvis–head plus the four leg bones, at one frame
/// of 21 joints.
pub fn body_size(frame: &[Vector3<f64>]) -> f64 {
    let d = |a: &str, b: &str| (frame[idx(a)] - frame[idx(b)]).norm();
    d("Hips", "Head")
        + d("UpperLeg_L", "LowerLeg_L")
        + d("LowerLeg_L", "Foot_L")
        + d("UpperLeg_R", "LowerLeg_R")
        + d("LowerLeg_R", "Foot_R")
}

/// The unit (metres per output unit) among m, cm, mm and in that brings
/// `size_out` closest to `size_truth` (metres).
pub fn detect_unit(size_out: f64, size_truth: f64) -> f64 {
    let ratio = size_out / size_truth;
    [1.0, 0.01, 0.001, 0.0254]
        .into_iter()
        .min_by(|a, b| {
            let ea = (ratio * a).ln().abs();
            let eb = (ratio * b).ln().abs();
            ea.total_cmp(&eb)
        })
        .unwrap_or(1.0)
}

/// The output's positions on the truth's 21 joints and frames, in metres:
/// FK of every frame, joints matched by name, the unit detected, and the
/// frames compared at 30 fps (last frame held). Unmatched joints are `None`
/// in the returned mask; their positions are left at zero.
pub fn output_positions(clip: &Clip, truth: &Truth) -> Result<(Positions, Vec<bool>), String> {
    let matched = match_joints(clip);
    if matched[0].is_none() {
        return Err("the output has no pelvis (Hips) joint".into());
    }
    if clip.frames() == 0 {
        return Err("the output has no frames".into());
    }
    let raw: Vec<Vec<Vector3<f64>>> = (0..clip.frames())
        .map(|f| {
            let pose = clip.global_pose(f);
            matched
                .iter()
                .map(|m| m.map_or(Vector3::zeros(), |j| pose.positions[j]))
                .collect()
        })
        .collect();
    let mask: Vec<bool> = matched.iter().map(Option::is_some).collect();
    let sized = [0, 4, 13, 14, 15, 17, 18, 19].iter().all(|&j| mask[j]);
    let unit = if sized {
        detect_unit(body_size(&raw[0]), body_size(&truth.positions[0]))
    } else {
        1.0
    };
    let mut rate = 1.0 / clip.frame_time;
    if (rate - rate.round()).abs() <= 0.01 {
        rate = rate.round();
    }
    let last = raw.len() - 1;
    let frames = truth.positions.len();
    let at = |f: usize| -> Vec<Vector3<f64>> {
        if rate == FPS {
            return raw[f.min(last)].clone();
        }
        let x = f as f64 / FPS * rate;
        let k = x.floor() as usize;
        if k >= last {
            return raw[last].clone();
        }
        let u = x - k as f64;
        raw[k]
            .iter()
            .zip(&raw[k + 1])
            .map(|(a, b)| a + (b - a) * u)
            .collect()
    };
    let out = (0..frames)
        .map(|f| at(f).into_iter().map(|p| p * unit).collect())
        .collect();
    Ok((out, mask))
}

/// Frame counts of the four sets.
#[derive(Debug, Clone, Copy, Serialize, PartialEq, Eq)]
pub struct FrameCounts {
    /// Panel start frames.
    pub panel: usize,
    /// Frames strictly between two starts.
    pub inbetween: usize,
    /// Frames after the last start.
    pub tail: usize,
    /// All frames.
    pub all: usize,
}

/// The frame sets of a case of `frames` frames with panels starting at
/// `starts`.
#[derive(Debug, Clone)]
pub struct FrameSets {
    /// Panel start frames.
    pub panel: Vec<usize>,
    /// Frames strictly between two starts.
    pub inbetween: Vec<usize>,
    /// Frames after the last start.
    pub tail: Vec<usize>,
    /// All frames.
    pub all: Vec<usize>,
}

impl FrameSets {
    /// The sets for panel starts `starts` over `frames` frames.
    pub fn new(starts: &[usize], frames: usize) -> FrameSets {
        let panel: Vec<usize> = starts.iter().copied().filter(|&s| s < frames).collect();
        let inbetween = panel.windows(2).flat_map(|w| w[0] + 1..w[1]).collect();
        let tail = match panel.last() {
            Some(&l) => (l + 1..frames).collect(),
            None => Vec::new(),
        };
        FrameSets {
            panel,
            inbetween,
            tail,
            all: (0..frames).collect(),
        }
    }

    /// The counts.
    pub fn counts(&self) -> FrameCounts {
        FrameCounts {
            panel: self.panel.len(),
            inbetween: self.inbetween.len(),
            tail: self.tail.len(),
            all: self.all.len(),
        }
    }
}

/// The rotation and translation minimising Σ |R p + t − q|² (Kabsch, no
/// scale, no reflection).
pub fn kabsch(p: &[Vector3<f64>], q: &[Vector3<f64>]) -> (Matrix3<f64>, Vector3<f64>) {
    let n = p.len().max(1) as f64;
    let pc = p.iter().sum::<Vector3<f64>>() / n;
    let qc = q.iter().sum::<Vector3<f64>>() / n;
    let mut h = Matrix3::zeros();
    for (a, b) in p.iter().zip(q) {
        h += (a - pc) * (b - qc).transpose();
    }
    let svd = h.svd(true, true);
    let (Some(u), Some(vt)) = (svd.u, svd.v_t) else {
        return (Matrix3::identity(), qc - pc);
    };
    let v = vt.transpose();
    let mut d = Matrix3::identity();
    if (v * u.transpose()).determinant() < 0.0 {
        d[(2, 2)] = -1.0;
    }
    let r = v * d * u.transpose();
    (r, qc - r * pc)
}

/// One window's NPSS terms: (Σ_d G_d emd_d, Σ_d G_d), with G from `truth`.
/// Both are L × D matrices (rows = frames) of column-centred features.
pub fn npss_terms(truth: &[Vec<f64>], pred: &[Vec<f64>]) -> (f64, f64) {
    let l = truth.len();
    let dims = truth.first().map_or(0, Vec::len);
    let spectrum = |x: &[Vec<f64>], d: usize| -> Vec<f64> {
        let mean = x.iter().map(|r| r[d]).sum::<f64>() / l as f64;
        (0..l)
            .map(|k| {
                let re: f64 = x
                    .iter()
                    .enumerate()
                    .map(|(t, r)| {
                        let a = std::f64::consts::TAU * (k * t % l) as f64 / l as f64;
                        (r[d] - mean) * a.cos()
                    })
                    .sum();
                re * re
            })
            .collect()
    };
    let cdf = |g: &[f64]| -> (Vec<f64>, f64) {
        let total: f64 = g.iter().sum();
        let mut acc = 0.0;
        let c = g
            .iter()
            .map(|v| {
                acc += v;
                if total > 0.0 {
                    acc / total
                } else {
                    0.0
                }
            })
            .collect();
        (c, total)
    };
    let (mut num, mut den) = (0.0, 0.0);
    for d in 0..dims {
        let (ct, g) = cdf(&spectrum(truth, d));
        let (cp, _) = cdf(&spectrum(pred, d));
        let emd: f64 = ct.iter().zip(&cp).map(|(a, b)| (a - b).abs()).sum();
        num += g * emd;
        den += g;
    }
    (num, den)
}

/// Mean toe speed on the floor (cm/s) and the sample count of a sequence in
/// metres at 30 fps; `toes` are the joints' indices.
pub fn skate(seq: &[Vec<Vector3<f64>>], toes: &[usize]) -> (f64, usize) {
    let floor = seq
        .iter()
        .flat_map(|f| toes.iter().map(move |&j| f[j].y * 100.0))
        .fold(f64::INFINITY, f64::min);
    let (mut sum, mut n) = (0.0, 0usize);
    for t in 1..seq.len() {
        for &j in toes {
            let (a, b) = (seq[t - 1][j] * 100.0, seq[t][j] * 100.0);
            if b.y < floor + SKATE_THRESHOLD_CM {
                sum += FPS * ((b.x - a.x).powi(2) + (b.z - a.z).powi(2)).sqrt();
                n += 1;
            }
        }
    }
    (if n > 0 { sum / n as f64 } else { 0.0 }, n)
}

/// The metrics under one alignment.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Aligned {
    /// MPJPE over the panel frames, mm.
    pub mpjpe_panel_mm: Option<f64>,
    /// MPJPE over the in-between frames, mm.
    pub mpjpe_inbetween_mm: Option<f64>,
    /// MPJPE over the tail frames, mm (none without a tail).
    pub mpjpe_tail_mm: Option<f64>,
    /// MPJPE over all frames, mm.
    pub mpjpe_all_mm: Option<f64>,
    /// MPJPE over the panel frames with each frame's pelvis moved onto the
    /// truth's, mm: the key poses' shape alone, without their placement.
    pub mpjpe_panel_pose_mm: Option<f64>,
    /// Mean pelvis distance over the panel frames, mm.
    pub root_panel_mm: Option<f64>,
    /// Each truth joint's pelvis-relative error at the panel frames, mm
    /// (`joint_names` order; `None` for an unmatched joint): where the key
    /// poses miss.
    pub panel_pose_per_joint_mm: Vec<Option<f64>>,
    /// Mean pelvis distance, mm.
    pub root_mm: f64,
    /// Mean pelvis distance on the floor plane, mm.
    pub root_xz_mm: f64,
    /// Mean facing error, degrees in [0, 180].
    pub facing_deg: f64,
    /// Mean NPSS over the in-between windows.
    pub npss: Option<f64>,
    /// NPSS pooled over all windows and columns.
    pub npss_pooled: Option<f64>,
    /// Windows scored.
    pub npss_windows: usize,
    /// Each window's NPSS.
    pub npss_per_window: Vec<f64>,
    /// The rigid alignment's rotation, degrees (rigid only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotation_deg: Option<f64>,
}

/// Toe skate of the output and of the truth.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Skate {
    /// Output's mean toe speed on the floor, cm/s.
    pub pred_cm_s: f64,
    /// Truth's, cm/s.
    pub truth_cm_s: f64,
    /// Output's samples.
    pub pred_contacts: usize,
    /// Truth's samples.
    pub truth_contacts: usize,
    /// The floor band, cm.
    pub threshold_cm: f64,
}

/// Every metric of one case.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct CaseScore {
    /// Frames per set.
    pub frames: FrameCounts,
    /// Panels.
    pub panels: usize,
    /// Under the translation alignment.
    pub translation: Aligned,
    /// Under the rigid alignment.
    pub rigid: Aligned,
    /// Toe skate, without alignment.
    pub skate: Skate,
}

/// Scores output positions `pred` (from [`output_positions`], with its
/// joint mask) against `truth`.
pub fn score(pred: &[Vec<Vector3<f64>>], mask: &[bool], truth: &Truth) -> CaseScore {
    let t = &truth.positions;
    let frames = t.len();
    let sets = FrameSets::new(&truth.panel_frames, frames);
    let joints: Vec<usize> = (0..21).filter(|&j| mask[j]).collect();
    let shift = t[0][0] - pred[0][0];
    let translated: Vec<Vec<Vector3<f64>>> = pred
        .iter()
        .map(|f| f.iter().map(|p| p + shift).collect())
        .collect();
    let (ps, qs): (Vec<Vector3<f64>>, Vec<Vector3<f64>>) = (0..frames)
        .flat_map(|f| joints.iter().map(move |&j| (pred[f][j], t[f][j])))
        .unzip();
    let (r, tr) = kabsch(&ps, &qs);
    let rigid: Vec<Vec<Vector3<f64>>> = pred
        .iter()
        .map(|f| f.iter().map(|p| r * p + tr).collect())
        .collect();
    let angle = ((r.trace() - 1.0) / 2.0)
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees();
    let toes: Vec<usize> = [(16, 15), (20, 19)]
        .iter()
        .filter_map(|&(toe, foot)| {
            if mask[toe] {
                Some(toe)
            } else {
                mask[foot].then_some(foot)
            }
        })
        .collect();
    let (pred_cm_s, pred_contacts) = skate(pred, &toes);
    let (truth_cm_s, truth_contacts) = skate(t, &toes);
    let mut rigid_scores = aligned(&rigid, t, &joints, &sets, &truth.panel_frames);
    rigid_scores.rotation_deg = Some(angle);
    CaseScore {
        frames: sets.counts(),
        panels: sets.panel.len(),
        translation: aligned(&translated, t, &joints, &sets, &truth.panel_frames),
        rigid: rigid_scores,
        skate: Skate {
            pred_cm_s,
            truth_cm_s,
            pred_contacts,
            truth_contacts,
            threshold_cm: SKATE_THRESHOLD_CM,
        },
    }
}

fn aligned(
    p: &[Vec<Vector3<f64>>],
    t: &[Vec<Vector3<f64>>],
    joints: &[usize],
    sets: &FrameSets,
    starts: &[usize],
) -> Aligned {
    let mpjpe = |set: &[usize]| -> Option<f64> {
        if set.is_empty() || joints.is_empty() {
            return None;
        }
        let sum: f64 = set
            .iter()
            .flat_map(|&f| joints.iter().map(move |&j| (p[f][j] - t[f][j]).norm()))
            .sum();
        Some(1000.0 * sum / (set.len() * joints.len()) as f64)
    };
    let pose_panel = (!sets.panel.is_empty() && !joints.is_empty()).then(|| {
        let sum: f64 = sets
            .panel
            .iter()
            .flat_map(|&f| {
                joints
                    .iter()
                    .map(move |&j| ((p[f][j] - p[f][0]) - (t[f][j] - t[f][0])).norm())
            })
            .sum();
        1000.0 * sum / (sets.panel.len() * joints.len()) as f64
    });
    let per_joint = (0..21)
        .map(|j| {
            (joints.contains(&j) && !sets.panel.is_empty()).then(|| {
                1000.0
                    * sets
                        .panel
                        .iter()
                        .map(|&f| ((p[f][j] - p[f][0]) - (t[f][j] - t[f][0])).norm())
                        .sum::<f64>()
                    / sets.panel.len() as f64
            })
        })
        .collect();
    let root_panel = (!sets.panel.is_empty()).then(|| {
        1000.0
            * sets
                .panel
                .iter()
                .map(|&f| (p[f][0] - t[f][0]).norm())
                .sum::<f64>()
            / sets.panel.len() as f64
    });
    let n = t.len() as f64;
    let root_mm = 1000.0
        * (0..t.len())
            .map(|f| (p[f][0] - t[f][0]).norm())
            .sum::<f64>()
        / n;
    let root_xz_mm = 1000.0
        * (0..t.len())
            .map(|f| {
                let d = p[f][0] - t[f][0];
                (d.x * d.x + d.z * d.z).sqrt()
            })
            .sum::<f64>()
        / n;
    let (ul, ur) = (idx("UpperLeg_L"), idx("UpperLeg_R"));
    let psi = |f: &[Vector3<f64>]| {
        let l = f[ul] - f[ur];
        (-l.z).atan2(l.x)
    };
    let facing_deg = (0..t.len())
        .map(|f| {
            let d = (psi(&p[f]) - psi(&t[f])).to_degrees().rem_euclid(360.0);
            d.min(360.0 - d)
        })
        .sum::<f64>()
        / n;
    let features = |x: &[Vec<Vector3<f64>>], a: usize, b: usize| -> Vec<Vec<f64>> {
        (a + 1..b)
            .map(|f| {
                joints
                    .iter()
                    .filter(|&&j| j != 0)
                    .flat_map(|&j| {
                        let d = x[f][j] - x[f][0];
                        [d.x, d.y, d.z]
                    })
                    .collect()
            })
            .collect()
    };
    let mut per_window = Vec::new();
    let (mut num, mut den) = (0.0, 0.0);
    for w in starts.windows(2) {
        let (a, b) = (w[0], w[1]);
        if b <= a + 2 || b > t.len() {
            continue;
        }
        let (wn, wd) = npss_terms(&features(t, a, b), &features(p, a, b));
        per_window.push(if wd > 0.0 { wn / wd } else { 0.0 });
        num += wn;
        den += wd;
    }
    let windows = per_window.len();
    Aligned {
        mpjpe_panel_mm: mpjpe(&sets.panel),
        mpjpe_inbetween_mm: mpjpe(&sets.inbetween),
        mpjpe_tail_mm: mpjpe(&sets.tail),
        mpjpe_all_mm: mpjpe(&sets.all),
        mpjpe_panel_pose_mm: pose_panel,
        root_panel_mm: root_panel,
        panel_pose_per_joint_mm: per_joint,
        root_mm,
        root_xz_mm,
        facing_deg,
        npss: (windows > 0).then(|| per_window.iter().sum::<f64>() / windows as f64),
        npss_pooled: (windows > 0).then(|| if den > 0.0 { num / den } else { 0.0 }),
        npss_windows: windows,
        npss_per_window: per_window,
        rotation_deg: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    fn cloud() -> Vec<Vector3<f64>> {
        (0..10)
            .map(|i| {
                let x = i as f64;
                Vector3::new(x.sin(), 0.3 * x, (x * 0.7).cos())
            })
            .collect()
    }

    #[test]
    fn kabsch_is_identity_on_identical_data() {
        let p = cloud();
        let (r, t) = kabsch(&p, &p);
        assert!((r - Matrix3::identity()).norm() < 1e-9);
        assert!(t.norm() < 1e-9);
    }

    #[test]
    fn kabsch_undoes_a_rigid_motion() {
        let p = cloud();
        let rot = Rotation3::from_euler_angles(0.2, -0.4, 0.9);
        let q: Vec<_> = p
            .iter()
            .map(|x| rot * x + Vector3::new(1.0, 2.0, 3.0))
            .collect();
        let (r, t) = kabsch(&p, &q);
        for (a, b) in p.iter().zip(&q) {
            assert!((r * a + t - b).norm() < 1e-9);
        }
    }

    #[test]
    fn units_are_detected() {
        assert_eq!(detect_unit(1.6, 1.5), 1.0);
        assert_eq!(detect_unit(160.0, 1.5), 0.01);
        assert_eq!(detect_unit(1500.0, 1.5), 0.001);
        assert_eq!(detect_unit(60.0, 1.5), 0.0254);
    }

    #[test]
    fn npss_is_zero_for_identical_windows() {
        let w: Vec<Vec<f64>> = (0..14)
            .map(|t| (0..6).map(|d| ((t * (d + 1)) as f64 * 0.3).sin()).collect())
            .collect();
        let (num, den) = npss_terms(&w, &w);
        assert!(den > 0.0);
        assert!(num.abs() < 1e-12);
    }

    #[test]
    fn frame_sets_split_the_clip() {
        let s = FrameSets::new(&[0, 15, 30], 40);
        let c = s.counts();
        assert_eq!((c.panel, c.inbetween, c.tail, c.all), (3, 28, 9, 40));
    }

    #[test]
    fn skate_counts_floor_samples() {
        let seq: Vec<Vec<Vector3<f64>>> = (0..3)
            .map(|t| vec![Vector3::new(t as f64 * 0.01, 0.0, 0.0)])
            .collect();
        let (v, n) = skate(&seq, &[0]);
        assert_eq!(n, 2);
        assert!((v - 30.0).abs() < 1e-9);
    }
}
