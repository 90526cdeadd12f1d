//! `ekonte ica`: fit a feature space on a raw T×n matrix.

use std::process::ExitCode;

/// Arguments of `ekonte ica`.
#[derive(Debug, clap::Args)]
pub struct IcaArgs {}

/// Runs `ekonte ica`.
pub fn run(_args: IcaArgs) -> ExitCode {
    ExitCode::from(2)
}
