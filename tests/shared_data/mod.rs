//! The one place tests find the evaluation data in `../shared` (mocap clips,
//! benchmark cases). A fresh clone has no `../shared`, so a test that needs it
//! skips with a message; with `EKONTE_REQUIRE_MOCAP=1` (set by `.ci/run`) it
//! fails instead, so that CI can never skip it silently.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// Whether `EKONTE_REQUIRE_MOCAP=1`: missing data is a failure, not a skip.
pub fn required() -> bool {
    std::env::var("EKONTE_REQUIRE_MOCAP").is_ok_and(|v| v == "1")
}

/// `../shared/SUB` when it exists (`marker`, a file or folder inside it,
/// decides); else `None` with a message, or a panic when [`required`].
pub fn shared(sub: &str, marker: &str) -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared")
        .join(sub);
    if dir.join(marker).exists() {
        return Some(dir);
    }
    assert!(
        !required(),
        "EKONTE_REQUIRE_MOCAP=1 but {} is absent",
        dir.join(marker).display()
    );
    eprintln!(
        "skipping: {} not found (EKONTE_REQUIRE_MOCAP=1 makes this a failure)",
        dir.display()
    );
    None
}

/// The mocap folder `../shared/mocap` (`sub` = "") or one dataset in it
/// (`sub` = "bandai-1").
pub fn mocap(sub: &str) -> Option<PathBuf> {
    shared(&format!("mocap/{sub}"), ".")
}
