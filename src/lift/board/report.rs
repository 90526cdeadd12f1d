//! The diagnostics of lifting a storyboard's figures.
//!
//! | code | meaning |
//! |---|---|
//! | W0402 | a limb is drawn longer than the character's bone allows (clamped) |
//! | W0403 | strokes that should meet at a joint do not (see [`crate::lift::figure`]) |
//! | W0404 | a figure is not lifted: it has no size, is far larger than the panel, or lifting it failed |
//! | W0405 | a figure is not lifted: its pelvis is not drawn, and no earlier drawing through the same camera places it |
//! | W0406 | a figure is not lifted: the character stands behind the camera |
//!
//! Figures that are not lifted are warnings, not errors: the motion fills
//! the panel as if nothing had been drawn.

use crate::diag::Diagnostic;
use crate::source::Span;

/// The cast proportion that lengthens the bones of `limb`.
fn proportion(limb: &str) -> &'static str {
    let base = limb.split('.').next().unwrap_or(limb);
    match base {
        "arm" | "hand" => "arms",
        "collar" => "shoulders",
        "leg" | "foot" | "hips" => "legs",
        "neck" | "head" => "head",
        _ => "torso",
    }
}

/// W0402: `limb` (drawn by the stroke at `span`) is drawn `drawn` metres
/// long where its bones to `joint` are `length` metres.
pub fn overlong(
    character: &str,
    limb: &str,
    joint: &str,
    drawn: f64,
    length: f64,
    span: Span,
) -> Diagnostic {
    let percent = 100.0 * (drawn / length - 1.0);
    Diagnostic::warning(
        "W0402",
        format!("`{limb}` of `{character}` is drawn {percent:.0} % longer than it is"),
    )
    .at(
        span,
        format!(
            "up to `{joint}` this is {:.0} cm, the bone is {:.0} cm",
            100.0 * drawn,
            100.0 * length
        ),
    )
    .with_help(help_for_overlong(character, limb, drawn / length))
}

/// What to do about a limb drawn `ratio` times as long as it is: shorten
/// it, or (within the cast's 50 %–150 %) lengthen the body part.
fn help_for_overlong(character: &str, limb: &str, ratio: f64) -> String {
    let percent = (100.0 * ratio).ceil();
    let part = proportion(limb);
    if percent <= 150.0 {
        format!("the bone is laid flat in the picture; shorten the stroke, or give `{character}` longer {part} (e.g. `{part}: {percent:.0}%` in the cast)")
    } else {
        format!("the bone is laid flat in the picture; shorten the stroke, or draw the rest of `{character}` larger")
    }
}

/// W0404: the figure at `span` has no usable size (`why` says how).
pub fn unusable(character: &str, span: Span, why: &str) -> Diagnostic {
    Diagnostic::warning(
        "W0404",
        format!("the figure of `{character}` is not lifted: {why}"),
    )
    .at(span, "this drawing")
    .with_help("draw the limbs as strokes of distinct points, at the size of the panel; the motion fills this panel meanwhile")
}

/// W0405: the figure at `span` does not draw the pelvis.
pub fn no_pelvis(character: &str, span: Span) -> Diagnostic {
    Diagnostic::warning(
        "W0405",
        format!("the figure of `{character}` is not lifted: its pelvis is not drawn"),
    )
    .at(span, "no `spine`, `hips` or both legs here")
    .with_help("draw the `spine` from the pelvis (or the `hips`, or both legs), or the whole figure in an earlier panel with the same camera, so this one can be placed; the motion fills this panel meanwhile")
}

/// W0406: the character of the figure at `span` stands behind the panel
/// camera at `camera`.
pub fn behind_camera(character: &str, span: Span, camera: Span) -> Diagnostic {
    Diagnostic::warning(
        "W0406",
        format!(
            "the figure of `{character}` is not lifted: `{character}` stands behind the camera"
        ),
    )
    .at(span, "this drawing")
    .at(camera, "the panel's camera")
    .with_help(format!(
        "turn the camera towards `{character}` or move `{character}` in front of it"
    ))
}

/// W0407: the figure at `span` faces `angle` degrees away from the facing
/// the storyboard states for it in `panel`.
pub fn facing_contradicted(
    character: &str,
    span: Span,
    panel: &crate::board::Panel,
    angle: f64,
) -> Diagnostic {
    let name = panel.name.as_ref().map_or_else(
        || format!("at {:.2} s", panel.start),
        |n| format!("\"{n}\""),
    );
    Diagnostic::warning(
        "W0407",
        format!("the drawing of `{character}` in panel {name} faces {angle:.0}° away from its stated facing"),
    )
    .at(span, "this drawing")
    .with_help("check the `facing` of the panel, or which side of the figure is its left (`arm.l`, `leg.l`): the drawing is lifted as drawn")
}
