//! Every camera move of the examples ends within 1 % of its stated end
//! state (issue 14): at the move's last frame inside its panel, the camera
//! is the one before the move moved all the way (or, for a push in or pull
//! out, the panel's camera framed by the shot it goes to), within 1 % of
//! the distance from the eye to the target in position and 1 % in field
//! of view. Built by key-pose interpolation, which needs no motion library.

use ekonte::animation::CameraFrame;
use ekonte::board::{Board, MoveKind, Projection};
use ekonte::framing::{camera_track, follow, moves};
use nalgebra::Vector3;

fn fov(c: &CameraFrame) -> f64 {
    match c.projection {
        Projection::Perspective { fov_y } => fov_y,
        Projection::Orthographic { height } => height,
    }
}

/// The relative difference of two cameras: of eyes and targets over the
/// eye–target distance, and of fields of view.
fn difference(got: &CameraFrame, want: &CameraFrame) -> f64 {
    let reach = (Vector3::from(want.target) - Vector3::from(want.eye))
        .norm()
        .max(1e-6);
    let eye = (Vector3::from(got.eye) - Vector3::from(want.eye)).norm() / reach;
    let target = (Vector3::from(got.target) - Vector3::from(want.target)).norm() / reach;
    let lens = (fov(got) - fov(want)).abs() / fov(want).abs().max(1e-9);
    eye.max(target).max(lens)
}

/// The (panel, move, difference) of every move of `board`.
fn end_states(board: &Board) -> Vec<(String, String, f64)> {
    let anim = ekonte::synth::interpolate(board).expect("interpolates");
    let fps = board.fps as f64;
    let mut out = Vec::new();
    for (p, panel) in board.panels.iter().enumerate() {
        for (k, m) in panel.moves.iter().enumerate() {
            let last = panel.end_frame as usize - 1;
            let f =
                (panel.start_frame as usize + ((m.from + m.over) * fps).round() as usize).min(last);
            let with = |n: usize| {
                let mut b = board.clone();
                b.panels[p].moves.truncate(n);
                camera_track(&b, &anim)[f]
            };
            let got = with(k + 1);
            let want = match &m.kind {
                MoveKind::Reframe { shot, extent } => {
                    let framing = panel.framing.clone().expect("a push is framed");
                    let other = ekonte::board::Framing {
                        shot: shot.clone(),
                        extent: *extent,
                        ..framing
                    };
                    follow::framed_track(board, &anim, p, &other)[f - panel.start_frame as usize]
                }
                kind => moves::moved(&with(k), kind, 1.0, None),
            };
            out.push((
                panel.name.clone().unwrap_or_default(),
                format!("{:?}", m.kind),
                difference(&got, &want),
            ));
        }
    }
    out
}

#[test]
fn every_move_of_the_examples_ends_within_one_percent_of_its_end_state() {
    let mut seen = 0;
    let mut paths: Vec<_> = std::fs::read_dir("examples")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ekonte"))
        .collect();
    paths.sort();
    for path in paths {
        let checked = ekonte::check::check_file(&path);
        let board = checked.result.expect("the example checks").value;
        let mut moved = 0;
        for (panel, kind, d) in end_states(&board) {
            assert!(
                d <= 0.01,
                "{}: \"{panel}\" {kind}: {:.3} % off",
                path.display(),
                100.0 * d
            );
            moved += 1;
        }
        assert!(moved >= 1, "{} has no camera move", path.display());
        seen += moved;
    }
    assert!(seen >= 5, "{seen} moves");
}
