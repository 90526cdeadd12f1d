//! Euler angles in BVH order: a joint's rotation channels, read left to
//! right, compose as `R = R_a1(θ1) · R_a2(θ2) · R_a3(θ3)`.

use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector3};

/// The unit vector of axis `i` (0 = X, 1 = Y, 2 = Z).
pub fn axis(i: usize) -> Unit<Vector3<f64>> {
    match i {
        0 => Vector3::x_axis(),
        1 => Vector3::y_axis(),
        _ => Vector3::z_axis(),
    }
}

/// The rotation of angles `radians` about `axes`, composed in BVH order.
pub fn compose(axes: &[usize], radians: &[f64]) -> UnitQuaternion<f64> {
    axes.iter()
        .zip(radians)
        .fold(UnitQuaternion::identity(), |q, (&a, &r)| {
            q * UnitQuaternion::from_axis_angle(&axis(a), r)
        })
}

/// Angles (radians) about three distinct `axes` whose composition in BVH
/// order is `q`. Near gimbal lock the third angle is set to zero.
pub fn decompose(q: &UnitQuaternion<f64>, axes: [usize; 3]) -> [f64; 3] {
    let m: Matrix3<f64> = q.to_rotation_matrix().into_inner();
    let [i, j, k] = axes;
    // +1 for the cyclic orders XYZ, YZX, ZXY; -1 for the others.
    let s = if (j + 3 - i) % 3 == 1 { 1.0 } else { -1.0 };
    let sb = (s * m[(i, k)]).clamp(-1.0, 1.0);
    let cb = (m[(i, i)].powi(2) + m[(i, j)].powi(2)).sqrt();
    let b = sb.atan2(cb);
    let a = if cb > 1e-9 {
        (-s * m[(j, k)]).atan2(m[(k, k)])
    } else {
        (s * m[(k, j)]).atan2(m[(j, j)])
    };
    // The last angle from what is left once the first two are undone.
    let first = compose(&[i, j], &[a, b]);
    let rest = (first.inverse() * q).to_rotation_matrix().into_inner();
    let c = rest[((k + 2) % 3, (k + 1) % 3)].atan2(rest[((k + 1) % 3, (k + 1) % 3)]);
    [a, b, c]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decompose_inverts_compose_for_every_order() {
        let orders = [
            [0, 1, 2],
            [0, 2, 1],
            [1, 0, 2],
            [1, 2, 0],
            [2, 0, 1],
            [2, 1, 0],
        ];
        let angles = [
            [0.3, -0.7, 2.1],
            [-2.5, 1.2, 0.4],
            [0.1, std::f64::consts::FRAC_PI_2, -0.3],
        ];
        for axes in orders {
            for r in angles {
                let q = compose(&axes, &r);
                let back = compose(&axes, &decompose(&q, axes));
                assert!(q.angle_to(&back) < 1e-9, "{axes:?} {r:?}");
            }
        }
    }
}
