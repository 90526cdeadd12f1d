//! The ICA feature space of a motion library (paper section 3.1–3.2).
//!
//! Posture vectors θ(t) ∈ Rⁿ are centred by their mean C, whitened by PCA
//! (V = D^-1/2 Eᵀ, keeping m components), and separated by FastICA into
//! independent components y(t) = Wᵀ V (θ(t) − C); postures are rebuilt as
//! θ(t) = A y(t) + C with A = E D^1/2 W.
//!
//! Diagnostic codes: E0601–E0606 unusable data (empty, one frame,
//! non-finite, constant, overflowing, eigensolver failure), E0610 invalid
//! settings, E0620–E0625 `.npy` files (E0620 and E0625 are I/O), W0601
//! FastICA did not converge, W0602 fewer components than asked for,
//! W0620–W0621 cache entry unreadable or unwritable (the space is fitted anyway).

pub mod blocks;
pub mod cache;
pub mod fastica;
pub mod feature_space;
pub mod input;
pub mod npy;
pub mod pca;
pub mod rng;
pub mod settings;
pub mod tanh;

pub use cache::{Cache, CacheKey};
pub use feature_space::FeatureSpace;
pub use settings::{ComponentRule, IcaSettings};
