//! A source file as miette reads it for a report, without scanning the
//! file from its start for every diagnostic.
//!
//! miette finds the lines around a span by walking the text from its first
//! byte, so rendering d diagnostics of a file of n bytes took d·n steps (and
//! a copy of the file per diagnostic): most of `ekonte check` on a large
//! storyboard. Here miette reads only a window of whole lines around the
//! span, found through an index of the file's line ends, and the line
//! numbers and offsets it reports are moved back to the whole file's, so
//! the rendered report is byte for byte the same.

use miette::{MietteError, MietteSpanContents, SourceCode, SourceSpan, SpanContents};

/// Where a file's lines end, or nothing when it has carriage returns
/// (whose line counting is left to miette on the whole text).
pub(super) fn line_ends(text: &str) -> Option<Vec<usize>> {
    if text.as_bytes().contains(&b'\r') {
        return None;
    }
    Some(
        text.bytes()
            .enumerate()
            .filter_map(|(i, b)| (b == b'\n').then_some(i))
            .collect(),
    )
}

/// A named source text with the index of its line ends ([`line_ends`]).
pub(super) struct WindowedSource<'a> {
    /// The name shown above the snippet (the file's path).
    pub name: String,
    /// The whole text.
    pub text: &'a str,
    /// The byte offsets of its `\n`s, when it has no `\r`.
    pub line_ends: Option<&'a [usize]>,
}

impl WindowedSource<'_> {
    /// The byte range of whole lines miette reads for `span` with this
    /// context, and how many line ends come before it: from at least
    /// `before + 1` lines above the span's first byte to at least
    /// `after + 3` lines below its last (or the ends of the text), so that
    /// miette's walk stops inside it exactly where it would stop in the
    /// whole text.
    fn window(&self, span: &SourceSpan, before: usize, after: usize) -> (usize, usize, usize) {
        let len = self.text.len();
        let Some(ends) = self.line_ends else {
            return (0, len, 0);
        };
        let offset = span.offset();
        let above = ends.partition_point(|&n| n < offset);
        let skipped = above.saturating_sub(before + 1);
        let start = if skipped == 0 {
            0
        } else {
            ends[skipped - 1] + 1
        };
        let last = (offset + span.len()).saturating_sub(1);
        let below = ends.partition_point(|&n| n < last) + after + 3;
        let end = ends.get(below).map_or(len, |&n| n + 1);
        (start, end.max(start), skipped)
    }
}

impl SourceCode for WindowedSource<'_> {
    fn read_span<'b>(
        &'b self,
        span: &SourceSpan,
        context_lines_before: usize,
        context_lines_after: usize,
    ) -> Result<Box<dyn SpanContents<'b> + 'b>, MietteError> {
        let (start, end, skipped) = self.window(span, context_lines_before, context_lines_after);
        let local = SourceSpan::new((span.offset() - start).into(), span.len());
        let window = &self.text.as_bytes()[start..end];
        let inner = window.read_span(&local, context_lines_before, context_lines_after)?;
        let found = inner.span();
        Ok(Box::new(MietteSpanContents::new_named(
            self.name.clone(),
            inner.data(),
            SourceSpan::new((found.offset() + start).into(), found.len()),
            inner.line() + skipped,
            inner.column(),
            inner.line_count() + skipped,
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bytes, span offset and length, line, column and line count read.
    type Read = (Vec<u8>, usize, usize, usize, usize, usize);

    /// What miette reads of the whole text through `NamedSource`.
    fn whole(text: &str, span: SourceSpan, b: usize, a: usize) -> Option<Read> {
        let named = miette::NamedSource::new("f", text.to_string());
        let c = named.read_span(&span, b, a).ok()?;
        Some(contents(c.as_ref()))
    }

    /// What a reader got: its bytes and where they stand.
    fn contents(c: &dyn miette::SpanContents<'_>) -> Read {
        (
            c.data().to_vec(),
            c.span().offset(),
            c.span().len(),
            c.line(),
            c.column(),
            c.line_count(),
        )
    }

    fn windowed(text: &str, span: SourceSpan, b: usize, a: usize) -> Option<Read> {
        let ends = line_ends(text);
        let source = WindowedSource {
            name: "f".into(),
            text,
            line_ends: ends.as_deref(),
        };
        let c = source.read_span(&span, b, a).ok()?;
        assert_eq!(c.name(), Some("f"));
        Some(contents(c.as_ref()))
    }

    #[test]
    fn a_window_reads_what_miette_reads_of_the_whole_text() {
        let mut text = String::new();
        for i in 0..40 {
            text.push_str(&"x".repeat(i % 7));
            text.push('\n');
            if i % 9 == 0 {
                text.push('\n');
            }
        }
        text.push_str("tail without newline");
        for t in [text.as_str(), "", "\n", "a", "ab\n\ncd", "a\r\nb\rc\nd"] {
            // Spans inside the text, as diagnostics have (miette itself
            // panics on some beyond its end).
            for offset in 0..=t.len() {
                for len in [0, 1, 2, 5, 13]
                    .into_iter()
                    .filter(|l| offset + l <= t.len())
                {
                    for (b, a) in [(0, 0), (1, 1), (2, 3), (3, 0)] {
                        let span = SourceSpan::new(offset.into(), len);
                        assert_eq!(
                            windowed(t, span, b, a),
                            whole(t, span, b, a),
                            "{t:?} at {offset}+{len}, context {b}/{a}"
                        );
                    }
                }
            }
        }
    }
}
