//! The standard library: skeletons, camera presets, poses and styles, written
//! in the storyboard language in `stdlib/` and compiled into the binary. Every
//! compilation reads them first, with the same parser and checker as the
//! user's files.

use crate::skeleton::Skeleton;
use std::path::PathBuf;
use std::sync::OnceLock;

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

/// The stdlib `humanoid` skeleton (offsets in units of height).
pub fn humanoid() -> &'static Skeleton {
    static HUMANOID: OnceLock<Skeleton> = OnceLock::new();
    HUMANOID.get_or_init(|| {
        crate::check::stdlib_skeleton("humanoid")
            .expect("the stdlib humanoid checks clean (tested)")
    })
}
