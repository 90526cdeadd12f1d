//! How long an imported panel lasts, estimated from its dialogue.
//!
//! Speech is read at 150 words a minute (2.5 words a second): the average
//! rate of conversational English given by the National Center for Voice
//! and Speech (NCVS, "Voice qualities": 150 wpm, a range of about 120 to
//! 180), the same rate behind the screenwriters' rule that a page of
//! dialogue runs about a minute. Every line gets at least
//! [`Timing::min_line`] and a pause after it ([`Timing::pause`]); a panel
//! lasts at least [`Timing::min_panel`], so that one without dialogue (an
//! action or a scene heading) can still be seen.

/// The rates and floors of the estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Words spoken per second: 2.5 (150 words a minute, NCVS).
    pub words_per_second: f64,
    /// The shortest time a line of dialogue is given, in seconds: 1 s, about
    /// the shortest a subtitle is shown for.
    pub min_line: f64,
    /// The pause after each line, in seconds: 0.3 s, a breath between
    /// speakers.
    pub pause: f64,
    /// The shortest panel, in seconds: 2 s, an establishing shot or a beat
    /// of action.
    pub min_panel: f64,
}

impl Default for Timing {
    fn default() -> Self {
        Timing {
            words_per_second: 2.5,
            min_line: 1.0,
            pause: 0.3,
            min_panel: 2.0,
        }
    }
}

impl Timing {
    /// The time a line of dialogue takes to say, its pause included, in seconds.
    pub fn line(&self, text: &str) -> f64 {
        let words = words(text) as f64;
        (words / self.words_per_second).max(self.min_line) + self.pause
    }

    /// How long a panel with these lines lasts, in seconds, rounded up to a
    /// tenth of a second.
    pub fn panel<'a>(&self, lines: impl IntoIterator<Item = &'a str>) -> f64 {
        let spoken: f64 = lines.into_iter().map(|l| self.line(l)).sum();
        let seconds = spoken.max(self.min_panel);
        (seconds * 10.0 - 1e-9).ceil() / 10.0
    }
}

/// The words of a line: runs of letters or digits between spaces; a
/// script without spaces between words (Chinese, Japanese) counts a word
/// per two letters, about a word's length in either.
pub fn words(text: &str) -> usize {
    let mut count = 0;
    for token in text.split_whitespace() {
        let letters = token.chars().filter(|c| c.is_alphanumeric()).count();
        if letters == 0 {
            continue;
        }
        let wide = token.chars().filter(|c| is_unspaced_script(*c)).count();
        count += if wide > 0 { wide.div_ceil(2).max(1) } else { 1 };
    }
    count
}

/// Whether `c` belongs to a script written without spaces between words
/// (CJK ideographs, kana, Thai).
fn is_unspaced_script(c: char) -> bool {
    matches!(c as u32,
        0x3040..=0x30ff | 0x3400..=0x4dbf | 0x4e00..=0x9fff | 0xf900..=0xfaff | 0x0e00..=0x0e7f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_is_timed_by_its_words() {
        let t = Timing::default();
        assert_eq!(words("You came -- after all."), 4);
        // 10 words at 2.5 a second, and the pause.
        let ten = "one two three four five six seven eight nine ten";
        assert!((t.line(ten) - 4.3).abs() < 1e-9);
        assert!((t.line("Hi.") - 1.3).abs() < 1e-9, "the shortest line");
    }

    #[test]
    fn a_panel_lasts_at_least_the_floor() {
        let t = Timing::default();
        assert_eq!(t.panel([]), 2.0);
        let ten = "one two three four five six seven eight nine ten";
        assert_eq!(t.panel([ten, "Hi."]), 5.6);
        assert_eq!(words("こんにちは世界"), 4);
    }
}
