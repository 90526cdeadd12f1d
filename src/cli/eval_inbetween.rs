//! `ekonte eval inbetween`: the in-betweening benchmark (brief, "Evaluation").

use crate::diag::{self, Diagnostic};
use crate::eval::inbetween::{self, Method, NamedClip, DEFAULT_GAPS};
use crate::eval::inbetween_retarget::{onto_humanoid, same_skeleton};
use crate::source::SourceMap;
use crate::synth::baseline::{self, Baseline};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `ekonte eval inbetween`.
#[derive(Debug, clap::Args)]
pub struct InbetweenArgs {
    /// Folder of training clips (the ekonte library and the L2P scale).
    #[arg(long, value_name = "DIR", required_unless_present = "split")]
    pub train: Option<PathBuf>,
    /// Folder of test clips.
    #[arg(long, value_name = "DIR", required_unless_present = "split")]
    pub test: Option<PathBuf>,
    /// A named split of one folder instead of separate --train/--test
    /// folders: `dev` splits the Bandai Namco folder (given by --data, or
    /// --train or --test) into DEV-TEST = its happy, tired and proud clips
    /// and DEV-TRAIN = all others.
    #[arg(long, value_name = "NAME", value_parser = ["dev"])]
    pub split: Option<String>,
    /// The folder a named split is taken from.
    #[arg(long, value_name = "DIR")]
    pub data: Option<PathBuf>,
    /// Gaps N (frames generated between two keys), comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = DEFAULT_GAPS.to_vec())]
    pub gaps: Vec<usize>,
    /// Only the baselines (skip the ekonte method).
    #[arg(long)]
    pub baselines_only: bool,
    /// Also write the numbers as JSON to this file.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// A JSON settings tree (partial; `ekonte settings --json` shows the
    /// whole) merged over the benchmark preset; its `synth.inbetween` part
    /// is applied.
    #[arg(long, value_name = "FILE.json")]
    pub settings: Option<PathBuf>,
}

fn fail(sources: &SourceMap, diags: &[Diagnostic], code: u8) -> ExitCode {
    let color = std::io::stderr().is_terminal();
    stderr!("{}", diag::render(sources, diags, color, 100));
    ExitCode::from(code)
}

/// Runs `ekonte eval inbetween`.
pub fn run_inbetween(args: InbetweenArgs) -> ExitCode {
    let mut sources = SourceMap::default();
    let settings = match crate::settings::over_preset(
        crate::settings::Settings::benchmark(),
        args.settings.as_deref(),
    ) {
        Ok(s) => s,
        Err(d) => return fail(&sources, &[d], 2),
    };
    let split_dir = args
        .data
        .as_ref()
        .or(args.train.as_ref())
        .or(args.test.as_ref());
    let (train, test) = match (&args.split, split_dir, &args.train, &args.test) {
        (Some(_), Some(dir), _, _) => match inbetween::dev_split(dir) {
            Ok(split) => split,
            Err(d) => return fail(&sources, &[d], 2),
        },
        (_, _, Some(train), Some(test)) => {
            match (inbetween::bvh_files(train), inbetween::bvh_files(test)) {
                (Ok(a), Ok(b)) => (a, b),
                (Err(d), _) | (_, Err(d)) => return fail(&sources, &[d], 2),
            }
        }
        _ => {
            let d = Diagnostic::error(
                "E0842",
                "give --train and --test, or --split dev --data DIR",
            );
            return fail(&sources, &[d], 2);
        }
    };
    if args.gaps.is_empty() || args.gaps.contains(&0) {
        let d = Diagnostic::error("E0843", "every gap must be at least one frame");
        return fail(&sources, &[d], 2);
    }
    let read = |paths: &[PathBuf], sources: &mut SourceMap| inbetween::read_clips(paths, sources);
    let train: Vec<NamedClip> = match read(&train, &mut sources) {
        Ok(c) => c,
        Err(d) => return fail(&sources, &d, 1),
    };
    let test: Vec<NamedClip> = match read(&test, &mut sources) {
        Ok(c) => c,
        Err(d) => return fail(&sources, &d, 1),
    };
    // Training and test clips of two skeletons (the default library against
    // a mocap set): both onto the humanoid, scored there.
    let (train, test) = match (train.first(), test.first()) {
        (Some(a), Some(b)) if !same_skeleton(a, b) => {
            match (onto_humanoid(&train), onto_humanoid(&test)) {
                (Ok(a), Ok(b)) => {
                    stderr!(
                        "the training and test clips have different skeletons: both retargeted onto the humanoid\n"
                    );
                    (a, b)
                }
                (Err(d), _) | (_, Err(d)) => return fail(&sources, &d, 1),
            }
        }
        _ => (train, test),
    };
    let ekonte = if args.baselines_only {
        None
    } else {
        match crate::eval::clip_adapter::ClipInbetweener::train(&train) {
            Ok(mut m) => {
                m.options = settings.synth.inbetween;
                Some(m)
            }
            Err(d) => return fail(&sources, &d, 1),
        }
    };
    let mut methods: Vec<(&str, Method<'_>)> = Vec::new();
    if let Some(e) = &ekonte {
        methods.push(("ekonte", Box::new(move |c, k| e.fill(c, k))));
    }
    for (name, b) in [
        ("interp", Baseline::Interp),
        ("spline", Baseline::Spline),
        ("zerov", Baseline::ZeroV),
    ] {
        methods.push((name, Box::new(move |c, k| baseline::inbetween(c, k, b))));
    }
    let report = match inbetween::evaluate(&train, &test, &args.gaps, &methods) {
        Ok(r) => r,
        Err(d) => return fail(&sources, &[d], 1),
    };
    stdout!("{}", inbetween::table(&report));
    let frames: usize = test.iter().map(|c| c.clip.frames()).sum();
    stdoutln!(
        "\n{} test clips, {frames} frames; seconds generating per method:",
        test.len()
    );
    for (name, s) in &report.seconds {
        stdoutln!("  {name}: {s:.2} s");
    }
    if let Some(path) = &args.json {
        let mut value = match serde_json::to_value(&report) {
            Ok(v) => v,
            Err(e) => return fail(&sources, &[Diagnostic::error("E0844", e.to_string())], 2),
        };
        value["settings"] = serde_json::json!({"synth": {"inbetween": settings.synth.inbetween}});
        let text = match serde_json::to_string_pretty(&value) {
            Ok(t) => t,
            Err(e) => return fail(&sources, &[Diagnostic::error("E0844", e.to_string())], 2),
        };
        if let Err(e) =
            crate::disk::write_with(path, |w| std::io::Write::write_all(w, text.as_bytes()))
        {
            let d = Diagnostic::error("E0844", format!("cannot write `{}`: {e}", path.display()));
            return fail(&sources, &[d], 2);
        }
    }
    ExitCode::SUCCESS
}
