//! Benchmarks run by `ekonte eval …` (brief, "Evaluation"): fixed protocols
//! so numbers from different implementations compare.

pub mod lift;
pub mod lift_baselines;
pub mod lift_data;
pub mod lift_report;
pub mod metrics;
pub mod rng;
