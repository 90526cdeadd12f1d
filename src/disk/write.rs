//! Writing outputs: every file of a set is written to a temporary file
//! beside it first, then all are renamed over their targets, so that a
//! failure (a full disk, a missing folder) before the renames leaves every
//! old output in place and a reader never sees half a file.
//!
//! Temporary files are created exclusively under an unpredictable name (the
//! `tempfile` crate: `O_CREAT | O_EXCL`, so a symbolic link planted under
//! the name is never followed), start with [`TEMP_PREFIX`], and those that
//! an earlier run left behind (killed between writing and renaming) are
//! removed. A replaced output keeps its permissions.

use super::read::not_a_file;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Duration;
use tempfile::TempPath;

/// How every temporary file's name starts: `.ekonte-tmp-NAME.XXXXXX.tmp`
/// for the output `NAME`.
pub const TEMP_PREFIX: &str = ".ekonte-tmp-";

/// How old a temporary file of the same output must be to be taken for one
/// left by an earlier run rather than one another run is writing now.
const STALE_AFTER: Duration = Duration::from_secs(60);

/// An output that could not be written, and why.
#[derive(Debug)]
pub struct WriteError {
    /// The output.
    pub path: PathBuf,
    /// Why.
    pub error: std::io::Error,
}

impl std::fmt::Display for WriteError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "cannot write `{}`: {}", self.path.display(), self.error)
    }
}

impl std::error::Error for WriteError {}

/// Replaces every file of `files` (target, bytes) together: all are written
/// beside their targets first, then renamed over them, data files before the
/// files that name them (a `.bin` before its `.gltf`). When writing any of
/// them fails, none is replaced.
pub fn write_files(files: &[(&Path, &[u8])]) -> Result<(), WriteError> {
    let mut staged = Vec::with_capacity(files.len());
    for (path, bytes) in files {
        let temp = stage(path, |w| w.write_all(bytes)).map_err(|error| WriteError {
            path: path.to_path_buf(),
            error,
        })?;
        staged.push((path.to_path_buf(), temp));
    }
    // Stable: otherwise in the order given.
    staged.sort_by_key(|(path, _)| names_others(path));
    for (path, temp) in staged {
        // A failed rename drops (removes) the temporary files not renamed yet.
        temp.persist(&path).map_err(|e| WriteError {
            path: path.clone(),
            error: e.error,
        })?;
        sync_folder(&path);
    }
    Ok(())
}

/// Replaces one file with `bytes` (see [`write_files`]).
pub fn write_file(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_files(&[(path, bytes)]).map_err(|e| e.error)
}

/// Replaces one file with what `write` writes to it, atomically: on failure
/// the old file is left alone and the temporary file removed.
pub fn write_with(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<&File>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    stage(path, write)?.persist(path).map_err(|e| e.error)?;
    sync_folder(path);
    Ok(())
}

/// Whether an output names other outputs, so must be renamed after them.
fn names_others(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf"))
}

/// Writes a temporary file beside `path` with `write`, synced to the disk,
/// with the permissions of the file it will replace.
fn stage(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<&File>) -> std::io::Result<()>,
) -> std::io::Result<TempPath> {
    let old = match std::fs::metadata(path) {
        Ok(m) if !m.is_file() => return Err(not_a_file(m.file_type())),
        Ok(m) => Some(m.permissions()),
        Err(_) => None,
    };
    let dir = folder_of(path);
    let name = path
        .file_name()
        .map_or("out".into(), |n| n.to_string_lossy().into_owned());
    let prefix = format!("{TEMP_PREFIX}{name}.");
    remove_stale(dir, &prefix);
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    #[cfg(unix)]
    {
        // As `File::create` would: the umask applies.
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let temp = builder.tempfile_in(dir)?;
    if let Some(permissions) = old {
        temp.as_file().set_permissions(permissions)?;
    }
    let mut w = BufWriter::new(temp.as_file());
    write(&mut w)?;
    w.flush()?;
    drop(w);
    temp.as_file().sync_all()?;
    Ok(temp.into_temp_path())
}

/// The folder a path is in (`.` for a bare file name).
fn folder_of(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Removes the temporary files (named `prefix….tmp`) in `dir` older than
/// [`STALE_AFTER`]: left by a run killed before it renamed them.
fn remove_stale(dir: &Path, prefix: &str) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let name = name.to_string_lossy();
        if !name.starts_with(prefix) || !name.ends_with(".tmp") {
            continue;
        }
        // The entry itself, never what a symbolic link points at.
        let old = entry
            .metadata()
            .and_then(|m| m.modified())
            .ok()
            .and_then(|t| t.elapsed().ok())
            .is_some_and(|age| age >= STALE_AFTER);
        if old {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Makes the renames in `path`'s folder durable (where the system allows).
fn sync_folder(path: &Path) {
    if let Ok(dir) = File::open(folder_of(path)) {
        let _ = dir.sync_all();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("ekonte-disk-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn replaces_on_success_and_keeps_the_old_file_on_failure() {
        let dir = scratch("atomic");
        let path = dir.join("f.txt");
        write_with(&path, |w| w.write_all(b"one")).unwrap();
        write_with(&path, |w| w.write_all(b"two")).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        let failed = write_with(&path, |w| {
            w.write_all(b"three")?;
            Err(std::io::Error::other("disk full"))
        });
        assert!(failed.is_err());
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            1,
            "no temporary left"
        );
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_set_is_replaced_only_when_every_file_was_written() {
        let dir = scratch("set");
        let a = dir.join("a.glb");
        std::fs::write(&a, "old").unwrap();
        let missing = dir.join("no/such/folder/a.vtt");
        let e = write_files(&[(&a, b"new"), (&missing, b"x")]).unwrap_err();
        assert_eq!(e.path, missing);
        assert_eq!(std::fs::read(&a).unwrap(), b"old");
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            1,
            "no temporary left"
        );
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn gltf_files_are_renamed_after_the_files_they_name() {
        let mut paths = [Path::new("x.gltf"), Path::new("x.bin"), Path::new("x.bvh")];
        paths.sort_by_key(|p| names_others(p));
        assert_eq!(
            paths,
            [Path::new("x.bin"), Path::new("x.bvh"), Path::new("x.gltf")]
        );
    }

    #[test]
    fn stale_temporaries_are_removed_fresh_ones_kept() {
        let dir = scratch("stale");
        let old = dir.join(format!("{TEMP_PREFIX}a.glb.OLD123.tmp"));
        let fresh = dir.join(format!("{TEMP_PREFIX}a.glb.NEW456.tmp"));
        let other = dir.join(format!("{TEMP_PREFIX}b.glb.OLD789.tmp"));
        for p in [&old, &fresh, &other] {
            std::fs::write(p, "x").unwrap();
        }
        let long_ago = std::time::SystemTime::now() - Duration::from_secs(3600);
        for p in [&old, &other] {
            File::options()
                .write(true)
                .open(p)
                .unwrap()
                .set_modified(long_ago)
                .unwrap();
        }
        write_file(&dir.join("a.glb"), b"glb").unwrap();
        assert!(!old.exists());
        assert!(fresh.exists(), "maybe another run's, being written");
        assert!(other.exists(), "another output's");
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn permissions_are_kept_and_new_files_follow_the_umask() {
        use std::os::unix::fs::PermissionsExt;
        let dir = scratch("mode");
        let path = dir.join("f.txt");
        write_file(&path, b"one").unwrap();
        let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        assert_ne!(mode, 0o600, "not tempfile's private mode");
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o640)).unwrap();
        write_file(&path, b"two").unwrap();
        let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
        std::fs::remove_dir_all(dir).unwrap();
    }
}
