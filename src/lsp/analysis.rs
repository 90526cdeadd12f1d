//! One open storyboard, analysed: the checker's result (diagnostics, the
//! Board with its panel times) and the index of the names of every file the
//! check read. Rebuilt on every change; every request reads it.

use super::index::Index;
use super::position::LineIndex;
use crate::board::Board;
use crate::check::{check_text, Checked};
use crate::diag::Diagnostic;
use crate::source::{FileId, SourceMap};
use crate::syntax::parse;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// An analysed document.
pub struct Analysis {
    /// Every file the check read (the stdlib, the document, its includes,
    /// its sketches), with the document's id.
    pub sources: SourceMap,
    pub main: FileId,
    /// The line index of every file of `sources`, by id.
    pub lines: Vec<LineIndex>,
    pub index: Arc<Index>,
    /// The names to complete: this index, or, while the document's brackets
    /// or strings are unbalanced (mid-edit, when nothing of it parses), the
    /// last one that was read.
    pub names: Arc<Index>,
    /// Whether the document's text parsed to a tree (it is empty when its
    /// brackets or strings do not balance).
    pub parsed: bool,
    /// The checker's diagnostics (errors and warnings).
    pub diagnostics: Vec<Diagnostic>,
    /// The Board, when the storyboard checks clean.
    pub board: Option<Board>,
    /// Frames per second (for frames in hovers): the Board's, else 30.
    pub fps: f64,
    /// Every path the check read or tried.
    pub inputs: Vec<PathBuf>,
}

impl Analysis {
    /// Checks and indexes `text`, the document at `path`.
    /// The names of `previous` (the document's last analysis) are kept for
    /// completion when this text does not parse.
    pub fn new(path: &Path, text: &str, previous: Option<&Analysis>) -> Analysis {
        let Checked {
            mut sources,
            inputs,
            result,
        } = check_text(path, text);
        let main = match sources.find(path) {
            Some(id) => id,
            // A file the loader could not add (it always adds the main one).
            None => sources.add(path, text.to_string()),
        };
        let (board, diagnostics) = match result {
            Ok(w) => (Some(w.value), w.warnings),
            Err(d) => (None, d),
        };
        let mut index = Index::default();
        let mut lines = Vec::new();
        let mut parsed = true;
        for (id, file) in sources.files() {
            lines.push(LineIndex::new(&file.text));
            if file.path.extension().is_some_and(|e| e == "ekonte") {
                let (ast, _) = parse(id, &file.text);
                if id == main && ast.items.entries.is_empty() {
                    parsed = !has_code(&file.text);
                }
                index.add_file(&ast, &file.path);
            }
        }
        let index = Arc::new(index);
        let names = match previous {
            Some(p) if !parsed => p.names.clone(),
            _ => index.clone(),
        };
        let fps = board.as_ref().map_or(30.0, |b| f64::from(b.fps));
        Analysis {
            sources,
            main,
            lines,
            index,
            names,
            parsed,
            diagnostics,
            board,
            fps,
            inputs,
        }
    }

    /// Indexes the lines of files added to `sources` since (the later
    /// stages add the clips they read).
    pub fn refresh_lines(&mut self) {
        for (id, file) in self.sources.files().skip(self.lines.len()) {
            let _ = id;
            self.lines.push(LineIndex::new(&file.text));
        }
    }

    /// The document's text.
    pub fn text(&self) -> &str {
        &self.sources.get(self.main).text
    }

    /// The document's line index.
    pub fn main_lines(&self) -> &LineIndex {
        &self.lines[self.main.0 as usize]
    }

    /// Whether `file` is one of the stdlib's files (compiled into the
    /// binary, not on the disk).
    pub fn is_stdlib(&self, file: FileId) -> bool {
        self.sources.get(file).path.starts_with("<stdlib>")
    }

    /// The LSP range of `span` in its file.
    pub fn range(&self, span: crate::source::Span) -> lsp_types::Range {
        let text = &self.sources.get(span.file).text;
        self.lines[span.file.0 as usize].range(text, span.start as usize, span.end as usize)
    }

    /// The text of `span`.
    pub fn slice(&self, span: crate::source::Span) -> &str {
        let text = &self.sources.get(span.file).text;
        text.get(span.range()).unwrap_or("")
    }
}

/// Whether `text` holds anything but blanks and comments.
fn has_code(text: &str) -> bool {
    text.lines().any(|l| {
        let l = l.trim();
        !l.is_empty() && !l.starts_with("//")
    })
}
