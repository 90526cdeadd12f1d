//! Anatomical rules a lifted pose should obey: knees bend so the foot goes
//! back, elbows bend so the hand comes forward, toes point forward.

use super::prior::facing;
use super::skeleton::{LiftSkeleton, Role};
use nalgebra::Vector3;

/// The figure's frame from its hips: unit forward and unit left, in the
/// frame of `positions` where `up` is up.
pub fn body_frame(
    skeleton: &LiftSkeleton,
    positions: &[Vector3<f64>],
    up: &Vector3<f64>,
) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let forward = facing(skeleton, positions, up)?;
    Some((forward, up.cross(&forward)))
}

/// How badly a pose breaks the rules: the sum of squared violations, each
/// between 0 (obeyed) and 1 (reversed), of every knee, elbow and toe.
pub fn violations(skeleton: &LiftSkeleton, positions: &[Vector3<f64>], up: &Vector3<f64>) -> f64 {
    let Some((forward, left)) = body_frame(skeleton, positions, up) else {
        return 0.0;
    };
    let mut total = 0.0;
    for j in 0..skeleton.len() {
        let Some(parent) = skeleton.parents[j] else {
            continue;
        };
        let child = |want: fn(Role) -> bool| {
            skeleton
                .children(j)
                .find(|&c| skeleton.roles[c].is_some_and(want))
        };
        let v = match skeleton.roles[j] {
            Some(Role::Shin(_)) => child(|r| matches!(r, Role::Foot(_))).map(|c| {
                let a = positions[j] - positions[parent];
                let b = positions[c] - positions[j];
                a.cross(&b).dot(&left) / (a.norm() * b.norm()).max(1e-12)
            }),
            Some(Role::Forearm(_)) => child(|r| matches!(r, Role::Hand(_))).map(|c| {
                let a = positions[j] - positions[parent];
                let b = positions[c] - positions[j];
                let perp = b - a * (a.dot(&b) / a.norm_squared().max(1e-12));
                perp.dot(&forward) / b.norm().max(1e-12)
            }),
            Some(Role::Toe(_)) => {
                let t = positions[j] - positions[parent];
                Some(t.dot(&forward) / t.norm().max(1e-12))
            }
            _ => None,
        };
        if let Some(v) = v {
            total += (-v).max(0.0).powi(2);
        }
    }
    total
}
