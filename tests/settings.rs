//! `ekonte settings`: the dump of both presets matches its golden file in
//! `tests/settings/` (`UPDATE_GOLDEN=1 cargo test --test settings` rewrites
//! them), so a tuning change is a one-line diff; the `eval` commands refuse
//! a `--settings` file with an unknown key, naming it.

use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn ekonte(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_ekonte"))
        .args(args)
        .output()
        .expect("ekonte runs")
}

#[test]
fn both_presets_match_their_golden_dumps() {
    let update = std::env::var_os("UPDATE_GOLDEN").is_some();
    for preset in ["storyboard", "benchmark"] {
        let out = ekonte(&["settings", "--preset", preset]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).expect("UTF-8");
        let path = root().join("tests/settings").join(format!("{preset}.txt"));
        if update {
            std::fs::write(&path, &text).unwrap();
            continue;
        }
        let want = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{}: {e} (run with UPDATE_GOLDEN=1)", path.display()));
        assert_eq!(
            want,
            text,
            "{} differs; rerun with UPDATE_GOLDEN=1 if the change is intended",
            path.display()
        );
    }
}

#[test]
fn every_leaf_of_the_dump_has_a_unit_and_a_provenance() {
    let out = ekonte(&["settings", "--preset", "storyboard", "--json"]);
    assert!(out.status.success());
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let leaves = doc["leaves"].as_array().expect("leaves");
    assert!(leaves.len() > 40, "{} leaves", leaves.len());
    for leaf in leaves {
        for key in ["unit", "provenance"] {
            let text = leaf[key].as_str().unwrap_or_default();
            assert!(!text.is_empty(), "{} has no {key}", leaf["path"]);
        }
    }
    assert_eq!(doc["settings"]["synth"]["inbetween"]["matching"]["k"], 512);
}

#[test]
fn the_presets_differ_where_build_and_the_benchmarks_do() {
    let text =
        |preset| String::from_utf8(ekonte(&["settings", "--preset", preset]).stdout).unwrap();
    let (story, bench) = (text("storyboard"), text("benchmark"));
    let differing: Vec<&str> = story
        .lines()
        .zip(bench.lines())
        .skip(1)
        .filter(|(a, b)| a != b)
        .map(|(a, _)| a.split(" = ").next().unwrap())
        .collect();
    assert_eq!(
        differing,
        [
            "lift.prior_stride",
            "synth.inbetween.blend",
            "synth.inbetween.fallback_cost",
            "synth.inbetween.matching.k"
        ]
    );
}

#[test]
fn eval_commands_refuse_an_unknown_setting_by_its_path() {
    let dir = std::env::temp_dir().join(format!("ekonte-settings-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.json");
    std::fs::write(&file, r#"{"synth": {"inbetween": {"blendz": 4}}}"#).unwrap();
    let file = file.to_str().unwrap();
    let missing = dir.join("absent");
    let missing = missing.to_str().unwrap();
    for args in [
        vec!["eval", "storyboard", "--cases", missing, "--settings", file],
        vec![
            "eval",
            "lift",
            "--library",
            missing,
            "--test",
            missing,
            "--settings",
            file,
        ],
        vec![
            "eval",
            "inbetween",
            "--train",
            missing,
            "--test",
            missing,
            "--settings",
            file,
        ],
        vec!["eval", "artefacts", "--suite", "--settings", file],
    ] {
        let out = ekonte(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains("E0871"), "{args:?}: {stderr}");
        assert!(
            stderr.contains("synth.inbetween.blendz"),
            "{args:?}: {stderr}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
