//! The pest parser generated from `grammar/ekonte.pest`.

/// The storyboard grammar; see `grammar/ekonte.pest`.
#[derive(pest_derive::Parser)]
#[grammar = "../grammar/ekonte.pest"]
pub struct EkonteParser;
