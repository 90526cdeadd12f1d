//! Panels: their place on the timeline, camera, stage, figures, dialogue,
//! actions and styles.

use super::camera::Subject;
use super::load::{self, SourcedItem};
use super::units::Dim;
use super::Checker;
use crate::board::{
    Action, ActionTarget, Camera, Figure, FigureSource, JointRotation, Line, Panel, StagePose,
    Stroke, StyleUse, Verb,
};
use crate::diag::{did_you_mean, Diagnostic};
use crate::limits::{MAX_FRAMES, MAX_PANELS, MAX_POINTS, MAX_POINTS_PER_STROKE};
use crate::skeleton::{Limb, Skeleton};
use crate::source::{FileId, Span};
use crate::syntax::ast::{self, ActionArg, CameraSpec, Facing, Item, PanelStmt, StyleRef};
use std::f64::consts::{FRAC_PI_2, PI};

/// Longest panel, in seconds.
const MAX_PANEL_SECONDS: f64 = 3600.0;
/// Farthest a character may stand from the stage origin, in metres.
const MAX_STAGE: f64 = 1000.0;
/// Largest drawing coordinate, in pixels.
const MAX_PIXELS: f64 = 1.0e7;

/// The facing words and their headings (0 faces the audience, +90° faces
/// the audience's right, i.e. +x).
pub const FACINGS: [(&str, f64); 4] = [
    ("front", 0.0),
    ("right", FRAC_PI_2),
    ("back", PI),
    ("left", -FRAC_PI_2),
];

impl Checker<'_> {
    /// Places every panel on the timeline and checks its contents.
    /// Returns the panels, the total duration and the frame count.
    pub(crate) fn panels(&mut self, items: &[SourcedItem]) -> (Vec<Panel>, f64, u64) {
        let panels: Vec<(FileId, &ast::Panel)> = items
            .iter()
            .filter_map(|it| match &it.item {
                Item::Panel(p) if !it.stdlib => Some((it.file, p)),
                _ => None,
            })
            .collect();
        if panels.len() > MAX_PANELS {
            self.error(
                Diagnostic::error(
                    "E0407",
                    format!(
                        "too many panels: {}, the limit is {MAX_PANELS}",
                        panels.len()
                    ),
                )
                .at(
                    panels[MAX_PANELS].1.keyword,
                    "the first panel past the limit",
                )
                .with_help("split the storyboard into several"),
            );
            return (Vec::new(), 0.0, 0);
        }
        // Explicit start times, so a panel without a duration can end where the next begins.
        let starts: Vec<Option<f64>> = panels
            .iter()
            .map(|(_, p)| {
                p.start
                    .as_ref()
                    .and_then(|q| super::units::convert(q, Dim::Time, self.fps).ok())
                    .filter(|s| s.is_finite())
            })
            .collect();
        let mut stage: Vec<StagePose> = (0..self.cast.len())
            .map(|i| StagePose {
                character: i,
                position: [(i as f64 - (self.cast.len() as f64 - 1.0) / 2.0) * 1.5, 0.0],
                facing: 0.0,
                facing_stated: false,
            })
            .collect();
        let mut out = Vec::with_capacity(panels.len());
        let mut prev_end = 0.0;
        let mut prev_span: Option<Span> = None;
        let mut camera_spec: Option<(CameraSpec, Span)> = None;
        let mut points_total = 0usize;
        let mut frames_ok = true;
        for (k, &(file, p)) in panels.iter().enumerate() {
            let span = p
                .name
                .as_ref()
                .map_or(p.keyword, |n| p.keyword.join(n.span));
            let timing = self.timing(
                p,
                span,
                prev_end,
                prev_span,
                starts.get(k + 1).copied().flatten(),
            );
            // A panel whose timing is wrong is still checked, so that its
            // other errors are found and its characters count as used.
            let (start, end) = timing.unwrap_or((prev_end, prev_end));
            let start_frame = (start * self.fps).round() as u64;
            let end_frame = (end * self.fps).round() as u64;
            if end_frame > MAX_FRAMES && frames_ok {
                frames_ok = false;
                self.error(
                    Diagnostic::error(
                        "E0407",
                        format!("the animation is longer than {MAX_FRAMES} frames"),
                    )
                    .at(span, format!("this panel ends at frame {end_frame}"))
                    .with_help("shorten the panels, lower the fps, or split the storyboard"),
                );
            }
            let mut panel = Panel {
                name: p.name.as_ref().map(|n| n.value.clone()),
                start,
                end,
                start_frame,
                end_frame,
                camera: Camera {
                    eye: [0.0; 3],
                    target: [0.0; 3],
                    projection: crate::board::Projection::Perspective {
                        fov_y: super::camera::PRESET_FOV_Y,
                    },
                    preset: None,
                    span,
                },
                framing: None,
                moves: Vec::new(),
                canvas: self.canvas,
                directions: Vec::new(),
                dialogue: Vec::new(),
                stage: Vec::new(),
                figures: Vec::new(),
                actions: Vec::new(),
                styles: Vec::new(),
                span,
            };
            let mut involved: Vec<usize> = Vec::new();
            let mut own_camera: Option<(&CameraSpec, Span)> = None;
            let mut moves: Vec<(&ast::MoveSpec, Span)> = Vec::new();
            let mut own_canvas: Option<Span> = None;
            // Placements apply at the panel's start, before anything else.
            for e in &p.body.entries {
                if let PanelStmt::Place { who, at, facing } = &e.value {
                    let Some(c) = self.character(who) else {
                        continue;
                    };
                    involved.push(c);
                    if let Some(t) = at {
                        if let Some(v) = self.tuple(t, 2, "a stage position", Dim::Length) {
                            if v.iter().any(|x| x.abs() > MAX_STAGE) {
                                self.error(
                                    Diagnostic::error("E0421", "stage position out of range")
                                        .at(t.span, "too far from the stage")
                                        .with_help(format!(
                                            "characters stand within {MAX_STAGE}m of the origin"
                                        )),
                                );
                            } else {
                                stage[c].position = [v[0], v[1]];
                            }
                        }
                    }
                    if let Some(f) = facing {
                        if let Some(h) = self.facing(f, c, &stage) {
                            stage[c].facing = h;
                            stage[c].facing_stated = true;
                        }
                    }
                }
            }
            panel.stage = stage.clone();
            for e in &p.body.entries {
                match &e.value {
                    PanelStmt::Place { .. } => {}
                    PanelStmt::Camera(spec) => {
                        if let Some((_, first)) = own_camera {
                            self.error(
                                Diagnostic::error("E0413", "the panel has two cameras")
                                    .at(e.span, "second camera")
                                    .at(first, "first camera")
                                    .with_help("a panel is one shot; start a new panel for a cut"),
                            );
                        } else {
                            own_camera = Some((spec, e.span));
                        }
                    }
                    PanelStmt::Canvas(c) => {
                        if let Some(first) = own_canvas {
                            self.error(
                                Diagnostic::error("E0413", "the panel has two canvases")
                                    .at(c.span, "second canvas")
                                    .at(first, "first canvas")
                                    .with_help("keep one `canvas` line in the panel"),
                            );
                        } else {
                            own_canvas = Some(c.span);
                            panel.canvas = self.canvas(c);
                        }
                    }
                    PanelStmt::CameraMove(m) => moves.push((m, e.span)),
                    PanelStmt::Direction(s) => panel.directions.push(s.value.clone()),
                    PanelStmt::Say { speaker, line } => {
                        if let Some(c) = self.character(speaker) {
                            involved.push(c);
                            panel.dialogue.push(Line {
                                speaker: c,
                                text: line.value.clone(),
                                span: line.span,
                            });
                        }
                    }
                    PanelStmt::Draws { who, strokes } => {
                        let Some(c) = self.character(who) else {
                            continue;
                        };
                        involved.push(c);
                        if let Some(strokes) = self.strokes(c, strokes, e.span, &mut points_total) {
                            self.figure(&mut panel, c, FigureSource::Strokes { strokes }, e.span);
                        }
                    }
                    PanelStmt::Sketch { who, path } => {
                        let Some(c) = self.character(who) else {
                            continue;
                        };
                        involved.push(c);
                        if let Some(src) = self.sketch(c, file, path, &mut points_total) {
                            self.figure(&mut panel, c, src, e.span);
                        }
                    }
                    PanelStmt::Pose { who, pose } => {
                        let Some(c) = self.character(who) else {
                            continue;
                        };
                        involved.push(c);
                        if let Some(src) = self.pose_use(c, pose) {
                            self.figure(&mut panel, c, src, e.span);
                        }
                    }
                    PanelStmt::Style { who, style } => {
                        let Some(c) = self.character(who) else {
                            continue;
                        };
                        let (name, edits) = match style {
                            StyleRef::Named(n) => match self.styles.get(&n.name) {
                                Some(s) => (Some(n.name.clone()), s.edits.clone()),
                                None => {
                                    let known: Vec<String> = self.styles.keys().cloned().collect();
                                    self.unknown_style(n, known.iter().map(String::as_str));
                                    continue;
                                }
                            },
                            StyleRef::Inline(b) => (None, self.inline_style(b)),
                        };
                        panel.styles.push(StyleUse {
                            character: c,
                            name,
                            edits,
                            span: e.span,
                        });
                    }
                    PanelStmt::Action { who, verb, arg } => {
                        let Some(c) = self.character(who) else {
                            continue;
                        };
                        involved.push(c);
                        if let Some(a) = self.action(c, verb, arg.as_ref(), &stage, e.span) {
                            panel.actions.push(a);
                        }
                    }
                }
            }
            // The camera: this panel's own, or the previous panel's re-aimed.
            if let Some((spec, sp)) = own_camera {
                camera_spec = Some((spec.clone(), sp));
            }
            involved.sort_unstable();
            involved.dedup();
            let subjects: Vec<Subject> = (if involved.is_empty() {
                (0..self.cast.len()).collect()
            } else {
                involved
            })
            .into_iter()
            .map(|c| Subject {
                pose: stage[c].clone(),
                height: self.cast[c].height,
            })
            .collect();
            let (spec, sp) = camera_spec.clone().unwrap_or_else(|| {
                let word = |name: &str| ast::Ident {
                    name: name.into(),
                    span,
                };
                (
                    CameraSpec::Preset {
                        shot: word("full"),
                        angle: Some(word("front")),
                        angle_of: None,
                        on: None,
                        more: Vec::new(),
                        follow: None,
                    },
                    span,
                )
            });
            match self.camera(&spec, sp, &subjects, &stage, &out) {
                Some((cam, framing)) => {
                    panel.camera = cam;
                    panel.framing = framing;
                    panel.moves = self.camera_moves(&moves, end - start, panel.framing.is_some());
                }
                // Reported here; the next panels do not inherit it and report it again.
                None => camera_spec = None,
            }
            // Actions move characters by the panel's end.
            for a in &panel.actions {
                apply_action(a, &mut stage);
            }
            if timing.is_none() {
                prev_span = Some(span);
                continue;
            }
            prev_end = end;
            prev_span = Some(span);
            out.push(panel);
        }
        let frames = out.last().map_or(0, |p| p.end_frame);
        (out, prev_end, frames)
    }

    /// The panel's start and end times, checked against the previous panel.
    fn timing(
        &mut self,
        p: &ast::Panel,
        span: Span,
        prev_end: f64,
        prev_span: Option<Span>,
        next_start: Option<f64>,
    ) -> Option<(f64, f64)> {
        let start = match &p.start {
            Some(q) => {
                let s = self.quantity(q, Dim::Time)?;
                let last_second = MAX_FRAMES as f64 / self.fps;
                if s > last_second {
                    self.error(
                        Diagnostic::error("E0407", "panel starts after the longest animation ends")
                            .at(q.span, format!("later than {last_second:.0}s"))
                            .with_help(format!(
                                "an animation has at most {MAX_FRAMES} frames, {last_second:.0}s at {} fps",
                                self.fps
                            )),
                    );
                    return None;
                }
                if s < prev_end - 1e-9 {
                    let (message, help) = if s < 0.0 {
                        (
                            "panel starts before the animation does",
                            "the animation starts at 0s",
                        )
                    } else {
                        ("panel starts before the previous one ends", "panels are in time order and do not overlap; move this panel or shorten the one before")
                    };
                    let mut d =
                        Diagnostic::error("E0404", message).at(q.span, format!("starts at {s}s"));
                    if let Some(ps) = prev_span {
                        d = d.at(ps, format!("the previous panel ends at {prev_end}s"));
                    }
                    self.error(d.with_help(help));
                    return None;
                }
                if s > prev_end + 1e-9 {
                    self.diags.push(
                        Diagnostic::warning(
                            "W0102",
                            format!("{:.3}s gap before this panel", s - prev_end),
                        )
                        .at(
                            q.span,
                            format!("starts at {s}s, the previous panel ends at {prev_end}s"),
                        )
                        .with_help(
                            "during a gap the characters hold the previous panel's last pose",
                        ),
                    );
                }
                s
            }
            None => prev_end,
        };
        let duration = match &p.duration {
            Some(q) => {
                let d = self.quantity(q, Dim::Time)?;
                if d <= 0.0 {
                    self.error(
                        Diagnostic::error("E0402", "panel duration must be positive")
                            .at(q.span, "zero or negative duration")
                            .with_help(
                                "write how long the panel lasts, for example `2s` or `48 frames`",
                            ),
                    );
                    return None;
                }
                if d > MAX_PANEL_SECONDS {
                    self.error(
                        Diagnostic::error("E0402", "panel is longer than an hour")
                            .at(q.span, format!("{d}s"))
                            .with_help(
                                "a panel lasts at most 3600s; split long shots into several panels",
                            ),
                    );
                    return None;
                }
                d
            }
            None => match next_start {
                Some(n) if n > start => n - start,
                _ => {
                    self.error(
                        Diagnostic::error("E0405", "panel has no duration")
                            .at(span, "how long does this panel last?")
                            .with_help("write a duration after the name, e.g. `panel \"Entrance\" 2s { … }`, or give the next panel a start time with `at`"),
                    );
                    return None;
                }
            },
        };
        let end = start + duration;
        if (end * self.fps).round() <= (start * self.fps).round() {
            let q = p.duration.as_ref().map_or(span, |q| q.span);
            self.error(
                Diagnostic::error("E0402", "panel is shorter than one frame")
                    .at(q, format!("less than 1/{} s", self.fps))
                    .with_help("a panel must last at least one frame"),
            );
            return None;
        }
        Some((start, end))
    }

    /// Adds a figure, refusing a second drawing of the same character.
    fn figure(&mut self, panel: &mut Panel, character: usize, source: FigureSource, span: Span) {
        if let Some(first) = panel.figures.iter().find(|f| f.character == character) {
            let first = first.span;
            let name = self.cast[character].name.clone();
            self.error(
                Diagnostic::error("E0414", format!("`{name}` is drawn twice in this panel"))
                    .at(span, "second drawing")
                    .at(first, "first drawing")
                    .with_help(
                        "a panel shows each character once; use a new panel for the next key pose",
                    ),
            );
            return;
        }
        panel.figures.push(Figure {
            character,
            source,
            span,
        });
    }

    /// The strokes of a `draws` block; `at` is the whole statement.
    fn strokes(
        &mut self,
        c: usize,
        block: &ast::Block<ast::Stroke>,
        at: Span,
        total: &mut usize,
    ) -> Option<Vec<Stroke>> {
        let mut out: Vec<Stroke> = Vec::new();
        let mut ok = true;
        for entry in &block.entries {
            let s = &entry.value;
            let skeleton = &self.cast[c].skeleton;
            let Some(limb) = skeleton.limb(&s.limb.name) else {
                let names: Vec<&str> = skeleton.limbs.iter().map(|l| l.name.as_str()).collect();
                let mut d = Diagnostic::error("E0202", format!("unknown limb `{}`", s.limb.name))
                    .at(s.limb.span, format!("not a limb of `{}`", skeleton.name));
                d = match did_you_mean(&s.limb.name, names.iter().copied()) {
                    Some(x) => d.with_help(format!("did you mean `{x}`?")),
                    None => d.with_help(limbs_and_chains(skeleton)),
                };
                self.error(d);
                ok = false;
                continue;
            };
            let joints = limb.joints.clone();
            let is_chain = limb.chain;
            let chain_joints = limb.joints.len();
            if let Some(first) = out.iter().find(|o| o.limb == s.limb.name) {
                let first = first.span;
                self.error(
                    Diagnostic::error("E0417", format!("limb `{}` is drawn twice", s.limb.name))
                        .at(s.limb.span, "second stroke")
                        .at(first, "first stroke")
                        .with_help("draw each limb with one stroke"),
                );
                ok = false;
                continue;
            }
            if let Some(c) = &s.circle {
                let centre = self.tuple(&c.centre, 2, "a circle's centre", Dim::Pixels);
                let radius = self.quantity(&c.radius, Dim::Pixels);
                match (centre, radius) {
                    (Some(v), Some(r))
                        if v.iter().all(|x| x.abs() <= MAX_PIXELS)
                            && r > 0.0
                            && r <= MAX_PIXELS =>
                    {
                        let points = circle_points([v[0], v[1]], r);
                        *total += points.len();
                        out.push(Stroke {
                            limb: s.limb.name.clone(),
                            joints,
                            points,
                            span: entry.span,
                        });
                    }
                    (Some(_), Some(_)) => {
                        self.error(
                            Diagnostic::error("E0421", "circle out of range")
                                .at(c.span, "centre too far from the panel, or radius not positive")
                                .with_help("give a centre within ±10,000,000 px and a radius above 0, e.g. `head circle (212, 130) r 15px`"),
                        );
                        ok = false;
                    }
                    _ => ok = false,
                }
                continue;
            }
            if is_chain && s.points.len() >= 2 && s.points.len() < Limb::MIN_CHAIN_POINTS {
                let min = Limb::MIN_CHAIN_POINTS;
                self.error(
                    Diagnostic::error(
                        "E0424",
                        format!(
                            "chain stroke `{}` has {} points; a chain needs at least {min}",
                            s.limb.name,
                            s.points.len()
                        ),
                    )
                    .at(
                        entry.span,
                        format!(
                            "`{}` runs through {chain_joints} joints; two points cannot place the ones between",
                            s.limb.name
                        ),
                    )
                    .with_help(format!(
                        "draw the stroke through its bends with at least {min} points ({chain_joints}, one per joint, put the joints on them), or draw its limbs one by one"
                    )),
                );
                ok = false;
                continue;
            }
            if s.points.len() < 2 {
                self.error(
                    Diagnostic::error(
                        "E0406",
                        format!("stroke `{}` has only one point", s.limb.name),
                    )
                    .at(entry.span, "a stroke needs a start and an end")
                    .with_help("give at least two points, e.g. `arm.l (210,185) (170,270)`"),
                );
                ok = false;
                continue;
            }
            *total += s.points.len();
            if s.points.len() > MAX_POINTS_PER_STROKE || *total > MAX_POINTS {
                self.error(
                    Diagnostic::error("E0407", "too many points")
                        .at(entry.span, format!("{} points", s.points.len()))
                        .with_help(format!(
                            "a stroke has at most {MAX_POINTS_PER_STROKE} points and a storyboard at most {MAX_POINTS}"
                        )),
                );
                return None;
            }
            let mut points = Vec::with_capacity(s.points.len());
            for t in &s.points {
                match self.tuple(t, 2, "a drawing point", Dim::Pixels) {
                    Some(v) if v.iter().all(|x| x.abs() <= MAX_PIXELS) => points.push([v[0], v[1]]),
                    Some(_) => {
                        self.error(
                            Diagnostic::error("E0421", "drawing point out of range")
                                .at(t.span, "too far from the panel")
                                .with_help("drawing coordinates are pixels within ±10,000,000"),
                        );
                        ok = false;
                    }
                    None => ok = false,
                }
            }
            out.push(Stroke {
                limb: s.limb.name.clone(),
                joints,
                points,
                span: entry.span,
            });
        }
        if out.is_empty() && ok {
            self.error(
                Diagnostic::error("E0406", "a drawing needs at least one stroke")
                    .at(at, "empty drawing")
                    .with_help("draw limbs like `arm.l (210,185) (170,270)` inside the braces, or leave the statement out"),
            );
            return None;
        }
        ok.then_some(out)
    }

    fn sketch(
        &mut self,
        c: usize,
        file: FileId,
        path: &ast::Str,
        total: &mut usize,
    ) -> Option<FigureSource> {
        let (file_part, id) = crate::sketch::split_reference(&path.value);
        if !file_part.to_ascii_lowercase().ends_with(".svg") || id == Some("") {
            self.error(
                Diagnostic::error("E0105", format!("`{}` is not an SVG reference", path.value))
                    .at(path.span, "expected `file.svg` or `file.svg#group-id`")
                    .with_help("a sketch names an SVG file, relative to this storyboard, and optionally the id of the character's group after `#`"),
            );
            return None;
        }
        let resolved = load::resolve(self.path_of(file), file_part);
        // Listed even when missing, so that `ekonte watch` sees it created.
        if !self.inputs.contains(&resolved) {
            self.inputs.push(resolved.clone());
        }
        if !self.files.exists(&resolved) {
            self.error(
                Diagnostic::error("E0104", format!("sketch `{file_part}` not found"))
                    .at(path.span, format!("no file at {}", resolved.display()))
                    .with_help("paths are relative to the folder of this storyboard"),
            );
            return None;
        }
        // Not in the map: it could not be read, which the loader reported.
        let svg = self.sources.find(&resolved)?;
        let character = &self.cast[c];
        let read = crate::sketch::read_figure(&crate::sketch::Request {
            file: svg,
            text: &self.sources.get(svg).text,
            group: id,
            character: &character.name,
            skeleton: &character.skeleton,
            reference: path.span,
        });
        let strokes = match read {
            Ok(w) => {
                self.diags.extend(w.warnings);
                w.value
            }
            Err(ds) => {
                self.diags.extend(ds);
                return None;
            }
        };
        *total += strokes.iter().map(|s| s.points.len()).sum::<usize>();
        if *total > MAX_POINTS {
            self.error(
                Diagnostic::error("E0407", "too many points")
                    .at(path.span, "this sketch goes past the limit")
                    .with_help(format!("a storyboard has at most {MAX_POINTS} points")),
            );
            return None;
        }
        Some(FigureSource::Sketch {
            path: resolved,
            id: id.map(str::to_string),
            span: path.span,
            strokes,
        })
    }

    fn pose_use(&mut self, c: usize, name: &ast::Ident) -> Option<FigureSource> {
        let Some(pose) = self.poses.get(&name.name).cloned() else {
            let mut known: Vec<&str> = self.poses.keys().map(String::as_str).collect();
            known.sort_unstable();
            let mut d = Diagnostic::error("E0204", format!("unknown pose `{}`", name.name))
                .at(name.span, "no pose of this name");
            d = match did_you_mean(&name.name, known.iter().copied()) {
                Some(s) => d.with_help(format!("did you mean `{s}`?")),
                None => d.with_help(format!("the poses are {}", super::quoted_list(&known))),
            };
            self.error(d);
            return None;
        };
        let mut joints = Vec::new();
        let mut ok = true;
        for j in pose.def.joints.iter() {
            let skeleton = &self.cast[c].skeleton;
            let Some(ji) = skeleton.joint(&j.joint.name) else {
                let mut d = Diagnostic::error("E0208", format!("unknown joint `{}`", j.joint.name))
                    .at(j.joint.span, format!("not a joint of `{}`", skeleton.name))
                    .at(name.span, "pose used here");
                let names: Vec<&str> = skeleton.joints.iter().map(|x| x.name.as_str()).collect();
                d = match did_you_mean(&j.joint.name, names.iter().copied()) {
                    Some(s) => d.with_help(format!("did you mean `{s}`?")),
                    None => d.with_help(format!(
                        "the joints of `{}` are {}",
                        skeleton.name,
                        super::quoted_list(&names)
                    )),
                };
                self.error(d);
                ok = false;
                continue;
            };
            let limits = skeleton.joints[ji].limits;
            let Some(a) = self.tuple(&j.angles, 3, "a joint rotation", Dim::Angle) else {
                ok = false;
                continue;
            };
            for axis in 0..3 {
                let (lo, hi) = limits[axis];
                if a[axis] < lo - 1e-9 || a[axis] > hi + 1e-9 {
                    let axis_name = ["x", "y", "z"][axis];
                    self.error(
                        Diagnostic::error(
                            "E0408",
                            format!(
                                "`{}` cannot rotate {:.0}° about {axis_name}",
                                j.joint.name,
                                a[axis].to_degrees()
                            ),
                        )
                        .at(j.angles.items[axis].span, "outside the joint's limits")
                        .at(name.span, "pose used here")
                        .with_help(format!(
                            "`{}` rotates from {:.0}deg to {:.0}deg about {axis_name}",
                            j.joint.name,
                            lo.to_degrees(),
                            hi.to_degrees()
                        )),
                    );
                    ok = false;
                }
            }
            joints.push(JointRotation {
                joint: ji,
                angles: [a[0], a[1], a[2]],
            });
        }
        ok.then(|| FigureSource::Pose {
            name: name.name.clone(),
            joints,
        })
    }

    fn facing(&mut self, f: &Facing, c: usize, stage: &[StagePose]) -> Option<f64> {
        match f {
            Facing::Angle(q) => self.quantity(q, Dim::Angle).map(wrap_angle),
            Facing::Word(w) => match FACINGS.iter().find(|(n, _)| *n == w.name) {
                Some((_, h)) => Some(*h),
                None => {
                    let mut d = Diagnostic::error("E0211", format!("unknown facing `{}`", w.name))
                        .at(w.span, "not a direction");
                    d = match did_you_mean(&w.name, FACINGS.iter().map(|(n, _)| *n)) {
                        Some(s) => d.with_help(format!("did you mean `{s}`?")),
                        None => d.with_help("face `front`, `back`, `left`, `right`, an angle like `30deg`, or `toward NAME`"),
                    };
                    self.error(d);
                    None
                }
            },
            Facing::Toward(other) => {
                let o = self.character(other)?;
                Some(heading_to(
                    stage[c].position,
                    stage[o].position,
                    stage[c].facing,
                ))
            }
        }
    }

    fn action(
        &mut self,
        c: usize,
        verb: &ast::Ident,
        arg: Option<&ActionArg>,
        stage: &[StagePose],
        span: Span,
    ) -> Option<Action> {
        let Some(&(_, v)) = Verb::ALL.iter().find(|(n, _)| *n == verb.name) else {
            let names: Vec<&str> = Verb::ALL.iter().map(|(n, _)| *n).collect();
            let mut d = Diagnostic::error("E0210", format!("unknown action `{}`", verb.name))
                .at(verb.span, "not a verb ekonte knows");
            d = match did_you_mean(&verb.name, names.iter().copied()) {
                Some(s) => d.with_help(format!("did you mean `{s}`?")),
                None => d.with_help(format!("the verbs are {}", super::quoted_list(&names))),
            };
            self.error(d);
            return None;
        };
        let moves = matches!(
            v,
            Verb::Walks | Verb::Runs | Verb::Jumps | Verb::Reaches | Verb::Turns
        );
        let target = match arg {
            None if v == Verb::Turns => {
                self.error(
                    Diagnostic::error("E0419", "`turns` needs a direction")
                        .at(span, "turn where?")
                        .with_help("write `turns left`, `turns right`, `turns around`, `turns 45deg` or `turns toward NAME`"),
                );
                return None;
            }
            None => None,
            Some(ActionArg::Point(t)) if moves => {
                let p = self.tuple(t, 2, "a stage position", Dim::Length)?;
                if p.iter().any(|x| x.abs() > MAX_STAGE) {
                    self.error(
                        Diagnostic::error("E0421", "stage position out of range")
                            .at(t.span, "too far from the stage")
                            .with_help(format!(
                                "characters stay within {MAX_STAGE}m of the origin"
                            )),
                    );
                    return None;
                }
                Some(ActionTarget::Point {
                    position: [p[0], p[1]],
                })
            }
            Some(ActionArg::Toward(o)) => Some(ActionTarget::Character {
                character: self.character(o)?,
            }),
            Some(ActionArg::Amount(q)) if v == Verb::Turns => {
                let a = self.quantity(q, Dim::Angle)?;
                Some(ActionTarget::Heading {
                    facing: wrap_angle(stage[c].facing + a),
                })
            }
            Some(ActionArg::Word(w)) if v == Verb::Turns => {
                let turn = match w.name.as_str() {
                    "left" => FRAC_PI_2,
                    "right" => -FRAC_PI_2,
                    "around" => PI,
                    _ => {
                        self.error(
                            Diagnostic::error("E0211", format!("cannot turn `{}`", w.name))
                                .at(w.span, "not a turning direction")
                                .with_help(
                                    "turn `left`, `right`, `around`, by an angle, or `toward NAME`",
                                ),
                        );
                        return None;
                    }
                };
                Some(ActionTarget::Heading {
                    facing: wrap_angle(stage[c].facing + turn),
                })
            }
            Some(other) => {
                let what = match other {
                    ActionArg::Point(t) => t.span,
                    ActionArg::Amount(q) => q.span,
                    ActionArg::Word(w) | ActionArg::Toward(w) => w.span,
                };
                self.error(
                    Diagnostic::error(
                        "E0419",
                        format!("`{}` does not take this target", verb.name),
                    )
                    .at(what, "unexpected target")
                    .with_help(format!(
                        "`{}` takes {}",
                        verb.name,
                        match v {
                            Verb::Walks | Verb::Runs | Verb::Jumps | Verb::Reaches =>
                                "a point like `to (1m, 0m)` or `toward NAME`",
                            _ => "no target, or `toward NAME`",
                        }
                    )),
                );
                return None;
            }
        };
        Some(Action {
            character: c,
            verb: v,
            target,
            span,
        })
    }
}

/// Moves a character to where its action leaves it.
fn apply_action(a: &Action, stage: &mut [StagePose]) {
    let c = a.character;
    match (&a.verb, &a.target) {
        (Verb::Walks | Verb::Runs | Verb::Jumps, Some(ActionTarget::Point { position })) => {
            let from = stage[c].position;
            if (position[0] - from[0]).hypot(position[1] - from[1]) > 1e-6 {
                stage[c].facing = heading_to(from, *position, stage[c].facing);
            }
            stage[c].position = *position;
        }
        (Verb::Walks | Verb::Runs | Verb::Turns, Some(ActionTarget::Character { character })) => {
            let to = stage[*character].position;
            stage[c].facing = heading_to(stage[c].position, to, stage[c].facing);
        }
        (Verb::Turns, Some(ActionTarget::Point { position })) => {
            stage[c].facing = heading_to(stage[c].position, *position, stage[c].facing);
        }
        (_, Some(ActionTarget::Heading { facing })) => stage[c].facing = *facing,
        _ => {}
    }
}

/// The heading from one floor point towards another (or `fallback` when they coincide).
fn heading_to(from: [f64; 2], to: [f64; 2], fallback: f64) -> f64 {
    let (dx, dz) = (to[0] - from[0], to[1] - from[1]);
    if dx.hypot(dz) < 1e-9 {
        fallback
    } else {
        dx.atan2(dz)
    }
}

/// An angle in (-π, π].
fn wrap_angle(a: f64) -> f64 {
    let mut x = a.rem_euclid(2.0 * PI);
    if x > PI {
        x -= 2.0 * PI;
    }
    x
}

/// Points on a circle stroke (`head circle (x, y) r 15px`): a closed
/// polyline from the bottom of the circle round and back to it.
pub const CIRCLE_POINTS: usize = 24;

/// The closed polyline of a circle in panel pixels (y down): the first
/// point, repeated at the end, is the bottom.
fn circle_points(centre: [f64; 2], radius: f64) -> Vec<[f64; 2]> {
    (0..=CIRCLE_POINTS)
        .map(|i| {
            let a = std::f64::consts::TAU * (i % CIRCLE_POINTS) as f64 / CIRCLE_POINTS as f64;
            [centre[0] + radius * a.sin(), centre[1] + radius * a.cos()]
        })
        .collect()
}

/// The help of an unknown limb without a near name: the limbs, then the
/// chains.
fn limbs_and_chains(skeleton: &Skeleton) -> String {
    let (limbs, chains) = skeleton.limb_names();
    let mut help = format!("the limbs are {}", super::quoted_list(&limbs));
    if !chains.is_empty() {
        help += &format!(
            "; the chains (one stroke each) are {}",
            super::quoted_list(&chains)
        );
    }
    help
}
