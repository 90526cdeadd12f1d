//! ekonte: a compiler from text storyboards to 3D character animation.
//!
//! The pipeline, one module per stage, data flowing one way:
//!
//! ```text
//!  .ekonte text ─► syntax (pest) ─► AST with spans ─► check ─► Board (typed IR)
//!  .svg sketches ─► sketch ─────────────────────────────┘
//!  .bvh clips ─► mocap (parse, resample, retarget) ─► Library ─► ica ─► FeatureSpace
//!  Board ─► synth ─► Animation ─► emit: glTF / BVH / WebVTT
//! ```
//!
//! Every stage returns `Result<_, Diagnostics>`; nothing here prints.

pub mod animation;
pub mod board;
pub mod check;
pub mod cli;
pub mod diag;
pub mod emit;
pub mod eval;
pub mod fmt;
pub mod ica;
pub mod lift;
pub mod limits;
pub mod mocap;
pub mod motions;
pub mod pipeline;
pub mod preview;
pub mod settings;
pub mod sheet;
pub mod skeleton;
pub mod sketch;
pub mod source;
pub mod stdlib;
pub mod syntax;
pub mod synth;
pub mod watch;
