//! Camera moves inside a panel (issue 14): `camera pushes in to close-up
//! over 1s from 0.5s`, `camera pans left 30deg`, `camera dollies to (1m,
//! 1.6m, 3m)`, `camera zooms to 85mm`, `camera orbits 90deg ease-out`…

use super::units::Dim;
use super::Checker;
use crate::board::{CameraMove, Easing, MoveKind};
use crate::diag::Diagnostic;
use crate::source::Span;
use crate::syntax::ast::{MoveArg, MoveSpec, MoveTiming};

/// What each move verb takes, for the help of a bad argument.
fn usage(verb: &str) -> &'static str {
    match verb {
        "pushes" => "`camera pushes in to close-up`",
        "pulls" => "`camera pulls out to wide`",
        "pans" => "an angle, like `camera pans left 30deg` or `camera pans -30deg`",
        "tilts" => "an angle, like `camera tilts up 10deg`",
        "orbits" => "an angle, like `camera orbits left 90deg`",
        "dollies" => "a distance or a point, like `camera dollies in 1m` or `camera dollies to (0m, 1.6m, 4m)`",
        "trucks" => "a distance, like `camera trucks right 1m`",
        "cranes" => "a distance, like `camera cranes up 0.5m`",
        _ => "a focal length or a field of view, like `camera zooms to 85mm`",
    }
}

impl Checker<'_> {
    /// Resolves a panel's camera moves; `duration` is the panel's, `framed`
    /// whether its camera frames subjects (a push or pull needs it).
    pub(crate) fn camera_moves(
        &mut self,
        moves: &[(&MoveSpec, Span)],
        duration: f64,
        framed: bool,
    ) -> Vec<CameraMove> {
        moves
            .iter()
            .filter_map(|&(m, span)| self.camera_move(m, span, duration, framed))
            .collect()
    }

    fn camera_move(
        &mut self,
        m: &MoveSpec,
        span: Span,
        duration: f64,
        framed: bool,
    ) -> Option<CameraMove> {
        let kind = self.move_kind(m, span, framed)?;
        let (mut from, mut over, mut easing) = (None, None, None);
        for t in &m.timing {
            let (slot_span, dup) = match t {
                MoveTiming::From(q) => {
                    (q.span, from.replace(self.quantity(q, Dim::Time)?).is_some())
                }
                MoveTiming::Over(q) => {
                    (q.span, over.replace(self.quantity(q, Dim::Time)?).is_some())
                }
                MoveTiming::Ease(e) => (
                    e.span,
                    easing
                        .replace(match e.name.as_str() {
                            "linear" => Easing::Linear,
                            "ease-in" => Easing::EaseIn,
                            "ease-out" => Easing::EaseOut,
                            _ => Easing::EaseInOut,
                        })
                        .is_some(),
                ),
            };
            if dup {
                self.error(
                    Diagnostic::error("E0433", "the move's timing is given twice")
                        .at(slot_span, "given again")
                        .with_help("give each of `from`, `over` and the easing once"),
                );
                return None;
            }
        }
        let from = from.unwrap_or(0.0);
        if !((0.0..duration.max(0.0)).contains(&from) || from == 0.0 && duration == 0.0) {
            self.error(
                Diagnostic::error("E0434", "the move starts outside its panel")
                    .at(span, format!("starts {from}s into a panel of {duration}s"))
                    .with_help(
                        "`from` is the time after the panel's start; keep it inside the panel",
                    ),
            );
            return None;
        }
        let over = over.unwrap_or(duration - from);
        if over <= 0.0 && duration > 0.0 {
            self.error(
                Diagnostic::error("E0434", "the move takes no time")
                    .at(span, "this move")
                    .with_help("give it a duration, like `over 1s`"),
            );
            return None;
        }
        if from + over > duration + 1e-9 {
            self.error(
                Diagnostic::warning("W0430", "the move ends after its panel")
                    .at(
                        span,
                        format!("ends {:.3}s into a panel of {duration}s", from + over),
                    )
                    .with_help(
                        "the cut comes before the move ends; shorten it or lengthen the panel",
                    ),
            );
        }
        Some(CameraMove {
            kind,
            from,
            over,
            easing: easing.unwrap_or(Easing::EaseInOut),
            span,
        })
    }

    fn move_kind(&mut self, m: &MoveSpec, span: Span, framed: bool) -> Option<MoveKind> {
        let verb = m.verb.name.as_str();
        let way = m.way.as_ref().map(|w| w.name.as_str());
        let bad = |this: &mut Self, at: Span, what: &str| {
            this.error(
                Diagnostic::error("E0432", format!("`camera {verb}` {what}"))
                    .at(at, "here")
                    .with_help(format!("it takes {}", usage(verb))),
            );
        };
        // A signed amount, with an optional direction word: the first of
        // `positive` keeps its sign, the second flips it.
        let signed = |this: &mut Self, dim: Dim, words: [&str; 2]| -> Option<f64> {
            match &m.arg {
                Some(MoveArg::Amount(q)) => this.quantity(q, dim),
                Some(MoveArg::Word(w, Some(q))) if words.contains(&w.name.as_str()) => {
                    let v = this.quantity(q, dim)?;
                    Some(if w.name == words[0] { v } else { -v })
                }
                Some(MoveArg::Word(w, _)) => {
                    bad(this, w.span, &format!("does not go `{}`", w.name));
                    None
                }
                Some(MoveArg::Point(t)) => {
                    bad(this, t.span, "takes no point");
                    None
                }
                None => {
                    bad(this, span, "needs an amount");
                    None
                }
            }
        };
        let kind = match verb {
            "pushes" | "pulls" => {
                let Some(MoveArg::Word(shot, None)) = &m.arg else {
                    bad(self, span, "needs a shot size to go to");
                    return None;
                };
                let Some(s) = self.shots.get(&shot.name).cloned() else {
                    let mut known: Vec<&str> = self.shots.keys().map(String::as_str).collect();
                    known.sort_unstable();
                    let d = Diagnostic::error("E0206", format!("unknown shot `{}`", shot.name))
                        .at(shot.span, "not a shot size")
                        .with_help(format!("the shots are {}", super::quoted_list(&known)));
                    self.error(d);
                    return None;
                };
                if !framed {
                    self.error(
                        Diagnostic::error("E0435", format!("`camera {verb}` needs a framed camera"))
                            .at(span, "this move")
                            .with_help("push or pull a preset camera, like `camera full front on aki`; move an explicit camera with `dollies` or `zooms`"),
                    );
                    return None;
                }
                MoveKind::Reframe {
                    shot: shot.name.clone(),
                    extent: [s.frames, s.height],
                }
            }
            "pans" => MoveKind::Pan {
                angle: signed(self, Dim::Angle, ["left", "right"])?,
            },
            "tilts" => MoveKind::Tilt {
                angle: signed(self, Dim::Angle, ["up", "down"])?,
            },
            "orbits" => MoveKind::Orbit {
                angle: signed(self, Dim::Angle, ["left", "right"])?,
            },
            "trucks" => MoveKind::Truck {
                distance: signed(self, Dim::Length, ["right", "left"])?,
            },
            "cranes" => MoveKind::Crane {
                distance: signed(self, Dim::Length, ["up", "down"])?,
            },
            "dollies" => match &m.arg {
                Some(MoveArg::Point(t)) => {
                    let v = self.tuple(t, 3, "a camera position", Dim::Length)?;
                    MoveKind::DollyTo {
                        point: [v[0], v[1], v[2]],
                    }
                }
                _ => {
                    let d = signed(self, Dim::Length, ["in", "out"])?;
                    MoveKind::Dolly {
                        distance: if way == Some("out") { -d } else { d },
                    }
                }
            },
            _ => {
                let Some(MoveArg::Amount(q)) = &m.arg else {
                    bad(self, span, "needs a lens");
                    return None;
                };
                let fov_y = match q.unit.map(|u| u.as_str()) {
                    Some("deg" | "rad") => self.quantity(q, Dim::Angle)?,
                    _ => 2.0 * (0.012 / self.quantity(q, Dim::Length)?).atan(),
                };
                if !(1f64.to_radians()..170f64.to_radians()).contains(&fov_y) {
                    self.error(super::defs::range_error(
                        q,
                        "a lens between 4mm and 2000mm (a field of view between 1deg and 170deg)",
                    ));
                    return None;
                }
                MoveKind::Zoom { fov_y }
            }
        };
        if !matches!(
            kind,
            MoveKind::Reframe { .. } | MoveKind::Dolly { .. } | MoveKind::Zoom { .. }
        ) {
            if let Some(w) = &m.way {
                bad(self, w.span, &format!("does not go `{}`", w.name));
                return None;
            }
        }
        Some(kind)
    }
}
