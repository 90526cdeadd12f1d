//! Synthesis: from the checked [`Board`] to the [`Animation`] the emitters
//! write.
//!
//! The example-based method of the brief (matching key poses against sample
//! clips in the ICA feature space) is not here yet. Until it lands,
//! [`synthesize`] uses [`keyframes`], a plain key-pose interpolation that
//! needs no motion library: honest about what it cannot do, and
//! deterministic.

pub mod keyframes;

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
