//! The storyboard benchmark on a few DEV cases: the SLERP reference
//! reproduces `reference.json` per case within 2 %, ekonte compiles the
//! generated storyboards with the default library into finite scores, and
//! the generated text checks clean. Skips when `../shared` is absent
//! (fails instead when `EKONTE_REQUIRE_MOCAP` is set).

#[path = "shared_data/mod.rs"]
mod shared_data;

use ekonte::check::check_text;
use ekonte::eval::storyboard::{run, StoryboardEvalConfig};
use ekonte::eval::storyboard_case::{read_case, storyboard_text, TextOptions};
use ekonte::eval::storyboard_report::check_slerp;
use std::path::PathBuf;

fn bench() -> Option<PathBuf> {
    shared_data::shared("bench/storyboard-dev", "cases/index.json")
}

fn config(cases: PathBuf, filter: &str, ekonte: bool) -> StoryboardEvalConfig {
    StoryboardEvalConfig {
        cases,
        filter: Some(filter.into()),
        canvas: false,
        ekonte,
        slerp: true,
        threads: 2,
        cache: true,
        ..Default::default()
    }
}

#[test]
fn slerp_reproduces_the_reference_per_case() {
    let Some(dir) = bench() else { return };
    let reference: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("reference.json")).expect("reference.json"),
    )
    .expect("reference.json is JSON");
    let mut results = Vec::new();
    for f in [
        "bow_happy_001_N30",
        "_bye_proud_001_N15",
        "walk_happy_001_N15",
    ] {
        results.extend(run(&config(dir.join("cases"), f, false)).expect("cases run"));
    }
    assert_eq!(results.len(), 6, "exact and sketch of three clips");
    let check = check_slerp(&results, &reference, 0.02);
    assert!(check.compared >= 6 * 20, "{check:?}");
    assert_eq!(check.within, check.compared, "worst: {:?}", check.worst);
}

#[test]
fn a_changed_setting_changes_the_scores() {
    let Some(dir) = bench() else { return };
    let case = "_bye_proud_001_N30.json";
    let score = |settings| {
        let config = StoryboardEvalConfig {
            settings,
            slerp: false,
            ..config(dir.join("cases"), case, true)
        };
        let results = run(&config).expect("run");
        assert_eq!(results.len(), 1);
        let m = results[0].ekonte.clone().expect("ekonte ran");
        let s = m.score.expect("scored");
        s.translation.mpjpe_all_mm.expect("MPJPE")
    };
    let preset = ekonte::settings::Settings::storyboard();
    let changed = ekonte::settings::merged(
        &preset,
        &serde_json::json!({"synth": {"inbetween": {"blend": 1}}}),
    )
    .expect("a known key");
    assert_eq!(changed.synth.inbetween.blend, 1);
    let (a, b) = (score(preset), score(changed));
    assert!(a.is_finite() && b.is_finite());
    assert_ne!(a, b, "blending one piece instead of 32 changes the motion");
}

#[test]
fn ekonte_compiles_cases_with_the_default_library() {
    let Some(dir) = bench() else { return };
    let mut results = run(&config(dir.join("cases"), "bow_happy_001_N30", true)).expect("run");
    results.extend(run(&config(dir.join("cases"), "_bye_proud_001_N30.json", true)).expect("run"));
    assert_eq!(results.len(), 3, "2 exact + 1 sketch");
    for c in &results {
        let m = c.ekonte.as_ref().expect("ekonte ran");
        assert!(m.failed.is_none(), "{}: {:?}", c.case, m.failed);
        let s = m.score.as_ref().expect("scored");
        for v in [
            s.translation.mpjpe_all_mm.unwrap(),
            s.translation.mpjpe_inbetween_mm.unwrap(),
            s.rigid.mpjpe_all_mm.unwrap(),
            s.translation.facing_deg,
            s.translation.npss.unwrap(),
            s.skate.pred_cm_s,
        ] {
            assert!(v.is_finite(), "{}: {v}", c.case);
        }
        assert!(m.compile_ms.is_some());
    }
}

#[test]
fn generated_text_checks_clean() {
    let Some(dir) = bench() else { return };
    for name in [
        "dataset-1_bye_happy_001_N15.json",
        "dataset-1_bye_happy_001_N15_sketch.json",
    ] {
        let path = dir.join("cases-track").join(name);
        let case = read_case(&path).expect("case");
        let options = TextOptions {
            library: None,
            canvas: false,
        };
        let text = storyboard_text(&case, &options);
        assert_eq!(text.matches("camera {").count(), case.panels.len());
        let checked = check_text(&path.with_extension("ekonte"), &text);
        let diags = checked.diagnostics().to_vec();
        assert!(checked.result.is_ok(), "{name}: {diags:?}");
        assert!(diags.is_empty(), "{name}: warnings {diags:?}");
    }
}
