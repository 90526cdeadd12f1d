//! How long `build` takes on the examples: checking, synthesis from the library and
//! glTF packing, each example alone and the whole pipeline together.
//!
//! Also a generated ten-minute storyboard with two characters (18,000
//! frames at 30 fps), to see how the back end scales.
//!
//! Run with `cargo bench --bench build`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::path::{Path, PathBuf};

fn examples() -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir("examples")
        .expect("examples folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "ekonte"))
        .collect();
    paths.sort();
    paths
}

fn bench_build(c: &mut Criterion) {
    let mut group = c.benchmark_group("build");
    group.sample_size(20);
    for path in examples() {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let board = ekonte::check::check_file(&path)
            .result
            .expect("the example checks clean")
            .value;
        let anim = ekonte::pipeline::animate(&board).expect("synthesises");
        group.bench_function(format!("{name}/check"), |b| {
            b.iter(|| ekonte::check::check_file(&path))
        });
        group.bench_function(format!("{name}/synth"), |b| {
            b.iter(|| ekonte::pipeline::animate(&board))
        });
        group.bench_function(format!("{name}/glb"), |b| {
            b.iter(|| ekonte::emit::gltf::document(&board, &anim).to_glb())
        });
        group.bench_function(format!("{name}/all"), |b| b.iter(|| full(&path)));
    }
    let text = long_storyboard(300);
    let path = Path::new("generated.ekonte");
    let board = ekonte::check::check_text(path, &text)
        .result
        .expect("the generated storyboard checks clean")
        .value;
    assert_eq!(board.frames, 18_000);
    let anim = ekonte::pipeline::animate(&board).expect("synthesises");
    group.bench_function("10min/synth", |b| {
        b.iter(|| ekonte::pipeline::animate(&board))
    });
    group.bench_function("10min/glb", |b| {
        b.iter(|| ekonte::emit::gltf::document(&board, &anim).to_glb())
    });
    group.finish();
}

/// `panels` two-second panels in which two characters walk, turn and take
/// named poses in turn.
fn long_storyboard(panels: usize) -> String {
    let mut s = String::from(
        "fps 30\ncast {\n  a: humanoid(height: 1.6m)\n  b: humanoid(height: 1.8m)\n}\n",
    );
    for i in 0..panels {
        let x = (i % 5) as f64 - 2.0;
        let body = match i % 3 {
            0 => format!("  camera full front\n  a walks to ({x}m, 1m)\n  b pose bow\n"),
            1 => "  say a \"Line.\"\n  a turns left\n  b pose stand\n".to_string(),
            _ => format!("  camera medium side on b\n  b runs to ({x}m, -1m)\n  a pose arms-up\n"),
        };
        s.push_str(&format!("panel \"P{i}\" 2s {{\n{body}}}\n"));
    }
    s
}

/// Everything `ekonte build FILE --bvh … --vtt …` computes before writing.
fn full(path: &Path) -> usize {
    let board = ekonte::check::check_file(path).result.unwrap().value;
    let anim = ekonte::pipeline::animate(&board).unwrap();
    let request = ekonte::emit::Request {
        gltf: Some(PathBuf::from("out.glb")),
        bvh: Some(PathBuf::from("out.bvh")),
        vtt: Some(PathBuf::from("out.vtt")),
    };
    ekonte::emit::outputs(&board, &anim, &request)
        .unwrap()
        .iter()
        .map(|f| f.bytes.len())
        .sum()
}

criterion_group!(benches, bench_build);
criterion_main!(benches);
