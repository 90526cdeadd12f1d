//! A CMX 3600 edit decision list: one video event per panel, with source
//! and record timecodes equal to the panel's frames on the storyboard's
//! timeline (non-drop frame, at the storyboard's whole fps) and the panel's
//! name as the clip name.

use super::{ordered, panel_name};
use crate::board::Board;
use std::fmt::Write as _;

/// The EDL of `board`.
pub fn edl(board: &Board) -> String {
    let fps = u64::from(board.fps.max(1));
    let title = board
        .title
        .clone()
        .unwrap_or_else(|| "ekonte storyboard".into());
    let mut out = String::new();
    let _ = writeln!(out, "TITLE: {}", one_line(&title));
    out.push_str("FCM: NON-DROP FRAME\n\n");
    for (event, (i, panel)) in ordered(board).into_iter().enumerate() {
        let (a, b) = (
            timecode(panel.start_frame, fps),
            timecode(panel.end_frame, fps),
        );
        let _ = writeln!(
            out,
            "{:03}  AX       V     C        {a} {b} {a} {b}",
            event + 1
        );
        let _ = writeln!(out, "* FROM CLIP NAME: {}", one_line(&panel_name(panel, i)));
        out.push('\n');
    }
    out
}

/// `HH:MM:SS:FF` of a frame number at `fps`.
pub fn timecode(frame: u64, fps: u64) -> String {
    let ff = frame % fps;
    let seconds = frame / fps;
    format!(
        "{:02}:{:02}:{:02}:{:02}",
        seconds / 3600,
        seconds / 60 % 60,
        seconds % 60,
        ff
    )
}

/// Text on one line (an EDL comment ends at the line's end).
fn one_line(s: &str) -> String {
    s.replace(['\n', '\r'], " ")
}

#[cfg(test)]
mod tests {
    #[test]
    fn timecodes_count_frames_at_the_fps() {
        assert_eq!(super::timecode(0, 30), "00:00:00:00");
        assert_eq!(super::timecode(75, 30), "00:00:02:15");
        assert_eq!(super::timecode(30 * 3661 + 7, 30), "01:01:01:07");
    }
}
