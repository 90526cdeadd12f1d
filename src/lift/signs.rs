//! Step 2 of lifting: choosing the depth sign of every bone.
//!
//! 2^bones sign vectors are too many to try, so the search starts from the
//! signs of the nearest library poses and descends: flip one bone, or a whole
//! limb (mirroring it in depth), or the whole figure (the Necker reversal),
//! and keep the flip when the score drops. Bones whose two depth solutions
//! lie within a few millimetres of each other are pruned from the search:
//! their sign does not change the pose. The score is the prior's Mahalanobis
//! distance, the anatomical rules, the distance to neighbouring key poses,
//! to the stated facing and to the nearest of the library poses the search
//! starts from. Scores are remembered across starts.

use super::camera::LiftCamera;
use super::prior::{facing, PosePrior};
use super::rules::violations;
use super::skeleton::{LiftSkeleton, Role};
use super::taylor::{place, Placement};
use nalgebra::{Rotation3, Vector2, Vector3};
use std::collections::HashMap;

/// Bones whose depth solutions are closer than this (metres) are not searched.
const PRUNE: f64 = 0.005;
/// Most descent sweeps from one start.
const MAX_SWEEPS: usize = 6;

/// The weights of the sign score.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SignWeights {
    /// Weight of the anatomical rules' squared violations.
    pub rules: f64,
    /// Weight of the prior's squared Mahalanobis distance.
    pub prior: f64,
    /// Weight of the squared distance of unit bone directions to the
    /// neighbouring key poses'.
    pub temporal: f64,
    /// Weight of the squared distance of the figure's forward direction to
    /// the stated facing.
    pub facing: f64,
    /// Weight of the squared distance of unit bone directions to the
    /// nearest of the library poses the search starts from (turned to the
    /// drawing): a prior with as many modes as the library has poses.
    pub library: f64,
}

/// What the search scores a sign vector with.
pub struct SignProblem<'a> {
    /// The joint tree with the figure's bone lengths.
    pub skeleton: &'a LiftSkeleton,
    /// The camera.
    pub camera: &'a LiftCamera,
    /// The drawing.
    pub points: &'a [Option<Vector2<f64>>],
    /// Directions for undrawn joints (camera frame, unit).
    pub fallback: &'a [Vector3<f64>],
    /// The pose prior, if any.
    pub prior: Option<&'a PosePrior>,
    /// Unit bone directions (camera frame) of the neighbouring key poses,
    /// per joint; empty when there are none.
    pub temporal: &'a [Vector3<f64>],
    /// The stated facing (camera frame, unit), if any.
    pub facing: Option<Vector3<f64>>,
    /// Unit bone directions (camera frame) of the library poses nearest to
    /// the drawing, per pose and joint (zero where a bone has none).
    pub library: &'a [Vec<Vector3<f64>>],
    /// Score weights.
    pub weights: SignWeights,
}

/// The result of the search.
#[derive(Debug, Clone, PartialEq)]
pub struct SignChoice {
    /// The sign of every joint's bone (0 at the root).
    pub signs: Vec<i8>,
    /// The placement they give.
    pub placement: Placement,
    /// Its score.
    pub score: f64,
}

impl SignProblem<'_> {
    /// The score of `signs` and their placement.
    pub fn score(&self, signs: &[i8]) -> (f64, Placement) {
        self.score_below(signs, f64::INFINITY)
    }

    /// [`SignProblem::score`] where it is below `bound`; else some value at
    /// least `bound` (the prior's energy, the dearest term, is summed last
    /// and only as far as needed).
    fn score_below(&self, signs: &[i8], bound: f64) -> (f64, Placement) {
        let placement = place(
            self.skeleton,
            self.camera,
            self.points,
            self.fallback,
            signs,
        );
        let pos = &placement.positions;
        let up = self.camera.up();
        let mut score = self.weights.rules * violations(self.skeleton, pos, &up);
        if !self.temporal.is_empty() {
            for j in 1..self.skeleton.len() {
                let p = self.skeleton.parents[j].expect("non-root");
                let d = pos[j] - pos[p];
                if d.norm() > 1e-9 {
                    score +=
                        self.weights.temporal * (d.normalize() - self.temporal[j]).norm_squared();
                }
            }
        }
        if let Some(stated) = self.facing {
            if let Some(forward) = facing(self.skeleton, pos, &up) {
                score += self.weights.facing * (forward - stated).norm_squared();
            }
        }
        if self.weights.library > 0.0 && !self.library.is_empty() {
            score += self.weights.library * self.library_distance(pos);
        }
        if let Some(prior) = self.prior {
            let to_world = Rotation3::from_matrix_unchecked(self.camera.rotation.transpose());
            let w = self.weights.prior;
            let budget = if w > 0.0 {
                (bound - score) / w
            } else {
                f64::INFINITY
            };
            if budget <= 0.0 {
                return (score, placement);
            }
            score += w * prior.energy_below(self.skeleton, pos, &to_world, budget);
        }
        (score, placement)
    }

    /// The smallest summed squared distance of the unit bone directions of
    /// `pos` to one of the library poses'.
    fn library_distance(&self, pos: &[Vector3<f64>]) -> f64 {
        let directions: Vec<Option<Vector3<f64>>> = (0..self.skeleton.len())
            .map(|j| {
                let p = self.skeleton.parents[j]?;
                (pos[j] - pos[p]).try_normalize(1e-9)
            })
            .collect();
        self.library
            .iter()
            .map(|pose| {
                directions
                    .iter()
                    .zip(pose)
                    .filter(|(_, l)| l.norm_squared() > 0.5)
                    .filter_map(|(d, l)| d.map(|d| (d - l).norm_squared()))
                    .sum::<f64>()
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// The score of `signs` where it is below `bound`, else a value at
    /// least `bound`; remembered in `memo` (different starts descend
    /// through the same sign vectors), with whether it is exact.
    fn score_memo(
        &self,
        signs: &[i8],
        bound: f64,
        memo: &mut HashMap<Vec<i8>, (f64, bool)>,
    ) -> f64 {
        if let Some(&(s, exact)) = memo.get(signs) {
            if exact || s >= bound {
                return s;
            }
        }
        let s = self.score_below(signs, bound).0;
        memo.insert(signs.to_vec(), (s, s < bound));
        s
    }

    /// Descends from each of `starts` and returns the best sign vector found.
    pub fn search(&self, starts: &[Vec<i8>]) -> SignChoice {
        let base = place(
            self.skeleton,
            self.camera,
            self.points,
            self.fallback,
            &vec![1; self.skeleton.len()],
        );
        let free: Vec<usize> = (1..self.skeleton.len())
            .filter(|&j| self.points[j].is_some() && base.spread[j] > PRUNE)
            .collect();
        let groups = self.groups(&free);
        let mut memo: HashMap<Vec<i8>, (f64, bool)> = HashMap::new();
        let mut best: Option<(Vec<i8>, f64)> = None;
        let mut seen: Vec<Vec<i8>> = Vec::new();
        for start in starts {
            let mut signs = start.clone();
            for (j, s) in signs.iter_mut().enumerate().skip(1) {
                if !free.contains(&j) {
                    // Pruned: the middle of the two solutions is off by at
                    // most half the spread either way.
                    *s = 0;
                }
            }
            if seen.contains(&signs) {
                continue;
            }
            seen.push(signs.clone());
            let mut score = self.score_memo(&signs, f64::INFINITY, &mut memo);
            for _ in 0..MAX_SWEEPS {
                let mut improved = false;
                for group in &groups {
                    for &j in group {
                        signs[j] = -signs[j];
                    }
                    let s = self.score_memo(&signs, score - 1e-12, &mut memo);
                    if s < score - 1e-12 {
                        score = s;
                        improved = true;
                    } else {
                        for &j in group {
                            signs[j] = -signs[j];
                        }
                    }
                }
                if !improved {
                    break;
                }
            }
            if best.as_ref().is_none_or(|b| score < b.1) {
                best = Some((signs.clone(), score));
            }
        }
        let signs = best.map_or_else(|| vec![1; self.skeleton.len()], |b| b.0);
        let (score, placement) = self.score(&signs);
        SignChoice {
            signs,
            placement,
            score,
        }
    }

    /// The moves of the descent: every free bone alone, every limb (the free
    /// bones below a shoulder, upper arm or thigh joint) and all free bones.
    fn groups(&self, free: &[usize]) -> Vec<Vec<usize>> {
        let mut groups: Vec<Vec<usize>> = free.iter().map(|&j| vec![j]).collect();
        for j in 0..self.skeleton.len() {
            if matches!(
                self.skeleton.roles[j],
                Some(Role::Shoulder(_) | Role::UpperArm(_) | Role::Thigh(_))
            ) {
                let below: Vec<usize> = free
                    .iter()
                    .copied()
                    .filter(|&k| self.descends(k, j))
                    .collect();
                if below.len() > 1 && !groups.contains(&below) {
                    groups.push(below);
                }
            }
        }
        if free.len() > 1 {
            groups.push(free.to_vec());
        }
        groups
    }

    /// Whether joint `k` is `j` or below it.
    fn descends(&self, mut k: usize, j: usize) -> bool {
        loop {
            if k == j {
                return true;
            }
            match self.skeleton.parents[k] {
                Some(p) => k = p,
                None => return false,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lift::camera::Projection;
    use crate::lift::prior::yaw;

    #[test]
    fn the_library_term_alone_picks_the_library_poses_signs() {
        let skeleton = LiftSkeleton::from_skeleton(crate::stdlib::humanoid(), 1.75);
        let camera = LiftCamera::orbit(0.4, 0.2, Projection::Orthographic { scale: 1.0 });
        // The rest pose, each bone tilted toward or away from the camera.
        let mut world: Vec<Vector3<f64>> = Vec::new();
        for j in 0..skeleton.len() {
            let at = skeleton.parents[j].map_or_else(Vector3::zeros, |p| world[p]);
            let tilt = yaw(if j % 2 == 0 { 0.7 } else { -0.5 });
            let lean = if j % 3 == 0 { -0.4 } else { 0.4 };
            let length = skeleton.offsets[j].norm();
            let bone = (skeleton.offsets[j] + Vector3::z() * lean * length)
                .try_normalize(1e-12)
                .unwrap_or_else(Vector3::zeros);
            world.push(at + tilt * bone * length);
        }
        let truth: Vec<Vector3<f64>> = world.iter().map(|p| camera.rotation * p).collect();
        let points: Vec<Option<Vector2<f64>>> =
            truth.iter().map(|p| Some(camera.project(p))).collect();
        let directions: Vec<Vector3<f64>> = (0..skeleton.len())
            .map(|j| match skeleton.parents[j] {
                None => Vector3::zeros(),
                Some(p) => (truth[j] - truth[p])
                    .try_normalize(1e-12)
                    .unwrap_or_else(Vector3::zeros),
            })
            .collect();
        let fallback = vec![Vector3::zeros(); skeleton.len()];
        let library = [directions];
        let problem = |weight| SignProblem {
            skeleton: &skeleton,
            camera: &camera,
            points: &points,
            fallback: &fallback,
            prior: None,
            temporal: &[],
            facing: None,
            library: &library,
            weights: SignWeights {
                rules: 0.0,
                prior: 0.0,
                temporal: 0.0,
                facing: 0.0,
                library: weight,
            },
        };
        let wrong = |choice: &SignChoice| {
            (1..skeleton.len())
                .filter(|&j| {
                    let p = skeleton.parents[j].unwrap();
                    let (t, q) = (
                        truth[j] - truth[p],
                        choice.placement.positions[j] - choice.placement.positions[p],
                    );
                    t.z.abs() > 0.01 && t.z.signum() != q.z.signum()
                })
                .count()
        };
        let start = vec![vec![1; skeleton.len()]];
        assert!(wrong(&problem(0.0).search(&start)) > 0);
        assert_eq!(wrong(&problem(1.0).search(&start)), 0);
    }
}
