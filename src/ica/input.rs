//! Checks a posture matrix before fitting: it must have frames, parameters
//! and only finite numbers.

use crate::diag::Diagnostic;
use ndarray::ArrayView2;

/// Refuses matrices a feature space cannot be fitted on.
///
/// Codes: E0601 no frames or no parameters, E0602 fewer than two frames,
/// E0603 a value that is NaN or infinite (the first one is named, the rest counted).
pub fn check(data: ArrayView2<f64>) -> Result<(), Diagnostic> {
    let (frames, params) = data.dim();
    if frames == 0 || params == 0 {
        return Err(Diagnostic::error(
            "E0601",
            format!("the posture matrix is empty ({frames} frames × {params} parameters)"),
        ));
    }
    if frames < 2 {
        return Err(Diagnostic::error(
            "E0602",
            "a feature space needs at least two frames, got one",
        )
        .with_help("PCA estimates a covariance; give it a clip of several frames"));
    }
    if data.iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    let mut first = None;
    let mut count = 0usize;
    for ((t, i), v) in data.indexed_iter() {
        if !v.is_finite() {
            count += 1;
            if first.is_none() {
                first = Some((t, i, *v));
            }
        }
    }
    if let Some((t, i, v)) = first {
        return Err(Diagnostic::error(
            "E0603",
            format!("the posture matrix holds {count} non-finite value(s); the first is {v} at frame {t}, parameter {i}"),
        )
        .with_help("remove or repair those frames before fitting"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::{array, Array2};

    #[test]
    fn refuses_degenerate_matrices() {
        assert_eq!(
            check(Array2::<f64>::zeros((0, 3)).view()).unwrap_err().code,
            "E0601"
        );
        assert_eq!(
            check(Array2::<f64>::zeros((4, 0)).view()).unwrap_err().code,
            "E0601"
        );
        assert_eq!(
            check(Array2::<f64>::zeros((1, 3)).view()).unwrap_err().code,
            "E0602"
        );
        let d = check(array![[1.0, 2.0], [f64::NAN, f64::INFINITY]].view()).unwrap_err();
        assert_eq!(d.code, "E0603");
        assert!(
            d.message.contains("2 non-finite") && d.message.contains("frame 1, parameter 0"),
            "{}",
            d.message
        );
        assert!(check(array![[1.0, 2.0], [3.0, 4.0]].view()).is_ok());
    }
}
