//! How long `build` takes on the examples: checking and glTF packing alone,
//! then the whole build (check, library, lifting, synthesis, every output)
//! as a fresh `ekonte build` with a warm feature-space cache and as a
//! `watch` rebuild with the library kept in memory.
//!
//! Also a generated ten-minute storyboard with two characters (18,000
//! frames at 30 fps), to see how the back end scales, and a cold build with
//! `../shared/mocap/bandai-1` as the library (skipped when it is absent).
//!
//! Run with `cargo bench --bench build`.

use criterion::{criterion_group, criterion_main, Criterion};
use ekonte::ica::Cache;
use ekonte::pipeline::Pipeline;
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
    let cache_dir = std::env::temp_dir().join(format!("ekonte-bench-cache-{}", std::process::id()));
    for path in examples() {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let board = ekonte::check::check_file(&path)
            .result
            .expect("the example checks clean")
            .value;
        let anim = ekonte::pipeline::animate(&board).expect("synthesises");
        // Fill the cache once: what every later `ekonte build` finds.
        full(&path, &mut Pipeline::new(Some(Cache::new(&cache_dir))));
        group.bench_function(format!("{name}/check"), |b| {
            b.iter(|| ekonte::check::check_file(&path))
        });
        group.bench_function(format!("{name}/glb"), |b| {
            b.iter(|| ekonte::emit::gltf::document(&board, &anim).to_glb())
        });
        // A fresh `ekonte build`: library loaded, feature space from the cache.
        group.bench_function(format!("{name}/warm-cache"), |b| {
            b.iter(|| full(&path, &mut Pipeline::new(Some(Cache::new(&cache_dir)))))
        });
        // A `watch` rebuild: the library kept in memory.
        let mut kept = Pipeline::new(None);
        full(&path, &mut kept);
        group.bench_function(format!("{name}/rebuild"), |b| {
            b.iter(|| full(&path, &mut kept))
        });
    }
    let text = long_storyboard(300);
    let path = Path::new("generated.ekonte");
    let board = ekonte::check::check_text(path, &text)
        .result
        .expect("the generated storyboard checks clean")
        .value;
    assert_eq!(board.frames, 18_000);
    let mut kept = Pipeline::new(None);
    let mut sources = ekonte::source::SourceMap::new();
    let anim = kept
        .animate(&board, &mut sources)
        .expect("synthesises")
        .value;
    group.sample_size(10);
    group.bench_function("10min/synth", |b| {
        b.iter(|| kept.animate(&board, &mut sources).expect("synthesises"))
    });
    group.bench_function("10min/glb", |b| {
        b.iter(|| ekonte::emit::gltf::document(&board, &anim).to_glb())
    });
    bench_cold_library(&mut group);
    group.finish();
    let _ = std::fs::remove_dir_all(&cache_dir);
}

/// A build whose library is `../shared/mocap/bandai-1` (177 clips) with an
/// empty cache: every clip read, retargeted, and the feature space fitted.
fn bench_cold_library(group: &mut criterion::BenchmarkGroup<criterion::measurement::WallTime>) {
    let library = Path::new("../shared/mocap/bandai-1");
    if !library.is_dir() {
        eprintln!("skipping build/bandai-1/cold: ../shared/mocap/bandai-1 is absent");
        return;
    }
    let dir = std::env::temp_dir().join(format!("ekonte-bench-cold-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let story = dir.join("bandai.ekonte");
    std::fs::write(
        &story,
        format!(
            "library \"{}\"\nfps 30\ncast {{\n  a: humanoid(height: 1.7m)\n}}\n\
             panel 1s {{\n  a at (0m, 0m)\n}}\npanel 3s {{\n  a walks to (3m, 0m)\n}}\n\
             panel 2s {{\n  a waves\n}}\n",
            std::fs::canonicalize(library).unwrap().display()
        ),
    )
    .unwrap();
    group.bench_function("bandai-1/cold", |b| {
        b.iter(|| {
            let cache = dir.join("cache");
            let _ = std::fs::remove_dir_all(&cache);
            full(&story, &mut Pipeline::new(Some(Cache::new(&cache))))
        })
    });
    let _ = std::fs::remove_dir_all(&dir);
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
fn full(path: &Path, pipeline: &mut Pipeline) -> usize {
    let checked = ekonte::check::check_file(path);
    let mut sources = checked.sources;
    let board = checked.result.unwrap().value;
    let anim = pipeline.animate(&board, &mut sources).unwrap().value;
    let request = ekonte::emit::Request {
        gltf: Some(PathBuf::from("out.glb")),
        bvh: Some(PathBuf::from("out.bvh")),
        vtt: Some(PathBuf::from("out.vtt")),
        gltf_options: Default::default(),
    };
    ekonte::emit::outputs(&board, &anim, &request)
        .unwrap()
        .iter()
        .map(|f| f.bytes.len())
        .sum()
}

criterion_group!(benches, bench_build);
criterion_main!(benches);
