//! Synthesis (paper section 3.3–3.4): the motion between key poses from the
//! sample clips, joined smoothly, and component edits that change its style.
//!
//! [`synthesize`] animates a Board from a [`library::MotionLibrary`] and the
//! lifted drawings ([`storyboard`]); the example-based in-betweening under it
//! ([`inbetween`], [`matching`], …) works on any clip skeleton and is what
//! `ekonte eval inbetween` measures. [`keyframes`] is the plain key-pose
//! interpolation for characters the library cannot animate.

pub mod action;
pub mod baseline;
pub mod bytes;
pub mod contact;
pub mod displacement;
pub mod floor;
pub mod foot_lock;
pub mod hermite;
pub mod hinges;
pub mod inbetween;
pub mod keyframes;
pub mod library;
pub mod library_cache;
pub mod library_cache_manifest;
pub mod library_codec;
pub mod matching;
pub mod plants;
pub mod root;
pub mod root_blend;
pub mod settings;
pub mod storyboard;
pub mod style;
pub mod timewarp;
pub mod track_pose;
pub mod waiting;

use crate::animation::Animation;
use crate::board::Board;
use crate::diag::{Diagnostics, Warned};
pub use settings::Settings;

pub use crate::limits::MAX_JOINT_SAMPLES;

/// The animation of `board` from the clips of `motions`, through the key
/// poses of `drawn` (lifted figures) and the Board's named poses and stage.
///
/// Fails only when the animation would be too large to hold in memory.
pub fn synthesize(
    board: &Board,
    motions: &library::MotionLibrary,
    drawn: &[storyboard::DrawnPose],
    settings: &Settings,
) -> Result<Warned<Animation>, Diagnostics> {
    check_size(board)?;
    Ok(storyboard::animate(board, motions, drawn, settings))
}

/// The key-pose interpolation of `board` ([`keyframes`]), which needs no
/// motion library.
pub fn interpolate(board: &Board) -> Result<Animation, Diagnostics> {
    check_size(board)?;
    let mut anim = keyframes::interpolate(board);
    crate::framing::frame(board, &mut anim);
    Ok(anim)
}

/// Refuses an animation too large to hold in memory ([`Board::check_size`]).
pub fn check_size(board: &Board) -> Result<(), Diagnostics> {
    board.check_size().map_err(|d| vec![d])
}

#[cfg(test)]
mod tests {
    #[test]
    fn an_animation_too_large_to_hold_is_refused_with_a_diagnostic() {
        let text = "fps 240\ncast {\n  a: humanoid(height: 1.7m)\n}\npanel 3300s {\n  a idles\n}\n";
        // `check` refuses it already, with the error `build` would give.
        let checked = crate::check::check_text(std::path::Path::new("t.ekonte"), text);
        let err = checked.result.expect_err("refused by check");
        let err: Vec<_> = err.into_iter().filter(|d| d.code == "E0801").collect();
        assert!(err[0].span().is_some());
    }
}
