//! Benchmarks run by `ekonte eval …` (brief, "Evaluation"): fixed protocols
//! so that numbers from different implementations can be compared.

pub mod inbetween;
