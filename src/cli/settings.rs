//! `ekonte settings`: the settings tree of a preset, every leaf with its
//! value, unit and provenance (golden in `tests/settings/`).

use crate::settings::{over_preset, render, Preset, Settings};
use std::path::Path;
use std::process::ExitCode;

/// `preset` with the partial settings tree of `file` merged over it, for an
/// eval command's `--settings`; a bad file is reported on stderr (code,
/// message, help) and becomes exit code 2.
pub(crate) fn preset_with_file(
    preset: Settings,
    file: Option<&Path>,
) -> Result<Settings, ExitCode> {
    over_preset(preset, file).map_err(|d| {
        let help = d.help.map(|h| format!("\n  help: {h}")).unwrap_or_default();
        stderrln!("error[{}]: {}{help}", d.code, d.message);
        ExitCode::from(2)
    })
}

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
