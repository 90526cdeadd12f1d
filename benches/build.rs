//! How long `build` takes on the examples: checking, key-pose synthesis and
//! glTF packing, each example alone and the whole pipeline together.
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
        let anim = ekonte::synth::synthesize(&board).expect("synthesises");
        group.bench_function(format!("{name}/check"), |b| {
            b.iter(|| ekonte::check::check_file(&path))
        });
        group.bench_function(format!("{name}/synth"), |b| {
            b.iter(|| ekonte::synth::synthesize(&board))
        });
        group.bench_function(format!("{name}/glb"), |b| {
            b.iter(|| ekonte::emit::gltf::document(&board, &anim).to_glb())
        });
        group.bench_function(format!("{name}/all"), |b| b.iter(|| full(&path)));
    }
    group.finish();
}

/// Everything `ekonte build FILE --bvh … --vtt …` computes before writing.
fn full(path: &Path) -> usize {
    let board = ekonte::check::check_file(path).result.unwrap().value;
    let anim = ekonte::synth::synthesize(&board).unwrap();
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
