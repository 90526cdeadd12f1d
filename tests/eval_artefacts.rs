//! `ekonte eval artefacts` on motion made by hand, where the answer is
//! known: a knee bent backwards, a pop, a drifting waiting character, a
//! bow that bends and one that does not, a body standing on the floor; and
//! a small part of the generated suite built with the default library.

use ekonte::animation::{Animation, Track};
use ekonte::board::Board;
use ekonte::eval::artefacts::{measure, LibraryReference, PanelArtefacts};
use ekonte::eval::artefacts_build::ArtefactBench;
use ekonte::eval::artefacts_suite::suite;
use ekonte::pipeline::Pipeline;
use nalgebra::{UnitQuaternion, Vector3};
use std::collections::HashMap;
use std::path::Path;

/// Two panels of 1 s: Mika waits in the first and bows in the second.
const BOARD: &str = "fps 30\ncast {\n  mika: humanoid(height: 1.70m)\n}\n\
panel \"Wait\" 1s {\n  mika at (0m, 0m) facing front\n}\n\
panel \"Bow\" 1s {\n  mika bows\n}\n";

fn board() -> Board {
    let checked = ekonte::check::check_text(Path::new("t.ekonte"), BOARD);
    checked.result.expect("the storyboard checks").value
}

/// Mika standing in the rest pose on the floor, every frame.
fn standing(board: &Board) -> Animation {
    let c = &board.cast[0];
    let joints = c.skeleton.joints.len();
    let frames = board.frames as usize;
    let pelvis = c.skeleton.rest_positions(c.height)[0];
    Animation {
        fps: board.fps,
        frames,
        tracks: vec![Track {
            character: 0,
            joints,
            root: vec![pelvis; frames],
            rotations: vec![[0.0, 0.0, 0.0, 1.0]; frames * joints],
        }],
        camera: Vec::new(),
    }
}

/// Sets joint `name`'s local rotation to `q` over `frames`.
fn rotate(
    board: &Board,
    anim: &mut Animation,
    name: &str,
    q: UnitQuaternion<f64>,
    frames: std::ops::Range<usize>,
) {
    let j = board.cast[0].skeleton.joint(name).expect("a joint");
    let t = &mut anim.tracks[0];
    for k in frames {
        let q = q.into_inner();
        t.rotations[k * t.joints + j] = [q.i, q.j, q.k, q.w];
    }
}

/// A reference allowing every joint 10 cm per frame.
fn reference(board: &Board) -> LibraryReference {
    LibraryReference {
        height: board.cast[0].height,
        pop_thresholds: board.cast[0]
            .skeleton
            .joints
            .iter()
            .map(|j| (j.name.clone(), 0.10))
            .collect::<HashMap<_, _>>(),
        verb_pop_thresholds: HashMap::new(),
        plant_slide_median_cm: 0.0,
        plants: 0,
    }
}

fn panels(board: &Board, anim: &Animation) -> Vec<PanelArtefacts> {
    measure(board, anim, &reference(board))
}

#[test]
fn a_still_rest_pose_has_no_artefacts_but_an_unbent_bow() {
    let board = board();
    let p = panels(&board, &standing(&board));
    assert_eq!(p.len(), 2);
    for panel in &p {
        assert_eq!(panel.hyperextension.frames, 0, "{panel:?}");
        assert!(panel.pops.is_empty(), "{panel:?}");
    }
    assert_eq!(p[0].drift_cm, Some(0.0));
    assert_eq!(p[1].drift_cm, None, "a bowing character is not waiting");
    assert_eq!(p[1].verbs.len(), 1);
    assert!(!p[1].verbs[0].visible, "{:?}", p[1].verbs);
}

#[test]
fn a_body_standing_in_the_rest_pose_is_on_the_floor_not_in_it() {
    let board = board();
    let p = panels(&board, &standing(&board));
    for panel in &p {
        assert!(panel.penetration_cm <= 1.0, "{panel:?}");
    }
}

#[test]
fn a_knee_bent_backwards_is_flagged_with_its_angle_and_time() {
    let board = board();
    let mut anim = standing(&board);
    let back = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), (-30.0f64).to_radians());
    rotate(&board, &mut anim, "shin.l", back, 10..20);
    let p = panels(&board, &anim);
    let h = &p[0].hyperextension;
    assert_eq!(h.frames, 10, "{h:?}");
    assert!((h.worst_deg - 30.0).abs() < 0.5, "{h:?}");
    assert_eq!(h.joint.as_deref(), Some("shin.l"));
    assert!((h.time.unwrap() - 10.0 / 30.0).abs() < 1e-9);
    // Bent the natural way it is no hyperextension.
    let mut anim = standing(&board);
    let bent = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 30f64.to_radians());
    rotate(&board, &mut anim, "shin.l", bent, 10..20);
    assert_eq!(panels(&board, &anim)[0].hyperextension.frames, 0);
}

#[test]
fn a_jump_of_the_whole_body_is_a_pop_and_a_drift() {
    let board = board();
    let mut anim = standing(&board);
    for k in 15..30 {
        anim.tracks[0].root[k][0] += 0.3;
    }
    let p = panels(&board, &anim);
    assert_eq!(p[0].pops.len(), 1, "{:?}", p[0].pops);
    assert!((p[0].pops[0].time - 0.5).abs() < 1e-9);
    assert!((p[0].pops[0].travel_cm - 30.0).abs() < 1e-6);
    assert!((p[0].drift_cm.unwrap() - 30.0).abs() < 1e-6);
    // The step back at the join to the second panel is a pop there.
    assert_eq!(p[1].pops.len(), 1, "{:?}", p[1].pops);
}

#[test]
fn a_bow_that_bends_the_trunk_forward_reads() {
    let board = board();
    let mut anim = standing(&board);
    let forward = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 40f64.to_radians());
    rotate(&board, &mut anim, "spine", forward, 40..50);
    let p = panels(&board, &anim);
    let bow = &p[1].verbs[0];
    assert!(bow.visible, "{bow:?}");
    assert!(bow.measured > 25.0 && bow.measured < 40.0, "{bow:?}");
}

#[test]
fn suite_cases_build_with_the_default_library_and_are_measured() {
    let mut bench = ArtefactBench::new(Pipeline::new(None), None);
    for name in ["bows-normal", "walk-then-stop"] {
        let case = suite()
            .into_iter()
            .find(|c| c.name == name)
            .expect("a case");
        let checked = ekonte::check::check_text(Path::new("suite.ekonte"), &case.text);
        let measured = bench.measure(name, checked).expect("builds");
        let s = &measured.summary;
        assert!(s.verbs >= 1, "{s:?}");
        assert!(s.plants >= 1 && s.slide_median_cm.is_finite(), "{s:?}");
        assert!(s.library_slide_median_cm.is_finite(), "{s:?}");
    }
}

#[test]
fn every_verb_of_the_dialogue_and_conductor_examples_reads_with_the_default_library() {
    // The dialogue's Ren walks in, waits and speaks (he holds still while
    // his line lasts); the conductor bows after a drawn pose with both
    // arms high (the bow's peak is a key, so it leans ≥ 25°).
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut bench = ArtefactBench::new(Pipeline::new(None), None);
    for name in ["dialogue", "conductor"] {
        let path = root.join("examples").join(format!("{name}.ekonte"));
        let checked = ekonte::check::check_file(&path);
        let measured = bench.measure(name, checked).expect("builds");
        for panel in &measured.panels {
            for verb in &panel.verbs {
                assert!(
                    verb.visible,
                    "{name}: {} in {:?}: {verb:?}",
                    panel.character, panel.panel
                );
            }
        }
    }
}
