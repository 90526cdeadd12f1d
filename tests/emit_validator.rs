//! Every example (and the edge cases of `tests/emit_golden`) built to `.glb`
//! and to `.gltf` + `.bin` passes the Khronos glTF-Validator with no errors,
//! warnings or infos.
//!
//! The validator runs under node from the npm prefix in
//! `EKONTE_GLTF_VALIDATOR_DIR` (default `target/node`, where `.ci/run`
//! installs it). When node or the package is missing the test skips with a
//! message, unless `EKONTE_REQUIRE_VALIDATOR=1` (set by `.ci/run`), when it
//! fails.

mod emit_common;

use emit_common::{build, edge_cases, examples, scratch, stem};
use std::path::PathBuf;
use std::process::Command;

fn validator_dir() -> PathBuf {
    std::env::var_os("EKONTE_GLTF_VALIDATOR_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/node"))
}

fn required() -> bool {
    std::env::var("EKONTE_REQUIRE_VALIDATOR").is_ok_and(|v| v == "1")
}

/// Skips (or fails, when the validator is required) with `why`.
fn absent(why: &str) {
    assert!(!required(), "EKONTE_REQUIRE_VALIDATOR=1 but {why}");
    eprintln!("skipping the glTF-Validator test: {why} (npm install --no-save --prefix target/node gltf-validator)");
}

/// The validator's report of each of `files`, or `None` (after skipping
/// with a message) when node or the validator is missing.
fn validate(files: &[PathBuf]) -> Option<Vec<serde_json::Value>> {
    let script = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/validate_gltf.mjs");
    let run = Command::new("node")
        .arg(&script)
        .arg(validator_dir())
        .args(files)
        .output();
    let out = match run {
        Ok(out) => out,
        Err(e) => {
            absent(&format!("node cannot be run ({e})"));
            return None;
        }
    };
    if out.status.code() == Some(3) {
        absent(&format!(
            "gltf-validator is not installed under {}",
            validator_dir().display()
        ));
        return None;
    }
    assert!(
        out.status.success(),
        "validator failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let reports: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(reports.len(), files.len(), "one report per file:\n{text}");
    for r in &reports {
        eprintln!(
            "{}: {} errors, {} warnings, {} infos, {} hints",
            r["file"], r["errors"], r["warnings"], r["infos"], r["hints"]
        );
    }
    Some(reports)
}

#[test]
fn every_example_passes_the_khronos_validator() {
    let dir = scratch("emit_validator");
    let mut files = Vec::new();
    for file in examples().into_iter().chain(edge_cases()) {
        for ext in ["glb", "gltf"] {
            let out = dir.join(format!("{}.{ext}", stem(&file)));
            build(&file, &["-o", out.to_str().unwrap()]);
            files.push(out);
        }
    }
    let Some(reports) = validate(&files) else {
        return;
    };
    for r in &reports {
        for key in ["errors", "warnings", "infos"] {
            assert_eq!(r[key], 0, "{}: {key}: {}", r["file"], r["messages"]);
        }
    }
}

/// The little-endian f32s of accessor `index` of a `.gltf` whose one buffer is `bin`.
fn floats(doc: &serde_json::Value, bin: &[u8], index: u64) -> Vec<f32> {
    let accessor = &doc["accessors"][index as usize];
    let view = &doc["bufferViews"][accessor["bufferView"].as_u64().unwrap() as usize];
    let start =
        view["byteOffset"].as_u64().unwrap_or(0) + accessor["byteOffset"].as_u64().unwrap_or(0);
    (0..accessor["count"].as_u64().unwrap())
        .map(|k| {
            let at = (start + 4 * k) as usize;
            f32::from_le_bytes(bin[at..at + 4].try_into().unwrap())
        })
        .collect()
}

/// A zoom inside a cut, written with `--animation-pointer`, is a
/// `KHR_animation_pointer` channel on the camera's `yfov` whose keys are
/// the zoom in the node's `extras`, and the file is validator-clean (its
/// one info says the validator checks the extension incompletely).
#[test]
fn a_zoom_with_the_animation_pointer_is_a_valid_yfov_channel() {
    let dir = scratch("emit_validator_zoom");
    let board = dir.join("zoom.ekonte");
    std::fs::write(
        &board,
        "title \"Zoom\"\nfps 24\ncast {\n  a: humanoid(height: 1.7m)\n}\n\
         panel \"Stand\" 1s {\n  camera full front on a\n  a at (0m, 0m) facing front\n}\n\
         panel \"Push\" 2s {\n  camera full front on a\n  camera zooms to 85mm over 1.5s\n  a waves\n}\n",
    )
    .unwrap();
    let pointer = dir.join("pointer.gltf");
    let plain = dir.join("plain.gltf");
    build(
        &board,
        &["--animation-pointer", "-o", pointer.to_str().unwrap()],
    );
    build(&board, &["-o", plain.to_str().unwrap()]);

    let read = |p: &PathBuf| -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(p).unwrap()).unwrap()
    };
    let (with, without) = (read(&pointer), read(&plain));
    assert!(
        without.get("extensionsUsed").is_none(),
        "core glTF by default"
    );
    assert_eq!(
        with["extensionsUsed"],
        serde_json::json!(["KHR_animation_pointer"])
    );
    let animation = &with["animations"][0];
    let channels: Vec<&serde_json::Value> = animation["channels"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["target"]["path"] == "pointer")
        .collect();
    assert_eq!(channels.len(), 1, "one zoom, one pointer channel");
    let target = &channels[0]["target"]["extensions"]["KHR_animation_pointer"]["pointer"];
    let camera: usize = target
        .as_str()
        .unwrap()
        .strip_prefix("/cameras/")
        .and_then(|t| t.strip_suffix("/perspective/yfov"))
        .unwrap()
        .parse()
        .unwrap();
    let node = with["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|n| n["camera"].as_u64() == Some(camera as u64))
        .expect("a node looks through the zoomed camera");
    let sampler = &animation["samplers"][channels[0]["sampler"].as_u64().unwrap() as usize];
    let bin = std::fs::read(dir.join("pointer.bin")).unwrap();
    let values = floats(&with, &bin, sampler["output"].as_u64().unwrap());
    let times = floats(&with, &bin, sampler["input"].as_u64().unwrap());
    let listed: Vec<f32> = node["extras"]["yfov"]["values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap() as f32)
        .collect();
    assert_eq!(
        values, listed,
        "the channel animates the zoom the extras list"
    );
    assert_eq!(values.len(), times.len());
    let (first, last) = (values[0], *values.last().unwrap());
    assert!(
        last < 0.8 * first,
        "zooming in narrows the view: {first} -> {last}"
    );
    assert!(
        values.windows(2).all(|w| w[1] <= w[0] + 1e-6),
        "a zoom in never widens"
    );

    let Some(reports) = validate(&[pointer]) else {
        return;
    };
    let r = &reports[0];
    assert_eq!(r["errors"], 0, "{}", r["messages"]);
    assert_eq!(r["warnings"], 0, "{}", r["messages"]);
    for m in r["messages"].as_array().unwrap() {
        assert!(
            m.as_str()
                .unwrap()
                .starts_with("INCOMPLETE_EXTENSION_SUPPORT"),
            "only the extension's partial support is noted: {m}"
        );
    }
}
