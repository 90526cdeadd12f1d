//! `/animation.json`: what the page's script draws, per frame the world
//! position of every joint of every character, the bones, the panels and
//! the dialogue with its times.

use crate::animation::Animation;
use crate::board::{Board, Projection};
use serde::Serialize;

/// The whole document.
#[derive(Debug, Serialize)]
struct Document<'a> {
    title: Option<&'a str>,
    fps: u32,
    frames: usize,
    duration: f64,
    panels: Vec<PanelTimes<'a>>,
    dialogue: Vec<Cue<'a>>,
    characters: Vec<CharacterMotion<'a>>,
    /// The storyboard's camera at every frame, seen through by default.
    camera: Vec<LensFrame>,
}

/// The camera at one frame: eye and target (metres, rounded to 0.1 mm)
/// and the lens: a vertical field of view (radians) for a perspective
/// camera, or the vertical extent (metres) of an orthographic one.
#[derive(Debug, Serialize)]
struct LensFrame {
    eye: [f64; 3],
    target: [f64; 3],
    #[serde(skip_serializing_if = "Option::is_none")]
    fov_y: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    ortho: Option<f64>,
}

/// A panel on the timeline.
#[derive(Debug, Serialize)]
struct PanelTimes<'a> {
    name: Option<&'a str>,
    start: f64,
    end: f64,
    start_frame: u64,
    end_frame: u64,
    /// The camera's shot and angle, as written (`medium over-the-shoulder
    /// ren on aki`), or `camera` for an explicit one.
    shot: String,
    /// The camera's moves, in words (`pushes in to close-up`).
    moves: Vec<String>,
}

/// A line of dialogue with the time it is shown (the panel's time shared
/// among its lines in order, as in the WebVTT output).
#[derive(Debug, Serialize)]
struct Cue<'a> {
    speaker: &'a str,
    text: &'a str,
    start: f64,
    end: f64,
}

/// One character: joint names, bones as (parent, child) pairs, and per frame
/// the joints' world positions flattened (`x, y, z` of joint 0, joint 1, …),
/// in metres rounded to 0.1 mm.
#[derive(Debug, Serialize)]
struct CharacterMotion<'a> {
    name: &'a str,
    joints: Vec<&'a str>,
    bones: Vec<[usize; 2]>,
    positions: Vec<Vec<f64>>,
}

/// The JSON text of `/animation.json` for `board` animated by `anim`.
pub fn animation_json(board: &Board, anim: &Animation) -> String {
    let doc = Document {
        title: board.title.as_deref(),
        fps: anim.fps,
        frames: anim.frames,
        duration: board.duration,
        panels: board
            .panels
            .iter()
            .map(|p| PanelTimes {
                name: p.name.as_deref(),
                start: p.start,
                end: p.end,
                start_frame: p.start_frame,
                end_frame: p.end_frame,
                shot: p.camera.preset.clone().unwrap_or_else(|| "camera".into()),
                moves: p
                    .moves
                    .iter()
                    .map(|m| {
                        crate::sheet::camera_marks::move_words_from(
                            &m.kind,
                            p.framing.as_ref().map(|f| f.shot.as_str()),
                        )
                    })
                    .collect(),
            })
            .collect(),
        camera: anim
            .camera
            .iter()
            .map(|c| {
                let r = |v: [f64; 3]| v.map(|x| (x * 1e4).round() / 1e4);
                let (fov_y, ortho) = match c.projection {
                    Projection::Perspective { fov_y } => (Some(fov_y), None),
                    Projection::Orthographic { height } => (None, Some(height)),
                };
                LensFrame {
                    eye: r(c.eye),
                    target: r(c.target),
                    fov_y,
                    ortho,
                }
            })
            .collect(),
        dialogue: cues(board),
        characters: anim
            .tracks
            .iter()
            .filter_map(|t| {
                let c = board.cast.get(t.character)?;
                Some(CharacterMotion {
                    name: &c.name,
                    joints: c.skeleton.joints.iter().map(|j| j.name.as_str()).collect(),
                    bones: crate::sheet::project::bones(&c.skeleton)
                        .into_iter()
                        .map(|(p, j)| [p, j])
                        .collect(),
                    positions: (0..anim.frames.min(t.root.len()))
                        .map(|k| {
                            t.world_positions(&c.skeleton, c.height, k)
                                .into_iter()
                                .flatten()
                                .map(|x| (x * 1e4).round() / 1e4)
                                .collect()
                        })
                        .collect(),
                })
            })
            .collect(),
    };
    serde_json::to_string(&doc).unwrap_or_else(|_| "{}".into())
}

/// Every line of dialogue with its time.
fn cues(board: &Board) -> Vec<Cue<'_>> {
    let mut out = Vec::new();
    for panel in &board.panels {
        let share = (panel.end - panel.start) / panel.dialogue.len().max(1) as f64;
        for (i, line) in panel.dialogue.iter().enumerate() {
            out.push(Cue {
                speaker: board.cast.get(line.speaker).map_or("", |c| c.name.as_str()),
                text: &line.text,
                start: panel.start + share * i as f64,
                end: panel.start + share * (i + 1) as f64,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_share_their_panel_time_and_positions_are_per_frame() {
        let text = "fps 10\ncast {\n  a: humanoid(height: 1.7m)\n}\n\
                    panel 2s {\n  a at (0m, 0m)\n  say a \"one\"\n  say a \"two\"\n}\n";
        let checked = crate::check::check_text(std::path::Path::new("t.ekonte"), text);
        let board = checked.result.expect("checks").value;
        let anim = crate::synth::interpolate(&board).unwrap();
        let v: serde_json::Value = serde_json::from_str(&animation_json(&board, &anim)).unwrap();
        assert_eq!(v["dialogue"][0]["end"], 1.0);
        assert_eq!(v["dialogue"][1]["start"], 1.0);
        assert_eq!(v["dialogue"][1]["text"], "two");
        let a = &v["characters"][0];
        assert_eq!(a["positions"].as_array().unwrap().len(), 20);
        // A camera per frame, through the preset's lens.
        assert_eq!(v["camera"].as_array().unwrap().len(), 20);
        assert!(v["camera"][0]["fov_y"].as_f64().unwrap() > 0.1);
        assert_eq!(v["panels"][0]["shot"], "full front");
        // The pelvis stands at its height above the floor.
        let y = a["positions"][0][1].as_f64().unwrap();
        assert!(y > 0.5 && y < 1.5, "{y}");
    }
}
