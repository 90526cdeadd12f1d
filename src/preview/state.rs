//! What the preview shows, shared between the watch loop (which publishes)
//! and the server's connections (which read and wait for changes).

use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

/// The generated resources of one successful compilation.
#[derive(Debug, Clone, PartialEq)]
pub struct Build {
    /// The storyboard's title.
    pub title: String,
    /// The storyboard sheet, SVG.
    pub sheet: String,
    /// `/animation.json`.
    pub animation: String,
}

/// A consistent view of the state at one moment.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Snapshot {
    /// Counts the publications: 0 before the first compilation ended.
    pub generation: u64,
    /// The last successful build, if any.
    pub build: Option<Arc<Build>>,
    /// The diagnostics of the last compilation when it failed (plain text).
    pub broken: Option<String>,
}

/// The state behind a mutex, with a condition variable for `/events`.
#[derive(Debug, Default)]
pub struct Shared {
    state: Mutex<Snapshot>,
    changed: Condvar,
}

impl Shared {
    /// An empty state (nothing compiled yet), ready to share.
    pub fn new() -> Arc<Shared> {
        Arc::new(Shared::default())
    }

    /// The current state.
    pub fn snapshot(&self) -> Snapshot {
        self.lock().clone()
    }

    /// Publishes a successful build (clearing any failure) and wakes the
    /// waiting connections.
    pub fn publish_build(&self, build: Build) {
        let mut s = self.lock();
        s.generation += 1;
        s.build = Some(Arc::new(build));
        s.broken = None;
        self.changed.notify_all();
    }

    /// Publishes a failed compilation; the last good build stays.
    pub fn publish_failure(&self, diagnostics: String) {
        let mut s = self.lock();
        s.generation += 1;
        s.broken = Some(diagnostics);
        self.changed.notify_all();
    }

    /// Waits until the generation differs from `seen`, or `timeout` passes;
    /// returns the generation then.
    pub fn wait_change(&self, seen: u64, timeout: Duration) -> u64 {
        let guard = self.lock();
        let (guard, _) = self
            .changed
            .wait_timeout_while(guard, timeout, |s| s.generation == seen)
            .unwrap_or_else(|e| e.into_inner());
        guard.generation
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Snapshot> {
        // A panicking reader cannot leave the snapshot half-written.
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failure_keeps_the_last_build_and_a_build_clears_the_failure() {
        let s = Shared::new();
        let b = Build {
            title: "t".into(),
            sheet: "<svg/>".into(),
            animation: "{}".into(),
        };
        s.publish_build(b.clone());
        s.publish_failure("error".into());
        let snap = s.snapshot();
        assert_eq!(snap.generation, 2);
        assert_eq!(snap.build.as_deref(), Some(&b));
        assert_eq!(snap.broken.as_deref(), Some("error"));
        s.publish_build(b);
        assert_eq!(s.snapshot().broken, None);
        assert_eq!(s.wait_change(2, Duration::from_millis(1)), 3);
    }
}
