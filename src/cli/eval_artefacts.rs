//! `ekonte eval artefacts`: builds storyboards as `ekonte build` does and
//! measures what a viewer sees at once (issue 13; see
//! [`crate::eval::artefacts`]).

use super::compile::{fail, report};
use super::Format;
use crate::check::{check_file, check_text};
use crate::eval::artefacts_build::{ArtefactBench, Measured};
use crate::eval::artefacts_report::table;
use crate::eval::artefacts_suite::suite;
use crate::pipeline::Pipeline;
use crate::synth::library::default_cache;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `ekonte eval artefacts`.
#[derive(Debug, clap::Args)]
pub struct ArtefactsArgs {
    /// Storyboards to build and measure.
    #[arg(value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Also build and measure the generated suite (every verb in short,
    /// normal and long panels, walk then stop, stand then walk, turns, two
    /// characters in dialogue).
    #[arg(long)]
    pub suite: bool,
    /// Only the suite cases whose name contains STR.
    #[arg(long, value_name = "STR")]
    pub filter: Option<String>,
    /// Build every storyboard with this motion library folder instead of
    /// its own `library`.
    #[arg(long, value_name = "DIR")]
    pub library: Option<PathBuf>,
    /// Also print every character and panel.
    #[arg(long)]
    pub panels: bool,
    /// Write the suite's storyboards to DIR/{case}.ekonte.
    #[arg(long, value_name = "DIR")]
    pub dump: Option<PathBuf>,
    /// Also write every number as JSON to this file.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Compile without the on-disk feature-space cache.
    #[arg(long)]
    pub no_cache: bool,
    /// A JSON settings tree (partial; `ekonte settings --json` shows the
    /// whole) merged over the storyboard preset for every build.
    #[arg(long, value_name = "FILE.json")]
    pub settings: Option<PathBuf>,
}

/// Runs `ekonte eval artefacts`: exit code 1 when a storyboard does not
/// build, 2 on usage or I/O problems.
pub fn run_artefacts(args: ArtefactsArgs) -> ExitCode {
    if args.files.is_empty() && !args.suite {
        return fail("give storyboard files, or `--suite` for the generated ones");
    }
    if let Some(dir) = &args.library {
        if !dir.is_dir() {
            return fail(format!("the library `{}` is not a folder", dir.display()));
        }
    }
    let settings = match super::settings::preset_with_file(
        crate::settings::Settings::storyboard(),
        args.settings.as_deref(),
    ) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let cache = if args.no_cache { None } else { default_cache() };
    let pipeline = Pipeline::with_settings(cache, settings);
    let mut bench = ArtefactBench::new(pipeline, args.library.clone());
    let mut measured: Vec<Measured> = Vec::new();
    let mut failed = false;
    for path in &args.files {
        if !path.is_file() {
            return fail(format!("cannot read `{}`", path.display()));
        }
        let name = path.display().to_string();
        match bench.measure(&name, check_file(path)) {
            Ok(m) => measured.push(m),
            Err((sources, diags)) => {
                report(&sources, &diags, Format::Human);
                failed = true;
            }
        }
    }
    if args.suite {
        let cases: Vec<_> = suite()
            .into_iter()
            .filter(|c| {
                args.filter
                    .as_ref()
                    .is_none_or(|f| c.name.contains(f.as_str()))
            })
            .collect();
        if let Some(dir) = &args.dump {
            if let Err(e) = dump(dir, &cases) {
                return fail(e);
            }
        }
        for case in cases {
            let path = Path::new("suite").join(format!("{}.ekonte", case.name));
            match bench.measure(&case.name, check_text(&path, &case.text)) {
                Ok(m) => measured.push(m),
                Err((sources, diags)) => {
                    report(&sources, &diags, Format::Human);
                    failed = true;
                }
            }
        }
    }
    let summaries: Vec<_> = measured.iter().map(|m| m.summary.clone()).collect();
    print!("{}", table(&summaries));
    if args.panels {
        print!("{}", panel_lines(&measured));
    }
    if let Some(path) = &args.json {
        let doc = serde_json::json!({
            "format": "ekonte-artefacts/1",
            "library": args.library,
            "settings_file": args.settings,
            "references": bench.references(),
            "storyboards": measured.iter().map(|m| serde_json::json!({
                "summary": m.summary,
                "panels": m.panels,
            })).collect::<Vec<_>>(),
        });
        let text = serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n";
        if let Err(e) = crate::disk::write_file(path, text.as_bytes()) {
            return fail(format!("cannot write `{}`: {e}", path.display()));
        }
    }
    if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

/// Writes each case's storyboard to `dir`.
fn dump(dir: &Path, cases: &[crate::eval::artefacts_suite::SuiteCase]) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
    for c in cases {
        let path = dir.join(format!("{}.ekonte", c.name));
        std::fs::write(&path, &c.text)
            .map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
    }
    Ok(())
}

/// One line per character and panel.
fn panel_lines(measured: &[Measured]) -> String {
    let mut out = String::from("\nper character and panel:\n");
    for m in measured {
        for p in &m.panels {
            let slides: Vec<String> = p
                .plants
                .iter()
                .map(|pl| format!("{:.1}", pl.slide_cm))
                .collect();
            out += &format!(
                "{} | {} \"{}\" {:.2}-{:.2} s | hyper {} ({:.1}°) | limits {} | slides [{}] cm | pops {} | drift {} | floor {:.1} cm | {}\n",
                m.summary.name,
                p.character,
                p.panel,
                p.start,
                p.end,
                p.hyperextension.frames,
                p.hyperextension.worst_deg,
                p.limits.frames,
                slides.join(" "),
                p.pops.len(),
                p.drift_cm.map_or("-".to_string(), |d| format!("{d:.1} cm")),
                p.penetration_cm,
                p.verbs
                    .iter()
                    .map(|v| format!("{} {:.1} {}", v.verb, v.measured, if v.visible { "ok" } else { "NOT VISIBLE" }))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
    }
    out
}
