//! OpenTimelineIO JSON (`.otio`): a Timeline with one video track holding a
//! Clip per panel (gaps where the storyboard leaves time between panels),
//! each clip with the panel's name, its frames as the source range, the
//! panel's sketch (or a missing reference naming the shot) as media, its
//! dialogue as markers with speaker and text, and its directions and camera
//! in metadata.

use super::{ordered, panel_id, panel_name, sketch_of};
use crate::board::{Board, Panel};
use serde_json::{json, Value};

/// The timeline of `board` as OpenTimelineIO JSON text.
pub fn otio(board: &Board) -> String {
    let rate = f64::from(board.fps);
    let mut children = Vec::new();
    let mut at = 0u64;
    for (i, panel) in ordered(board) {
        if panel.start_frame > at {
            children.push(gap(rate, panel.start_frame - at));
        }
        children.push(clip(board, i, panel, rate));
        at = at.max(panel.end_frame);
    }
    let title = board
        .title
        .clone()
        .unwrap_or_else(|| "ekonte storyboard".into());
    let timeline = json!({
        "OTIO_SCHEMA": "Timeline.1",
        "name": title,
        "metadata": { "ekonte": { "fps": board.fps, "frames": board.frames } },
        "global_start_time": time(rate, 0),
        "tracks": {
            "OTIO_SCHEMA": "Stack.1",
            "name": "tracks",
            "metadata": {},
            "source_range": null,
            "effects": [],
            "markers": [],
            "enabled": true,
            "children": [{
                "OTIO_SCHEMA": "Track.1",
                "name": "Panels",
                "kind": "Video",
                "metadata": {},
                "source_range": null,
                "effects": [],
                "markers": [],
                "enabled": true,
                "children": children,
            }],
        },
    });
    let mut text = serde_json::to_string_pretty(&timeline).unwrap_or_else(|_| "{}".into());
    text.push('\n');
    text
}

fn time(rate: f64, frames: u64) -> Value {
    json!({ "OTIO_SCHEMA": "RationalTime.1", "rate": rate, "value": frames as f64 })
}

fn range(rate: f64, start: u64, duration: u64) -> Value {
    json!({
        "OTIO_SCHEMA": "TimeRange.1",
        "start_time": time(rate, start),
        "duration": time(rate, duration),
    })
}

fn gap(rate: f64, duration: u64) -> Value {
    json!({
        "OTIO_SCHEMA": "Gap.1",
        "name": "",
        "metadata": {},
        "source_range": range(rate, 0, duration),
        "effects": [],
        "markers": [],
        "enabled": true,
    })
}

fn clip(board: &Board, index: usize, panel: &Panel, rate: f64) -> Value {
    let frames = panel.end_frame - panel.start_frame;
    let media = match sketch_of(panel) {
        Some(path) => json!({
            "OTIO_SCHEMA": "ExternalReference.1",
            "name": path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
            "target_url": file_url(path),
            "available_range": null,
            "metadata": {},
        }),
        None => json!({
            "OTIO_SCHEMA": "MissingReference.1",
            "name": panel.camera.preset.clone().unwrap_or_else(|| "camera".into()),
            "available_range": null,
            "metadata": { "ekonte": { "shot": panel.camera.preset } },
        }),
    };
    json!({
        "OTIO_SCHEMA": "Clip.2",
        "name": panel_name(panel, index),
        "source_range": range(rate, panel.start_frame, frames),
        "media_references": { "DEFAULT_MEDIA": media },
        "active_media_reference_key": "DEFAULT_MEDIA",
        "metadata": { "ekonte": {
            "id": panel_id(index),
            "start_seconds": panel.start,
            "end_seconds": panel.end,
            "directions": panel.directions,
            "camera": {
                "preset": panel.camera.preset,
                "eye": panel.camera.eye,
                "target": panel.camera.target,
            },
        } },
        "effects": [],
        "markers": markers(board, panel, rate),
        "enabled": true,
    })
}

/// The panel's dialogue as markers, the panel's frames shared among its
/// lines in order.
fn markers(board: &Board, panel: &Panel, rate: f64) -> Vec<Value> {
    let lines = &panel.dialogue;
    let frames = panel.end_frame - panel.start_frame;
    let n = lines.len() as u64;
    lines
        .iter()
        .enumerate()
        .map(|(k, line)| {
            let k = k as u64;
            let start = panel.start_frame + frames * k / n;
            let end = panel.start_frame + frames * (k + 1) / n;
            let speaker = board.cast.get(line.speaker).map_or("", |c| c.name.as_str());
            json!({
                "OTIO_SCHEMA": "Marker.2",
                "name": speaker,
                "color": "GREEN",
                "comment": line.text,
                "marked_range": range(rate, start, end - start),
                "metadata": { "ekonte": { "speaker": speaker, "text": line.text } },
            })
        })
        .collect()
}

/// A `file://` URL of a path, percent-encoding what is not a plain path
/// character.
fn file_url(path: &std::path::Path) -> String {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut out = String::from("file://");
    for b in absolute.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}
