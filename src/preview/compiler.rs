//! The compiler the watch loop runs when previewing: the real one, and after
//! it the preview's resources, published for the server.

use super::state::{Build, Shared};
use crate::animation::Animation;
use crate::board::Board;
use crate::watch::{Compiled, Compiler, Failed};
use std::path::Path;
use std::sync::Arc;

/// Wraps a [`Compiler`]: every result is also published to the preview.
pub struct PreviewCompiler<C> {
    /// The compiler writing the real outputs.
    pub inner: C,
    /// Where the preview's resources go.
    pub shared: Arc<Shared>,
    /// The stages after the checker, with what they keep between rebuilds.
    pub pipeline: crate::pipeline::Pipeline,
}

impl<C: Compiler> Compiler for PreviewCompiler<C> {
    fn compile(&mut self, main: &Path) -> Result<Compiled, Failed> {
        match self.inner.compile(main) {
            Ok(compiled) => {
                let built = match &compiled.animated {
                    Some(a) => Ok(resources(main, &a.board, &a.animation)),
                    None => build(main, &mut self.pipeline),
                };
                match built {
                    Ok(b) => self.shared.publish_build(b),
                    Err(text) => self.shared.publish_failure(text),
                }
                Ok(compiled)
            }
            Err(failed) => {
                self.shared.publish_failure(strip_ansi(&failed.diagnostics));
                Err(failed)
            }
        }
    }
}

/// The sheet and the animation data of the storyboard at `main`, compiled
/// here (for an inner compiler that does not synthesise, like the Board's).
fn build(main: &Path, pipeline: &mut crate::pipeline::Pipeline) -> Result<Build, String> {
    let crate::check::Checked {
        mut sources,
        result,
        ..
    } = crate::check::check_file(main);
    let board = match &result {
        Ok(b) => &b.value,
        Err(d) => return Err(crate::diag::render(&sources, d, false, 100)),
    };
    let compiled = pipeline
        .compile(board, &mut sources)
        .map_err(|d| crate::diag::render(&sources, &d, false, 100))?
        .value;
    Ok(resources(main, &compiled.board, &compiled.animation))
}

/// The preview's resources of a storyboard at `main` and its motion.
fn resources(main: &Path, board: &Board, anim: &Animation) -> Build {
    Build {
        title: board.title.clone().unwrap_or_else(|| {
            main.file_name()
                .map_or("storyboard".into(), |n| n.to_string_lossy().into_owned())
        }),
        sheet: crate::sheet::sheet(board, anim),
        animation: super::data::animation_json(board, anim),
    }
}

/// `text` without ANSI escape sequences (colours of terminal diagnostics).
pub fn strip_ansi(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c != '\u{1b}' {
            out.push(c);
            continue;
        }
        match chars.peek() {
            Some('[') => {
                chars.next();
                // Parameters and intermediates, then one final byte.
                for c in chars.by_ref() {
                    if ('@'..='~').contains(&c) {
                        break;
                    }
                }
            }
            Some(']') => {
                // An operating system command (hyperlinks): up to BEL or ST.
                chars.next();
                while let Some(c) = chars.next() {
                    if c == '\u{7}' {
                        break;
                    }
                    if c == '\u{1b}' && chars.peek() == Some(&'\\') {
                        chars.next();
                        break;
                    }
                }
            }
            _ => {
                chars.next();
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_and_links_are_stripped() {
        assert_eq!(strip_ansi("\u{1b}[31;1merror\u{1b}[0m: x"), "error: x");
        assert_eq!(
            strip_ansi("\u{1b}]8;;file:///a\u{1b}\\a.ekonte\u{1b}]8;;\u{1b}\\"),
            "a.ekonte"
        );
    }
}
