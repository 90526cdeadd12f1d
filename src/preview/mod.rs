//! The live preview of `ekonte watch --serve`: a small HTTP server on its own
//! thread that shows the storyboard sheet and an interactive 3D view of the
//! synthesised animation, reloading after every rebuild.
//!
//! It serves exactly five generated resources (see [`server::Resource`]);
//! every other request target is a 404, so no file on disk is ever served.
//! The watch loop hands each result to a [`PreviewCompiler`], which publishes
//! it in the [`Shared`] state; `/events` streams the new generation to every
//! open page (server-sent events) and the page reloads.

pub mod admission;
mod compiler;
pub mod data;
pub mod host;
mod http;
pub mod page;
pub mod server;
mod state;

pub use compiler::{strip_ansi, PreviewCompiler};
pub use server::{serve, Resource};
pub use state::{Build, Shared, Snapshot};

/// The address `--serve` listens on when none is given: loopback only.
pub const DEFAULT_ADDR: &str = "127.0.0.1:8137";
