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
//!
//! Architecture invariants, kept by `tests/layering.rs` over the `crate::`
//! paths of `src/` (code under `#[cfg(test)]` aside):
//!
//! - `syntax` imports no later stage: only `diag`, `source` and `limits`;
//! - `emit`, `lift` and `synth` never import `syntax` (they read the Board);
//! - no library module imports `cli`, `watch` or `preview`, the front ends;
//! - `ica` knows nothing of storyboards: only `diag`, `source`, `limits`
//!   and `input_file`;
//! - no cycle between top-level modules (helpers shared by two stages live
//!   below both, e.g. `diag::quoted_list`, the stdlib texts in `prelude`).
//!
//! Every diagnostic code is listed once in [`codes`] (`ekonte explain CODE`);
//! every input file that may be hostile is read through [`input_file`].

pub mod animation;
pub mod board;
pub mod check;
pub mod cli;
pub mod codes;
pub mod diag;
pub mod disk;
pub mod emit;
pub mod eval;
pub mod export;
pub mod fmt;
pub mod framing;
pub mod ica;
pub mod import;
pub mod input_file;
pub mod lift;
pub mod limits;
pub mod lsp;
pub mod mocap;
pub mod motions;
pub mod pipeline;
pub mod prelude;
pub mod preview;
pub mod settings;
pub mod sheet;
pub mod skeleton;
pub mod sketch;
pub mod source;
pub mod stats;
pub mod stdlib;
pub mod syntax;
pub mod synth;
pub mod watch;
