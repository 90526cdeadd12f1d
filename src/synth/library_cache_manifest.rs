//! The "direct mode" of the library cache: a small manifest that maps what
//! the file system says about a library's files (their names, lengths,
//! inodes, modification and status-change times) to the key of their
//! contents ([`LibraryKey::of_folder`]), so that a warm build need not read
//! and hash every BVH file (39 MB for bandai-1) to find its entry.
//!
//! Why this is safe: an edit of a file changes its status-change time
//! (ctime), which no user call can set back (`touch -d` and `utime` reset
//! only the modification time and set ctime to now), and a file replaced by
//! another gets a new inode. So a file whose length, inode, mtime and ctime
//! are all as recorded has not been written since, except within the
//! resolution of the timestamps: a file changed in the same clock tick as
//! it was hashed (git's "racy" case). A manifest is therefore only written
//! when every file's mtime and ctime are at least [`SETTLED`] old, and the
//! files' status did not change while they were hashed; otherwise the next
//! build hashes the contents again. When no manifest matches, the contents
//! are hashed, as before. The entry found through a manifest is still
//! checked as it is decoded (its stored key, every number, the feature space).
//!
//! Only on Unix (where ctime and inodes exist); elsewhere every build hashes.

use super::library_cache::LibraryKey;
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

/// The first bytes of a manifest: what it is and the version of its layout.
const MAGIC: &[u8; 16] = b"ekonte-manifest1";
/// The file name extension of manifests.
pub const EXTENSION: &str = "ekmanifest";
/// How old every file's last change must be before a manifest records it.
pub const SETTLED: Duration = Duration::from_secs(2);
/// Most manifests kept in a cache folder (the oldest are removed).
pub const MAX_MANIFESTS: usize = 32;

/// The file-system identity of a library's files, hashed with what else
/// goes into the content key (the `context` bytes).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Manifest {
    digest: [u8; 32],
    /// The newest mtime or ctime among the files.
    newest_change: SystemTime,
}

impl Manifest {
    /// The manifest of `files` (as [`super::library::LibraryOrigin::of`]
    /// lists them) under `context`; `None` when a file cannot be looked at
    /// or on systems without inodes and ctimes.
    pub fn of(context: &[u8], files: &[PathBuf]) -> Option<Manifest> {
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            let mut h = blake3::Hasher::new();
            h.update(MAGIC);
            h.update(&(context.len() as u64).to_le_bytes());
            h.update(context);
            let mut newest = SystemTime::UNIX_EPOCH;
            for path in files {
                let meta = std::fs::metadata(path).ok()?;
                if !meta.is_file() {
                    return None;
                }
                let name = path.as_os_str().as_encoded_bytes();
                h.update(&(name.len() as u64).to_le_bytes());
                h.update(name);
                for v in [
                    meta.dev(),
                    meta.ino(),
                    meta.len(),
                    meta.mtime() as u64,
                    meta.mtime_nsec() as u64,
                    meta.ctime() as u64,
                    meta.ctime_nsec() as u64,
                ] {
                    h.update(&v.to_le_bytes());
                }
                for (secs, nanos) in [
                    (meta.mtime(), meta.mtime_nsec()),
                    (meta.ctime(), meta.ctime_nsec()),
                ] {
                    let at = SystemTime::UNIX_EPOCH
                        + Duration::new(secs.max(0) as u64, nanos.clamp(0, 999_999_999) as u32);
                    newest = newest.max(at);
                }
            }
            Some(Manifest {
                digest: *h.finalize().as_bytes(),
                newest_change: newest,
            })
        }
        #[cfg(not(unix))]
        {
            let _ = (context, files);
            None
        }
    }

    /// Whether every file's last change is at least [`SETTLED`] before `now`.
    pub fn settled(&self, now: SystemTime) -> bool {
        now.duration_since(self.newest_change)
            .is_ok_and(|age| age >= SETTLED)
    }

    fn file_name(&self) -> String {
        format!("{}.{EXTENSION}", blake3::Hash::from(self.digest).to_hex())
    }

    /// The content key recorded for this manifest in `dir`, if any (a
    /// damaged or foreign file is ignored: the contents are hashed instead).
    pub fn lookup(&self, dir: &Path) -> Option<LibraryKey> {
        let bytes = std::fs::read(dir.join(self.file_name())).ok()?;
        if bytes.len() != MAGIC.len() + 64
            || &bytes[..MAGIC.len()] != MAGIC
            || bytes[MAGIC.len()..MAGIC.len() + 32] != self.digest
        {
            return None;
        }
        let key: [u8; 32] = bytes[MAGIC.len() + 32..].try_into().ok()?;
        Some(LibraryKey::from_bytes(key))
    }

    /// Records `key` for this manifest in `dir` (atomically; failure only
    /// means the next build hashes again), then removes the oldest
    /// manifests beyond [`MAX_MANIFESTS`].
    pub fn record(&self, dir: &Path, key: &LibraryKey) {
        let path = dir.join(self.file_name());
        let written = crate::disk::write_with(&path, |w| {
            use std::io::Write;
            w.write_all(MAGIC)?;
            w.write_all(&self.digest)?;
            w.write_all(key.as_bytes())?;
            w.flush()
        });
        if written.is_ok() {
            evict(dir, &path);
        }
    }
}

/// Removes the oldest manifests beyond [`MAX_MANIFESTS`], never `keep`.
fn evict(dir: &Path, keep: &Path) {
    let Ok(read) = std::fs::read_dir(dir) else {
        return;
    };
    let mut manifests: Vec<(SystemTime, PathBuf)> = read
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == EXTENSION) && p != keep)
        .filter_map(|p| Some((std::fs::metadata(&p).ok()?.modified().ok()?, p)))
        .collect();
    manifests.sort();
    let excess = (manifests.len() + 1).saturating_sub(MAX_MANIFESTS);
    for (_, p) in manifests.into_iter().take(excess) {
        let _ = std::fs::remove_file(p);
    }
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    fn write_old(path: &Path, text: &str) {
        std::fs::write(path, text).unwrap();
        let file = std::fs::File::options().append(true).open(path).unwrap();
        file.set_modified(SystemTime::now() - Duration::from_secs(100))
            .unwrap();
    }

    #[test]
    fn an_edit_that_keeps_the_length_and_the_mtime_changes_the_manifest() {
        let dir = tempfile::tempdir().unwrap();
        let clip = dir.path().join("a.bvh");
        write_old(&clip, "HIERARCHY 1");
        let files = vec![clip.clone()];
        let before = Manifest::of(b"ctx", &files).unwrap();
        assert_eq!(Manifest::of(b"ctx", &files), Some(before.clone()));
        assert_ne!(Manifest::of(b"other", &files).unwrap(), before);
        // Same length, the modification time set back to what it was: the
        // status-change time still moves, so the manifest differs.
        let mtime = std::fs::metadata(&clip).unwrap().modified().unwrap();
        std::thread::sleep(Duration::from_millis(20));
        std::fs::write(&clip, "HIERARCHY 2").unwrap();
        let file = std::fs::File::options().append(true).open(&clip).unwrap();
        file.set_modified(mtime).unwrap();
        assert_eq!(std::fs::metadata(&clip).unwrap().modified().unwrap(), mtime);
        let after = Manifest::of(b"ctx", &files).unwrap();
        assert_ne!(after, before);
        // Just changed: not settled, so it would not be recorded.
        assert!(!after.settled(SystemTime::now()));
        assert!(after.settled(SystemTime::now() + 2 * SETTLED));
    }

    #[test]
    fn a_recorded_key_is_found_again_and_a_damaged_manifest_is_ignored() {
        let dir = tempfile::tempdir().unwrap();
        let clip = dir.path().join("a.bvh");
        write_old(&clip, "x");
        let m = Manifest::of(b"ctx", &[clip]).unwrap();
        let cache = dir.path().join("cache");
        std::fs::create_dir_all(&cache).unwrap();
        assert_eq!(m.lookup(&cache), None);
        let key = LibraryKey::from_bytes([7; 32]);
        m.record(&cache, &key);
        assert_eq!(m.lookup(&cache), Some(key));
        let path = cache.join(m.file_name());
        let mut bytes = std::fs::read(&path).unwrap();
        bytes[MAGIC.len()] ^= 1;
        std::fs::write(&path, &bytes).unwrap();
        assert_eq!(m.lookup(&cache), None);
    }

    #[test]
    fn at_most_the_limit_of_manifests_is_kept() {
        let dir = tempfile::tempdir().unwrap();
        for i in 0..MAX_MANIFESTS + 3 {
            let clip = dir.path().join(format!("{i}.bvh"));
            write_old(&clip, "x");
            Manifest::of(b"ctx", &[clip])
                .unwrap()
                .record(dir.path(), &LibraryKey::from_bytes([1; 32]));
        }
        let left = std::fs::read_dir(dir.path())
            .unwrap()
            .flatten()
            .filter(|e| e.path().extension().is_some_and(|x| x == EXTENSION))
            .count();
        assert_eq!(left, MAX_MANIFESTS);
    }
}
