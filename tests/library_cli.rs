//! `ekonte library build` and `inspect` on the default motion library.

use std::process::Command;

fn ekonte(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_ekonte"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn build_then_inspect_the_stdlib_motions() {
    let dir = std::env::temp_dir().join(format!("ekonte-library-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let built = dir.join("motions.json");
    let out = ekonte(&[
        "library",
        "build",
        "stdlib/motions",
        "-o",
        built.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = dir.join("fig.svg");
    let out = ekonte(&[
        "library",
        "inspect",
        built.to_str().unwrap(),
        "--json",
        "--svg",
        svg.to_str().unwrap(),
        "--clip",
        "ekonte_walk_normal_001",
        "--component",
        "2",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let m = report["components"].as_u64().unwrap() as usize;
    assert!(m >= 2 && m < report["parameters"].as_u64().unwrap() as usize);
    assert!(report["contribution"].as_f64().unwrap() >= 0.9);
    let per = report["per_component"].as_array().unwrap();
    assert_eq!(per.len(), m);
    let shares: Vec<f64> = per
        .iter()
        .map(|c| c["variance"].as_f64().unwrap())
        .collect();
    assert!(
        shares.windows(2).all(|w| w[0] >= w[1] - 1e-12),
        "sorted by variance: {shares:?}"
    );
    let drawing = std::fs::read_to_string(&svg).unwrap();
    assert!(drawing.contains("<polyline") && drawing.matches("<line").count() > 20);
    // Inspecting the folder fits the same space as the built file.
    let out = ekonte(&["library", "inspect", "stdlib/motions", "--json"]);
    let direct: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(direct["per_component"], report["per_component"]);
    // A component that does not exist is a usage error.
    let out = ekonte(&[
        "library",
        "inspect",
        built.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
        "--component",
        "99",
    ]);
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).ok();
}
