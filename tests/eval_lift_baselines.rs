//! `ekonte eval lift` reproduces the FLAT, ORACLE and GT-DEPTH rows of the
//! reference table (bench/README.md, "Lifting") on the full DEV split.

#[path = "shared_data/mod.rs"]
mod shared_data;

use ekonte::eval::lift::{run, LiftEvalConfig};
use ekonte::eval::lift_data::Split;

/// (method, camera, noise, MPJPE mm, PA-MPJPE mm, depth order) from the
/// reference table.
const REFERENCE: &[(&str, &str, f64, f64, f64, f64)] = &[
    ("flat", "ortho", 0.0, 115.9, 73.0, 0.0),
    ("flat", "ortho", 0.02, 131.7, 84.9, 0.0),
    ("flat", "ortho", 0.05, 176.5, 117.2, 0.0),
    ("flat", "pinhole", 0.0, 116.8, 75.0, 0.0),
    ("flat", "pinhole", 0.02, 132.5, 86.4, 0.0),
    ("flat", "pinhole", 0.05, 177.0, 118.6, 0.0),
    ("oracle", "ortho", 0.0, 0.0, 0.0, 1.0),
    ("oracle", "ortho", 0.02, 85.2, 61.8, 0.613),
    ("oracle", "ortho", 0.05, 157.1, 110.6, 0.409),
    ("oracle", "pinhole", 0.0, 40.8, 28.8, 0.853),
    ("oracle", "pinhole", 0.02, 89.9, 64.0, 0.609),
    ("oracle", "pinhole", 0.05, 157.7, 111.3, 0.414),
    ("gt_depth", "ortho", 0.0, 0.0, 0.0, 1.0),
    ("gt_depth", "ortho", 0.02, 44.3, 31.0, 1.0),
    ("gt_depth", "ortho", 0.05, 110.7, 76.4, 1.0),
    ("gt_depth", "pinhole", 0.0, 0.0, 0.0, 1.0),
    ("gt_depth", "pinhole", 0.02, 44.2, 30.9, 1.0),
    ("gt_depth", "pinhole", 0.05, 110.5, 76.3, 1.0),
];

/// Within 5 % of the reference (at least 0.5 mm or 0.005 for values near 0).
fn close(got: f64, want: f64, floor: f64) -> bool {
    (got - want).abs() <= (0.05 * want.abs()).max(floor)
}

#[test]
fn baselines_reproduce_the_reference_table() {
    let Some(data) = shared_data::mocap("bandai-1") else {
        return;
    };
    let config = LiftEvalConfig {
        library: data.clone(),
        test: data,
        split: Split::Dev,
        seed: 0,
        ekonte: false,
        settings: ekonte::lift::settings::Settings::benchmark(),
        every: 1,
    };
    let report = run(&config).expect("the DEV split loads");
    assert_eq!(
        (report.clips, report.poses, report.figures),
        (33, 616, 2464)
    );
    for &(method, camera, noise, mpjpe, pa, order) in REFERENCE {
        let s = report
            .score(camera, noise, "exact", method)
            .unwrap_or_else(|| panic!("{method} {camera} {noise} missing"));
        assert!(
            close(s.mpjpe_mm, mpjpe, 0.5) && close(s.pa_mpjpe_mm, pa, 0.5) && close(s.depth_order, order, 0.005),
            "{method} {camera} noise {noise}: got {:.1} / {:.1} / {:.3}, reference {mpjpe} / {pa} / {order}",
            s.mpjpe_mm,
            s.pa_mpjpe_mm,
            s.depth_order
        );
    }
}
