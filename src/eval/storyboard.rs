//! The storyboard benchmark (`ekonte eval storyboard`, brief "Storyboards,
//! end to end"; protocol in `bench/storyboard-dev/README.md`): every case is
//! written as storyboard text, compiled exactly as `ekonte build` compiles
//! it (check, [`Pipeline::compile`], the BVH emitter, in memory), and the BVH
//! is scored against the clip; beside it, the SLERP-on-true-keys reference.

use super::storyboard_case::{read_case, storyboard_text, Case, TextOptions};
use super::storyboard_score::{
    output_positions, read_truth, score, CaseScore, Truth, HUMANOID_JOINTS,
};
use super::storyboard_slerp::{parse_clip, read_clip, slerp_bvh};
use crate::check::check_text;
use crate::diag::Diagnostic;
use crate::emit;
use crate::pipeline::Pipeline;
use crate::settings::Settings;
use nalgebra::Vector3;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// What `ekonte eval storyboard` runs.
#[derive(Debug, Clone, Default)]
pub struct StoryboardEvalConfig {
    /// A case folder (`cases/`, `cases-track/`) or their parent.
    pub cases: PathBuf,
    /// The storyboards' `library` folder; none: the default library.
    pub library: Option<PathBuf>,
    /// The shared `mocap` folder the SLERP reference reads clips from; none:
    /// `<storyboard-dev>/../../mocap`.
    pub mocap: Option<PathBuf>,
    /// The settings every case is compiled with (the storyboard preset,
    /// or a `--settings` file merged over it).
    pub settings: Settings,
    /// Whether the text gets a `canvas WxH` line.
    pub canvas: bool,
    /// Run at most this many cases (after the filter).
    pub limit: Option<usize>,
    /// Only cases whose name contains this.
    pub filter: Option<String>,
    /// Compile and score ekonte.
    pub ekonte: bool,
    /// Score the SLERP reference.
    pub slerp: bool,
    /// Worker threads for the ekonte compiles (at least 1).
    pub threads: usize,
    /// Whether the feature space goes through the on-disk cache (as build).
    pub cache: bool,
}

/// One case found on disk.
#[derive(Debug, Clone)]
pub struct CaseFile {
    /// The case file.
    pub path: PathBuf,
    /// `fixed` or `track`, from the folder's `index.json`.
    pub camera: String,
}

/// A method's outcome on one case.
#[derive(Debug, Clone, Serialize)]
pub struct MethodResult {
    /// The first error when the case did not compile or score.
    pub failed: Option<String>,
    /// Milliseconds to compile (ekonte only).
    pub compile_ms: Option<f64>,
    /// The lifted key poses' MPJPE against the truth at their panel frames,
    /// each pose's pelvis on the truth's, mm (ekonte only): the lifter's
    /// share of the panel error, before synthesis.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub key_pose_mm: Option<f64>,
    /// The scores, when it did.
    #[serde(flatten)]
    pub score: Option<CaseScore>,
}

/// Everything about one case.
#[derive(Debug, Clone, Serialize)]
pub struct CaseResult {
    /// The case's id.
    pub case: String,
    /// The clip's name.
    pub clip: String,
    /// The clip's content label.
    pub content: String,
    /// `fixed` or `track`.
    pub camera: String,
    /// `exact` or `sketch`.
    pub variant: String,
    /// Frames between panel starts.
    #[serde(rename = "N")]
    pub n: usize,
    /// The storyboard text compiled.
    #[serde(skip)]
    pub text: String,
    /// ekonte's result.
    pub ekonte: Option<MethodResult>,
    /// The SLERP reference's.
    pub slerp: Option<MethodResult>,
}

#[derive(serde::Deserialize)]
struct Index {
    #[serde(default)]
    camera_mode: String,
    cases: Vec<IndexEntry>,
}

#[derive(serde::Deserialize)]
struct IndexEntry {
    case: String,
}

/// The case files under `dir`: its own `index.json`, or those of its
/// `cases/` and `cases-track/` folders, in index order.
pub fn find_cases(dir: &Path) -> Result<Vec<CaseFile>, String> {
    let folders: Vec<PathBuf> = if dir.join("index.json").is_file() {
        vec![dir.to_path_buf()]
    } else {
        ["cases", "cases-track"]
            .iter()
            .map(|f| dir.join(f))
            .filter(|f| f.join("index.json").is_file())
            .collect()
    };
    if folders.is_empty() {
        return Err(format!(
            "`{}` has no index.json, nor cases/ or cases-track/ folders with one",
            dir.display()
        ));
    }
    let mut out = Vec::new();
    for folder in folders {
        let path = folder.join("index.json");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| format!("cannot read `{}`: {e}", path.display()))?;
        let index: Index = serde_json::from_str(&text)
            .map_err(|e| format!("`{}` is not a case index: {e}", path.display()))?;
        let camera = if index.camera_mode.is_empty() {
            let track = folder.file_name().is_some_and(|n| n == "cases-track");
            if track { "track" } else { "fixed" }.to_string()
        } else {
            index.camera_mode
        };
        out.extend(index.cases.into_iter().map(|c| CaseFile {
            path: folder.join(c.case),
            camera: camera.clone(),
        }));
    }
    Ok(out)
}

/// The folder holding `cases/`, `truth/` and `reference.json` for a case
/// file.
pub fn bench_root(case_file: &Path) -> Option<&Path> {
    case_file.parent()?.parent()
}

/// The first error of `diags` (or the first diagnostic), as a message.
fn first_error(diags: &[Diagnostic]) -> String {
    diags
        .iter()
        .find(|d| d.is_error())
        .or(diags.first())
        .map_or_else(
            || "failed without a diagnostic".into(),
            |d| d.message.clone(),
        )
}

/// What one compile of a case gives: the first character's BVH and its key
/// poses.
pub struct CompiledCase {
    /// The first character's BVH text.
    pub bvh: String,
    /// Per key pose of the first character: its frame and the 21 truth
    /// joints' positions (stage metres; `None` where the skeleton lacks one).
    pub keys: Vec<(u64, Vec<Option<Vector3<f64>>>)>,
}

/// Compiles storyboard `text` as if it were the file `path`, exactly as
/// `ekonte build --bvh` does (check, compile, the BVH emitter), and returns
/// the first character's BVH text and key poses; an error is the first
/// diagnostic's message.
pub fn compile_to_bvh(
    pipeline: &mut Pipeline,
    path: &Path,
    text: &str,
) -> Result<CompiledCase, String> {
    let checked = check_text(path, text);
    let mut sources = checked.sources;
    let board = checked.result.map_err(|d| first_error(&d))?.value;
    let compiled = pipeline
        .compile(&board, &mut sources)
        .map_err(|d| first_error(&d))?
        .value;
    let request = emit::Request {
        gltf: None,
        bvh: Some(path.with_extension("bvh")),
        vtt: None,
        gltf_options: Default::default(),
    };
    let files = emit::outputs(&compiled.board, &compiled.animation, &request)?;
    let first = files
        .into_iter()
        .next()
        .ok_or("the storyboard produced no BVH")?;
    let bvh = String::from_utf8(first.bytes).map_err(|e| e.to_string())?;
    let keys = match compiled.board.cast.first() {
        Some(actor) => compiled
            .keys
            .iter()
            .filter(|k| k.character == 0)
            .map(|k| {
                let world = k.positions(&actor.skeleton, actor.height);
                let joints = HUMANOID_JOINTS
                    .iter()
                    .map(|name| actor.skeleton.joint(name).map(|j| world[j]))
                    .collect();
                (k.frame, joints)
            })
            .collect(),
        None => Vec::new(),
    };
    Ok(CompiledCase { bvh, keys })
}

/// The mean distance, mm, between `keys` and the truth at the keys' frames
/// with each pose's pelvis on the truth's (`None` without a scorable key).
fn key_pose_mm(keys: &[(u64, Vec<Option<Vector3<f64>>>)], truth: &Truth) -> Option<f64> {
    let (mut sum, mut n) = (0.0, 0usize);
    for (frame, joints) in keys {
        let Some(t) = truth.positions.get(*frame as usize) else {
            continue;
        };
        let Some(root) = joints[0] else { continue };
        for (j, p) in joints.iter().enumerate() {
            if let Some(p) = p {
                sum += ((p - root) - (t[j] - t[0])).norm();
                n += 1;
            }
        }
    }
    (n > 0).then(|| 1000.0 * sum / n as f64)
}

/// Scores BVH text against a case's truth.
fn score_bvh(text: &str, name: &Path, truth: &super::storyboard_score::Truth) -> MethodResult {
    let scored = parse_clip(text, name)
        .and_then(|clip| output_positions(&clip, truth))
        .map(|(p, mask)| score(&p, &mask, truth));
    match scored {
        Ok(s) => MethodResult {
            failed: None,
            compile_ms: None,
            key_pose_mm: None,
            score: Some(s),
        },
        Err(e) => failure(e),
    }
}

fn failure(message: String) -> MethodResult {
    MethodResult {
        failed: Some(message),
        compile_ms: None,
        key_pose_mm: None,
        score: None,
    }
}

struct Prepared {
    file: CaseFile,
    case: Case,
    text: String,
}

/// Runs the benchmark: every selected case, in index order.
pub fn run(config: &StoryboardEvalConfig) -> Result<Vec<CaseResult>, String> {
    let mut files = find_cases(&config.cases)?;
    if let Some(f) = &config.filter {
        files.retain(|c| c.path.to_string_lossy().contains(f.as_str()));
    }
    if let Some(n) = config.limit {
        files.truncate(n);
    }
    let library = match &config.library {
        Some(l) => Some(
            std::fs::canonicalize(l)
                .map_err(|e| format!("cannot read the library `{}`: {e}", l.display()))?,
        ),
        None => None,
    };
    let options = TextOptions {
        library,
        canvas: config.canvas,
    };
    let prepared: Vec<Prepared> = files
        .into_iter()
        .map(|file| {
            let case = read_case(&file.path)?;
            let text = storyboard_text(&case, &options);
            Ok(Prepared { file, case, text })
        })
        .collect::<Result<_, String>>()?;
    let ekonte: Vec<Option<MethodResult>> = if config.ekonte {
        run_ekonte(&prepared, config)
    } else {
        vec![None; prepared.len()]
    };
    let results = prepared
        .into_iter()
        .zip(ekonte)
        .map(|(p, ekonte)| {
            let slerp = config.slerp.then(|| run_slerp(&p, config));
            CaseResult {
                case: p.case.id.clone(),
                clip: p.case.meta.clip.clone(),
                content: p.case.meta.content.clone(),
                camera: p.file.camera.clone(),
                variant: p.case.variant.clone(),
                n: p.case.meta.n,
                text: p.text,
                ekonte,
                slerp,
            }
        })
        .collect();
    Ok(results)
}

fn truth_path(p: &Prepared) -> PathBuf {
    p.file
        .path
        .parent()
        .unwrap_or(Path::new("."))
        .join(&p.case.meta.truth)
}

/// Compiles and scores one case on `pipeline`.
fn ekonte_case(pipeline: &mut Pipeline, p: &Prepared) -> MethodResult {
    let truth = match read_truth(&truth_path(p)) {
        Ok(t) => t,
        Err(e) => return failure(e),
    };
    let name = p.file.path.with_extension("ekonte");
    let start = Instant::now();
    let compiled = compile_to_bvh(pipeline, &name, &p.text);
    let ms = start.elapsed().as_secs_f64() * 1000.0;
    let mut result = match compiled {
        Ok(case) => {
            let mut result = score_bvh(&case.bvh, &name.with_extension("bvh"), &truth);
            result.key_pose_mm = key_pose_mm(&case.keys, &truth);
            result
        }
        Err(e) => failure(e),
    };
    result.compile_ms = Some(ms);
    result
}

/// The ekonte results of every case: a first compile (not kept) loads the
/// library and fits its feature space once, then the cases are shared out
/// to `config.threads` workers, each with a copy of the warmed pipeline.
fn run_ekonte(prepared: &[Prepared], config: &StoryboardEvalConfig) -> Vec<Option<MethodResult>> {
    let cache = if config.cache {
        crate::synth::library::default_cache()
    } else {
        None
    };
    let mut pipeline = Pipeline::with_settings(cache, config.settings);
    if let Some(first) = prepared.first() {
        let _ = ekonte_case(&mut pipeline, first);
    }
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<MethodResult>>> = Mutex::new(vec![None; prepared.len()]);
    std::thread::scope(|s| {
        for _ in 0..config.threads.max(1) {
            let mut pipeline = pipeline.clone();
            let (next, results) = (&next, &results);
            s.spawn(move || loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(p) = prepared.get(i) else { break };
                let r = ekonte_case(&mut pipeline, p);
                if let Ok(mut all) = results.lock() {
                    all[i] = Some(r);
                }
            });
        }
    });
    results.into_inner().unwrap_or_default()
}

/// The SLERP reference on one case.
fn run_slerp(p: &Prepared, config: &StoryboardEvalConfig) -> MethodResult {
    let truth = match read_truth(&truth_path(p)) {
        Ok(t) => t,
        Err(e) => return failure(e),
    };
    let mocap = config
        .mocap
        .clone()
        .or_else(|| bench_root(&p.file.path).map(|r| r.join("..").join("..").join("mocap")));
    let Some(mocap) = mocap else {
        return failure("no mocap folder for the SLERP reference".into());
    };
    let source = match read_clip(&mocap.join(&p.case.meta.source)) {
        Ok(c) => c,
        Err(e) => return failure(e),
    };
    if truth.panel_frames.is_empty() {
        return failure("the truth has no panel frames".into());
    }
    let text = slerp_bvh(&source, &truth.panel_frames, truth.positions.len());
    score_bvh(&text, Path::new("slerp.bvh"), &truth)
}
