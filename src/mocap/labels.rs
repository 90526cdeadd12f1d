//! Clip labels (what a clip shows and in which style), from a sidecar
//! `labels.txt` or from file names.
//!
//! `labels.txt` holds one clip per line, `file content style`, `#` comments.
//! Without an entry there, a name of the Bandai Namco form
//! `prefix_{content}_{style}_{id}` (for example
//! `dataset-1_walk-back_normal_001`) gives both labels.

use crate::diag::{Diagnostic, Diagnostics};
use crate::limits::MAX_DIAGNOSTICS;
use crate::source::{FileId, Span};
use std::collections::BTreeMap;

/// What a clip shows and how.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Labels {
    /// The action, e.g. `walk`, `bow`.
    pub content: Option<String>,
    /// The manner, e.g. `normal`, `tired`.
    pub style: Option<String>,
}

/// Labels from a file stem of the form `prefix_{content}_{style}_{digits}`.
pub fn labels_from_name(stem: &str) -> Labels {
    let parts: Vec<&str> = stem.split('_').collect();
    match parts.as_slice() {
        [.., content, style, id]
            if parts.len() >= 4 && !id.is_empty() && id.bytes().all(|b| b.is_ascii_digit()) =>
        {
            Labels {
                content: Some(content.to_string()),
                style: Some(style.to_string()),
            }
        }
        _ => Labels::default(),
    }
}

/// Parses a `labels.txt` sidecar: file name (with or without `.bvh`) to
/// labels and the line that gives them. At most [`MAX_DIAGNOSTICS`] problems
/// are kept (the rest are counted), so a huge bad file stays linear.
pub fn parse_labels(
    text: &str,
    file: FileId,
) -> Result<BTreeMap<String, (Labels, Span)>, Diagnostics> {
    let mut out = BTreeMap::new();
    let mut errors = Vec::new();
    let mut more = 0usize;
    let mut push = |errors: &mut Diagnostics, d: Diagnostic| {
        if errors.len() < MAX_DIAGNOSTICS - 1 {
            errors.push(d);
        } else {
            more += 1;
        }
    };
    let mut start = 0;
    for raw in text.split_inclusive('\n') {
        let line_start = start;
        start += raw.len();
        let line = raw.split('#').next().unwrap_or("");
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.is_empty() {
            continue;
        }
        let lead = line.len() - line.trim_start().len();
        let span = Span::new(file, line_start + lead, line_start + line.trim_end().len());
        if words.len() != 3 {
            push(
                &mut errors,
                Diagnostic::error(
                    "E0535",
                    format!("expected `file content style`, found {} words", words.len()),
                )
                .at(span, "this line"),
            );
            continue;
        }
        let name = words[0]
            .strip_suffix(".bvh")
            .unwrap_or(words[0])
            .to_string();
        let labels = Labels {
            content: Some(words[1].into()),
            style: Some(words[2].into()),
        };
        if out.insert(name.clone(), (labels, span)).is_some() {
            push(
                &mut errors,
                Diagnostic::error("E0536", format!("`{name}` is labelled twice"))
                    .at(span, "second label"),
            );
        }
    }
    if more > 0 {
        errors.push(Diagnostic::error(
            "E0099",
            format!("{more} more problems in labels.txt not shown; fix these first"),
        ));
    }
    if errors.is_empty() {
        Ok(out)
    } else {
        Err(errors)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bandai_names_give_labels() {
        let l = labels_from_name("dataset-1_walk-back_not-confident_012");
        assert_eq!(l.content.as_deref(), Some("walk-back"));
        assert_eq!(l.style.as_deref(), Some("not-confident"));
        assert_eq!(labels_from_name("131_01"), Labels::default());
    }

    #[test]
    fn sidecar_lines_are_checked() {
        let map = parse_labels("# x\n131_01.bvh walk mj\n", FileId(0)).unwrap();
        assert_eq!(map["131_01"].0.style.as_deref(), Some("mj"));
        let errs = parse_labels("a walk\n", FileId(0)).unwrap_err();
        assert_eq!(errs[0].code, "E0535");
        let flood = parse_labels(&"a.bvh walk x\n".repeat(30_000), FileId(0)).unwrap_err();
        assert_eq!(flood.len(), MAX_DIAGNOSTICS);
        assert_eq!(flood.last().unwrap().code, "E0099");
    }
}
