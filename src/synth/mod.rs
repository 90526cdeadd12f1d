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
pub mod clip_adapter;
pub mod contact;
pub mod displacement;
pub mod hermite;
pub mod inbetween;
pub mod keyframes;
pub mod library;
pub mod matching;
pub mod root;
pub mod root_blend;
pub mod settings;
pub mod storyboard;
pub mod style;
pub mod timewarp;

use crate::animation::Animation;
use crate::board::Board;
use crate::diag::{Diagnostic, Diagnostics, Warned};
pub use settings::Settings;

/// Most joint samples (frames × joints, summed over the cast) one animation
/// may hold; past this the motion would need gigabytes.
pub const MAX_JOINT_SAMPLES: u64 = 20_000_000;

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
    Ok(keyframes::interpolate(board))
}

/// Refuses an animation too large to hold in memory.
pub fn check_size(board: &Board) -> Result<(), Diagnostics> {
    let joints: u64 = board
        .cast
        .iter()
        .map(|c| c.skeleton.joints.len() as u64)
        .sum();
    let samples = joints.saturating_mul(board.frames);
    if samples > MAX_JOINT_SAMPLES {
        let mut d = Diagnostic::error(
            "E0801",
            format!(
                "the animation is too large to synthesise ({} frames × {joints} joints)",
                board.frames
            ),
        )
        .with_help(format!(
            "keep frames × joints of all characters under {MAX_JOINT_SAMPLES}: shorten the panels, lower the fps or split the storyboard"
        ));
        if let Some(last) = board.panels.last() {
            d = d.at(
                last.span,
                format!("the animation ends here, at frame {}", board.frames),
            );
        }
        return Err(vec![d]);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_animation_too_large_to_hold_is_refused_with_a_diagnostic() {
        let text = "fps 240\ncast {\n  a: humanoid(height: 1.7m)\n}\npanel 3300s {\n  a idles\n}\n";
        let checked = crate::check::check_text(std::path::Path::new("t.ekonte"), text);
        let board = checked.result.expect("checks").value;
        assert!(board.frames * board.cast[0].skeleton.joints.len() as u64 > MAX_JOINT_SAMPLES);
        let err = check_size(&board).unwrap_err();
        assert_eq!(err[0].code, "E0801");
        assert!(err[0].span().is_some());
    }
}
