//! The set of paths a rebuild depends on, and the directories to watch for it.
//!
//! Directories are watched rather than the files in them: a watch on a file
//! follows its inode and is lost when an editor saves by renaming a temporary
//! file over it, or deletes and recreates it, while a watch on the parent
//! directory sees all of these and keeps working for the new file. When a
//! parent directory is missing, its nearest existing ancestor is watched, so
//! that the directory's return is seen.

use notify_debouncer_full::notify::RecursiveMode;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The inputs of the last compilation, in the form file events name them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WatchSet {
    files: BTreeSet<PathBuf>,
    folders: BTreeSet<PathBuf>,
    outputs: BTreeSet<PathBuf>,
}

impl WatchSet {
    /// The set for these input files, input folders and output files.
    pub fn new<'a>(
        files: impl IntoIterator<Item = &'a PathBuf>,
        folders: impl IntoIterator<Item = &'a PathBuf>,
        outputs: impl IntoIterator<Item = &'a PathBuf>,
    ) -> WatchSet {
        WatchSet {
            files: files.into_iter().map(|p| normalize(p)).collect(),
            folders: folders.into_iter().map(|p| normalize(p)).collect(),
            outputs: outputs.into_iter().map(|p| normalize(p)).collect(),
        }
    }

    /// Adds input files (those a failed compilation read) to the set.
    pub fn add_files<'a>(&mut self, files: impl IntoIterator<Item = &'a PathBuf>) {
        self.files.extend(files.into_iter().map(|p| normalize(p)));
    }

    /// Whether a change at `path` calls for a rebuild: an input, anything in
    /// an input folder, or a directory on the way to an input (created,
    /// removed or renamed). Writes to the outputs never do, even when an
    /// output is also named as an input.
    pub fn is_input(&self, path: &Path) -> bool {
        if self.outputs.contains(path) {
            return false;
        }
        self.files.contains(path)
            || self.folders.iter().any(|f| path.starts_with(f))
            || self
                .files
                .iter()
                .chain(&self.folders)
                .any(|input| input != path && input.starts_with(path))
    }

    /// The directories to watch and how: the parent of every input file and
    /// folder (or its nearest existing ancestor), and every existing input
    /// folder with all it contains.
    pub fn directories(&self) -> BTreeMap<PathBuf, RecursiveMode> {
        let mut dirs = BTreeMap::new();
        for path in self.files.iter().chain(&self.folders) {
            if let Some(dir) = path.ancestors().skip(1).find(|d| d.is_dir()) {
                dirs.entry(dir.to_path_buf())
                    .or_insert(RecursiveMode::NonRecursive);
            }
        }
        for folder in self.folders.iter().filter(|f| f.is_dir()) {
            dirs.insert(folder.clone(), RecursiveMode::Recursive);
        }
        dirs
    }
}

/// The absolute path under which file events report `path`: its parent
/// directory resolved (symbolic links, `..`), its file name kept, so that a
/// file that does not exist (yet) still has a stable name.
pub fn normalize(path: &Path) -> PathBuf {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    match (absolute.parent(), absolute.file_name()) {
        (Some(dir), Some(name)) => match dir.canonicalize() {
            Ok(dir) => dir.join(name),
            Err(_) => absolute,
        },
        _ => absolute,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(files: &[&str], folders: &[&str], outputs: &[&str]) -> WatchSet {
        let p = |v: &[&str]| v.iter().map(PathBuf::from).collect::<Vec<_>>();
        WatchSet::new(&p(files), &p(folders), &p(outputs))
    }

    #[test]
    fn files_and_their_folders_are_inputs_outputs_are_not() {
        let s = set(&["a/x.ekonte"], &["lib"], &["a/x.ekonte", "out.json"]);
        assert!(!s.is_input(&normalize(Path::new("a/x.ekonte"))));
        let s = set(&["a/x.ekonte"], &["lib"], &["out.json"]);
        assert!(s.is_input(&normalize(Path::new("a/x.ekonte"))));
        assert!(s.is_input(&normalize(Path::new("lib/walk/1.bvh"))));
        assert!(!s.is_input(&normalize(Path::new("a/y.ekonte"))));
        assert!(!s.is_input(&normalize(Path::new("out.json"))));
        assert!(s.is_input(&normalize(Path::new("a"))));
        assert!(!s.is_input(&normalize(Path::new("b"))));
    }

    #[test]
    fn parent_directories_are_watched_and_folders_recursively() {
        let s = set(&["src/lib.rs", "src/watch/mod.rs"], &["src/watch"], &[]);
        let dirs = s.directories();
        let src = normalize(Path::new("src"));
        let watch = normalize(Path::new("src/watch"));
        assert_eq!(dirs.len(), 2);
        assert_eq!(dirs[&src], RecursiveMode::NonRecursive);
        assert_eq!(dirs[&watch], RecursiveMode::Recursive);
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
    }

    #[test]
    fn normalize_resolves_dot_dot_even_for_missing_files() {
        let a = normalize(Path::new("src/../src/missing.ekonte"));
        let b = normalize(Path::new("src/missing.ekonte"));
        assert_eq!(a, b);
        assert!(a.is_absolute());
    }
}
