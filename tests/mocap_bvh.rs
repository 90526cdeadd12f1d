//! BVH reading and writing: real files, round trips and broken input.

use ekonte::mocap::{parse_bvh, read_bvh, write_bvh, Clip};
use ekonte::source::{FileId, SourceMap};
use std::path::{Path, PathBuf};

fn data_dir() -> Option<PathBuf> {
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/mocap"));
    if dir.is_dir() {
        Some(dir.to_path_buf())
    } else {
        eprintln!("skipping: mocap data not found at {}", dir.display());
        None
    }
}

fn bvh_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = ["bandai-1", "cmu"]
        .iter()
        .flat_map(|sub| std::fs::read_dir(dir.join(sub)).into_iter().flatten())
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "bvh"))
        .collect();
    files.sort();
    files
}

/// Largest difference between two clips: rotation angle (radians) or
/// translation distance (file units).
fn max_difference(a: &Clip, b: &Clip) -> f64 {
    assert_eq!(a.frames(), b.frames());
    assert_eq!(a.joint_count(), b.joint_count());
    let mut worst: f64 = (a.frame_time - b.frame_time).abs();
    for f in 0..a.frames() {
        for j in 0..a.joint_count() {
            worst = worst.max(a.rotation(f, j).angle_to(&b.rotation(f, j)));
            worst = worst.max((a.translation(f, j) - b.translation(f, j)).norm());
        }
    }
    for (ja, jb) in a.skeleton.joints.iter().zip(&b.skeleton.joints) {
        assert_eq!(ja.name, jb.name);
        assert_eq!(ja.parent, jb.parent);
        worst = worst.max((ja.offset - jb.offset).norm());
        assert_eq!(ja.end_sites.len(), jb.end_sites.len());
    }
    worst
}

#[test]
fn every_clip_imports() {
    let Some(dir) = data_dir() else { return };
    let files = bvh_files(&dir);
    assert_eq!(
        files.len(),
        177,
        "expected 174 Bandai Namco and 3 CMU clips"
    );
    let mut map = SourceMap::new();
    let mut frames = 0;
    for path in &files {
        let (_, clip) =
            read_bvh(path, &mut map).unwrap_or_else(|d| panic!("{}: {:?}", path.display(), d));
        assert!(clip.frames() > 0, "{}", path.display());
        frames += clip.frames();
    }
    eprintln!("read {} clips, {frames} frames", files.len());
}

#[test]
fn cmu_clips_have_their_own_skeleton_and_rate() {
    let Some(dir) = data_dir() else { return };
    let mut map = SourceMap::new();
    let (_, clip) = read_bvh(&dir.join("cmu/131_01.bvh"), &mut map).unwrap();
    assert_eq!(clip.joint_count(), 31);
    assert_eq!(clip.frames(), 994);
    assert!((clip.fps() - 120.0).abs() < 0.01);
    assert_eq!(clip.skeleton.joints[0].channels.len(), 6);
    assert_eq!(clip.skeleton.joints[1].channels.len(), 3);
}

#[test]
fn real_clips_survive_write_and_read() {
    let Some(dir) = data_dir() else { return };
    let mut map = SourceMap::new();
    for name in ["bandai-1/dataset-1_walk_normal_001.bvh", "cmu/131_02.bvh"] {
        let (_, clip) = read_bvh(&dir.join(name), &mut map).unwrap();
        let text = write_bvh(&clip);
        let back = parse_bvh(&text, FileId(0)).unwrap();
        let d = max_difference(&clip, &back);
        assert!(d < 1e-6, "{name}: difference {d}");
    }
}

const SMALL: &str = "HIERARCHY\r\nROOT Hips\r\n{\r\n\tOFFSET 0 0 0\r\n\tCHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation\r\n\tJOINT Leg\r\n\t{\r\n\t\tOFFSET 0 -1 0\r\n\t\tCHANNELS 3 Xrotation Zrotation Yrotation\r\n\t\tEnd Site\r\n\t\t{\r\n\t\t\tOFFSET 0 -1 0.5\r\n\t\t}\r\n\t}\r\n}\r\nMOTION\r\nFrames: 2\r\nFrame Time: 0.05\r\n1 2 3 10 20 30 40 50 60\r\n1 2 3 -170 89.9 45 0 0 0\r\n";

#[test]
fn tabs_crlf_and_any_order_round_trip() {
    let clip = parse_bvh(SMALL, FileId(0)).unwrap();
    assert_eq!(clip.frames(), 2);
    assert_eq!(clip.skeleton.joints[1].end_sites.len(), 1);
    assert!((clip.fps() - 20.0).abs() < 1e-9);
    let back = parse_bvh(&write_bvh(&clip), FileId(0)).unwrap();
    assert!(max_difference(&clip, &back) < 1e-6);
}

/// Parses `text` and returns the first diagnostic's code and 1-based line and column.
fn first_error(text: &str) -> (&'static str, usize, usize) {
    let mut map = SourceMap::new();
    let file = map.add("bad.bvh", text.to_string());
    let diags = parse_bvh(text, file).expect_err("should fail");
    let d = &diags[0];
    let span = d.span().expect("diagnostic has a span");
    let (line, col) = map.get(file).line_col(span.start as usize);
    (d.code, line, col)
}

#[test]
fn bad_input_is_located() {
    // A non-numeric value on the second frame line (line 20), fifth value.
    let text = SMALL.replace("1 2 3 -170", "1 2 3 x");
    assert_eq!(first_error(&text), ("E0503", 20, 7));
    // A frame line with a value missing.
    let text = SMALL.replace("40 50 60", "40 50");
    let (code, line, col) = first_error(&text);
    assert_eq!((code, line, col), ("E0509", 19, 1));
    // Truncated motion: the last frame is gone.
    let cut = &SMALL[..SMALL.find("1 2 3 -170").unwrap()];
    let (code, line, _) = first_error(cut);
    assert_eq!((code, line), ("E0508", 19));
    // An unknown channel name.
    let text = SMALL.replace(
        "Xrotation Zrotation Yrotation",
        "Xrotation Zrotaton Yrotation",
    );
    assert_eq!(first_error(&text), ("E0504", 9, 24));
    // A channel count that does not match the names.
    let text = SMALL.replace("CHANNELS 3", "CHANNELS 4");
    assert_eq!(first_error(&text).0, "E0504");
    // Hierarchy cut in the middle.
    let (code, _, _) = first_error(&SMALL[..SMALL.find("Leg").unwrap() + 8]);
    assert_eq!(code, "E0502");
    // Too many frames declared.
    let text = SMALL.replace("Frames: 2", "Frames: 5000000");
    assert_eq!(first_error(&text), ("E0507", 17, 9));
    // NaN and huge numbers.
    let text = SMALL.replace("40 50 60", "40 NaN 60");
    assert_eq!(first_error(&text).0, "E0510");
    let text = SMALL.replace("OFFSET 0 -1 0\r", "OFFSET 0 -1e300 0\r");
    assert_eq!(first_error(&text), ("E0510", 8, 12));
    // A frame line too many.
    let text = format!("{SMALL}0 0 0 0 0 0 0 0 0\r\n");
    assert_eq!(first_error(&text), ("E0511", 21, 1));
}

#[test]
fn too_many_joints_are_refused() {
    let mut text = String::from("HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 0\n");
    for i in 0..600 {
        text.push_str(&format!("JOINT j{i}\n{{\nOFFSET 0 1 0\nCHANNELS 0\n"));
    }
    assert_eq!(first_error(&text).0, "E0506");
}

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

        #[test]
        fn truncated_or_mangled_input_never_panics(cut in 0usize..SMALL.len(), pos in 0usize..SMALL.len(), byte in 0u8..128) {
            let _ = parse_bvh(&SMALL[..cut], FileId(0));
            let mut bytes = SMALL.as_bytes().to_vec();
            bytes[pos] = byte;
            let text = String::from_utf8_lossy(&bytes);
            let _ = parse_bvh(&text, FileId(0));
        }

        #[test]
        fn random_text_never_panics(s in "(HIERARCHY|ROOT|JOINT|End|Site|OFFSET|CHANNELS|MOTION|Frames:|Frame|Time:|[{}]|-?[0-9]{1,3}(\\.[0-9])?|Xrotation|Zposition|\\s|x){0,60}") {
            let _ = parse_bvh(&s, FileId(0));
        }
    }
}

#[test]
fn truncated_real_files_fail_cleanly() {
    let Some(dir) = data_dir() else { return };
    let text = std::fs::read_to_string(dir.join("cmu/131_02.bvh")).unwrap();
    let len = text.len();
    // Cuts inside the hierarchy, the header and the motion, never at a line end.
    for k in 1..40 {
        let mut cut = len * k / 41;
        while !text.is_char_boundary(cut) || text.as_bytes()[cut - 1].is_ascii_whitespace() {
            cut += 1;
        }
        let result = parse_bvh(&text[..cut], FileId(0));
        let diags = result.expect_err("a cut file is refused");
        assert!(diags[0].code.starts_with("E05"), "{:?}", diags[0]);
        assert!(diags[0].span().is_some());
    }
}

#[test]
fn limits_and_frame_times_are_enforced() {
    use ekonte::mocap::bvh_parse::parse_bvh_with;
    use ekonte::mocap::BvhLimits;
    let small = BvhLimits {
        max_bytes: 100,
        ..BvhLimits::default()
    };
    assert_eq!(
        parse_bvh_with(SMALL, FileId(0), &small).unwrap_err()[0].code,
        "E0501"
    );
    let few = BvhLimits {
        max_joints: 1,
        ..BvhLimits::default()
    };
    assert_eq!(first_error_with(SMALL, &few), ("E0506", 6, 2));
    let text = SMALL.replace("Frame Time: 0.05", "Frame Time: 0");
    assert_eq!(first_error(&text), ("E0512", 18, 13));
}

fn first_error_with(text: &str, limits: &ekonte::mocap::BvhLimits) -> (&'static str, usize, usize) {
    let mut map = SourceMap::new();
    let file = map.add("bad.bvh", text.to_string());
    let d = ekonte::mocap::bvh_parse::parse_bvh_with(text, file, limits)
        .unwrap_err()
        .remove(0);
    let (line, col) = map.get(file).line_col(d.span().unwrap().start as usize);
    (d.code, line, col)
}

#[test]
fn diagnostics_render_with_the_bvh_source() {
    let text = SMALL.replace("40 50 60", "40 50");
    let mut map = SourceMap::new();
    let file = map.add("walk.bvh", text.clone());
    let diags = parse_bvh(&text, file).unwrap_err();
    let out = ekonte::diag::render(&map, &diags, false, 100);
    assert!(out.contains("E0509"), "{out}");
    assert!(out.contains("walk.bvh:19:1"), "{out}");
    assert!(out.contains("expected 9 values"), "{out}");
}
