//! Positions: the server speaks LSP's default UTF-16 code units per line,
//! the compiler byte offsets into UTF-8 text. A [`LineIndex`] converts both
//! ways, so a Japanese line (3 bytes, 1 unit per kana) and an emoji (4
//! bytes, 2 units) land where the editor shows them.

use lsp_types::{Position, Range};

/// The starts of a text's lines, to convert offsets and positions.
#[derive(Debug, Clone)]
pub struct LineIndex {
    /// Byte offset of the start of every line.
    starts: Vec<usize>,
}

impl LineIndex {
    /// The index of `text`'s lines.
    pub fn new(text: &str) -> LineIndex {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        LineIndex { starts }
    }

    /// The LSP position (line, UTF-16 column) of byte `offset` in `text`.
    pub fn position(&self, text: &str, offset: usize) -> Position {
        let offset = floor_boundary(text, offset.min(text.len()));
        let line = self.starts.partition_point(|&s| s <= offset) - 1;
        let start = self.starts[line];
        let character: usize = text[start..offset].chars().map(char::len_utf16).sum();
        Position::new(line as u32, character as u32)
    }

    /// The LSP range of the byte range `start..end` in `text`.
    pub fn range(&self, text: &str, start: usize, end: usize) -> Range {
        Range::new(self.position(text, start), self.position(text, end))
    }

    /// The byte offset of an LSP position in `text`: a column past the end
    /// of its line is the line's end, a line past the end the text's end.
    pub fn offset(&self, text: &str, position: Position) -> usize {
        let Some(&start) = self.starts.get(position.line as usize) else {
            return text.len();
        };
        let end = self
            .starts
            .get(position.line as usize + 1)
            .map_or(text.len(), |&next| next - 1);
        let mut units = 0usize;
        for (i, c) in text[start..end].char_indices() {
            if units >= position.character as usize {
                return start + i;
            }
            units += c.len_utf16();
        }
        end
    }

    /// The byte range of line `line` of `text`, without its line break.
    pub fn line(&self, text: &str, line: usize) -> std::ops::Range<usize> {
        let start = self.starts.get(line).copied().unwrap_or(text.len());
        let end = self.starts.get(line + 1).map_or(text.len(), |&n| n - 1);
        start..end.max(start)
    }
}

fn floor_boundary(s: &str, mut i: usize) -> usize {
    while i > 0 && !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf16_columns_count_kana_once_and_emoji_twice() {
        let text = "say aki \"こんにちは😀\" x\nb";
        let index = LineIndex::new(text);
        let x = text.find(" x").unwrap() + 1;
        // `say aki "` is 9 units, 5 kana, 2 for the emoji, `" ` 2.
        assert_eq!(index.position(text, x), Position::new(0, 18));
        assert_eq!(index.offset(text, Position::new(0, 18)), x);
        assert_eq!(index.position(text, text.len()), Position::new(1, 1));
        assert_eq!(
            index.offset(text, Position::new(0, 99)),
            text.find('\n').unwrap()
        );
        assert_eq!(index.offset(text, Position::new(7, 0)), text.len());
    }

    #[test]
    fn offsets_round_trip_on_every_char_boundary() {
        let text = "panel \"走る\" 2s {\n  direction \"a😀b\"\n}\n";
        let index = LineIndex::new(text);
        for (i, _) in text.char_indices() {
            assert_eq!(index.offset(text, index.position(text, i)), i);
        }
    }
}
