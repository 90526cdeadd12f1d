//! `ekonte eval framing`: builds storyboards as `ekonte build` does and
//! measures whether each framed panel keeps its subjects in the picture
//! with the shot's headroom (issue 14; see [`crate::eval::framing`]).

use super::compile::{fail, report};
use super::Format;
use crate::check::{check_file, check_text, Checked};
use crate::eval::framing::{measure, PanelFraming, PASS_SHARE};
use crate::eval::framing_suite::suite;
use crate::pipeline::Pipeline;
use crate::synth::library::default_cache;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `ekonte eval framing`.
#[derive(Debug, clap::Args)]
pub struct FramingArgs {
    /// Storyboards to build and measure.
    #[arg(value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Also build and measure the generated suite (walking and running
    /// under every shot size and angle, two characters in dialogue, the
    /// follow modes).
    #[arg(long)]
    pub suite: bool,
    /// Only the suite cases whose name contains STR.
    #[arg(long, value_name = "STR")]
    pub filter: Option<String>,
    /// Also print every panel.
    #[arg(long)]
    pub panels: bool,
    /// Also write every number as JSON to this file.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Compile without the on-disk feature-space cache.
    #[arg(long)]
    pub no_cache: bool,
}

/// One storyboard's framed panels.
struct Measured {
    name: String,
    panels: Vec<PanelFraming>,
}

/// Runs `ekonte eval framing`: exit code 1 when a storyboard does not
/// build or a panel fails, 2 on usage or I/O problems.
pub fn run_framing(args: FramingArgs) -> ExitCode {
    if args.files.is_empty() && !args.suite {
        return fail("give storyboard files, or `--suite` for the generated ones");
    }
    let cache = if args.no_cache { None } else { default_cache() };
    let mut pipeline = Pipeline::new(cache);
    let mut measured = Vec::new();
    let mut failed = false;
    let mut build = |name: String, checked: Checked, measured: &mut Vec<Measured>| {
        let Checked {
            mut sources,
            result,
            ..
        } = checked;
        let board = match result {
            Ok(w) => w.value,
            Err(d) => {
                report(&sources, &d, Format::Human);
                return false;
            }
        };
        match pipeline.compile(&board, &mut sources) {
            Ok(w) => {
                let panels = measure(&w.value.board, &w.value.animation);
                measured.push(Measured { name, panels });
                true
            }
            Err(d) => {
                report(&sources, &d, Format::Human);
                false
            }
        }
    };
    for path in &args.files {
        if !path.is_file() {
            return fail(format!("cannot read `{}`", path.display()));
        }
        failed |= !build(path.display().to_string(), check_file(path), &mut measured);
    }
    if args.suite {
        for case in suite().into_iter().filter(|c| {
            args.filter
                .as_ref()
                .is_none_or(|f| c.name.contains(f.as_str()))
        }) {
            let path = Path::new("suite").join(format!("{}.ekonte", case.name));
            failed |= !build(
                case.name.clone(),
                check_text(&path, &case.text),
                &mut measured,
            );
        }
    }
    print!("{}", table(&measured));
    if args.panels {
        print!("{}", panel_lines(&measured));
    }
    if let Some(path) = &args.json {
        let doc = serde_json::json!({
            "format": "ekonte-framing/1",
            "pass_share": PASS_SHARE,
            "storyboards": measured.iter().map(|m| serde_json::json!({
                "name": m.name,
                "panels": m.panels.iter().map(|p| serde_json::json!({
                    "panel": p.panel, "shot": p.shot, "subjects": p.subjects,
                    "frames": p.frames, "inside": p.inside, "in_band": p.in_band,
                    "headroom": p.headroom, "band": p.band, "follow": p.follow,
                    "front_frames": p.front_frames, "facing": p.facing,
                    "passes": p.passes(),
                })).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
        });
        let text = serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n";
        if let Err(e) = crate::disk::write_file(path, text.as_bytes()) {
            return fail(format!("cannot write `{}`: {e}", path.display()));
        }
    }
    let all_pass = measured.iter().flat_map(|m| &m.panels).all(|p| p.passes());
    if failed || !all_pass {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

/// One line per storyboard and the totals.
fn table(measured: &[Measured]) -> String {
    let mut out = String::from(
        "| storyboard | framed panels | passing | frames | landmarks inside | headroom in band | seen from the front |\n|---|---|---|---|---|---|---|\n",
    );
    let line = |name: &str, panels: &[&PanelFraming]| {
        let frames: usize = panels.iter().map(|p| p.frames).sum();
        let inside: usize = panels.iter().map(|p| p.inside).sum();
        let band: usize = panels.iter().map(|p| p.in_band).sum();
        let front: usize = panels.iter().map(|p| p.front_frames).sum();
        let facing: usize = panels.iter().map(|p| p.facing).sum();
        let pct = |n: usize, of: usize| {
            if of == 0 {
                "-".to_string()
            } else {
                format!("{:.2} %", 100.0 * n as f64 / of as f64)
            }
        };
        format!(
            "| {name} | {} | {} | {frames} | {} | {} | {} |\n",
            panels.len(),
            panels.iter().filter(|p| p.passes()).count(),
            pct(inside, frames),
            pct(band, frames),
            pct(facing, front)
        )
    };
    for m in measured {
        out += &line(&m.name, &m.panels.iter().collect::<Vec<_>>());
    }
    let all: Vec<&PanelFraming> = measured.iter().flat_map(|m| &m.panels).collect();
    out += &line("**all**", &all);
    out
}

/// One line per framed panel.
fn panel_lines(measured: &[Measured]) -> String {
    let mut out = String::from("\nper panel:\n");
    for m in measured {
        for p in &m.panels {
            out += &format!(
                "{} | \"{}\" {} on {} {:?} | {} frames | inside {:.1} % | headroom {:.3}..{:.3} (band {:.2}..{:.2}) in band {:.1} % | from the front {:.1} % of {} | {}\n",
                m.name,
                p.panel,
                p.shot,
                p.subjects.join(", "),
                p.follow,
                p.frames,
                100.0 * p.inside_share(),
                p.headroom[0],
                p.headroom[1],
                p.band[0],
                p.band[1],
                100.0 * p.band_share(),
                100.0 * p.facing_share(),
                p.front_frames,
                if p.passes() { "ok" } else { "FAILS" }
            );
        }
    }
    out
}
