//! The benchmark's sketch variant (`bench/storyboard-dev/README.md`,
//! "Sketch variant"): each 5-joint stroke scaled about its first point by
//! k ~ U[0.85, 1.15], every point jittered with Gaussian noise of σ = 2 % of
//! the figure's height, and a centripetal Catmull-Rom curve through the
//! jittered joints resampled at 8–12 points evenly spaced by arc length.
//!
//! Where the README is silent: the draws of one stroke are made in the
//! order k, then the 10 normals (x then y of each point, first to last),
//! then the point count (8 + ⌊5u⌋); the noise is kept in units of σ so that
//! the fixed- and the tracking-camera sketches of a case share their draws
//! (as the shipped files do) and differ only by σ and the projection. The
//! curve is evaluated at 64 points per segment and resampled along that
//! polyline.

use crate::eval::rng::Rng;

/// σ of the jitter as a share of the figure's height in the panel.
pub const JITTER: f64 = 0.02;

/// The range of the stroke scale k.
pub const SCALE_RANGE: [f64; 2] = [0.85, 1.15];

/// The range of the resampled point count (both ends included).
pub const SAMPLES_RANGE: [usize; 2] = [8, 12];

/// Curve points evaluated per Catmull-Rom segment before resampling.
const DENSE_PER_SEGMENT: usize = 64;

/// The random draws of one stroke.
#[derive(Debug, Clone, PartialEq)]
pub struct StrokeDraw {
    /// The scale about the first point.
    pub scale: f64,
    /// Standard-normal jitter per joint (x, y), to multiply by σ.
    pub noise: [[f64; 2]; 5],
    /// How many points the curve is resampled at.
    pub samples: usize,
}

/// Draws one stroke's scale, noise and point count.
pub fn draw_stroke(rng: &mut Rng) -> StrokeDraw {
    let scale = rng.uniform(SCALE_RANGE[0], SCALE_RANGE[1]);
    let mut noise = [[0.0; 2]; 5];
    for n in &mut noise {
        n[0] = rng.normal();
        n[1] = rng.normal();
    }
    let span = SAMPLES_RANGE[1] - SAMPLES_RANGE[0] + 1;
    let samples = SAMPLES_RANGE[0] + ((rng.unit() * span as f64) as usize).min(span - 1);
    StrokeDraw {
        scale,
        noise,
        samples,
    }
}

/// The sketched stroke through `joints` (panel pixels) with σ = `sigma_px`.
pub fn sketch_stroke(joints: &[[f64; 2]; 5], draw: &StrokeDraw, sigma_px: f64) -> Vec<[f64; 2]> {
    let o = joints[0];
    let jittered: Vec<[f64; 2]> = joints
        .iter()
        .zip(&draw.noise)
        .map(|(p, n)| {
            [
                o[0] + draw.scale * (p[0] - o[0]) + sigma_px * n[0],
                o[1] + draw.scale * (p[1] - o[1]) + sigma_px * n[1],
            ]
        })
        .collect();
    resample(&catmull_rom(&jittered), draw.samples)
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

fn lerp(a: [f64; 2], b: [f64; 2], t0: f64, t1: f64, t: f64) -> [f64; 2] {
    let dt = t1 - t0;
    if dt.abs() < 1e-12 {
        return a;
    }
    let (wa, wb) = ((t1 - t) / dt, (t - t0) / dt);
    [wa * a[0] + wb * b[0], wa * a[1] + wb * b[1]]
}

/// A dense polyline of the centripetal Catmull-Rom curve through `points`,
/// the end tangents from mirrored phantom points.
pub fn catmull_rom(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let n = points.len();
    if n < 2 {
        return points.to_vec();
    }
    let mirror = |a: [f64; 2], b: [f64; 2]| [2.0 * a[0] - b[0], 2.0 * a[1] - b[1]];
    let mut ext = Vec::with_capacity(n + 2);
    ext.push(mirror(points[0], points[1]));
    ext.extend_from_slice(points);
    ext.push(mirror(points[n - 1], points[n - 2]));
    let mut out = vec![points[0]];
    for s in 0..n - 1 {
        let p = [ext[s], ext[s + 1], ext[s + 2], ext[s + 3]];
        let mut t = [0.0; 4];
        for i in 1..4 {
            t[i] = t[i - 1] + dist(p[i - 1], p[i]).sqrt().max(1e-9);
        }
        for k in 1..=DENSE_PER_SEGMENT {
            let u = t[1] + (t[2] - t[1]) * k as f64 / DENSE_PER_SEGMENT as f64;
            let a1 = lerp(p[0], p[1], t[0], t[1], u);
            let a2 = lerp(p[1], p[2], t[1], t[2], u);
            let a3 = lerp(p[2], p[3], t[2], t[3], u);
            let b1 = lerp(a1, a2, t[0], t[2], u);
            let b2 = lerp(a2, a3, t[1], t[3], u);
            out.push(lerp(b1, b2, t[1], t[2], u));
        }
    }
    out
}

/// `m` points evenly spaced by arc length along `line`, both ends included.
pub fn resample(line: &[[f64; 2]], m: usize) -> Vec<[f64; 2]> {
    if line.len() < 2 || m < 2 {
        return line.iter().copied().take(m.max(1)).collect();
    }
    let mut cum = vec![0.0];
    for w in line.windows(2) {
        cum.push(cum[cum.len() - 1] + dist(w[0], w[1]));
    }
    let total = cum[cum.len() - 1];
    let mut out = Vec::with_capacity(m);
    let mut seg = 0;
    for i in 0..m {
        if i == m - 1 {
            out.push(line[line.len() - 1]);
            break;
        }
        let s = total * i as f64 / (m - 1) as f64;
        while seg + 2 < cum.len() && cum[seg + 1] < s {
            seg += 1;
        }
        out.push(lerp(line[seg], line[seg + 1], cum[seg], cum[seg + 1], s));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_curve_passes_through_the_joints_and_resamples_evenly() {
        let joints = [
            [0.0, 0.0],
            [10.0, 0.0],
            [20.0, 5.0],
            [30.0, 5.0],
            [40.0, 0.0],
        ];
        let line = catmull_rom(&joints);
        for j in joints {
            assert!(line.iter().any(|p| dist(*p, j) < 1e-9), "{j:?}");
        }
        let pts = resample(&line, 9);
        assert_eq!(pts.len(), 9);
        assert_eq!(pts[0], joints[0]);
        assert_eq!(pts[8], joints[4]);
        let gaps: Vec<f64> = pts.windows(2).map(|w| dist(w[0], w[1])).collect();
        let (lo, hi) = gaps
            .iter()
            .fold((f64::MAX, 0.0f64), |(lo, hi), &g| (lo.min(g), hi.max(g)));
        assert!(hi - lo < 0.2, "{gaps:?}");
    }

    #[test]
    fn draws_stay_in_their_ranges() {
        let mut rng = Rng::new(3);
        for _ in 0..500 {
            let d = draw_stroke(&mut rng);
            assert!((0.85..1.15).contains(&d.scale));
            assert!((8..=12).contains(&d.samples));
        }
    }
}
