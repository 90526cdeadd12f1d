//! Where things go on the sheet: the columns of a row, boxes, fitting points
//! into a box, colours and text wrapping.

use super::svg::num;
use std::fmt::Write;

/// Height of the title line at the top.
pub const HEADER_H: f64 = 36.0;
/// Height of one panel's row.
pub const ROW_H: f64 = 150.0;
/// Width of the column with the panel's name and times.
const LABEL_W: f64 = 150.0;
/// Size of a picture box (16:9, the aspect of the panel cameras).
pub const BOX_W: f64 = 224.0;
/// Height of a picture box.
pub const BOX_H: f64 = 126.0;
/// Space between boxes.
const GAP: f64 = 12.0;
/// Width of the dialogue and directions column.
pub const TEXT_W: f64 = 340.0;
/// Width of the whole sheet.
pub const WIDTH: f64 = LABEL_W + 3.0 * (BOX_W + GAP) + TEXT_W;
/// Padding inside a box.
const PAD: f64 = 8.0;

/// An axis-aligned box on the sheet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left edge.
    pub x: f64,
    /// Top edge.
    pub y: f64,
    /// Width.
    pub w: f64,
    /// Height.
    pub h: f64,
}

impl Rect {
    /// Writes the box's border, labelled by `class`.
    pub fn frame(&self, out: &mut String, class: &str) {
        let _ = writeln!(
            out,
            r##"<rect class="{class}" x="{}" y="{}" width="{}" height="{}" fill="#f7f7f4" stroke="#cccccc"/>"##,
            num(self.x),
            num(self.y),
            num(self.w),
            num(self.h)
        );
    }

    /// Opens a clipping viewport over the box; coordinates inside are
    /// relative to its top left corner.
    pub fn open(&self, out: &mut String) {
        let _ = writeln!(
            out,
            r#"<svg x="{}" y="{}" width="{}" height="{}" overflow="hidden">"#,
            num(self.x),
            num(self.y),
            num(self.w),
            num(self.h)
        );
    }

    /// Local coordinates of a point given in unit coordinates of the box
    /// (0..1 across, 0..1 down).
    pub fn local(&self, [u, v]: [f64; 2]) -> [f64; 2] {
        [u * self.w, v * self.h]
    }
}

/// The boxes of a row starting at `top`: drawing, camera view, side view,
/// and the text column (its `x` only matters).
pub fn boxes(top: f64) -> [Rect; 4] {
    let y = top + (ROW_H - BOX_H) / 2.0;
    let at = |k: f64| Rect {
        x: LABEL_W + k * (BOX_W + GAP),
        y,
        w: BOX_W,
        h: BOX_H,
    };
    [at(0.0), at(1.0), at(2.0), at(3.0)]
}

/// A uniform scale and shift that fits a set of points into a box, keeping
/// their aspect, centred, with padding.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    scale: f64,
    dx: f64,
    dy: f64,
}

impl Fit {
    /// The fit of `points` into `rect` (box-local coordinates out).
    pub fn new(points: impl IntoIterator<Item = [f64; 2]>, rect: Rect) -> Fit {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for p in points {
            for k in 0..2 {
                if p[k].is_finite() {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
        }
        if lo[0] > hi[0] || lo[1] > hi[1] {
            return Fit {
                scale: 1.0,
                dx: 0.0,
                dy: 0.0,
            };
        }
        let span = [(hi[0] - lo[0]).max(1e-9), (hi[1] - lo[1]).max(1e-9)];
        let scale = ((rect.w - 2.0 * PAD) / span[0]).min((rect.h - 2.0 * PAD) / span[1]);
        let scale = scale.min(1e6);
        let cx = (lo[0] + hi[0]) / 2.0;
        let cy = (lo[1] + hi[1]) / 2.0;
        Fit {
            scale,
            dx: rect.w / 2.0 - cx * scale,
            dy: rect.h / 2.0 - cy * scale,
        }
    }

    /// Where `p` goes.
    pub fn map(&self, [x, y]: [f64; 2]) -> [f64; 2] {
        [x * self.scale + self.dx, y * self.scale + self.dy]
    }
}

/// A colour per character, cycling.
pub fn color(character: usize) -> &'static str {
    const COLORS: [&str; 6] = [
        "#c0392b", "#2471a3", "#229954", "#8e44ad", "#d68910", "#17a589",
    ];
    COLORS[character % COLORS.len()]
}

/// `text` broken at spaces into lines that fit `width` pixels (about 6.5
/// pixels a character at 12 px).
pub fn wrap(text: &str, width: f64) -> Vec<String> {
    let max = ((width / 6.5) as usize).max(8);
    let mut lines = Vec::new();
    for paragraph in text.lines() {
        let mut line = String::new();
        for word in paragraph.split_whitespace() {
            if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > max {
                lines.push(std::mem::take(&mut line));
            }
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
        if !line.is_empty() {
            lines.push(line);
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fit_keeps_aspect_and_centres() {
        let r = Rect {
            x: 0.0,
            y: 0.0,
            w: 116.0,
            h: 66.0,
        };
        let f = Fit::new([[0.0, 0.0], [10.0, 10.0]], r);
        assert_eq!(f.map([5.0, 5.0]), [58.0, 33.0]);
        assert_eq!(f.map([0.0, 0.0]), [33.0, 8.0]);
    }

    #[test]
    fn long_text_wraps_at_spaces() {
        let lines = wrap("aaa bbb ccc ddd", 60.0);
        assert_eq!(lines, vec!["aaa bbb", "ccc ddd"]);
    }
}
