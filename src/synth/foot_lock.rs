//! Planted feet stay where they are (issue 13: feet slide): a final pass
//! over a built track that finds each toe's plants — runs of frames where
//! it is low and slow, by the rule of [`super::plants`] — holds the toe at one place through the run with a
//! two-bone leg IK ([`Pose::reach`], the knee bending in its own plane),
//! and fades the correction in and out over the swing frames around the
//! run, so that the foot joins its swing without a jump.

use super::plants::plants;
use super::track_pose::Pose;
use crate::animation::Track;
use crate::skeleton::Skeleton;
use nalgebra::Vector3;

/// Longest fade (s) of the correction before and after a plant.
pub const FADE: f64 = 0.2;
/// Least height (m) over the floor at mid-swing of a toe that goes from
/// one plant to another elsewhere: `LIFT · sin(πu)` over the swing, so that
/// the foot steps (its swing is above [`super::contact::CONTACT_HEIGHT`] for two thirds of
/// it) instead of shuffling along the floor. A toe already higher is left
/// alone.
pub const LIFT: f64 = 0.05;
/// A toe that lands less than this (m) from where it took off did not step.
pub const STEP: f64 = 0.02;
/// Longest break (frames) between two plants of one toe, the toe low all
/// through it, that is held as one plant: a toe that jumps away and back
/// in one frame (at a key where two pieces meet) breaks its plant for the
/// three frames around the jump; it was fast there
/// but never left the floor, and holding the two halves apart would keep
/// that jump.
pub const BREAK_FRAMES: usize = 3;

/// `plants` of the toe at `toes` with the breaks of at most
/// [`BREAK_FRAMES`] frames closed where the toe stays within
/// [`super::plants::PLANT_HEIGHT`] of `floor` through the break.
pub fn close_breaks(
    toes: &[Vector3<f64>],
    plants: Vec<(usize, usize)>,
    floor: f64,
) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::with_capacity(plants.len());
    for (a, b) in plants {
        match out.last_mut() {
            Some(last)
                if a - last.1 - 1 <= BREAK_FRAMES
                    && toes[last.1 + 1..a]
                        .iter()
                        .all(|t| t.y <= floor + super::plants::PLANT_HEIGHT) =>
            {
                last.1 = b
            }
            _ => out.push((a, b)),
        }
    }
    out
}

/// One leg of the humanoid: thigh, shin, foot and toe joints.
#[derive(Debug, Clone, Copy)]
struct Leg {
    thigh: usize,
    shin: usize,
    foot: usize,
    toe: usize,
}

fn legs(skeleton: &Skeleton) -> Option<[Leg; 2]> {
    let leg = |s: &str| -> Option<Leg> {
        Some(Leg {
            thigh: skeleton.joint(&format!("thigh.{s}"))?,
            shin: skeleton.joint(&format!("shin.{s}"))?,
            foot: skeleton.joint(&format!("foot.{s}"))?,
            toe: skeleton.joint(&format!("toe.{s}"))?,
        })
    };
    Some([leg("l")?, leg("r")?])
}

/// The shift of one toe per frame that holds it at the mean of each plant,
/// faded smoothly to zero over at most `fade` frames on either side (and
/// never across half the swing to the next plant, where the next plant's
/// shift takes over), and raises it over `floor` by [`LIFT`] in a swing
/// between plants [`STEP`] or more apart.
pub fn shifts(
    toes: &[Vector3<f64>],
    plants: &[(usize, usize)],
    fade: usize,
    floor: f64,
) -> Vec<Vector3<f64>> {
    let n = toes.len();
    let mut out = vec![Vector3::zeros(); n];
    let flat = |d: Vector3<f64>| Vector3::new(d.x, 0.0, d.z);
    let smooth = |u: f64| u * u * (3.0 - 2.0 * u);
    let mut held: Vec<Option<Vector3<f64>>> = vec![None; n];
    for &(a, b) in plants {
        let mean = toes[a..=b].iter().sum::<Vector3<f64>>() / (b - a + 1) as f64;
        for k in a..=b {
            held[k] = Some(flat(mean - toes[k]));
        }
    }
    for (i, &(a, b)) in plants.iter().enumerate() {
        let before = if i == 0 { a } else { (a - plants[i - 1].1) / 2 };
        let after = match plants.get(i + 1) {
            Some(next) => (next.0 - b) / 2,
            None => n - 1 - b,
        };
        let (start, end) = (held[a].unwrap_or_default(), held[b].unwrap_or_default());
        let reach_in = fade.min(before);
        for d in 1..=reach_in {
            let w = smooth(1.0 - d as f64 / (reach_in + 1) as f64);
            out[a - d] += start * w;
        }
        let reach_out = fade.min(after);
        for d in 1..=reach_out {
            let w = smooth(1.0 - d as f64 / (reach_out + 1) as f64);
            out[b + d] += end * w;
        }
    }
    for (o, h) in out.iter_mut().zip(held) {
        if let Some(h) = h {
            *o = h;
        }
    }
    for w in plants.windows(2) {
        let (from, to) = (w[0].1, w[1].0);
        let (p, q) = (toes[from] + out[from], toes[to] + out[to]);
        if (p - q).xz().norm() < STEP {
            continue;
        }
        for g in from + 1..to {
            let u = (g - from) as f64 / (to - from) as f64;
            let clear = floor + LIFT * (std::f64::consts::PI * u).sin();
            out[g].y = (clear - toes[g].y).max(0.0);
        }
    }
    out
}

/// Locks the planted toes of `track` (on `skeleton` at `height` metres,
/// `fps` frames a second) over the floor at `floor`, m. The drawn key poses
/// at the frames `keys` are kept: the correction fades out toward them.
pub fn lock_feet(
    track: &mut Track,
    skeleton: &Skeleton,
    height: f64,
    fps: f64,
    floor: f64,
    keys: &[usize],
) {
    let Some(legs) = legs(skeleton) else {
        return;
    };
    if track.joints != skeleton.joints.len() || track.root.is_empty() {
        return;
    }
    let frames = track.root.len();
    let fade = (FADE * fps).round().max(1.0) as usize;
    let per_leg: Vec<Vec<Vector3<f64>>> = legs
        .iter()
        .map(|leg| {
            let toes: Vec<Vector3<f64>> = (0..frames)
                .map(|k| Pose::of(track, skeleton, height, k).positions[leg.toe])
                .collect();
            let held = close_breaks(&toes, plants(&toes, floor, fps), floor);
            shifts(&toes, &held, fade, floor)
        })
        .collect();
    // 0 on a drawn key, rising smoothly to 1 a fade away from it.
    let keep = |k: usize| {
        let near = keys
            .iter()
            .map(|&c| c.abs_diff(k))
            .min()
            .unwrap_or(usize::MAX);
        let u = (near as f64 / fade as f64).min(1.0);
        u * u * (3.0 - 2.0 * u)
    };
    for k in 0..frames {
        if per_leg.iter().all(|s| s[k].norm_squared() < 1e-12) {
            continue;
        }
        let weight = keep(k);
        if weight <= 0.0 {
            continue;
        }
        let mut pose = Pose::of(track, skeleton, height, k);
        for (leg, shift) in legs.iter().zip(&per_leg) {
            let d = shift[k] * weight;
            if d.norm_squared() < 1e-12 {
                continue;
            }
            let target = pose.positions[leg.foot] + d;
            pose.reach(leg.thigh, leg.shin, leg.foot, target);
        }
        pose.write(track, k);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sliding_plant_is_held_at_its_mean_and_the_swing_is_left_alone() {
        // A toe on the floor sliding 1 cm a frame for 10 frames, then
        // swinging up and away.
        let mut toes: Vec<Vector3<f64>> = (0..10)
            .map(|k| Vector3::new(0.01 * k as f64, 0.0, 0.0))
            .collect();
        toes.extend((0..10).map(|k| Vector3::new(0.1 + 0.05 * k as f64, 0.1, 0.0)));
        let plants = plants(&toes, 0.0, 30.0);
        assert_eq!(plants, [(0, 9)]);
        let shift = shifts(&toes, &plants, 3, 0.0);
        let held: Vec<f64> = (0..10).map(|k| toes[k].x + shift[k].x).collect();
        assert!(held.iter().all(|x| (x - 0.045).abs() < 1e-9), "{held:?}");
        assert!(shift[10].x.abs() > 0.0 && shift[13].norm() == 0.0);
        assert!(shift[10].x.abs() < shift[9].x.abs());
    }

    #[test]
    fn a_toe_that_jumps_away_and_back_on_the_floor_is_one_plant() {
        let mut toes = vec![Vector3::zeros(); 20];
        toes[10].x = 0.1;
        let found = plants(&toes, 0.0, 30.0);
        assert_eq!(found.len(), 2, "{found:?}");
        assert_eq!(close_breaks(&toes, found.clone(), 0.0), [(0, 19)]);
        // Lifted off the floor in the break, it stepped.
        toes[10].y = 0.1;
        let found = plants(&toes, 0.0, 30.0);
        assert_eq!(close_breaks(&toes, found, 0.0).len(), 2);
    }
}
