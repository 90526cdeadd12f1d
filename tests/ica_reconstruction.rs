//! Whitening, projection and reconstruction (paper eq. 4, 13, 14).

#[path = "ica_common.rs"]
mod common;

use ekonte::ica::{ComponentRule, FeatureSpace, IcaSettings};
use ndarray::{Array1, Array2};

fn correlated_data(frames: usize, n: usize) -> Array2<f64> {
    let z = common::gaussian(frames, n, 21).mapv(|v| v * v * v);
    z.dot(&common::gaussian(n, n, 22)) + 4.0
}

#[test]
fn whitened_data_has_identity_covariance() {
    let data = correlated_data(4000, 10);
    let space = FeatureSpace::fit(data.view(), &IcaSettings::default())
        .unwrap()
        .value;
    let x = space.whiten_all(data.view());
    let cov = x.t().dot(&x) / x.nrows() as f64;
    let err = common::max_abs(&(&cov - &Array2::<f64>::eye(space.components())));
    assert!(err < 1e-9, "whitened covariance deviates from I by {err:e}");
}

#[test]
fn all_components_reconstruct_exactly() {
    let data = correlated_data(3000, 12);
    let settings = IcaSettings {
        components: ComponentRule::Fixed(12),
        ..IcaSettings::default()
    };
    let space = FeatureSpace::fit(data.view(), &settings).unwrap().value;
    assert_eq!(space.components(), 12);
    let back = space.reconstruct_all(space.project_all(data.view()).view());
    let err = common::max_abs(&(&back - &data));
    assert!(err < 1e-9, "reconstruction error {err:e}");
    let one = space.reconstruct(space.project(data.row(17)).view());
    assert!((&one - &data.row(17)).iter().all(|d| d.abs() < 1e-9));
}

#[test]
fn project_after_reconstruct_is_the_identity_on_the_component_space() {
    let data = correlated_data(3000, 12);
    let space = FeatureSpace::fit(data.view(), &IcaSettings::default())
        .unwrap()
        .value;
    let m = space.components();
    assert!(
        m < 12,
        "the default 90 % rule should drop components here, kept {m}"
    );
    let y = common::gaussian(50, m, 23);
    let again = space.project_all(space.reconstruct_all(y.view()).view());
    assert!(common::max_abs(&(&again - &y)) < 1e-9);
    let y0: Array1<f64> = y.row(0).to_owned();
    assert!((&space.project(space.reconstruct(y0.view()).view()) - &y0)
        .iter()
        .all(|d| d.abs() < 1e-9));
}

#[test]
fn mixing_is_e_d_half_w() {
    let data = correlated_data(2000, 8);
    let space = FeatureSpace::fit(data.view(), &IcaSettings::default())
        .unwrap()
        .value;
    let m = space.components();
    let d_half = space.eigenvalues().slice(ndarray::s![..m]).mapv(f64::sqrt);
    let a = (&space.basis() * &d_half).dot(&space.unmixing());
    assert!(common::max_abs(&(&a - &space.mixing())) < 1e-12);
    let w = space.unmixing();
    assert!(
        common::max_abs(&(w.t().dot(&w) - Array2::<f64>::eye(m))) < 1e-12,
        "W is orthogonal"
    );
}
