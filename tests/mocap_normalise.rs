//! Units, frame rates and source quirks of the real data.

mod common;

use common::{data_dir, humanoid};
use ekonte::mocap::{
    apply_quirks, choose_stdlib_map, normalise, parse_bvh, read_bvh, retarget, rig, write_bvh,
    Clip, LengthUnit, NormaliseOptions, RetargetOptions,
};
use ekonte::source::{FileId, SourceMap};
use nalgebra::{UnitQuaternion, Vector3};

#[test]
fn units_and_rates_are_inferred() {
    let Some(dir) = data_dir() else { return };
    let cases = [
        ("cmu/131_01.bvh", LengthUnit::Cmu),
        ("cmu/131_02.bvh", LengthUnit::Cmu),
        ("cmu/scaled_131_03.bvh", LengthUnit::Metre),
        (
            "bandai-1/dataset-1_walk_normal_001.bvh",
            LengthUnit::Centimetre,
        ),
    ];
    let mut map = SourceMap::new();
    for (path, unit) in cases {
        let (_, mut clip) = read_bvh(&dir.join(path), &mut map).unwrap();
        apply_quirks(&mut clip);
        let options = NormaliseOptions {
            fps: Some(30.0),
            ..NormaliseOptions::default()
        };
        let (out, info) = normalise(&clip, &options).unwrap();
        assert_eq!(info.unit, unit, "{path}");
        assert!(
            (1.0..2.0).contains(&info.height),
            "{path}: {} m",
            info.height
        );
        assert!((out.fps() - 30.0).abs() < 1e-9);
        let duration = (clip.frames() - 1) as f64 * clip.frame_time;
        assert_eq!(
            out.frames(),
            (duration * 30.0 + 1e-6).floor() as usize + 1,
            "{path}"
        );
        // The pelvis stands at a human height in metres.
        let pelvis = out.root_translation[0].y;
        assert!((0.7..1.2).contains(&pelvis), "{path}: pelvis at {pelvis} m");
    }
}

#[test]
fn bandai_placeholder_root_motion_moves_into_the_pelvis() {
    let Some(dir) = data_dir() else { return };
    let mut map = SourceMap::new();
    // One of the four clips whose joint_Root carries the forward motion.
    let (_, clip) = read_bvh(
        &dir.join("bandai-1/dataset-1_walk_normal_002.bvh"),
        &mut map,
    )
    .unwrap();
    let root_travel = (clip.root_translation[clip.frames() - 1] - clip.root_translation[0]).norm();
    assert!(root_travel > 100.0, "joint_Root travels {root_travel} cm");
    let mut folded = clip.clone();
    assert!(apply_quirks(&mut folded));
    assert_eq!(folded.skeleton.joints[0].name, "Hips");
    assert_eq!(folded.joint_count(), clip.joint_count() - 1);
    for f in [0, clip.frames() / 2, clip.frames() - 1] {
        let (a, b) = (clip.global_pose(f), folded.global_pose(f));
        for j in 0..folded.joint_count() {
            assert!((a.positions[j + 1] - b.positions[j]).norm() < 1e-9);
            assert!(a.rotations[j + 1].angle_to(&b.rotations[j]) < 1e-9);
        }
    }
}

/// Clips of different actors have different skeletons, and import copes with
/// each. (The dataset's description speaks of eight actors; the offsets in
/// this copy, compared to 1e-4 cm, make five distinct skeletons.)
#[test]
fn bandai_actors_have_their_own_skeletons() {
    let Some(dir) = data_dir() else { return };
    let mut map = SourceMap::new();
    let mut skeletons: Vec<Vec<i64>> = Vec::new();
    for entry in std::fs::read_dir(dir.join("bandai-1")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "bvh") {
            continue;
        }
        let (_, clip) = read_bvh(&path, &mut map).unwrap();
        let key: Vec<i64> = clip
            .skeleton
            .joints
            .iter()
            .flat_map(|j| {
                j.offset
                    .iter()
                    .map(|v| (v * 1e4).round() as i64)
                    .collect::<Vec<_>>()
            })
            .collect();
        if !skeletons.contains(&key) {
            skeletons.push(key);
        }
    }
    eprintln!("bandai-1: {} distinct skeletons", skeletons.len());
    assert_eq!(skeletons.len(), 5);
}

#[test]
fn retargeted_motion_survives_bvh() {
    let Some(dir) = data_dir() else { return };
    let source = common::load(&dir.join("cmu/131_01.bvh"), 30.0);
    let names = source.skeleton.names();
    let map = choose_stdlib_map(names.iter().copied()).unwrap();
    let out = retarget(&source, &map, humanoid(), &RetargetOptions::default()).unwrap();
    let back = parse_bvh(&write_bvh(&out), FileId(0)).unwrap();
    for f in 0..out.frames() {
        assert!((out.root_translation[f] - back.root_translation[f]).norm() < 1e-6);
        for j in 0..out.joint_count() {
            assert!(out.rotation(f, j).angle_to(&back.rotation(f, j)) < 1e-6);
        }
    }
}

/// The humanoid with its joints renamed as a Mixamo rig names them.
fn mixamo_humanoid_clip() -> (Clip, Clip) {
    let rig = rig(humanoid(), 1.8);
    let mut clip = Clip::rest(rig.skeleton.clone(), 1.0 / 30.0, 20);
    let n = clip.joint_count();
    for f in 0..20 {
        let t = f as f64 / 20.0;
        for (name, axis, amount) in [
            ("thigh.l", Vector3::x_axis(), -0.6),
            ("shin.l", Vector3::x_axis(), 1.0),
            ("upper_arm.r", Vector3::z_axis(), 1.2),
            ("forearm.r", Vector3::y_axis(), 0.8),
            ("spine", Vector3::x_axis(), 0.3),
        ] {
            let j = clip.skeleton.joint(name).unwrap();
            clip.rotations[f * n + j] = UnitQuaternion::from_axis_angle(&axis, amount * t);
        }
        clip.rotations[f * n] = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.5 * t);
        clip.root_translation[f] += Vector3::new(0.1 * t, 0.0, 1.0 * t);
    }
    let mixamo = ekonte::mocap::stdlib_map("mixamo").unwrap();
    let mut renamed = clip.clone();
    for j in &mut renamed.skeleton.joints {
        let e = mixamo.entries.iter().find(|e| e.target == j.name).unwrap();
        j.name = format!("mixamorig:{}", e.source);
    }
    (clip, renamed)
}

#[test]
fn a_mixamo_rig_is_recognised_and_retargeted() {
    let (original, renamed) = mixamo_humanoid_clip();
    let names = renamed.skeleton.names();
    let map = choose_stdlib_map(names.iter().copied()).expect("mixamo map fits");
    assert_eq!(map.name, "mixamo");
    let out = retarget(&renamed, &map, humanoid(), &RetargetOptions { height: 1.8 }).unwrap();
    // A humanoid retargeted onto itself comes back unchanged (the first
    // frame stands straight, so the calibration is the identity).
    for f in 0..out.frames() {
        assert!(
            (out.root_translation[f] - original.root_translation[f]).norm() < 1e-6,
            "frame {f}"
        );
        for j in 0..out.joint_count() {
            let d = out.rotation(f, j).angle_to(&original.rotation(f, j));
            assert!(
                d < 1e-6,
                "frame {f} joint {}: {d}",
                out.skeleton.joints[j].name
            );
        }
    }
}

/// Forward kinematics reads every file's Euler order right: in its most
/// neutral frame the subject stands with the head above the pelvis above the
/// ankles, and the feet point the way the hips face.
#[test]
fn subjects_stand_upright_with_feet_forward() {
    let Some(dir) = data_dir() else { return };
    for path in [
        "cmu/131_01.bvh",
        "cmu/131_02.bvh",
        "cmu/scaled_131_03.bvh",
        "bandai-1/dataset-1_walk_normal_001.bvh",
        "bandai-1/dataset-1_bow_old_001.bvh",
    ] {
        let clip = common::load(&dir.join(path), 30.0);
        let names = clip.skeleton.names();
        let map = choose_stdlib_map(names.iter().copied()).unwrap();
        let joint = |h: &str| {
            let source = &map.entries.iter().find(|e| e.target == h).unwrap().source;
            clip.skeleton.joint(source).unwrap()
        };
        let pose = ekonte::mocap::retarget::neutral_pose(&clip, &map, humanoid())
            .unwrap()
            .pose;
        let at = |h: &str| pose.positions[joint(h)];
        assert!(at("head").y > at("pelvis").y + 0.3, "{path}");
        assert!(
            at("pelvis").y > at("foot.l").y + 0.5 && at("pelvis").y > at("foot.r").y + 0.5,
            "{path}"
        );
        let forward = (at("thigh.l") - at("thigh.r"))
            .cross(&Vector3::y())
            .normalize();
        for s in ["l", "r"] {
            let toe = at(&format!("toe.{s}")) - at(&format!("foot.{s}"));
            let toe = Vector3::new(toe.x, 0.0, toe.z).normalize();
            assert!(
                toe.dot(&forward) > 0.7,
                "{path}: foot.{s} points {toe:?}, hips face {forward:?}"
            );
        }
    }
}
