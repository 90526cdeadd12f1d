//! A clip's truth for the storyboard benchmark (`bench/storyboard-dev/
//! README.md`, "Truth" and "Cases"): the 21 joints' global positions from
//! forward kinematics with every channel (centimetres ÷ 100), the cast
//! height, and the pelvis' stage position and facing per frame.

use crate::eval::storyboard_score::TRUTH_JOINTS;
use crate::mocap::Clip;
use ndarray::Array3;

/// The parent of each of [`TRUTH_JOINTS`] (−1 for Hips).
pub const TRUTH_PARENTS: [i64; 21] = [
    -1, 0, 1, 2, 3, 2, 5, 6, 7, 2, 9, 10, 11, 0, 13, 14, 15, 0, 17, 18, 19,
];

/// Added to the head joint's height for the cast height (the data has no
/// head-top joint), metres.
pub const HEAD_TOP_M: f64 = 0.10;

/// What the case generator needs from one clip.
#[derive(Debug, Clone)]
pub struct ClipTruth {
    /// Global positions, shape (frames, 21, 3), metres, Y up.
    pub positions: Array3<f64>,
    /// Max over frames of Head's height above the lowest toe height, plus
    /// [`HEAD_TOP_M`].
    pub height_m: f64,
    /// Per frame, the pelvis yaw in degrees (0 = facing +Z, +90 = +X).
    pub facing_deg: Vec<f64>,
}

impl ClipTruth {
    /// Frames of the clip.
    pub fn frames(&self) -> usize {
        self.positions.shape()[0]
    }

    /// Joint `j`'s position at frame `f`.
    pub fn joint(&self, f: usize, j: usize) -> [f64; 3] {
        [
            self.positions[[f, j, 0]],
            self.positions[[f, j, 1]],
            self.positions[[f, j, 2]],
        ]
    }

    /// The pelvis' mean position over the clip.
    pub fn mean_pelvis(&self) -> [f64; 3] {
        let n = self.frames() as f64;
        let mut m = [0.0; 3];
        for f in 0..self.frames() {
            let p = self.joint(f, 0);
            for c in 0..3 {
                m[c] += p[c];
            }
        }
        m.map(|v| v / n)
    }
}

/// The truth of a Bandai Namco clip, or a message naming what is missing.
pub fn clip_truth(clip: &Clip) -> Result<ClipTruth, String> {
    let sk = &clip.skeleton;
    let index: Vec<usize> = TRUTH_JOINTS
        .iter()
        .map(|n| {
            sk.joint(n)
                .ok_or_else(|| format!("the clip has no `{n}` joint"))
        })
        .collect::<Result<_, _>>()?;
    let frames = clip.frames();
    if frames == 0 {
        return Err("the clip has no frames".into());
    }
    let (hips, leg_l, leg_r) = (index[0], index[13], index[17]);
    let rest_axis = sk.joints[leg_l].offset - sk.joints[leg_r].offset;
    let mut positions = Array3::<f64>::zeros((frames, 21, 3));
    let mut facing_deg = Vec::with_capacity(frames);
    for f in 0..frames {
        let pose = clip.global_pose(f);
        for (j, &k) in index.iter().enumerate() {
            for c in 0..3 {
                positions[[f, j, c]] = pose.positions[k][c] / 100.0;
            }
        }
        // forward = (right→left hip axis) × up = (−l_z, 0, l_x).
        let l = pose.rotations[hips] * rest_axis;
        facing_deg.push((-l.z).atan2(l.x).to_degrees());
    }
    let toe_floor = (0..frames)
        .flat_map(|f| [positions[[f, 16, 1]], positions[[f, 20, 1]]])
        .fold(f64::INFINITY, f64::min);
    let head_top = (0..frames)
        .map(|f| positions[[f, 4, 1]])
        .fold(f64::NEG_INFINITY, f64::max);
    Ok(ClipTruth {
        positions,
        height_m: head_top - toe_floor + HEAD_TOP_M,
        facing_deg,
    })
}
