//! The ICA feature space of a motion library (paper section 3.1–3.2).
//!
//! Posture vectors θ(t) ∈ Rⁿ are centred by their mean C, whitened by PCA
//! (V = D^-1/2 Eᵀ, keeping m components), and separated by FastICA into
//! independent components y(t) = Wᵀ V (θ(t) − C); postures are rebuilt as
//! θ(t) = A y(t) + C with A = E D^1/2 W.
//!
//! Diagnostic codes: E0601–E0610 bad data or settings, E0620–E0629 bad
//! `.npy` files, W0601 FastICA did not converge, W0602 fewer components
//! than asked, W0620–W0629 cache trouble (the space is fitted anyway).

pub mod atomic;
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
