//! Elliptical arcs (`A` in path data) as cubic Bézier curves, by the
//! endpoint-to-centre conversion of the SVG specification (appendix B.2.4,
//! with the out-of-range radii correction of B.2.5).

use std::f64::consts::{FRAC_PI_2, PI};

/// Emits cubics approximating the arc from `from` to `to` with radii `r`,
/// x-axis rotation `rotation` (degrees) and the two flags; each cubic covers
/// at most a quarter turn, which keeps its error far below a pixel.
pub fn to_cubics(
    from: [f64; 2],
    to: [f64; 2],
    r: [f64; 2],
    rotation: f64,
    large: bool,
    sweep: bool,
    emit: &mut dyn FnMut([f64; 2], [f64; 2], [f64; 2]),
) {
    let (mut rx, mut ry) = (r[0].abs(), r[1].abs());
    if from == to {
        return;
    }
    if rx == 0.0 || ry == 0.0 {
        emit(from, to, to);
        return;
    }
    let (sin, cos) = rotation.to_radians().sin_cos();
    let dx = (from[0] - to[0]) / 2.0;
    let dy = (from[1] - to[1]) / 2.0;
    let x1 = cos * dx + sin * dy;
    let y1 = -sin * dx + cos * dy;
    let lambda = (x1 / rx).powi(2) + (y1 / ry).powi(2);
    if lambda > 1.0 {
        rx *= lambda.sqrt();
        ry *= lambda.sqrt();
    }
    let num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1;
    let den = rx * rx * y1 * y1 + ry * ry * x1 * x1;
    let mut k = (num / den).max(0.0).sqrt();
    if large == sweep {
        k = -k;
    }
    let cx1 = k * rx * y1 / ry;
    let cy1 = -k * ry * x1 / rx;
    let cx = cos * cx1 - sin * cy1 + (from[0] + to[0]) / 2.0;
    let cy = sin * cx1 + cos * cy1 + (from[1] + to[1]) / 2.0;
    let angle = |ux: f64, uy: f64| uy.atan2(ux);
    let theta1 = angle((x1 - cx1) / rx, (y1 - cy1) / ry);
    let mut delta = angle((-x1 - cx1) / rx, (-y1 - cy1) / ry) - theta1;
    if sweep && delta < 0.0 {
        delta += 2.0 * PI;
    } else if !sweep && delta > 0.0 {
        delta -= 2.0 * PI;
    }
    if !delta.is_finite() {
        emit(from, to, to);
        return;
    }
    let pieces = (delta.abs() / FRAC_PI_2).ceil().max(1.0) as usize;
    let step = delta / pieces as f64;
    let t = 4.0 / 3.0 * (step / 4.0).tan();
    // A point and its derivative on the ellipse at parameter `a`.
    let at = |a: f64| {
        let (s, c) = a.sin_cos();
        let p = [
            cx + rx * c * cos - ry * s * sin,
            cy + rx * c * sin + ry * s * cos,
        ];
        let d = [-rx * s * cos - ry * c * sin, -rx * s * sin + ry * c * cos];
        (p, d)
    };
    let mut a = theta1;
    let (mut p0, mut d0) = (from, at(a).1);
    for i in 0..pieces {
        let b = a + step;
        let (mut p3, d3) = at(b);
        if i + 1 == pieces {
            p3 = to;
        }
        let c1 = [p0[0] + t * d0[0], p0[1] + t * d0[1]];
        let c2 = [p3[0] - t * d3[0], p3[1] - t * d3[1]];
        emit(c1, c2, p3);
        a = b;
        p0 = p3;
        d0 = d3;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_circle_passes_through_its_top() {
        let mut cubics = Vec::new();
        to_cubics(
            [0.0, 0.0],
            [20.0, 0.0],
            [10.0, 10.0],
            0.0,
            false,
            true,
            &mut |a, b, c| cubics.push((a, b, c)),
        );
        assert_eq!(cubics.len(), 2);
        // Sweep flag 1 turns clockwise on screen (y down): through (10, -10).
        let mid = cubics[0].2;
        assert!(
            (mid[0] - 10.0).abs() < 1e-9 && (mid[1] + 10.0).abs() < 1e-9,
            "{mid:?}"
        );
    }

    #[test]
    fn radii_too_small_are_scaled_up() {
        let mut ends = Vec::new();
        to_cubics(
            [0.0, 0.0],
            [20.0, 0.0],
            [1.0, 1.0],
            0.0,
            false,
            true,
            &mut |_, _, c| ends.push(c),
        );
        assert_eq!(ends.last(), Some(&[20.0, 0.0]));
    }
}
