//! Waiting characters hold still (issue 13: waiting characters drift): in a
//! panel where a character is on stage with no verb and no new drawing or
//! pose, its pelvis stays near where it stands at the panel's start — its
//! horizontal offset from there is squashed smoothly into a small radius
//! (a sway is kept, a walk's momentum carried through or the next move
//! begun early is not), and the feet are then held by
//! [`super::foot_lock`].

use crate::animation::Track;
use crate::board::Board;
use std::ops::Range;

/// The radius (m) a waiting pelvis stays within: the offset `d` from the
/// panel's start becomes `d · R · tanh(|d| / R) / |d|`, nearly `d` when
/// small and never more than `R`.
pub const RADIUS: f64 = 0.02;

/// The frames of each panel in which character `c` waits.
pub fn waiting_frames(board: &Board, c: usize) -> Vec<Range<usize>> {
    board
        .panels
        .iter()
        .filter(|p| {
            p.stage.iter().any(|s| s.character == c)
                && !p.actions.iter().any(|a| a.character == c)
                && !p.figures.iter().any(|f| f.character == c)
        })
        .map(|p| p.start_frame as usize..p.end_frame as usize)
        .collect()
}

/// The offset `(x, z)` squashed into [`RADIUS`].
pub fn squash(x: f64, z: f64) -> (f64, f64) {
    let d = x.hypot(z);
    if d < 1e-12 {
        return (x, z);
    }
    let k = RADIUS * (d / RADIUS).tanh() / d;
    (x * k, z * k)
}

/// Holds the pelvis of `track` near its place in every panel of `board`
/// where the character waits.
pub fn hold_waiting(track: &mut Track, board: &Board) {
    let n = track.root.len();
    for frames in waiting_frames(board, track.character) {
        let (start, end) = (frames.start.min(n), frames.end.min(n));
        if start >= end {
            continue;
        }
        let [x0, _, z0] = track.root[start];
        for root in &mut track.root[start..end] {
            let (x, z) = squash(root[0] - x0, root[2] - z0);
            root[0] = x0 + x;
            root[2] = z0 + z;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_small_sway_is_kept_and_a_long_drift_squashed_under_the_radius() {
        let (x, z) = squash(0.002, 0.0);
        assert!((x - 0.002).abs() < 1e-5 && z == 0.0);
        let (x, z) = squash(0.3, 0.4);
        assert!(x.hypot(z) <= RADIUS && x.hypot(z) > 0.99 * RADIUS);
        assert!((z / x - 4.0 / 3.0).abs() < 1e-9);
    }

    #[test]
    fn only_a_panel_without_verb_or_drawing_holds() {
        let text = "fps 10\ncast {\n  a: humanoid(height: 1.7m)\n}\n\
                    panel 1s {\n  a at (0m, 0m) facing right\n}\n\
                    panel 1s {\n  a walks to (1m, 0m)\n}\n";
        let board = crate::check::check_text(std::path::Path::new("t.ekonte"), text)
            .result
            .expect("checks")
            .value;
        assert_eq!(waiting_frames(&board, 0), vec![(0..10)]);
        let n = board.cast[0].skeleton.joints.len();
        let mut track = Track {
            character: 0,
            joints: n,
            root: (0..20).map(|k| [0.05 * k as f64, 0.9, 0.0]).collect(),
            rotations: vec![[0.0, 0.0, 0.0, 1.0]; n * 20],
        };
        hold_waiting(&mut track, &board);
        assert!(track.root[..10].iter().all(|r| r[0] <= RADIUS));
        assert_eq!(track.root[15][0], 0.75);
    }
}
