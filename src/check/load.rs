//! Reading the storyboard, its includes and the stdlib prelude into one list
//! of items, in the order they apply.

use crate::diag::{Diagnostic, Diagnostics};
use crate::limits::{MAX_INCLUDES, MAX_INCLUDE_DEPTH};
use crate::prelude as stdlib;
use crate::source::{FileId, SourceMap, Span};
use crate::syntax::ast::{self, Item};
use crate::syntax::{parse, prelex};
use std::path::{Path, PathBuf};

/// Where the compiler reads files from (the disk, or memory in tests).
pub trait Files {
    /// The bytes of a file.
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>>;
    /// Whether a file or folder exists.
    fn exists(&self, path: &Path) -> bool;
    /// A path that identifies the file whatever way it was named.
    fn identity(&self, path: &Path) -> PathBuf;
}

/// Files on the disk.
pub struct Disk;

impl Files for Disk {
    /// Only a regular file is read (a FIFO, a device or a folder is an
    /// error, nothing blocks), and at most one byte past the limit: enough
    /// to refuse a huge file.
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        // Only a regular file: a FIFO would block, a device never end.
        // At most one byte past the limit: enough to refuse a huge file.
        crate::disk::read_regular(path, crate::limits::MAX_FILE_BYTES)
    }
    /// Whether there is an entry at `path`, even a dangling or looping
    /// symbolic link, which reading then reports by name.
    fn exists(&self, path: &Path) -> bool {
        std::fs::symlink_metadata(path).is_ok()
    }
    fn identity(&self, path: &Path) -> PathBuf {
        std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
    }
}

/// An item with the file it came from.
#[derive(Debug, Clone)]
pub struct SourcedItem {
    pub file: FileId,
    pub item: Item,
    /// Whether it comes from the stdlib prelude.
    pub stdlib: bool,
}

/// Everything read for one compilation.
pub struct Loaded {
    pub items: Vec<SourcedItem>,
    /// The main file.
    pub main: FileId,
    /// Files read from disk or tried (missing includes), in reading order.
    pub inputs: Vec<PathBuf>,
}

/// Reads the stdlib prelude, then `main_text` (the file at `main_path`) and
/// everything it includes.
pub fn load(
    files: &dyn Files,
    map: &mut SourceMap,
    main_path: &Path,
    main_bytes: &[u8],
    diags: &mut Diagnostics,
) -> Loaded {
    let mut items = Vec::new();
    // A fresh map gives the stdlib's files the ids they were parsed with.
    let fresh = map.files().next().is_none();
    for (i, (name, text)) in stdlib::FILES.iter().enumerate() {
        let id = map.add(stdlib::display_path(name), text.to_string());
        if fresh {
            let (parsed, errs) = &parsed_stdlib()[i];
            diags.extend(errs.iter().cloned());
            items.extend(parsed.iter().map(|item| SourcedItem {
                file: id,
                item: item.clone(),
                stdlib: true,
            }));
            continue;
        }
        let (file, errs) = parse(id, text);
        diags.extend(errs);
        items.extend(file.items.entries.into_iter().map(|e| SourcedItem {
            file: id,
            item: e.value,
            stdlib: true,
        }));
    }
    let mut loader = Loader {
        files,
        map,
        diags,
        stack: Vec::new(),
        count: 0,
        inputs: vec![main_path.to_path_buf()],
    };
    let main = loader.file(main_path, main_bytes, &mut items);
    Loaded {
        items,
        main,
        inputs: loader.inputs,
    }
}

/// The stdlib prelude's files parsed once per process, each as the `i`th
/// file of a map (`FileId(i)`): every check reads them first into a fresh
/// map, where they get those ids, so their items and spans are the same.
/// Parsing them took most of the time of checking a small storyboard (the
/// fuzzing driver's and the language server's case).
fn parsed_stdlib() -> &'static [(Vec<Item>, Diagnostics)] {
    static PARSED: std::sync::OnceLock<Vec<(Vec<Item>, Diagnostics)>> = std::sync::OnceLock::new();
    PARSED.get_or_init(|| {
        stdlib::FILES
            .iter()
            .enumerate()
            .map(|(i, (_, text))| {
                let (file, errs) = parse(FileId(i as u32), text);
                let items = file.items.entries.into_iter().map(|e| e.value).collect();
                (items, errs)
            })
            .collect()
    })
}

struct Loader<'a> {
    files: &'a dyn Files,
    map: &'a mut SourceMap,
    diags: &'a mut Diagnostics,
    /// Identities of the files being read, outermost first, with the span of
    /// the include that led to each.
    stack: Vec<(PathBuf, Option<Span>)>,
    count: usize,
    inputs: Vec<PathBuf>,
}

impl Loader<'_> {
    fn file(&mut self, path: &Path, bytes: &[u8], out: &mut Vec<SourcedItem>) -> FileId {
        let text = match prelex::decode(FileId(self.map.files().count() as u32), bytes) {
            Ok(text) => text,
            Err((text, d)) => {
                let id = self.map.add(path, text);
                self.diags.push(d);
                return id;
            }
        };
        let id = self.map.add(path, text);
        let text = self.map.get(id).text.clone();
        let (file, errs) = parse(id, &text);
        self.diags.extend(errs);
        self.stack.push((self.files.identity(path), None));
        for entry in file.items.entries {
            match entry.value {
                Item::Include(ref s) => self.include(path, s, out),
                item => out.push(SourcedItem {
                    file: id,
                    item,
                    stdlib: false,
                }),
            }
        }
        self.stack.pop();
        id
    }

    fn include(&mut self, from: &Path, s: &ast::Str, out: &mut Vec<SourcedItem>) {
        let target = resolve(from, &s.value);
        let identity = self.files.identity(&target);
        if let Some(pos) = self.stack.iter().position(|(p, _)| *p == identity) {
            let chain: Vec<String> = self.stack[pos..]
                .iter()
                .map(|(p, _)| {
                    p.file_name()
                        .map_or(String::new(), |n| n.to_string_lossy().into_owned())
                })
                .chain(std::iter::once(
                    identity
                        .file_name()
                        .map_or(String::new(), |n| n.to_string_lossy().into_owned()),
                ))
                .collect();
            self.diags.push(
                Diagnostic::error("E0102", "include cycle")
                    .at(s.span, format!("`{}` is already being read", s.value))
                    .with_help(format!(
                        "the files include each other: {}; move what they share into a third file",
                        chain.join(" → ")
                    )),
            );
            return;
        }
        if self.stack.len() > MAX_INCLUDE_DEPTH || self.count >= MAX_INCLUDES {
            self.diags.push(
                Diagnostic::error("E0103", "too many includes")
                    .at(s.span, "this include goes past the limit")
                    .with_help(format!(
                        "a storyboard may include at most {MAX_INCLUDES} files, nested at most {MAX_INCLUDE_DEPTH} deep"
                    )),
            );
            return;
        }
        self.count += 1;
        if target.extension().is_none_or(|e| e != "ekonte") {
            self.diags.push(
                Diagnostic::error("E0107", "an include must name an `.ekonte` file")
                    .at(s.span, "not a storyboard file")
                    .with_help("SVG drawings are referenced with `NAME sketch \"file.svg#id\"` inside a panel"),
            );
            return;
        }
        // Listed before reading, so that a missing include is watched for.
        if !self.inputs.contains(&target) {
            self.inputs.push(target.clone());
        }
        match self.files.read(&target) {
            Ok(bytes) => {
                self.stack.last_mut().expect("inside a file").1 = Some(s.span);
                self.file(&target, &bytes, out);
            }
            Err(e) => self.diags.push(
                Diagnostic::error(
                    "E0101",
                    format!("cannot read `{}`: {}", target.display(), io_reason(&e)),
                )
                .at(s.span, "included here")
                .with_help("paths are relative to the folder of the file that includes them"),
            ),
        }
    }
}

/// Reads the SVG files the panels' sketches refer to into `map`, so the
/// checker can read them and their diagnostics can show them. A file that
/// cannot be read is reported here (E0701) and left out of the map;
/// references to missing or non-SVG files are left for the checker.
pub fn sketches(
    files: &dyn Files,
    map: &mut SourceMap,
    items: &[SourcedItem],
    diags: &mut Diagnostics,
) {
    let refs = items
        .iter()
        .filter(|it| !it.stdlib)
        .flat_map(|it| match &it.item {
            Item::Panel(p) => p
                .body
                .entries
                .iter()
                .filter_map(|e| match &e.value {
                    ast::PanelStmt::Sketch { path, .. } => Some((it.file, path)),
                    _ => None,
                })
                .collect(),
            _ => Vec::new(),
        });
    let mut tried = std::collections::HashSet::new();
    for (file, s) in refs {
        let (written, _) = crate::sketch::split_reference(&s.value);
        let path = resolve(&map.get(file).path, written);
        let is_svg = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
        if !is_svg || !files.exists(&path) || !tried.insert(path.clone()) {
            continue;
        }
        let limit = crate::sketch::MAX_SVG_BYTES;
        let problem = match files.read(&path) {
            Ok(bytes) if bytes.len() > limit => format!("it is larger than {} MiB", limit >> 20),
            Ok(bytes) => match String::from_utf8(bytes) {
                Ok(text) => {
                    map.add(&path, text);
                    continue;
                }
                Err(_) => "it is not UTF-8 text".to_string(),
            },
            Err(e) => io_reason(&e),
        };
        diags.push(
            Diagnostic::error(
                "E0701",
                format!("cannot read sketch `{written}`: {problem}"),
            )
            .at(s.span, "sketch used here")
            .with_help(format!(
                "a sketch is an SVG file saved as UTF-8, at most {} MiB",
                limit >> 20
            )),
        );
    }
}

/// A path written in `from` resolved against `from`'s folder.
pub fn resolve(from: &Path, written: &str) -> PathBuf {
    let base = from.parent().unwrap_or(Path::new(""));
    let mut out = base.to_path_buf();
    for part in Path::new(written).components() {
        use std::path::Component;
        match part {
            Component::ParentDir if out.file_name().is_some() && !out.ends_with("..") => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    // `library "."` in a file named without a folder (`scene.ekonte`) is the
    // current folder, not the empty path (which names nothing).
    if out.as_os_str().is_empty() {
        out.push(".");
    }
    out
}

/// A short reason for an I/O error, without the OS error number.
pub fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        _ => {
            let s = e.to_string();
            s.split(" (os error").next().unwrap_or(&s).to_string()
        }
    }
}
