//! Which end of a stroke is its root: strokes are stored from the joint
//! nearer the body to the free end, whatever direction they were drawn in.
//!
//! - the spine (and the `body` chain) runs from the pelvis (the end nearer
//!   the legs, or the lower end when no legs are drawn) to the neck (head);
//! - `hips` runs from the character's right hip (the viewer's left, for a
//!   figure facing the viewer) to the left one;
//! - every other stroke starts at the end nearer the rest of the figure.

use super::geometry::{coarse, distance, distance_to};
use super::infer::COARSE;

/// The stroke's points as (root, tip), by the nearness rule.
pub fn ends(i: usize, points: &[Vec<[f64; 2]>]) -> ([f64; 2], [f64; 2]) {
    let p = &points[i];
    let (first, last) = (p[0], p[p.len() - 1]);
    let near = |q: [f64; 2]| {
        points
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .map(|(_, o)| distance_to(q, o))
            .fold(f64::INFINITY, f64::min)
    };
    if near(last) < near(first) {
        (last, first)
    } else {
        (first, last)
    }
}

/// Whether the spine's first point is its base (pelvis end).
pub fn spine_starts_at_base(
    spine: usize,
    points: &[Vec<[f64; 2]>],
    labels: &[Option<String>],
) -> bool {
    let p = &points[spine];
    let (first, last) = (p[0], p[p.len() - 1]);
    let legs: Vec<&Vec<[f64; 2]>> = labels
        .iter()
        .zip(points)
        .filter(|(l, _)| {
            matches!(
                l.as_deref(),
                Some("leg.l" | "leg.r" | "hips" | "whole-leg.l" | "whole-leg.r")
            )
        })
        .map(|(_, p)| p)
        .collect();
    if legs.is_empty() {
        return first[1] >= last[1];
    }
    let near = |q: [f64; 2]| {
        legs.iter()
            .map(|l| distance_to(q, l))
            .fold(f64::INFINITY, f64::min)
    };
    near(first) <= near(last)
}

/// Reverses the strokes that were drawn tip first.
pub fn orient(all: &mut [Vec<[f64; 2]>], labels: &[Option<String>]) {
    let points: &[Vec<[f64; 2]>] = &all.iter().map(|p| coarse(p, COARSE)).collect::<Vec<_>>();
    let spine = labels
        .iter()
        .position(|l| matches!(l.as_deref(), Some("spine" | "body")));
    let axis = spine.map(|s| {
        let p = &points[s];
        let (a, b) = (p[0], p[p.len() - 1]);
        if spine_starts_at_base(s, points, labels) {
            (a, b)
        } else {
            (b, a)
        }
    });
    let mut reverse = Vec::new();
    for i in 0..points.len() {
        let p = &points[i];
        let (first, last) = (p[0], p[p.len() - 1]);
        let flip = match labels[i].as_deref() {
            Some("spine" | "body") => !spine_starts_at_base(i, points, labels),
            Some("hips") => side(last, axis) < side(first, axis),
            _ if points.len() > 1 => ends(i, points).0 != first,
            _ => false,
        };
        if flip && distance(first, last) > 0.0 {
            reverse.push(i);
        }
    }
    for i in reverse {
        all[i].reverse();
    }
}

/// How far a point lies to the viewer's right of the spine's axis (or of
/// the origin, without a spine).
pub fn side(p: [f64; 2], axis: Option<([f64; 2], [f64; 2])>) -> f64 {
    match axis {
        Some((base, top)) => {
            let len = distance(base, top).max(f64::MIN_POSITIVE);
            let u = [(top[0] - base[0]) / len, (top[1] - base[1]) / len];
            // The spine points up the screen (y down): its right is (−u_y, u_x).
            (p[0] - base[0]) * -u[1] + (p[1] - base[1]) * u[0]
        }
        None => p[0],
    }
}
