//! How long `ekonte lsp` takes to answer a completion on a generated
//! 1,000-panel storyboard (the goal: under 10 ms), and how long the
//! analysis of a change (check + index) takes beside it.
//!
//! Run with `cargo bench --bench lsp_completion`.

use criterion::{criterion_group, Criterion};
use ekonte::lsp::analysis::Analysis;
use ekonte::lsp::completion::complete;
use lsp_types::Position;
use std::fmt::Write;
use std::path::Path;

/// A storyboard with `panels` panels; the last one is being typed into
/// (`a ` then the cursor, in a `draws` block, after a number).
fn storyboard(panels: usize) -> String {
    let mut s = String::from("title \"生成\"\nfps 30\n\ncast {\n  a: humanoid(height: 1.6m)\n  b: humanoid(height: 1.8m)\n}\n");
    for i in 0..panels {
        let _ = write!(s, "\npanel \"場面 {i}\" 0.5s {{\n");
        match i % 4 {
            0 => {
                s.push_str("  camera full three-quarter\n  direction \"広い。\"\n  a at (-1m, 0m) facing right\n");
                s.push_str("  a draws {\n    spine (210, 300) (210, 180) (212, 150)\n    arm.l (210, 185) (185, 230) (170, 270)\n  }\n");
            }
            1 => s.push_str("  camera medium front on b\n  say b \"こんにちは。\"\n  b walks to (1m, 2m)\n"),
            2 => s.push_str("  style a tired\n  a turns left\n  b pose sit\n"),
            _ => s.push_str("  camera { eye (0m, 1.6m, 5m) target (0m, 1m, 0m) lens 35mm }\n  a waves toward b\n"),
        }
        s.push_str("}\n");
    }
    s
}

/// The last panel being typed into: `a ` then the cursor, a `draws` block,
/// a number without its unit (and a `(` not yet closed).
const TYPING: &str =
    "\npanel \"typing\" 1s {\n  a \n  a draws {\n    \n  }\n  b walks to (1\n}\n\n";

/// The position just after the first `needle` (UTF-16 columns).
fn after(text: &str, needle: &str) -> Position {
    let at = text.rfind(needle).expect("needle") + needle.len();
    let line = text[..at].matches('\n').count();
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    Position::new(line as u32, text[start..at].encode_utf16().count() as u32)
}

fn bench_completion(c: &mut Criterion) {
    // Unbalanced `(` as while typing: the names come from the clean text.
    let clean = storyboard(1000);
    let typing = format!("{clean}{TYPING}");
    let path = Path::new("generated.ekonte");
    let first = Analysis::new(path, &clean, None);
    assert!(
        first.diagnostics.iter().all(|d| !d.is_error()),
        "the clean text checks"
    );
    assert_eq!(first.board.as_ref().map(|b| b.panels.len()), Some(1000));
    let analysis = Analysis::new(path, &typing, Some(&first));
    let cases = [
        ("verbs", after(&typing, "  a ")),
        ("limbs", after(&typing, "\n    ")),
        ("units", after(&typing, "to (1")),
        ("top level", Position::new(typing.lines().count() as u32, 0)),
    ];
    let mut group = c.benchmark_group("lsp completion, 1,000 panels");
    for (name, position) in cases {
        assert!(
            !complete(&analysis, position).is_empty(),
            "{name}: something offered"
        );
        group.bench_function(name, |b| b.iter(|| complete(&analysis, position)));
    }
    group.sample_size(10);
    group.bench_function("analysis of a change (check + index)", |b| {
        b.iter(|| Analysis::new(path, &clean, None))
    });
    group.finish();
}

criterion_group!(benches, bench_completion);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
}
