//! Where the time of a storyboard-benchmark case goes: per case (the
//! storyboards `ekonte eval storyboard --dump DIR` writes), check, lifting
//! (per drawn figure) and the whole compile with the library kept in memory
//! as `eval storyboard` runs it, medians over the cases.
//!
//! Run with `EKONTE_BENCH_CASES=DIR EKONTE_BENCH_LIBRARY=DIR cargo bench --bench storyboard`
//! (`benches/storyboard_cases.sh` prepares both); skipped when they are unset.

use ekonte::lift::board::lift_board_fitted;
use ekonte::pipeline::Pipeline;
use std::path::{Path, PathBuf};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return f64::NAN;
    }
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() {
    let (Some(cases), Some(library)) = (
        std::env::var_os("EKONTE_BENCH_CASES"),
        std::env::var_os("EKONTE_BENCH_LIBRARY"),
    ) else {
        eprintln!("skipping the storyboard bench: set EKONTE_BENCH_CASES and EKONTE_BENCH_LIBRARY");
        return;
    };
    let library = std::fs::canonicalize(PathBuf::from(library)).expect("the library folder");
    let mut files: Vec<PathBuf> = std::fs::read_dir(PathBuf::from(cases))
        .expect("the cases folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "ekonte"))
        .collect();
    files.sort();
    let repeats: usize = std::env::var("EKONTE_BENCH_REPEATS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(3);
    let mut pipeline = Pipeline::new(ekonte::synth::library::default_cache());
    let (mut check_ms, mut lift_ms_per_figure, mut compile_ms) = (vec![], vec![], vec![]);
    for file in &files {
        let text = std::fs::read_to_string(file).expect("a case");
        let text = replace_library(&text, &library);
        let path = file.with_extension("bench.ekonte");
        let (mut c, mut l, mut w) = (vec![], vec![], vec![]);
        for _ in 0..repeats {
            let t = Instant::now();
            let checked = ekonte::check::check_text(&path, &text);
            c.push(ms(t));
            let mut sources = checked.sources;
            let board = checked.result.expect("the case checks").value;
            let lib = pipeline.library(&board, &mut sources).expect("loads").value;
            let prior = pipeline.prior(&lib);
            let options = pipeline.settings().lift.board_options();
            let t = Instant::now();
            let lifted = lift_board_fitted(
                &board,
                Some(&prior),
                Some(&lib.library.proportions),
                &options,
            );
            let figures = lifted.value.keys.len().max(1);
            l.push(ms(t) / figures as f64);
            let t = Instant::now();
            pipeline.compile(&board, &mut sources).expect("compiles");
            w.push(ms(t));
        }
        check_ms.push(median(c));
        lift_ms_per_figure.push(median(l));
        compile_ms.push(median(w));
    }
    println!(
        "{} cases: median check {:.2} ms, lifting {:.2} ms per figure, compile (library kept) {:.1} ms; slowest compile {:.1} ms",
        files.len(),
        median(check_ms),
        median(lift_ms_per_figure),
        median(compile_ms.clone()),
        compile_ms.iter().cloned().fold(0.0, f64::max),
    );
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1000.0
}

/// `text` naming `library` on its first line instead of any library it
/// names (the dumped storyboards name none: eval passes the library).
fn replace_library(text: &str, library: &Path) -> String {
    let mut out = format!("library \"{}\"\n", library.display());
    for l in text
        .lines()
        .filter(|l| !l.trim_start().starts_with("library "))
    {
        out.push_str(l);
        out.push('\n');
    }
    out
}
