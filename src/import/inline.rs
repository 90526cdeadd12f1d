//! Fountain's inline markup, read down to plain text: emphasis
//! (`*italic*`, `**bold**`, `***bold italic***`, `_underline_`) loses its
//! markers, an escape (`\*`) keeps the character it escapes, and characters
//! a storyboard's text may not hold (control characters, line breaks) become
//! spaces.

/// The plain text of one run of Fountain text: emphasis markers that open
/// and close on the same text removed, escapes resolved, whitespace
/// collapsed to single spaces.
pub fn plain(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut keep = vec![true; chars.len()];
    let mut escaped = vec![false; chars.len()];
    let mut i = 0;
    while i < chars.len() {
        if chars[i] == '\\' && i + 1 < chars.len() {
            keep[i] = false;
            escaped[i + 1] = true;
            i += 2;
            continue;
        }
        i += 1;
    }
    // `*` runs of 3, 2, 1 and `_`: a marker opens before a non-space and
    // closes after one, the closing run of the same kind and length.
    for (marker, len) in [('*', 3), ('*', 2), ('*', 1), ('_', 1)] {
        let mut i = 0;
        while i + len <= chars.len() {
            if let Some(close) = opens_at(&chars, &keep, &escaped, i, marker, len) {
                keep[i..i + len].iter_mut().for_each(|k| *k = false);
                keep[close..close + len].iter_mut().for_each(|k| *k = false);
                i = close + len;
            } else {
                i += 1;
            }
        }
    }
    let kept: String = chars
        .iter()
        .zip(&keep)
        .filter(|(_, k)| **k)
        .map(|(c, _)| if c.is_control() { ' ' } else { *c })
        .collect();
    kept.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Whether a run of `len` `marker`s, not escaped and still kept, starts at
/// `i` and opens emphasis: followed by a non-space, and closed later by the
/// same run preceded by a non-space. Returns where the closing run starts.
fn opens_at(
    chars: &[char],
    keep: &[bool],
    escaped: &[bool],
    i: usize,
    marker: char,
    len: usize,
) -> Option<usize> {
    let is_run = |at: usize| {
        at + len <= chars.len()
            && (at..at + len).all(|j| chars[j] == marker && keep[j] && !escaped[j])
            && chars.get(at + len) != Some(&marker)
            && (at == 0 || chars[at - 1] != marker || !keep[at - 1])
    };
    if !is_run(i) || chars.get(i + len).is_none_or(|c| c.is_whitespace()) {
        return None;
    }
    (i + len + 1..chars.len())
        .find(|&j| is_run(j) && !chars[j - 1].is_whitespace())
        .filter(|&j| j > i + len)
}

#[cfg(test)]
mod tests {
    use super::plain;

    #[test]
    fn emphasis_loses_its_markers() {
        assert_eq!(plain("*italic* and **bold**"), "italic and bold");
        assert_eq!(plain("***both*** _under_"), "both under");
        assert_eq!(plain("_**mixed**_"), "mixed");
    }

    #[test]
    fn lone_markers_and_escapes_are_kept() {
        assert_eq!(plain("5 * 3 = 15"), "5 * 3 = 15");
        assert_eq!(plain("\\*not italic\\*"), "*not italic*");
        assert_eq!(plain("file_name"), "file_name");
    }

    #[test]
    fn whitespace_and_controls_collapse() {
        assert_eq!(plain("a\tb \u{7}c\n d"), "a b c d");
    }
}
