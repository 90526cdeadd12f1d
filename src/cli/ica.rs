//! `ekonte ica`: fit a feature space on a raw T×n matrix in a `.npy` file.

use crate::diag::{self, Diagnostic};
use crate::ica::npy::{self, NpyError};
use crate::ica::{ComponentRule, FeatureSpace, IcaSettings};
use crate::source::SourceMap;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `ekonte ica`.
#[derive(Debug, clap::Args)]
pub struct IcaArgs {
    /// The T×n float64 matrix of posture vectors, one frame per row.
    #[arg(long, value_name = "FILE")]
    pub npy: PathBuf,
    /// Keep the fewest components reaching this cumulative contribution (0 < F ≤ 1) [default: 0.9].
    #[arg(long, value_name = "F", conflicts_with = "components")]
    pub variance: Option<f64>,
    /// Keep exactly M components.
    #[arg(long, value_name = "M")]
    pub components: Option<usize>,
    /// Write the T×m sources to this `.npy` file.
    #[arg(long, value_name = "OUT")]
    pub sources_npy: Option<PathBuf>,
    /// Seed of the initial unmixing matrix.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Most FastICA iterations.
    #[arg(long, default_value_t = 400)]
    pub max_iter: usize,
    /// FastICA convergence tolerance.
    #[arg(long, default_value_t = 1e-4)]
    pub tol: f64,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `ekonte ica`: exit 0 on success (warnings allowed), 1 when the
/// matrix is unusable, 2 on usage or I/O problems.
pub fn run(args: IcaArgs) -> ExitCode {
    let components = match (args.variance, args.components) {
        (_, Some(m)) => ComponentRule::Fixed(m),
        (Some(f), None) => ComponentRule::Variance(f),
        (None, None) => IcaSettings::default().components,
    };
    let settings = IcaSettings {
        components,
        seed: args.seed,
        max_iter: args.max_iter,
        tol: args.tol,
        ..IcaSettings::default()
    };
    if let Err(d) = settings.validate() {
        return report(&[d], 2);
    }
    let data = match npy::read_matrix(&args.npy) {
        Ok(data) => data,
        Err(NpyError::Io(d)) => return report(&[d], 2),
        Err(NpyError::Format(d)) => return report(&[d], 1),
    };
    // Timed like a library fit: the space and the sources of its own frames.
    let start = Instant::now();
    let (fitted, sources) = match FeatureSpace::fit_with_sources(data.view(), &settings) {
        Ok(fitted) => fitted,
        Err(diags) => return report(&diags, 1),
    };
    let space = fitted.value;
    let seconds = start.elapsed().as_secs_f64();
    if !fitted.warnings.is_empty() {
        stderr!("{}", render(&fitted.warnings));
    }
    if let Some(out) = &args.sources_npy {
        if let Err(d) = npy::write_matrix(out, sources.view()) {
            return report(&[d], 2);
        }
    }
    if args.json {
        let summary = serde_json::json!({
            "frames": space.frames(),
            "params": space.params(),
            "components": space.components(),
            "iterations": space.iterations(),
            "converged": space.converged(),
            "contribution": space.contribution(),
            "seconds_fit": seconds,
        });
        stdoutln!("{summary}");
    } else {
        stdoutln!("frames      {}", space.frames());
        stdoutln!("params      {}", space.params());
        stdoutln!(
            "components  {} ({:.1} % of the variance)",
            space.components(),
            100.0 * space.contribution()
        );
        let state = if space.converged() {
            "converged"
        } else {
            "not converged"
        };
        stdoutln!("iterations  {} ({state})", space.iterations());
        stdoutln!("fit         {seconds:.3} s");
    }
    ExitCode::SUCCESS
}

fn render(diags: &[Diagnostic]) -> String {
    diag::render(
        &SourceMap::new(),
        diags,
        std::io::stderr().is_terminal(),
        100,
    )
}

fn report(diags: &[Diagnostic], code: u8) -> ExitCode {
    stderr!("{}", render(diags));
    ExitCode::from(code)
}
