//! Panel cameras: presets (shot size and angle aimed at characters), named
//! cameras and explicit eye, target and lens.

use super::camera_line::{
    beside_azimuth, established_side, two_shot_azimuth, BEHIND, REVERSE_TURN, REVERSE_X,
    SHOULDER_TURN, SHOULDER_X, STAGED_ANGLES,
};
use super::defs::{Angle, NamedCamera, Shot};
use super::Checker;
use crate::board::{Camera, Follow, Framing, Panel, Projection, StagePose};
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
        before: &[Panel],
    ) -> Option<(Camera, Option<Framing>)> {
        match spec {
            CameraSpec::Explicit(props) => {
                let c = self.camera_props(props, span)?;
                Some((from_named(c, None, span), None))
            }
            CameraSpec::Preset {
                shot,
                angle,
                angle_of,
                on,
                more,
                follow,
            } => {
                if angle.is_none() && on.is_none() && follow.is_none() {
                    if let Some(c) = self.cameras.get(&shot.name) {
                        return Some((from_named(c.clone(), Some(shot.name.clone()), span), None));
                    }
                }
                // `camera two-shot` is a cowboy two-shot.
                let alias = shot.name == "two-shot" && angle.is_none();
                let shot_name = if alias { "cowboy" } else { shot.name.as_str() };
                let staged = if alias {
                    Some("two-shot")
                } else {
                    angle
                        .as_ref()
                        .map(|a| a.name.as_str())
                        .filter(|a| STAGED_ANGLES.contains(a))
                };
                let Some(s) = self.shots.get(shot_name).cloned() else {
                    self.unknown_camera(shot);
                    return None;
                };
                let a = match angle {
                    _ if staged.is_some() => Angle {
                        azimuth: 0.0,
                        elevation: 0.0,
                    },
                    None => Angle {
                        azimuth: 0.0,
                        elevation: 0.0,
                    },
                    Some(a) => self.angle(a)?,
                };
                if let (Some(extra), None) = (angle_of, staged.filter(|s| *s != "two-shot")) {
                    let d = Diagnostic::error(
                        "E0430",
                        format!("the angle `{}` names no character", angle.as_ref().map_or("", |a| a.name.as_str())),
                    )
                    .at(extra.span, "not expected here")
                    .with_help("write the characters framed after `on`, like `camera medium three-quarter on aki, ren`");
                    self.error(d);
                    return None;
                }
                let chosen: Vec<Subject>;
                let subjects = if let Some(first) = on {
                    let mut v: Vec<Subject> = Vec::new();
                    for who in std::iter::once(first).chain(more) {
                        let i = self.character(who)?;
                        if v.iter().any(|s| s.pose.character == i) {
                            self.error(
                                Diagnostic::error(
                                    "E0431",
                                    format!("`{}` is framed twice", who.name),
                                )
                                .at(who.span, "named again")
                                .with_help("name each character once after `on`"),
                            );
                            return None;
                        }
                        let pose = stage.iter().find(|p| p.character == i)?.clone();
                        v.push(Subject {
                            pose,
                            height: self.cast[i].height,
                        });
                    }
                    chosen = v;
                    &chosen[..]
                } else {
                    subjects
                };
                let mut name = shot.name.clone();
                if let Some(a) = angle {
                    name = format!("{name} {}", a.name);
                }
                if let Some(w) = angle_of {
                    name = format!("{name} {}", w.name);
                }
                if let Some(o) = on {
                    name = format!("{name} on {}", o.name);
                    for m in more {
                        name = format!("{name}, {}", m.name);
                    }
                }
                let follow = match follow.as_ref().map(|f| f.name.as_str()) {
                    Some("locked") => Follow::Locked,
                    Some("panning") => Follow::Panning,
                    _ => Follow::Tracking,
                };
                let mut framing = framing(shot_name, &s, &a, subjects, follow);
                if let Some(kind) = staged {
                    let partner = match angle_of {
                        Some(who) => Some(self.character(who)?),
                        None => None,
                    };
                    self.stage_framing(
                        &mut framing,
                        kind,
                        partner,
                        angle_of.as_ref(),
                        span,
                        stage,
                        before,
                    )?;
                }
                let camera = self.start_camera(&framing, subjects, name, span);
                Some((camera, Some(framing)))
            }
        }
    }

    /// Places a staged angle (`two-shot`, `over-the-shoulder X`,
    /// `reverse [X]`) on the line of action, on the side `before` has
    /// established: sets `framing`'s azimuth, and for the two shots past a
    /// partner its lens (lengthened so that the camera stands behind the
    /// partner) and shoulder. E0436–E0438 when the characters do not make
    /// a line.
    #[allow(clippy::too_many_arguments)]
    fn stage_framing(
        &mut self,
        framing: &mut Framing,
        kind: &str,
        partner: Option<usize>,
        partner_name: Option<&Ident>,
        span: Span,
        stage: &[StagePose],
        before: &[Panel],
    ) -> Option<()> {
        let at = |c: usize| stage.iter().find(|p| p.character == c).map(|p| p.position);
        let cast = self.cast.len();
        if kind == "two-shot" {
            let [a, b, ..] = framing.subjects[..] else {
                self.error(
                    Diagnostic::error("E0437", "a two-shot needs two characters")
                        .at(span, "this camera frames one")
                        .with_help("name both after `on`, like `camera two-shot on aki, ren`"),
                );
                return None;
            };
            let line = (a.min(b), a.max(b));
            let sign = established_side(before, cast, line, stage);
            framing.azimuth =
                two_shot_azimuth(at(line.0)?, at(line.1)?, sign).unwrap_or(framing.azimuth);
            return Some(());
        }
        let subject = *framing.subjects.first()?;
        let partner = match partner {
            Some(p) => p,
            None if kind == "reverse" && cast == 2 => 1 - subject.min(1),
            None => {
                let (code, what, example) = if kind == "reverse" {
                    (
                        "E0438",
                        "`reverse` needs the character it is the reverse of",
                        "camera medium reverse ren on aki",
                    )
                } else {
                    ("E0436", "`over-the-shoulder` needs the character whose shoulder is in the foreground", "camera medium over-the-shoulder ren on aki")
                };
                self.error(
                    Diagnostic::error(code, what)
                        .at(span, "no character named after the angle")
                        .with_help(format!("name them after the angle, like `{example}`")),
                );
                return None;
            }
        };
        if framing.subjects.contains(&partner) {
            let who = partner_name.map_or(span, |w| w.span);
            self.error(
                Diagnostic::error(
                    "E0436",
                    format!("`{kind}` past a character who is framed"),
                )
                .at(who, "also framed after `on`")
                .with_help("the shoulder (or partner) is another character than those framed, like `camera medium over-the-shoulder ren on aki`"),
            );
            return None;
        }
        let line = (subject.min(partner), subject.max(partner));
        let sign = established_side(before, cast, line, stage);
        let (y, x) = (at(subject)?, at(partner)?);
        let (a, b) = (at(line.0)?, at(line.1)?);
        let l = (x[0] - y[0]).hypot(x[1] - y[1]);
        // The distance the shot needs with the preset lens, straight along
        // the line; a longer lens when that would stand before the partner.
        framing.azimuth = (x[0] - y[0]).atan2(x[1] - y[1]);
        let standing = |f: &Framing| {
            let who = [(
                &self.cast[subject].skeleton,
                self.cast[subject].height,
                stage.iter().find(|p| p.character == subject)?,
            )];
            Some(crate::framing::follow::standing_camera(f, &who).0)
        };
        let eye = standing(framing)?;
        let d0 = (eye[0] - y[0]).hypot(eye[2] - y[1]).max(0.3);
        // A reverse keeps the preset lens: the partner is out of frame
        // (often behind the camera), not in the foreground.
        let need = if kind == "reverse" { 0.0 } else { l + BEHIND };
        let distance = if d0 < need {
            let t = (framing.fov_y / 2.0).tan() * d0 / need;
            framing.fov_y = 2.0 * t.atan();
            need
        } else {
            d0
        };
        let tan_x = (framing.fov_y / 2.0).tan() * crate::framing::fit::ASPECT;
        let (x_at, least) = if kind == "reverse" {
            (REVERSE_X, REVERSE_TURN)
        } else {
            (SHOULDER_X, SHOULDER_TURN)
        };
        framing.azimuth = beside_azimuth(y, x, (a, b), sign, distance, tan_x * x_at, least)
            .unwrap_or(framing.azimuth);
        if kind == "over-the-shoulder" {
            framing.shoulder = Some(partner);
        }
        Some(())
    }

    /// The angle called `a`, or E0207.
    fn angle(&mut self, a: &Ident) -> Option<Angle> {
        if let Some(a) = self.angles.get(&a.name) {
            return Some(a.clone());
        }
        let known: Vec<&str> = self.angles.keys().map(String::as_str).collect();
        let mut d = Diagnostic::error("E0207", format!("unknown camera angle `{}`", a.name))
            .at(a.span, "not an angle");
        d = match did_you_mean(&a.name, known.iter().copied()) {
            Some(s) => d.with_help(format!("did you mean `{s}`?")),
            None => {
                let mut k = known.clone();
                k.sort_unstable();
                d.with_help(format!("the angles are {}", super::quoted_list(&k)))
            }
        };
        self.error(d);
        None
    }

    /// The camera at the panel's start: `framing` composed on its subjects
    /// standing at their stage places (their arms left out), which the
    /// drawings of the panel are read through.
    fn start_camera(
        &mut self,
        framing: &Framing,
        subjects: &[Subject],
        name: String,
        span: Span,
    ) -> Camera {
        let key = standing_key(framing, subjects);
        let (eye, target) = match self.standing_cameras.get(&key) {
            Some(&placed) => placed,
            None => {
                let standing: Vec<(&crate::skeleton::Skeleton, f64, &StagePose)> = subjects
                    .iter()
                    .map(|s| (&self.cast[s.pose.character].skeleton, s.height, &s.pose))
                    .collect();
                let placed = crate::framing::follow::standing_camera(framing, &standing);
                self.standing_cameras.insert(key, placed);
                placed
            }
        };
        Camera {
            eye,
            target,
            projection: Projection::Perspective {
                fov_y: framing.fov_y,
            },
            preset: Some(name),
            span,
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

/// What [`crate::framing::follow::standing_camera`] depends on, as text:
/// every field of the framing and of each subject's stage pose and height
/// (`{:?}` writes each float exactly), the character by its index (the
/// cast, and so each character's skeleton, is fixed before panels are
/// checked).
pub(crate) fn standing_key(framing: &Framing, subjects: &[Subject]) -> String {
    use std::fmt::Write;
    let mut key = format!("{framing:?}");
    for s in subjects {
        let _ = write!(key, "|{:?} {:?}", s.pose, s.height);
    }
    key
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

/// The framing of a preset: `shot` of `subjects` from `angle`'s azimuth
/// relative to the subject's facing (or the audience's, for several
/// subjects).
fn framing(
    name: &str,
    shot: &Shot,
    angle: &Angle,
    subjects: &[Subject],
    follow: Follow,
) -> Framing {
    let heading = match subjects {
        [one] => one.pose.facing,
        _ => 0.0,
    };
    Framing {
        shot: name.to_string(),
        extent: [shot.frames, shot.height],
        subjects: subjects.iter().map(|s| s.pose.character).collect(),
        azimuth: heading + angle.azimuth,
        elevation: angle.elevation,
        fov_y: PRESET_FOV_Y,
        follow,
        shoulder: None,
    }
}
