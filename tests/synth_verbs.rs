//! Verbs in short panels between drawn keys: the verb's clip drives the
//! motion between the keys (a wave raises and moves the hand, a bow bends
//! the spine) while the drawn keys are still reached at the panels' starts.

use ekonte::animation::Animation;
use ekonte::board::Board;
use ekonte::pipeline::Pipeline;
use std::path::Path;

fn animate(text: &str) -> (Board, Animation) {
    let checked = ekonte::check::check_text(Path::new("t.ekonte"), text);
    let mut sources = checked.sources;
    let board = checked.result.expect("the storyboard checks").value;
    let out = Pipeline::new(None)
        .animate(&board, &mut sources)
        .expect("synthesises");
    (board, out.value)
}

/// The same standing figure, arms down, drawn in every panel.
const FIGURE: &str = "  mika draws {
    spine (300, 420) (300, 360) (301, 317)
    head (301, 317) (303, 260)
    arm.r (301, 325) (286, 372) (284, 420)
    arm.l (301, 325) (316, 372) (318, 420)
    leg.l (300, 420) (318, 500) (320, 580)
    leg.r (300, 420) (282, 500) (280, 580)
  }
";

/// Panels of 15, 30 and 15 frames with the figure drawn in each; `first`
/// and `second` are put into the first two panels (a verb, or nothing).
fn storyboard(first: &str, second: &str) -> String {
    format!(
        "fps 30\ncast {{\n  mika: humanoid(height: 1.7m)\n}}\n\
panel \"A\" 15 frames {{\n  camera full front\n  mika at (0m, 0m) facing front\n{first}\n{FIGURE}}}\n\
panel \"B\" 30 frames {{\n{second}\n{FIGURE}}}\n\
panel \"C\" 15 frames {{\n{FIGURE}}}\n"
    )
}

fn positions(board: &Board, anim: &Animation, k: usize) -> Vec<[f64; 3]> {
    let ch = &board.cast[0];
    anim.tracks[0].world_positions(&ch.skeleton, ch.height, k)
}

fn joint(board: &Board, name: &str) -> usize {
    board.cast[0]
        .skeleton
        .joint(name)
        .expect("a humanoid joint")
}

/// Over frames `a..b`: the highest either hand gets above its shoulder
/// (metres) and the longer of the two hands' paths.
fn hands(board: &Board, anim: &Animation, a: usize, b: usize) -> (f64, f64) {
    let sides = [("hand.l", "upper_arm.l"), ("hand.r", "upper_arm.r")];
    let mut above = f64::NEG_INFINITY;
    let mut path = 0.0f64;
    for (hand, shoulder) in sides {
        let (h, s) = (joint(board, hand), joint(board, shoulder));
        let mut length = 0.0;
        for k in a..b {
            let p = positions(board, anim, k);
            above = above.max(p[h][1] - p[s][1]);
            if k + 1 < b {
                let q = positions(board, anim, k + 1);
                length += (0..3)
                    .map(|i| (q[h][i] - p[h][i]).powi(2))
                    .sum::<f64>()
                    .sqrt();
            }
        }
        path = path.max(length);
    }
    (above, path)
}

/// The largest distance of any joint between two animations at frame `k`.
fn key_distance(board: &Board, x: &Animation, y: &Animation, k: usize) -> f64 {
    let (p, q) = (positions(board, x, k), positions(board, y, k));
    p.iter()
        .zip(&q)
        .map(|(a, b)| (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt())
        .fold(0.0, f64::max)
}

/// The keys at every panel start are those of the storyboard without verbs.
fn assert_keys_kept(board: &Board, with: &Animation, without: &Animation) {
    for panel in &board.panels {
        let k = panel.start_frame as usize;
        let d = key_distance(board, with, without, k);
        println!("key at frame {k}: {d:.4} m from the one without the verb");
        // The final passes (hinges, toes out of the floor, the body stood
        // on its soles, feet locked away from the keys) may move a key a
        // little: 3.2 cm at most here (2.2 cm before the stated facing
        // held these figures' undrawn hips), against under 2 cm before
        // them.
        assert!(d < 0.035, "the key at frame {k} moved {d} m");
    }
}

#[test]
fn a_wave_in_short_panels_between_drawn_keys_raises_and_moves_a_hand() {
    let (board, plain) = animate(&storyboard("", ""));
    for (at, text) in [
        ("30-frame panel B", storyboard("", "  mika waves")),
        ("15-frame panel A", storyboard("  mika waves", "")),
    ] {
        let (_, waved) = animate(&text);
        assert_ne!(plain, waved, "{at}: the wave changes nothing");
        let p = if at.contains("A") { 0 } else { 1 };
        let (a, b) = (
            board.panels[p].start_frame as usize,
            board.panels[p].end_frame as usize,
        );
        let (above0, path0) = hands(&board, &plain, a, b);
        let (above1, path1) = hands(&board, &waved, a, b);
        println!(
            "{at}: hand above shoulder {above0:.3} -> {above1:.3} m, hand path {path0:.3} -> {path1:.3} m"
        );
        assert!(
            above1 > 0.05,
            "{at}: the hand stays at {above1} m from the shoulder"
        );
        assert!(
            above0 < 0.0,
            "{at}: without the verb the hand is up ({above0})"
        );
        assert!(path1 > path0 + 0.5, "{at}: hand path {path0} -> {path1}");
        assert_keys_kept(&board, &waved, &plain);
    }
}

/// Over frames `a..b`, the farthest the head gets in front of the pelvis
/// (horizontally, metres).
fn lean(board: &Board, anim: &Animation, a: usize, b: usize) -> f64 {
    let (head, pelvis) = (joint(board, "head"), joint(board, "pelvis"));
    (a..b)
        .map(|k| {
            let p = positions(board, anim, k);
            (p[head][0] - p[pelvis][0]).hypot(p[head][2] - p[pelvis][2])
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_bow_in_a_short_panel_between_drawn_keys_bends_the_spine() {
    let (board, plain) = animate(&storyboard("", ""));
    let (_, bowed) = animate(&storyboard("", "  mika bows"));
    assert_ne!(plain, bowed);
    let (a, b) = (
        board.panels[1].start_frame as usize,
        board.panels[1].end_frame as usize,
    );
    let (l0, l1) = (lean(&board, &plain, a, b), lean(&board, &bowed, a, b));
    println!("head before the pelvis: {l0:.3} -> {l1:.3} m");
    assert!(l1 > l0 + 0.15, "lean {l0} -> {l1}");
    assert_keys_kept(&board, &bowed, &plain);
}
