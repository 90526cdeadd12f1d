//! `ekonte lsp`: a Language Server over stdio for storyboards.
//!
//! Diagnostics as you type (the checker's; after a save also the lifting and
//! synthesis warnings), completion, hover, go to definition, find
//! references, the outline of panels, formatting and did-you-mean quick
//! fixes. Positions are LSP's UTF-16 columns ([`position`]); every request
//! reads the [`analysis::Analysis`] made on the document's last change.

pub mod analysis;
pub mod completion;
pub mod context;
pub mod diagnostics;
pub mod edits;
pub mod hover;
pub mod index;
pub mod navigate;
pub mod position;
mod server;
pub mod uri;

pub use server::run;
