//! The storyboard sheet: an SVG with one row per panel showing its name and
//! time range, the drawing, the synthesised pose of every character at the
//! panel's first frame seen through the panel camera (with its shot and
//! angle named and its moves drawn as arrows, [`camera_marks`]) and from the
//! side, and the dialogue and directions.
//!
//! The output depends only on the Board and the Animation, with numbers
//! printed at a fixed precision, so it is deterministic.

pub mod camera_marks;
mod layout;
pub mod project;
pub mod svg;

use crate::animation::Animation;
use crate::board::{Board, FigureSource, Panel};
use layout::{Rect, BOX_H, BOX_W, ROW_H, TEXT_W, WIDTH};
use std::fmt::Write;
use svg::{escape, num};

/// The sheet of `board` animated by `anim`, as an SVG document.
pub fn sheet(board: &Board, anim: &Animation) -> String {
    let rows = board.panels.len().max(1);
    let height = layout::HEADER_H + ROW_H * rows as f64;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#,
        w = num(WIDTH),
        h = num(height)
    );
    let _ = writeln!(
        out,
        r##"<rect width="{}" height="{}" fill="#ffffff"/>"##,
        num(WIDTH),
        num(height)
    );
    let title = board.title.as_deref().unwrap_or("Untitled storyboard");
    let _ = writeln!(
        out,
        r#"<text x="8" y="18" font-size="16" font-weight="bold">{} ({} fps, {} s)</text>"#,
        escape(title),
        board.fps,
        num(board.duration)
    );
    let columns = [
        "drawing",
        "pose through the panel camera",
        "pose from the side",
        "dialogue and directions",
    ];
    for (rect, label) in layout::boxes(0.0).iter().zip(columns) {
        let _ = writeln!(
            out,
            r##"<text x="{}" y="{}" font-size="11" fill="#777777">{label}</text>"##,
            num(rect.x),
            num(layout::HEADER_H - 4.0)
        );
    }
    if board.panels.is_empty() {
        let _ = writeln!(
            out,
            r#"<text x="8" y="{}">No panels.</text>"#,
            num(layout::HEADER_H + 20.0)
        );
    }
    for (i, panel) in board.panels.iter().enumerate() {
        row(&mut out, board, anim, i, panel);
    }
    out.push_str("</svg>\n");
    out
}

/// One panel's row.
fn row(out: &mut String, board: &Board, anim: &Animation, i: usize, panel: &Panel) {
    let top = layout::HEADER_H + ROW_H * i as f64;
    let _ = writeln!(out, r#"<g class="panel" id="panel-{}">"#, i + 1);
    let _ = writeln!(
        out,
        r##"<line x1="0" y1="{y}" x2="{w}" y2="{y}" stroke="#999999"/>"##,
        y = num(top),
        w = num(WIDTH)
    );
    let name = panel
        .name
        .clone()
        .unwrap_or_else(|| format!("Panel {}", i + 1));
    let _ = writeln!(
        out,
        r#"<text x="8" y="{}" font-weight="bold">{}</text>"#,
        num(top + 20.0),
        escape(&name)
    );
    let _ = writeln!(
        out,
        r#"<text x="8" y="{}">{} s – {} s</text>"#,
        num(top + 38.0),
        num(panel.start),
        num(panel.end)
    );
    let _ = writeln!(
        out,
        r#"<text x="8" y="{}">frames {}–{}</text>"#,
        num(top + 54.0),
        panel.start_frame,
        panel.end_frame
    );
    for (k, l) in layout::wrap(&camera_marks::shot_words(panel), 130.0)
        .iter()
        .take(4)
        .enumerate()
    {
        let _ = writeln!(
            out,
            r##"<text class="shot" x="8" y="{}" fill="#2471a3">{}</text>"##,
            num(top + 76.0 + 15.0 * k as f64),
            escape(l)
        );
    }
    let boxes = layout::boxes(top);
    drawing(out, board, panel, boxes[0]);
    let frame = (panel.start_frame as usize).min(anim.frames.saturating_sub(1));
    let poses = project::poses(board, anim, frame);
    // Through the camera the animation has at the panel's first frame
    // (the framed one, following its subjects), else the panel's own.
    let lens = camera_marks::camera_at(anim, frame, i).unwrap_or_else(|| panel.camera.clone());
    let camera = project::through_camera(&lens, &poses, BOX_W / BOX_H);
    figures(out, &camera, boxes[1], "camera");
    camera_marks::moves(
        out,
        panel,
        i,
        &lens,
        anim,
        board.fps.max(1) as f64,
        boxes[1],
    );
    let side = project::from_side(&poses);
    figures(out, &side, boxes[2], "side");
    texts(out, board, panel, boxes[3].x, top);
    out.push_str("</g>\n");
}

/// The drawn strokes of every figure, in their canvas or fitted together
/// into `rect`.
fn drawing(out: &mut String, board: &Board, panel: &Panel, rect: Rect) {
    rect.frame(out, "drawing");
    let mut strokes: Vec<&[[f64; 2]]> = Vec::new();
    let mut poses: Vec<String> = Vec::new();
    for figure in &panel.figures {
        let who = board
            .cast
            .get(figure.character)
            .map_or("?", |c| c.name.as_str());
        match &figure.source {
            FigureSource::Strokes { strokes: s } | FigureSource::Sketch { strokes: s, .. } => {
                strokes.extend(s.iter().map(|s| s.points.as_slice()))
            }
            FigureSource::Pose { name, .. } => poses.push(format!("{who}: pose {name}")),
        }
    }
    // On a canvas the drawing is shown where it stands in the panel's
    // picture; without one the strokes are fitted to the box.
    let fit = match panel.canvas {
        Some([w, h]) => layout::Fit::new([[0.0, 0.0], [w, h]], rect),
        None => layout::Fit::new(strokes.iter().flat_map(|s| s.iter().copied()), rect),
    };
    rect.open(out);
    for s in &strokes {
        let points: Vec<String> = s
            .iter()
            .map(|&p| {
                let [x, y] = fit.map(p);
                format!("{},{}", num(x), num(y))
            })
            .collect();
        let _ = writeln!(
            out,
            r##"<polyline points="{}" fill="none" stroke="#222222" stroke-width="2" stroke-linecap="round"/>"##,
            points.join(" ")
        );
    }
    for (k, text) in poses.iter().enumerate() {
        let _ = writeln!(
            out,
            r##"<text x="6" y="{}" fill="#555555">{}</text>"##,
            num(16.0 + 14.0 * k as f64),
            escape(text)
        );
    }
    out.push_str("</svg>\n");
}

/// Projected stick figures, fitted into `rect` by their view's own frame.
fn figures(out: &mut String, view: &project::View, rect: Rect, class: &str) {
    rect.frame(out, class);
    rect.open(out);
    for figure in &view.figures {
        for &(a, b) in &figure.bones {
            let (Some(pa), Some(pb)) = (figure.points[a], figure.points[b]) else {
                continue;
            };
            let [x1, y1] = rect.local(pa);
            let [x2, y2] = rect.local(pb);
            let _ = writeln!(
                out,
                r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="2" stroke-linecap="round"/>"#,
                num(x1),
                num(y1),
                num(x2),
                num(y2),
                layout::color(figure.character)
            );
        }
    }
    if let Some(y) = view.floor {
        let [_, fy] = rect.local([0.0, y]);
        let _ = writeln!(
            out,
            r##"<line x1="0" y1="{y}" x2="{}" y2="{y}" stroke="#bbbbbb" stroke-dasharray="4 3"/>"##,
            num(rect.w),
            y = num(fy)
        );
    }
    out.push_str("</svg>\n");
}

/// Dialogue and directions, one line each, wrapped to the text column.
fn texts(out: &mut String, board: &Board, panel: &Panel, x: f64, top: f64) {
    let mut lines: Vec<(String, bool)> = Vec::new();
    for d in &panel.directions {
        for l in layout::wrap(d, TEXT_W) {
            lines.push((l, true));
        }
    }
    for line in &panel.dialogue {
        let who = board
            .cast
            .get(line.speaker)
            .map_or("?", |c| c.name.as_str());
        for l in layout::wrap(&format!("{who}: “{}”", line.text), TEXT_W) {
            lines.push((l, false));
        }
    }
    let max = ((ROW_H - 24.0) / 15.0) as usize;
    for (k, (text, direction)) in lines.iter().take(max).enumerate() {
        let style = if *direction {
            r##" font-style="italic" fill="#555555""##
        } else {
            ""
        };
        let _ = writeln!(
            out,
            r#"<text x="{}" y="{}"{style}>{}</text>"#,
            num(x),
            num(top + 22.0 + 15.0 * k as f64),
            escape(text)
        );
    }
}
