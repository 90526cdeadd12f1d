//! `ekonte eval storyboard`: the end-to-end storyboard benchmark (brief,
//! "Storyboards, end to end"; `bench/storyboard-dev/README.md`).

use crate::eval::storyboard::{bench_root, find_cases, run, StoryboardEvalConfig};
use crate::eval::storyboard_report::{check_slerp, close, groups, slerp_mean_rows, table};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `ekonte eval storyboard`.
#[derive(Debug, clap::Args)]
pub struct StoryboardArgs {
    /// A case folder (`cases/` or `cases-track/` of `storyboard-dev`), or
    /// `storyboard-dev` itself to run both.
    #[arg(long, value_name = "DIR")]
    pub cases: PathBuf,
    /// The motion library folder written in every storyboard's `library`
    /// line (default: none, the stdlib's default library).
    #[arg(long, value_name = "DIR")]
    pub library: Option<PathBuf>,
    /// The shared mocap folder the SLERP reference reads the clips from
    /// (default: `<storyboard-dev>/../../mocap`).
    #[arg(long, value_name = "DIR")]
    pub mocap: Option<PathBuf>,
    /// Also write every case's and group's numbers, both methods, as JSON.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// A JSON settings tree (partial; `ekonte settings --json` shows the
    /// whole) merged over the storyboard preset, applied to every compile
    /// and recorded in the JSON results.
    #[arg(long, value_name = "FILE.json")]
    pub settings: Option<PathBuf>,
    /// Run at most N cases (after --filter).
    #[arg(long, value_name = "N")]
    pub limit: Option<usize>,
    /// Only the cases whose file path contains STR.
    #[arg(long, value_name = "STR")]
    pub filter: Option<String>,
    /// Write each case's storyboard text to DIR/{case}.ekonte.
    #[arg(long, value_name = "DIR")]
    pub dump: Option<PathBuf>,
    /// Do not write the `canvas WxH` line at the top of the storyboards.
    #[arg(long)]
    pub no_canvas: bool,
    /// Only the SLERP reference (no compiles).
    #[arg(long)]
    pub slerp_only: bool,
    /// Compile without the on-disk feature-space cache.
    #[arg(long)]
    pub no_cache: bool,
    /// Worker threads for the compiles.
    #[arg(long, default_value_t = 2)]
    pub threads: usize,
}

fn fail(message: impl std::fmt::Display) -> ExitCode {
    stderrln!("error: {message}");
    ExitCode::from(2)
}

/// Runs `ekonte eval storyboard`.
pub fn run_storyboard(args: StoryboardArgs) -> ExitCode {
    let started = Instant::now();
    let settings = match super::settings::preset_with_file(
        crate::settings::Settings::storyboard(),
        args.settings.as_deref(),
    ) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let config = StoryboardEvalConfig {
        cases: args.cases.clone(),
        library: args.library.clone(),
        mocap: args.mocap.clone(),
        settings,
        canvas: !args.no_canvas,
        limit: args.limit,
        filter: args.filter.clone(),
        ekonte: !args.slerp_only,
        slerp: true,
        threads: args.threads.max(1),
        cache: !args.no_cache,
    };
    let results = match run(&config) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    if let Some(dir) = &args.dump {
        if let Err(e) = std::fs::create_dir_all(dir) {
            return fail(format!("cannot create `{}`: {e}", dir.display()));
        }
        for c in &results {
            let path = dir.join(format!("{}.ekonte", c.case));
            if let Err(e) = crate::disk::write_file(&path, c.text.as_bytes()) {
                return fail(format!("cannot write `{}`: {e}", path.display()));
            }
        }
    }
    let groups = groups(&results);
    stdout!("{}", table(&groups));
    for c in &results {
        if let Some(e) = c.ekonte.as_ref().and_then(|m| m.failed.as_ref()) {
            stdoutln!("failed: {} ({}): {e}", c.case, c.camera);
        }
        if let Some(e) = c.slerp.as_ref().and_then(|m| m.failed.as_ref()) {
            stdoutln!("slerp failed: {} ({}): {e}", c.case, c.camera);
        }
    }
    let reference = find_cases(&args.cases)
        .ok()
        .and_then(|f| {
            f.first()
                .and_then(|c| bench_root(&c.path))
                .map(|r| r.join("reference.json"))
        })
        .and_then(|p| std::fs::read_to_string(p).ok())
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
    let mut check_json = serde_json::Value::Null;
    match &reference {
        Some(reference) => {
            let check = check_slerp(&results, reference, 0.02);
            stdoutln!(
                "\nSLERP check against reference.json: {} of {} per-case numbers within {} %",
                check.within,
                check.compared,
                check.tolerance * 100.0
            );
            if let Some((rel, what, a, b)) = &check.worst {
                stdoutln!(
                    "  largest difference: {what}: {a:.6} vs {b:.6} ({:.3} %)",
                    rel * 100.0
                );
            }
            let means = slerp_mean_rows(&groups, reference);
            let off: Vec<_> = means
                .iter()
                .filter(|(_, _, a, b)| !close(*a, *b, 0.02, 1e-3))
                .collect();
            if !means.is_empty() {
                stdoutln!(
                    "  means of full groups: {} of {} within 2 %",
                    means.len() - off.len(),
                    means.len()
                );
            }
            for (g, m, a, b) in off {
                stdoutln!("  off: {g} {m}: {a:.4} vs {b:.4}");
            }
            check_json = serde_json::json!({
                "compared": check.compared,
                "within": check.within,
                "tolerance": check.tolerance,
                "worst": check.worst,
                "means": means,
            });
        }
        None => stdoutln!("\nSLERP check: no reference.json found beside the cases"),
    }
    let seconds = started.elapsed().as_secs_f64();
    stdoutln!("{} cases in {seconds:.1} s", results.len());
    if let Some(path) = &args.json {
        let doc = serde_json::json!({
            "format": "ekonte-e2e-eval/1",
            "cases_dir": args.cases,
            "library": args.library,
            "canvas": !args.no_canvas,
            "settings_file": args.settings,
            "settings": settings,
            "seconds": seconds,
            "slerp_check": check_json,
            "groups": groups,
            "cases": results,
        });
        let text = serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n";
        if let Err(e) = crate::disk::write_file(path, text.as_bytes()) {
            return fail(format!("cannot write `{}`: {e}", path.display()));
        }
    }
    ExitCode::SUCCESS
}
