//! The one rule of a planted toe (issue 13), shared by the foot lock that
//! holds plants still ([`super::foot_lock`]) and by `ekonte eval artefacts`,
//! which measures how far they slide: a plant is a run of frames where a
//! toe is low (within [`PLANT_HEIGHT`] of its floor) and slow (horizontally
//! no faster than [`PLANT_SPEED`]), at least [`PLANT_FRAMES`] long.

use super::contact::CONTACT_HEIGHT;
use nalgebra::Vector3;

/// Highest a toe may be above its floor and still be planted, m (the
/// synthesis's contact height, [`CONTACT_HEIGHT`]).
pub const PLANT_HEIGHT: f64 = CONTACT_HEIGHT;
/// Fastest horizontal speed (m/s) of a planted toe: a low toe slower than a
/// brisk step is on the floor, sliding or not; a swinging toe is faster.
pub const PLANT_SPEED: f64 = 1.0;
/// Fewest frames of a plant.
pub const PLANT_FRAMES: usize = 3;

/// The plants of one toe whose positions per frame are `toes` (`fps` frames
/// a second) over the floor at height `floor`, m: the first and last frame
/// of each, in order.
pub fn plants(toes: &[Vector3<f64>], floor: f64, fps: f64) -> Vec<(usize, usize)> {
    let n = toes.len();
    let flat = |d: Vector3<f64>| d.x.hypot(d.z);
    let low = |k: usize| {
        let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
        let speed = if a == b {
            0.0
        } else {
            flat(toes[b] - toes[a]) * fps / (b - a) as f64
        };
        toes[k].y <= floor + PLANT_HEIGHT && speed <= PLANT_SPEED
    };
    let mut out = Vec::new();
    let mut k = 0;
    while k < n {
        if !low(k) {
            k += 1;
            continue;
        }
        let start = k;
        while k < n && low(k) {
            k += 1;
        }
        if k - start >= PLANT_FRAMES {
            out.push((start, k - 1));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_low_slow_run_is_a_plant_and_a_fast_or_high_toe_is_not() {
        let mut toes: Vec<Vector3<f64>> = (0..10)
            .map(|k| Vector3::new(0.01 * k as f64, 0.0, 0.0))
            .collect();
        toes.extend((0..10).map(|k| Vector3::new(0.1 + 0.05 * k as f64, 0.1, 0.0)));
        assert_eq!(plants(&toes, 0.0, 30.0), [(0, 9)]);
        let fast: Vec<Vector3<f64>> = (0..10)
            .map(|k| Vector3::new(0.05 * k as f64, 0.0, 0.0))
            .collect();
        assert!(plants(&fast, 0.0, 30.0).is_empty());
        let high = vec![Vector3::new(0.0, 0.1, 0.0); 10];
        assert!(plants(&high, 0.0, 30.0).is_empty());
        let short = vec![Vector3::zeros(); PLANT_FRAMES - 1];
        assert!(plants(&short, 0.0, 30.0).is_empty());
    }
}
