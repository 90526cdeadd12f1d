//! The watch loop: compile, write the outputs, watch what was read, wait for
//! a change, repeat.

use super::compile::Compiler;
use super::inputs::WatchSet;
use super::watcher::{FsWatcher, Signal};
use notify_debouncer_full::notify;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError, Sender};
use std::time::{Duration, Instant, SystemTime};

/// What happened in one step of the loop, for the caller to show.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// Inputs changed; a rebuild follows (its outcome is the next status).
    Changed {
        /// The inputs that changed, as file events name them (absolute),
        /// sorted, without repeats.
        paths: Vec<PathBuf>,
        /// Events were lost, so anything may have changed.
        rescan: bool,
    },
    /// A compilation succeeded and its outputs were written.
    Compiled {
        /// Time to compile and write.
        elapsed: Duration,
        /// The files written.
        outputs: Vec<PathBuf>,
        /// Rendered warnings (empty when there are none).
        warnings: String,
    },
    /// A compilation failed; the outputs were left as they were.
    Failed {
        /// The rendered diagnostics.
        diagnostics: String,
    },
    /// An output could not be written or a directory could not be watched.
    Problem(String),
}

/// Stops a running [`Watch`] from another thread (a Ctrl-C handler).
#[derive(Debug, Clone)]
pub struct Stopper(Sender<Signal>);

impl Stopper {
    /// Asks the watch loop to return.
    pub fn stop(&self) {
        // The loop has already returned if nobody receives.
        let _ = self.0.send(Signal::Stop);
    }
}

/// Recompiles a storyboard whenever a file it read changes.
///
/// The compiler lives as long as the watch, so whatever it caches survives
/// between rebuilds.
pub struct Watch<C: Compiler> {
    main: PathBuf,
    compiler: C,
    inputs: WatchSet,
    watcher: FsWatcher,
    signals: Receiver<Signal>,
    sender: Sender<Signal>,
    /// The folder the watch started in, by name: entered again before each
    /// rebuild, so that when it is replaced (a checkout, a copy renamed over
    /// it) relative paths name the new folder, not the old one.
    home: Option<PathBuf>,
    /// Whether outputs with panels were written: an empty storyboard does
    /// not replace them.
    wrote_panels: bool,
}

impl<C: Compiler> Watch<C> {
    /// A watch of the storyboard at `main`, compiled by `compiler`.
    pub fn new(main: impl Into<PathBuf>, compiler: C) -> notify::Result<Watch<C>> {
        let main = main.into();
        let (sender, signals) = channel();
        let watcher = FsWatcher::new(sender.clone())?;
        let mut inputs = WatchSet::default();
        inputs.add_files([&main]);
        Ok(Watch {
            main,
            compiler,
            inputs,
            watcher,
            signals,
            sender,
            home: std::env::current_dir().ok(),
            wrote_panels: false,
        })
    }

    /// A handle that stops [`Watch::run`].
    pub fn stopper(&self) -> Stopper {
        Stopper(self.sender.clone())
    }

    /// Compiles, then recompiles after every change of an input, until
    /// stopped. Every step is passed to `report`.
    pub fn run(mut self, mut report: impl FnMut(Status)) {
        // Watch the storyboard's folder first, so that a save during the
        // first compilation is not missed.
        self.rewatch(&mut report);
        self.rebuild(&mut report, false);
        while let Some((paths, rescan)) = self.wait(&mut report) {
            if rescan || !paths.is_empty() {
                report(Status::Changed {
                    paths: paths.into_iter().collect(),
                    rescan,
                });
                self.rebuild(&mut report, true);
            }
        }
    }

    /// Waits for signals and takes all that are pending: `None` when asked
    /// to stop, otherwise the inputs that changed and whether events were lost.
    fn wait(&mut self, report: &mut impl FnMut(Status)) -> Option<(BTreeSet<PathBuf>, bool)> {
        let first = loop {
            match self.signals.recv_timeout(HOME_CHECK) {
                Ok(signal) => break signal,
                Err(RecvTimeoutError::Timeout) if self.home_moved() => {
                    // The folder was replaced: its watches follow the old one.
                    self.watcher.forget_all();
                    return Some((BTreeSet::new(), true));
                }
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => return None,
            }
        };
        let mut changed = BTreeSet::new();
        let mut lost = false;
        for signal in std::iter::once(first).chain(self.signals.try_iter()) {
            match signal {
                Signal::Stop => return None,
                Signal::Changed { paths, rescan } => {
                    lost |= rescan;
                    changed.extend(paths.iter().filter(|p| self.inputs.is_input(p)).cloned());
                    self.watcher.forget(&paths);
                }
                Signal::Error(e) => report(Status::Problem(format!("watching: {e}"))),
            }
        }
        Some((changed, lost))
    }

    /// Compiles, writes, watches what the compilation names. With
    /// `look_again`, an input changed during the compilation in a directory
    /// not watched before is looked for; not on the first build, where the
    /// files were just written by whoever started the watch (and a save
    /// racing the start is unlikely), since every later rebuild starts at
    /// least [`super::DEBOUNCE`] after the changes that caused it.
    fn rebuild(&mut self, report: &mut impl FnMut(Status), look_again: bool) {
        let since = SystemTime::now() - CLOCK_SLACK;
        let start = Instant::now();
        self.enter_home();
        let status = match self.compiler.compile(&self.main) {
            Ok(compiled) if compiled.empty && self.wrote_panels => {
                let outputs: Vec<PathBuf> =
                    compiled.outputs.iter().map(|(p, _)| p.clone()).collect();
                self.inputs = WatchSet::new(&compiled.inputs, &compiled.folders, &outputs);
                self.inputs.add_files([&self.main]);
                Status::Failed {
                    diagnostics: format!(
                        "{}the storyboard has no panel (a save caught half-way?): \
                         its empty output does not replace the last good one\n",
                        compiled.warnings
                    ),
                }
            }
            Ok(compiled) => {
                let outputs: Vec<PathBuf> =
                    compiled.outputs.iter().map(|(p, _)| p.clone()).collect();
                self.inputs = WatchSet::new(&compiled.inputs, &compiled.folders, &outputs);
                self.inputs.add_files([&self.main]);
                self.wrote_panels |= !compiled.empty;
                let read = [compiled.inputs.as_slice(), std::slice::from_ref(&self.main)].concat();
                match write_all(&compiled.outputs, &read) {
                    Ok(()) => Status::Compiled {
                        elapsed: start.elapsed(),
                        outputs,
                        warnings: compiled.warnings,
                    },
                    Err(problem) => Status::Problem(problem),
                }
            }
            Err(failed) => {
                // Keep watching what the last good compilation read too: a
                // deleted sketch is no longer read, but its return matters.
                self.inputs.add_files(&failed.inputs);
                Status::Failed {
                    diagnostics: failed.diagnostics,
                }
            }
        };
        let new: Vec<PathBuf> = (self.inputs.directories().into_keys())
            .filter(|d| look_again && !self.watcher.is_watching(d))
            .collect();
        self.rewatch(report);
        // An input created or written in a directory that was not watched
        // until now, after the compilation started (a missing include saved
        // while it compiled), sent no event: look for one.
        let changed = changed_since(&new, since, &self.inputs);
        if !changed.is_empty() {
            let _ = self.sender.send(Signal::Changed {
                paths: changed,
                rescan: false,
            });
        }
        // Reported once the new inputs are watched: a change made as soon as
        // the outcome is seen is not missed.
        report(status);
    }

    /// Whether the process's current folder is no longer the folder the
    /// watch started in, by name (removed, or renamed away and replaced).
    fn home_moved(&self) -> bool {
        let Some(home) = &self.home else { return false };
        match (std::fs::metadata("."), std::fs::metadata(home)) {
            (Ok(here), Ok(there)) => !same_file(&here, &there),
            (Err(_), Ok(_)) => true,
            _ => false,
        }
    }

    /// Enters the folder the watch started in again, by its name, when it
    /// was replaced.
    fn enter_home(&self) {
        if let (true, Some(home)) = (self.home_moved(), &self.home) {
            let _ = std::env::set_current_dir(home);
        }
    }

    fn rewatch(&mut self, report: &mut impl FnMut(Status)) {
        for problem in self.watcher.watch_only(&self.inputs.directories()) {
            report(Status::Problem(problem));
        }
    }
}

#[cfg(unix)]
fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    (a.dev(), a.ino()) == (b.dev(), b.ino())
}

#[cfg(not(unix))]
fn same_file(_: &std::fs::Metadata, _: &std::fs::Metadata) -> bool {
    true
}

/// How often the watch looks whether the folder it started in was replaced
/// (which sends no event to the watches inside it).
const HOME_CHECK: Duration = Duration::from_millis(500);

/// How much earlier than the clock a file's modification time may read: the
/// kernel stamps files with a coarse clock (a tick of up to 10 ms).
const CLOCK_SLACK: Duration = Duration::from_millis(20);

/// The inputs directly in `dirs` modified at `since` or later.
fn changed_since(dirs: &[PathBuf], since: SystemTime, inputs: &WatchSet) -> Vec<PathBuf> {
    dirs.iter()
        .filter_map(|d| std::fs::read_dir(d).ok())
        .flat_map(|entries| entries.flatten())
        .filter(|e| inputs.is_input(&e.path()))
        .filter(|e| {
            e.metadata()
                .and_then(|m| m.modified())
                .is_ok_and(|t| t >= since)
        })
        .map(|e| e.path())
        .collect()
}

/// Writes every output, all together, unless one would overwrite an input
/// or another output (see [`crate::disk::replace_outputs`]).
fn write_all(outputs: &[(PathBuf, Vec<u8>)], inputs: &[PathBuf]) -> Result<(), String> {
    let files: Vec<(&Path, &[u8])> = outputs
        .iter()
        .map(|(p, b)| (p.as_path(), b.as_slice()))
        .collect();
    crate::disk::replace_outputs(&files, inputs).map_err(|d| crate::disk::one_line(&d))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::watch::{Compiled, Failed};

    /// Succeeds, then fails reporting `missing` as an input and creates it
    /// while "compiling", as a save racing the rebuild would; then succeeds.
    struct Racing {
        missing: PathBuf,
        output: PathBuf,
        calls: usize,
    }

    impl Compiler for Racing {
        fn compile(&mut self, main: &Path) -> Result<Compiled, Failed> {
            self.calls += 1;
            let inputs = if self.calls == 1 {
                vec![main.to_path_buf()]
            } else {
                vec![main.to_path_buf(), self.missing.clone()]
            };
            if self.calls == 2 {
                std::fs::write(&self.missing, "now here").unwrap();
                return Err(Failed {
                    inputs: vec![main.to_path_buf(), self.missing.clone()],
                    diagnostics: "missing".into(),
                });
            }
            Ok(Compiled {
                inputs,
                folders: Vec::new(),
                outputs: vec![(self.output.clone(), b"out".to_vec())],
                warnings: String::new(),
                empty: false,
                animated: None,
            })
        }
    }

    #[test]
    fn a_missing_input_created_before_its_folder_is_watched_is_not_missed() {
        let dir = std::env::temp_dir().join(format!("ekonte-watch-race-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        // `other` exists but is watched only once the failure names a file in it.
        std::fs::create_dir_all(dir.join("other")).unwrap();
        let main = dir.join("main.ekonte");
        std::fs::write(&main, "").unwrap();
        let compiler = Racing {
            missing: dir.join("other/late.ekonte"),
            output: dir.join("out.json"),
            calls: 0,
        };
        let watch = Watch::new(&main, compiler).unwrap();
        let stopper = watch.stopper();
        let (tx, rx) = channel();
        let thread = std::thread::spawn(move || watch.run(move |s| tx.send(s).unwrap()));
        let deadline = Instant::now() + Duration::from_secs(10);
        let mut seen = Vec::new();
        let mut compiled = 0;
        while compiled < 2 {
            let left = deadline.saturating_duration_since(Instant::now());
            match rx.recv_timeout(left) {
                Ok(s) => {
                    if matches!(s, Status::Compiled { .. }) {
                        compiled += 1;
                        if compiled == 1 {
                            // The edit that makes the storyboard name the file.
                            std::fs::write(&main, "include").unwrap();
                        }
                    }
                    seen.push(s);
                }
                Err(_) => panic!("no rebuild after the racing creation: {seen:?}"),
            }
        }
        stopper.stop();
        thread.join().unwrap();
        let kinds: Vec<&str> = seen
            .iter()
            .map(|s| match s {
                Status::Changed { .. } => "changed",
                Status::Compiled { .. } => "compiled",
                Status::Failed { .. } => "failed",
                Status::Problem(_) => "problem",
            })
            .collect();
        assert_eq!(
            kinds,
            ["compiled", "changed", "failed", "changed", "compiled"],
            "{seen:?}"
        );
        assert!(
            matches!(&seen[3], Status::Changed { paths, .. } if paths.iter().any(|p| p.ends_with("other/late.ekonte"))),
            "{seen:?}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
