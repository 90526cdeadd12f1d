//! The checker: from syntax trees to the typed [`Board`].
//!
//! It resolves names (characters, limbs, poses, styles, cameras, includes),
//! checks units and ranges, places panels on the timeline and bounds every
//! size. Errors and warnings are collected, never printed; the result is the
//! Board with its warnings, or every diagnostic found.

mod camera;
mod camera_line;
pub use camera_line::STAGED_ANGLES;
mod camera_move;
mod canvas;
mod cast;
mod defs;
pub mod library;
mod load;
mod panel;
mod skeleton;
mod style;
mod units;

pub use load::{io_reason, resolve, Disk, Files};
pub use panel::FACINGS;
pub use units::{convert as convert_quantity, Dim};

use crate::board::{Board, LibraryRef};
pub(crate) use crate::diag::quoted_list;
use crate::diag::{did_you_mean, has_errors, Diagnostic, Diagnostics, Warned};
use crate::limits::MAX_DIAGNOSTICS;
use crate::skeleton::Skeleton;
use crate::source::{FileId, SourceMap, Span};
use crate::syntax::ast::Item;
use load::SourcedItem;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The outcome of checking a storyboard: the files read (to render
/// diagnostics) and the Board with warnings, or the diagnostics.
pub struct Checked {
    pub sources: SourceMap,
    /// Every path the check read or tried to read, also when it failed: the
    /// storyboard, its includes, the sketches, and a library folder that was
    /// not found. Missing files are listed too, so that `ekonte watch`
    /// notices when they are created. Equal to the Board's `inputs` on
    /// success (where nothing is missing).
    pub inputs: Vec<PathBuf>,
    pub result: Result<Warned<Board>, Diagnostics>,
}

impl Checked {
    /// Every diagnostic, errors and warnings.
    pub fn diagnostics(&self) -> &[Diagnostic] {
        match &self.result {
            Ok(w) => &w.warnings,
            Err(d) => d,
        }
    }
}

/// Checks the storyboard at `path` on the disk.
pub fn check_file(path: &Path) -> Checked {
    let mut sources = SourceMap::new();
    match Disk.read(path) {
        Ok(bytes) => check_bytes(&Disk, path, &bytes),
        Err(e) => {
            let d = Diagnostic::error(
                "E0101",
                format!("cannot read `{}`: {}", path.display(), load::io_reason(&e)),
            );
            sources.add(path, String::new());
            Checked {
                sources,
                inputs: vec![path.to_path_buf()],
                result: Err(vec![d]),
            }
        }
    }
}

/// Checks a storyboard given as text, as if it were the file at `path`
/// (includes and sketches are looked up on the disk).
pub fn check_text(path: &Path, text: &str) -> Checked {
    check_bytes(&Disk, path, text.as_bytes())
}

/// Drops the syntax tree of a large storyboard (the size at which it is
/// parsed in parts) on a thread of its own: freeing 10,000 panels' tree is
/// work the caller need not wait for. Inline for a small one, or when no
/// thread can be started (`spawn` then drops it).
fn drop_aside<T: Send + 'static>(value: T, bytes: usize) {
    if bytes < crate::syntax::split::MIN_PARALLEL_BYTES {
        drop(value);
    } else {
        let _ = std::thread::Builder::new()
            .name("drop".into())
            .spawn(move || drop(value));
    }
}

/// Checks a storyboard whose bytes are given, reading other files from `files`.
pub fn check_bytes(files: &dyn Files, path: &Path, bytes: &[u8]) -> Checked {
    let mut sources = SourceMap::new();
    let mut diags = Vec::new();
    let loaded = load::load(files, &mut sources, path, bytes, &mut diags);
    let syntax_failed = has_errors(&diags);
    load::sketches(files, &mut sources, &loaded.items, &mut diags);
    let mut checker = Checker::new(files, &sources, diags);
    checker.inputs = loaded.inputs;
    let board = checker.run(&loaded.items, loaded.main, syntax_failed);
    let inputs = match &board {
        Some(b) => b.inputs.clone(),
        None => std::mem::take(&mut checker.inputs),
    };
    let mut diags = checker.diags;
    // Only for an otherwise clean storyboard: a too-long one already has
    // E0407, and E0801 would repeat it.
    if let Some(Err(d)) = board
        .as_ref()
        .filter(|_| !has_errors(&diags))
        .map(Board::check_size)
    {
        diags.push(d);
    }
    crate::diag::limit(&mut diags, MAX_DIAGNOSTICS);
    drop_aside(loaded.items, bytes.len());
    let result = match board {
        Some(board) if !has_errors(&diags) => Ok(Warned {
            value: board,
            warnings: diags,
        }),
        _ => Err(diags),
    };
    Checked {
        sources,
        inputs,
        result,
    }
}

/// A skeleton of the stdlib, checked (used by [`crate::stdlib::humanoid`]).
pub fn stdlib_skeleton(name: &str) -> Option<Skeleton> {
    let mut sources = SourceMap::new();
    let mut diags = Vec::new();
    let loaded = load::load(
        &Disk,
        &mut sources,
        Path::new("<stdlib-probe>.ekonte"),
        b"",
        &mut diags,
    );
    let mut checker = Checker::new(&Disk, &sources, diags);
    checker.definitions(&loaded.items);
    checker.skeletons.remove(name).map(|(s, _)| s)
}

/// The words that cannot name a character, style or pose.
pub const KEYWORDS: &[&str] = &[
    "title",
    "fps",
    "canvas",
    "library",
    "include",
    "cast",
    "panel",
    "pose",
    "style",
    "camera",
    "shot",
    "angle",
    "skeleton",
    "retarget",
    "direction",
    "say",
    "at",
    "facing",
    "toward",
    "draws",
    "sketch",
    "on",
    "for",
    "to",
    "use",
    "ic",
];

/// The checker's state while it walks the items.
pub(crate) struct Checker<'a> {
    pub(crate) files: &'a dyn Files,
    pub(crate) sources: &'a SourceMap,
    pub(crate) diags: Diagnostics,
    pub(crate) fps: f64,
    /// The file's `canvas` (width, height in pixels), if it sets one.
    pub(crate) canvas: Option<[f64; 2]>,
    pub(crate) skeletons: HashMap<String, (Skeleton, Span)>,
    pub(crate) shots: HashMap<String, defs::Shot>,
    pub(crate) angles: HashMap<String, defs::Angle>,
    pub(crate) cameras: HashMap<String, defs::NamedCamera>,
    pub(crate) poses: HashMap<String, defs::Pose>,
    pub(crate) styles: HashMap<String, defs::Style>,
    pub(crate) cast: Vec<crate::board::Character>,
    pub(crate) cast_index: HashMap<String, usize>,
    pub(crate) used: Vec<bool>,
    /// Cast members whose declaration had errors: mentioning them is not
    /// reported again.
    pub(crate) broken: std::collections::HashSet<String>,
    pub(crate) inputs: Vec<PathBuf>,
    /// The text after the indentation of each line the parser could not
    /// read (syntax errors, `E00xx`), gathered once: asking the diagnostics
    /// for every unknown name made a flood of them quadratic.
    unreadable_lines: Vec<&'a str>,
    /// The start cameras composed so far, by their framing and subjects
    /// ([`camera::standing_key`]): panels that repeat a setup (most do, in
    /// a long board) compose it once.
    pub(crate) standing_cameras: HashMap<String, ([f64; 3], [f64; 3])>,
}

impl<'a> Checker<'a> {
    fn new(files: &'a dyn Files, sources: &'a SourceMap, diags: Diagnostics) -> Checker<'a> {
        let unreadable_lines = diags
            .iter()
            .filter(|d| d.is_error() && d.code.starts_with("E00"))
            .filter_map(Diagnostic::span)
            .map(|s| {
                let text = sources.get(s.file).text.as_str();
                let at = (s.start as usize).min(text.len());
                let at = (0..=at)
                    .rev()
                    .find(|&i| text.is_char_boundary(i))
                    .unwrap_or(0);
                let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
                text[line_start..].trim_start()
            })
            .collect();
        Checker {
            unreadable_lines,
            files,
            sources,
            diags,
            fps: 30.0,
            canvas: None,
            skeletons: HashMap::new(),
            shots: HashMap::new(),
            angles: HashMap::new(),
            cameras: HashMap::new(),
            poses: HashMap::new(),
            styles: HashMap::new(),
            cast: Vec::new(),
            cast_index: HashMap::new(),
            used: Vec::new(),
            broken: Default::default(),
            inputs: Vec::new(),
            standing_cameras: HashMap::new(),
        }
    }

    pub(crate) fn error(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    /// Converts a quantity, reporting a wrong unit.
    pub(crate) fn quantity(&mut self, q: &crate::syntax::ast::Quantity, dim: Dim) -> Option<f64> {
        // A literal too large for a float was reported by the parser (E0008).
        if !q.value.is_finite() {
            return None;
        }
        match units::convert(q, dim, self.fps) {
            Ok(v) => Some(v),
            Err(d) => {
                self.error(d);
                None
            }
        }
    }

    /// Converts a tuple of `arity` quantities, reporting every problem.
    pub(crate) fn tuple(
        &mut self,
        t: &crate::syntax::ast::Tuple,
        arity: usize,
        what: &str,
        dim: Dim,
    ) -> Option<Vec<f64>> {
        if t.items.iter().any(|q| !q.value.is_finite()) {
            return None;
        }
        match units::convert_tuple(t, arity, what, dim, self.fps) {
            Ok(v) => Some(v),
            Err(ds) => {
                self.diags.extend(ds);
                None
            }
        }
    }

    /// The folder a file's relative paths are resolved against.
    pub(crate) fn path_of(&self, file: FileId) -> &Path {
        &self.sources.get(file).path
    }

    fn run(&mut self, items: &[SourcedItem], main: FileId, syntax_failed: bool) -> Option<Board> {
        let settings = self.settings(items, main);
        self.definitions(items);
        self.cast_members(items);
        let (panels, duration, frames) = self.panels(items);
        // No unused-character warnings next to errors: the only mention of
        // a character may be on a line that could not be read, or in a panel
        // the errors kept from being checked.
        if !has_errors(&self.diags) {
            self.unused_characters();
            self.line_crossings(&panels);
            if panels.is_empty() {
                self.diags.push(
                    Diagnostic::warning("W0103", "the storyboard has no panel")
                        .at(Span::new(main, 0, 0), "nothing here to animate")
                        .with_help("add a `panel \"NAME\" DURATION { … }`; an empty file is often a save caught half-way"),
                );
            }
        }
        if syntax_failed {
            return None;
        }
        Some(Board {
            title: settings.title,
            fps: self.fps as u32,
            library: settings.library,
            cast: std::mem::take(&mut self.cast),
            panels,
            duration,
            frames,
            inputs: std::mem::take(&mut self.inputs),
        })
    }

    /// `title`, `fps`, `canvas` and `library`, each at most once.
    fn settings(&mut self, items: &[SourcedItem], main: FileId) -> Settings {
        let mut title = None;
        let mut library = LibraryRef::Stdlib;
        let mut seen: HashMap<&'static str, Span> = HashMap::new();
        let _ = main;
        for it in items.iter().filter(|i| !i.stdlib) {
            let (key, span) = match &it.item {
                Item::Title(s) => ("title", s.span),
                Item::Fps(q) => ("fps", q.span),
                Item::Canvas(c) => ("canvas", c.span),
                Item::Library(s) => ("library", s.span),
                _ => continue,
            };
            if let Some(first) = seen.get(key) {
                self.error(
                    Diagnostic::error("E0413", format!("`{key}` is set twice"))
                        .at(span, "set again here")
                        .at(*first, "first set here")
                        .with_help(format!("keep one `{key}` line")),
                );
                continue;
            }
            seen.insert(key, span);
            match &it.item {
                Item::Title(s) => title = Some(s.value.clone()),
                Item::Fps(q) => {
                    if let Some(v) = self.quantity(q, Dim::Number) {
                        if !(1.0..=240.0).contains(&v) || v.fract() != 0.0 {
                            self.error(
                                Diagnostic::error("E0401", format!("fps {} is out of range", q.raw))
                                    .at(q.span, "frames per second")
                                    .with_help("fps is a whole number from 1 to 240; 24, 25, 30 and 60 are usual"),
                            );
                        } else {
                            self.fps = v;
                        }
                    }
                }
                Item::Canvas(c) => self.canvas = self.canvas(c),
                Item::Library(s) => {
                    let path = load::resolve(self.path_of(it.file), &s.value);
                    if !self.files.exists(&path) {
                        // Watched for its creation; only on failure, as a
                        // library found is a folder input, not a file.
                        self.inputs.push(path);
                        self.error(
                            Diagnostic::error("E0106", format!("motion library `{}` not found", s.value))
                                .at(s.span, "no such folder")
                                .with_help("`library` names a folder of .bvh clips, relative to this file; leave it out to use the stdlib motions"),
                        );
                    } else {
                        library = LibraryRef::Folder { path, span: s.span };
                    }
                }
                _ => {}
            }
        }
        Settings { title, library }
    }

    /// Warns about cast members no panel mentions.
    fn unused_characters(&mut self) {
        for (i, c) in self.cast.iter().enumerate() {
            if !self.used[i] {
                self.diags.push(
                    Diagnostic::warning("W0101", format!("character `{}` never appears", c.name))
                        .at(c.span, "declared here but not used in any panel")
                        .with_help("remove it from the cast, or give it something to do"),
                );
            }
        }
    }

    /// Looks a character up by name, marking it used.
    pub(crate) fn character(&mut self, name: &crate::syntax::ast::Ident) -> Option<usize> {
        if let Some(&i) = self.cast_index.get(&name.name) {
            self.used[i] = true;
            return Some(i);
        }
        if self.broken.contains(&name.name) || self.on_unreadable_line(&name.name) {
            return None;
        }
        let names: Vec<&str> = self.cast.iter().map(|c| c.name.as_str()).collect();
        let mut d = Diagnostic::error("E0201", format!("unknown character `{}`", name.name))
            .at(name.span, "not in the cast");
        if let Some(s) = did_you_mean(&name.name, names.iter().copied()) {
            d = d.with_help(format!("did you mean `{s}`?"));
        } else if let Some(k) = did_you_mean(
            &name.name,
            ["camera", "canvas", "direction", "say", "style"],
        ) {
            d = d.with_help(format!("did you mean the statement `{k}`?"));
        } else if names.is_empty() {
            d = d
                .with_help("declare characters in a `cast { NAME: humanoid(height: 1.7m) }` block");
        } else {
            d = d.with_help(format!("the cast is {}", quoted_list(&names)));
        }
        self.error(d);
        None
    }
}

impl Checker<'_> {
    /// Whether a line that could not be read starts with `name`, like a cast
    /// entry with a syntax error: unknown-name errors would be cascades.
    fn on_unreadable_line(&self, name: &str) -> bool {
        self.unreadable_lines.iter().any(|line| {
            line.strip_prefix(name).is_some_and(|rest| {
                !rest.starts_with(|c: char| {
                    c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.')
                })
            })
        })
    }
}

struct Settings {
    title: Option<String>,
    library: LibraryRef,
}
