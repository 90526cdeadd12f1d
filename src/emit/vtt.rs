//! WebVTT subtitles from the dialogue: one cue per line, the panel's time
//! shared among its lines in order, the speaker as a voice span.

use crate::board::Board;
use std::fmt::Write;

/// The WebVTT text of `board`'s dialogue.
pub fn vtt(board: &Board) -> String {
    let mut out = String::from("WEBVTT\n");
    let mut cue = 0;
    for panel in &board.panels {
        let n = panel.dialogue.len();
        let share = (panel.end - panel.start) / n.max(1) as f64;
        for (i, line) in panel.dialogue.iter().enumerate() {
            cue += 1;
            let start = panel.start + share * i as f64;
            let end = panel.start + share * (i + 1) as f64;
            let speaker = board.cast.get(line.speaker).map_or("", |c| c.name.as_str());
            let _ = write!(
                out,
                "\n{cue}\n{} --> {}\n<v {}>{}\n",
                timestamp(start),
                timestamp(end),
                escape(speaker),
                text(&line.text)
            );
        }
    }
    out
}

/// `hh:mm:ss.ttt`, rounded to the millisecond.
fn timestamp(seconds: f64) -> String {
    let ms = (seconds.max(0.0) * 1000.0).round() as u64;
    format!(
        "{:02}:{:02}:{:02}.{:03}",
        ms / 3_600_000,
        ms / 60_000 % 60,
        ms / 1000 % 60,
        ms % 1000
    )
}

/// Cue text: escaped, and without blank lines (a blank line would end the cue).
fn text(s: &str) -> String {
    let lines: Vec<String> = s
        .lines()
        .map(str::trim_end)
        .filter(|l| !l.trim().is_empty())
        .map(escape)
        .collect();
    lines.join("\n")
}

/// `&`, `<` and `>` as character references.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timestamps_and_escapes() {
        assert_eq!(timestamp(3725.0625), "01:02:05.063");
        assert_eq!(escape("a<b>&c"), "a&lt;b&gt;&amp;c");
        assert_eq!(text("one\n\n  \ntwo -->"), "one\ntwo --&gt;");
    }
}
