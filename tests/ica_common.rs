//! Helpers shared by the `ica_*` integration tests (included with `#[path]`).
#![allow(dead_code)]

use ekonte::ica::rng::SplitMix64;
use ndarray::{Array2, ArrayView1};

/// The dev benchmark matrix, or `None` (with a message) when `../shared` is absent.
pub fn dev_angles() -> Option<Array2<f64>> {
    let shared = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared");
    let path = std::path::Path::new(shared).join("bench/dev_angles.npy");
    if !path.exists() {
        eprintln!("skipping: {} is absent", path.display());
        return None;
    }
    Some(ekonte::ica::npy::read_matrix(&path).expect("dev_angles.npy reads"))
}

/// Pearson correlation of two equally long series.
pub fn correlation(a: ArrayView1<f64>, b: ArrayView1<f64>) -> f64 {
    let (ma, mb) = (a.mean().unwrap(), b.mean().unwrap());
    let (da, db) = (a.mapv(|v| v - ma), b.mapv(|v| v - mb));
    da.dot(&db) / (da.dot(&da) * db.dot(&db)).sqrt()
}

/// A T×k matrix of random numbers, Gaussian, from a fixed seed.
pub fn gaussian(rows: usize, cols: usize, seed: u64) -> Array2<f64> {
    let mut r = SplitMix64::new(seed);
    Array2::from_shape_fn((rows, cols), |_| r.next_gaussian())
}

/// The largest absolute entry of a matrix.
pub fn max_abs(m: &Array2<f64>) -> f64 {
    m.iter().fold(0.0f64, |acc, v| acc.max(v.abs()))
}
