//! The file watcher: notify with a debouncer, watching a changing set of
//! directories and forwarding batches of changed paths as [`Signal`]s.

use notify_debouncer_full::notify::event::{EventKind, ModifyKind};
use notify_debouncer_full::notify::{self, RecommendedWatcher, RecursiveMode};
use notify_debouncer_full::{new_debouncer, DebounceEventResult, Debouncer, RecommendedCache};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::mpsc::Sender;
use std::time::Duration;

/// How long the debouncer holds an event, so that the events of one save
/// (truncate, write, close; or create, write, rename) arrive in one batch.
/// It looks every quarter of this, so an event arrives 30–38 ms after it
/// happened, also in the middle of a long burst of saves.
pub const DEBOUNCE: Duration = Duration::from_millis(30);

/// What the watch loop waits for.
#[derive(Debug)]
pub enum Signal {
    /// Paths that changed (created, written, renamed or removed).
    Changed {
        /// The paths named by the events.
        paths: Vec<PathBuf>,
        /// Events were lost (the kernel queue overflowed): anything may have changed.
        rescan: bool,
    },
    /// The watcher reported a problem.
    Error(String),
    /// Stop watching (Ctrl-C).
    Stop,
}

/// Watches directories and sends what changed in them.
pub struct FsWatcher {
    debouncer: Debouncer<RecommendedWatcher, RecommendedCache>,
    watched: BTreeMap<PathBuf, RecursiveMode>,
}

impl FsWatcher {
    /// A watcher that watches nothing yet and sends to `signals`.
    pub fn new(signals: Sender<Signal>) -> notify::Result<FsWatcher> {
        let debouncer = new_debouncer(DEBOUNCE, None, move |result: DebounceEventResult| {
            let signal = match result {
                Ok(events) => {
                    let rescan = events.iter().any(|e| e.event.need_rescan());
                    let paths: Vec<PathBuf> = events
                        .into_iter()
                        .filter(|e| is_change(&e.event.kind))
                        .flat_map(|e| e.event.paths)
                        .collect();
                    if paths.is_empty() && !rescan {
                        return;
                    }
                    Signal::Changed { paths, rescan }
                }
                Err(errors) => Signal::Error(
                    errors
                        .iter()
                        .map(ToString::to_string)
                        .collect::<Vec<_>>()
                        .join("; "),
                ),
            };
            // The receiver is gone only when the watch loop has ended.
            let _ = signals.send(signal);
        })?;
        Ok(FsWatcher {
            debouncer,
            watched: BTreeMap::new(),
        })
    }

    /// Watches exactly these directories from now on; returns the problems.
    /// Directories that cannot be watched are tried again on the next call.
    pub fn watch_only(&mut self, dirs: &BTreeMap<PathBuf, RecursiveMode>) -> Vec<String> {
        let mut problems = Vec::new();
        let stale: Vec<PathBuf> = self
            .watched
            .iter()
            .filter(|(dir, mode)| dirs.get(*dir) != Some(mode))
            .map(|(dir, _)| dir.clone())
            .collect();
        for dir in stale {
            self.watched.remove(&dir);
            // Fails when the directory is already gone, which is what we want.
            let _ = self.debouncer.unwatch(&dir);
        }
        for (dir, mode) in dirs {
            if self.watched.contains_key(dir) {
                continue;
            }
            match self.debouncer.watch(dir, *mode) {
                Ok(()) => {
                    self.watched.insert(dir.clone(), *mode);
                }
                Err(e) => {
                    self.watched.remove(dir);
                    problems.push(format!("cannot watch `{}`: {e}", dir.display()));
                }
            }
        }
        problems
    }

    /// Whether `dir` is watched now.
    pub fn is_watching(&self, dir: &std::path::Path) -> bool {
        self.watched.contains_key(dir)
    }

    /// Stops watching every directory, so that the next
    /// [`FsWatcher::watch_only`] watches each afresh (after the folders
    /// were replaced under the same names).
    pub fn forget_all(&mut self) {
        for dir in std::mem::take(&mut self.watched).into_keys() {
            let _ = self.debouncer.unwatch(&dir);
        }
    }

    /// Drops the watches of these paths where they are watched directories:
    /// an event about a directory itself means it was removed, replaced or
    /// renamed, and its watch died with it. The next [`FsWatcher::watch_only`]
    /// watches it afresh.
    pub fn forget<'a>(&mut self, paths: impl IntoIterator<Item = &'a PathBuf>) {
        for path in paths {
            if self.watched.remove(path).is_some() {
                // Fails when the directory is gone, which is fine.
                let _ = self.debouncer.unwatch(path);
            }
        }
    }
}

/// Whether an event changes what a compilation would read. Reading a file
/// (an access event) must not count, or every rebuild would trigger the next;
/// nor do changes of metadata alone.
fn is_change(kind: &EventKind) -> bool {
    !matches!(
        kind,
        EventKind::Access(_) | EventKind::Modify(ModifyKind::Metadata(_))
    )
}
