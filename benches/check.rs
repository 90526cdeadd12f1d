//! How long checking takes on a generated 10,000-panel storyboard.
//!
//! Run with `cargo bench --bench check`; the goal is under 200 ms in release.

use criterion::{criterion_group, Criterion};
use std::fmt::Write;
use std::path::Path;

/// A storyboard with `panels` panels, two characters, each panel holding
/// what a real one does: a camera preset, a line of dialogue, a direction
/// and two placements (the board `benches/check_10k.sh` times as a whole
/// `ekonte check` process).
fn storyboard(panels: usize) -> String {
    let mut s = String::from("title \"Generated\"\nfps 30\n\ncast {\n  a: humanoid(height: 1.6m)\n  b: humanoid(height: 1.8m)\n}\n");
    let cameras = [
        "full three-quarter",
        "medium front on b",
        "close-up side on a",
        "wide front",
    ];
    let facings = ["left", "right", "front", "back"];
    for i in 0..panels {
        let x = (i % 7) as f64 * 0.5 - 1.5;
        let _ = write!(
            s,
            "\npanel \"P{i}\" 0.5s {{\n  camera {}\n  say {} \"Line {i} of the dialogue, said to the other.\"\n  direction \"They face each other; beat {i}.\"\n  a at ({x}m, 0m) facing {}\n  b at ({}m, 1m) facing {}\n}}\n",
            cameras[i % 4],
            if i % 2 == 0 { "a" } else { "b" },
            facings[i % 4],
            -x,
            facings[(i + 1) % 4],
        );
    }
    s
}

fn bench_check(c: &mut Criterion) {
    let text = storyboard(10_000);
    let path = Path::new("generated.ekonte");
    let checked = ekonte::check::check_text(path, &text);
    let board = checked
        .result
        .as_ref()
        .map_err(|d| d.first().cloned())
        .expect("the generated storyboard checks clean");
    assert_eq!(board.value.panels.len(), 10_000);
    eprintln!("10,000-panel storyboard: {} bytes", text.len());
    let mut group = c.benchmark_group("check");
    group.sample_size(20);
    group.bench_function("10k_panels", |b| {
        b.iter(|| ekonte::check::check_text(path, &text))
    });
    group.bench_function("10k_panels_parse_only", |b| {
        b.iter(|| ekonte::syntax::parse(ekonte::source::FileId(0), &text))
    });
    group.finish();
}

criterion_group!(benches, bench_check);

fn main() {
    // `EKONTE_PROFILE=parse|check` runs one pass and exits, for
    // `valgrind --tool=callgrind` (instruction counts do not depend on load).
    match std::env::var("EKONTE_PROFILE").as_deref() {
        Ok("parse") => {
            let text = storyboard(10_000);
            let (_, diags) = ekonte::syntax::parse(ekonte::source::FileId(0), &text);
            assert!(diags.is_empty());
        }
        Ok(_) => {
            let text = storyboard(10_000);
            let checked = ekonte::check::check_text(Path::new("generated.ekonte"), &text);
            assert!(checked.result.is_ok());
        }
        Err(_) => {
            benches();
            Criterion::default().configure_from_args().final_summary();
        }
    }
}
