//! No matrix, however degenerate, makes the fit panic: it is fitted or refused
//! with an E06xx diagnostic.

use ekonte::ica::{ComponentRule, FeatureSpace, IcaSettings};
use ndarray::Array2;
use proptest::prelude::*;

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -10.0..10.0f64,
        1 => Just(0.0),
        1 => Just(1e300),
        1 => Just(-1e-300),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
    ]
}

fn matrix() -> impl Strategy<Value = Array2<f64>> {
    (0usize..7, 0usize..6).prop_flat_map(|(rows, cols)| {
        proptest::collection::vec(value(), rows * cols)
            .prop_map(move |v| Array2::from_shape_vec((rows, cols), v).unwrap())
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn fits_or_refuses_without_panicking(data in matrix(), m in 1usize..8, fixed: bool) {
        let components = if fixed { ComponentRule::Fixed(m) } else { ComponentRule::Variance(0.9) };
        let settings = IcaSettings { components, ..IcaSettings::default() };
        match FeatureSpace::fit(data.view(), &settings) {
            Ok(fitted) => {
                let space = fitted.value;
                prop_assert!(space.components() >= 1 && space.components() <= data.ncols());
                let y = space.project_all(data.view());
                prop_assert!(y.iter().all(|v| v.is_finite()));
                prop_assert!(space.mixing().iter().all(|v| v.is_finite()));
            }
            Err(diags) => {
                prop_assert!(!diags.is_empty());
                prop_assert!(diags.iter().all(|d| d.code.starts_with("E06")), "{diags:?}");
            }
        }
    }
}

#[test]
fn the_smallest_usable_inputs_fit() {
    for (rows, cols) in [(2, 1), (2, 5), (3, 1), (3, 2)] {
        let data = Array2::from_shape_fn((rows, cols), |(t, j)| (t * t + j) as f64 * 0.5);
        let fitted = FeatureSpace::fit(data.view(), &IcaSettings::default()).unwrap();
        assert!(fitted.value.converged(), "{rows}×{cols}");
        assert_eq!(
            fitted.value.components(),
            1,
            "{rows}×{cols}: the centred frames span one direction"
        );
    }
}
