//! Naming the strokes that carry no label, from the figure's shape.
//!
//! The spine is the roughly vertical stroke (within 45°) that the most
//! other strokes start on, the longest on a tie. Strokes starting on its
//! upper part (above 60 % of its length) are arms, or the head if short
//! (under 60 % of the spine) and pointing along it; strokes starting on its
//! lower part (below 40 %) are legs. Strokes starting at the tip of an arm
//! or a leg are the hand or the foot. Left and right follow the character
//! facing the viewer: the character's left (`arm.l`) is on the viewer's
//! right of the spine. Strokes that fit none of these, or too many strokes
//! for one limb, stay unlabelled.

use super::geometry::{coarse, distance, distance_to, length, project};
use super::orient::{ends, side, spine_starts_at_base};
use crate::skeleton::Skeleton;

/// How near a stroke's root must be to another stroke to start on it, as a
/// fraction of the figure's diagonal.
const ATTACH: f64 = 0.08;

/// How many points of each stroke the shape is judged on.
pub const COARSE: usize = 64;

/// Fills in the `None` labels it can tell; the rest stay `None`.
pub fn infer(points: &[Vec<[f64; 2]>], labels: &mut [Option<String>], skeleton: &Skeleton) {
    let points: &[Vec<[f64; 2]>] = &points.iter().map(|p| coarse(p, COARSE)).collect::<Vec<_>>();
    let r = ATTACH * diagonal(points);
    if r <= 0.0 || !r.is_finite() {
        return;
    }
    let mut fig = Figure {
        points,
        labels,
        skeleton,
        r,
    };
    let Some(spine) = fig.spine() else {
        return;
    };
    let sp = &points[spine];
    let h = length(sp);
    let from_base = spine_starts_at_base(spine, points, fig.labels);
    let (base, top) = if from_base {
        (sp[0], sp[sp.len() - 1])
    } else {
        (sp[sp.len() - 1], sp[0])
    };
    let axis = Some((base, top));
    let up = [
        (top[0] - base[0]) / h.max(1e-12),
        (top[1] - base[1]) / h.max(1e-12),
    ];
    let (mut arms, mut legs, mut heads) = (Vec::new(), Vec::new(), Vec::new());
    for i in fig.unlabelled() {
        let (root, tip) = ends(i, points);
        let (d, s) = project(root, sp);
        if d > r {
            continue;
        }
        let height = if from_base { s / h } else { 1.0 - s / h };
        if height >= 0.6 {
            let len = distance(root, tip).max(1e-12);
            let along = ((tip[0] - root[0]) * up[0] + (tip[1] - root[1]) * up[1]) / len;
            if length(&points[i]) < 0.6 * h && along > std::f64::consts::FRAC_1_SQRT_2 {
                heads.push(i);
            } else {
                arms.push(i);
            }
        } else if height <= 0.4 {
            legs.push(i);
        }
    }
    fig.sides(&arms, "arm", axis);
    fig.sides(&legs, "leg", axis);
    if let [head] = heads[..] {
        fig.assign(head, "head");
    }
    for (limb, end) in [("arm", "hand"), ("leg", "foot")] {
        for s in ["l", "r"] {
            let Some(parent) = fig.position(&format!("{limb}.{s}")) else {
                continue;
            };
            let tip = ends(parent, points).1;
            let attached: Vec<usize> = fig
                .unlabelled()
                .filter(|&i| distance(ends(i, points).0, tip) <= r)
                .collect();
            if let [i] = attached[..] {
                fig.assign(i, &format!("{end}.{s}"));
            }
        }
    }
}

struct Figure<'a> {
    points: &'a [Vec<[f64; 2]>],
    labels: &'a mut [Option<String>],
    skeleton: &'a Skeleton,
    r: f64,
}

impl Figure<'_> {
    fn unlabelled(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.labels.len()).filter(|&i| self.labels[i].is_none())
    }

    fn position(&self, limb: &str) -> Option<usize> {
        self.labels.iter().position(|l| l.as_deref() == Some(limb))
    }

    /// Whether `limb` exists and is still free.
    fn free(&self, limb: &str) -> bool {
        self.skeleton.limb(limb).is_some() && self.position(limb).is_none()
    }

    fn assign(&mut self, i: usize, limb: &str) {
        if self.free(limb) {
            self.labels[i] = Some(limb.to_string());
        }
    }

    /// The labelled spine, or the best candidate, labelled now.
    fn spine(&mut self) -> Option<usize> {
        if let Some(s) = self.position("spine") {
            return Some(s);
        }
        if !self.free("spine") {
            return None;
        }
        let best = self
            .unlabelled()
            .filter(|&i| {
                let p = &self.points[i];
                let (a, b) = (p[0], p[p.len() - 1]);
                (b[1] - a[1]).abs() >= (b[0] - a[0]).abs() && distance(a, b) > 0.0
            })
            .map(|i| (self.attachments(i), length(&self.points[i]), i))
            .max_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)))?;
        self.labels[best.2] = Some("spine".into());
        Some(best.2)
    }

    /// How many other strokes have an end on stroke `i`.
    fn attachments(&self, i: usize) -> usize {
        let p = &self.points[i];
        self.points
            .iter()
            .enumerate()
            .filter(|(j, o)| {
                *j != i
                    && [o[0], o[o.len() - 1]]
                        .iter()
                        .any(|q| distance_to(*q, p) <= self.r)
            })
            .count()
    }

    /// Names `candidates` `base.l` / `base.r` by their side of the spine.
    fn sides(&mut self, candidates: &[usize], base: &str, axis: Option<([f64; 2], [f64; 2])>) {
        let free: Vec<String> = ["l", "r"]
            .iter()
            .map(|s| format!("{base}.{s}"))
            .filter(|l| self.free(l))
            .collect();
        if candidates.is_empty() || candidates.len() > free.len() {
            return;
        }
        let score = |i: usize| {
            let p = &self.points[i];
            p.iter().map(|q| side(*q, axis)).sum::<f64>() / p.len() as f64
        };
        let mut sorted: Vec<(f64, usize)> = candidates.iter().map(|&i| (score(i), i)).collect();
        sorted.sort_by(|a, b| b.0.total_cmp(&a.0));
        match (&sorted[..], &free[..]) {
            ([(_, a), (_, b)], [l, r]) => {
                let (a, b, l, r) = (*a, *b, l.clone(), r.clone());
                self.assign(a, &l);
                self.assign(b, &r);
            }
            ([(s, a)], [l, r]) => {
                let (a, limb) = (*a, if *s > 0.0 { l.clone() } else { r.clone() });
                self.assign(a, &limb);
            }
            ([(_, a)], [only]) => {
                let (a, only) = (*a, only.clone());
                self.assign(a, &only);
            }
            _ => {}
        }
    }
}

/// The diagonal of the figure's bounding box.
fn diagonal(points: &[Vec<[f64; 2]>]) -> f64 {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in points.iter().flatten() {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    distance(lo, hi)
}
