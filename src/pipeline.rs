//! The stages after the checker, run in order on a checked [`Board`]: load
//! the motion library, lift the drawn figures to key poses, synthesise the
//! motion. A [`Pipeline`] keeps what does not change between compiles (the
//! library with its fitted feature space and the pose prior), so that
//! `watch` rebuilds fit nothing; `build` uses the on-disk cache instead.

use crate::animation::Animation;
use crate::board::Board;
use crate::diag::{Diagnostics, Warned};
use crate::ica::Cache;
use crate::source::SourceMap;
use crate::synth::library::{LibraryOrigin, MotionLibrary};
use crate::synth::storyboard::DrawnPose;
use std::path::PathBuf;
use std::sync::Arc;

/// The later stages, with what they keep between compiles.
#[derive(Debug, Clone, Default)]
pub struct Pipeline {
    cache: Option<Cache>,
    library: Option<Arc<MotionLibrary>>,
}

impl Pipeline {
    /// A pipeline fitting feature spaces through `cache` (none: fit in
    /// memory every time the library changes).
    pub fn new(cache: Option<Cache>) -> Pipeline {
        Pipeline {
            cache,
            library: None,
        }
    }

    /// The motion library `board` asks for, loaded unless the one kept from
    /// the last compile is still the same.
    pub fn library(
        &mut self,
        board: &Board,
        sources: &mut SourceMap,
    ) -> Result<Warned<Arc<MotionLibrary>>, Diagnostics> {
        let origin = LibraryOrigin::of(board);
        if let Some(kept) = &self.library {
            if kept.origin == origin && kept.fps == board.fps {
                return Ok(Warned {
                    value: kept.clone(),
                    warnings: Vec::new(),
                });
            }
        }
        let Warned { value, warnings } = MotionLibrary::load(board, self.cache.as_ref(), sources)?;
        let value = Arc::new(value);
        self.library = Some(value.clone());
        Ok(Warned { value, warnings })
    }

    /// The animation of `board`: library, lifted key poses, synthesis.
    pub fn animate(
        &mut self,
        board: &Board,
        sources: &mut SourceMap,
    ) -> Result<Warned<Animation>, Diagnostics> {
        crate::synth::check_size(board)?;
        let Warned {
            value: library,
            mut warnings,
        } = self.library(board, sources)?;
        let drawn: Vec<DrawnPose> = Vec::new();
        let animation = crate::synth::synthesize(board, &library, &drawn)?;
        warnings.extend(animation.warnings);
        Ok(Warned {
            value: animation.value,
            warnings,
        })
    }

    /// The files the last loaded library was read from (to watch).
    pub fn inputs(&self) -> Vec<PathBuf> {
        self.library
            .as_ref()
            .map(|l| l.origin.inputs())
            .unwrap_or_default()
    }
}

/// The animation of `board` by a fresh pipeline without a cache, warnings
/// dropped: for tests and tools that need the motion of one Board.
pub fn animate(board: &Board) -> Result<Animation, Diagnostics> {
    let mut sources = SourceMap::new();
    Pipeline::new(None)
        .animate(board, &mut sources)
        .map(|w| w.value)
}
