//! Fits are bit-identical, and the benchmark matrix keeps 18 components at 90 %.

#[path = "ica_common.rs"]
mod common;

use ekonte::ica::{FeatureSpace, IcaSettings};

fn bits(space: &FeatureSpace) -> Vec<u64> {
    [space.mean(), space.eigenvalues()]
        .into_iter()
        .flat_map(|v| v.to_vec())
        .chain(
            [
                space.basis(),
                space.whitening(),
                space.unmixing(),
                space.mixing(),
            ]
            .into_iter()
            .flat_map(|m| m.iter().copied().collect::<Vec<_>>()),
        )
        .map(f64::to_bits)
        .collect()
}

#[test]
fn two_fits_are_bit_identical() {
    let data = common::gaussian(3000, 9, 31)
        .mapv(|v| v.powi(3))
        .dot(&common::gaussian(9, 9, 32));
    let a = FeatureSpace::fit(data.view(), &IcaSettings::default())
        .unwrap()
        .value;
    let b = FeatureSpace::fit(data.view(), &IcaSettings::default())
        .unwrap()
        .value;
    assert_eq!(bits(&a), bits(&b));
    let ya = a.project_all(data.view());
    let yb = b.project_all(data.view());
    assert!(ya
        .iter()
        .zip(yb.iter())
        .all(|(p, q)| p.to_bits() == q.to_bits()));
    let c = FeatureSpace::fit(
        data.view(),
        &IcaSettings {
            seed: 9,
            ..IcaSettings::default()
        },
    )
    .unwrap()
    .value;
    assert_ne!(bits(&a), bits(&c), "the seed is used");
}

#[test]
fn dev_angles_keeps_18_components_at_90_percent() {
    let Some(data) = common::dev_angles() else {
        return;
    };
    assert_eq!(data.dim(), (25_918, 61));
    let first = FeatureSpace::fit(data.view(), &IcaSettings::default()).unwrap();
    assert!(first.warnings.is_empty(), "{:?}", first.warnings);
    assert_eq!(first.value.components(), 18);
    assert!(first.value.contribution() >= 0.9);
    let second = FeatureSpace::fit(data.view(), &IcaSettings::default())
        .unwrap()
        .value;
    assert_eq!(bits(&first.value), bits(&second));
}
