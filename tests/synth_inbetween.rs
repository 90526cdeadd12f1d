//! Example-based in-betweening on real clips: keys hit exactly, no velocity
//! jump at keys, the spline fallback when the library lacks the motion, and
//! deterministic results.

#[path = "shared_data/mod.rs"]
mod shared_data;

use ekonte::eval::clip_adapter::{prepare, ClipInbetweener};
use ekonte::eval::inbetween::{bvh_files, read_clips, NamedClip};
use ekonte::mocap::posture::heading;
use ekonte::source::SourceMap;
use ekonte::synth::inbetween::synthesize;
use std::sync::OnceLock;

struct Fixture {
    model: ClipInbetweener,
    test: NamedClip,
}

/// A library of the DEV-TRAIN walks and the happy walk to fill, or `None`
/// (with a message) without the data.
fn fixture() -> Option<&'static Fixture> {
    static F: OnceLock<Option<Fixture>> = OnceLock::new();
    F.get_or_init(|| {
        let dir = shared_data::mocap("bandai-1")?;
        let dir = dir.as_path();
        let files = bvh_files(dir).expect("list");
        let pick = |f: &dyn Fn(&str) -> bool| -> Vec<_> {
            files
                .iter()
                .filter(|p| f(&p.file_stem().unwrap().to_string_lossy()))
                .cloned()
                .collect()
        };
        let dev_test = |s: &str| {
            ["happy", "tired", "proud"]
                .iter()
                .any(|x| s.contains(&format!("_{x}_")))
        };
        let train = pick(&|s| s.starts_with("dataset-1_walk_") && !dev_test(s));
        let test = pick(&|s| s == "dataset-1_walk_happy_001");
        let mut sources = SourceMap::default();
        let train = read_clips(&train, &mut sources).expect("train");
        let mut test = read_clips(&test, &mut sources).expect("test");
        let model = ClipInbetweener::train(&train).expect("train model");
        Some(Fixture {
            model,
            test: test.remove(0),
        })
    })
    .as_ref()
}

fn keys(frames: usize, gap: usize) -> Vec<usize> {
    (0..frames).step_by(gap + 1).collect()
}

#[test]
fn keys_are_hit_exactly() {
    let Some(fx) = fixture() else { return };
    let work = prepare(&fx.test.clip, fx.model.unit);
    let frames = keys(work.frames(), 30);
    let key_poses = fx.model.keys(&work, &frames);
    let out = synthesize(&fx.model.db, &key_poses, &fx.model.options).value;
    for (k, &f) in frames.iter().enumerate() {
        let row = out.theta.row(f - frames[0]);
        let (rotations, height) = fx.model.db.posture.decode_pose(row);
        for (j, q) in rotations.iter().enumerate().skip(1) {
            assert!(q.angle_to(&work.rotation(f, j)) < 1e-9, "key {k} joint {j}");
        }
        assert!((height - work.root_translation[f].y).abs() < 1e-9);
        let r = out.root[f - frames[0]];
        assert!((r.position.x - work.root_translation[f].x).abs() < 1e-9);
        assert!((r.position.y - work.root_translation[f].z).abs() < 1e-9);
        let psi = heading(&work.rotation(f, 0), &fx.model.db.posture.forward);
        let d = (r.heading - psi).rem_euclid(std::f64::consts::TAU);
        assert!(
            !(1e-9..=std::f64::consts::TAU - 1e-9).contains(&d),
            "key {k} heading"
        );
    }
    // The filled clip keeps the key frames untouched.
    let filled = fx.model.fill(&fx.test.clip, &frames);
    for &f in &frames {
        let (a, b) = (filled.global_pose(f), fx.test.clip.global_pose(f));
        for (p, q) in a.positions.iter().zip(&b.positions) {
            assert!((p - q).norm() < 1e-9);
        }
    }
}

/// Second differences of joint positions (cm per frame²): the velocity
/// change at each key of the filled motion must stay within twice
/// the largest one between keys, and below 3 cm/frame² (a jump of 0.9 m/s).
#[test]
fn no_velocity_jump_at_keys() {
    let Some(fx) = fixture() else { return };
    let frames = keys(fx.test.clip.frames(), 15);
    let filled = fx.model.fill(&fx.test.clip, &frames);
    let pos: Vec<_> = (0..filled.frames())
        .map(|f| filled.global_pose(f).positions)
        .collect();
    let accel = |f: usize| -> f64 {
        (0..pos[f].len())
            .map(|j| (pos[f + 1][j] - 2.0 * pos[f][j] + pos[f - 1][j]).norm())
            .sum::<f64>()
            / pos[f].len() as f64
    };
    let last = *frames.last().unwrap();
    let at_keys = frames[1..frames.len() - 1]
        .iter()
        .map(|&f| accel(f))
        .fold(0.0, f64::max);
    let between = (1..last)
        .filter(|f| !frames.contains(f))
        .map(accel)
        .fold(0.0, f64::max);
    eprintln!("mean joint acceleration: at keys ≤ {at_keys:.3}, between ≤ {between:.3} cm/frame²");
    assert!(at_keys <= 2.0 * between, "{at_keys} vs {between}");
    assert!(at_keys < 3.0, "{at_keys}");
}

#[test]
fn fallback_fires_when_no_clip_has_the_motion() {
    let Some(fx) = fixture() else { return };
    let work = prepare(&fx.test.clip, fx.model.unit);
    let frames = [0, 10, 20];
    let mut key_poses = fx.model.keys(&work, &frames);
    // No walk covers 20 m in a third of a second.
    key_poses[1].root.position.x += 20.0;
    key_poses[1].label = "panel \"Leap\"".into();
    let out = synthesize(&fx.model.db, &key_poses, &fx.model.options);
    assert!(out.value.pieces[0].is_none() && out.value.pieces[1].is_none());
    assert_eq!(out.warnings.len(), 2);
    assert!(out.warnings.iter().all(|w| w.code == "W0501"));
    assert!(
        out.warnings[0].message.contains("panel \"Leap\""),
        "{}",
        out.warnings[0].message
    );
    assert!(out.warnings[0].message.contains("frame 0"));
    // Still exact at the keys.
    let r = out.value.root[10];
    assert!((r.position.x - key_poses[1].root.position.x).abs() < 1e-9);
    // And the real keys need no fallback.
    let plain = synthesize(
        &fx.model.db,
        &fx.model.keys(&work, &frames),
        &fx.model.options,
    );
    assert!(plain.warnings.is_empty());
    assert!(plain.value.pieces.iter().all(|p| p.is_some()));
}

#[test]
fn results_are_deterministic() {
    let Some(fx) = fixture() else { return };
    let frames = keys(fx.test.clip.frames(), 30);
    let a = fx.model.fill(&fx.test.clip, &frames);
    let b = fx.model.fill(&fx.test.clip, &frames);
    assert_eq!(a, b);
}

#[test]
fn leg_ik_moves_the_toe_by_the_shift() {
    let Some(fx) = fixture() else { return };
    let legs = fx.model.legs.expect("legs");
    let mut work = prepare(&fx.test.clip, fx.model.unit);
    let before = work.global_pose(40);
    let shift = nalgebra::Vector3::new(0.03, 0.0, -0.02);
    for leg in &legs {
        ekonte::synth::contact::reach(&mut work, 40, leg, shift);
    }
    let after = work.global_pose(40);
    for leg in &legs {
        let moved = after.positions[leg.toe] - before.positions[leg.toe];
        eprintln!("toe moved {moved:?}");
        assert!((moved - shift).norm() < 2e-3, "{moved:?}");
        assert!(after.rotations[leg.ankle].angle_to(&before.rotations[leg.ankle]) < 1e-9);
    }
}
