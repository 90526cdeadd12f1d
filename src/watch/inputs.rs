//! The set of paths a rebuild depends on, and the directories to watch for it.
//!
//! Directories are watched rather than the files in them: a watch on a file
//! follows its inode and is lost when an editor saves by renaming a temporary
//! file over it, or deletes and recreates it, while a watch on the parent
//! directory sees all of these and keeps working for the new file. When a
//! parent directory is missing, its nearest existing ancestor is watched, so
//! that the directory's return is seen. A file that does not exist yet (an
//! include not written yet) is watched the same way, so its creation is seen.
//!
//! An input that is a symbolic link is watched under both names: the link
//! (replaced, or pointed elsewhere) and the file it resolves to (edited in
//! place, in whatever folder it lives).
//!
//! An input folder (a motion library) stands for the clips directly in it:
//! its `.bvh` files and its `labels.txt`, not its subfolders nor anything
//! else there (an on-disk cache written during a build must not trigger the
//! next build). A compiler reports a folder in [`crate::watch::Compiled`]'s
//! `folders`, or simply among its `inputs`: an input that is a directory when
//! the set is made counts as a folder.

use notify_debouncer_full::notify::RecursiveMode;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The name of the labels sidecar of a motion library folder.
const LABELS: &str = "labels.txt";

/// The inputs of the last compilation, in the form file events name them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WatchSet {
    files: BTreeSet<PathBuf>,
    folders: BTreeSet<PathBuf>,
    outputs: BTreeSet<PathBuf>,
}

impl WatchSet {
    /// The set for these input files (directories among them count as
    /// folders), input folders and output files.
    pub fn new<'a>(
        files: impl IntoIterator<Item = &'a PathBuf>,
        folders: impl IntoIterator<Item = &'a PathBuf>,
        outputs: impl IntoIterator<Item = &'a PathBuf>,
    ) -> WatchSet {
        let mut set = WatchSet {
            files: BTreeSet::new(),
            folders: folders.into_iter().map(|p| normalize(p)).collect(),
            outputs: outputs.into_iter().map(|p| normalize(p)).collect(),
        };
        set.add_files(files);
        set
    }

    /// Adds input files (those a failed compilation read or looked for) to
    /// the set; those that are directories are added as folders.
    pub fn add_files<'a>(&mut self, files: impl IntoIterator<Item = &'a PathBuf>) {
        for path in files {
            if path.is_dir() {
                self.folders.insert(normalize(path));
            } else {
                self.files.insert(normalize(path));
                // A symbolic link is read through: an edit of its target
                // (in another folder, maybe) changes the input too.
                let is_link = std::fs::symlink_metadata(path).is_ok_and(|m| m.is_symlink());
                if let Some(target) = is_link.then(|| path.canonicalize().ok()).flatten() {
                    self.files.insert(target);
                }
            }
        }
    }

    /// Whether a change at `path` calls for a rebuild: an input, a clip or
    /// the labels of an input folder, or a directory on the way to an input
    /// (created, removed or renamed). Writes to the outputs never do, even
    /// when an output is also named as an input.
    pub fn is_input(&self, path: &Path) -> bool {
        if self.outputs.contains(path) {
            return false;
        }
        self.files.contains(path)
            || (path.parent().is_some_and(|dir| self.folders.contains(dir)) && is_clip(path))
            || self
                .files
                .iter()
                .chain(&self.folders)
                .any(|input| input.starts_with(path))
    }

    /// The directories to watch, all non-recursively: the parent of every
    /// input file and folder (or its nearest existing ancestor), and every
    /// existing input folder.
    pub fn directories(&self) -> BTreeMap<PathBuf, RecursiveMode> {
        let mut dirs = BTreeMap::new();
        for path in self.files.iter().chain(&self.folders) {
            if let Some(dir) = path.ancestors().skip(1).find(|d| d.is_dir()) {
                dirs.insert(dir.to_path_buf(), RecursiveMode::NonRecursive);
            }
        }
        for folder in self.folders.iter().filter(|f| f.is_dir()) {
            dirs.insert(folder.clone(), RecursiveMode::NonRecursive);
        }
        dirs
    }
}

/// Whether a file in a library folder is read by the library: a `.bvh` clip
/// (any case, as the library reads them) or the labels sidecar.
fn is_clip(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("bvh"))
        || path.file_name().is_some_and(|n| n == LABELS)
}

/// The absolute path under which file events report `path`: its nearest
/// existing ancestor resolved (symbolic links, `..`) and the rest appended,
/// so that a file that does not exist (yet), even in a folder that does not
/// exist, still has a stable name.
pub fn normalize(path: &Path) -> PathBuf {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut rest = Vec::new();
    let mut base = absolute.as_path();
    loop {
        if rest.is_empty() {
            // The path itself is kept as named (it may be a symbolic link).
        } else if let Ok(resolved) = base.canonicalize() {
            return rest.iter().rev().fold(resolved, |p, name| p.join(name));
        }
        match (base.parent(), base.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                base = parent;
            }
            _ => return lexical(&absolute),
        }
    }
}

/// `path` with `.` and `..` resolved by text alone (for a path no part of
/// which exists).
fn lexical(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for part in path.components() {
        match part {
            std::path::Component::ParentDir => {
                out.pop();
            }
            std::path::Component::CurDir => {}
            other => out.push(other),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(files: &[&str], folders: &[&str], outputs: &[&str]) -> WatchSet {
        let p = |v: &[&str]| v.iter().map(PathBuf::from).collect::<Vec<_>>();
        WatchSet::new(&p(files), &p(folders), &p(outputs))
    }

    #[test]
    fn files_and_the_clips_of_folders_are_inputs_outputs_are_not() {
        let s = set(&["a/x.ekonte"], &["lib"], &["a/x.ekonte", "out.json"]);
        assert!(!s.is_input(&normalize(Path::new("a/x.ekonte"))));
        let s = set(&["a/x.ekonte"], &["lib"], &["out.json"]);
        assert!(s.is_input(&normalize(Path::new("a/x.ekonte"))));
        assert!(s.is_input(&normalize(Path::new("lib/walk.bvh"))));
        assert!(s.is_input(&normalize(Path::new("lib/RUN.BVH"))));
        assert!(s.is_input(&normalize(Path::new("lib/labels.txt"))));
        assert!(s.is_input(&normalize(Path::new("lib"))));
        // Not read by the library: subfolders, other files (a cache).
        assert!(!s.is_input(&normalize(Path::new("lib/walk/1.bvh"))));
        assert!(!s.is_input(&normalize(Path::new("lib/cache.json"))));
        assert!(!s.is_input(&normalize(Path::new("a/y.ekonte"))));
        assert!(!s.is_input(&normalize(Path::new("out.json"))));
        assert!(s.is_input(&normalize(Path::new("a"))));
        assert!(!s.is_input(&normalize(Path::new("b"))));
    }

    #[test]
    fn a_directory_among_the_files_is_a_folder() {
        let s = set(&["src/watch", "src/lib.rs"], &[], &[]);
        assert!(s.is_input(&normalize(Path::new("src/watch/clip.bvh"))));
        assert!(!s.is_input(&normalize(Path::new("src/watch/inputs.rs"))));
        let dirs = s.directories();
        assert_eq!(dirs.len(), 2);
        assert!(dirs.contains_key(&normalize(Path::new("src/watch"))));
    }

    #[test]
    fn parent_directories_and_folders_are_watched_not_recursively() {
        let s = set(&["src/lib.rs", "src/watch/mod.rs"], &["src/watch"], &[]);
        let dirs = s.directories();
        let src = normalize(Path::new("src"));
        let watch = normalize(Path::new("src/watch"));
        assert_eq!(dirs.len(), 2);
        assert_eq!(dirs[&src], RecursiveMode::NonRecursive);
        assert_eq!(dirs[&watch], RecursiveMode::NonRecursive);
    }

    #[test]
    fn a_missing_directory_is_watched_through_its_nearest_ancestor() {
        let s = set(&["src/gone/deeper/x.ekonte"], &["src/gone/lib"], &[]);
        let dirs = s.directories();
        assert_eq!(dirs.len(), 1);
        assert_eq!(
            dirs[&normalize(Path::new("src"))],
            RecursiveMode::NonRecursive
        );
        // Its creation, and the file's, are seen.
        assert!(s.is_input(&normalize(Path::new("src/gone"))));
        assert!(s.is_input(&normalize(Path::new("src/gone/deeper/x.ekonte"))));
    }

    #[test]
    fn normalize_resolves_dot_dot_even_for_missing_files() {
        let a = normalize(Path::new("src/../src/missing.ekonte"));
        let b = normalize(Path::new("src/missing.ekonte"));
        assert_eq!(a, b);
        assert!(a.is_absolute());
        // Below a missing folder, the existing part is still resolved.
        let c = normalize(Path::new("src/../src/gone/x.ekonte"));
        assert_eq!(c, normalize(Path::new("src/gone/x.ekonte")));
        assert!(c.starts_with(Path::new("src").canonicalize().unwrap()));
    }
}
