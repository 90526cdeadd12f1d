//! Feet stand on their soles at the floor (issue 13: feet in the floor): a
//! final pass that raises a built track wherever the body that is drawn
//! around it ([`crate::emit::body`]) would reach below y = 0 — the soles of
//! a library whose toe joints sit under its floor, a heel or a shoe's
//! corner turned down — smoothly, never by less than a frame needs.

use super::track_pose::Pose;
use crate::animation::Track;
use crate::skeleton::Skeleton;
use nalgebra::Vector3;

/// Half the window (s) over which a lift is spread: the lift of a frame is
/// the mean over ±window of the largest need within ±window, which is
/// never less than its own need and changes by at most a window's share of
/// a need per frame.
pub const WINDOW: f64 = 0.15;

/// How far below y = 0 the body's lowest vertex is at each frame of
/// `track` (0 when above), m. Each vertex follows its one joint rigidly
/// from the rest pose, as in the glTF.
pub fn depths(track: &Track, skeleton: &Skeleton, height: f64) -> Vec<f64> {
    let body = crate::emit::body::body(skeleton, height, [1.0; 3]);
    let offsets = vertex_offsets(&body, &skeleton.rest_positions(height));
    (0..track.root.len())
        .map(|k| {
            let pose = Pose::of(track, skeleton, height, k);
            let lowest = offsets
                .iter()
                .map(|(j, d)| (pose.positions[*j] + pose.world[*j] * d).y)
                .fold(f64::INFINITY, f64::min);
            (-lowest).max(0.0)
        })
        .collect()
}

/// Each vertex of `body` as the joint it follows and its offset from that
/// joint in the rest pose `rest` (stage axes), for placing it rigidly.
pub fn vertex_offsets(
    body: &crate::emit::body::Body,
    rest: &[[f64; 3]],
) -> Vec<(usize, Vector3<f64>)> {
    body.positions
        .iter()
        .zip(&body.joints)
        .map(|(v, &j)| {
            let j = j as usize;
            let v = Vector3::new(v[0] as f64, v[1] as f64, v[2] as f64);
            (j, v - Vector3::from(rest[j]))
        })
        .collect()
}

/// Per frame, how far to raise a motion whose frames need `need` (m), with
/// the window ±`half` frames.
pub fn lifts(need: &[f64], half: usize) -> Vec<f64> {
    let n = need.len();
    let window = |f: usize| f.saturating_sub(half)..(f + half + 1).min(n);
    let peak: Vec<f64> = (0..n)
        .map(|f| need[window(f)].iter().copied().fold(0.0, f64::max))
        .collect();
    (0..n)
        .map(|f| {
            let w = window(f);
            peak[w.clone()].iter().sum::<f64>() / w.len() as f64
        })
        .collect()
}

/// Raises `track` (on `skeleton` at `height` metres, `fps` frames a
/// second) out of the floor.
pub fn stand_on_floor(track: &mut Track, skeleton: &Skeleton, height: f64, fps: f64) {
    if track.joints != skeleton.joints.len() {
        return;
    }
    let need = depths(track, skeleton, height);
    if need.iter().all(|&n| n <= 0.0) {
        return;
    }
    let half = (WINDOW * fps).round() as usize;
    for (root, lift) in track.root.iter_mut().zip(lifts(&need, half)) {
        root[1] += lift;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lift_covers_every_need_and_spreads_over_its_window() {
        let mut need = vec![0.0; 21];
        need[10] = 0.02;
        let lift = lifts(&need, 3);
        assert!(lift.iter().zip(&need).all(|(l, n)| l >= n));
        assert_eq!(lift[0], 0.0);
        assert!(lift[7] > 0.0 && lift[7] < lift[10]);
    }

    #[test]
    fn a_body_sunk_two_centimetres_is_raised_onto_the_floor() {
        let sk = crate::stdlib::humanoid();
        let n = sk.joints.len();
        let standing = sk.rest_positions(1.7)[0][1];
        let mut track = Track {
            character: 0,
            joints: n,
            root: vec![[0.0, standing - 0.02, 0.0]; 5],
            rotations: vec![[0.0, 0.0, 0.0, 1.0]; n * 5],
        };
        assert!(depths(&track, sk, 1.7).iter().all(|d| *d > 0.019));
        stand_on_floor(&mut track, sk, 1.7, 30.0);
        assert!(depths(&track, sk, 1.7).iter().all(|d| *d < 1e-9));
    }
}
