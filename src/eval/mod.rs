//! Benchmarks run by `ekonte eval …` (brief, "Evaluation"): fixed protocols
//! so that numbers from different implementations can be compared.

pub mod artefacts;
pub mod artefacts_build;
pub mod artefacts_feet;
pub mod artefacts_limits;
pub mod artefacts_motion;
pub mod artefacts_pops;
pub mod artefacts_report;
pub mod artefacts_suite;
pub mod artefacts_verbs;
pub mod clip_adapter;
pub mod framing;
pub mod framing_suite;
pub mod inbetween;
pub mod inbetween_retarget;
pub mod lift;
pub mod lift_baselines;
pub mod lift_data;
pub mod lift_report;
pub mod metrics;
pub mod rng;
pub mod storyboard;
pub mod storyboard_case;
pub mod storyboard_gen;
pub mod storyboard_gen_camera;
pub mod storyboard_gen_case;
pub mod storyboard_gen_json;
pub mod storyboard_gen_sketch;
pub mod storyboard_gen_truth;
pub mod storyboard_report;
pub mod storyboard_score;
pub mod storyboard_slerp;
