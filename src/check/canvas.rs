//! `canvas WxH`: the size of the pictures drawings are drawn in, for every
//! panel (at the top of a file) or for one panel.

use super::Checker;
use crate::diag::Diagnostic;
use crate::syntax::ast::Canvas;

/// Largest side of a canvas, pixels.
const MAX_CANVAS_PIXELS: f64 = 100_000.0;

impl Checker<'_> {
    /// The canvas's width and height in pixels, or `None` after reporting
    /// a side that is not a usable size.
    pub(crate) fn canvas(&mut self, canvas: &Canvas) -> Option<[f64; 2]> {
        let mut sides = [0.0; 2];
        let mut ok = true;
        for (side, q) in sides.iter_mut().zip([&canvas.width, &canvas.height]) {
            if q.value.is_finite() && q.value >= 1.0 && q.value <= MAX_CANVAS_PIXELS {
                *side = q.value;
            } else {
                ok = false;
                self.error(
                    Diagnostic::error("E0425", format!("canvas side {}px is out of range", q.raw))
                        .at(q.span, "not a picture size")
                        .with_help(format!(
                            "a canvas is its width x height in pixels, each from 1 to {MAX_CANVAS_PIXELS}, e.g. `canvas 480x360`"
                        )),
                );
            }
        }
        ok.then_some(sides)
    }
}
