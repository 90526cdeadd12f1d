//! `ekonte eval`: the benchmarks of the brief's "Evaluation" section.

use crate::eval::lift::{run as run_lift, LiftEvalConfig};
use crate::eval::lift_data::Split;
use crate::lift::{LiftOptions, PriorOptions};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `ekonte eval`.
#[derive(Debug, clap::Args)]
pub struct EvalArgs {
    #[command(subcommand)]
    pub bench: EvalCommand,
}

/// The benchmarks.
#[derive(Debug, clap::Subcommand)]
pub enum EvalCommand {
    /// Lifting 2D figures to 3D poses: frames 0, 10, 20, … of every test
    /// clip, four random views each, orthographic and pinhole cameras,
    /// noise 0, 2 and 5 % of the figure's height, exact and stdlib bone
    /// lengths; ekonte against FLAT, GREEDY, ORACLE and GT-DEPTH.
    ///
    /// The DEV split of the Bandai Namco data keeps train and test clips in
    /// one folder: `ekonte eval lift --library ../shared/mocap/bandai-1
    /// --test ../shared/mocap/bandai-1 --split dev`.
    Lift(LiftArgs),
}

/// Arguments of `ekonte eval lift`.
#[derive(Debug, clap::Args)]
pub struct LiftArgs {
    /// Folder of BVH clips the pose prior is built from.
    #[arg(long)]
    pub library: PathBuf,
    /// Folder of BVH test clips.
    #[arg(long)]
    pub test: PathBuf,
    /// Which clips each side takes: `all` uses every clip of each folder;
    /// `dev` tests the clips in the styles happy, tired and proud and builds
    /// the prior from all other clips (DEV-TEST and DEV-TRAIN).
    #[arg(long, value_enum, default_value_t)]
    pub split: Split,
    /// Seed of the generator that draws the views and the noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Run only the baselines (no library is read).
    #[arg(long)]
    pub baselines_only: bool,
    /// Score only every n-th test pose (quick runs; 1 scores all).
    #[arg(long, default_value_t = 1)]
    pub every: usize,
    /// Also write the results as JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Runs `ekonte eval`.
pub fn run(args: EvalArgs) -> ExitCode {
    match args.bench {
        EvalCommand::Lift(args) => lift(args),
    }
}

fn lift(args: LiftArgs) -> ExitCode {
    let config = LiftEvalConfig {
        library: args.library,
        test: args.test,
        split: args.split,
        seed: args.seed,
        ekonte: !args.baselines_only,
        prior: PriorOptions::default(),
        options: LiftOptions::default(),
        every: args.every,
    };
    let report = match run_lift(&config) {
        Ok(r) => r,
        Err(diagnostics) => {
            for d in diagnostics {
                eprintln!("error[{}]: {}", d.code, d.message);
            }
            return ExitCode::from(2);
        }
    };
    print!("{}", report.table());
    if let Some(path) = args.json {
        let text = match serde_json::to_string_pretty(&report) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("error: cannot encode the results: {e}");
                return ExitCode::from(2);
            }
        };
        if let Err(e) = std::fs::write(&path, text + "\n") {
            eprintln!("error: cannot write `{}`: {e}", path.display());
            return ExitCode::from(2);
        }
    }
    ExitCode::SUCCESS
}
