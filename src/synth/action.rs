//! A one-shot verb (`waves`, `bows`, …) in a panel too short for the verb's
//! keys ([`super::storyboard`]) between a drawn or named key and the next:
//! the piece of that gap is a section of one of the verb's clips, chosen and
//! faded here, then bent through both keys by the usual displacement
//! ([`super::displacement`]).
//!
//! The section: a window of the clip as long as the gap, played at the
//! clip's own pace (the whole clip, time-warped, when it is shorter than
//! the gap), placed where its least action is the largest. The
//! clip's frames nearest the two keys in feature space are its *rest* for
//! this gap (for a wave from arms down to arms down: its first frame, even
//! where the clip ends with the hand still up); a frame's action is the
//! distance of its sources from those rest frames' mean (a wave's raised,
//! waving hand, a bow's bend), so the window lies within the action, not
//! across its rise, where the clip's action is longer than the gap; where
//! it is shorter, the window holds all of it. The window is faded in over a few output
//! frames from the first rest pose, unless it starts there, and faded out
//! to the second: the clip's lead-in and lead-out compressed, so that the
//! displacement, which moves the rest poses onto the keys, leaves the
//! action on top of the keys instead of cancelling it (a piece bent only
//! from its own ends would keep the wave's oscillation but lose the raised
//! hand). Of several clips of the verb the one whose rest frames are
//! nearest the two keys is taken.

use super::displacement::Base;
use super::matching::{MotionDatabase, Piece};
use ndarray::{Array1, ArrayView1};

/// The section of a verb's clip for one gap, with its fades.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Action {
    /// The clip and its frames τa..τb (played over the gap); `cost` is the
    /// squared feature distance of the clip's rest frames from the two keys.
    pub piece: Piece,
    /// The clip's frames nearest the first and the second key (in feature
    /// space): the poses the piece fades in from and out to.
    pub rest: (usize, usize),
    /// Output frames over which the piece fades in from `rest.0` and out to
    /// `rest.1` (0: no fade, the window starts or ends there).
    pub fade: (usize, usize),
}

/// Most output frames one fade takes.
const MAX_FADE: usize = 10;

/// The fade length of a gap: a third of it, 1 to [`MAX_FADE`] frames (the
/// hand of a wave in a one-second panel rises over a third of a second).
fn fade_length(gap: usize) -> usize {
    (gap / 3).clamp(1, MAX_FADE)
}

/// Squared distance of two source vectors.
fn distance2(a: ArrayView1<f64>, b: ArrayView1<f64>) -> f64 {
    a.iter().zip(b.iter()).map(|(x, y)| (x - y).powi(2)).sum()
}

/// The frame of clip `c` whose sources are nearest `y` (the first of equals).
fn nearest(db: &MotionDatabase, c: usize, y: ArrayView1<f64>) -> usize {
    let rows = &db.clips[c].y;
    (0..rows.nrows())
        .map(|t| (distance2(rows.row(t), y), t))
        .fold((f64::INFINITY, 0), |b, x| if x.0 < b.0 { x } else { b })
        .1
}

/// Per frame of clip `c`, the distance of its sources from the mean of
/// frames `rest.0` and `rest.1`'s: how far the clip is from its rest there.
pub fn action_profile(db: &MotionDatabase, c: usize, rest: (usize, usize)) -> Vec<f64> {
    let y = &db.clips[c].y;
    let mid: Array1<f64> = (&y.row(rest.0) + &y.row(rest.1)) * 0.5;
    y.rows()
        .into_iter()
        .map(|row| distance2(row, mid.view()).sqrt())
        .collect()
}

/// The section of one of `clips` (database indices) for a gap of `gap`
/// frames from sources `ya` to `yb` (see the module documentation); `None`
/// when no clip has two frames.
pub fn choose(
    db: &MotionDatabase,
    clips: &[usize],
    ya: ArrayView1<f64>,
    yb: ArrayView1<f64>,
    gap: usize,
) -> Option<Action> {
    let gap = gap.max(1);
    let mut best: Option<Action> = None;
    for &c in clips {
        let y = &db.clips[c].y;
        let n = y.nrows();
        if n < 2 {
            continue;
        }
        let rest = (nearest(db, c, ya), nearest(db, c, yb));
        let width = (n - 1).min(gap);
        let profile = action_profile(db, c, rest);
        let mut sums = vec![0.0; n + 1];
        for (t, v) in profile.iter().enumerate() {
            sums[t + 1] = sums[t] + v;
        }
        // The window ta..=ta + width whose least action is the largest (it
        // lies in the action, not across its rise), of equals the one
        // holding the most action, of those the earliest.
        let mut ta = 0;
        let mut most = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        for start in 0..n - width {
            let least = profile[start..=start + width]
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min);
            let held = sums[start + width + 1] - sums[start];
            if least > most.0 + 1e-12 || (least > most.0 - 1e-12 && held > most.1 + 1e-12) {
                most = (least, held);
                ta = start;
            }
        }
        let tb = ta + width;
        let fade = fade_length(gap);
        let fade = (
            if ta == rest.0 { 0 } else { fade },
            if tb == rest.1 { 0 } else { fade },
        );
        let cost = distance2(y.row(rest.0), ya) + distance2(y.row(rest.1), yb);
        if best.is_none_or(|b| cost < b.piece.cost) {
            best = Some(Action {
                piece: Piece {
                    clip: c,
                    ta,
                    tb,
                    cost,
                },
                rest,
                fade,
            });
        }
    }
    best
}

/// Smoothstep of `x` clamped to [0, 1].
fn smooth(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// Fades the piece `base` (θ rows, one per output frame) in from `first`
/// over `fade.0` rows and out to `last` over `fade.1` rows: row i becomes
/// r(i) + e(i)·(row − r(i)) with r the line from `first` to `last` and e a
/// smoothstep ramp at each faded end, so the piece starts (ends) at rest with
/// the rest line's slope.
pub fn fade(base: &mut Base, first: ArrayView1<f64>, last: ArrayView1<f64>, fade: (usize, usize)) {
    let n = base.rows.nrows();
    if n < 2 || fade == (0, 0) {
        return;
    }
    let d = (n - 1) as f64;
    let rest = |u: f64| -> Array1<f64> {
        first
            .iter()
            .zip(last.iter())
            .map(|(a, b)| a + (b - a) * u)
            .collect()
    };
    let ramp = |i: usize, len: usize| {
        if len == 0 {
            1.0
        } else {
            smooth(i as f64 / len as f64)
        }
    };
    for i in 0..n {
        let e = ramp(i, fade.0) * ramp(n - 1 - i, fade.1);
        let r = rest(i as f64 / d);
        let mut row = base.rows.row_mut(i);
        for (v, r) in row.iter_mut().zip(r.iter()) {
            *v = r + e * (*v - r);
        }
    }
    let rest_slope: Vec<f64> = first
        .iter()
        .zip(last.iter())
        .map(|(a, b)| (b - a) / d)
        .collect();
    if fade.0 > 0 {
        base.start_slope = rest_slope.clone();
    }
    if fade.1 > 0 {
        base.end_slope = rest_slope;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::{arr1, Array2};

    #[test]
    fn a_faded_piece_starts_and_ends_at_rest_and_keeps_its_middle() {
        let mut base = Base {
            rows: Array2::from_elem((21, 2), 5.0),
            start_slope: vec![1.0, 1.0],
            end_slope: vec![1.0, 1.0],
        };
        let (first, last) = (arr1(&[0.0, 1.0]), arr1(&[0.0, 1.0]));
        fade(&mut base, first.view(), last.view(), (4, 4));
        assert_eq!(base.rows.row(0).to_vec(), vec![0.0, 1.0]);
        assert_eq!(base.rows.row(20).to_vec(), vec![0.0, 1.0]);
        assert_eq!(base.rows.row(10).to_vec(), vec![5.0, 5.0]);
        assert_eq!(base.start_slope, vec![0.0, 0.0]);
        assert!(base.rows[[2, 0]] > 0.0 && base.rows[[2, 0]] < 5.0);
    }
}
