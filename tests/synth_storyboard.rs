//! Storyboards animated from the default motion library: verbs follow their
//! clips with planted feet and reach the stage positions, named poses are
//! hit at their panels, styles change the motion and identity edits do not,
//! results are deterministic, and a verb without clips warns.

use ekonte::animation::Animation;
use ekonte::board::Board;
use ekonte::diag::Diagnostic;
use ekonte::pipeline::Pipeline;
use ekonte::source::SourceMap;
use std::path::Path;

fn board(text: &str) -> (Board, SourceMap) {
    let checked = ekonte::check::check_text(Path::new("t.ekonte"), text);
    let sources = checked.sources;
    let board = checked.result.expect("the storyboard checks").value;
    (board, sources)
}

fn animate(text: &str) -> (Board, Animation, Vec<Diagnostic>) {
    let (board, mut sources) = board(text);
    let out = Pipeline::new(None)
        .animate(&board, &mut sources)
        .expect("synthesises");
    (board, out.value, out.warnings)
}

fn positions(board: &Board, anim: &Animation, c: usize, k: usize) -> Vec<[f64; 3]> {
    let ch = &board.cast[c];
    anim.tracks[c].world_positions(&ch.skeleton, ch.height, k)
}

const WALK: &str = "fps 30\ncast {\n  mika: humanoid(height: 1.65m)\n}\n\
panel \"Stand\" 1s {\n  mika at (-2m, 0m) facing right\n}\n\
panel \"Cross\" 3s {\n  mika walks to (1.5m, 0m)\n}\n\
panel \"Stop\" 1s {\n  mika idles\n}\n";

#[test]
fn a_walk_reaches_its_target_with_alternating_planted_feet() {
    let (board, anim, warnings) = animate(WALK);
    assert!(warnings.is_empty(), "{warnings:?}");
    let skeleton = &board.cast[0].skeleton;
    let toes = [
        skeleton.joint("toe.l").unwrap(),
        skeleton.joint("toe.r").unwrap(),
    ];
    // At the end of the walk the pelvis is over the target.
    let end = board.panels[2].start_frame as usize;
    let pelvis = positions(&board, &anim, 0, end)[0];
    assert!(
        (pelvis[0] - 1.5).abs() < 0.05 && pelvis[2].abs() < 0.05,
        "{pelvis:?}"
    );
    // During the walk each foot is planted (slower than 0.15 m/s) for a
    // good share of the frames, and not both feet at all times.
    let (a, b) = (board.panels[1].start_frame as usize, end);
    let fps = board.fps as f64;
    let mut planted = [0usize; 2];
    let mut both = 0;
    for k in a..b - 1 {
        let p = positions(&board, &anim, 0, k);
        let q = positions(&board, &anim, 0, k + 1);
        let slow: Vec<bool> = toes
            .iter()
            .map(|&t| ((q[t][0] - p[t][0]).hypot(q[t][2] - p[t][2])) * fps < 0.15)
            .collect();
        for s in 0..2 {
            planted[s] += slow[s] as usize;
        }
        both += (slow[0] && slow[1]) as usize;
    }
    let n = (b - 1 - a) as f64;
    println!(
        "planted l {} r {} both {} of {n}",
        planted[0], planted[1], both
    );
    assert!(planted.iter().all(|&p| p as f64 > 0.2 * n), "{planted:?}");
    assert!((both as f64) < 0.5 * n, "{both}");
    // The feet stay on the floor: no toe below it by more than 3 cm.
    let lowest = (0..anim.frames)
        .flat_map(|k| {
            let p = positions(&board, &anim, 0, k);
            toes.map(|t| p[t][1])
        })
        .fold(f64::INFINITY, f64::min);
    println!("lowest toe {lowest:.4} m");
    assert!(lowest > -0.03, "a toe at {lowest}");
}

#[test]
fn a_named_pose_is_hit_at_its_panel() {
    let text = "fps 30\ncast {\n  a: humanoid(height: 1.7m)\n}\n\
panel 1s {\n  a at (0m, 0m)\n}\n\
panel \"Bow\" 1s {\n  a pose bow\n}\n\
panel 1s {\n  a idles\n}\n";
    let (board, anim, _) = animate(text);
    let ekonte::board::FigureSource::Pose { joints, .. } = &board.panels[1].figures[0].source
    else {
        panic!("a named pose");
    };
    let k = board.panels[1].start_frame as usize;
    let track = &anim.tracks[0];
    for r in joints.iter().filter(|r| r.joint > 0) {
        let want = ekonte::synth::keyframes::euler_xyz(r.angles);
        let [x, y, z, w] = track.rotation(k, r.joint);
        let got = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        assert!(
            got.angle_to(&want) < 1e-6,
            "joint {}: {}",
            r.joint,
            got.angle_to(&want)
        );
    }
}

#[test]
fn synthesis_is_deterministic_and_identity_styles_change_nothing() {
    let (_, a, _) = animate(WALK);
    let (_, b, _) = animate(WALK);
    assert_eq!(a, b);
    let identity = WALK.replace(
        "mika walks to",
        "style mika {\n    ic 1 gain 1\n    ic 2 offset 0\n  }\n  mika walks to",
    );
    let (_, c, _) = animate(&identity);
    let diff = a.tracks[0]
        .rotations
        .iter()
        .zip(&c.tracks[0].rotations)
        .flat_map(|(p, q)| p.iter().zip(q).map(|(x, y)| (x - y).abs()))
        .fold(0.0, f64::max);
    assert!(diff < 1e-9, "{diff}");
    let styled = WALK.replace("mika walks to", "style mika tired\n  mika walks to");
    let (_, d, _) = animate(&styled);
    assert_ne!(a.tracks[0].rotations, d.tracks[0].rotations);
}

#[test]
fn a_verb_without_clips_in_the_library_warns_at_the_action() {
    let dir = tempdir();
    for (name, text) in ekonte::stdlib::MOTIONS {
        if name.contains("_walk_") || name.contains("_idle_") {
            std::fs::write(dir.join(name), text).unwrap();
        }
    }
    let text = format!(
        "library \"{}\"\ncast {{\n  a: humanoid(height: 1.7m)\n}}\npanel 2s {{\n  a waves\n}}\n",
        dir.display()
    );
    let (_, _, warnings) = animate(&text);
    let w = warnings
        .iter()
        .find(|w| w.code == "W0502")
        .expect("a W0502 warning");
    assert!(w.message.contains("`wave`"), "{}", w.message);
    assert!(w.span().is_some());
    let _ = std::fs::remove_dir_all(&dir);
}

fn tempdir() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("ekonte-synth-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
