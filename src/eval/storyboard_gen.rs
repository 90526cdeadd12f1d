//! `ekonte eval storyboard-cases`: storyboard benchmark cases made from any
//! Bandai Namco clips, in the format and by the protocol of the shipped
//! `bench/storyboard-dev` (its README), so that tuning can run on clips
//! other than DEV-TEST.
//!
//! For each content of `contents` and each style of `styles` (in that
//! order), the clip `*_{content}_{style}_{id}.bvh` with the lowest id is
//! taken. For each clip and each N it writes `cases/{clip}_N{N}.json`,
//! `cases/{clip}_N{N}_sketch.json`, the same two under `cases-track/`, and
//! `truth/{clip}_N{N}.truth.{npy,json}`, plus an `index.json` per case
//! folder.
//!
//! Where the README is silent (the choices below are this generator's, so
//! its cameras and sketches cannot be those of the shipped files, whose
//! generator and random streams are not published):
//! - Random streams: the crate's [`Rng`] (xoshiro256**), one stream per
//!   clip and N for the camera (azimuth a ~ U[0, 360), then elevation
//!   e ~ U[−5, 20)) and one for the sketch, each seeded from BLAKE3 of
//!   `"{seed}/{clip}/N{N}/camera"` (or `/sketch`). Both camera modes and
//!   both variants of a clip and N share them, as in the shipped files.
//! - Projection: the k-th selected clip (from 0) at the i-th N of `ns` is
//!   orthographic when k + i is even, pinhole otherwise.
//! - `meta.source` is `{folder}/{file}` of the clip's real file (links
//!   resolved), relative to that folder's parent, which `ekonte eval
//!   storyboard --mocap` must then name (`../shared/mocap` for bandai-1).

use super::rng::Rng;
use super::storyboard_gen_camera::Projection;
use super::storyboard_gen_case::{
    build_cases, case_id, panel_starts, truth_ref, CameraMode, CaseDraws, CaseInput, ClipInfo, FPS,
    STROKES,
};
use super::storyboard_gen_json::{to_text, Json};
use super::storyboard_gen_sketch::draw_stroke;
use super::storyboard_gen_truth::{clip_truth, ClipTruth, TRUTH_PARENTS};
use super::storyboard_score::TRUTH_JOINTS;
use crate::diag::{Diagnostic, Diagnostics};
use crate::mocap::labels::labels_from_name;
use std::path::{Path, PathBuf};

/// The benchmark's 8 contents, in its order.
pub const DEFAULT_CONTENTS: [&str; 8] = [
    "walk",
    "walk-left",
    "walk-right",
    "run",
    "bow",
    "bye",
    "byebye",
    "guide",
];

/// The validation styles: three DEV-TRAIN styles.
pub const DEFAULT_STYLES: [&str; 3] = ["sad", "old", "active"];

/// The DEV-TEST styles, which a validation or tuning set must not hold.
pub const DEV_TEST_STYLES: [&str; 3] = ["happy", "tired", "proud"];

/// The panel spacings.
pub const DEFAULT_NS: [usize; 2] = [15, 30];

/// The shipped benchmark's seed (`meta.seed` of its cases).
pub const DEFAULT_SEED: u64 = 20261213;

/// What to generate.
#[derive(Debug, Clone)]
pub struct GenConfig {
    /// Folder of Bandai Namco BVH clips (links are followed).
    pub clips: PathBuf,
    /// Output folder; `cases/`, `cases-track/` and `truth/` are made in it.
    pub out: PathBuf,
    /// Styles, in order.
    pub styles: Vec<String>,
    /// Contents, in order.
    pub contents: Vec<String>,
    /// Panel spacings N.
    pub ns: Vec<usize>,
    /// The seed of every random draw.
    pub seed: u64,
    /// Take each clip's projection, azimuth and elevation from the case of
    /// the same clip and N in this folder's `cases/` (for example the
    /// shipped benchmark) instead of drawing them: with the same clips, the
    /// exact drawings must then come out as that folder's.
    pub cameras_from: Option<PathBuf>,
}

/// What was generated.
#[derive(Debug, Clone, Default)]
pub struct GenSummary {
    /// The clips, in order.
    pub clips: Vec<String>,
    /// The folder the clips' `meta.source` is relative to.
    pub mocap: Option<PathBuf>,
    /// Case files written (both folders).
    pub cases: usize,
    /// Warnings (content × style pairs without a clip).
    pub warnings: Diagnostics,
}

/// A selected clip file.
#[derive(Debug, Clone)]
pub struct SelectedClip {
    /// Its path.
    pub path: PathBuf,
    /// Its labels.
    pub info: ClipInfo,
}

/// The take id of a clip stem `…_{id}`.
fn take_of(stem: &str) -> &str {
    stem.rsplit('_').next().unwrap_or("")
}

/// A clip's path relative to its folder's parent, links resolved:
/// `…/bandai-1/x.bvh` (or a link to it) gives `bandai-1/x.bvh`.
pub fn source_of(path: &Path) -> String {
    let real = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
    let name = |p: Option<&Path>| {
        p.and_then(Path::file_name)
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    format!("{}/{}", name(real.parent()), name(Some(&real)))
}

/// The folder `meta.source` is relative to: the parent of the folder that
/// really holds `path` (links resolved).
pub fn mocap_root(path: &Path) -> Option<PathBuf> {
    let real = path.canonicalize().ok()?;
    Some(real.parent()?.parent()?.to_path_buf())
}

/// The lowest-id clip of each content × style pair in `dir`, with a warning
/// for each pair that has none.
pub fn select_clips(
    dir: &Path,
    contents: &[String],
    styles: &[String],
) -> Result<(Vec<SelectedClip>, Diagnostics), Diagnostic> {
    let entries = std::fs::read_dir(dir).map_err(|e| {
        Diagnostic::error(
            "E0860",
            format!("cannot read the clips folder `{}`: {e}", dir.display()),
        )
    })?;
    let mut files: Vec<(String, PathBuf)> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x.eq_ignore_ascii_case("bvh")) && p.is_file())
        .filter_map(|p| Some((p.file_stem()?.to_str()?.to_string(), p)))
        .collect();
    files.sort();
    let mut out = Vec::new();
    let mut warnings = Vec::new();
    for content in contents {
        for style in styles {
            let best = files
                .iter()
                .filter(|(stem, _)| {
                    let l = labels_from_name(stem);
                    l.content.as_deref() == Some(content) && l.style.as_deref() == Some(style)
                })
                .min_by_key(|(stem, _)| {
                    let take = take_of(stem);
                    (take.len(), take.to_string(), stem.clone())
                });
            match best {
                Some((stem, path)) => out.push(SelectedClip {
                    path: path.clone(),
                    info: ClipInfo {
                        name: stem.clone(),
                        source: source_of(path),
                        content: content.clone(),
                        style: style.clone(),
                        take: take_of(stem).to_string(),
                    },
                }),
                None => warnings.push(Diagnostic::warning(
                    "W0860",
                    format!(
                        "no clip `*_{content}_{style}_{{id}}.bvh` in `{}`",
                        dir.display()
                    ),
                )),
            }
        }
    }
    if out.is_empty() {
        return Err(Diagnostic::error(
            "E0861",
            format!(
                "no clip in `{}` has one of the contents and styles asked for",
                dir.display()
            ),
        )
        .with_help("clip names must read `prefix_{content}_{style}_{id}.bvh` (Bandai Namco)"));
    }
    Ok((out, warnings))
}

/// A generator seeded from `seed` and a label.
fn stream(seed: u64, label: &str) -> Rng {
    let hash = blake3::hash(format!("{seed}/{label}").as_bytes());
    let mut bytes = [0u8; 8];
    bytes.copy_from_slice(&hash.as_bytes()[..8]);
    Rng::new(u64::from_le_bytes(bytes))
}

/// The random draws of clip `clip` at N = `n`.
pub fn case_draws(
    seed: u64,
    clip: &str,
    n: usize,
    panels: usize,
    projection: Projection,
) -> CaseDraws {
    let mut camera = stream(seed, &format!("{clip}/N{n}/camera"));
    let azimuth_deg = camera.uniform(0.0, 360.0);
    let elevation_deg = camera.uniform(-5.0, 20.0);
    let mut sketch = stream(seed, &format!("{clip}/N{n}/sketch"));
    let sketch = (0..panels)
        .map(|_| STROKES.iter().map(|_| draw_stroke(&mut sketch)).collect())
        .collect();
    CaseDraws {
        projection,
        azimuth_deg,
        elevation_deg,
        sketch,
    }
}

/// The projection, azimuth and elevation recorded in a case file.
pub fn camera_of_case(path: &Path) -> Result<(Projection, f64, f64), Diagnostic> {
    let bad = |why: String| {
        Diagnostic::error(
            "E0866",
            format!("cannot take the camera of `{}`: {why}", path.display()),
        )
    };
    let text = std::fs::read_to_string(path).map_err(|e| bad(e.to_string()))?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
    let draw = &v["meta"]["camera_draw"];
    let (Some(a), Some(e)) = (
        draw["azimuth_from_facing_deg"].as_f64(),
        draw["elevation_deg"].as_f64(),
    ) else {
        return Err(bad("no meta.camera_draw".into()));
    };
    let projection = match v["panels"][0]["camera"]["projection"].as_str() {
        Some("orthographic") => Projection::Orthographic,
        Some("pinhole") => Projection::Pinhole,
        _ => return Err(bad("no panel camera projection".into())),
    };
    Ok((projection, a, e))
}

fn write_error(path: &Path, e: impl std::fmt::Display) -> Diagnostic {
    Diagnostic::error("E0863", format!("cannot write `{}`: {e}", path.display()))
}

fn write_text(path: &Path, text: &str) -> Result<(), Diagnostic> {
    std::fs::write(path, text).map_err(|e| write_error(path, e))
}

/// The truth's `.truth.json` for a clip at N.
pub fn truth_json(clip: &str, n: usize, truth: &ClipTruth, starts: &[usize]) -> Json {
    let shape = truth.positions.shape();
    Json::obj(vec![
        ("format", Json::str("ekonte-e2e-truth/1")),
        ("clip", Json::str(clip)),
        (
            "positions",
            Json::str(format!("{}.truth.npy", case_id(clip, n))),
        ),
        ("shape", Json::ints(shape)),
        ("dtype", Json::str("<f8")),
        ("unit", Json::str("m")),
        ("joint_names", Json::strs(&TRUTH_JOINTS)),
        (
            "parents",
            Json::Arr(
                TRUTH_PARENTS
                    .iter()
                    .map(|&p| Json::Int(p as i128))
                    .collect(),
            ),
        ),
        ("panel_frames", Json::ints(starts)),
        ("fps", Json::Num(FPS as f64)),
        ("height_m", Json::Num(truth.height_m)),
    ])
}

struct IndexEntry {
    case: String,
    variant: &'static str,
    clip: String,
    n: usize,
    projection: Projection,
    panels: usize,
    frames: usize,
}

fn index_json(seed: u64, mode: CameraMode, clips: &[String], entries: &[IndexEntry]) -> Json {
    let cases = entries
        .iter()
        .map(|e| {
            Json::obj(vec![
                ("case", Json::str(&e.case)),
                ("variant", Json::str(e.variant)),
                ("clip", Json::str(&e.clip)),
                ("N", Json::int(e.n)),
                ("projection", Json::str(e.projection.name())),
                ("panels", Json::int(e.panels)),
                ("frames", Json::int(e.frames)),
                ("truth", Json::str(truth_ref(&e.clip, e.n))),
            ])
        })
        .collect();
    Json::obj(vec![
        ("format", Json::str(super::storyboard_case::CASE_FORMAT)),
        ("seed", Json::Int(seed as i128)),
        ("camera_mode", Json::str(mode.name())),
        ("clips", Json::strs(clips)),
        ("cases", Json::Arr(cases)),
    ])
}

/// Generates the cases of `config` into its output folder.
pub fn generate(config: &GenConfig) -> Result<GenSummary, Diagnostics> {
    if config.ns.is_empty() || config.ns.contains(&0) {
        return Err(vec![Diagnostic::error(
            "E0862",
            "every N must be at least one frame",
        )]);
    }
    let (selected, warnings) =
        select_clips(&config.clips, &config.contents, &config.styles).map_err(|d| vec![d])?;
    let modes = [CameraMode::Fixed, CameraMode::Track];
    for dir in ["cases", "cases-track", "truth"] {
        let path = config.out.join(dir);
        std::fs::create_dir_all(&path).map_err(|e| vec![write_error(&path, e)])?;
    }
    let mut entries: [Vec<IndexEntry>; 2] = [Vec::new(), Vec::new()];
    let mut summary = GenSummary {
        warnings,
        ..GenSummary::default()
    };
    for (k, sel) in selected.iter().enumerate() {
        let clip = super::storyboard_slerp::read_clip(&sel.path)
            .map_err(|m| vec![Diagnostic::error("E0864", m)])?;
        let truth = clip_truth(&clip).map_err(|m| {
            vec![
                Diagnostic::error("E0864", format!("`{}`: {m}", sel.path.display())).with_help(
                    "the generator reads Bandai Namco clips (joints Hips … Toes_R, centimetres)",
                ),
            ]
        })?;
        let name = &sel.info.name;
        for (i, &n) in config.ns.iter().enumerate() {
            let starts = panel_starts(truth.frames(), n);
            let projection = if (k + i) % 2 == 0 {
                Projection::Orthographic
            } else {
                Projection::Pinhole
            };
            let mut draws = case_draws(config.seed, name, n, starts.len(), projection);
            let id = case_id(name, n);
            if let Some(dir) = &config.cameras_from {
                let (projection, azimuth, elevation) =
                    camera_of_case(&dir.join("cases").join(format!("{id}.json")))
                        .map_err(|d| vec![d])?;
                draws.projection = projection;
                draws.azimuth_deg = azimuth;
                draws.elevation_deg = elevation;
            }
            let projection = draws.projection;
            let npy = config.out.join("truth").join(format!("{id}.truth.npy"));
            ndarray_npy::write_npy(&npy, &truth.positions)
                .map_err(|e| vec![write_error(&npy, e)])?;
            let json = config.out.join("truth").join(format!("{id}.truth.json"));
            write_text(&json, &to_text(&truth_json(name, n, &truth, &starts)))
                .map_err(|d| vec![d])?;
            let input = CaseInput {
                clip: &sel.info,
                truth: &truth,
                n,
                starts: &starts,
                seed: config.seed,
                draws: &draws,
            };
            for (m, mode) in modes.iter().enumerate() {
                let pair = build_cases(&input, *mode);
                let folder = config.out.join(mode.folder());
                for (variant, case, file) in [
                    ("exact", &pair.exact, format!("{id}.json")),
                    ("sketch", &pair.sketch, format!("{id}_sketch.json")),
                ] {
                    write_text(&folder.join(&file), &to_text(case)).map_err(|d| vec![d])?;
                    summary.cases += 1;
                    entries[m].push(IndexEntry {
                        case: file,
                        variant,
                        clip: name.clone(),
                        n,
                        projection,
                        panels: starts.len(),
                        frames: truth.frames(),
                    });
                }
            }
        }
        summary.clips.push(name.clone());
        if summary.mocap.is_none() {
            summary.mocap = mocap_root(&sel.path);
        }
    }
    for (m, mode) in modes.iter().enumerate() {
        let path = config.out.join(mode.folder()).join("index.json");
        let text = to_text(&index_json(config.seed, *mode, &summary.clips, &entries[m]));
        write_text(&path, &text).map_err(|d| vec![d])?;
    }
    Ok(summary)
}
