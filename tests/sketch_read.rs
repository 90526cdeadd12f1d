//! Reading stick figures from SVG drawings: transforms, curves, labels and
//! label inference.

#[path = "sketch/support.rs"]
mod support;

use ekonte::board::{FigureSource, Stroke};
use std::path::Path;
use support::{assert_near, distance_to, limb, strokes};

/// Pixels per millimetre (CSS: 96 px per inch).
const K: f64 = 96.0 / 25.4;

/// The map from the user units of the group `mika` in `inkscape.svg` to panel
/// pixels: the root's `100mm` over `viewBox="0 0 100 125"`, the layer's
/// `translate(10,5)` and the group's `scale(0.5) translate(20,10)`.
fn mika(p: [f64; 2]) -> [f64; 2] {
    [
        K * (10.0 + 0.5 * (p[0] + 20.0)),
        K * (5.0 + 0.5 * (p[1] + 10.0)),
    ]
}

/// The same inside the legs' group, `rotate(180 60 120)`.
fn legs(p: [f64; 2]) -> [f64; 2] {
    mika([120.0 - p[0], 240.0 - p[1]])
}

/// Asserts that a stroke follows the curve `curve(t)`, t in [0, 1], within
/// half a pixel both ways, and starts and ends where it does.
fn assert_follows(stroke: &Stroke, curve: impl Fn(f64) -> [f64; 2]) {
    let dense: Vec<[f64; 2]> = (0..=2000).map(|i| curve(i as f64 / 2000.0)).collect();
    assert_near(
        stroke.points[0],
        dense[0],
        0.5,
        &format!("{} start", stroke.limb),
    );
    assert_near(
        *stroke.points.last().unwrap(),
        dense[2000],
        0.5,
        &format!("{} end", stroke.limb),
    );
    for q in &dense {
        let d = distance_to(*q, &stroke.points);
        assert!(
            d <= 0.5,
            "{}: curve point {q:?} is {d:.3} px from the stroke",
            stroke.limb
        );
    }
    for p in &stroke.points {
        let d = distance_to(*p, &dense);
        assert!(
            d <= 0.5,
            "{}: stroke point {p:?} is {d:.3} px off the curve",
            stroke.limb
        );
    }
}

fn lerp(a: [f64; 2], b: [f64; 2], t: f64) -> [f64; 2] {
    [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]
}

fn cubic(p: [[f64; 2]; 4], t: f64) -> [f64; 2] {
    let (a, b, c) = (
        lerp(p[0], p[1], t),
        lerp(p[1], p[2], t),
        lerp(p[2], p[3], t),
    );
    lerp(lerp(a, b, t), lerp(b, c, t), t)
}

fn polyline(p: &[[f64; 2]], t: f64) -> [f64; 2] {
    let n = p.len() - 1;
    let k = ((t * n as f64).floor() as usize).min(n - 1);
    lerp(p[k], p[k + 1], t * n as f64 - k as f64)
}

#[test]
fn inkscape_layers_transforms_and_curves() {
    let svg = std::fs::read_to_string("tests/sketch/inkscape.svg").unwrap();
    let s = strokes(&svg, Some("mika"));
    let mut names: Vec<&str> = s.iter().map(|s| s.limb.as_str()).collect();
    names.sort_unstable();
    // The hidden layer's `arm.l` and the one in <defs> are not read.
    assert_eq!(names, ["arm.l", "arm.r", "head", "leg.l", "leg.r", "spine"]);

    let spine = [[60.0, 120.0], [60.0, 100.0], [60.0, 80.0], [60.0, 60.0]].map(mika);
    assert_follows(limb(&s, "spine"), |t| cubic(spine, t));
    assert_near(
        limb(&s, "spine").points[0],
        [50.0 * K, 70.0 * K],
        0.5,
        "pelvis",
    );
    assert_follows(limb(&s, "head"), |t| {
        lerp(mika([60.0, 60.0]), mika([60.0, 40.0]), t)
    });
    let arm = [[60.0, 70.0], [75.0, 70.0], [85.0, 80.0], [90.0, 95.0]].map(mika);
    assert_follows(limb(&s, "arm.l"), |t| cubic(arm, t));
    // `A 30,30 0 0 0 30,100` from (60,70): a quarter circle about (60,100),
    // turning counter-clockwise on screen.
    assert_follows(limb(&s, "arm.r"), |t| {
        let a = -std::f64::consts::FRAC_PI_2 * (1.0 + t);
        mika([60.0 + 30.0 * a.cos(), 100.0 + 30.0 * a.sin()])
    });
    // A quadratic is a cubic with controls two thirds of the way to its control point.
    let (q0, q1, q2) = (legs([60.0, 120.0]), legs([55.0, 90.0]), legs([50.0, 60.0]));
    let leg = [q0, lerp(q0, q1, 2.0 / 3.0), lerp(q2, q1, 2.0 / 3.0), q2];
    assert_follows(limb(&s, "leg.l"), |t| cubic(leg, t));
    let leg_r = [[60.0, 120.0], [65.0, 90.0], [68.0, 60.0]].map(legs);
    assert_follows(limb(&s, "leg.r"), |t| polyline(&leg_r, t));
    // The rotation puts the legs below the pelvis.
    assert!(limb(&s, "leg.r").points[2][1] > limb(&s, "spine").points[0][1]);
}

#[test]
fn the_checker_puts_the_strokes_in_the_board() {
    let checked = ekonte::check::check_file(Path::new("tests/sketch/inkscape.ekonte"));
    let warned = match &checked.result {
        Ok(w) => w,
        Err(d) => panic!("{}", ekonte::diag::render(&checked.sources, d, false, 100)),
    };
    let board = &warned.value;
    assert!(board
        .inputs
        .iter()
        .any(|p| p.ends_with("tests/sketch/inkscape.svg")));
    let FigureSource::Sketch { strokes, id, .. } = &board.panels[0].figures[0].source else {
        panic!("not a sketch");
    };
    assert_eq!(id.as_deref(), Some("mika"));
    assert_eq!(strokes.len(), 6);
    let skeleton = &board.cast[0].skeleton;
    for s in strokes {
        assert_eq!(s.joints, skeleton.limb(&s.limb).unwrap().joints);
        let file = checked.sources.get(s.span.file);
        assert!(file.path.ends_with("inkscape.svg"));
        assert!(file.text[s.span.range()].starts_with('<'));
    }
    // The circle is not a stroke, and the warning points into the SVG.
    let w: Vec<_> = warned
        .warnings
        .iter()
        .filter(|d| d.code == "W0701")
        .collect();
    assert_eq!(w.len(), 1, "{:?}", warned.warnings);
    let span = w[0].span().unwrap();
    assert_eq!(
        &checked.sources.get(span.file).text[span.range()],
        "<circle"
    );
    let rendered = ekonte::diag::render(&checked.sources, &warned.warnings, false, 80);
    assert!(rendered.contains("inkscape.svg:55:7]"), "{rendered}");
}

/// The arabesque of the examples, read as drawn.
fn arabesque() -> String {
    std::fs::read_to_string("examples/panels/arabesque.svg").unwrap()
}

/// The SVG with the limbs' ids taken away.
fn without_ids(svg: &str) -> String {
    let mut out = svg.to_string();
    for name in ["spine", "head", "arm.l", "arm.r", "leg.l", "leg.r"] {
        let id = format!(" id=\"{name}\"");
        assert!(out.contains(&id), "the example has lost `{name}`");
        out = out.replace(&id, "");
    }
    out
}

fn summary(s: &[Stroke]) -> Vec<(String, Vec<[f64; 2]>)> {
    let mut v: Vec<_> = s
        .iter()
        .map(|s| (s.limb.clone(), s.points.clone()))
        .collect();
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

#[test]
fn infers_the_arabesque_without_its_labels() {
    let labelled = strokes(&arabesque(), Some("odette"));
    assert_eq!(labelled.len(), 6);
    let inferred = strokes(&without_ids(&arabesque()), Some("odette"));
    assert_eq!(summary(&inferred), summary(&labelled));
}

#[test]
fn infers_the_arabesque_tilted_and_drawn_backwards() {
    let tilt = |svg: &str| {
        svg.replace(
            "<g id=\"odette\"",
            "<g transform=\"rotate(20 200 280)\" id=\"odette\"",
        )
    };
    let backwards = |svg: &str| {
        svg.replace(
            "points=\"216,185 268,170 318,160\"",
            "points=\"318,160 268,170 216,185\"",
        )
        .replace(
            "points=\"200,280 210,228 219,176\"",
            "points=\"219,176 210,228 200,280\"",
        )
    };
    let labelled = strokes(&tilt(&arabesque()), Some("odette"));
    let inferred = strokes(
        &backwards(&tilt(&without_ids(&arabesque()))),
        Some("odette"),
    );
    assert_ne!(backwards(&arabesque()), arabesque());
    assert_eq!(summary(&inferred), summary(&labelled));
    // The spine still runs from the pelvis up.
    let spine = limb(&inferred, "spine");
    assert!(spine.points[0][1] > spine.points[2][1]);
}

#[test]
fn infers_hands_and_feet_of_a_figure_facing_the_viewer() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="400" height="500">
      <g id="mika">
        <polyline points="200,300 200,180"/>
        <polyline points="200,150 200,180"/>
        <polyline points="200,185 240,230 250,270"/>
        <line x1="255" y1="285" x2="250" y2="270"/>
        <polyline points="150,270 160,230 200,185"/>
        <polyline points="200,300 220,380 225,460"/>
        <path d="M 225 460 h 20"/>
        <polyline points="200,300 180,380 175,460"/>
        <path d="M 155 462 L 175 460"/>
      </g>
    </svg>"#;
    let s = strokes(svg, None);
    let mut names: Vec<&str> = s.iter().map(|s| s.limb.as_str()).collect();
    names.sort_unstable();
    assert_eq!(
        names,
        ["arm.l", "arm.r", "foot.l", "foot.r", "hand.l", "head", "leg.l", "leg.r", "spine"]
    );
    // The character's left is on the viewer's right.
    assert!(limb(&s, "arm.l").points[2][0] > 200.0);
    assert!(limb(&s, "leg.l").points[2][0] > 200.0);
    // Every stroke starts at its root.
    assert_eq!(limb(&s, "head").points[0], [200.0, 180.0]);
    assert_eq!(limb(&s, "hand.l").points[0], [250.0, 270.0]);
    assert_eq!(limb(&s, "arm.r").points[0], [200.0, 185.0]);
    assert_eq!(limb(&s, "foot.r").points[0], [175.0, 460.0]);
    assert_eq!(limb(&s, "spine").points[0], [200.0, 300.0]);
}

#[test]
fn labels_by_id_label_class_data_limb_and_duplicate_suffix() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"
        xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" viewBox="0 0 100 100">
      <g inkscape:label="mika">
        <line id="arm.l-3" x1="0" y1="0" x2="10" y2="0"/>
        <line id="path12" inkscape:label="arm.r" x1="0" y1="5" x2="10" y2="5"/>
        <line class="thick leg.l" x1="0" y1="10" x2="10" y2="10"/>
        <line id="x" data-limb="leg.r" class="arm.l" x1="0" y1="15" x2="10" y2="15"/>
        <line id="spine_2" x1="0" y1="20" x2="10" y2="30"/>
      </g>
    </svg>"#;
    let s = strokes(svg, Some("mika"));
    let by_y =
        |limb_name: &str| limb(&s, limb_name).points[0][1].min(limb(&s, limb_name).points[1][1]);
    assert_eq!(by_y("arm.l"), 0.0);
    assert_eq!(by_y("arm.r"), 5.0);
    assert_eq!(by_y("leg.l"), 10.0);
    assert_eq!(by_y("leg.r"), 15.0);
    assert_eq!(by_y("spine"), 20.0);
}

#[test]
fn nested_svg_viewports() {
    // The outer viewBox doubles; the inner <svg> at (10,10), 50×50, shows a
    // 100×100 viewBox: everything inside is halved, then doubled.
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="200" viewBox="0 0 100 100">
      <svg id="mika" x="10" y="10" width="50" height="50" viewBox="0 0 100 100">
        <polyline id="spine" points="50,100 50,0"/>
      </svg>
    </svg>"#;
    let s = strokes(svg, None);
    assert_eq!(limb(&s, "spine").points, [[70.0, 120.0], [70.0, 20.0]]);
}

#[test]
fn without_a_group_the_whole_drawing_is_the_figure() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100">
      <polyline id="spine" points="50,90 50,40"/>
      <g transform="translate(0,-10)"><line id="head" x1="50" y1="50" x2="50" y2="30"/></g>
      <defs><line id="head" x1="0" y1="0" x2="9" y2="9"/></defs>
    </svg>"#;
    let s = strokes(svg, None);
    assert_eq!(s.len(), 2);
    assert_eq!(limb(&s, "head").points, [[50.0, 40.0], [50.0, 20.0]]);
}

#[test]
fn an_unlabelled_path_is_one_stroke_per_subpath() {
    let d = "M200,300 V180 M200,180 V150 M200,185 L240,230 L250,270 M200,185 L160,230 L150,270 \
             M200,300 L220,380 L225,460 M200,300 L180,380 L175,460";
    let svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg"><g id="mika"><path d="{d}"/></g></svg>"#
    );
    let s = strokes(&svg, None);
    let mut names: Vec<&str> = s.iter().map(|s| s.limb.as_str()).collect();
    names.sort_unstable();
    assert_eq!(names, ["arm.l", "arm.r", "head", "leg.l", "leg.r", "spine"]);
    // Labelled, touching subpaths make one limb.
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"><g id="mika"><path id="spine" d="M0,100 V50 M0,50 V0"/></g></svg>"#;
    assert_eq!(
        limb(&strokes(svg, None), "spine").points,
        [[0.0, 100.0], [0.0, 50.0], [0.0, 0.0]]
    );
}

#[test]
fn chains_and_a_head_circle_are_read_from_a_sketch() {
    // A figure drawn the usual way: the body line drawn from the head down,
    // whole arms from the chest, whole legs from the pelvis, and the head
    // as a labelled circle; an unlabelled ellipse is decoration.
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"
        xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" width="400" height="500">
      <g id="mika">
        <polyline inkscape:label="body" points="200,140 201,180 202,230 200,300"/>
        <circle id="head" cx="200" cy="120" r="20"/>
        <polyline id="whole-arm.l" points="202,190 225,195 240,230 250,270"/>
        <path data-limb="whole-arm.r" d="M 202,190 L 178,195 L 160,230 L 150,270"/>
        <polyline class="whole-leg.l" points="200,300 215,380 220,460 240,465"/>
        <polyline id="whole-leg.r" points="200,300 185,380 180,460 160,465"/>
        <ellipse cx="50" cy="50" rx="10" ry="5"/>
      </g>
    </svg>"#;
    let s = strokes(svg, Some("mika"));
    assert_eq!(s.len(), 6, "{s:?}");
    // The body runs from the pelvis up.
    let body = limb(&s, "body");
    assert_eq!(body.points[0], [200.0, 300.0]);
    assert_eq!(body.joints.len(), 5);
    // The head is a closed stroke round the circle.
    let head = limb(&s, "head");
    assert!(head.points.len() >= 24, "{:?}", head.points);
    assert_near(head.points[0], *head.points.last().unwrap(), 1e-9, "closed");
    for p in &head.points {
        let r = (p[0] - 200.0).hypot(p[1] - 120.0);
        assert!((r - 20.0).abs() < 1e-6, "{p:?}");
    }
    assert_eq!(limb(&s, "whole-arm.l").points[0], [202.0, 190.0]);
    assert_eq!(limb(&s, "whole-leg.r").points[0], [200.0, 300.0]);
}
