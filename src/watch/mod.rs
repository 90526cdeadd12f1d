//! `ekonte watch`: recompile a storyboard on every save.
//!
//! The loop compiles the storyboard, writes its outputs atomically, watches
//! the directories of every file the compilation read or looked for and did
//! not find (a missing include or sketch is watched for its creation), and of
//! the motion library's clips, and recompiles when one of those files is
//! created, written, renamed over or removed, naming the files that
//! changed. Events are debounced (about 30 ms) and batched;
//! writes to the outputs themselves are ignored. A failed compilation leaves
//! the last good outputs untouched. Nothing here prints: every step is
//! reported as a [`Status`].
//!
//! The compile step is a [`Compiler`], so that other outputs (glTF, BVH,
//! WebVTT) plug in without touching the loop.

mod compile;
mod inputs;
mod session;
mod watcher;

pub use compile::{Animated, AnimationCompiler, BoardCompiler, Compiled, Compiler, Failed};
pub use inputs::{normalize, WatchSet};
pub use session::{Status, Stopper, Watch};
pub use watcher::DEBOUNCE;
