//! Panel cameras: presets (shot size and angle aimed at characters), named
//! cameras and explicit eye, target and lens.

use super::defs::{Angle, NamedCamera, Shot};
use super::Checker;
use crate::board::{Camera, Projection, StagePose};
use crate::diag::{did_you_mean, Diagnostic};
use crate::source::Span;
use crate::syntax::ast::{CameraSpec, Ident};

/// Vertical field of view of the preset cameras: a 50 mm lens on a 35 mm
/// frame (24 mm high), about 27°.
pub const PRESET_FOV_Y: f64 = 0.47177568201255004; // 2·atan(12/50)

/// What a preset camera is aimed at: characters' stage poses and heights.
pub struct Subject {
    pub pose: StagePose,
    pub height: f64,
}

impl Checker<'_> {
    /// Resolves a panel's camera statement. `subjects` are the characters the
    /// panel is about (used when the statement names none with `on`).
    pub(crate) fn camera(
        &mut self,
        spec: &CameraSpec,
        span: Span,
        subjects: &[Subject],
        stage: &[StagePose],
    ) -> Option<Camera> {
        match spec {
            CameraSpec::Explicit(props) => {
                let c = self.camera_props(props, span)?;
                Some(from_named(c, None, span))
            }
            CameraSpec::Preset { shot, angle, on } => {
                if angle.is_none() && on.is_none() {
                    if let Some(c) = self.cameras.get(&shot.name) {
                        return Some(from_named(c.clone(), Some(shot.name.clone()), span));
                    }
                }
                let Some(s) = self.shots.get(&shot.name).cloned() else {
                    self.unknown_camera(shot);
                    return None;
                };
                let a = match angle {
                    None => Angle {
                        azimuth: 0.0,
                        elevation: 0.0,
                    },
                    Some(a) => match self.angles.get(&a.name) {
                        Some(a) => a.clone(),
                        None => {
                            let known: Vec<&str> = self.angles.keys().map(String::as_str).collect();
                            let mut d = Diagnostic::error(
                                "E0207",
                                format!("unknown camera angle `{}`", a.name),
                            )
                            .at(a.span, "not an angle");
                            d = match did_you_mean(&a.name, known.iter().copied()) {
                                Some(s) => d.with_help(format!("did you mean `{s}`?")),
                                None => {
                                    let mut k = known.clone();
                                    k.sort_unstable();
                                    d.with_help(format!(
                                        "the angles are {}",
                                        super::quoted_list(&k)
                                    ))
                                }
                            };
                            self.error(d);
                            return None;
                        }
                    },
                };
                let chosen: Vec<Subject>;
                let subjects = match on {
                    Some(who) => {
                        let i = self.character(who)?;
                        let pose = stage.iter().find(|p| p.character == i)?.clone();
                        chosen = vec![Subject {
                            pose,
                            height: self.cast[i].height,
                        }];
                        &chosen[..]
                    }
                    None => subjects,
                };
                let mut name = shot.name.clone();
                if let Some(a) = angle {
                    name = format!("{name} {}", a.name);
                }
                if let Some(o) = on {
                    name = format!("{name} on {}", o.name);
                }
                Some(preset(&s, &a, subjects, name, span))
            }
        }
    }

    fn unknown_camera(&mut self, shot: &Ident) {
        let mut known: Vec<&str> = self
            .shots
            .keys()
            .chain(self.cameras.keys())
            .map(String::as_str)
            .collect();
        known.sort_unstable();
        let mut d = Diagnostic::error("E0206", format!("unknown shot or camera `{}`", shot.name))
            .at(shot.span, "not a shot size or a named camera");
        d = match did_you_mean(&shot.name, known.iter().copied()) {
            Some(s) => d.with_help(format!("did you mean `{s}`?")),
            None => d.with_help(format!(
                "write a shot and an angle like `camera full front`; the shots are {}",
                super::quoted_list(&known)
            )),
        };
        self.error(d);
    }
}

fn from_named(c: NamedCamera, preset: Option<String>, span: Span) -> Camera {
    Camera {
        eye: c.eye,
        target: c.target,
        projection: c.projection,
        preset,
        span,
    }
}

/// Places a preset camera: aimed at the subjects' centre at the shot's share
/// of their height, far enough to frame the shot (and all subjects), from the
/// angle's azimuth relative to the subject's facing (or the audience's, for
/// several subjects).
fn preset(shot: &Shot, angle: &Angle, subjects: &[Subject], name: String, span: Span) -> Camera {
    let n = subjects.len().max(1) as f64;
    let (mut cx, mut cz, mut h) = (0.0, 0.0, 0.0);
    for s in subjects {
        cx += s.pose.position[0];
        cz += s.pose.position[1];
        h += s.height;
    }
    if subjects.is_empty() {
        h = 1.7;
    }
    let (cx, cz, h) = (cx / n, cz / n, h / n);
    let spread = subjects
        .iter()
        .map(|s| ((s.pose.position[0] - cx).powi(2) + (s.pose.position[1] - cz).powi(2)).sqrt())
        .fold(0.0, f64::max);
    let heading = match subjects {
        [one] => one.pose.facing,
        _ => 0.0,
    };
    // A 16:9 frame: the width framed must hold every subject.
    let framed = shot.frames.max((2.0 * spread + 1.0) * 9.0 / 16.0);
    let distance = (framed / 2.0) / (PRESET_FOV_Y / 2.0).tan();
    let az = heading + angle.azimuth;
    let el = angle.elevation;
    let target = [cx, shot.height * h, cz];
    let eye = [
        target[0] + distance * el.cos() * az.sin(),
        target[1] + distance * el.sin(),
        target[2] + distance * el.cos() * az.cos(),
    ];
    Camera {
        eye,
        target,
        projection: Projection::Perspective {
            fov_y: PRESET_FOV_Y,
        },
        preset: Some(name),
        span,
    }
}
