//! Helpers shared by the sketch tests.
#![allow(dead_code)]

use ekonte::board::Stroke;
use ekonte::diag::{Diagnostics, Warned};
use ekonte::sketch::{read_figure, Request};
use ekonte::source::{SourceMap, Span};

/// Reads the figure `group` (or, without one, the figure named `mika`) of an
/// SVG text for the stdlib humanoid; returns the source map too, so
/// diagnostics can be rendered.
pub fn read(
    svg: &str,
    group: Option<&str>,
) -> (SourceMap, Result<Warned<Vec<Stroke>>, Diagnostics>) {
    let mut sources = SourceMap::new();
    let board = sources.add("board.ekonte", "mika sketch \"figure.svg\"".to_string());
    let file = sources.add("figure.svg", svg.to_string());
    let result = read_figure(&Request {
        file,
        text: &sources.get(file).text,
        group,
        character: "mika",
        skeleton: ekonte::stdlib::humanoid(),
        reference: Span::new(board, 12, 24),
    });
    (sources, result)
}

/// The strokes of a figure that must read cleanly.
pub fn strokes(svg: &str, group: Option<&str>) -> Vec<Stroke> {
    match read(svg, group) {
        (_, Ok(w)) => w.value,
        (sources, Err(d)) => panic!("{}", ekonte::diag::render(&sources, &d, false, 100)),
    }
}

/// The codes of the diagnostics of a figure that must be refused.
pub fn error_codes(svg: &str, group: Option<&str>) -> Vec<&'static str> {
    match read(svg, group) {
        (_, Ok(w)) => panic!("expected an error, read {:?}", w.value),
        (_, Err(d)) => d.iter().map(|d| d.code).collect(),
    }
}

/// The stroke drawing `limb`.
pub fn limb<'a>(strokes: &'a [Stroke], limb: &str) -> &'a Stroke {
    strokes.iter().find(|s| s.limb == limb).unwrap_or_else(|| {
        panic!(
            "no stroke `{limb}` in {:?}",
            strokes.iter().map(|s| &s.limb).collect::<Vec<_>>()
        )
    })
}

/// The distance from `p` to a polyline.
pub fn distance_to(p: [f64; 2], line: &[[f64; 2]]) -> f64 {
    if line.len() == 1 {
        return (p[0] - line[0][0]).hypot(p[1] - line[0][1]);
    }
    line.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len2 = dx * dx + dy * dy;
            let t = if len2 > 0.0 {
                (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Asserts two points are within `tol` of each other.
pub fn assert_near(got: [f64; 2], want: [f64; 2], tol: f64, what: &str) {
    let d = (got[0] - want[0]).hypot(got[1] - want[1]);
    assert!(
        d <= tol,
        "{what}: got {got:?}, want {want:?} (off by {d:.3} px)"
    );
}
