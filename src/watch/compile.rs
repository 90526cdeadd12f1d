//! The compile step behind the watcher: a storyboard path in, the files it
//! read and the bytes of every output out.

use crate::check::check_file;
use crate::diag;
use std::path::{Path, PathBuf};

/// A successful compilation.
#[derive(Debug, Clone, PartialEq)]
pub struct Compiled {
    /// Every file the compilation read.
    pub inputs: Vec<PathBuf>,
    /// Folders whose whole content is an input (a motion library).
    pub folders: Vec<PathBuf>,
    /// The files to write and their bytes.
    pub outputs: Vec<(PathBuf, Vec<u8>)>,
    /// Warnings, rendered for the terminal (empty when there are none).
    pub warnings: String,
}

/// A failed compilation.
#[derive(Debug, Clone, PartialEq)]
pub struct Failed {
    /// The files read before the compilation failed.
    pub inputs: Vec<PathBuf>,
    /// Every diagnostic, rendered for the terminal.
    pub diagnostics: String,
}

/// Turns a storyboard into output bytes. Implementations may keep state
/// between calls (caches), which is why `compile` takes `&mut self`.
pub trait Compiler {
    /// Compiles the storyboard at `main`, writing nothing.
    fn compile(&mut self, main: &Path) -> Result<Compiled, Failed>;
}

/// Compiles a storyboard to its Board JSON, like `ekonte build --emit board`.
///
/// This is where the fitted feature space of the motion library will be
/// cached between rebuilds once the animation back end lands.
#[derive(Debug, Clone)]
pub struct BoardCompiler {
    /// Where the Board JSON goes.
    pub output: PathBuf,
    /// Whether diagnostics are rendered with colours.
    pub color: bool,
    /// The width diagnostics are wrapped to.
    pub width: usize,
}

impl Compiler for BoardCompiler {
    fn compile(&mut self, main: &Path) -> Result<Compiled, Failed> {
        let checked = check_file(main);
        let rendered = diag::render(
            &checked.sources,
            checked.diagnostics(),
            self.color,
            self.width,
        );
        match checked.result {
            Ok(board) => {
                let mut json = serde_json::to_string_pretty(&board.value).unwrap_or_default();
                json.push('\n');
                let folders = match &board.value.library {
                    crate::board::LibraryRef::Folder { path, .. } => vec![path.clone()],
                    crate::board::LibraryRef::Stdlib => Vec::new(),
                };
                Ok(Compiled {
                    inputs: board.value.inputs.clone(),
                    folders,
                    outputs: vec![(self.output.clone(), json.into_bytes())],
                    warnings: rendered,
                })
            }
            Err(_) => Err(Failed {
                // The stdlib is compiled in; every other source was read from disk.
                inputs: checked
                    .sources
                    .files()
                    .map(|(_, f)| f.path.clone())
                    .filter(|p| !p.starts_with("<stdlib>"))
                    .collect(),
                diagnostics: rendered,
            }),
        }
    }
}
