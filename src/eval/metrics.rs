//! Pose-error metrics of the lifting benchmark: MPJPE after moving the
//! predicted pelvis onto the true one, PA-MPJPE after a similarity
//! Procrustes fit without reflection, and bone depth order.

use nalgebra::{Matrix3, Vector3};

/// Mean joint distance after translating `pred[0]` onto `truth[0]`.
pub fn mpjpe(pred: &[Vector3<f64>], truth: &[Vector3<f64>]) -> f64 {
    let shift = truth[0] - pred[0];
    mean_distance(pred.iter().map(|p| p + shift), truth)
}

/// Mean joint distance after the similarity transform (scale, rotation
/// without reflection, translation) that best fits `pred` onto `truth`
/// (Umeyama 1991).
pub fn pa_mpjpe(pred: &[Vector3<f64>], truth: &[Vector3<f64>]) -> f64 {
    let n = pred.len() as f64;
    let mp = pred.iter().sum::<Vector3<f64>>() / n;
    let mt = truth.iter().sum::<Vector3<f64>>() / n;
    let mut cov = Matrix3::zeros();
    let mut var = 0.0;
    for (p, t) in pred.iter().zip(truth) {
        cov += (t - mt) * (p - mp).transpose();
        var += (p - mp).norm_squared();
    }
    let Some(svd) = cov.try_svd(true, true, 1e-12, 200) else {
        return f64::NAN;
    };
    let (Some(u), Some(vt)) = (svd.u, svd.v_t) else {
        return mean_distance(pred.iter().map(|p| p - mp + mt), truth);
    };
    let mut d = Matrix3::identity();
    if (u * vt).determinant() < 0.0 {
        d[(2, 2)] = -1.0;
    }
    let r = u * d * vt;
    let trace: f64 = (0..3).map(|i| svd.singular_values[i] * d[(i, i)]).sum();
    let s = if var > 0.0 { trace / var } else { 1.0 };
    mean_distance(pred.iter().map(|p| r * (p - mp) * s + mt), truth)
}

fn mean_distance(pred: impl Iterator<Item = Vector3<f64>>, truth: &[Vector3<f64>]) -> f64 {
    let total: f64 = pred.zip(truth).map(|(p, t)| (p - t).norm()).sum();
    total / truth.len() as f64
}

/// Of the bones (`parents[j]` → `j`) whose true depth difference exceeds
/// `min_gap`, how many the prediction orders the same way (a predicted tie
/// is wrong), and how many there are. Depth is the z coordinate.
pub fn depth_order(
    pred: &[Vector3<f64>],
    truth: &[Vector3<f64>],
    parents: &[Option<usize>],
    min_gap: f64,
) -> (usize, usize) {
    let mut right = 0;
    let mut counted = 0;
    for (j, p) in parents.iter().enumerate() {
        let Some(p) = *p else { continue };
        let t = truth[j].z - truth[p].z;
        if t.abs() <= min_gap {
            continue;
        }
        counted += 1;
        let d = pred[j].z - pred[p].z;
        if d != 0.0 && d.signum() == t.signum() {
            right += 1;
        }
    }
    (right, counted)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    #[test]
    fn procrustes_undoes_a_similarity() {
        let truth: Vec<Vector3<f64>> = (0..6)
            .map(|i| Vector3::new(i as f64, (i * i) as f64 * 0.1, (i % 3) as f64))
            .collect();
        let r = Rotation3::from_euler_angles(0.3, -0.5, 1.1);
        let pred: Vec<Vector3<f64>> = truth
            .iter()
            .map(|t| r * t * 2.5 + Vector3::new(1.0, 2.0, 3.0))
            .collect();
        assert!(pa_mpjpe(&pred, &truth) < 1e-9);
        assert!(mpjpe(&pred, &truth) > 0.1);
        let mirrored: Vec<Vector3<f64>> =
            truth.iter().map(|t| Vector3::new(-t.x, t.y, t.z)).collect();
        assert!(pa_mpjpe(&mirrored, &truth) > 1e-3);
    }

    #[test]
    fn ties_count_as_wrong() {
        let parents = [None, Some(0), Some(0)];
        let truth = [
            Vector3::zeros(),
            Vector3::new(0.0, 0.0, 0.5),
            Vector3::new(0.0, 0.0, -0.5),
        ];
        let pred = [
            Vector3::zeros(),
            Vector3::new(0.0, 0.0, 0.2),
            Vector3::zeros(),
        ];
        assert_eq!(depth_order(&pred, &truth, &parents, 0.01), (1, 2));
    }
}
