//! Builds a storyboard exactly as `ekonte build` does (check, then
//! [`Pipeline::compile`]) and measures its artefacts, optionally with the
//! motion library replaced by a folder.

use super::artefacts::{measure, LibraryReference, PanelArtefacts};
use super::artefacts_report::{summarise, Summary};
use crate::board::{Board, LibraryRef};
use crate::check::Checked;
use crate::diag::Diagnostics;
use crate::pipeline::{Animated, Pipeline};
use crate::source::{SourceMap, Span};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// What measuring one storyboard gives.
#[derive(Debug, Clone)]
pub struct Measured {
    /// The sums over its characters and panels.
    pub summary: Summary,
    /// Every character and panel.
    pub panels: Vec<PanelArtefacts>,
}

/// Builds and measures storyboards, keeping the pipeline (its library and
/// prior) and each library's reference between them.
pub struct ArtefactBench {
    pipeline: Pipeline,
    /// The folder every storyboard's `library` is replaced by, if any.
    library: Option<PathBuf>,
    references: HashMap<String, LibraryReference>,
}

impl ArtefactBench {
    /// A bench compiling through `pipeline`, with `library` (a folder)
    /// instead of each storyboard's own library when given.
    pub fn new(pipeline: Pipeline, library: Option<PathBuf>) -> ArtefactBench {
        ArtefactBench {
            pipeline,
            library,
            references: HashMap::new(),
        }
    }

    /// Builds the checked storyboard `checked` called `name` and measures
    /// it. On failure the diagnostics come back with the sources to render
    /// them.
    pub fn measure(
        &mut self,
        name: &str,
        checked: Checked,
    ) -> Result<Measured, (SourceMap, Diagnostics)> {
        let Checked {
            mut sources,
            result,
            ..
        } = checked;
        let mut board = match result {
            Ok(w) => w.value,
            Err(d) => return Err((sources, d)),
        };
        if let Some(dir) = &self.library {
            replace_library(&mut board, dir);
        }
        let Animated {
            board, animation, ..
        } = match self.pipeline.compile(&board, &mut sources) {
            Ok(w) => w.value,
            Err(d) => return Err((sources, d)),
        };
        let key = match &board.library {
            LibraryRef::Stdlib => "stdlib".to_string(),
            LibraryRef::Folder { path, .. } => path.display().to_string(),
        };
        if !self.references.contains_key(&key) {
            let library = match self.pipeline.library(&board, &mut sources) {
                Ok(w) => w.value,
                Err(d) => return Err((sources, d)),
            };
            self.references
                .insert(key.clone(), LibraryReference::of(&library));
        }
        let reference = &self.references[&key];
        let panels = measure(&board, &animation, reference);
        Ok(Measured {
            summary: summarise(name, &panels, reference),
            panels,
        })
    }

    /// The references of the libraries measured against so far, by library.
    pub fn references(&self) -> &HashMap<String, LibraryReference> {
        &self.references
    }
}

/// Points `board` at the library folder `dir` (made absolute), its span the
/// start of the storyboard's first character (where a failure to load it is
/// shown).
fn replace_library(board: &mut Board, dir: &Path) {
    let path = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
    let span = board
        .cast
        .first()
        .map(|c| Span::new(c.span.file, c.span.start as usize, c.span.start as usize))
        .or_else(|| board.panels.first().map(|p| p.span));
    if let Some(span) = span {
        board.library = LibraryRef::Folder { path, span };
    }
}
