//! One generated storyboard case (`ekonte-e2e-case/1`, `bench/storyboard-dev/
//! README.md`, "Case JSON"): a clip's truth seen through one camera mode at
//! one N, as the exact drawing and its sketch, with the `meta` the shipped
//! cases carry.

use super::storyboard_gen_camera::{
    eye_direction, fixed_camera, PanelCamera, Projection, DISTANCE_M, FIGURE_PX, FOCAL_MM, PANEL_PX,
};
use super::storyboard_gen_json::{round, Json};
use super::storyboard_gen_sketch::{sketch_stroke, StrokeDraw, JITTER, SAMPLES_RANGE, SCALE_RANGE};
use super::storyboard_gen_truth::ClipTruth;
use super::storyboard_score::TRUTH_JOINTS;

/// The strokes of a figure and the truth joints each runs through.
pub const STROKES: [(&str, [usize; 5]); 5] = [
    ("spine", [0, 1, 2, 3, 4]),
    ("arm.l", [2, 5, 6, 7, 8]),
    ("arm.r", [2, 9, 10, 11, 12]),
    ("leg.l", [0, 13, 14, 15, 16]),
    ("leg.r", [0, 17, 18, 19, 20]),
];

/// The benchmark's frame rate.
pub const FPS: usize = 30;

/// The single cast member's name.
pub const ACTOR: &str = "actor";

/// Fixed or tracking camera.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CameraMode {
    /// One camera aimed at the pelvis' mean position (`cases/`).
    Fixed,
    /// Each panel's camera aimed at that panel's pelvis (`cases-track/`).
    Track,
}

impl CameraMode {
    /// The name written in `meta.camera_mode` and `index.json`.
    pub fn name(self) -> &'static str {
        match self {
            CameraMode::Fixed => "fixed",
            CameraMode::Track => "track",
        }
    }

    /// The case folder under the output.
    pub fn folder(self) -> &'static str {
        match self {
            CameraMode::Fixed => "cases",
            CameraMode::Track => "cases-track",
        }
    }
}

/// The clip's labels and where it came from.
#[derive(Debug, Clone)]
pub struct ClipInfo {
    /// The clip's name (file stem).
    pub name: String,
    /// The BVH relative to the mocap folder, e.g. `bandai-1/x.bvh`.
    pub source: String,
    /// Content label.
    pub content: String,
    /// Style label.
    pub style: String,
    /// Take id, e.g. `001`.
    pub take: String,
}

/// Everything random about a clip at one N, shared by both camera modes.
#[derive(Debug, Clone)]
pub struct CaseDraws {
    /// The projection.
    pub projection: Projection,
    /// Azimuth from the frame-0 facing, degrees in [0, 360).
    pub azimuth_deg: f64,
    /// Elevation, degrees in [−5, 20).
    pub elevation_deg: f64,
    /// Per panel, per stroke of [`STROKES`], the sketch draws.
    pub sketch: Vec<Vec<StrokeDraw>>,
}

/// The inputs of one clip at one N.
#[derive(Debug, Clone, Copy)]
pub struct CaseInput<'a> {
    /// The clip's labels.
    pub clip: &'a ClipInfo,
    /// Its truth.
    pub truth: &'a ClipTruth,
    /// N, frames between panel starts.
    pub n: usize,
    /// The panels' start frames.
    pub starts: &'a [usize],
    /// The generator's seed (recorded).
    pub seed: u64,
    /// The random draws.
    pub draws: &'a CaseDraws,
}

/// The exact and sketch cases of one clip, N and camera mode.
#[derive(Debug, Clone)]
pub struct CasePair {
    /// The exact drawing.
    pub exact: Json,
    /// The sketch.
    pub sketch: Json,
}

/// The panel start frames 0, N, 2N, … ≤ F − 1.
pub fn panel_starts(frames: usize, n: usize) -> Vec<usize> {
    (0..frames).step_by(n.max(1)).collect()
}

/// The case id `{clip}_N{N}`.
pub fn case_id(clip: &str, n: usize) -> String {
    format!("{clip}_N{n}")
}

/// The truth `.npy` relative to a case folder.
pub fn truth_ref(clip: &str, n: usize) -> String {
    format!("../truth/{}.truth.npy", case_id(clip, n))
}

struct PanelView {
    camera: PanelCamera,
    exact: Vec<[[f64; 2]; 5]>,
    figure_px: f64,
}

fn view(truth: &ClipTruth, frame: usize, camera: PanelCamera) -> PanelView {
    let px: Vec<[f64; 2]> = (0..21)
        .map(|j| camera.project(truth.joint(frame, j)))
        .collect();
    let (lo, hi) = px
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p[1]), hi.max(p[1]))
        });
    let exact = STROKES.iter().map(|(_, js)| js.map(|j| px[j])).collect();
    PanelView {
        camera,
        exact,
        figure_px: hi - lo,
    }
}

fn camera_json(c: &PanelCamera) -> Json {
    let mut pairs = vec![
        ("projection", Json::str(c.projection.name())),
        ("eye_m", Json::nums(&c.eye, 4)),
        ("target_m", Json::nums(&c.target, 4)),
        ("up", Json::nums(&[0.0, 1.0, 0.0], 1)),
        (
            "panel_px",
            Json::ints(&[PANEL_PX[0] as usize, PANEL_PX[1] as usize]),
        ),
    ];
    if let Some(h) = c.ortho_height_m {
        pairs.push(("ortho_height_m", Json::Num(h)));
    }
    if let Some(v) = c.vfov_deg {
        pairs.push(("vfov_deg", Json::Num(v)));
        pairs.push(("focal_length_mm", Json::Num(FOCAL_MM)));
    }
    if let Some(f) = c.film_back_mm {
        pairs.push(("film_back_mm", Json::nums(&f, 3)));
    }
    Json::obj(pairs)
}

fn stroke_json(
    name: &str,
    joints: [usize; 5],
    points: &[[f64; 2]],
    marked: bool,
) -> (String, Json) {
    let names: Vec<&str> = joints.iter().map(|&j| TRUTH_JOINTS[j]).collect();
    let pts = points.iter().map(|p| Json::nums(p, 3)).collect();
    let stroke = Json::obj(vec![
        ("joints", Json::strs(&names)),
        ("joint_count", Json::int(5)),
        ("joints_marked", Json::Bool(marked)),
        ("points", Json::Arr(pts)),
    ]);
    (name.to_string(), stroke)
}

fn outside(p: [f64; 2]) -> bool {
    p[0] < 0.0 || p[0] > PANEL_PX[0] || p[1] < 0.0 || p[1] > PANEL_PX[1]
}

/// Builds the exact and sketch cases of `input` for camera `mode`.
pub fn build_cases(input: &CaseInput, mode: CameraMode) -> CasePair {
    let CaseInput {
        clip,
        truth,
        n,
        starts,
        seed,
        draws,
    } = *input;
    let frames = truth.frames();
    let facing0 = truth.facing_deg[0];
    let dir = eye_direction(facing0, draws.azimuth_deg, draws.elevation_deg);
    let (views, distance, pushed, min_depth) = match mode {
        CameraMode::Fixed => {
            let all: Vec<[f64; 3]> = (0..frames)
                .flat_map(|f| (0..21).map(move |j| (f, j)))
                .map(|(f, j)| truth.joint(f, j))
                .collect();
            let fixed = fixed_camera(
                draws.projection,
                truth.mean_pelvis(),
                dir,
                truth.height_m,
                &all,
            );
            let views = starts
                .iter()
                .map(|&s| view(truth, s, fixed.camera.clone()))
                .collect::<Vec<_>>();
            (
                views,
                fixed.distance_m,
                fixed.pushed_back,
                fixed.min_joint_depth_m,
            )
        }
        CameraMode::Track => {
            let views: Vec<PanelView> = starts
                .iter()
                .map(|&s| {
                    let cam = PanelCamera::new(
                        draws.projection,
                        truth.joint(s, 0),
                        dir,
                        DISTANCE_M,
                        truth.height_m,
                    );
                    view(truth, s, cam)
                })
                .collect();
            let depth = starts
                .iter()
                .zip(&views)
                .flat_map(|(&s, v)| (0..21).map(move |j| v.camera.depth(truth.joint(s, j))))
                .fold(f64::INFINITY, f64::min);
            (views, DISTANCE_M, false, depth)
        }
    };
    let mut exact_panels = Vec::new();
    let mut sketch_panels = Vec::new();
    let mut per_panel = Vec::new();
    let (mut points_out, mut points, mut panels_out) = (0, 0, 0);
    for (k, (&start, v)) in starts.iter().zip(&views).enumerate() {
        let duration = n.min(frames - start);
        let sigma = JITTER * v.figure_px;
        let mut exact_strokes = Vec::new();
        let mut sketch_strokes = Vec::new();
        let mut scales = Vec::new();
        let mut samples = Vec::new();
        let mut panel_out = 0;
        for (s, (name, joints)) in STROKES.iter().enumerate() {
            let exact: Vec<[f64; 2]> = v.exact[s].iter().map(|p| p.map(|c| round(c, 3))).collect();
            panel_out += exact.iter().filter(|p| outside(**p)).count();
            exact_strokes.push(stroke_json(name, *joints, &exact, true));
            let draw = &draws.sketch[k][s];
            let sketch = sketch_stroke(&v.exact[s], draw, sigma);
            sketch_strokes.push(stroke_json(name, *joints, &sketch, false));
            scales.push((name.to_string(), Json::round(draw.scale, 4)));
            samples.push((name.to_string(), Json::int(draw.samples)));
        }
        points += STROKES.len() * 5;
        points_out += panel_out;
        if panel_out == STROKES.len() * 5 {
            panels_out += 1;
        }
        let hips = truth.joint(start, 0);
        let panel = |strokes: Vec<(String, Json)>| {
            Json::obj(vec![
                ("index", Json::int(k)),
                ("start_frame", Json::int(start)),
                ("start_s", Json::round(start as f64 / FPS as f64, 6)),
                ("duration_s", Json::round(duration as f64 / FPS as f64, 6)),
                ("duration_frames", Json::int(duration)),
                ("camera", camera_json(&v.camera)),
                (
                    "characters",
                    Json::Arr(vec![Json::obj(vec![
                        ("name", Json::str(ACTOR)),
                        (
                            "stage",
                            Json::obj(vec![
                                ("x_m", Json::round(hips[0], 4)),
                                ("z_m", Json::round(hips[2], 4)),
                            ]),
                        ),
                        ("facing_deg", Json::round(truth.facing_deg[start], 3)),
                        ("figure", Json::obj(vec![("strokes", Json::Obj(strokes))])),
                    ])]),
                ),
            ])
        };
        exact_panels.push(panel(exact_strokes));
        sketch_panels.push(panel(sketch_strokes));
        per_panel.push(Json::obj(vec![
            ("jitter_sigma_px", Json::round(sigma, 3)),
            ("scale", Json::Obj(scales)),
            ("samples", Json::Obj(samples)),
        ]));
    }
    let figure_px: Vec<f64> = views.iter().map(|v| v.figure_px).collect();
    let last = starts.last().copied().unwrap_or(0);
    let meta = |sketch: Option<Json>| {
        let mut pairs = vec![
            ("note", Json::str("harness metadata, not storyboard input")),
            ("clip", Json::str(&clip.name)),
            ("source", Json::str(&clip.source)),
            ("content", Json::str(&clip.content)),
            ("style", Json::str(&clip.style)),
            ("take", Json::str(&clip.take)),
            ("N", Json::int(n)),
            ("frames", Json::int(frames)),
            ("panel_frames", Json::ints(starts)),
            ("tail_frames", Json::int(frames - 1 - last)),
            ("truth", Json::str(truth_ref(&clip.name, n))),
            ("seed", Json::Int(seed as i128)),
            ("camera_mode", Json::str(mode.name())),
            (
                "camera_draw",
                Json::obj(vec![
                    ("azimuth_from_facing_deg", Json::round(draws.azimuth_deg, 4)),
                    ("elevation_deg", Json::round(draws.elevation_deg, 4)),
                    ("initial_facing_deg", Json::round(facing0, 4)),
                    ("distance_m", Json::round(distance, 2)),
                    ("pushed_back", Json::Bool(pushed)),
                ]),
            ),
            (
                "framing",
                Json::obj(vec![
                    ("figure_px_target", Json::int(FIGURE_PX as usize)),
                    ("figure_px_per_panel", Json::nums(&figure_px, 1)),
                    ("min_joint_depth_m", Json::round(min_depth, 3)),
                    ("points_outside_panel", Json::int(points_out)),
                    ("points", Json::int(points)),
                    ("panels_fully_outside", Json::int(panels_out)),
                ]),
            ),
        ];
        if let Some(s) = sketch {
            pairs.push(("sketch", s));
        }
        Json::obj(pairs)
    };
    let sketch_meta = Json::obj(vec![
        ("jitter", Json::Num(JITTER)),
        (
            "scale_range",
            Json::Arr(SCALE_RANGE.map(Json::Num).to_vec()),
        ),
        ("samples_range", Json::ints(&SAMPLES_RANGE)),
        ("per_panel", Json::Arr(per_panel)),
    ]);
    let case = |variant: &str, panels: Vec<Json>, meta: Json| {
        let id = case_id(&clip.name, n);
        let id = if variant == "sketch" {
            format!("{id}_sketch")
        } else {
            id
        };
        Json::obj(vec![
            ("format", Json::str(super::storyboard_case::CASE_FORMAT)),
            ("id", Json::str(id)),
            ("variant", Json::str(variant)),
            ("fps", Json::int(FPS)),
            (
                "panel_px",
                Json::ints(&[PANEL_PX[0] as usize, PANEL_PX[1] as usize]),
            ),
            (
                "cast",
                Json::Arr(vec![Json::obj(vec![
                    ("name", Json::str(ACTOR)),
                    ("height_m", Json::round(truth.height_m, 3)),
                ])]),
            ),
            ("panels", Json::Arr(panels)),
            ("meta", meta),
        ])
    };
    CasePair {
        exact: case("exact", exact_panels, meta(None)),
        sketch: case("sketch", sketch_panels, meta(Some(sketch_meta))),
    }
}
