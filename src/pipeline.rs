//! The stages after the checker, run in order on a checked [`Board`]: load
//! the motion library, lift the drawn figures to key poses, synthesise the
//! motion. A [`Pipeline`] keeps what does not change between compiles (the
//! library with its fitted feature space and the pose prior), so that
//! `watch` rebuilds fit nothing; `build` uses the on-disk cache instead.

pub mod prior_cache;

use crate::animation::Animation;
use crate::board::Board;
use crate::diag::{Diagnostics, Warned};
use crate::ica::Cache;
use crate::lift::board::prior_from_clips_with;
use crate::lift::board::{lift_board_fitted, FittedBoard, KeyPose};
use crate::lift::{LiftSkeleton, PosePrior};
use crate::settings::Settings;
use crate::source::SourceMap;
use crate::synth::library::{LibraryOrigin, MotionLibrary};
use crate::synth::library_cache::LibraryCache;
use crate::synth::storyboard::DrawnPose;
use std::path::PathBuf;
use std::sync::Arc;

/// The later stages, with what they keep between compiles.
#[derive(Debug, Clone, Default)]
pub struct Pipeline {
    cache: Option<Cache>,
    library: Option<Arc<MotionLibrary>>,
    /// The pose prior fitted on the kept library's clips.
    prior: Option<Arc<PosePrior>>,
    /// The stages' knobs.
    settings: Settings,
}

/// A compiled storyboard: the board the later stages made of the checked
/// one (the characters' bodies fitted to their drawings) and its motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Animated {
    /// The board to write the outputs from.
    pub board: Board,
    /// The motion of its characters.
    pub animation: Animation,
    /// The key poses lifted from the drawings (on the fitted bodies), which
    /// the motion passes through.
    pub keys: Vec<KeyPose>,
}

impl Pipeline {
    /// A pipeline fitting feature spaces through `cache` (none: fit in
    /// memory every time the library changes), with the storyboard preset.
    pub fn new(cache: Option<Cache>) -> Pipeline {
        Pipeline::with_settings(cache, Settings::storyboard())
    }

    /// A pipeline as [`Pipeline::new`] whose stages use `settings`.
    pub fn with_settings(cache: Option<Cache>, settings: Settings) -> Pipeline {
        Pipeline {
            cache,
            library: None,
            prior: None,
            settings,
        }
    }

    /// The stages' knobs.
    pub fn settings(&self) -> &Settings {
        &self.settings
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
        self.prior = None;
        Ok(Warned { value, warnings })
    }

    /// The animation of `board` (see [`Pipeline::compile`]), for callers
    /// that write nothing of the characters' bodies.
    pub fn animate(
        &mut self,
        board: &Board,
        sources: &mut SourceMap,
    ) -> Result<Warned<Animation>, Diagnostics> {
        let Warned { value, warnings } = self.compile(board, sources)?;
        Ok(Warned {
            value: value.animation,
            warnings,
        })
    }

    /// The later stages on `board`: library, lifted key poses (each
    /// character drawn on a canvas given the body fitted to its drawings),
    /// synthesis. The outputs are written from the returned board.
    pub fn compile(
        &mut self,
        board: &Board,
        sources: &mut SourceMap,
    ) -> Result<Warned<Animated>, Diagnostics> {
        crate::synth::check_size(board)?;
        let Warned {
            value: library,
            mut warnings,
        } = self.library(board, sources)?;
        let prior = self.prior(&library);
        let options = self.settings.lift.board_options();
        let lifted = lift_board_fitted(
            board,
            Some(&prior),
            Some(&library.library.proportions),
            &options,
        );
        warnings.extend(lifted.warnings);
        let FittedBoard {
            board: fitted,
            keys,
        } = lifted.value;
        let drawn: Vec<DrawnPose> = keys
            .iter()
            .map(|k| DrawnPose {
                panel: k.panel,
                character: k.character,
                rotations: k.rotations.clone(),
            })
            .collect();
        let animation = crate::synth::synthesize(&fitted, &library, &drawn, &self.settings.synth)?;
        warnings.extend(animation.warnings);
        let mut animation = animation.value;
        stand_on_fitted_legs(&mut animation, board, &fitted);
        crate::synth::hinges::respect_hinges_and_floor(&mut animation, &fitted);
        crate::framing::frame(&fitted, &mut animation);
        Ok(Warned {
            value: Animated {
                board: fitted,
                animation,
                keys,
            },
            warnings,
        })
    }

    /// The pose prior of `library` (the kept one when it is the same, else
    /// from the cache beside the library's entry, else fitted).
    pub fn prior(&mut self, library: &Arc<MotionLibrary>) -> Arc<PosePrior> {
        if let Some(prior) = &self.prior {
            return prior.clone();
        }
        let skeleton = LiftSkeleton::from_skeleton(crate::stdlib::humanoid(), library.height);
        let clips: Vec<&crate::mocap::Clip> =
            library.library.clips.iter().map(|c| &c.clip).collect();
        let lift = &self.settings.lift;
        let cached = self
            .cache
            .as_ref()
            .zip(library.cache_key.as_ref())
            .map(|(cache, key)| (LibraryCache::beside(cache), key));
        let stored = cached.as_ref().and_then(|(cache, key)| {
            prior_cache::load(cache, key, &skeleton, lift.prior_stride, &lift.prior)
        });
        let prior = Arc::new(stored.unwrap_or_else(|| {
            let fitted = prior_from_clips_with(&skeleton, &clips, lift.prior_stride, &lift.prior);
            if let Some((cache, key)) = &cached {
                prior_cache::store(
                    cache,
                    key,
                    &skeleton,
                    lift.prior_stride,
                    &lift.prior,
                    &fitted,
                );
            }
            fitted
        }));
        self.prior = Some(prior.clone());
        prior
    }

    /// The files the last loaded library was read from (to watch).
    pub fn inputs(&self) -> Vec<PathBuf> {
        self.library
            .as_ref()
            .map(|l| l.origin.inputs())
            .unwrap_or_default()
    }
}

/// Raises or lowers each character whose body was fitted by how much longer
/// its fitted legs are than the declared ones: the motion's pelvis heights
/// are the library's, made for the declared proportions.
fn stand_on_fitted_legs(animation: &mut Animation, declared: &Board, fitted: &Board) {
    for track in &mut animation.tracks {
        let (Some(before), Some(after)) = (
            declared.cast.get(track.character),
            fitted.cast.get(track.character),
        ) else {
            continue;
        };
        if before.skeleton == after.skeleton {
            continue;
        }
        let ratio = crate::lift::board::body::leg_ratio(&before.skeleton, &after.skeleton);
        for root in &mut track.root {
            root[1] *= ratio;
        }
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
