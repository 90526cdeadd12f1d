//! The syntax stage: source text to a syntax tree with spans and comments.
//!
//! [`parse`] never fails outright: it returns the tree of everything it could
//! read and a diagnostic for every line it could not.

pub mod ast;
mod explain;
mod grammar;
mod parse;
pub mod prelex;
pub mod split;

pub use explain::{ITEM_KEYWORDS, PANEL_KEYWORDS};
pub use grammar::Rule;
pub use parse::parse;
