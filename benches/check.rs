//! How long checking takes on a generated 10,000-panel storyboard.
//!
//! Run with `cargo bench --bench check`; the goal is under 200 ms in release.

use criterion::{criterion_group, Criterion};
use std::fmt::Write;
use std::path::Path;

/// A storyboard with `panels` panels, two characters, cameras, dialogue,
/// drawings and actions in turn.
fn storyboard(panels: usize) -> String {
    let mut s = String::from("title \"Generated\"\nfps 30\n\ncast {\n  a: humanoid(height: 1.6m)\n  b: humanoid(height: 1.8m)\n}\n");
    for i in 0..panels {
        let _ = write!(s, "\npanel \"P{i}\" 0.5s {{\n");
        match i % 4 {
            0 => {
                s.push_str("  camera full three-quarter\n  direction \"Wide.\"\n  a at (-1m, 0m) facing right\n");
                s.push_str("  a draws {\n    spine (210, 300) (210, 180) (212, 150)\n    arm.l (210, 185) (185, 230) (170, 270)\n    leg.r (210, 300) (225, 380) (240, 455)\n  }\n");
            }
            1 => s.push_str("  camera medium front on b\n  say b \"Line of dialogue.\"\n  b walks to (1m, 2m)\n"),
            2 => s.push_str("  style a tired\n  a turns left\n  b pose sit\n"),
            _ => s.push_str("  camera { eye (0m, 1.6m, 5m) target (0m, 1m, 0m) lens 35mm }\n  a waves toward b\n"),
        }
        s.push_str("}\n");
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
