//! The camera on the sheet (issue 14): each panel's shot and angle in
//! words, and each camera move drawn over the picture through the panel
//! camera as a storyboard artist draws it — the frame the move ends on,
//! outlined where it lies in the panel's first picture, and an arrow from
//! the picture's centre to that frame's centre (from the corners for a
//! push in, a pull out or a zoom, which keep the centre).

use super::layout::Rect;
use super::svg::{escape, num};
use crate::animation::{Animation, CameraFrame};
use crate::board::{Camera, MoveKind, Panel, Projection};
use nalgebra::Vector3;
use std::fmt::Write;

/// The colour of the move marks.
const MARK: &str = "#c0392b";

/// A move in words, as written: `pushes in to close-up`, `pans left 30°`;
/// a reframing is a push in when it goes to a tighter shot than `from`
/// (the panel's), a pull out when to a looser one.
pub fn move_words_from(kind: &MoveKind, from: Option<&str>) -> String {
    let rank = |s: &str| {
        crate::framing::shots::BODY_SHOTS
            .iter()
            .position(|b| b.name == s)
    };
    match (kind, from.and_then(rank)) {
        (MoveKind::Reframe { shot, .. }, Some(a)) => match rank(shot) {
            Some(b) if b < a => format!("pushes in to {shot}"),
            Some(b) if b > a => format!("pulls out to {shot}"),
            _ => move_words(kind),
        },
        _ => move_words(kind),
    }
}

/// A move in words without the shot it starts from.
pub fn move_words(kind: &MoveKind) -> String {
    let deg = |a: f64| format!("{}°", num(a.to_degrees()));
    let m = |d: f64| format!("{} m", num(d));
    match kind {
        MoveKind::Reframe { shot, .. } => format!("reframes to {shot}"),
        MoveKind::Pan { angle } => format!(
            "pans {} {}",
            if *angle >= 0.0 { "left" } else { "right" },
            deg(angle.abs())
        ),
        MoveKind::Tilt { angle } => format!(
            "tilts {} {}",
            if *angle >= 0.0 { "up" } else { "down" },
            deg(angle.abs())
        ),
        MoveKind::Dolly { distance } => format!(
            "dollies {} {}",
            if *distance >= 0.0 { "in" } else { "out" },
            m(distance.abs())
        ),
        MoveKind::DollyTo { point } => format!(
            "dollies to ({}, {}, {})",
            m(point[0]),
            m(point[1]),
            m(point[2])
        ),
        MoveKind::Truck { distance } => format!(
            "trucks {} {}",
            if *distance >= 0.0 { "right" } else { "left" },
            m(distance.abs())
        ),
        MoveKind::Crane { distance } => format!(
            "cranes {} {}",
            if *distance >= 0.0 { "up" } else { "down" },
            m(distance.abs())
        ),
        MoveKind::Zoom { fov_y } => format!("zooms to {} mm", num(12.0 / (fov_y / 2.0).tan())),
        MoveKind::Orbit { angle } => format!(
            "orbits {} {}",
            if *angle >= 0.0 { "left" } else { "right" },
            deg(angle.abs())
        ),
    }
}

/// The panel camera's shot and angle in words: the preset as written,
/// or the lens of an explicit camera.
pub fn shot_words(panel: &Panel) -> String {
    match (&panel.camera.preset, panel.camera.projection) {
        (Some(p), _) => p.clone(),
        (None, Projection::Perspective { fov_y }) => {
            format!("camera, {} mm", num(12.0 / (fov_y / 2.0).tan()))
        }
        (None, Projection::Orthographic { height }) => {
            format!("orthographic, {} m", num(height))
        }
    }
}

/// Where `p` is in `camera`'s picture (unit coordinates: 0..1 across,
/// 0..1 down), `None` behind it.
fn picture(camera: &Camera, aspect: f64, p: Vector3<f64>) -> Option<[f64; 2]> {
    camera.picture(aspect, p.into())
}

/// The corners (top left, top right, bottom right, bottom left) and the
/// centre of `c`'s picture on the plane through its target, in the world.
fn frame_corners(c: &CameraFrame, aspect: f64) -> ([Vector3<f64>; 4], Vector3<f64>) {
    let cam = as_camera(c);
    let [right, up, forward] = cam.axes();
    let (eye, target) = (Vector3::from(c.eye), Vector3::from(c.target));
    let d = (target - eye).dot(&forward).max(1e-3);
    let half_h = match c.projection {
        Projection::Perspective { fov_y } => d * (fov_y / 2.0).tan(),
        Projection::Orthographic { height } => height / 2.0,
    };
    let centre = eye + forward * d;
    let (w, h) = (right * half_h * aspect, up * half_h);
    (
        [
            centre - w + h,
            centre + w + h,
            centre + w - h,
            centre - w - h,
        ],
        centre,
    )
}

fn as_camera(c: &CameraFrame) -> Camera {
    Camera {
        eye: c.eye,
        target: c.target,
        projection: c.projection,
        preset: None,
        span: crate::source::Span::new(crate::source::FileId(0), 0, 0),
    }
}

/// The animation's camera at frame `k` as a [`Camera`], if it shows
/// panel `p`.
pub fn camera_at(anim: &Animation, k: usize, p: usize) -> Option<Camera> {
    anim.camera.get(k).filter(|c| c.panel == p).map(as_camera)
}

/// The camera of panel `p` when move `k` of it has ended (its last frame
/// inside the panel), from the animation's camera track.
fn after_move(
    panel: &Panel,
    p: usize,
    k: usize,
    anim: &Animation,
    fps: f64,
) -> Option<CameraFrame> {
    let m = panel.moves.get(k)?;
    let last = panel.end_frame.saturating_sub(1) as usize;
    let at = panel.start_frame as usize + ((m.from + m.over) * fps).round() as usize;
    let frame = at.min(last).min(anim.camera.len().checked_sub(1)?);
    anim.camera.get(frame).copied().filter(|c| c.panel == p)
}

/// Draws panel `p`'s camera moves over `rect` (the picture through
/// `start`, its camera at its first frame), each as the outline of the
/// frame it ends on and an arrow, with the moves in words along the box's
/// foot.
pub fn moves(
    out: &mut String,
    panel: &Panel,
    p: usize,
    start: &Camera,
    anim: &Animation,
    fps: f64,
    rect: Rect,
) {
    if panel.moves.is_empty() {
        return;
    }
    let aspect = rect.w / rect.h;
    rect.open(out);
    let _ = writeln!(
        out,
        r##"<defs><marker id="arrow-{p}" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="6" markerHeight="6" orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="{MARK}"/></marker></defs>"##
    );
    let local = |u: [f64; 2]| rect.local(u);
    let arrow = |out: &mut String, a: [f64; 2], b: [f64; 2]| {
        let _ = writeln!(
            out,
            r#"<line class="move" x1="{}" y1="{}" x2="{}" y2="{}" stroke="{MARK}" stroke-width="1.5" marker-end="url(#arrow-{p})"/>"#,
            num(a[0]),
            num(a[1]),
            num(b[0]),
            num(b[1])
        );
    };
    for k in 0..panel.moves.len() {
        let Some(end) = after_move(panel, p, k, anim, fps) else {
            continue;
        };
        let (corners, centre) = frame_corners(&end, aspect);
        let seen: Option<Vec<[f64; 2]>> = corners
            .iter()
            .map(|c| picture(start, aspect, *c).map(local))
            .collect();
        let (Some(seen), Some(mid)) = (seen, picture(start, aspect, centre).map(local)) else {
            continue;
        };
        let points: Vec<String> = seen
            .iter()
            .map(|q| format!("{},{}", num(q[0]), num(q[1])))
            .collect();
        let _ = writeln!(
            out,
            r##"<polygon class="move-frame" points="{}" fill="none" stroke="{MARK}" stroke-width="1.2" stroke-dasharray="5 3"/>"##,
            points.join(" ")
        );
        let from = local([0.5, 0.5]);
        if (mid[0] - from[0]).hypot(mid[1] - from[1]) > 0.06 * rect.h {
            arrow(out, from, mid);
        } else {
            // Same centre: from the picture's corners to the frame's.
            let box_corners = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]].map(local);
            for (a, b) in box_corners.iter().zip(&seen) {
                // Three quarters of the way, so the heads stay apart.
                let tip = [a[0] + 0.85 * (b[0] - a[0]), a[1] + 0.85 * (b[1] - a[1])];
                arrow(out, *a, tip);
            }
        }
    }
    let from = panel.framing.as_ref().map(|f| f.shot.as_str());
    let words: Vec<String> = panel
        .moves
        .iter()
        .map(|m| move_words_from(&m.kind, from))
        .collect();
    let _ = writeln!(
        out,
        r##"<text class="move-words" x="4" y="{}" font-size="10" fill="{MARK}">camera {}</text>"##,
        num(rect.h - 5.0),
        escape(&words.join(", then "))
    );
    out.push_str("</svg>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moves_read_as_written() {
        assert_eq!(
            move_words(&MoveKind::Pan { angle: -0.5 }),
            "pans right 28.65°"
        );
        assert_eq!(
            move_words(&MoveKind::Zoom {
                fov_y: 2.0 * (12.0f64 / 85.0).atan()
            }),
            "zooms to 85 mm"
        );
        assert_eq!(
            move_words(&MoveKind::Reframe {
                shot: "close-up".into(),
                extent: [0.5, 0.88]
            }),
            "reframes to close-up"
        );
        let push = MoveKind::Reframe {
            shot: "close-up".into(),
            extent: [0.5, 0.88],
        };
        assert_eq!(
            move_words_from(&push, Some("medium")),
            "pushes in to close-up"
        );
        assert_eq!(
            move_words_from(&push, Some("extreme-close-up")),
            "pulls out to close-up"
        );
    }

    #[test]
    fn a_push_in_ends_on_a_frame_inside_the_first_and_a_pan_beside_it() {
        let start = CameraFrame {
            panel: 0,
            eye: [0.0, 1.6, 5.0],
            target: [0.0, 1.6, 0.0],
            projection: Projection::Perspective { fov_y: 0.47 },
        };
        let nearer = CameraFrame {
            eye: [0.0, 1.6, 2.5],
            ..start
        };
        let cam = as_camera(&start);
        let (corners, centre) = frame_corners(&nearer, 16.0 / 9.0);
        let c = picture(&cam, 16.0 / 9.0, centre).unwrap();
        assert!((c[0] - 0.5).abs() < 1e-9 && (c[1] - 0.5).abs() < 1e-9);
        let tl = picture(&cam, 16.0 / 9.0, corners[0]).unwrap();
        assert!(
            (tl[0] - 0.25).abs() < 1e-9 && (tl[1] - 0.25).abs() < 1e-9,
            "{tl:?}"
        );
        let panned = crate::framing::moves::moved(&start, &MoveKind::Pan { angle: 0.2 }, 1.0, None);
        let (_, centre) = frame_corners(&panned, 16.0 / 9.0);
        // Panned left: the frame's centre is left of the picture's.
        assert!(picture(&cam, 16.0 / 9.0, centre).unwrap()[0] < 0.4);
    }
}
