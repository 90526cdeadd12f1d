//! Where a large file may be cut into parts that parse on their own
//! ([`super::parse`]): just after a `}` that closes a top-level item and is
//! the last character of its line.

/// Files smaller than this are parsed whole: a thread costs more than it saves.
pub const MIN_PARALLEL_BYTES: usize = 128 * 1024;

/// Up to `parts − 1` cut offsets, in order, each the first that follows
/// an even share of the text; `None` for a small file, one part, or a text
/// without such places. Braces inside strings and comments do not count;
/// the parse checks that each part really ends where an item closes.
pub fn cut_points(text: &str, parts: usize) -> Option<Vec<usize>> {
    if parts < 2 || text.len() < MIN_PARALLEL_BYTES {
        return None;
    }
    let bytes = text.as_bytes();
    let share = text.len() / parts;
    let mut cuts = Vec::with_capacity(parts - 1);
    let mut depth = 0i64;
    let (mut in_string, mut in_comment, mut escaped) = (false, false, false);
    for (i, &b) in bytes.iter().enumerate() {
        if in_comment {
            in_comment = b != b'\n';
            continue;
        }
        if in_string {
            match b {
                _ if escaped => escaped = false,
                b'\\' => escaped = true,
                b'"' | b'\n' => in_string = false,
                _ => {}
            }
            continue;
        }
        match b {
            b'"' => in_string = true,
            b'/' if bytes.get(i + 1) == Some(&b'/') => in_comment = true,
            b'{' => depth += 1,
            b'}' => {
                depth -= 1;
                let wanted = share * (cuts.len() + 1);
                if depth == 0 && i + 1 >= wanted && bytes.get(i + 1) == Some(&b'\n') {
                    cuts.push(i + 1);
                    if cuts.len() == parts - 1 {
                        break;
                    }
                }
            }
            _ => {}
        }
    }
    (!cuts.is_empty()).then_some(cuts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cuts_fall_after_top_level_braces_only() {
        let panel = "panel \"}\" 1s {\n  say a \"{ not a brace }\" // }\n}\n\n";
        let text = panel.repeat(MIN_PARALLEL_BYTES / panel.len() + 10);
        let cuts = cut_points(&text, 3).unwrap();
        assert_eq!(cuts.len(), 2);
        for &c in &cuts {
            assert_eq!(&text[c - 2..c + 1], "\n}\n");
            assert_eq!((c + 2) % panel.len(), 0, "at the end of a panel");
        }
        assert_eq!(cut_points("panel 1s {\n}\n", 2), None);
    }

    #[test]
    fn a_large_file_parses_in_parts_to_the_same_tree() {
        let mut text =
            String::from("title \"T\"\nfps 30\n\ncast {\n  a: humanoid(height: 1.6m)\n}\n");
        let mut i = 0;
        while text.len() < 3 * MIN_PARALLEL_BYTES {
            // A comment after the brace on the same line, blank lines, comments between.
            let tail = if i % 5 == 0 { " // done" } else { "" };
            let gap = if i % 3 == 0 { "\n\n// next\n" } else { "\n" };
            text.push_str(&format!(
                "panel \"P{i}\" 0.5s {{\n  say a \"Line {i} {{}}\"\n  a at ({i}m, 0m) facing left\n}}{tail}{gap}"
            ));
            i += 1;
        }
        text.push_str("// the end\n");
        let file = crate::source::FileId(0);
        let (parallel, diags) = super::super::parse::parse(file, &text);
        assert!(diags.is_empty());
        assert!(cut_points(&text, 4).is_some());
        let whole = super::super::parse::parse_whole(file, &text).0;
        assert_eq!(parallel, whole);
    }
}
