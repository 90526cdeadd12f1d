//! Synthesis (paper section 3.3–3.4): the motion between key poses from the
//! sample clips, joined smoothly, and component edits that change its style.
//!
//! The example-based in-betweening ([`inbetween`], [`matching`], …) works on
//! any clip skeleton and is what `ekonte eval inbetween` measures. Storyboards
//! are not yet routed through it: [`synthesize`] turns a Board into an
//! Animation with [`keyframes`], a plain key-pose interpolation that needs no
//! motion library, until the drawn figures are lifted to key poses.

pub mod baseline;
pub mod clip_adapter;
pub mod contact;
pub mod displacement;
pub mod hermite;
pub mod inbetween;
pub mod keyframes;
pub mod matching;
pub mod root;
pub mod style;
pub mod timewarp;

use crate::animation::Animation;
use crate::board::Board;
use crate::diag::{Diagnostic, Diagnostics};

/// Most joint samples (frames × joints, summed over the cast) one animation
/// may hold; past this the motion would need gigabytes.
pub const MAX_JOINT_SAMPLES: u64 = 20_000_000;

/// The animation of `board`, by the best method available (for now the
/// key-pose interpolation of [`keyframes`]).
///
/// Fails only when the animation would be too large to hold in memory.
pub fn synthesize(board: &Board) -> Result<Animation, Diagnostics> {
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
    Ok(keyframes::interpolate(board))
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
        let err = synthesize(&board).unwrap_err();
        assert_eq!(err[0].code, "E0801");
        assert!(err[0].span().is_some());
    }
}
