//! `ekonte eval storyboard-cases`: storyboard benchmark cases generated from
//! any Bandai Namco clips by the protocol of `bench/storyboard-dev`, for the
//! validation split (`benches/storyboard-val/README.md`).

use crate::diag::{self, Diagnostic};
use crate::eval::storyboard_gen::{
    generate, GenConfig, DEFAULT_CONTENTS, DEFAULT_NS, DEFAULT_SEED, DEFAULT_STYLES,
    DEV_TEST_STYLES,
};
use crate::source::SourceMap;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `ekonte eval storyboard-cases`.
#[derive(Debug, clap::Args)]
pub struct StoryboardCasesArgs {
    /// Folder of Bandai Namco BVH clips named `prefix_{content}_{style}_{id}.bvh`
    /// (symbolic links are followed).
    #[arg(long, value_name = "DIR")]
    pub clips: PathBuf,
    /// Output folder: `cases/`, `cases-track/` (each with `index.json`) and
    /// `truth/` are written in it.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Styles, comma-separated; one take (the lowest id) per content × style.
    #[arg(long, value_delimiter = ',', default_values_t = DEFAULT_STYLES.map(String::from))]
    pub styles: Vec<String>,
    /// Contents, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = DEFAULT_CONTENTS.map(String::from))]
    pub contents: Vec<String>,
    /// Panel spacings N (a panel every N frames), comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = DEFAULT_NS.to_vec())]
    pub n: Vec<usize>,
    /// The seed of the camera and sketch draws (default: the shipped
    /// benchmark's `meta.seed`).
    #[arg(long, default_value_t = DEFAULT_SEED)]
    pub seed: u64,
    /// Allow the DEV-TEST styles (happy, tired, proud): only to compare the
    /// generator with the shipped benchmark, never for tuning.
    #[arg(long)]
    pub allow_dev_test: bool,
    /// Take each case's projection, azimuth and elevation from the case of
    /// the same clip and N under DIR/cases/ instead of drawing them (to
    /// check the generator against a shipped case set; sketches are still
    /// drawn from --seed).
    #[arg(long, value_name = "DIR")]
    pub cameras_from: Option<PathBuf>,
}

fn fail(diags: &[Diagnostic]) -> ExitCode {
    let color = std::io::stderr().is_terminal();
    eprint!("{}", diag::render(&SourceMap::default(), diags, color, 100));
    ExitCode::from(2)
}

/// Runs `ekonte eval storyboard-cases`.
pub fn run_storyboard_cases(args: StoryboardCasesArgs) -> ExitCode {
    let test: Vec<&String> = args
        .styles
        .iter()
        .filter(|s| DEV_TEST_STYLES.contains(&s.as_str()))
        .collect();
    if !test.is_empty() && !args.allow_dev_test {
        let d = Diagnostic::error(
            "E0865",
            format!(
                "style `{}` is DEV-TEST: cases for tuning must come from DEV-TRAIN",
                test[0]
            ),
        )
        .with_help(
            "pass --allow-dev-test only to compare the generator with the shipped benchmark",
        );
        return fail(&[d]);
    }
    let config = GenConfig {
        clips: args.clips.clone(),
        out: args.out.clone(),
        styles: args.styles,
        contents: args.contents,
        ns: args.n,
        seed: args.seed,
        cameras_from: args.cameras_from.clone(),
    };
    let summary = match generate(&config) {
        Ok(s) => s,
        Err(d) => return fail(&d),
    };
    if !summary.warnings.is_empty() {
        eprint!(
            "{}",
            diag::render(
                &SourceMap::default(),
                &summary.warnings,
                std::io::stderr().is_terminal(),
                100
            )
        );
    }
    let mocap = summary.mocap.clone().unwrap_or_else(|| PathBuf::from(".."));
    println!(
        "{} clips, {} case files in `{}` (cases/, cases-track/, truth/)",
        summary.clips.len(),
        summary.cases,
        args.out.display()
    );
    println!(
        "score them: ekonte eval storyboard --cases {} --mocap {} --library DIR",
        args.out.display(),
        mocap.display()
    );
    ExitCode::SUCCESS
}
