//! The motion library a storyboard animates with: its clips on the stdlib
//! humanoid, and the motion database (posture space, ICA feature space,
//! contacts) the in-betweener searches; verbs pick clips in it by their
//! content label (`walk`, `wave`, …).
//!
//! The feature spaces are fitted through the on-disk [`Cache`] when one is
//! given, so a second build of the same library fits nothing; `watch` keeps
//! the whole [`MotionLibrary`] in memory between rebuilds.

use super::contact::{detect, find_legs, Leg};
use super::library_cache::{LibraryCache, LibraryKey};
use super::matching::{MotionDatabase, SampleClip};
use crate::board::{Board, LibraryRef};
use crate::diag::{Diagnostic, Diagnostics, Warned};
use crate::ica::{Cache, FeatureSpace, IcaSettings};
use crate::mocap::library::load_library_texts;
use crate::mocap::{load_library, Library, LibraryOptions};
use crate::source::SourceMap;
use ndarray::ArrayView2;
use std::path::{Path, PathBuf};

/// The loaded library with its databases.
#[derive(Debug, Clone)]
pub struct MotionLibrary {
    /// Which library this is (for reuse between rebuilds).
    pub origin: LibraryOrigin,
    /// The clips on the humanoid.
    pub library: Library,
    /// The database of every clip.
    pub all: MotionDatabase,
    /// The humanoid's legs, for planting feet.
    pub legs: Option<[Leg; 2]>,
    /// Height (metres) of the humanoid the clips are retargeted to.
    pub height: f64,
    /// The frame rate the clips were resampled to.
    pub fps: u32,
    /// The floor height of the clips: the mean over clips of their lowest
    /// joint (sampled every fifth frame).
    pub floor: f64,
    /// The key of the library in the on-disk cache, when it was read from
    /// or stored in one (what is derived from it can be cached under it).
    pub cache_key: Option<LibraryKey>,
}

/// Where a library came from, with what identifies its version.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LibraryOrigin {
    /// The motions compiled into the binary.
    Stdlib,
    /// A folder: its path and each clip file's path, length and modification
    /// time when it was read.
    Folder {
        path: PathBuf,
        files: Vec<(PathBuf, u64, Option<std::time::SystemTime>)>,
    },
}

impl LibraryOrigin {
    /// The origin `board` asks for, as it is on disk now.
    pub fn of(board: &Board) -> LibraryOrigin {
        match &board.library {
            LibraryRef::Stdlib => LibraryOrigin::Stdlib,
            LibraryRef::Folder { path, .. } => LibraryOrigin::Folder {
                path: path.clone(),
                files: folder_files(path),
            },
        }
    }

    /// The files to watch for changes of the library.
    pub fn inputs(&self) -> Vec<PathBuf> {
        match self {
            LibraryOrigin::Stdlib => Vec::new(),
            LibraryOrigin::Folder { path, files } => {
                let mut out = vec![path.clone()];
                out.extend(files.iter().map(|f| f.0.clone()));
                out
            }
        }
    }
}

/// The `.bvh` and `labels.txt` files of `dir` with length and mtime, sorted.
fn folder_files(dir: &Path) -> Vec<(PathBuf, u64, Option<std::time::SystemTime>)> {
    let Ok(read) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut out: Vec<_> = read
        .flatten()
        .filter(|e| {
            let p = e.path();
            p.extension().is_some_and(|x| x.eq_ignore_ascii_case("bvh"))
                || p.file_name().is_some_and(|n| n == "labels.txt")
        })
        .filter_map(|e| {
            let m = e.metadata().ok()?;
            Some((e.path(), m.len(), m.modified().ok()))
        })
        .collect();
    out.sort();
    out
}

/// The on-disk cache of fitted feature spaces: `$EKONTE_CACHE_DIR`, else
/// `$XDG_CACHE_HOME/ekonte`, else `~/.cache/ekonte`; `None` when none of
/// them is set.
pub fn default_cache() -> Option<Cache> {
    let var = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty());
    let dir = var("EKONTE_CACHE_DIR")
        .map(PathBuf::from)
        .or_else(|| var("XDG_CACHE_HOME").map(|d| PathBuf::from(d).join("ekonte")))
        .or_else(|| var("HOME").map(|h| PathBuf::from(h).join(".cache/ekonte")))?;
    Some(Cache::new(dir))
}

impl MotionLibrary {
    /// Loads the library `board` asks for and builds its databases; BVH
    /// texts go into `sources` so that their diagnostics can be shown.
    pub fn load(
        board: &Board,
        cache: Option<&Cache>,
        sources: &mut SourceMap,
    ) -> Result<Warned<MotionLibrary>, Diagnostics> {
        let origin = LibraryOrigin::of(board);
        let humanoid = crate::stdlib::humanoid();
        let options = LibraryOptions {
            fps: board.fps as f64,
            ..LibraryOptions::default()
        };
        let mut cache_warnings = Vec::new();
        let cached = match (&board.library, &origin, cache) {
            (
                LibraryRef::Folder { path, span },
                LibraryOrigin::Folder { files, .. },
                Some(cache),
            ) => {
                let paths: Vec<PathBuf> = files.iter().map(|f| f.0.clone()).collect();
                let libraries = LibraryCache::beside(cache);
                libraries
                    .key_of_folder(
                        path,
                        &paths,
                        humanoid,
                        options.height,
                        board.fps,
                        &IcaSettings::default(),
                    )
                    .map(|key| (libraries, key, *span))
            }
            _ => None,
        };
        if let Some((libraries, key, span)) = &cached {
            match libraries.load(key, origin.clone()) {
                Ok(Some(library)) => {
                    return Ok(Warned {
                        value: library,
                        warnings: Vec::new(),
                    })
                }
                Ok(None) => {}
                Err(w) => cache_warnings.push(w.at(*span, "the library named here")),
            }
        }
        let mut library = match &board.library {
            LibraryRef::Stdlib => {
                let files: Vec<(PathBuf, &str)> = crate::stdlib::MOTIONS
                    .iter()
                    .map(|(name, text)| {
                        (
                            crate::stdlib::display_path(&format!("motions/{name}")),
                            *text,
                        )
                    })
                    .collect();
                load_library_texts(&files, humanoid, &options, sources)?
            }
            LibraryRef::Folder { path, span } => load_library(path, humanoid, &options, sources)
                .map_err(|mut d| {
                    for e in d.iter_mut().filter(|e| e.span().is_none()) {
                        *e = e.clone().at(*span, "the library named here");
                    }
                    d
                })?,
        };
        // Clips skipped while loading are warnings placed at the library line.
        let mut skipped = std::mem::take(&mut library.warnings);
        if let LibraryRef::Folder { span, .. } = &board.library {
            for w in skipped.iter_mut().filter(|w| w.span().is_none()) {
                *w = w.clone().at(*span, "the library named here");
            }
        }
        let mut built = Self::from_library(origin, library, options.height, board.fps, cache)?;
        skipped.append(&mut built.warnings);
        // Only a library that loaded without a word is kept: a cached one
        // could not repeat warnings that point into its BVH texts.
        if let Some((libraries, key, span)) = &cached {
            if skipped.is_empty() && LibraryOrigin::of(board) == built.value.origin {
                match libraries.store(key, &built.value) {
                    Ok(()) => built.value.cache_key = Some(key.clone()),
                    Err(w) => cache_warnings.push(w.at(*span, "the library named here")),
                }
            }
        }
        skipped.append(&mut cache_warnings);
        built.warnings = skipped;
        Ok(built)
    }

    /// Builds the databases of a loaded library.
    pub fn from_library(
        origin: LibraryOrigin,
        library: Library,
        height: f64,
        fps: u32,
        cache: Option<&Cache>,
    ) -> Result<Warned<MotionLibrary>, Diagnostics> {
        let legs = library
            .clips
            .first()
            .and_then(|c| find_legs(&c.clip.skeleton));
        let contacts: Vec<Vec<[bool; 2]>> = library
            .clips
            .iter()
            .map(|c| legs.map(|l| detect(&c.clip, &l)).unwrap_or_default())
            .collect();
        let samples: Vec<SampleClip<'_>> = library
            .clips
            .iter()
            .zip(&contacts)
            .map(|(c, contacts)| SampleClip {
                name: &c.name,
                content: c.labels.content.as_deref(),
                clip: &c.clip,
                contacts,
            })
            .collect();
        let settings = IcaSettings::default();
        let fit = |data: ArrayView2<f64>| fit_space(data, &settings, cache);
        let Warned {
            value: all,
            warnings,
        } = MotionDatabase::build_with(library.posture.clone(), &samples, fit)?;
        let floor = floor_of(&library);
        Ok(Warned {
            value: MotionLibrary {
                origin,
                library,
                all,
                legs,
                height,
                fps,
                floor,
                cache_key: None,
            },
            warnings,
        })
    }
}

/// The floor height of `library`: the mean over clips of their lowest joint.
fn floor_of(library: &Library) -> f64 {
    let clips = &library.clips;
    if clips.is_empty() {
        return 0.0;
    }
    let lowest = |c: &crate::mocap::Clip| {
        (0..c.frames())
            .step_by(5)
            .flat_map(|f| c.global_pose(f).positions.into_iter().map(|p| p.y))
            .fold(f64::INFINITY, f64::min)
    };
    clips.iter().map(|c| lowest(&c.clip)).sum::<f64>() / clips.len() as f64
}

/// A feature space fitted on `data`, through `cache` when there is one.
fn fit_space(
    data: ArrayView2<f64>,
    settings: &IcaSettings,
    cache: Option<&Cache>,
) -> Result<Warned<FeatureSpace>, Diagnostics> {
    match cache {
        None => FeatureSpace::fit(data, settings),
        Some(cache) => {
            let Warned { value, warnings } = cache.fit(data, settings)?;
            Ok(Warned {
                value: value.0,
                warnings,
            })
        }
    }
}

/// A warning that a verb found no clip of its kind.
pub fn missing_content(label: &str, span: crate::source::Span) -> Diagnostic {
    Diagnostic::warning(
        "W0502",
        format!("the motion library has no `{label}` clip; this motion is made from the other clips"),
    )
    .at(span, format!("asks for a `{label}` motion"))
    .with_help(format!(
        "add a clip whose file name says `{label}` (e.g. `me_{label}_normal_001.bvh`) to the library, or label one in its labels.txt"
    ))
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_default_library_loads_every_stdlib_clip_onto_the_humanoid() {
        let text = "cast {\n  a: humanoid(height: 1.7m)\n}\npanel 1s {\n  a idles\n}\n";
        let checked = crate::check::check_text(std::path::Path::new("t.ekonte"), text);
        let board = checked.result.expect("checks").value;
        let mut sources = crate::source::SourceMap::new();
        let lib = super::MotionLibrary::load(&board, None, &mut sources)
            .expect("loads")
            .value;
        assert_eq!(lib.library.clips.len(), crate::stdlib::MOTIONS.len());
        assert_eq!(lib.all.clips.len(), crate::stdlib::MOTIONS.len());
        assert!(lib.legs.is_some());
        let humanoid = crate::stdlib::humanoid();
        for name in lib.library.clips[0].clip.skeleton.names() {
            assert!(humanoid.joint(name).is_some(), "{name}");
        }
        assert!(lib
            .all
            .clips
            .iter()
            .any(|c| c.content.as_deref() == Some("walk")));
    }
}
