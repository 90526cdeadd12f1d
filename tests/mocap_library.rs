//! Motion libraries: whole folders imported onto the humanoid, posture
//! vectors and their inverse.

mod common;

use common::{data_dir, humanoid};
use ekonte::mocap::{load_library, rig, write_bvh, Clip, LibraryOptions, RootStart};
use ekonte::source::SourceMap;
use nalgebra::{UnitQuaternion, Vector3};
use std::time::Instant;

#[test]
fn bandai_folder_becomes_a_library() {
    let Some(dir) = data_dir() else { return };
    let started = Instant::now();
    let mut sources = SourceMap::new();
    let lib = load_library(
        &dir.join("bandai-1"),
        humanoid(),
        &LibraryOptions::default(),
        &mut sources,
    )
    .unwrap_or_else(|d| panic!("{d:?}"));
    eprintln!(
        "bandai-1: {} clips, θ {}×{} in {:.2} s",
        lib.clips.len(),
        lib.theta.nrows(),
        lib.theta.ncols(),
        started.elapsed().as_secs_f64()
    );
    assert_eq!(lib.clips.len(), 174);
    assert_eq!(lib.theta.ncols(), lib.posture.dim());
    assert_eq!(lib.posture.parameter_names().len(), lib.posture.dim());
    assert!(lib.theta.iter().all(|v| v.is_finite()));
    let mut next = 0;
    for c in &lib.clips {
        assert_eq!(c.frames.start, next, "{}", c.name);
        assert_eq!(c.frames.len(), c.clip.frames());
        assert_eq!(c.map, "bandai");
        assert!(
            c.labels.content.is_some() && c.labels.style.is_some(),
            "{}",
            c.name
        );
        next = c.frames.end;
    }
    assert_eq!(next, lib.theta.nrows());
    assert_eq!(
        lib.with_content("walk").count(),
        lib.clips
            .iter()
            .filter(|c| c.name.contains("_walk_"))
            .count()
    );

    // Root height is in metres: the pelvis of a standing adult.
    let heights = lib.theta.column(0);
    let mean_height = heights.mean().unwrap();
    assert!(
        (0.7..1.1).contains(&mean_height),
        "mean root height {mean_height}"
    );

    // Rotation vectors never jump (no exponential-map flips): between two
    // frames each joint's vector moves by at most about the rotation's own
    // change (the map stretches it by up to π/2 near half a turn).
    let mut worst: f64 = 0.0;
    for c in &lib.clips {
        for f in 1..c.clip.frames() {
            let row = c.frames.start + f;
            for j in 1..c.clip.joint_count() {
                let k = 4 + 3 * j;
                let step = (0..3)
                    .map(|i| (lib.theta[[row, k + i]] - lib.theta[[row - 1, k + i]]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                let turn = c.clip.rotation(f, j).angle_to(&c.clip.rotation(f - 1, j));
                worst = worst.max(step / (turn + 0.01));
            }
        }
    }
    eprintln!("largest θ step per radian of joint rotation: {worst:.3}");
    assert!(worst < 2.5, "θ jumps: {worst}");
}

/// Largest rotation or root-position difference between two clips.
fn difference(a: &Clip, b: &Clip) -> f64 {
    let mut worst: f64 = 0.0;
    for f in 0..a.frames() {
        worst = worst.max((a.root_translation[f] - b.root_translation[f]).norm());
        for j in 0..a.joint_count() {
            worst = worst.max(a.rotation(f, j).angle_to(&b.rotation(f, j)));
        }
    }
    worst
}

#[test]
fn theta_decodes_back_to_the_motion() {
    let Some(dir) = data_dir() else { return };
    let mut sources = SourceMap::new();
    let lib = load_library(
        &dir.join("cmu"),
        humanoid(),
        &LibraryOptions::default(),
        &mut sources,
    )
    .unwrap();
    assert_eq!(lib.clips.len(), 3);
    for (i, c) in lib.clips.iter().enumerate() {
        assert_eq!(c.map, "cmu");
        let p = c.clip.root_translation[0];
        let q = c.clip.rotation(0, 0);
        let start = RootStart {
            position: [p.x, p.z],
            heading: ekonte::mocap::posture::heading(&q, &Vector3::z()),
        };
        let back = lib.posture.decode(
            lib.clip_theta(i),
            &c.clip.skeleton,
            c.clip.frame_time,
            start,
        );
        let d = difference(&c.clip, &back);
        assert!(d < 1e-9, "{}: decoded θ differs by {d}", c.name);
    }
}

#[test]
fn sidecar_labels_and_a_humanoid_bvh_folder() {
    let dir = std::env::temp_dir().join(format!("ekonte-mocap-lib-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A humanoid clip swinging its right arm, written as BVH by ekonte itself.
    let rig = rig(humanoid(), 1.7);
    let mut clip = Clip::rest(rig.skeleton.clone(), 1.0 / 30.0, 10);
    let arm = clip.skeleton.joint("upper_arm.r").unwrap();
    let n = clip.joint_count();
    for f in 0..10 {
        clip.rotations[f * n + arm] =
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.1 * f as f64);
        clip.root_translation[f].z = 0.05 * f as f64;
    }
    std::fs::write(dir.join("wave.bvh"), write_bvh(&clip)).unwrap();
    std::fs::write(
        dir.join("labels.txt"),
        "# file content style\nwave.bvh wave shy\n",
    )
    .unwrap();
    let map = ekonte::mocap::parse_map("humanoid", "pelvis = pelvis\nspine = spine\nchest = chest\nneck = neck\nhead = head\nshoulder.l = shoulder.l\nupper_arm.l = upper_arm.l\nforearm.l = forearm.l\nhand.l = hand.l\nshoulder.r = shoulder.r\nupper_arm.r = upper_arm.r\nforearm.r = forearm.r\nhand.r = hand.r\nthigh.l = thigh.l\nshin.l = shin.l\nfoot.l = foot.l\ntoe.l = toe.l\nthigh.r = thigh.r\nshin.r = shin.r\nfoot.r = foot.r\ntoe.r = toe.r\n", ekonte::source::FileId(0)).unwrap();
    let options = LibraryOptions {
        maps: vec![map],
        unit: Some(ekonte::mocap::LengthUnit::Metre),
        ..LibraryOptions::default()
    };
    let mut sources = SourceMap::new();
    let lib = load_library(&dir, humanoid(), &options, &mut sources);
    std::fs::remove_dir_all(&dir).ok();
    let lib = lib.unwrap_or_else(|d| panic!("{d:?}"));
    let c = &lib.clips[0];
    assert_eq!(c.labels.content.as_deref(), Some("wave"));
    assert_eq!(c.labels.style.as_deref(), Some("shy"));
    // Humanoid onto humanoid at the same height is the identity.
    let arm_out = c.clip.skeleton.joint("upper_arm.r").unwrap();
    for f in 0..10 {
        let want = clip.rotation(f, arm);
        let got = c.clip.rotation(f, arm_out);
        assert!(
            want.angle_to(&got) < 1e-6,
            "frame {f}: {}",
            want.angle_to(&got)
        );
    }
}
