//! The watch loop: compile, write the outputs, watch what was read, wait for
//! a change, repeat.

use super::compile::Compiler;
use super::inputs::WatchSet;
use super::watcher::{FsWatcher, Signal};
use notify_debouncer_full::notify;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::time::{Duration, Instant};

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
        self.rebuild(&mut report);
        while let Some((paths, rescan)) = self.wait(&mut report) {
            if rescan || !paths.is_empty() {
                report(Status::Changed {
                    paths: paths.into_iter().collect(),
                    rescan,
                });
                self.rebuild(&mut report);
            }
        }
    }

    /// Waits for signals and takes all that are pending: `None` when asked
    /// to stop, otherwise the inputs that changed and whether events were lost.
    fn wait(&mut self, report: &mut impl FnMut(Status)) -> Option<(BTreeSet<PathBuf>, bool)> {
        let first = self.signals.recv().ok()?;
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

    fn rebuild(&mut self, report: &mut impl FnMut(Status)) {
        let start = Instant::now();
        match self.compiler.compile(&self.main) {
            Ok(compiled) => {
                let outputs: Vec<PathBuf> =
                    compiled.outputs.iter().map(|(p, _)| p.clone()).collect();
                self.inputs = WatchSet::new(&compiled.inputs, &compiled.folders, &outputs);
                self.inputs.add_files([&self.main]);
                match write_all(&compiled.outputs) {
                    Ok(()) => report(Status::Compiled {
                        elapsed: start.elapsed(),
                        outputs,
                        warnings: compiled.warnings,
                    }),
                    Err(problem) => report(Status::Problem(problem)),
                }
            }
            Err(failed) => {
                // Keep watching what the last good compilation read too: a
                // deleted sketch is no longer read, but its return matters.
                self.inputs.add_files(&failed.inputs);
                report(Status::Failed {
                    diagnostics: failed.diagnostics,
                });
            }
        }
        self.rewatch(report);
    }

    fn rewatch(&mut self, report: &mut impl FnMut(Status)) {
        for problem in self.watcher.watch_only(&self.inputs.directories()) {
            report(Status::Problem(problem));
        }
    }
}

/// Writes every output atomically; stops at the first failure.
fn write_all(outputs: &[(PathBuf, Vec<u8>)]) -> Result<(), String> {
    for (path, bytes) in outputs {
        crate::fmt::write_atomically(path, bytes).map_err(|e| cannot_write(path, &e))?;
    }
    Ok(())
}

fn cannot_write(path: &Path, e: &std::io::Error) -> String {
    format!("cannot write `{}`: {e}", path.display())
}
