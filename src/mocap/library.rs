//! A motion library: a folder of BVH clips, each imported, normalised,
//! retargeted onto the humanoid and turned into posture vectors.
//!
//! Clips of one skeleton (one actor) are all calibrated on the most neutral
//! pose found in any of them, so that the same pose gives the same θ in
//! every clip.
//!
//! The ICA stage fits on [`Library::theta`], the frames of all clips stacked
//! in file-name order; [`LibraryClip::frames`] says which rows are whose.

use super::bvh_parse::{parse_bvh_with, read_bvh_with, BvhLimits};
use super::clip::Clip;
use super::labels::{labels_from_name, parse_labels, Labels};
use super::normalise::{normalise, LengthUnit, NormaliseOptions};
use super::posture::PostureSpace;
use super::proportions::{clip_proportions, Proportions};
use super::quirks::apply_quirks;
use super::retarget::{neutral_pose, retarget_with, Reference, RetargetOptions};
use super::retarget_map::{choose_stdlib_map, RetargetMap, STDLIB_MAPS};
use crate::diag::{Diagnostic, Diagnostics};
use crate::input_file::{check_regular, read_regular, ReadError};
use crate::limits::MAX_DIAGNOSTICS;
use crate::skeleton::Skeleton;
use crate::source::SourceMap;
use nalgebra::Vector3;
use ndarray::{concatenate, Array2, ArrayView2, Axis};
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Settings of [`load_library`].
#[derive(Debug, Clone)]
pub struct LibraryOptions {
    /// Frame rate every clip is resampled to.
    pub fps: f64,
    /// Height of the humanoid the clips are retargeted to, in metres.
    pub height: f64,
    /// The clips' length unit; `None` infers it per clip.
    pub unit: Option<LengthUnit>,
    /// Maps tried before the stdlib's, best match first.
    pub maps: Vec<RetargetMap>,
    /// Most clips read from one folder.
    pub max_clips: usize,
    /// Limits on each BVH file.
    pub limits: BvhLimits,
}

impl Default for LibraryOptions {
    fn default() -> LibraryOptions {
        LibraryOptions {
            fps: 30.0,
            height: RetargetOptions::default().height,
            unit: None,
            maps: Vec::new(),
            max_clips: 4096,
            limits: BvhLimits::default(),
        }
    }
}

/// One clip of a library.
#[derive(Debug, Clone)]
pub struct LibraryClip {
    /// The file's stem, e.g. `dataset-1_walk_normal_001`.
    pub name: String,
    /// The file read.
    pub path: PathBuf,
    /// Its labels.
    pub labels: Labels,
    /// Name of the retarget map used.
    pub map: String,
    /// The motion on the humanoid, at the library's frame rate.
    pub clip: Clip,
    /// Its rows in [`Library::theta`].
    pub frames: Range<usize>,
}

/// A loaded library.
#[derive(Debug, Clone)]
pub struct Library {
    /// The clips, in file-name order.
    pub clips: Vec<LibraryClip>,
    /// The posture parametrisation fitted on all clips.
    pub posture: PostureSpace,
    /// θ of every frame of every clip (frames × parameters).
    pub theta: Array2<f64>,
    /// The performers' bone lengths, measured on the clips' own skeletons.
    pub proportions: super::proportions::Proportions,
    /// What was skipped while loading: bad clips, entries that are not
    /// regular files, labels naming no clip.
    pub warnings: Diagnostics,
}

impl Library {
    /// θ of one clip.
    pub fn clip_theta(&self, clip: usize) -> ArrayView2<'_, f64> {
        self.theta
            .slice(ndarray::s![self.clips[clip].frames.clone(), ..])
    }

    /// Indices of the clips whose content label is `content`.
    pub fn with_content<'a>(&'a self, content: &'a str) -> impl Iterator<Item = usize> + 'a {
        (0..self.clips.len())
            .filter(move |&i| self.clips[i].labels.content.as_deref() == Some(content))
    }
}

/// The `.bvh` entries of `dir` that are regular files (after following
/// symbolic links), sorted by name, and a warning W0531 for each `.bvh`
/// entry skipped because it is not one (a dangling link, a FIFO, a device,
/// a folder), so that nothing blocks and nothing is skipped without a word.
fn bvh_files(dir: &Path, max: usize) -> Result<(Vec<PathBuf>, Diagnostics), Diagnostic> {
    let read = std::fs::read_dir(dir).map_err(|e| {
        Diagnostic::error(
            "E0530",
            format!("cannot read the motion library `{}`: {e}", dir.display()),
        )
    })?;
    let mut files: Vec<PathBuf> = Vec::new();
    let mut skipped: Vec<(PathBuf, ReadError)> = Vec::new();
    for entry in read.flatten() {
        let path = entry.path();
        if !path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("bvh"))
        {
            continue;
        }
        if files.len() + skipped.len() >= max {
            return Err(Diagnostic::error(
                "E0534",
                format!("more than {max} clips in `{}`", dir.display()),
            )
            .with_help("split the library into several folders"));
        }
        match check_regular(&path) {
            None => files.push(path),
            Some(why) => skipped.push((path, why)),
        }
    }
    files.sort();
    skipped.sort_by(|a, b| a.0.cmp(&b.0));
    let warnings = skipped
        .into_iter()
        .map(|(path, why)| {
            Diagnostic::warning(
                "W0531",
                format!("`{}` is skipped: it is {why}", path.display()),
            )
            .with_help("a clip must be a regular .bvh file")
        })
        .collect();
    Ok((files, warnings))
}

/// A warning W0530 that the clip at `path` is skipped, keeping the spans
/// (file and line) of the first problem found in it.
fn skipped_clip(path: &Path, problems: Diagnostics) -> Diagnostic {
    let first = problems.into_iter().next();
    let (code, message, labels, help) = match first {
        Some(d) => (d.code, d.message, d.labels, d.help),
        None => ("E0530", "unreadable".to_string(), Vec::new(), None),
    };
    let path_shown = path.display().to_string();
    let message = message
        .strip_prefix(&format!("{path_shown}: "))
        .map(str::to_string)
        .unwrap_or(message);
    Diagnostic {
        labels,
        help,
        ..Diagnostic::warning(
            "W0530",
            format!("the clip `{path_shown}` is skipped: {message} ({code})"),
        )
    }
}

/// Imports one file: parse, fold quirks, normalise, choose its map.
fn import(
    path: &Path,
    text: Option<&str>,
    options: &LibraryOptions,
    sources: &mut SourceMap,
) -> Result<(Clip, RetargetMap), Diagnostics> {
    let (file, mut clip) = match text {
        None => read_bvh_with(path, sources, &options.limits)?,
        Some(text) => {
            let file = sources.add(path, text.to_string());
            let clip = parse_bvh_with(&sources.get(file).text, file, &options.limits)?;
            (file, clip)
        }
    };
    if clip.frames() == 0 {
        let text = &sources.get(file).text;
        let span = crate::source::Span::new(file, 0, text.find('\n').unwrap_or(text.len()));
        return Err(vec![Diagnostic::error(
            "E0532",
            format!("`{}` has no frames", path.display()),
        )
        .at(span, "in this file")]);
    }
    apply_quirks(&mut clip);
    let normalise_options = NormaliseOptions {
        fps: Some(options.fps),
        unit: options.unit,
        up: None,
    };
    let (clip, _) = normalise(&clip, &normalise_options).map_err(|d| {
        let d = Diagnostic {
            message: format!("{}: {}", path.display(), d.message),
            ..d
        };
        let text = &sources.get(file).text;
        let d = match (d.code, text.find("Frame Time")) {
            ("E0541", Some(at)) => {
                let end = text[at..].find('\n').map_or(text.len(), |i| at + i);
                let end = at + text[at..end].trim_end().len();
                d.at(crate::source::Span::new(file, at, end), "this frame time")
            }
            _ => d,
        };
        vec![d]
    })?;
    let names = clip.skeleton.names();
    let fits = |m: &RetargetMap| names.iter().any(|n| m.target_of(n) == Some("pelvis"));
    let map = options
        .maps
        .iter()
        .find(|m| fits(m))
        .cloned()
        .or_else(|| choose_stdlib_map(names.iter().copied()))
        .ok_or_else(|| {
            let known: Vec<&str> = STDLIB_MAPS.iter().map(|(n, _)| *n).collect();
            let text = &sources.get(file).text;
            let root = text.find("ROOT").unwrap_or(0);
            let end = text[root..].find('\n').map_or(text.len(), |i| root + i);
            let end = root + text[root..end].trim_end().len();
            vec![Diagnostic::error(
                "E0533",
                format!("no retarget map fits the skeleton of `{}`", path.display()),
            )
            .at(
                crate::source::Span::new(file, root, end),
                "no map names this skeleton's hips",
            )
            .with_help(format!(
                "the stdlib maps are {}; write a map naming this skeleton's joints",
                known.join(", ")
            ))]
        })?;
    Ok((clip, map))
}

/// A key equal for clips of the same skeleton: joint names and offsets.
fn skeleton_key(clip: &Clip) -> Vec<(String, [i64; 3])> {
    clip.skeleton
        .joints
        .iter()
        .map(|j| {
            (
                j.name.clone(),
                [j.offset.x, j.offset.y, j.offset.z].map(|v| (v * 1e6).round() as i64),
            )
        })
        .collect()
}

/// Retargets imported clips, calibrating all clips of one skeleton on the
/// most neutral pose found in any of them.
fn retarget_all(
    imported: &[(Clip, RetargetMap)],
    humanoid: &Skeleton,
    options: &LibraryOptions,
) -> Result<Vec<Clip>, Diagnostics> {
    // For each clip, the first clip with its skeleton, which holds the group's reference.
    let mut first: std::collections::BTreeMap<Vec<(String, [i64; 3])>, usize> = Default::default();
    let owner: Vec<usize> = imported
        .iter()
        .enumerate()
        .map(|(i, (c, _))| *first.entry(skeleton_key(c)).or_insert(i))
        .collect();
    let mut best: Vec<Option<Reference>> = vec![None; imported.len()];
    for (i, (clip, map)) in imported.iter().enumerate() {
        let r = neutral_pose(clip, map, humanoid)?;
        if best[owner[i]].as_ref().is_none_or(|b| r.score < b.score) {
            best[owner[i]] = Some(r);
        }
    }
    let retarget_options = RetargetOptions {
        height: options.height,
    };
    imported
        .iter()
        .enumerate()
        .map(|(i, (clip, map))| {
            let reference = best[owner[i]].as_ref().map(|r| &r.pose);
            retarget_with(clip, map, humanoid, &retarget_options, reference)
        })
        .collect()
}

/// Loads every `.bvh` clip of `dir` onto `humanoid`. The texts of the files
/// read are added to `sources`, so that diagnostics can point into them; all
/// files are tried and every error is reported.
pub fn load_library(
    dir: &Path,
    humanoid: &Skeleton,
    options: &LibraryOptions,
    sources: &mut SourceMap,
) -> Result<Library, Diagnostics> {
    let (files, mut warnings) = bvh_files(dir, options.max_clips).map_err(|d| vec![d])?;
    let (labelled, mut errors) = read_labels(dir, &files, &mut warnings, sources);
    let files: Vec<(PathBuf, Option<&str>)> = files.into_iter().map(|f| (f, None)).collect();
    if files.is_empty() {
        errors.insert(
            0,
            Diagnostic::error("E0534", format!("no .bvh clips in `{}`", dir.display())),
        );
        errors.extend(warnings);
        return Err(errors);
    }
    let labelled = labelled.into_iter().map(|(k, (l, _))| (k, l)).collect();
    let mut library =
        assemble(&files, labelled, errors, humanoid, options, sources).map_err(|mut d| {
            d.append(&mut warnings);
            crate::diag::limit(&mut d, MAX_DIAGNOSTICS);
            d
        })?;
    warnings.append(&mut library.warnings);
    library.warnings = warnings;
    Ok(library)
}

/// The labels of `labels.txt`, by clip name, with the line of each.
type LabelLines = std::collections::BTreeMap<String, (Labels, crate::source::Span)>;

/// Reads the `labels.txt` beside the clips `files` of `dir`, if there is
/// one: its labels, and its errors; warnings W0533 (not a regular file) and
/// W0532 (a line naming no clip) are added to `warnings`.
fn read_labels(
    dir: &Path,
    files: &[PathBuf],
    warnings: &mut Diagnostics,
    sources: &mut SourceMap,
) -> (LabelLines, Diagnostics) {
    let sidecar = dir.join("labels.txt");
    let mut labelled = Default::default();
    let mut errors: Diagnostics = Vec::new();
    match read_regular(&sidecar, crate::limits::MAX_FILE_BYTES as u64) {
        Ok(bytes) => {
            let text = String::from_utf8_lossy(&bytes).into_owned();
            let file = sources.add(&sidecar, text);
            match parse_labels(&sources.get(file).text, file) {
                Ok(map) => labelled = map,
                Err(d) => errors.extend(d),
            }
        }
        Err(ReadError::NotFound) => {}
        Err(e) => warnings.push(
            Diagnostic::warning(
                "W0533",
                format!("`{}` is ignored: it is {e}", sidecar.display()),
            )
            .with_help("labels.txt must be a regular text file; the clips are labelled by their file names"),
        ),
    }
    for (name, span) in unknown_labels(&labelled, files) {
        warnings.push(
            Diagnostic::warning(
                "W0532",
                format!("labels.txt labels `{name}`, which is not a clip of the library"),
            )
            .at(span, "no such .bvh file")
            .with_help("remove the line or restore the clip"),
        );
    }
    (labelled, errors)
}

/// What [`load_library`] would report about the folder `dir`, without
/// retargeting the clips or fitting anything: entries that are not regular
/// files (W0531), `labels.txt` problems (W0532, W0533 and its errors),
/// clips that cannot be used (W0530: each is parsed, normalised and given
/// a retarget map, as loading does) and a folder with no usable clip
/// (E0534). For `ekonte check`, which writes nothing and should say what
/// `build` would.
pub fn inspect_library(
    dir: &Path,
    options: &LibraryOptions,
    sources: &mut SourceMap,
) -> Diagnostics {
    let (files, mut warnings) = match bvh_files(dir, options.max_clips) {
        Ok(found) => found,
        Err(d) => return vec![d],
    };
    let (_, mut errors) = read_labels(dir, &files, &mut warnings, sources);
    if files.is_empty() {
        errors.insert(
            0,
            Diagnostic::error("E0534", format!("no .bvh clips in `{}`", dir.display())),
        );
    } else {
        let mut usable = 0;
        for path in &files {
            match import(path, None, options, sources) {
                Ok(_) => usable += 1,
                Err(d) => warnings.push(skipped_clip(path, d)),
            }
        }
        if usable == 0 {
            errors.insert(
                0,
                Diagnostic::error("E0534", "no clip of the motion library could be used")
                    .with_help("the warnings below say what is wrong with each clip"),
            );
        }
    }
    errors.append(&mut warnings);
    crate::diag::limit(&mut errors, MAX_DIAGNOSTICS);
    errors
}

/// The names `labels.txt` labels that are not among `files`, with their lines.
fn unknown_labels(
    labelled: &std::collections::BTreeMap<String, (Labels, crate::source::Span)>,
    files: &[PathBuf],
) -> Vec<(String, crate::source::Span)> {
    let stems: std::collections::BTreeSet<String> = files
        .iter()
        .filter_map(|f| f.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    labelled
        .iter()
        .filter(|(name, _)| !stems.contains(*name))
        .map(|(name, (_, span))| (name.clone(), *span))
        .collect()
}

/// Loads a library whose clips are given as texts (e.g. compiled into the
/// binary): each `(path, text)`, the path naming the clip in diagnostics
/// and giving its labels by its file name.
pub fn load_library_texts(
    files: &[(PathBuf, &str)],
    humanoid: &Skeleton,
    options: &LibraryOptions,
    sources: &mut SourceMap,
) -> Result<Library, Diagnostics> {
    let files: Vec<(PathBuf, Option<&str>)> =
        files.iter().map(|(p, t)| (p.clone(), Some(*t))).collect();
    assemble(
        &files,
        Default::default(),
        Vec::new(),
        humanoid,
        options,
        sources,
    )
}

/// Imports, retargets and encodes `files` (a text, or `None` to read the
/// path), labelled by `labelled` or else by their names.
fn assemble(
    files: &[(PathBuf, Option<&str>)],
    labelled: std::collections::BTreeMap<String, Labels>,
    mut errors: Diagnostics,
    humanoid: &Skeleton,
    options: &LibraryOptions,
    sources: &mut SourceMap,
) -> Result<Library, Diagnostics> {
    let mut imported = Vec::new();
    let mut paths = Vec::new();
    let mut warnings: Diagnostics = Vec::new();
    for (path, text) in files {
        match import(path, *text, options, sources) {
            Ok(clip) => {
                imported.push(clip);
                paths.push(path);
            }
            Err(d) => warnings.push(skipped_clip(path, d)),
        }
    }
    if imported.is_empty() && !files.is_empty() {
        errors.insert(
            0,
            Diagnostic::error("E0534", "no clip of the motion library could be used")
                .with_help("the warnings below say what is wrong with each clip"),
        );
    }
    if !errors.is_empty() {
        errors.extend(warnings);
        crate::diag::limit(&mut errors, MAX_DIAGNOSTICS);
        return Err(errors);
    }
    crate::diag::limit(&mut warnings, MAX_DIAGNOSTICS);
    let shown: Vec<Vec<Option<f64>>> = imported
        .iter()
        .filter(|(clip, _)| clip.frames() > 0)
        .map(|(clip, map)| clip_proportions(clip, map, humanoid, &clip.global_pose(0)))
        .collect();
    let proportions = Proportions::median(&shown, humanoid.joints.len());
    let retargeted = retarget_all(&imported, humanoid, options)?;
    let mut clips = Vec::new();
    for ((path, clip), (_, map)) in paths.into_iter().zip(retargeted).zip(&imported) {
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let labels = labelled
            .get(&name)
            .cloned()
            .unwrap_or_else(|| labels_from_name(&name));
        clips.push(LibraryClip {
            name,
            path: path.clone(),
            labels,
            map: map.name.clone(),
            clip,
            frames: 0..0,
        });
    }
    if clips.is_empty() {
        return Err(vec![Diagnostic::error(
            "E0534",
            "the motion library has no .bvh clips",
        )]);
    }
    let refs: Vec<&Clip> = clips.iter().map(|c| &c.clip).collect();
    let posture = PostureSpace::fit(&refs, Vector3::z());
    let parts: Vec<Array2<f64>> = refs.iter().map(|c| posture.encode(c)).collect();
    let mut start = 0;
    for (c, part) in clips.iter_mut().zip(&parts) {
        c.frames = start..start + part.nrows();
        start += part.nrows();
    }
    let views: Vec<ArrayView2<f64>> = parts.iter().map(|p| p.view()).collect();
    let theta = concatenate(Axis(0), &views).unwrap_or_else(|_| Array2::zeros((0, posture.dim())));
    Ok(Library {
        clips,
        posture,
        theta,
        proportions,
        warnings,
    })
}
