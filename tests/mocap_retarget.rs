//! Retargeting real clips onto the humanoid: bone directions, end effectors
//! and the character of a walk survive.

mod common;

use common::{data_dir, gait, gait_named, humanoid, load, Gait};
use ekonte::mocap::{choose_stdlib_map, retarget, Clip, RetargetOptions};
use ekonte::skeleton::Skeleton;
use nalgebra::Vector3;

const BANDAI_WALK: &str = "bandai-1/dataset-1_walk_normal_001.bvh";
const CMU_WALK: &str = "cmu/131_01.bvh";
const CMU_SLOW_WALK: &str = "cmu/131_02.bvh";
/// CMU walks on Reallusion's Character Creator rig, retargeted through
/// `stdlib/retarget/cc.map`: one under a zero-offset `RL_BoneRoot` (02_01),
/// two rooted at `CC_Base_Hip` (06_01, 07_12: position channels relative
/// to the offset, and 07_12 starts with the converter's T-pose).
const CC_WALK: &str = "cmu-cc/002_01.bvh";
const CC_HIP_ROOTED_WALK: &str = "cmu-cc/006_01.bvh";

fn retargeted(source: &Clip, humanoid: &Skeleton) -> Clip {
    let names = source.skeleton.names();
    let map = choose_stdlib_map(names.iter().copied()).expect("a stdlib map fits");
    retarget(source, &map, humanoid, &RetargetOptions::default()).expect("retargets")
}

/// Pairs (humanoid joint, source joint) of mapped joints, by the stdlib map.
fn pairs(source: &Clip) -> Vec<(String, String)> {
    let names = source.skeleton.names();
    let map = choose_stdlib_map(names.iter().copied()).unwrap();
    names
        .iter()
        .filter_map(|n| Some((map.target_of(n)?.to_string(), n.to_string())))
        .collect()
}

/// Head-joint height above the ankles along the mapped chain, at frame 0: a
/// height measure both skeletons share.
fn body_height(clip: &Clip, chain: &[&str]) -> f64 {
    let pose = clip.global_pose(0);
    chain
        .windows(2)
        .map(|w| {
            let a = clip.skeleton.joint(w[0]).unwrap();
            let b = clip.skeleton.joint(w[1]).unwrap();
            (pose.positions[a] - pose.positions[b]).norm()
        })
        .sum()
}

fn check_clip(path: &str) -> Option<(Clip, Clip)> {
    let dir = data_dir()?;
    let source = load(&dir.join(path), 30.0);
    let humanoid = humanoid();
    let out = retargeted(&source, humanoid);
    assert_eq!(out.frames(), source.frames());
    let pairs = pairs(&source);
    let src = |h: &str| {
        pairs
            .iter()
            .find(|(t, _)| t == h)
            .map(|(_, s)| s.clone())
            .unwrap()
    };

    // Bones between two mapped joints point the same way in every frame.
    let bones: Vec<(&str, &str)> = vec![
        ("thigh.l", "shin.l"),
        ("shin.l", "foot.l"),
        ("thigh.r", "shin.r"),
        ("shin.r", "foot.r"),
        ("upper_arm.l", "forearm.l"),
        ("forearm.l", "hand.l"),
        ("upper_arm.r", "forearm.r"),
        ("forearm.r", "hand.r"),
        ("neck", "head"),
        ("foot.l", "toe.l"),
    ];
    let mut worst: f64 = 0.0;
    for f in 0..out.frames() {
        let hp = out.global_pose(f);
        let sp = source.global_pose(f);
        for (a, b) in &bones {
            let h = |n: &str| hp.positions[out.skeleton.joint(n).unwrap()];
            let s = |n: &str| sp.positions[source.skeleton.joint(&src(n)).unwrap()];
            let dh = (h(b) - h(a)).normalize();
            let ds = (s(b) - s(a)).normalize();
            worst = worst.max(dh.angle(&ds));
        }
    }
    assert!(worst < 1e-6, "{path}: bone direction off by {worst} rad");

    // Hands and feet land where the source's do: relative to the limb's
    // root in units of the limb's length (free of proportions), and relative
    // to the pelvis in units of body height.
    let limbs = [
        ("upper_arm.l", "forearm.l", "hand.l"),
        ("upper_arm.r", "forearm.r", "hand.r"),
        ("thigh.l", "shin.l", "foot.l"),
        ("thigh.r", "shin.r", "foot.r"),
    ];
    let chain = [
        "foot.l", "shin.l", "thigh.l", "pelvis", "spine", "chest", "neck", "head",
    ];
    let src_chain: Vec<String> = chain.iter().map(|n| src(n)).collect();
    let src_chain: Vec<&str> = src_chain.iter().map(String::as_str).collect();
    let (hh, sh) = (body_height(&out, &chain), body_height(&source, &src_chain));
    for (root, mid, end) in limbs {
        let (mut limb_sum, mut body_sum, mut body_max) = (0.0, 0.0, 0.0f64);
        for f in 0..out.frames() {
            let (hp, sp) = (out.global_pose(f), source.global_pose(f));
            let hj = |n: &str| hp.positions[out.skeleton.joint(n).unwrap()];
            let sj = |n: &str| sp.positions[source.skeleton.joint(&src(n)).unwrap()];
            let hl = (hj(mid) - hj(root)).norm() + (hj(end) - hj(mid)).norm();
            let sl = (sj(mid) - sj(root)).norm() + (sj(end) - sj(mid)).norm();
            let limb: Vector3<f64> = (hj(end) - hj(root)) / hl - (sj(end) - sj(root)) / sl;
            let body: Vector3<f64> = (hj(end) - hj("pelvis")) / hh - (sj(end) - sj("pelvis")) / sh;
            limb_sum += limb.norm();
            body_sum += body.norm();
            body_max = body_max.max(body.norm());
        }
        let (limb, body) = (
            limb_sum / out.frames() as f64,
            body_sum / out.frames() as f64,
        );
        eprintln!("{path}: {end} off by {limb:.4} limb lengths, {body:.3} body heights from the pelvis (max {body_max:.3})");
        // Not zero: the two bones of a limb split its length differently.
        assert!(limb < 0.05, "{path}: {end} off by {limb} limb lengths");
        // Proportions differ here too (CMU's collar bones start lower and its
        // arms are shorter), so this bound is loose.
        assert!(
            body < 0.15 && body_max < 0.2,
            "{path}: {end} off by {body} body heights"
        );
    }
    Some((source, out))
}

#[test]
fn bandai_walk_keeps_bones_and_end_effectors() {
    check_clip(BANDAI_WALK);
}

#[test]
fn cmu_walk_keeps_bones_and_end_effectors() {
    check_clip(CMU_WALK);
}

#[test]
fn character_creator_walks_keep_bones_and_end_effectors() {
    for path in [CC_WALK, CC_HIP_ROOTED_WALK] {
        let Some((source, out)) = check_clip(path) else {
            return;
        };
        let names = source.skeleton.names();
        assert_eq!(
            ekonte::mocap::choose_stdlib_map(names.iter().copied())
                .unwrap()
                .name,
            "cc"
        );
        // Standing on the floor: the lower toe touches it, the pelvis at a
        // walking height for a 1.75 m humanoid.
        let toe = |f: usize, n: &str| out.global_pose(f).positions[out.skeleton.joint(n).unwrap()];
        let lowest = (0..out.frames())
            .map(|f| toe(f, "toe.l").y.min(toe(f, "toe.r").y))
            .fold(f64::INFINITY, f64::min);
        let pelvis =
            (0..out.frames()).map(|f| toe(f, "pelvis").y).sum::<f64>() / out.frames() as f64;
        eprintln!("{path}: lowest toe {lowest:.3} m, mean pelvis {pelvis:.3} m");
        assert!(
            (-0.02..0.06).contains(&lowest),
            "{path}: lowest toe {lowest}"
        );
        assert!((0.85..1.05).contains(&pelvis), "{path}: pelvis {pelvis}");
        // Joint angles stay human: knees bend forward only, within 5° of
        // the humanoid's range.
        for f in 0..out.frames() {
            for knee in ["shin.l", "shin.r"] {
                let j = out.skeleton.joint(knee).unwrap();
                let (x, _, _) = out.rotation(f, j).euler_angles();
                let x = x.to_degrees();
                assert!(
                    (-5.0..155.0).contains(&x),
                    "{path}: {knee} {x:.1}° in frame {f}"
                );
            }
        }
    }
}

/// Gait of a clip before and after retargeting.
fn gaits(dir: &std::path::Path, path: &str, humanoid: &Skeleton) -> (Gait, Gait) {
    let source = load(&dir.join(path), 30.0);
    let out = retargeted(&source, humanoid);
    let pairs = pairs(&source);
    let name = |h: &str| {
        pairs
            .iter()
            .find(|(t, _)| t == h)
            .map(|(_, s)| s.clone())
            .unwrap()
    };
    let g = (gait_named(&source, &name), gait(&out));
    eprintln!("{path}:\n  source   {:?}\n  humanoid {:?}", g.0, g.1);
    g
}

fn within(x: f64, y: f64, tolerance: f64) -> bool {
    (x - y).abs() <= tolerance * x.abs().max(y.abs())
}

#[test]
fn retargeting_keeps_each_walks_gait() {
    let Some(dir) = data_dir() else { return };
    let humanoid = humanoid();
    for path in [
        BANDAI_WALK,
        CMU_WALK,
        CMU_SLOW_WALK,
        CC_WALK,
        CC_HIP_ROOTED_WALK,
    ] {
        let (source, out) = gaits(&dir, path, humanoid);
        assert!(out.strides >= 2, "{path}: {out:?}");
        assert!(
            within(source.thigh_swing_deg, out.thigh_swing_deg, 0.05),
            "{path}: {source:?} {out:?}"
        );
        assert!(
            within(source.step_per_leg, out.step_per_leg, 0.05),
            "{path}: {source:?} {out:?}"
        );
    }
}

/// Subject 131's walks are stylised: 131_01 takes normal-length steps with
/// very high knees, 131_02 swings its legs normally in short steps. Each is
/// compared with the Bandai walk on the measure where it walks normally.
#[test]
fn cmu_and_bandai_walks_look_alike_on_the_humanoid() {
    let Some(dir) = data_dir() else { return };
    let humanoid = humanoid();
    let (_, bandai) = gaits(&dir, BANDAI_WALK, humanoid);
    let (_, cmu) = gaits(&dir, CMU_WALK, humanoid);
    let (_, slow) = gaits(&dir, CMU_SLOW_WALK, humanoid);
    assert!(
        within(bandai.step_per_leg, cmu.step_per_leg, 0.25),
        "stride {bandai:?} vs {cmu:?}"
    );
    assert!(
        within(bandai.thigh_swing_deg, slow.thigh_swing_deg, 0.25),
        "leg swing {bandai:?} vs {slow:?}"
    );
}

/// The issue's check on one pair: some Bandai walk and the CMU walk
/// 131_01, both retargeted, are within 25 % of each other on leg swing and
/// on stride at once. 131_01 walks with high knees, so its partner is a
/// Bandai walk in a livelier style; every pair is printed.
#[test]
fn a_bandai_walk_and_the_cmu_walk_agree_on_swing_and_stride() {
    let Some(dir) = data_dir() else { return };
    let humanoid = humanoid();
    let (_, cmu) = gaits(&dir, CMU_WALK, humanoid);
    let mut names: Vec<String> = std::fs::read_dir(dir.join("bandai-1"))
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("dataset-1_walk_") && n.ends_with(".bvh"))
        .collect();
    names.sort();
    let mut matches = Vec::new();
    for n in &names {
        let (_, b) = gaits(&dir, &format!("bandai-1/{n}"), humanoid);
        let both = within(b.thigh_swing_deg, cmu.thigh_swing_deg, 0.25)
            && within(b.step_per_leg, cmu.step_per_leg, 0.25);
        eprintln!(
            "{n}: swing {:.1}° vs {:.1}°, step {:.3} vs {:.3}{}",
            b.thigh_swing_deg,
            cmu.thigh_swing_deg,
            b.step_per_leg,
            cmu.step_per_leg,
            if both {
                "  ← within 25 % on both"
            } else {
                ""
            }
        );
        if both {
            matches.push(n.clone());
        }
    }
    assert!(
        !matches.is_empty(),
        "no Bandai walk within 25 % of 131_01 on both measures"
    );
}
