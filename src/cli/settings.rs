//! `ekonte settings`: the settings tree of a preset, every leaf with its
//! value, unit and provenance (golden in `tests/settings/`).

use crate::settings::{render, Preset};
use std::process::ExitCode;

/// Arguments of `ekonte settings`.
#[derive(Debug, clap::Args)]
pub struct SettingsArgs {
    /// Which preset: `storyboard` (what `build` uses) or `benchmark` (what
    /// `eval lift` and `eval inbetween` use).
    #[arg(long, value_enum, default_value_t)]
    pub preset: Preset,
    /// Print JSON (the tree, and every leaf with its unit and provenance)
    /// instead of one line per leaf.
    #[arg(long)]
    pub json: bool,
}

/// Runs `ekonte settings`.
pub fn run(args: SettingsArgs) -> ExitCode {
    let settings = args.preset.settings();
    if args.json {
        let value = render::json(args.preset.name(), &settings);
        match serde_json::to_string_pretty(&value) {
            Ok(text) => println!("{text}"),
            Err(e) => {
                eprintln!("error: cannot encode the settings: {e}");
                return ExitCode::from(2);
            }
        }
    } else {
        print!("{}", render::text(args.preset.name(), &settings));
    }
    ExitCode::SUCCESS
}
