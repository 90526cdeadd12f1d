//! Named definitions: shots, angles, cameras, poses, styles and skeletons.
//! The stdlib's come first; a user's definition may shadow a stdlib one but
//! not another of the user's.

use super::load::SourcedItem;
use super::units::Dim;
use super::{Checker, KEYWORDS};
use crate::board::{Projection, StyleEdit};
use crate::diag::Diagnostic;
use crate::source::Span;
use crate::syntax::ast::{self, CameraProp, Ident, Item};
use std::collections::HashMap;

/// A preset shot size.
#[derive(Debug, Clone)]
pub struct Shot {
    /// Vertical extent framed, metres.
    pub frames: f64,
    /// Height of the aim point as a fraction of the character's height.
    pub height: f64,
}

/// A preset camera angle.
#[derive(Debug, Clone)]
pub struct Angle {
    pub azimuth: f64,
    pub elevation: f64,
}

/// A camera given by eye, target and lens.
#[derive(Debug, Clone)]
pub struct NamedCamera {
    pub eye: [f64; 3],
    pub target: [f64; 3],
    pub projection: Projection,
}

/// A named pose, kept as syntax until a character uses it (its joints are
/// resolved against that character's skeleton).
#[derive(Debug, Clone)]
pub struct Pose {
    pub def: ast::PoseDef,
}

/// A named style, resolved to edits.
#[derive(Debug, Clone)]
pub struct Style {
    pub edits: Vec<StyleEdit>,
}

/// Where each user definition was first made, per kind, for duplicates.
type Seen = HashMap<(&'static str, String), Span>;

impl Checker<'_> {
    /// Collects every definition, skeletons first so later ones can refer to them.
    pub(crate) fn definitions(&mut self, items: &[SourcedItem]) {
        let mut seen = Seen::new();
        for it in items {
            if let Item::Skeleton(def) = &it.item {
                if self.defined(&mut seen, "skeleton", &def.name, it.stdlib) {
                    if let Some(s) = self.skeleton_def(def) {
                        self.skeletons
                            .insert(def.name.name.clone(), (s, def.name.span));
                    }
                }
            }
        }
        for it in items {
            match &it.item {
                Item::Shot(d) if self.defined(&mut seen, "shot", &d.name, it.stdlib) => {
                    let frames = self.quantity(&d.frames, Dim::Length);
                    let height = self.quantity(&d.height, Dim::Ratio);
                    if let (Some(frames), Some(height)) = (frames, height) {
                        if frames <= 0.0 || frames > 1000.0 {
                            self.error(range_error(
                                &d.frames,
                                "a shot frames between 0m and 1000m",
                            ));
                        } else if !(0.0..=1.5).contains(&height) {
                            self.error(range_error(
                                &d.height,
                                "a shot aims between 0% and 150% of the height",
                            ));
                        } else {
                            self.shots
                                .insert(d.name.name.clone(), Shot { frames, height });
                        }
                    }
                }
                Item::Angle(d) if self.defined(&mut seen, "angle", &d.name, it.stdlib) => {
                    let az = self.quantity(&d.azimuth, Dim::Angle);
                    let el = self.quantity(&d.elevation, Dim::Angle);
                    if let (Some(azimuth), Some(elevation)) = (az, el) {
                        if elevation.abs() > 89f64.to_radians() {
                            self.error(range_error(
                                &d.elevation,
                                "an elevation between -89deg and 89deg",
                            ));
                        } else {
                            self.angles
                                .insert(d.name.name.clone(), Angle { azimuth, elevation });
                        }
                    }
                }
                Item::Camera(d) if self.defined(&mut seen, "camera", &d.name, it.stdlib) => {
                    if let Some(c) = self.camera_props(&d.props, d.name.span) {
                        self.cameras.insert(d.name.name.clone(), c);
                    }
                }
                Item::Pose(d) if self.defined(&mut seen, "pose", &d.name, it.stdlib) => {
                    self.pose_def(d);
                    self.poses
                        .insert(d.name.name.clone(), Pose { def: d.clone() });
                }
                Item::Style(d) => {
                    self.defined(&mut seen, "style", &d.name, it.stdlib);
                }
                Item::Retarget(d) if self.defined(&mut seen, "retarget", &d.name, it.stdlib) => {
                    self.retarget_def(d);
                }
                _ => {}
            }
        }
        self.style_defs(items);
    }

    /// Records a definition; reports a keyword as a name or a duplicate.
    /// Returns whether the definition should be used.
    pub(crate) fn defined(
        &mut self,
        seen: &mut Seen,
        kind: &'static str,
        name: &Ident,
        stdlib: bool,
    ) -> bool {
        if KEYWORDS.contains(&name.name.as_str()) {
            self.error(keyword_error(name, kind));
            return false;
        }
        if stdlib {
            return true;
        }
        let key = (kind, name.name.clone());
        if let Some(first) = seen.get(&key) {
            self.error(
                Diagnostic::error("E0209", format!("{kind} `{}` is defined twice", name.name))
                    .at(name.span, "defined again here")
                    .at(*first, "first defined here")
                    .with_help(format!("rename one of them or remove the second {kind}")),
            );
            return false;
        }
        seen.insert(key, name.span);
        true
    }

    fn pose_def(&mut self, d: &ast::PoseDef) {
        for j in d.joints.iter() {
            if let Some(a) = self.tuple(&j.angles, 3, "a joint rotation", Dim::Angle) {
                if a.iter().any(|x| x.abs() > std::f64::consts::TAU) {
                    self.error(
                        Diagnostic::error(
                            "E0408",
                            format!("rotation of `{}` is more than a full turn", j.joint.name),
                        )
                        .at(j.angles.span, "each angle must be within ±360deg")
                        .with_help(
                            "a joint rotation is three angles about the joint's X, Y and Z axes",
                        ),
                    );
                }
            }
        }
    }

    fn retarget_def(&mut self, d: &ast::RetargetDef) {
        let humanoid: Vec<String> = self
            .skeletons
            .get("humanoid")
            .map(|(s, _)| s.joints.iter().map(|j| j.name.clone()).collect())
            .unwrap_or_default();
        for e in d.entries.iter() {
            if !humanoid.contains(&e.target.name) {
                let mut diag =
                    Diagnostic::error("E0208", format!("unknown joint `{}`", e.target.name))
                        .at(e.target.span, "not a joint of `humanoid`");
                if let Some(s) =
                    crate::diag::did_you_mean(&e.target.name, humanoid.iter().map(String::as_str))
                {
                    diag = diag.with_help(format!("did you mean `{s}`?"));
                }
                self.error(diag);
            }
        }
    }

    /// Resolves a block of camera properties: `eye` and `target` required,
    /// `lens`, `fov` or `orthographic` optional.
    pub(crate) fn camera_props(
        &mut self,
        props: &ast::Block<CameraProp>,
        at: Span,
    ) -> Option<NamedCamera> {
        let mut eye = None;
        let mut target = None;
        let mut projection = Projection::Perspective {
            fov_y: super::camera::PRESET_FOV_Y,
        };
        let mut ok = true;
        for p in props.iter() {
            match p {
                CameraProp::Eye(t) => {
                    eye = self
                        .tuple(t, 3, "the eye", Dim::Length)
                        .map(|v| [v[0], v[1], v[2]])
                }
                CameraProp::Target(t) => {
                    target = self
                        .tuple(t, 3, "the target", Dim::Length)
                        .map(|v| [v[0], v[1], v[2]])
                }
                CameraProp::Lens(q) => match self.quantity(q, Dim::Length) {
                    Some(f) if (0.004..=2.0).contains(&f) => {
                        // 35 mm-equivalent focal length: the frame is 24 mm high.
                        projection = Projection::Perspective {
                            fov_y: 2.0 * (0.012 / f).atan(),
                        }
                    }
                    Some(_) => {
                        ok = false;
                        self.error(range_error(q, "a lens between 4mm and 2000mm"))
                    }
                    None => ok = false,
                },
                CameraProp::Fov(q) => match self.quantity(q, Dim::Angle) {
                    Some(f) if f > 1f64.to_radians() && f < 170f64.to_radians() => {
                        projection = Projection::Perspective { fov_y: f }
                    }
                    Some(_) => {
                        ok = false;
                        self.error(range_error(q, "a field of view between 1deg and 170deg"))
                    }
                    None => ok = false,
                },
                CameraProp::Orthographic(q) => match self.quantity(q, Dim::Length) {
                    Some(h) if h > 0.0 && h <= 1000.0 => {
                        projection = Projection::Orthographic { height: h }
                    }
                    Some(_) => {
                        ok = false;
                        self.error(range_error(
                            q,
                            "an orthographic view between 0m and 1000m high",
                        ))
                    }
                    None => ok = false,
                },
            }
        }
        let (Some(eye), Some(target)) = (eye, target) else {
            // A line of the block that could not be read may hold the missing
            // property: the syntax error explains it already.
            let syntax_error_inside = self.diags.iter().any(|d| {
                d.is_error()
                    && d.span().is_some_and(|s| {
                        s.file == at.file && s.start >= at.start && s.end <= at.end
                    })
            });
            if ok && !syntax_error_inside {
                self.error(
                    Diagnostic::error("E0420", "a camera needs an `eye` and a `target`")
                        .at(at, "incomplete camera")
                        .with_help(
                            "write `eye (0m, 1.6m, 5m)` and `target (0m, 1m, 0m)` in the block",
                        ),
                );
            }
            return None;
        };
        let d: f64 = (0..3)
            .map(|i| (eye[i] - target[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        if d < 1e-3 {
            self.error(
                Diagnostic::error("E0411", "the camera's eye and target are the same point")
                    .at(at, "this camera looks nowhere")
                    .with_help("move the eye away from the target"),
            );
            return None;
        }
        if d > 10_000.0 || eye.iter().chain(&target).any(|x| x.abs() > 10_000.0) {
            self.error(
                Diagnostic::error("E0412", "the camera is too far away")
                    .at(at, "more than 10 km from the stage")
                    .with_help("cameras must stay within 10 km of the stage origin"),
            );
            return None;
        }
        if ok {
            Some(NamedCamera {
                eye,
                target,
                projection,
            })
        } else {
            None
        }
    }
}

/// A value outside its allowed range.
pub(crate) fn range_error(q: &ast::Quantity, allowed: &str) -> Diagnostic {
    Diagnostic::error(
        "E0421",
        format!(
            "`{}{}` is out of range",
            q.raw,
            q.unit.map_or("", |u| u.as_str())
        ),
    )
    .at(q.span, "out of range")
    .with_help(format!("expected {allowed}"))
}

/// A keyword used as a name.
pub(crate) fn keyword_error(name: &Ident, kind: &str) -> Diagnostic {
    Diagnostic::error(
        "E0212",
        format!("`{}` is a keyword and cannot name a {kind}", name.name),
    )
    .at(name.span, "reserved word")
    .with_help(format!("choose another name, for example `{}1`", name.name))
}
