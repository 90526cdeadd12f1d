//! Lifting: 2D stick figures to 3D poses for any joint tree (brief,
//! "Lifting"; paper section 2.2).
//!
//! Given the bone lengths, the camera and optionally the library's pose
//! prior and the neighbouring key poses, [`lift`] runs the three steps:
//!
//! 1. [`taylor`]: each bone's depth from its length, ±sqrt(L² − ℓ²), clamped
//!    where the drawing is longer than the bone;
//! 2. [`signs`]: the depth signs by search with pruning, scored by the
//!    prior, the anatomical [`rules`] and temporal coherence, started from
//!    the [`knn`] nearest library poses;
//! 3. [`refine`]: Levenberg–Marquardt ([`lm`]) over all joint rotations and
//!    the root, on reprojection error under the true projection, the prior
//!    and joint-limit penalties, with bone lengths fixed by construction.

pub mod board;
pub mod camera;
pub mod figure;
pub mod knn;
pub mod lengths;
pub mod lm;
pub mod pose;
pub mod prior;
pub mod refine;
pub mod rules;
pub mod settings;
pub mod signs;
pub mod skeleton;
pub mod solve;
pub mod taylor;

pub use board::{lift_board, lift_board_with, prior_from_clips, BoardLiftOptions, KeyPose};
pub use camera::{LiftCamera, Projection};
pub use prior::{PosePrior, PriorOptions};
pub use skeleton::{LiftSkeleton, Role, Side};
pub use solve::{lift, LiftInput, LiftOptions, Lifted};
