//! The storyboard benchmark's cases (`bench/storyboard-dev/README.md`,
//! format `ekonte-e2e-case/1`): reading a case file and writing it as
//! storyboard text the way the README's "How the reference storyboards were
//! written" says, with the case's camera in every panel and, optionally, a
//! `canvas` line. The text is written from the panels and the cast only;
//! `meta` is read for scoring and never reaches the text.

use serde::Deserialize;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// The format string every case file carries.
pub const CASE_FORMAT: &str = "ekonte-e2e-case/1";

/// |toe_end| / |toe| of the stdlib humanoid: the foot stroke's tip is
/// `Toes + TOE_TIP (Toes − Foot)`.
pub const TOE_TIP: f64 = 0.3427;

/// One case file.
#[derive(Debug, Clone, Deserialize)]
pub struct Case {
    /// Must be [`CASE_FORMAT`].
    pub format: String,
    /// The case's name, e.g. `dataset-1_bow_happy_001_N30_sketch`.
    pub id: String,
    /// `exact` or `sketch`.
    pub variant: String,
    /// Frames per second of the board.
    pub fps: f64,
    /// Panel width and height in pixels.
    pub panel_px: [u32; 2],
    /// The characters, with their heights.
    pub cast: Vec<CastEntry>,
    /// The panels in time order.
    pub panels: Vec<Panel>,
    /// Harness metadata: for scoring and the SLERP reference only.
    pub meta: Meta,
}

/// A cast entry.
#[derive(Debug, Clone, Deserialize)]
pub struct CastEntry {
    /// The character's name.
    pub name: String,
    /// Its height in metres.
    pub height_m: f64,
}

/// One panel of a case.
#[derive(Debug, Clone, Deserialize)]
pub struct Panel {
    /// The first frame of the panel.
    pub start_frame: usize,
    /// How many frames the panel lasts.
    pub duration_frames: usize,
    /// The panel's camera.
    pub camera: Camera,
    /// The characters drawn in the panel.
    pub characters: Vec<Drawn>,
}

/// A panel camera.
#[derive(Debug, Clone, Deserialize)]
pub struct Camera {
    /// `orthographic` or `pinhole`.
    pub projection: String,
    /// The eye, in metres.
    pub eye_m: [f64; 3],
    /// The point looked at, in metres.
    pub target_m: [f64; 3],
    /// Vertical field of view of a pinhole camera, degrees.
    #[serde(default)]
    pub vfov_deg: Option<f64>,
    /// Height seen by an orthographic camera, metres.
    #[serde(default)]
    pub ortho_height_m: Option<f64>,
}

/// A character in a panel.
#[derive(Debug, Clone, Deserialize)]
pub struct Drawn {
    /// The character's name.
    pub name: String,
    /// Its stage position.
    pub stage: Stage,
    /// Its pelvis yaw, degrees (0 = facing +Z).
    pub facing_deg: f64,
    /// Its stick figure.
    pub figure: Figure,
}

/// A floor position.
#[derive(Debug, Clone, Copy, Deserialize)]
pub struct Stage {
    /// x in metres.
    pub x_m: f64,
    /// z in metres.
    pub z_m: f64,
}

/// A stick figure: its strokes by name (`spine`, `arm.l`, `arm.r`,
/// `leg.l`, `leg.r`).
#[derive(Debug, Clone, Deserialize)]
pub struct Figure {
    /// The strokes.
    pub strokes: std::collections::BTreeMap<String, Stroke>,
}

/// One stroke.
#[derive(Debug, Clone, Deserialize)]
pub struct Stroke {
    /// Whether the points are the joints, one each (exact drawings).
    pub joints_marked: bool,
    /// The points in panel pixels.
    pub points: Vec<[f64; 2]>,
}

/// The harness metadata the scorer reads.
#[derive(Debug, Clone, Deserialize)]
pub struct Meta {
    /// The clip's name.
    pub clip: String,
    /// The clip's BVH, relative to the shared `mocap` folder.
    pub source: String,
    /// The content label, e.g. `walk`.
    #[serde(default)]
    pub content: String,
    /// N, frames between panel starts.
    #[serde(rename = "N")]
    pub n: usize,
    /// Frames of the clip.
    pub frames: usize,
    /// The panels' start frames.
    pub panel_frames: Vec<usize>,
    /// The truth `.npy`, relative to the case file's folder.
    pub truth: String,
    /// `fixed` or `track`.
    #[serde(default)]
    pub camera_mode: String,
}

/// Reads and checks a case file.
pub fn read_case(path: &Path) -> Result<Case, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read `{}`: {e}", path.display()))?;
    let case: Case = serde_json::from_str(&text)
        .map_err(|e| format!("`{}` is not a case file: {e}", path.display()))?;
    if case.format != CASE_FORMAT {
        return Err(format!(
            "`{}` has format `{}`, not `{CASE_FORMAT}`",
            path.display(),
            case.format
        ));
    }
    if case.cast.is_empty() || case.panels.is_empty() {
        return Err(format!("`{}` has no cast or no panels", path.display()));
    }
    Ok(case)
}

/// How a case is written as text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TextOptions {
    /// The `library` line's folder; none writes no line (the default library).
    pub library: Option<PathBuf>,
    /// Whether to write `canvas WxH` (the case's `panel_px`) at the top.
    pub canvas: bool,
}

impl Default for TextOptions {
    fn default() -> TextOptions {
        TextOptions {
            library: None,
            canvas: true,
        }
    }
}

/// `v` with `decimals` decimals, trailing zeros (and a bare point) dropped;
/// a negative zero is written `0`.
pub fn number(v: f64, decimals: usize) -> String {
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s == "-0" {
        s = "0".into();
    }
    s
}

fn point(p: [f64; 2]) -> String {
    format!("({}, {})", number(p[0], 3), number(p[1], 3))
}

fn metres(v: [f64; 3]) -> String {
    format!(
        "({}m, {}m, {}m)",
        number(v[0], 4),
        number(v[1], 4),
        number(v[2], 4)
    )
}

/// The storyboard text of `case`.
pub fn storyboard_text(case: &Case, options: &TextOptions) -> String {
    let mut out = String::new();
    if options.canvas {
        let _ = writeln!(out, "canvas {}x{}", case.panel_px[0], case.panel_px[1]);
    }
    out.push_str("title \"Storyboard\"\n");
    let _ = writeln!(out, "fps {}", number(case.fps, 4));
    if let Some(lib) = &options.library {
        let _ = writeln!(out, "library \"{}\"", escape(&lib.to_string_lossy()));
    }
    out.push_str("\ncast {\n");
    for c in &case.cast {
        let _ = writeln!(
            out,
            "  {}: humanoid(height: {}m)",
            c.name,
            number(c.height_m, 4)
        );
    }
    out.push_str("}\n");
    for (i, panel) in case.panels.iter().enumerate() {
        let _ = writeln!(
            out,
            "\npanel \"P{}\" {} frames {{",
            i + 1,
            panel.duration_frames
        );
        out.push_str(&camera_line(&panel.camera));
        for ch in &panel.characters {
            let _ = writeln!(
                out,
                "  {} at ({}m, {}m) facing {}deg",
                ch.name,
                number(ch.stage.x_m, 4),
                number(ch.stage.z_m, 4),
                number(ch.facing_deg, 3)
            );
            let _ = writeln!(out, "  {} draws {{", ch.name);
            for (limb, points) in limbs(&ch.figure) {
                let pts: Vec<String> = points.into_iter().map(point).collect();
                let _ = writeln!(out, "    {limb} {}", pts.join(" "));
            }
            out.push_str("  }\n");
        }
        out.push_str("}\n");
    }
    out
}

fn escape(s: &str) -> String {
    s.replace('\\', "\\\\").replace('"', "\\\"")
}

fn camera_line(c: &Camera) -> String {
    let lens = match (c.projection.as_str(), c.vfov_deg, c.ortho_height_m) {
        ("orthographic", _, Some(h)) => format!("orthographic {}m", number(h, 4)),
        (_, Some(f), _) => format!("fov {}deg", number(f, 4)),
        (_, None, Some(h)) => format!("orthographic {}m", number(h, 4)),
        _ => String::new(),
    };
    format!(
        "  camera {{ eye {} target {} {lens} }}\n",
        metres(c.eye_m),
        metres(c.target_m)
    )
}

/// The limbs of the humanoid written for a figure: an exact drawing split at
/// its joints, a sketch's strokes whole under the chains they trace.
fn limbs(figure: &Figure) -> Vec<(String, Vec<[f64; 2]>)> {
    let get = |n: &str| figure.strokes.get(n);
    let marked = figure
        .strokes
        .values()
        .all(|s| s.joints_marked && s.points.len() == 5);
    let mut out = Vec::new();
    if !marked {
        // Whole strokes under the humanoid's chains that span them.
        for (name, chain) in [
            ("spine", "body"),
            ("arm.l", "whole-arm.l"),
            ("arm.r", "whole-arm.r"),
            ("leg.l", "whole-leg.l"),
            ("leg.r", "whole-leg.r"),
        ] {
            if let Some(s) = get(name) {
                out.push((chain.to_string(), s.points.clone()));
            }
        }
        return out;
    }
    if let Some(s) = get("spine") {
        let p = &s.points;
        out.push(("spine".into(), p[0..4].to_vec()));
        out.push(("neck".into(), p[3..5].to_vec()));
        if let (Some(l), Some(r)) = (get("leg.l"), get("leg.r")) {
            out.push(("hips".into(), vec![r.points[1], p[0], l.points[1]]));
        }
    }
    for side in ["l", "r"] {
        if let Some(s) = get(&format!("arm.{side}")) {
            let p = &s.points;
            out.push((format!("collar.{side}"), p[1..3].to_vec()));
            out.push((format!("arm.{side}"), p[2..5].to_vec()));
        }
    }
    for side in ["l", "r"] {
        if let Some(s) = get(&format!("leg.{side}")) {
            let p = &s.points;
            out.push((format!("leg.{side}"), p[1..4].to_vec()));
            let (foot, toes) = (p[3], p[4]);
            let tip = [
                toes[0] + TOE_TIP * (toes[0] - foot[0]),
                toes[1] + TOE_TIP * (toes[1] - foot[1]),
            ];
            out.push((format!("foot.{side}"), vec![foot, toes, tip]));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_drop_trailing_zeros() {
        assert_eq!(number(0.4920, 4), "0.492");
        assert_eq!(number(-6.8270, 3), "-6.827");
        assert_eq!(number(30.0, 4), "30");
        assert_eq!(number(-0.00001, 3), "0");
        assert_eq!(number(240.6424, 3), "240.642");
    }
}
