//! One body per character: the bone lengths fitted jointly over every panel
//! where the character is drawn on a canvas.
//!
//! A drawing read through its camera's picture shows how long each bone
//! looks, but one drawing leaves a bone's length and its foreshortening
//! entangled. The same person appears in every panel, foreshortened
//! differently in each, so the lengths lifted from the separate drawings
//! (each near the character's declared proportions and stature) are pooled:
//! each bone takes the median of its length ratios over the drawings that
//! show both of its ends. The fitted skeleton is the character's from then
//! on: the figures are lifted again with it, and the motion and the outputs
//! use it.
//!
//! Where the library shows its performers' proportions and
//! [`BodyFitOptions::scale_only`] is set, the body is instead the
//! performers' shape at one size: a single scale fitted to every bone the
//! drawings mark. A drawn bone is never longer than the bone, and a long
//! bone lies across the view in some panel, so the scale is a high quantile
//! of drawn over proportional length. One number is far better determined
//! than twenty lengths: a bone lying across the view gains
//! sqrt((1 + e)² − 1) of its length in false depth when it is fitted e too
//! long (14 % at e = 1 %), so the lengths must be right to well under 1 %.

use super::KeyPose;
use crate::board::Board;
use crate::mocap::proportions::Proportions;
use crate::skeleton::Skeleton;
use crate::stats::{median, quantile};

/// Smallest and largest ratio of a fitted bone to the declared one: wider
/// than any real body differs from the stdlib's proportions, narrow enough
/// that a wild drawing cannot make a limb vanish or a giant.
pub const RATIO_BOUNDS: (f64, f64) = (0.25, 4.0);
/// Drawings of a bone needed before its length is fitted (and bounded by
/// its drawn lengths).
pub const MIN_DRAWINGS: usize = 3;
/// Which of a bone's drawn lengths bounds it from below: the median rather
/// than the longest, so that neither one overlong stroke nor the pen's
/// wobble (which only lengthens bones on average) sets it. Chosen on the
/// DEV-TRAIN validation split (fixed exact, mean panel and in-between
/// MPJPE of N15 and N30: 0.5 gave 50.8/61.8 and 47.1/74.4 mm, 0.9 gave
/// 54.8/67.0 and 51.5/75.8).
pub const DRAWN_QUANTILE: f64 = 0.5;
/// How much longer than its bounding drawn length a bone may be fitted.
pub const DRAWN_SLACK: f64 = 1.25;

/// Settings of [`fit_bodies`]; the defaults are the constants above.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyFitOptions {
    /// Smallest and largest ratio of a fitted bone to the declared one.
    pub ratio_bounds: (f64, f64),
    /// Drawings of a bone needed before its length is fitted.
    pub min_drawings: usize,
    /// Which quantile of a bone's drawn lengths bounds it (0 to 1).
    pub drawn_quantile: f64,
    /// How much longer than its bounding drawn length a bone may be fitted
    /// (ratio).
    pub drawn_slack: f64,
    /// Where the library shows its performers' proportions, fit only the
    /// body's size to the drawings, with those proportions.
    pub scale_only: bool,
    /// Which quantile of the marked bones' drawn over proportional lengths
    /// is the size (0 to 1; 1 is the longest, right for exact drawings).
    pub scale_quantile: f64,
    /// How loosely (1σ of the log-ratio to the declared length) each figure
    /// of a character whose body could not be fitted (its drawings mark too
    /// few bones, as a sketch's chain strokes do) fits its bone lengths
    /// when lifted again.
    pub unfitted_length_sigma: f64,
}

/// Default of [`BodyFitOptions::unfitted_length_sigma`]. Chosen on the
/// DEV-TRAIN validation split (held-out sad/old/active; fixed sketch
/// N15+N30, mean panel + in-between MPJPE): 0 (held, as before) 233.0 mm,
/// 0.05 224.6, 0.1 220.2, 0.2 212.9, 0.5 214.3, 1.0 212.9.
pub const UNFITTED_LENGTH_SIGMA: f64 = 0.2;

/// Default of [`BodyFitOptions::scale_quantile`]. Chosen on the DEV-TRAIN
/// validation split (held-out sad/old/active; fixed exact N15+N30, mean
/// panel + in-between MPJPE): 0.5 101.8 mm, 0.6 95.5, 0.7 91.3, 0.75 92.7,
/// 0.8 94.0, 0.85 92.8, 0.9 97.1, 0.95 104.0, 1.0 150.7 (per-bone fit
/// 110.1). The longest drawn bone overshoots: where the performers' bones
/// and the drawing's joints do not quite correspond, a bone can be drawn
/// longer than its proportional length.
pub const SCALE_QUANTILE: f64 = 0.7;
/// Bones shorter than this share of the height do not set the scale: the
/// pen's wobble is a larger part of their drawn length.
const SHORTEST_SCALE_BONE: f64 = 0.1;

impl Default for BodyFitOptions {
    fn default() -> BodyFitOptions {
        BodyFitOptions {
            ratio_bounds: RATIO_BOUNDS,
            min_drawings: MIN_DRAWINGS,
            drawn_quantile: DRAWN_QUANTILE,
            drawn_slack: DRAWN_SLACK,
            scale_only: true,
            scale_quantile: SCALE_QUANTILE,
            unfitted_length_sigma: UNFITTED_LENGTH_SIGMA,
        }
    }
}

/// The board with every character drawn on a canvas given the body fitted
/// to its drawings (`keys`, lifted with free lengths), and per character
/// whether it was; `None` when no character was. With the library
/// performers' `proportions` (and [`BodyFitOptions::scale_only`]) the body
/// is theirs at the fitted size.
pub fn fit_bodies(
    board: &Board,
    keys: &[KeyPose],
    proportions: Option<&Proportions>,
    options: &BodyFitOptions,
) -> Option<(Board, Vec<bool>)> {
    let mut fitted: Option<Board> = None;
    let mut which = vec![false; board.cast.len()];
    for (c, character) in board.cast.iter().enumerate() {
        let own: Vec<&KeyPose> = canvas_keys(board, keys, c).collect();
        let scaled = proportions.filter(|_| options.scale_only).and_then(|p| {
            let shape = p.apply(&character.skeleton, crate::stdlib::humanoid());
            fit_scale(&shape, character.height, &own, options)
        });
        let skeleton =
            scaled.or_else(|| fit_skeleton(&character.skeleton, character.height, &own, options));
        if let Some(skeleton) = skeleton {
            fitted.get_or_insert_with(|| board.clone()).cast[c].skeleton = skeleton;
            which[c] = true;
        }
    }
    fitted.map(|board| (board, which))
}

/// The key poses of character `c` lifted from drawings on a canvas: the
/// drawings a body is fitted to.
pub(super) fn canvas_keys<'a>(
    board: &'a Board,
    keys: &'a [KeyPose],
    c: usize,
) -> impl Iterator<Item = &'a KeyPose> {
    keys.iter()
        .filter(move |k| k.character == c && board.panels[k.panel].canvas.is_some())
}

/// Whether `key`'s drawing marks both ends of joint `j`'s bone (`parent`
/// being its parent): a joint placed along a stroke by the declared
/// proportions only repeats them.
fn shows_bone(key: &KeyPose, j: usize, parent: usize) -> bool {
    key.marked.get(j) == Some(&true) && key.marked.get(parent) == Some(&true)
}

/// How much higher the pelvis stands on `fitted`'s legs than on
/// `declared`'s: the ratio of the pelvis's rest height above the lowest
/// joint (1 when either has no height).
pub fn leg_ratio(declared: &Skeleton, fitted: &Skeleton) -> f64 {
    let stance = |s: &Skeleton| {
        let rest = s.rest_positions(1.0);
        let lowest = rest.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
        rest.first().map_or(0.0, |p| p[1] - lowest)
    };
    let (a, b) = (stance(declared), stance(fitted));
    if a > 1e-9 && b > 1e-9 && (b / a).is_finite() {
        b / a
    } else {
        1.0
    }
}

/// `shape` (`height` metres tall) scaled as a whole to the drawings in
/// `keys`: by the chosen quantile of the marked long bones' drawn lengths
/// over their lengths in `shape`; `None` with fewer than
/// [`BodyFitOptions::min_drawings`] such bones.
fn fit_scale(
    shape: &Skeleton,
    height: f64,
    keys: &[&KeyPose],
    options: &BodyFitOptions,
) -> Option<Skeleton> {
    let lengths = shape.bone_lengths(height);
    let mut ratios: Vec<f64> = Vec::new();
    for k in keys {
        for (j, joint) in shape.joints.iter().enumerate() {
            let Some(parent) = joint.parent else { continue };
            if !shows_bone(k, j, parent) || lengths[j] < SHORTEST_SCALE_BONE * height {
                continue;
            }
            if let Some(Some(drawn)) = k.drawn_lengths.get(j) {
                let r = drawn / lengths[j];
                if r.is_finite() && r > 0.0 {
                    ratios.push(r);
                }
            }
        }
    }
    if ratios.len() < options.min_drawings {
        return None;
    }
    let scale = quantile(&mut ratios, options.scale_quantile.clamp(0.0, 1.0))
        .clamp(options.ratio_bounds.0, options.ratio_bounds.1);
    let mut out = shape.clone();
    for joint in &mut out.joints[1..] {
        for x in joint.offset.iter_mut() {
            *x *= scale;
        }
    }
    Some(out)
}

/// `skeleton` with each bone drawn in `keys` scaled by the median ratio of
/// its lifted length to its declared length (`height` metres tall); `None`
/// when no bone is marked in enough drawings to be fitted.
fn fit_skeleton(
    skeleton: &Skeleton,
    height: f64,
    keys: &[&KeyPose],
    options: &BodyFitOptions,
) -> Option<Skeleton> {
    if keys.is_empty() {
        return None;
    }
    let mut out = skeleton.clone();
    let mut any = false;
    let lengths = skeleton.bone_lengths(height);
    for (j, joint) in skeleton.joints.iter().enumerate() {
        let Some(parent) = joint.parent else { continue };
        let declared = lengths[j];
        if declared <= 1e-9 {
            continue;
        }
        // A bone counts where the drawing marks both its ends.
        let ratios = |f: &dyn Fn(&KeyPose) -> Option<f64>| -> Vec<f64> {
            keys.iter()
                .filter(|k| shows_bone(k, j, parent))
                .filter_map(|k| f(k))
                .map(|l| l / declared)
                .filter(|r| r.is_finite() && *r > 0.0)
                .collect()
        };
        // One view leaves a bone's length and foreshortening entangled: a
        // bone drawn in fewer panels keeps its declared length.
        let mut lifted = ratios(&|k| k.lengths.get(j).copied());
        if lifted.len() < options.min_drawings {
            continue;
        }
        let mut ratio = median(&mut lifted);
        // How long a bone is drawn (the chosen quantile) bounds it from
        // below, and (seen in several panels) from above.
        let mut drawn = ratios(&|k| k.drawn_lengths.get(j).copied().flatten());
        if drawn.len() >= options.min_drawings {
            let longest = quantile(&mut drawn, options.drawn_quantile);
            ratio = ratio.clamp(longest, longest * options.drawn_slack);
        }
        let ratio = ratio.clamp(options.ratio_bounds.0, options.ratio_bounds.1);
        for x in out.joints[j].offset.iter_mut() {
            *x *= ratio;
        }
        any = true;
    }
    any.then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    fn key(lengths: Vec<f64>, drawn: Vec<bool>) -> KeyPose {
        KeyPose {
            panel: 0,
            character: 0,
            frame: 0,
            rotations: vec![UnitQuaternion::identity(); lengths.len()],
            root: Vector3::zeros(),
            marked: drawn.clone(),
            drawn,
            confidence: 1.0,
            drawn_lengths: vec![None; lengths.len()],
            lengths,
        }
    }

    #[test]
    fn longer_legs_raise_the_pelvis_by_their_share() {
        let declared = crate::stdlib::humanoid().clone();
        assert!((leg_ratio(&declared, &declared) - 1.0).abs() < 1e-12);
        let mut longer = declared.clone();
        let shin = declared.joint("shin.l").expect("shin");
        let shin_r = declared.joint("shin.r").expect("shin");
        for j in [shin, shin_r] {
            for x in longer.joints[j].offset.iter_mut() {
                *x *= 1.2;
            }
        }
        let extra = 0.2 * declared.bone_lengths(1.0)[shin];
        let rest = declared.rest_positions(1.0);
        let lowest = rest.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
        let stance = rest[0][1] - lowest;
        assert!((leg_ratio(&declared, &longer) - (stance + extra) / stance).abs() < 1e-9);
    }

    #[test]
    fn each_bone_takes_the_median_of_the_drawings_that_show_it() {
        let skeleton = crate::stdlib::humanoid().clone();
        let height = 1.5;
        let n = skeleton.joints.len();
        let declared = skeleton.bone_lengths(height);
        let shin = skeleton.joint("shin.l").expect("humanoid has a shin");
        let scaled = |s: f64| {
            let mut l = declared.clone();
            l[shin] *= s;
            l
        };
        let keys = [
            key(scaled(1.1), vec![true; n]),
            key(scaled(1.15), vec![true; n]),
            key(scaled(1.2), vec![true; n]),
            key(scaled(3.0), vec![true; n]),
            key(scaled(9.0), {
                let mut d = vec![true; n];
                d[shin] = false;
                d
            }),
        ];
        let refs: Vec<&KeyPose> = keys.iter().collect();
        let fitted =
            fit_skeleton(&skeleton, height, &refs, &BodyFitOptions::default()).expect("fitted");
        let fitted = fitted.bone_lengths(height);
        assert!((fitted[shin] / declared[shin] - 1.175).abs() < 1e-9);
        let chest = skeleton.joint("chest").expect("humanoid has a chest");
        assert!((fitted[chest] / declared[chest] - 1.0).abs() < 1e-9);
    }

    #[test]
    fn bones_placed_along_a_stroke_keep_their_declared_length() {
        let skeleton = crate::stdlib::humanoid().clone();
        let height = 1.5;
        let n = skeleton.joints.len();
        let declared = skeleton.bone_lengths(height);
        let shin = skeleton.joint("shin.l").expect("humanoid has a shin");
        let mut lengths = declared.clone();
        lengths[shin] *= 1.2;
        // Drawn in every panel, but the knee only placed along the leg.
        let keys: Vec<KeyPose> = (0..4)
            .map(|_| {
                let mut k = key(lengths.clone(), vec![true; n]);
                k.marked[shin] = false;
                k
            })
            .collect();
        let refs: Vec<&KeyPose> = keys.iter().collect();
        let fitted =
            fit_skeleton(&skeleton, height, &refs, &BodyFitOptions::default()).expect("fitted");
        assert!((fitted.bone_lengths(height)[shin] / declared[shin] - 1.0).abs() < 1e-9);
    }

    #[test]
    fn a_shape_is_scaled_by_how_long_its_bones_are_drawn() {
        let shape = crate::stdlib::humanoid().clone();
        let height = 1.5;
        let n = shape.joints.len();
        let lengths = shape.bone_lengths(height);
        // Four drawings, every long bone drawn 0.9 of its proportional length
        // or foreshortened to half of that: the chosen quantile of the
        // ratios is the size.
        let keys: Vec<KeyPose> = (0..4)
            .map(|i| {
                let mut k = key(lengths.clone(), vec![true; n]);
                k.drawn_lengths = lengths
                    .iter()
                    .enumerate()
                    .map(|(j, l)| Some(l * if (j + i) % 4 == 0 { 0.45 } else { 0.9 }))
                    .collect();
                k
            })
            .collect();
        let refs: Vec<&KeyPose> = keys.iter().collect();
        let options = BodyFitOptions::default();
        let fitted = fit_scale(&shape, height, &refs, &options).expect("scaled");
        let out = fitted.bone_lengths(height);
        for j in 1..n {
            assert!((out[j] - 0.9 * lengths[j]).abs() < 1e-9, "joint {j}");
        }
        // Without marked bones the size is not fitted.
        let unmarked: Vec<KeyPose> = keys
            .iter()
            .map(|k| KeyPose {
                marked: vec![false; n],
                ..k.clone()
            })
            .collect();
        let refs: Vec<&KeyPose> = unmarked.iter().collect();
        assert!(fit_scale(&shape, height, &refs, &options).is_none());
    }
}
