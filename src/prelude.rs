//! The stdlib prelude: the storyboard files of `stdlib/` (skeletons, camera
//! presets, poses, styles), compiled into the binary, that every
//! compilation reads before the user's files.
//!
//! Kept apart from [`crate::stdlib`] so that `check` can read them while
//! `stdlib` uses `check` for its checked skeletons, without a cycle.

use std::path::PathBuf;

/// The stdlib files: name and text.
pub const FILES: [(&str, &str); 4] = [
    ("humanoid.ekonte", include_str!("../stdlib/humanoid.ekonte")),
    ("cameras.ekonte", include_str!("../stdlib/cameras.ekonte")),
    ("poses.ekonte", include_str!("../stdlib/poses.ekonte")),
    ("styles.ekonte", include_str!("../stdlib/styles.ekonte")),
];

/// How a stdlib file is named in diagnostics.
pub fn display_path(name: &str) -> PathBuf {
    PathBuf::from(format!("<stdlib>/{name}"))
}
