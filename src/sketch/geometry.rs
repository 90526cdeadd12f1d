//! Small plane-geometry helpers on polylines in panel pixels.

/// The distance between two points.
pub fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The length of a polyline.
pub fn length(points: &[[f64; 2]]) -> f64 {
    points.windows(2).map(|w| distance(w[0], w[1])).sum()
}

/// The distance from `p` to a polyline and the arc length, from the
/// polyline's start, of the nearest point on it.
pub fn project(p: [f64; 2], points: &[[f64; 2]]) -> (f64, f64) {
    let mut best = (f64::INFINITY, 0.0);
    let mut walked = 0.0;
    if let [only] = points {
        return (distance(p, *only), 0.0);
    }
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 {
            (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let d = distance(p, [a[0] + t * dx, a[1] + t * dy]);
        if d < best.0 {
            best = (d, walked + t * len2.sqrt());
        }
        walked += len2.sqrt();
    }
    best
}

/// The distance from `p` to a polyline.
pub fn distance_to(p: [f64; 2], points: &[[f64; 2]]) -> f64 {
    project(p, points).0
}

/// At most `n` (at least 2) points of a polyline, evenly picked, ends kept:
/// enough for judging a figure's shape at a fraction of the cost.
pub fn coarse(points: &[[f64; 2]], n: usize) -> Vec<[f64; 2]> {
    let n = n.max(2);
    if points.len() <= n {
        return points.to_vec();
    }
    let last = points.len() - 1;
    (0..n).map(|k| points[k * last / (n - 1)]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projects_onto_the_nearest_piece() {
        let line = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]];
        assert_eq!(project([5.0, 3.0], &line), (3.0, 5.0));
        assert_eq!(project([12.0, 5.0], &line), (2.0, 15.0));
        assert_eq!(length(&line), 20.0);
        assert_eq!(coarse(&line, 2), [[0.0, 0.0], [10.0, 10.0]]);
        assert_eq!(coarse(&line, 5), line);
    }
}
