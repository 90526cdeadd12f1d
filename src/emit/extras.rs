//! The storyboard as glTF `extras`: title, cast, and per panel its name,
//! times, camera, dialogue and directions, so that a viewer or a pipeline
//! script can show what the storyboard said next to the motion.

use crate::board::{Board, Camera, Panel, Projection};
use serde_json::{json, Value};

/// The scene's `extras`: the whole storyboard's text and timing.
pub fn storyboard(board: &Board) -> Value {
    json!({
        "generator": "ekonte",
        "title": board.title,
        "fps": board.fps,
        "frames": board.frames,
        "duration": board.duration,
        "cast": board.cast.iter().map(|c| json!({
            "name": c.name,
            "height": c.height,
        })).collect::<Vec<_>>(),
        "panels": board.panels.iter().map(|p| panel(board, p)).collect::<Vec<_>>(),
    })
}

fn panel(board: &Board, p: &Panel) -> Value {
    json!({
        "name": p.name,
        "start": p.start,
        "end": p.end,
        "startFrame": p.start_frame,
        "endFrame": p.end_frame,
        "camera": camera(&p.camera),
        "dialogue": p.dialogue.iter().map(|l| json!({
            "speaker": board.cast.get(l.speaker).map(|c| c.name.as_str()),
            "text": l.text,
        })).collect::<Vec<_>>(),
        "directions": p.directions,
    })
}

/// A panel camera: eye, target, preset and projection.
pub fn camera(c: &Camera) -> Value {
    let projection = match c.projection {
        Projection::Perspective { fov_y } => json!({"type": "perspective", "yfov": fov_y}),
        Projection::Orthographic { height } => json!({"type": "orthographic", "height": height}),
    };
    json!({
        "eye": c.eye,
        "target": c.target,
        "preset": c.preset,
        "projection": projection,
    })
}

/// `value` as the raw JSON an `extras` field holds.
pub fn raw(value: &Value) -> gltf_json::extras::Extras {
    serde_json::value::to_raw_value(value).ok()
}
