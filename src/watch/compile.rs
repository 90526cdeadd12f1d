//! The compile step behind the watcher: a storyboard path in, the files it
//! read and the bytes of every output out.

use crate::check::check_file;
use crate::diag;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A successful compilation.
#[derive(Debug, Clone, PartialEq)]
pub struct Compiled {
    /// Every file the compilation read. A directory here counts as one of
    /// the `folders`, so a compiler may list a motion library with its files.
    pub inputs: Vec<PathBuf>,
    /// Folders whose clips are inputs (a motion library): the `.bvh` files
    /// and the `labels.txt` directly in them, as the library reads them.
    pub folders: Vec<PathBuf>,
    /// The files to write and their bytes.
    pub outputs: Vec<(PathBuf, Vec<u8>)>,
    /// Warnings, rendered for the terminal (empty when there are none).
    pub warnings: String,
    /// Whether the storyboard has no panel (nothing to animate): often an
    /// editor's save caught between truncating and writing the file.
    pub empty: bool,
    /// The checked Board and its animation, when the compiler synthesised
    /// one (for the preview, which then need not compile again).
    pub animated: Option<Arc<Animated>>,
}

pub use crate::pipeline::Animated;

/// A failed compilation.
#[derive(Debug, Clone, PartialEq)]
pub struct Failed {
    /// The files read before the compilation failed, and those it looked
    /// for and did not find (watched for their creation). A directory here
    /// is a folder of clips, as in [`Compiled::inputs`]: a compilation that
    /// fails in the motion library lists the library folder here.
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

impl<C: Compiler + ?Sized> Compiler for Box<C> {
    fn compile(&mut self, main: &Path) -> Result<Compiled, Failed> {
        (**self).compile(main)
    }
}

/// A checked storyboard with what the watcher needs to know about it.
struct Checked {
    board: crate::board::Board,
    sources: crate::source::SourceMap,
    inputs: Vec<PathBuf>,
    folders: Vec<PathBuf>,
    warnings: String,
}

/// Checks `main`, rendering diagnostics for the terminal.
fn check(main: &Path, color: bool, width: usize) -> Result<Checked, Failed> {
    let checked = check_file(main);
    let rendered = diag::render(&checked.sources, checked.diagnostics(), color, width);
    match checked.result {
        Ok(board) => {
            let folders = match &board.value.library {
                crate::board::LibraryRef::Folder { path, .. } => vec![path.clone()],
                crate::board::LibraryRef::Stdlib => Vec::new(),
            };
            Ok(Checked {
                inputs: board.value.inputs.clone(),
                board: board.value,
                sources: checked.sources,
                folders,
                warnings: rendered,
            })
        }
        Err(_) => Err(Failed {
            // What was read and what was looked for: missing files included.
            inputs: checked.inputs,
            diagnostics: rendered,
        }),
    }
}

/// Compiles a storyboard to its Board JSON, like `ekonte build --emit board`.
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
        let c = check(main, self.color, self.width)?;
        let mut json = serde_json::to_string_pretty(&c.board).unwrap_or_default();
        json.push('\n');
        Ok(Compiled {
            empty: c.board.panels.is_empty(),
            inputs: c.inputs,
            folders: c.folders,
            outputs: vec![(self.output.clone(), json.into_bytes())],
            warnings: c.warnings,
            animated: None,
        })
    }
}

/// Compiles a storyboard to its animation outputs, like `ekonte build`:
/// glTF (`.glb` or `.gltf` + `.bin`), and optionally BVH and WebVTT.
///
/// The pipeline keeps the motion library and its fitted feature space in
/// memory between rebuilds.
#[derive(Debug, Clone)]
pub struct AnimationCompiler {
    /// The stages after the checker, with what they keep.
    pub pipeline: crate::pipeline::Pipeline,
    /// Which files to produce.
    pub request: crate::emit::Request,
    /// Whether diagnostics are rendered with colours.
    pub color: bool,
    /// The width diagnostics are wrapped to.
    pub width: usize,
}

impl Compiler for AnimationCompiler {
    fn compile(&mut self, main: &Path) -> Result<Compiled, Failed> {
        let mut c = check(main, self.color, self.width)?;
        let anim = self
            .pipeline
            .compile(&c.board, &mut c.sources)
            .map_err(|d| Failed {
                // The library folder too: a broken clip's fix must rebuild.
                inputs: [c.inputs.clone(), c.folders.clone()].concat(),
                diagnostics: diag::render(&c.sources, &d, self.color, self.width),
            })?;
        c.warnings.push_str(&diag::render(
            &c.sources,
            &anim.warnings,
            self.color,
            self.width,
        ));
        let anim = anim.value;
        let files = crate::emit::outputs(&anim.board, &anim.animation, &self.request).map_err(
            |message| Failed {
                inputs: c.inputs.clone(),
                diagnostics: format!("error: {message}\n"),
            },
        )?;
        Ok(Compiled {
            empty: anim.board.panels.is_empty(),
            // The library's folder and clips (a directory stands for its clips).
            inputs: [c.inputs, self.pipeline.inputs()].concat(),
            folders: c.folders,
            outputs: files.into_iter().map(|f| (f.path, f.bytes)).collect(),
            warnings: c.warnings,
            animated: Some(Arc::new(anim)),
        })
    }
}
