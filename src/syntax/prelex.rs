//! Checks made on the raw bytes before parsing: size, encoding, control
//! characters, strings closed on their line, and bracket balance and depth.
//!
//! They keep the parser away from input it would handle badly (a recursive
//! descent over 100,000 nested braces would exhaust the stack) and give
//! sharper messages than a grammar error would.

use crate::diag::{Diagnostic, Diagnostics};
use crate::limits::{MAX_DIAGNOSTICS, MAX_FILE_BYTES, MAX_NESTING};
use crate::source::{FileId, Span};

/// Decodes a file's bytes as UTF-8, or explains why it cannot be read.
///
/// On failure the returned text (lossily decoded) is still useful for showing
/// the diagnostic.
pub fn decode(file: FileId, bytes: &[u8]) -> Result<String, (String, Diagnostic)> {
    if bytes.len() > MAX_FILE_BYTES {
        // The reader stops one byte past the limit, so `bytes.len()` is not
        // the size of the file.
        let d = Diagnostic::error(
            "E0001",
            format!(
                "file is too large: the limit is {MAX_FILE_BYTES} bytes ({} MiB)",
                MAX_FILE_BYTES >> 20
            ),
        )
        .at(Span::new(file, 0, 0), "this file")
        .with_help("split the storyboard into several files joined with `include`");
        return Err((String::new(), d));
    }
    match std::str::from_utf8(bytes) {
        // Some editors start UTF-8 files with a byte-order mark; it is not text.
        Ok(text) => Ok(text.strip_prefix('\u{feff}').unwrap_or(text).to_owned()),
        Err(e) => {
            let at = e.valid_up_to();
            let text = String::from_utf8_lossy(bytes).into_owned();
            // The lossy text agrees with the bytes up to the first bad byte,
            // which it shows as one U+FFFD: the span covers that character.
            let d = Diagnostic::error("E0002", "file is not valid UTF-8")
                .at(
                    Span::new(file, at, at + char::REPLACEMENT_CHARACTER.len_utf8()),
                    format!("invalid byte 0x{:02x} here", bytes[at]),
                )
                .with_help("storyboards are text files in UTF-8; is this a binary file?");
            Err((text, d))
        }
    }
}

/// Keeps the first problem of each line, and at most [`MAX_DIAGNOSTICS`]:
/// a line of a million `}` must not build a million diagnostics, each of
/// which would show the whole line.
fn report(
    diags: &mut Diagnostics,
    reported_line: &mut Option<usize>,
    line_start: usize,
    d: Diagnostic,
) {
    if diags.len() < MAX_DIAGNOSTICS && *reported_line != Some(line_start) {
        diags.push(d);
        *reported_line = Some(line_start);
    }
}

/// Scans decoded text for problems the grammar should not have to see.
pub fn scan(file: FileId, text: &str) -> Diagnostics {
    let mut diags = Vec::new();
    let mut stack: Vec<(char, usize)> = Vec::new();
    let mut too_deep = false;
    let mut controls = 0usize;
    // The start of the current line, and of the last line a problem was reported on.
    let mut line_start = 0;
    let mut reported_line = None;
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        let b = bytes[i];
        match b {
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            b'"' => {
                let start = i;
                i += 1;
                loop {
                    match bytes.get(i) {
                        None | Some(b'\n') | Some(b'\r') => {
                            report(&mut diags, &mut reported_line, line_start,
                                Diagnostic::error("E0004", "unterminated string")
                                    .at(Span::new(file, start, i), "this string is not closed on its line")
                                    .with_help("add the closing `\"`; a string cannot span lines (write `\\n` for a line break)"),
                            );
                            break;
                        }
                        // An escape; a `\` at the very end escapes nothing.
                        Some(b'\\') => i = (i + 2).min(bytes.len()),
                        Some(b'"') => {
                            i += 1;
                            break;
                        }
                        Some(_) => i += 1,
                    }
                }
                continue;
            }
            b'{' | b'(' if !too_deep => {
                stack.push((b as char, i));
                if stack.len() > MAX_NESTING {
                    too_deep = true;
                    report(
                        &mut diags,
                        &mut reported_line,
                        line_start,
                        Diagnostic::error(
                            "E0005",
                            format!("nesting is deeper than {MAX_NESTING} levels"),
                        )
                        .at(Span::new(file, i, i + 1), "this bracket is too deep")
                        .with_help(
                            "storyboards need only a few levels of braces; is a `}` missing?",
                        ),
                    );
                }
            }
            b'}' | b')' if !too_deep => {
                let open = if b == b'}' { '{' } else { '(' };
                match stack.last() {
                    Some(&(c, _)) if c == open => {
                        stack.pop();
                    }
                    Some(&(c, at)) if b == b'}' && c == '(' => {
                        report(
                            &mut diags,
                            &mut reported_line,
                            line_start,
                            Diagnostic::error("E0006", "unclosed `(`")
                                .at(Span::new(file, at, at + 1), "this `(` is never closed")
                                .at(Span::new(file, i, i + 1), "the block ends here"),
                        );
                        stack.pop();
                        if matches!(stack.last(), Some(&('{', _))) {
                            stack.pop();
                        }
                    }
                    _ => report(
                        &mut diags,
                        &mut reported_line,
                        line_start,
                        Diagnostic::error("E0007", format!("unexpected `{}`", b as char))
                            .at(Span::new(file, i, i + 1), "nothing is open here to close"),
                    ),
                }
            }
            0..=8 | 11 | 12 | 14..=31 | 127 => {
                if controls < 5 {
                    let what = if b == 0 {
                        "NUL byte".to_string()
                    } else {
                        format!("control character U+{b:04X}")
                    };
                    report(
                        &mut diags,
                        &mut reported_line,
                        line_start,
                        Diagnostic::error("E0003", format!("{what} in the source"))
                            .at(Span::new(file, i, i + 1), "not allowed here")
                            .with_help(
                                "only tabs, spaces and line breaks may appear outside of text",
                            ),
                    );
                }
                controls += 1;
            }
            b'\n' => line_start = i + 1,
            _ => {}
        }
        i += 1;
    }
    if !too_deep {
        for &(c, at) in stack.iter().rev().take(3) {
            let close = if c == '{' { '}' } else { ')' };
            diags.push(
                Diagnostic::error("E0006", format!("unclosed `{c}`"))
                    .at(
                        Span::new(file, at, at + 1),
                        format!("this `{c}` is never closed"),
                    )
                    .with_help(format!("add the matching `{close}`")),
            );
        }
    }
    diags
}

#[cfg(test)]
mod tests {
    use super::*;

    fn codes(text: &str) -> Vec<&'static str> {
        scan(FileId(0), text).iter().map(|d| d.code).collect()
    }

    #[test]
    fn finds_each_kind() {
        assert_eq!(codes("title \"x\"\n"), Vec::<&str>::new());
        assert_eq!(codes("title \"x\n"), ["E0004"]);
        let end = scan(FileId(0), "\" \\")[0].span().unwrap().end;
        assert_eq!(end, 3, "the span ends with the file");
        assert_eq!(codes("cast {\n"), ["E0006"]);
        assert_eq!(codes("}\n"), ["E0007"]);
        assert_eq!(codes("a\0b"), ["E0003"]);
        assert_eq!(codes(&"{".repeat(100_000)), ["E0005"]);
        // One problem per line, however many the line holds.
        assert_eq!(codes(&"}".repeat(100_000)), ["E0007"]);
        assert_eq!(codes(&"}\n".repeat(100_000)).len(), MAX_DIAGNOSTICS);
        assert_eq!(
            codes("// { unclosed in a comment\n\"}\""),
            Vec::<&str>::new()
        );
    }

    #[test]
    fn skips_a_byte_order_mark() {
        assert_eq!(
            decode(FileId(0), b"\xef\xbb\xbftitle \"x\"\n").unwrap(),
            "title \"x\"\n"
        );
    }

    #[test]
    fn rejects_invalid_utf8() {
        let (_, d) = decode(FileId(0), b"title \xff\n").unwrap_err();
        assert_eq!(d.code, "E0002");
        assert_eq!(d.span().unwrap().range(), 6..9);
    }
}
