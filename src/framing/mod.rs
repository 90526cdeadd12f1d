//! Framing (issue 14): the storyboard camera at every frame, after
//! synthesis. A preset camera frames the landmarks of its subjects' actual
//! synthesised pose by its shot size ([`shots`], [`fit`]) and keeps them
//! framed through the panel ([`follow`]); camera moves are applied on top
//! ([`moves`]).
//!
//! Board + Animation ─► camera track (written into the Animation).

pub mod fit;
pub mod follow;
pub mod moves;
pub mod shots;
pub mod smooth;

use crate::animation::{Animation, CameraFrame};
use crate::board::{Board, Framing};

/// The camera at every frame of `anim` for `board`: each panel's framed
/// (or fixed) camera with its moves; frames no panel covers keep the
/// camera of the frame before (or, before the first panel, after).
pub fn camera_track(board: &Board, anim: &Animation) -> Vec<CameraFrame> {
    let mut out: Vec<Option<CameraFrame>> = vec![None; anim.frames];
    let fps = board.fps.max(1) as f64;
    for (p, panel) in board.panels.iter().enumerate() {
        let mut track = match &panel.framing {
            Some(f) => follow::framed_track(board, anim, p, f),
            None => fixed_track(board, anim, p),
        };
        let first = panel.start_frame as f64 / fps - panel.start;
        let reframe = |shot: &str, extent: [f64; 2]| -> Option<Vec<CameraFrame>> {
            let f = panel.framing.as_ref()?;
            let other = Framing {
                shot: shot.to_string(),
                extent,
                ..f.clone()
            };
            Some(follow::framed_track(board, anim, p, &other))
        };
        moves::apply(&mut track, &panel.moves, first, fps, &reframe);
        for (i, c) in track.into_iter().enumerate() {
            if let Some(slot) = out.get_mut(panel.start_frame as usize + i) {
                *slot = Some(c);
            }
        }
    }
    let mut last = out.iter().flatten().next().copied();
    out.into_iter()
        .filter_map(|c| {
            if c.is_some() {
                last = c;
            }
            last
        })
        .collect()
}

/// Frames the camera of `anim` (see [`camera_track`]).
pub fn frame(board: &Board, anim: &mut Animation) {
    anim.camera = camera_track(board, anim);
}

/// Panel `p`'s own fixed camera at each of its frames.
fn fixed_track(board: &Board, anim: &Animation, p: usize) -> Vec<CameraFrame> {
    let panel = &board.panels[p];
    let n = (panel.end_frame as usize)
        .min(anim.frames)
        .saturating_sub(panel.start_frame as usize);
    let c = &panel.camera;
    vec![
        CameraFrame {
            panel: p,
            eye: c.eye,
            target: c.target,
            projection: c.projection,
        };
        n
    ]
}
