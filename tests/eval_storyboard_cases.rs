//! `ekonte eval storyboard-cases` on two DEV-TRAIN clips: the cases read
//! back with the benchmark's reader, the truth is the clip's forward
//! kinematics, every exact point is the truth projected through the case's
//! own camera fields (the README's formulas), sketches have 8–12 points,
//! and the same seed writes the same bytes. Skips when `../shared` is absent
//! (fails instead when `EKONTE_REQUIRE_MOCAP` is set). The diagnostics for a
//! missing folder and a folder without clips need no data.

use ekonte::eval::storyboard::find_cases;
use ekonte::eval::storyboard_case::{read_case, Camera};
use ekonte::eval::storyboard_gen::{generate, GenConfig};
use ekonte::eval::storyboard_score::{read_truth, TRUTH_JOINTS};
use ekonte::eval::storyboard_slerp::read_clip;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

fn clips_dir() -> Option<PathBuf> {
    let dir = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../shared/mocap/bandai-1"
    ));
    if dir.join("dataset-1_bow_sad_001.bvh").is_file() {
        return Some(dir.to_path_buf());
    }
    if std::env::var_os("EKONTE_REQUIRE_MOCAP").is_some() {
        panic!(
            "EKONTE_REQUIRE_MOCAP is set but {} is absent",
            dir.display()
        );
    }
    eprintln!("skipping: Bandai clips not found at {}", dir.display());
    None
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ekonte-casegen-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn config(clips: &Path, out: &Path, seed: u64) -> GenConfig {
    GenConfig {
        clips: clips.to_path_buf(),
        out: out.to_path_buf(),
        styles: vec!["sad".into()],
        contents: vec!["walk".into(), "bow".into()],
        ns: vec![15, 30],
        seed,
        cameras_from: None,
    }
}

/// The README's pixel formulas, from the JSON camera fields alone.
fn project(c: &Camera, p: Vector3<f64>) -> [f64; 2] {
    let eye = Vector3::from(c.eye_m);
    let f = (Vector3::from(c.target_m) - eye).normalize();
    let x = f.cross(&Vector3::y()).normalize();
    let y = f.cross(&x);
    let d = p - eye;
    let (cx, cy, cz) = (x.dot(&d), y.dot(&d), f.dot(&d));
    match (c.vfov_deg, c.ortho_height_m) {
        (Some(v), _) => {
            let s = 180.0 / (v.to_radians() / 2.0).tan();
            [240.0 + s * cx / cz, 180.0 + s * cy / cz]
        }
        (None, Some(h)) => [240.0 + 360.0 / h * cx, 180.0 + 360.0 / h * cy],
        _ => panic!("a camera without a lens"),
    }
}

fn files(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    for sub in ["cases", "cases-track", "truth"] {
        let mut names: Vec<PathBuf> = std::fs::read_dir(dir.join(sub))
            .expect("output folder")
            .map(|e| e.expect("entry").path())
            .collect();
        names.sort();
        for p in names {
            let bytes = std::fs::read(&p).expect("file");
            out.push((p.strip_prefix(dir).expect("inside").to_path_buf(), bytes));
        }
    }
    out
}

#[test]
fn generated_cases_read_back_and_hold_the_clips_truth() {
    let Some(clips) = clips_dir() else { return };
    let out = temp("read");
    let summary = generate(&config(&clips, &out, 7)).expect("generates");
    assert_eq!(
        summary.clips,
        ["dataset-1_walk_sad_001", "dataset-1_bow_sad_001"]
    );
    assert_eq!(summary.cases, 2 * 2 * 2 * 2);
    let cases = find_cases(&out).expect("both index.json files");
    assert_eq!(cases.len(), 16);
    for file in &cases {
        let case = read_case(&file.path).expect("the reader takes the case");
        let meta = &case.meta;
        assert_eq!(meta.camera_mode, file.camera);
        let truth_path = file.path.parent().expect("folder").join(&meta.truth);
        let truth = read_truth(&truth_path).expect("the truth reads");
        let clip = read_clip(&clips.join(format!("{}.bvh", meta.clip))).expect("clip");
        assert_eq!(truth.positions.len(), clip.frames());
        assert_eq!(meta.frames, clip.frames());
        let starts: Vec<usize> = (0..clip.frames()).step_by(meta.n).collect();
        assert_eq!(meta.panel_frames, starts);
        assert_eq!(truth.panel_frames, starts);
        // The truth is the clip's forward kinematics, cm ÷ 100.
        let joints: Vec<usize> = TRUTH_JOINTS
            .iter()
            .map(|n| clip.skeleton.joint(n).expect("Bandai joint"))
            .collect();
        for f in [0, clip.frames() / 2, clip.frames() - 1] {
            let pose = clip.global_pose(f);
            for (j, &k) in joints.iter().enumerate() {
                let d = (truth.positions[f][j] - pose.positions[k] / 100.0).norm();
                assert!(d < 1e-12, "{} frame {f} joint {j}: {d}", meta.clip);
            }
        }
        assert_eq!(case.panels.len(), starts.len());
        for (panel, &s) in case.panels.iter().zip(&starts) {
            assert_eq!(panel.start_frame, s);
            assert_eq!(panel.duration_frames, meta.n.min(clip.frames() - s));
            let drawn = &panel.characters[0];
            let hips = truth.positions[s][0];
            assert!((drawn.stage.x_m - hips.x).abs() < 6e-5);
            assert!((drawn.stage.z_m - hips.z).abs() < 6e-5);
            for (name, stroke) in &drawn.figure.strokes {
                if case.variant == "exact" {
                    assert!(stroke.joints_marked && stroke.points.len() == 5, "{name}");
                    let chain: [&str; 5] = match name.as_str() {
                        "spine" => ["Hips", "Spine", "Chest", "Neck", "Head"],
                        "arm.l" => ["Chest", "Shoulder_L", "UpperArm_L", "LowerArm_L", "Hand_L"],
                        "arm.r" => ["Chest", "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R"],
                        "leg.l" => ["Hips", "UpperLeg_L", "LowerLeg_L", "Foot_L", "Toes_L"],
                        "leg.r" => ["Hips", "UpperLeg_R", "LowerLeg_R", "Foot_R", "Toes_R"],
                        other => panic!("unexpected stroke {other}"),
                    };
                    for (p, joint) in stroke.points.iter().zip(chain) {
                        let j = TRUTH_JOINTS
                            .iter()
                            .position(|n| *n == joint)
                            .expect("joint");
                        let q = project(&panel.camera, truth.positions[s][j]);
                        assert!(
                            (p[0] - q[0]).abs() < 6e-4 && (p[1] - q[1]).abs() < 6e-4,
                            "{} {name}: {p:?} vs {q:?}",
                            case.id
                        );
                    }
                } else {
                    assert!(!stroke.joints_marked);
                    assert!((8..=12).contains(&stroke.points.len()), "{name}");
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_same_seed_writes_the_same_bytes() {
    let Some(clips) = clips_dir() else { return };
    let (a, b, c) = (temp("a"), temp("b"), temp("c"));
    generate(&config(&clips, &a, 11)).expect("generates");
    generate(&config(&clips, &b, 11)).expect("generates");
    generate(&config(&clips, &c, 12)).expect("generates");
    let (fa, fb, fc) = (files(&a), files(&b), files(&c));
    assert_eq!(fa.len(), 16 + 2 + 8, "cases, indexes and truth files");
    assert!(fa == fb, "a seed must give identical bytes");
    let differ = fa.iter().zip(&fc).filter(|(x, y)| x != y).count();
    // Another seed redraws every case and both indexes (their seed); the
    // truth files do not change.
    assert_eq!(differ, 16 + 2, "{differ} files differ");
    for d in [a, b, c] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn a_missing_folder_and_a_folder_without_clips_are_diagnostics() {
    let out = temp("diag");
    let missing = config(Path::new("/nonexistent/ekonte-clips"), &out, 1);
    let err = generate(&missing).expect_err("no folder");
    assert_eq!(err[0].code, "E0860");
    let empty = temp("empty");
    std::fs::create_dir_all(&empty).expect("temp folder");
    std::fs::write(empty.join("notes.bvh"), "not a Bandai name").expect("file");
    let err = generate(&config(&empty, &out, 1)).expect_err("no clips");
    assert_eq!(err[0].code, "E0861");
    let _ = std::fs::remove_dir_all(&empty);
}
