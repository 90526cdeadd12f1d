//! Lifting a storyboard's drawn figures: poses projected through a panel
//! camera (as the storyboard sheet projects them) and written as strokes
//! come back; long strokes resample; overlong limbs, sketches and broken
//! figures are handled.

use ekonte::board::Board;
use ekonte::check::check_text;
use ekonte::diag::Diagnostic;
use ekonte::lift::board::frame::DrawingFrame;
use ekonte::lift::{
    board::lift_board_fitted, lift_board, lift_board_with, prior_from_clips, BoardLiftOptions,
    KeyPose, LiftSkeleton, PosePrior,
};
use ekonte::mocap::{load_library, Clip, Library, LibraryOptions};
use ekonte::sheet::project::{bones, through_camera, Pose};
use ekonte::skeleton::Skeleton;
use ekonte::source::SourceMap;
use nalgebra::{UnitQuaternion, Vector3};
use std::path::Path;
use std::sync::OnceLock;

/// The clip the test poses come from, left out of the prior.
const TEST_CLIP: &str = "walk_proud";
const WIDTH: f64 = 1280.0;
const HEIGHT: f64 = 720.0;
/// The library's humanoid height.
const CHARACTER_HEIGHT: f64 = 1.75;

/// The limbs drawn, together every joint of the humanoid.
const LIMBS: [&str; 13] = [
    "spine", "head", "collar.l", "collar.r", "arm.l", "arm.r", "hand.l", "hand.r", "hips", "leg.l",
    "leg.r", "foot.l", "foot.r",
];

fn humanoid() -> &'static Skeleton {
    ekonte::stdlib::humanoid()
}

/// The stdlib motion library (loaded once).
fn library() -> &'static Library {
    static LIBRARY: OnceLock<Library> = OnceLock::new();
    LIBRARY.get_or_init(|| {
        let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/stdlib/motions"));
        let mut sources = SourceMap::new();
        load_library(dir, humanoid(), &LibraryOptions::default(), &mut sources)
            .unwrap_or_else(|d| panic!("{d:#?}"))
    })
}

/// The clip of the library called `name`.
fn clip(name: &str) -> &'static Clip {
    &library()
        .clips
        .iter()
        .find(|c| c.name.contains(name))
        .unwrap_or_else(|| panic!("no clip {name}"))
        .clip
}

/// Frame `f` of the library clip `name`, turned by `yaw` and with the
/// pelvis at rest height above the stage point `(x, z)`.
fn library_pose(name: &str, f: usize, yaw: f64, x: f64, z: f64) -> KeyPose {
    let skeleton = humanoid();
    let clip = clip(name);
    let rotations = skeleton
        .joints
        .iter()
        .enumerate()
        .map(|(j, joint)| {
            let local = clip
                .skeleton
                .joint(&joint.name)
                .map_or_else(UnitQuaternion::identity, |i| clip.rotation(f, i));
            if j == 0 {
                UnitQuaternion::from_euler_angles(0.0, yaw, 0.0) * local
            } else {
                local
            }
        })
        .collect();
    let pelvis = skeleton.joints[0].offset[1] * CHARACTER_HEIGHT;
    KeyPose {
        panel: 0,
        character: 0,
        frame: 0,
        rotations,
        root: Vector3::new(x, pelvis, z),
        drawn: vec![true; skeleton.joints.len()],
        marked: vec![true; skeleton.joints.len()],
        confidence: 1.0,
        lengths: Vec::new(),
        drawn_lengths: Vec::new(),
    }
}

/// A storyboard of one panel with `camera`, mika standing at `at` (metres)
/// and the `draws` block `strokes` (empty: no drawing).
fn storyboard(camera: &str, at: [f64; 2], strokes: &str) -> String {
    let draws = if strokes.is_empty() {
        String::new()
    } else {
        format!("  mika draws {{\n{strokes}  }}\n")
    };
    format!(
        "cast {{\n  mika: humanoid(height: {CHARACTER_HEIGHT}m)\n}}\n\npanel \"One\" 1s {{\n  camera {camera}\n  mika at ({}m, {}m) facing right\n{draws}}}\n",
        at[0], at[1]
    )
}

fn board(text: &str) -> Board {
    let checked = check_text(Path::new("lift_board_test.ekonte"), text);
    match checked.result {
        Ok(w) => w.value,
        Err(d) => panic!("{text}\n{d:#?}"),
    }
}

/// The strokes of `limbs` drawing `pose` through the panel camera of
/// `board` into a WIDTH × HEIGHT picture, each point mapped by `pixel`.
/// `points(limb, chain)` gives the stroke's points from the chain's
/// pixels.
fn strokes(
    board: &Board,
    pose: &KeyPose,
    limbs: &[&str],
    pixel: impl Fn([f64; 2]) -> [f64; 2],
    points: impl Fn(&str, &[[f64; 2]]) -> Vec<[f64; 2]>,
) -> String {
    let skeleton = humanoid();
    let world: Vec<[f64; 3]> = pose
        .positions(skeleton, CHARACTER_HEIGHT)
        .iter()
        .map(|p| [p.x, p.y, p.z])
        .collect();
    let view = through_camera(
        &board.panels[0].camera,
        &[Pose {
            character: 0,
            joints: world,
            bones: bones(skeleton),
        }],
        WIDTH / HEIGHT,
    );
    let unit = &view.figures[0].points;
    let mut out = String::new();
    for limb in limbs {
        let chain: Vec<[f64; 2]> = skeleton
            .limb(limb)
            .expect("a humanoid limb")
            .joints
            .iter()
            .map(|&j| {
                let [u, v] = unit[j].expect("in front of the camera");
                pixel([u * WIDTH, v * HEIGHT])
            })
            .collect();
        let pts: Vec<String> = points(limb, &chain)
            .iter()
            .map(|[x, y]| format!("({x:.4}, {y:.4})"))
            .collect();
        out.push_str(&format!("    {limb} {}\n", pts.join(" ")));
    }
    out
}

fn one_to_one(_: &str, chain: &[[f64; 2]]) -> Vec<[f64; 2]> {
    chain.to_vec()
}

/// The storyboard text of `pose` drawn through `camera` with every limb.
fn drawn_text(
    camera: &str,
    pose: &KeyPose,
    pixel: impl Fn([f64; 2]) -> [f64; 2],
    points: impl Fn(&str, &[[f64; 2]]) -> Vec<[f64; 2]>,
) -> String {
    let at = [pose.root.x, pose.root.z];
    let empty = board(&storyboard(camera, at, ""));
    storyboard(camera, at, &strokes(&empty, pose, &LIMBS, pixel, points))
}

/// The board of `pose` drawn through `camera` with every limb.
fn drawn_board(
    camera: &str,
    pose: &KeyPose,
    pixel: impl Fn([f64; 2]) -> [f64; 2],
    points: impl Fn(&str, &[[f64; 2]]) -> Vec<[f64; 2]>,
) -> Board {
    let drawn = board(&drawn_text(camera, pose, pixel, points));
    let empty = board(&storyboard(camera, [pose.root.x, pose.root.z], ""));
    assert_eq!(drawn.panels[0].camera.eye, empty.panels[0].camera.eye);
    drawn
}

/// Mean, median and largest distance between the joints of two poses,
/// metres.
fn errors(a: &KeyPose, b: &KeyPose) -> (f64, f64, f64) {
    let pa = a.positions(humanoid(), CHARACTER_HEIGHT);
    let pb = b.positions(humanoid(), CHARACTER_HEIGHT);
    let mut d: Vec<f64> = pa.iter().zip(&pb).map(|(x, y)| (x - y).norm()).collect();
    d.sort_by(f64::total_cmp);
    (
        d.iter().sum::<f64>() / d.len() as f64,
        d[d.len() / 2],
        d[d.len() - 1],
    )
}

/// The test's bound: a mean joint error of 3 cm, half the joints within
/// 2.5 cm; a short end bone (a hand) may still flip in depth.
fn assert_close(what: &str, pose: &KeyPose, truth: &KeyPose) {
    let (mean, median, max) = errors(pose, truth);
    let root = (pose.root - truth.root).norm();
    eprintln!("{what}: mean {mean:.4} m, median {median:.4} m, max {max:.4} m, root {root:.4} m");
    assert!(mean < 0.03 && median < 0.025 && max < 0.2, "{what}");
    assert!(root < 0.01, "{what}: root {root}");
}

/// The pose prior of the stdlib motions but the proud walk the test poses
/// come from (built once).
fn prior() -> &'static PosePrior {
    static PRIOR: OnceLock<PosePrior> = OnceLock::new();
    PRIOR.get_or_init(|| {
        let clips: Vec<&Clip> = library()
            .clips
            .iter()
            .filter(|c| !c.name.contains(TEST_CLIP))
            .map(|c| &c.clip)
            .collect();
        let skeleton = LiftSkeleton::from_skeleton(humanoid(), CHARACTER_HEIGHT);
        prior_from_clips(&skeleton, &clips, 2)
    })
}

fn lift_one(board: &Board, frame: DrawingFrame) -> (KeyPose, Vec<Diagnostic>) {
    let options = BoardLiftOptions {
        frame,
        ..BoardLiftOptions::default()
    };
    let lifted = lift_board_with(board, Some(prior()), &options);
    assert_eq!(lifted.value.len(), 1, "{:#?}", lifted.warnings);
    (lifted.value[0].clone(), lifted.warnings)
}

const PERSPECTIVE: &str = "{ eye (2.2m, 1.5m, 4.5m) target (0.2m, 1.0m, -0.3m) fov 30deg }";
const ORTHOGRAPHIC: &str =
    "{ eye (2.2m, 1.5m, 4.5m) target (0.2m, 1.0m, -0.3m) orthographic 2.4m }";

#[test]
fn a_pose_drawn_in_the_panel_frame_comes_back() {
    let panel = DrawingFrame::Panel {
        width: WIDTH,
        height: HEIGHT,
    };
    for camera in [PERSPECTIVE, ORTHOGRAPHIC] {
        let truth = library_pose(TEST_CLIP, 12, 0.5, 0.2, -0.3);
        let board = drawn_board(camera, &truth, |p| p, one_to_one);
        let (pose, warnings) = lift_one(&board, panel);
        assert!(warnings.is_empty(), "{warnings:#?}");
        assert_close(&format!("panel frame, {camera}"), &pose, &truth);
        assert!(pose.drawn.iter().all(|&d| d));
        assert!(pose.confidence > 0.0 && pose.confidence <= 1.0);
    }
}

#[test]
fn a_pose_drawn_at_any_size_and_place_comes_back_fitted() {
    for camera in [PERSPECTIVE, ORTHOGRAPHIC] {
        let truth = library_pose(TEST_CLIP, 12, 0.5, 0.2, -0.3);
        let board = drawn_board(
            camera,
            &truth,
            |[x, y]| [0.4 * x + 37.0, 0.4 * y - 12.0],
            one_to_one,
        );
        let (pose, warnings) = lift_one(&board, DrawingFrame::Fitted);
        assert!(warnings.is_empty(), "{warnings:#?}");
        assert_close(&format!("fitted, {camera}"), &pose, &truth);
    }
}

/// `chain` (one pixel per joint) as a polyline of many points: each piece
/// between two joints cut into pieces in proportion to its pixel length.
fn many_points(_: &str, chain: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut out = vec![chain[0]];
    for w in chain.windows(2) {
        let steps = 1 + ((w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) / 3.0) as usize;
        for k in 1..=steps {
            let t = k as f64 / steps as f64;
            out.push([
                w[0][0] + (w[1][0] - w[0][0]) * t,
                w[0][1] + (w[1][1] - w[0][1]) * t,
            ]);
        }
    }
    out
}

#[test]
fn strokes_with_many_points_are_resampled_to_the_same_joints() {
    let truth = library_pose(TEST_CLIP, 12, 0.5, 0.2, -0.3);
    let few = drawn_board(PERSPECTIVE, &truth, |p| p, one_to_one);
    let many = drawn_board(PERSPECTIVE, &truth, |p| p, many_points);
    let count = |b: &Board| match &b.panels[0].figures[0].source {
        ekonte::board::FigureSource::Strokes { strokes } => {
            strokes.iter().map(|s| s.points.len()).sum::<usize>()
        }
        _ => 0,
    };
    assert!(count(&many) > 5 * count(&few));
    let (a, _) = lift_one(&few, DrawingFrame::Fitted);
    let (b, _) = lift_one(&many, DrawingFrame::Fitted);
    // The joints land on the polyline where the bone lengths put them: not
    // exactly on the drawn joints (a projected bone is shorter than its
    // share of the length), so the poses agree within a few centimetres.
    let (mean, _, _) = errors(&a, &b);
    let (to_truth, _, max) = errors(&b, &truth);
    eprintln!("few against many points: mean {mean:.4} m; many against the truth: mean {to_truth:.4} m, max {max:.4} m");
    assert!(mean < 0.05, "{mean}");
    assert!(to_truth < 0.04 && max < 0.2, "{to_truth} {max}");
}

#[test]
fn a_limb_drawn_too_long_is_reported_at_its_stroke() {
    let truth = library_pose(TEST_CLIP, 12, 0.5, 0.2, -0.3);
    // The left arm drawn 40 % longer from the shoulder.
    let longer = |limb: &str, chain: &[[f64; 2]]| -> Vec<[f64; 2]> {
        if limb != "arm.l" {
            return chain.to_vec();
        }
        let o = chain[0];
        chain
            .iter()
            .map(|p| [o[0] + 1.4 * (p[0] - o[0]), o[1] + 1.4 * (p[1] - o[1])])
            .collect()
    };
    for frame in [
        DrawingFrame::Fitted,
        DrawingFrame::Panel {
            width: WIDTH,
            height: HEIGHT,
        },
    ] {
        let board = drawn_board(PERSPECTIVE, &truth, |p| p, longer);
        let (_, warnings) = lift_one(&board, frame);
        let text = storyboard_text(&board);
        let w: Vec<&Diagnostic> = warnings.iter().filter(|d| d.code == "W0402").collect();
        assert_eq!(w.len(), 1, "{frame:?}: {warnings:#?}");
        let span = w[0].span().expect("located");
        assert!(
            text[span.range()].starts_with("arm.l"),
            "{}",
            &text[span.range()]
        );
        assert!(w[0].message.contains("arm.l") && w[0].message.contains('%'));
        assert!(w[0].help.as_deref().is_some_and(|h| h.contains("arms")));
        eprintln!("{frame:?}: {}", w[0].message);
    }
}

/// The text of the storyboard `board` was checked from.
fn storyboard_text(board: &Board) -> String {
    let strokes = match &board.panels[0].figures[0].source {
        ekonte::board::FigureSource::Strokes { strokes } => strokes,
        _ => panic!("strokes"),
    };
    // Rebuild the same text: the spans index into it.
    let at = board.panels[0].stage[0].position;
    let body: String = strokes
        .iter()
        .map(|s| {
            let pts: Vec<String> = s
                .points
                .iter()
                .map(|[x, y]| format!("({x:.4}, {y:.4})"))
                .collect();
            format!("    {} {}\n", s.limb, pts.join(" "))
        })
        .collect();
    storyboard(PERSPECTIVE, at, &body)
}

#[test]
fn the_ballet_example_with_its_svg_sketch_lifts_without_panic() {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/ballet.ekonte"
    ));
    let checked = ekonte::check::check_file(path);
    let board = checked.result.expect("the example checks").value;
    let lifted = lift_board(&board, Some(prior()));
    let panels: Vec<usize> = lifted.value.iter().map(|k| k.panel).collect();
    // Panel 0 is drawn in the storyboard, panel 1 is the SVG sketch; panel
    // 2 draws only the arms, placed as the previous drawing through the
    // same camera was.
    assert_eq!(panels, [0, 1, 2], "{:#?}", lifted.warnings);
    assert!(lifted.value[2].drawn.iter().filter(|&&d| d).count() == 6);
    assert!(!lifted.value[2].drawn[0]);
    let odette = &board.cast[0];
    for key in &lifted.value {
        let stage = board.panels[key.panel].stage[0].position;
        // On the floor where the stage puts her (the fit may slide the
        // pelvis a little in the picture).
        assert!((key.root.x - stage[0]).abs() < 0.05 && (key.root.z - stage[1]).abs() < 0.05);
        let positions = key.positions(&odette.skeleton, odette.height);
        assert!(positions.iter().all(|p| p.iter().all(|x| x.is_finite())));
        // Standing: the head above the pelvis, the feet below it.
        let head = odette.skeleton.joint("head").unwrap();
        let foot = odette.skeleton.joint("foot.l").unwrap();
        assert!(positions[head].y > key.root.y + 0.3, "{key:?}");
        assert!(positions[foot].y < key.root.y - 0.5, "{key:?}");
        assert_eq!(key.frame, board.panels[key.panel].start_frame);
    }
    // The arabesque raises the right leg behind: its foot well off the floor.
    let arabesque = lifted.value[1].positions(&odette.skeleton, odette.height);
    let foot_r = odette.skeleton.joint("foot.r").unwrap();
    assert!(arabesque[foot_r].y > 0.5, "{:?}", arabesque[foot_r]);
}

#[test]
fn a_figure_of_only_the_arms_is_placed_as_the_previous_drawing() {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/conductor.ekonte"
    ));
    let board = ekonte::check::check_file(path)
        .result
        .expect("the example checks")
        .value;
    let lifted = lift_board(&board, Some(prior()));
    let panels: Vec<usize> = lifted.value.iter().map(|k| k.panel).collect();
    assert_eq!(panels, [0, 2], "{:#?}", lifted.warnings);
    let maestro = &board.cast[0];
    let s = &maestro.skeleton;
    let cut_off = lifted.value[1].positions(s, maestro.height);
    // "Both hands stop high": above the shoulders.
    for (hand, shoulder) in [("hand.l", "upper_arm.l"), ("hand.r", "upper_arm.r")] {
        let (h, u) = (s.joint(hand).unwrap(), s.joint(shoulder).unwrap());
        assert!(cut_off[h].y > cut_off[u].y, "{hand}: {:?}", cut_off[h]);
    }
    // Standing about where the first drawing stood.
    let moved = lifted.value[1].root - lifted.value[0].root;
    assert!(moved.x.hypot(moved.z) < 0.1, "{moved:?}");
}

#[test]
fn named_poses_are_not_lifted() {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/dialogue.ekonte"
    ));
    let board = ekonte::check::check_file(path)
        .result
        .expect("the example checks")
        .value;
    let lifted = lift_board(&board, None);
    let drawn: usize = board
        .panels
        .iter()
        .flat_map(|p| &p.figures)
        .filter(|f| !matches!(f.source, ekonte::board::FigureSource::Pose { .. }))
        .count();
    assert_eq!(lifted.value.len(), drawn, "{:#?}", lifted.warnings);
    assert!(lifted.value.iter().all(|k| k.confidence > 0.0));
}

/// The warnings of lifting a one-panel storyboard drawn with `strokes`.
fn lift_strokes(strokes: &str, frame: DrawingFrame) -> (usize, Vec<Diagnostic>) {
    let board = board(&storyboard(PERSPECTIVE, [0.2, -0.3], strokes));
    let options = BoardLiftOptions {
        frame,
        ..BoardLiftOptions::default()
    };
    let lifted = lift_board_with(&board, None, &options);
    (lifted.value.len(), lifted.warnings)
}

#[test]
fn degenerate_figures_are_skipped_with_a_located_warning() {
    let panel = DrawingFrame::Panel {
        width: WIDTH,
        height: HEIGHT,
    };
    let cases = [
        (
            "    spine (5, 5) (5, 5) (5, 5) (5, 5)\n    leg.l (5, 5) (5, 5) (5, 5)\n",
            DrawingFrame::Fitted,
            "W0404",
        ),
        (
            "    spine (5, 5) (5, 5) (5, 5) (5, 5)\n",
            panel,
            "W0404",
        ),
        (
            "    spine (0, 9000000) (0, -9000000)\n    leg.l (0, 9000000) (-9000000, 9000000) (-9000000, -9000000)\n",
            panel,
            "W0404",
        ),
        (
            "    arm.l (210, 185) (190, 140) (185, 95)\n",
            DrawingFrame::Fitted,
            "W0405",
        ),
    ];
    for (strokes, frame, code) in cases {
        let (lifted, warnings) = lift_strokes(strokes, frame);
        assert_eq!(lifted, 0, "{strokes}");
        assert!(
            warnings
                .iter()
                .any(|d| d.code == code && d.span().is_some() && d.help.is_some()),
            "{strokes}: {warnings:#?}"
        );
    }
    // Fitted, a huge figure is only a big drawing: it lifts.
    let (lifted, warnings) = lift_strokes(
        "    spine (0, 9000000) (0, 6000000) (0, 3000000) (0, 0)\n    leg.l (0, 9000000) (0, 10000000) (0, 10000000)\n",
        DrawingFrame::Fitted,
    );
    assert_eq!(lifted, 1, "{warnings:#?}");
}

#[test]
fn a_character_behind_the_camera_is_not_lifted() {
    let text = storyboard(
        "{ eye (0m, 1.5m, -3m) target (0m, 1.5m, -6m) fov 30deg }",
        [0.0, 0.0],
        "    spine (0, 300) (0, 250) (0, 200) (0, 150)\n",
    );
    let lifted = lift_board(&board(&text), None);
    assert!(lifted.value.is_empty());
    assert_eq!(lifted.warnings.len(), 1, "{:#?}", lifted.warnings);
    assert_eq!(lifted.warnings[0].code, "W0406");
    assert_eq!(lifted.warnings[0].labels.len(), 2);
}

#[test]
fn a_limb_drawn_too_long_in_a_sketch_is_reported_in_the_svg() {
    let dir = std::env::temp_dir().join(format!("ekonte-lift-board-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    // A standing figure whose left arm is twice as long as the right.
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="400" height="500">
  <g id="mika">
    <polyline id="spine" points="200,280 200,170 200,140"/>
    <polyline id="head" points="200,140 200,100"/>
    <polyline id="arm.l" points="200,170 260,260 320,350"/>
    <polyline id="arm.r" points="200,170 175,210 165,250"/>
    <polyline id="leg.l" points="200,280 210,370 215,460"/>
    <polyline id="leg.r" points="200,280 190,370 185,460"/>
  </g>
</svg>
"#;
    std::fs::write(dir.join("mika.svg"), svg).expect("writes the sketch");
    let text = "cast {\n  mika: humanoid(height: 1.7m)\n}\n\npanel 1s {\n  camera full front\n  mika sketch \"mika.svg#mika\"\n}\n";
    let checked = check_text(&dir.join("sketch.ekonte"), text);
    let board = checked.result.as_ref().expect("checks").value.clone();
    let lifted = lift_board(&board, Some(prior()));
    assert_eq!(lifted.value.len(), 1, "{:#?}", lifted.warnings);
    let w: Vec<&Diagnostic> = lifted
        .warnings
        .iter()
        .filter(|d| d.code == "W0402")
        .collect();
    assert_eq!(w.len(), 1, "{:#?}", lifted.warnings);
    let span = w[0].span().expect("located");
    let file = checked.sources.get(span.file);
    assert!(file.path.ends_with("mika.svg"), "{:?}", file.path);
    assert!(
        file.text[span.range()].contains("arm.l"),
        "{}",
        &file.text[span.range()]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

mod random_figures {
    use super::*;
    use proptest::prelude::*;

    /// A coordinate: mostly panel-sized, sometimes far out or repeated.
    fn coordinate() -> impl Strategy<Value = f64> {
        prop_oneof![
            8 => 0.0..800.0f64,
            1 => -9.0e6..9.0e6f64,
            1 => Just(100.0),
        ]
    }

    fn stroke() -> impl Strategy<Value = String> {
        (
            prop::sample::select(LIMBS.to_vec()),
            prop::collection::vec((coordinate(), coordinate()), 2..7),
        )
            .prop_map(|(limb, points)| {
                let pts: Vec<String> = points
                    .iter()
                    .map(|(x, y)| format!("({x:.3}, {y:.3})"))
                    .collect();
                format!("    {limb} {}\n", pts.join(" "))
            })
    }

    fn camera() -> impl Strategy<Value = &'static str> {
        prop::sample::select(vec![
            PERSPECTIVE,
            ORTHOGRAPHIC,
            "full front",
            "close-up birds-eye",
            "{ eye (0m, 20m, 0m) target (0m, 0m, 0m) fov 10deg }",
            "{ eye (0.2m, 0.9m, -0.3m) target (0m, 0m, 0m) fov 120deg }",
        ])
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

        /// Whatever is drawn, lifting returns (poses with finite numbers
        /// and one rotation per joint, or located warnings), never panics.
        #[test]
        fn any_drawing_lifts_or_warns(
            strokes in prop::collection::vec(stroke(), 1..8),
            camera in camera(),
            panel in any::<bool>(),
        ) {
            // A limb drawn twice is an error of the checker, not ours.
            let mut seen = Vec::new();
            let strokes: Vec<String> = strokes
                .into_iter()
                .filter(|s| {
                    let limb = s.split_whitespace().next().unwrap_or("").to_string();
                    let fresh = !seen.contains(&limb);
                    seen.push(limb);
                    fresh
                })
                .collect();
            let text = storyboard(camera, [0.3, -0.2], &strokes.concat());
            let board = board(&text);
            let frame = if panel {
                DrawingFrame::Panel { width: WIDTH, height: HEIGHT }
            } else {
                DrawingFrame::Fitted
            };
            let options = BoardLiftOptions { frame, ..BoardLiftOptions::default() };
            let lifted = lift_board_with(&board, None, &options);
            for key in &lifted.value {
                prop_assert_eq!(key.rotations.len(), humanoid().joints.len());
                prop_assert!(key.root.iter().all(|x| x.is_finite()));
                prop_assert!(key.rotations.iter().all(|q| q.coords.iter().all(|x| x.is_finite())));
            }
            for d in &lifted.warnings {
                prop_assert!(d.span().is_some(), "{:?}", d);
            }
            prop_assert!(lifted.value.len() + lifted.warnings.len() >= 1);
        }
    }
}

/// A stick figure drawn the usual way: one body line from the pelvis to the
/// head, whole arms from the chest, whole legs from the pelvis to the toes,
/// and the head.
const CHAINS: [&str; 6] = [
    "body",
    "whole-arm.l",
    "whole-arm.r",
    "whole-leg.l",
    "whole-leg.r",
    "head",
];

/// The same joints (and the hands' and toes' ends), cut at the joints
/// into the humanoid's limbs.
const CUT: [&str; 12] = [
    "spine", "head", "collar.l", "collar.r", "arm.l", "arm.r", "hand.l", "hand.r", "leg.l",
    "leg.r", "foot.l", "foot.r",
];

/// The joints the chains draw.
const CHAIN_JOINTS: [&str; 22] = [
    "pelvis",
    "spine",
    "chest",
    "neck",
    "head",
    "head_end",
    "shoulder.l",
    "upper_arm.l",
    "forearm.l",
    "hand.l",
    "shoulder.r",
    "upper_arm.r",
    "forearm.r",
    "hand.r",
    "thigh.l",
    "shin.l",
    "foot.l",
    "toe.l",
    "thigh.r",
    "shin.r",
    "foot.r",
    "toe.r",
];

/// Mean distance (metres) between the `CHAIN_JOINTS` of two poses.
fn chain_error(a: &KeyPose, b: &KeyPose) -> f64 {
    let pa = a.positions(humanoid(), CHARACTER_HEIGHT);
    let pb = b.positions(humanoid(), CHARACTER_HEIGHT);
    let joints: Vec<usize> = CHAIN_JOINTS
        .iter()
        .map(|n| humanoid().joint(n).expect("a joint"))
        .collect();
    joints.iter().map(|&j| (pa[j] - pb[j]).norm()).sum::<f64>() / joints.len() as f64
}

/// `chain` as `n` points evenly spaced by arc length along its polyline,
/// both ends included: the joints between are not marked, as in a sketch.
fn evenly(n: usize) -> impl Fn(&str, &[[f64; 2]]) -> Vec<[f64; 2]> {
    move |limb, chain| {
        if limb == "head" {
            return chain.to_vec();
        }
        let mut arc = vec![0.0];
        for w in chain.windows(2) {
            let last = arc[arc.len() - 1];
            arc.push(last + (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]));
        }
        let total = arc[arc.len() - 1];
        (0..n)
            .map(|i| {
                let at = total * i as f64 / (n - 1) as f64;
                let k = arc.partition_point(|&a| a <= at).clamp(1, chain.len() - 1);
                let piece = (arc[k] - arc[k - 1]).max(f64::MIN_POSITIVE);
                let t = ((at - arc[k - 1]) / piece).clamp(0.0, 1.0);
                let (a, b) = (chain[k - 1], chain[k]);
                [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]
            })
            .collect()
    }
}

/// The board of `pose` drawn through `camera` with the strokes `limbs`.
fn board_with(
    camera: &str,
    pose: &KeyPose,
    limbs: &[&str],
    points: impl Fn(&str, &[[f64; 2]]) -> Vec<[f64; 2]>,
) -> Board {
    let at = [pose.root.x, pose.root.z];
    let empty = board(&storyboard(camera, at, ""));
    board(&storyboard(
        camera,
        at,
        &strokes(&empty, pose, limbs, |p| p, points),
    ))
}

#[test]
fn whole_chain_strokes_lift_like_strokes_cut_at_the_joints() {
    for camera in [PERSPECTIVE, ORTHOGRAPHIC] {
        let truth = library_pose(TEST_CLIP, 12, 0.5, 0.2, -0.3);
        let (cut, _) = lift_one(
            &board_with(camera, &truth, &CUT, one_to_one),
            DrawingFrame::Fitted,
        );
        // One point per joint: the joints are on the points.
        let marked = board_with(camera, &truth, &CHAINS, one_to_one);
        let (pose, warnings) = lift_one(&marked, DrawingFrame::Fitted);
        assert!(warnings.is_empty(), "{warnings:#?}");
        let (to_cut, to_truth) = (chain_error(&pose, &cut), chain_error(&pose, &truth));
        eprintln!("marked chains, {camera}: {to_cut:.4} m from the cut strokes, {to_truth:.4} m from the truth");
        assert!(to_cut < 0.03 && to_truth < 0.04, "{to_cut} {to_truth}");
        // 8 to 12 unmarked points along each chain, placed by arc length.
        for n in [8, 10, 12] {
            let sketch = board_with(camera, &truth, &CHAINS, evenly(n));
            let (pose, _) = lift_one(&sketch, DrawingFrame::Fitted);
            let (to_cut, to_truth) = (chain_error(&pose, &cut), chain_error(&pose, &truth));
            // The same strokes under the narrow limbs' names, as written
            // before there were chains.
            let at = [truth.root.x, truth.root.z];
            let empty = board(&storyboard(camera, at, ""));
            let narrow = strokes(&empty, &truth, &CHAINS[..5], |p| p, evenly(n))
                .replace("body ", "spine ")
                .replace("whole-", "");
            let (old, _) = lift_one(
                &board(&storyboard(camera, at, &narrow)),
                DrawingFrame::Fitted,
            );
            let before = chain_error(&old, &truth);
            eprintln!("{n} points per chain, {camera}: {to_cut:.4} m from the cut strokes, {to_truth:.4} m from the truth; under the limbs' names {before:.4} m");
            // Arc length in proportion to the 3D bone lengths misplaces the
            // joints next to bones foreshortened in the picture (the toes,
            // the hips, the collars): about 10 to 13 cm here, half the
            // error of the same strokes under the narrow limbs' names.
            assert!(to_cut < 0.15 && to_truth < 0.15, "{n}: {to_cut} {to_truth}");
            assert!(to_truth < 0.6 * before, "{n}: {to_truth} against {before}");
        }
    }
}

#[test]
fn a_head_drawn_as_a_circle_lifts_with_the_body_line() {
    let truth = library_pose(TEST_CLIP, 12, 0.5, 0.2, -0.3);
    let limbs = &CHAINS[..5];
    let empty = board(&storyboard(PERSPECTIVE, [0.2, -0.3], ""));
    let mut drawn = strokes(&empty, &truth, limbs, |p| p, one_to_one);
    // The head's circle over the drawn head bone.
    let head = strokes(&empty, &truth, &["head"], |p| p, one_to_one);
    let nums: Vec<f64> = head
        .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-'))
        .filter_map(|w| w.parse().ok())
        .collect();
    let (a, b) = ([nums[2], nums[3]], [nums[4], nums[5]]);
    let centre = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
    let r = (b[0] - a[0]).hypot(b[1] - a[1]) / 2.0;
    drawn.push_str(&format!(
        "    head circle ({:.3}, {:.3}) r {r:.3}px\n",
        centre[0], centre[1]
    ));
    let with_circle = board(&storyboard(PERSPECTIVE, [0.2, -0.3], &drawn));
    let (pose, _) = lift_one(&with_circle, DrawingFrame::Fitted);
    let to_truth = chain_error(&pose, &truth);
    eprintln!("chains and a head circle: {to_truth:.4} m from the truth");
    assert!(to_truth < 0.05, "{to_truth}");
}

/// The storyboard of `board_text` with `canvas WIDTHxHEIGHT` at the top.
fn on_canvas(text: &str) -> String {
    format!("canvas {WIDTH}x{HEIGHT}\n{text}")
}

#[test]
fn a_figure_on_a_canvas_is_read_through_the_panel_picture_and_keeps_its_body() {
    for camera in [PERSPECTIVE, ORTHOGRAPHIC] {
        let truth = library_pose(TEST_CLIP, 12, 0.5, 0.2, -0.3);
        let text = drawn_text(camera, &truth, |p| p, one_to_one);
        let plain = board(&text);
        let canvas = board(&on_canvas(&text));
        assert_eq!(plain.panels[0].canvas, None);
        assert_eq!(canvas.panels[0].canvas, Some([WIDTH, HEIGHT]));
        let options = BoardLiftOptions::default();
        // Without a canvas nothing is fitted: the board comes back as it was.
        let unfitted = lift_board_fitted(&plain, Some(prior()), None, &options).value;
        assert_eq!(unfitted.board, plain);
        // On the canvas: the pose comes back, and one drawing (too few to
        // fit a body by) leaves every bone within 10 % of its declared length.
        let fitted = lift_board_fitted(&canvas, Some(prior()), None, &options).value;
        assert_eq!(fitted.keys.len(), 1);
        assert_close(&format!("on a canvas, {camera}"), &fitted.keys[0], &truth);
        let declared = &canvas.cast[0].skeleton;
        let body = fitted.board.cast[0].skeleton.bone_lengths(1.0);
        for (j, (joint, b)) in declared
            .joints
            .iter()
            .zip(declared.bone_lengths(1.0))
            .enumerate()
            .skip(1)
        {
            let a = body[j];
            if b > 1e-9 {
                assert!(
                    (a / b - 1.0).abs() < 0.10,
                    "{camera}: {} fitted {a:.4} against {b:.4}",
                    joint.name
                );
            }
        }
    }
}

#[test]
fn a_drawing_that_contradicts_the_stated_facing_is_reported() {
    let truth = library_pose(TEST_CLIP, 12, 0.5, 0.2, -0.3);
    let text = drawn_text(PERSPECTIVE, &truth, |p| p, one_to_one);
    let codes = |text: &str| -> Vec<&'static str> {
        let lifted = lift_board_with(&board(text), Some(prior()), &BoardLiftOptions::default());
        assert_eq!(lifted.value.len(), 1);
        lifted.warnings.iter().map(|w| w.code).collect()
    };
    assert!(!codes(&text).contains(&"W0407"));
    let turned = text.replace("facing right", "facing left");
    assert_ne!(turned, text);
    assert!(codes(&turned).contains(&"W0407"), "{:?}", codes(&turned));
}

/// The walk example's first drawing: legs from the pelvis and arms from
/// the chest, so the hips and shoulders have no points of their own.
const STICK_FIGURE: &str = "cast {\n  mika: humanoid(height: 1.65m)\n}\n\
    panel \"Enter\" 2s {\n  camera full three-quarter on mika\n  mika at (-2m, 0m) facing right\n  mika draws {\n\
    spine (210, 300) (210, 240) (211, 205)\n    head (211, 205) (213, 155)\n\
    arm.l (211, 212) (192, 262) (180, 305)\n    arm.r (211, 212) (232, 262) (246, 302)\n\
    leg.l (210, 300) (200, 380) (195, 460)\n    leg.r (210, 300) (225, 380) (240, 455)\n  }\n}\n";

#[test]
fn a_stick_figure_with_limbs_from_one_point_faces_the_stated_way() {
    // The walk example's first drawing: legs from the pelvis and arms from
    // the chest leave the hips and shoulders without points of their own,
    // so the drawing shows no facing and the stated one must decide (it
    // was lifted 166° away before the neighbour search heard of it).
    let text = STICK_FIGURE;
    let lifted = lift_board_with(&board(text), Some(prior()), &BoardLiftOptions::default());
    assert_eq!(lifted.value.len(), 1);
    let codes: Vec<&str> = lifted.warnings.iter().map(|w| w.code).collect();
    assert!(!codes.contains(&"W0407"), "{:?}", lifted.warnings);
}

#[test]
fn a_stick_figure_that_shows_no_facing_is_lifted_facing_the_stated_way() {
    // Legs from the pelvis: the hips have no points of their own, so the
    // stated facing holds the hips' axis (the refinement's facing row);
    // the drawing, whose legs start at one point, still pulls it toward
    // a side view.
    let text = STICK_FIGURE;
    let board = board(text);
    let stated = board.panels[0].stage[0].facing;
    let joint = |name: &str| {
        humanoid()
            .joints
            .iter()
            .position(|j| j.name == name)
            .unwrap()
    };
    // Degrees between the lifted heading and the stated one.
    let off = |facing_sigma: f64| -> f64 {
        let mut options = BoardLiftOptions::default();
        options.lift.refine.facing_sigma = facing_sigma;
        let lifted = lift_board_with(&board, Some(prior()), &options);
        let p = lifted.value[0].positions(humanoid(), 1.65);
        let forward = (p[joint("thigh.l")] - p[joint("thigh.r")]).cross(&Vector3::y());
        let turn = forward.x.atan2(forward.z) - stated;
        (turn + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
    };
    let (held, free) = (off(0.05).to_degrees(), off(0.0).to_degrees());
    assert!(held.abs() < 25.0, "held {held:.1}° off");
    assert!(
        free.abs() > held.abs() + 20.0,
        "free {free:.1}°, held {held:.1}°"
    );
}
