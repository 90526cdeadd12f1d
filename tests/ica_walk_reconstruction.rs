//! Issue 3: θ of a Bandai walk rebuilt from its own independent components
//! at 90 % of the variance keeps its mean joint position error under 3 cm.
//! The walk is imported as a library clip (retargeted onto the humanoid, θ
//! relative to the whole library's mean rotations).

mod common;

use ekonte::ica::{FeatureSpace, IcaSettings};
use ekonte::mocap::library::{load_library, LibraryOptions};
use ekonte::mocap::posture::RootStart;
use ekonte::source::SourceMap;

#[test]
fn a_walk_survives_projection_onto_the_components() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = data.join("bandai-1");
    let dir = dir.as_path();
    let mut sources = SourceMap::new();
    let lib = load_library(
        dir,
        ekonte::stdlib::humanoid(),
        &LibraryOptions::default(),
        &mut sources,
    )
    .unwrap_or_else(|d| panic!("{}", ekonte::diag::render(&sources, &d, false, 100)));
    let walk = lib
        .clips
        .iter()
        .position(|c| c.name == "dataset-1_walk_normal_001")
        .expect("the normal walk");
    let theta = lib.clip_theta(walk);
    let space = FeatureSpace::fit(theta, &IcaSettings::default())
        .unwrap()
        .value;
    assert!(space.contribution() >= 0.9);
    let rebuilt = space.reconstruct_all(space.project_all(theta).view());
    let skeleton = &lib.clips[walk].clip.skeleton;
    let frame_time = lib.clips[walk].clip.frame_time;
    let original = lib
        .posture
        .decode(theta, skeleton, frame_time, RootStart::default());
    let approx = lib
        .posture
        .decode(rebuilt.view(), skeleton, frame_time, RootStart::default());
    // Joint positions relative to the pelvis, so that integrated root drift
    // does not count as pose error.
    let mut total = 0.0;
    let mut count = 0usize;
    for f in 0..original.frames() {
        let (a, b) = (original.global_pose(f), approx.global_pose(f));
        for j in 1..a.positions.len() {
            let da = a.positions[j] - a.positions[0];
            let db = b.positions[j] - b.positions[0];
            total += (da - db).norm();
            count += 1;
        }
    }
    let mpjpe_cm = 100.0 * total / count as f64;
    eprintln!(
        "walk rebuilt from {} of {} components ({:.1} %): mean joint position error {mpjpe_cm:.2} cm",
        space.components(),
        space.params(),
        100.0 * space.contribution()
    );
    assert!(mpjpe_cm < 3.0, "mean joint position error {mpjpe_cm:.2} cm");
}
