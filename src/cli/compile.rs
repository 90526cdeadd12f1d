//! `check`, `build` and `fmt`.
use super::{BuildArgs, CheckArgs, FmtArgs};
use std::process::ExitCode;

pub fn check(_a: CheckArgs) -> ExitCode {
    ExitCode::from(2)
}
pub fn build(_a: BuildArgs) -> ExitCode {
    ExitCode::from(2)
}
pub fn fmt(_a: FmtArgs) -> ExitCode {
    ExitCode::from(2)
}
