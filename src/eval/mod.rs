//! Benchmarks run by `ekonte eval …` (brief, "Evaluation"): fixed protocols
//! so that numbers from different implementations can be compared.

pub mod clip_adapter;
pub mod inbetween;
pub mod lift;
pub mod lift_baselines;
pub mod lift_data;
pub mod lift_report;
pub mod metrics;
pub mod rng;
pub mod storyboard;
pub mod storyboard_case;
pub mod storyboard_report;
pub mod storyboard_score;
pub mod storyboard_slerp;
