//! The retargeted motion library of a folder, cached beside the feature
//! spaces so that a build reads it back in milliseconds instead of parsing
//! and retargeting every BVH file again.
//!
//! An entry is keyed by the contents of the folder's `.bvh` files and
//! `labels.txt` (with their names and the folder's path), the humanoid, the
//! frame rate and height, the ICA settings and the ekonte executable that
//! wrote it (its length and modification time: a rebuilt ekonte may
//! retarget differently, so it starts afresh). Entries are read only as
//! regular files up to [`MAX_LIBRARY_CACHE_ENTRY_BYTES`] and checked as
//! they are decoded ([`super::library_codec`]); at most
//! [`MAX_LIBRARY_CACHE_ENTRIES`] are kept, the least recently used removed.
//! A warm build finds the key without reading the clips through a manifest
//! of their file-system identity ([`super::library_cache_manifest`]), and
//! reads the entry on two threads.
//!
//! Codes: W0630 an entry cannot be read (it is rebuilt), W0631 an entry
//! cannot be written.

#[cfg(not(unix))]
use super::bytes::roomy;
use super::library::{LibraryOrigin, MotionLibrary};
use super::library_cache_manifest::Manifest;
use super::library_codec::{decode, encode};
use crate::diag::Diagnostic;
use crate::disk::write_with;
use crate::ica::{Cache, IcaSettings};
use crate::input_file::{open_regular, read_regular, read_regular_into, ReadError};
use crate::limits::{MAX_FILE_BYTES, MAX_LIBRARY_CACHE_ENTRIES, MAX_LIBRARY_CACHE_ENTRY_BYTES};
use crate::skeleton::Skeleton;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The first bytes of an entry: what it is and the version of its layout.
const MAGIC: &[u8; 16] = b"ekonte-library-2";
/// The file name extension of entries.
const EXTENSION: &str = "eklib";
/// The file name extension of what is derived from an entry.
const DERIVED: &str = "ekderived";

/// What identifies a retargeted library: a BLAKE3 hash of everything it
/// was made from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LibraryKey([u8; 32]);

impl LibraryKey {
    /// The key of the library in folder `dir` whose files are `files` (as
    /// [`LibraryOrigin::of`] lists them), retargeted onto `humanoid` of
    /// `height` metres at `fps`; `None` when a file cannot be read (the
    /// library is then loaded without the cache, which reports why). Reads
    /// and hashes every file: [`LibraryCache::key_of_folder`] avoids that
    /// when a manifest of the files matches.
    pub fn of_folder(
        dir: &Path,
        files: &[PathBuf],
        humanoid: &Skeleton,
        height: f64,
        fps: u32,
        ica: &IcaSettings,
    ) -> Option<LibraryKey> {
        let context = key_context(dir, humanoid, height, fps, ica)?;
        LibraryKey::of_contents(&context, files)
    }

    /// The hash of `context` ([`key_context`]) and of every file's name and contents.
    fn of_contents(context: &[u8], files: &[PathBuf]) -> Option<LibraryKey> {
        let digests = file_digests(files)?;
        let mut h = blake3::Hasher::new();
        h.update(context);
        for (file, digest) in files.iter().zip(&digests) {
            let name = file.file_name().unwrap_or_default().as_encoded_bytes();
            h.update(&(name.len() as u64).to_le_bytes());
            h.update(name);
            h.update(digest.as_bytes());
        }
        Some(LibraryKey(*h.finalize().as_bytes()))
    }

    /// The key with these 32 bytes (as a manifest records it).
    pub fn from_bytes(bytes: [u8; 32]) -> LibraryKey {
        LibraryKey(bytes)
    }

    /// The key's 32 bytes.
    pub fn as_bytes(&self) -> &[u8; 32] {
        &self.0
    }

    fn file_name(&self) -> String {
        format!("{}.{EXTENSION}", blake3::Hash::from(self.0).to_hex())
    }
}

/// Everything but the files that goes into a library's key: the layout
/// version, the ekonte executable, the folder, the humanoid, the ICA
/// settings, the height and the frame rate.
fn key_context(
    dir: &Path,
    humanoid: &Skeleton,
    height: f64,
    fps: u32,
    ica: &IcaSettings,
) -> Option<Vec<u8>> {
    let mut out = Vec::new();
    let mut part = |bytes: &[u8]| {
        out.extend_from_slice(&(bytes.len() as u64).to_le_bytes());
        out.extend_from_slice(bytes);
    };
    part(MAGIC);
    part(env!("CARGO_PKG_VERSION").as_bytes());
    part(&executable_identity());
    part(dir.as_os_str().as_encoded_bytes());
    part(serde_json::to_string(humanoid).ok()?.as_bytes());
    part(serde_json::to_string(ica).ok()?.as_bytes());
    part(&height.to_le_bytes());
    part(&fps.to_le_bytes());
    Some(out)
}

/// The BLAKE3 hash of each file, read on two threads.
fn file_digests(files: &[PathBuf]) -> Option<Vec<blake3::Hash>> {
    let digests = |files: &[PathBuf]| -> Option<Vec<blake3::Hash>> {
        let mut buffer = Vec::new();
        files
            .iter()
            .map(|path| {
                read_regular_into(path, MAX_FILE_BYTES as u64, &mut buffer).ok()?;
                Some(blake3::hash(&buffer))
            })
            .collect()
    };
    let (first, second) = files.split_at(files.len().div_ceil(2));
    std::thread::scope(|scope| {
        let other = scope.spawn(|| digests(second));
        let mut out = digests(first)?;
        out.extend(other.join().ok()??);
        Some(out)
    })
}

/// The length and modification time of the running executable (empty when
/// unknown), so that a rebuilt ekonte does not read an older one's entries.
fn executable_identity() -> Vec<u8> {
    let Some(meta) = std::env::current_exe()
        .ok()
        .and_then(|p| std::fs::metadata(p).ok())
    else {
        return Vec::new();
    };
    let mut out = meta.len().to_le_bytes().to_vec();
    if let Ok(since) = meta
        .modified()
        .map(|m| m.duration_since(std::time::UNIX_EPOCH).unwrap_or_default())
    {
        out.extend_from_slice(&since.as_nanos().to_le_bytes());
    }
    out
}

/// The retargeted libraries kept in a feature-space cache's folder.
#[derive(Debug, Clone)]
pub struct LibraryCache {
    dir: PathBuf,
}

impl LibraryCache {
    /// The library cache in the folder of `cache`.
    pub fn beside(cache: &Cache) -> LibraryCache {
        LibraryCache {
            dir: cache.dir().to_path_buf(),
        }
    }

    fn path(&self, key: &LibraryKey) -> PathBuf {
        self.dir.join(key.file_name())
    }

    /// The key of a folder library, as [`LibraryKey::of_folder`] computes
    /// it, but found without reading the files when a manifest of their
    /// names, lengths, inodes and change times was recorded for an entry
    /// that still exists ([`super::library_cache_manifest`]); otherwise the
    /// files are hashed and, once they have settled, the manifest recorded.
    pub fn key_of_folder(
        &self,
        dir: &Path,
        files: &[PathBuf],
        humanoid: &Skeleton,
        height: f64,
        fps: u32,
        ica: &IcaSettings,
    ) -> Option<LibraryKey> {
        let context = key_context(dir, humanoid, height, fps, ica)?;
        self.key_of_files(&context, files, std::time::SystemTime::now())
    }

    /// [`Self::key_of_folder`] with the key's `context`, at time `now`.
    fn key_of_files(
        &self,
        context: &[u8],
        files: &[PathBuf],
        now: std::time::SystemTime,
    ) -> Option<LibraryKey> {
        let manifest = Manifest::of(context, files);
        if let Some(key) = manifest.as_ref().and_then(|m| m.lookup(&self.dir)) {
            if self.path(&key).is_file() {
                return Some(key);
            }
        }
        let key = LibraryKey::of_contents(context, files)?;
        // Recorded only for files that were not changed just before they
        // were looked at, nor while they were hashed.
        if let Some(m) = manifest {
            if m.settled(now)
                && Manifest::of(context, files).as_ref() == Some(&m)
                && std::fs::create_dir_all(&self.dir).is_ok()
            {
                m.record(&self.dir, &key);
            }
        }
        Some(key)
    }

    /// The library stored under `key`, given `origin`; `Ok(None)` when there
    /// is none, a warning W0630 when the entry cannot be used (not a regular
    /// file, too large, damaged).
    pub fn load(
        &self,
        key: &LibraryKey,
        origin: LibraryOrigin,
    ) -> Result<Option<MotionLibrary>, Diagnostic> {
        let path = self.path(key);
        let bytes = match read_entry(&path) {
            Ok(bytes) => bytes,
            Err(ReadError::NotFound) => return Ok(None),
            Err(e) => return Err(warn("W0630", &path, &e)),
        };
        if bytes.len() < MAGIC.len() + 32 || &bytes[..MAGIC.len()] != MAGIC {
            return Err(warn("W0630", &path, &"it is not a library cache entry"));
        }
        if bytes[MAGIC.len()..MAGIC.len() + 32] != key.0 {
            return Err(warn("W0630", &path, &"it was stored under another key"));
        }
        let library = decode(&bytes[MAGIC.len() + 32..], origin, Some(key.clone()))
            .map_err(|e| warn("W0630", &path, &e))?;
        touch(&path);
        Ok(Some(library))
    }

    /// Stores `library` under `key`, atomically, then removes the least
    /// recently used entries beyond [`MAX_LIBRARY_CACHE_ENTRIES`]; a warning
    /// W0631 when it cannot be written.
    pub fn store(&self, key: &LibraryKey, library: &MotionLibrary) -> Result<(), Diagnostic> {
        let path = self.path(key);
        let Some(payload) = encode(library) else {
            return Ok(());
        };
        if (payload.len() + MAGIC.len() + 32) as u64 > MAX_LIBRARY_CACHE_ENTRY_BYTES {
            return Ok(());
        }
        std::fs::create_dir_all(&self.dir).map_err(|e| warn("W0631", &path, &e))?;
        write_with(&path, |w| {
            w.write_all(MAGIC)?;
            w.write_all(&key.0)?;
            w.write_all(&payload)?;
            w.flush()
        })
        .map_err(|e| warn("W0631", &path, &e))?;
        self.evict(&path);
        Ok(())
    }

    fn derived_path(&self, key: &LibraryKey, what: &[u8]) -> PathBuf {
        let tag = blake3::hash(what).to_hex();
        self.dir.join(format!(
            "{}-{}.{DERIVED}",
            blake3::Hash::from(key.0).to_hex(),
            &tag[..16]
        ))
    }

    /// The bytes stored with [`LibraryCache::store_derived`] for the library
    /// of `key` and the description `what`; `Ok(None)` when there are none,
    /// W0630 when they cannot be read. The caller decodes and checks them.
    pub fn load_derived(
        &self,
        key: &LibraryKey,
        what: &[u8],
    ) -> Result<Option<Vec<u8>>, Diagnostic> {
        let path = self.derived_path(key, what);
        let bytes = match read_regular(&path, MAX_LIBRARY_CACHE_ENTRY_BYTES) {
            Ok(bytes) => bytes,
            Err(ReadError::NotFound) => return Ok(None),
            Err(e) => return Err(warn("W0630", &path, &e)),
        };
        let head = blake3::hash(what);
        if bytes.len() < 32 || bytes[..32] != *head.as_bytes() {
            return Err(warn("W0630", &path, &"it was stored for something else"));
        }
        Ok(Some(bytes[32..].to_vec()))
    }

    /// Stores `bytes` derived from the library of `key` (e.g. its pose
    /// prior) as described by `what`; removed with the library's entry.
    pub fn store_derived(
        &self,
        key: &LibraryKey,
        what: &[u8],
        bytes: &[u8],
    ) -> Result<(), Diagnostic> {
        let path = self.derived_path(key, what);
        if !self.path(key).is_file() {
            return Ok(());
        }
        write_with(&path, |w| {
            w.write_all(blake3::hash(what).as_bytes())?;
            w.write_all(bytes)?;
            w.flush()
        })
        .map_err(|e| warn("W0631", &path, &e))
    }

    /// Removes the oldest entries (by modification time) beyond the limit,
    /// never `keep`, and what was derived from them.
    fn evict(&self, keep: &Path) {
        let Ok(read) = std::fs::read_dir(&self.dir) else {
            return;
        };
        let mut entries: Vec<(std::time::SystemTime, PathBuf)> = read
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == EXTENSION) && p != keep)
            .filter_map(|p| Some((std::fs::metadata(&p).ok()?.modified().ok()?, p)))
            .collect();
        entries.sort();
        let excess = (entries.len() + 1).saturating_sub(MAX_LIBRARY_CACHE_ENTRIES);
        let removed: Vec<String> = entries
            .into_iter()
            .take(excess)
            .filter(|(_, p)| std::fs::remove_file(p).is_ok())
            .filter_map(|(_, p)| Some(p.file_stem()?.to_string_lossy().into_owned()))
            .collect();
        if removed.is_empty() {
            return;
        }
        for p in std::fs::read_dir(&self.dir)
            .into_iter()
            .flatten()
            .flatten()
            .map(|e| e.path())
        {
            let derived_of_removed = p.extension().is_some_and(|x| x == DERIVED)
                && p.file_name()
                    .map(|n| n.to_string_lossy())
                    .is_some_and(|n| removed.iter().any(|r| n.starts_with(r.as_str())));
            if derived_of_removed {
                let _ = std::fs::remove_file(p);
            }
        }
    }
}

/// The bytes of the regular file at `path` (at most
/// [`MAX_LIBRARY_CACHE_ENTRY_BYTES`]). On Unix the file is mapped read-only
/// with its pages populated up front: a library entry holds some 45 MB,
/// which are then neither copied out of the page cache nor backed by fresh
/// zeroed memory (reading it into a buffer was a third of a warm build).
/// Entries are only ever replaced by renaming a new file over them
/// ([`write_with`]) or removed, which leaves a mapping of the old file
/// intact.
fn read_entry(path: &Path) -> Result<EntryBytes, ReadError> {
    let file = open_regular(path)?;
    let len = file.metadata().map_err(ReadError::Io)?.len();
    if len > MAX_LIBRARY_CACHE_ENTRY_BYTES {
        return Err(ReadError::TooLarge(len));
    }
    let len = usize::try_from(len).map_err(|_| ReadError::TooLarge(len))?;
    #[cfg(unix)]
    {
        EntryBytes::map(&file, len).map_err(ReadError::Io)
    }
    #[cfg(not(unix))]
    {
        let _ = file;
        let mut bytes = roomy(len + 1);
        read_regular_into(path, MAX_LIBRARY_CACHE_ENTRY_BYTES, &mut bytes)?;
        Ok(EntryBytes(bytes))
    }
}

/// The bytes of a cache entry: a read-only mapping of the file on Unix.
#[cfg(unix)]
struct EntryBytes {
    ptr: *mut libc::c_void,
    len: usize,
}

/// The bytes of a cache entry, read into memory.
#[cfg(not(unix))]
struct EntryBytes(Vec<u8>);

#[cfg(unix)]
impl EntryBytes {
    /// Maps the first `len` bytes of `file` (its length) read-only and
    /// private, populated at once; an empty file maps to no bytes.
    fn map(file: &std::fs::File, len: usize) -> std::io::Result<EntryBytes> {
        use std::os::unix::io::AsRawFd;
        if len == 0 {
            return Ok(EntryBytes {
                ptr: std::ptr::null_mut(),
                len: 0,
            });
        }
        #[cfg(any(target_os = "linux", target_os = "android"))]
        let flags = libc::MAP_PRIVATE | libc::MAP_POPULATE;
        #[cfg(not(any(target_os = "linux", target_os = "android")))]
        let flags = libc::MAP_PRIVATE;
        // SAFETY: a fresh read-only mapping of an open file descriptor at
        // an address of the kernel's choosing; it aliases no Rust memory.
        let ptr = unsafe {
            libc::mmap(
                std::ptr::null_mut(),
                len,
                libc::PROT_READ,
                flags,
                file.as_raw_fd(),
                0,
            )
        };
        if ptr == libc::MAP_FAILED {
            return Err(std::io::Error::last_os_error());
        }
        Ok(EntryBytes { ptr, len })
    }
}

impl std::ops::Deref for EntryBytes {
    type Target = [u8];
    #[cfg(unix)]
    fn deref(&self) -> &[u8] {
        if self.len == 0 {
            return &[];
        }
        // SAFETY: `ptr` maps `len` readable bytes until `drop` unmaps them,
        // and nothing writes through the private read-only mapping.
        unsafe { std::slice::from_raw_parts(self.ptr as *const u8, self.len) }
    }
    #[cfg(not(unix))]
    fn deref(&self) -> &[u8] {
        &self.0
    }
}

#[cfg(unix)]
impl Drop for EntryBytes {
    fn drop(&mut self) {
        if self.len > 0 {
            // SAFETY: unmaps exactly the mapping made in `map`, after every
            // borrow of its bytes has ended (they borrow `self`).
            unsafe {
                libc::munmap(self.ptr, self.len);
            }
        }
    }
}

/// Marks an entry as just used, for eviction (failure only makes it older).
fn touch(path: &Path) {
    if let Ok(file) = std::fs::File::options().append(true).open(path) {
        let _ = file.set_modified(std::time::SystemTime::now());
    }
}

fn warn(code: &'static str, path: &Path, e: &dyn std::fmt::Display) -> Diagnostic {
    let verb = if code == "W0630" { "read" } else { "write" };
    Diagnostic::warning(
        code,
        format!(
            "cannot {verb} the motion-library cache entry {}: {e}",
            path.display()
        ),
    )
    .with_help(
        "the library is read from its BVH files instead; delete the cache folder if this persists",
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::SourceMap;

    /// A folder library of four stdlib clips, and a board that names it.
    fn folder_board(dir: &Path) -> crate::board::Board {
        let clips = dir.join("clips");
        std::fs::create_dir_all(&clips).unwrap();
        for (name, text) in crate::stdlib::MOTIONS.iter().take(4) {
            std::fs::write(clips.join(name), text).unwrap();
        }
        let text = format!(
            "library \"{}\"\nfps 30\ncast {{\n  a: humanoid(height: 1.7m)\n}}\npanel 1s {{\n  a at (0m, 0m)\n}}\n",
            clips.display()
        );
        crate::check::check_text(&dir.join("t.ekonte"), &text)
            .result
            .expect("checks")
            .value
    }

    #[test]
    fn a_folder_library_is_stored_then_read_back_and_a_damaged_entry_is_rebuilt() {
        let dir = tempfile::tempdir().unwrap();
        let board = folder_board(dir.path());
        let cache = Cache::new(dir.path().join("cache"));
        let load = || MotionLibrary::load(&board, Some(&cache), &mut SourceMap::new()).unwrap();
        let first = load();
        assert!(first.warnings.is_empty(), "{:?}", first.warnings);
        let key = first.value.cache_key.clone().expect("stored");
        let entry = LibraryCache::beside(&cache).path(&key);
        assert!(entry.is_file());
        let second = load();
        assert!(second.warnings.is_empty());
        assert_eq!(second.value.cache_key, Some(key.clone()));
        assert_eq!(second.value.library.theta, first.value.library.theta);
        assert_eq!(encode(&second.value), encode(&first.value));
        // A truncated entry is a warning, and the library is loaded from its clips.
        let bytes = std::fs::read(&entry).unwrap();
        std::fs::write(&entry, &bytes[..bytes.len() / 2]).unwrap();
        let third = load();
        assert!(
            third.warnings.iter().any(|w| w.code == "W0630"),
            "{:?}",
            third.warnings
        );
        assert_eq!(third.value.library.theta, first.value.library.theta);
        // …and stored again whole.
        assert_eq!(std::fs::read(&entry).unwrap(), bytes);
        // A changed clip changes the key.
        let clip = dir.path().join("clips").join(crate::stdlib::MOTIONS[0].0);
        let mut text = std::fs::read_to_string(&clip).unwrap();
        text.push('\n');
        std::fs::write(&clip, text).unwrap();
        assert_ne!(load().value.cache_key, Some(key));
    }

    #[cfg(unix)]
    #[test]
    fn a_manifest_gives_the_key_without_hashing_and_an_edit_is_noticed() {
        let dir = tempfile::tempdir().unwrap();
        let clip = dir.path().join("a.bvh");
        std::fs::write(&clip, "HIERARCHY 1").unwrap();
        let files = vec![clip.clone()];
        let cache = LibraryCache {
            dir: dir.path().join("cache"),
        };
        let context = b"context".to_vec();
        let now = std::time::SystemTime::now;
        let later = || now() + 10 * super::super::library_cache_manifest::SETTLED;
        // Just written: hashed, and not recorded.
        let key = cache.key_of_files(&context, &files, now()).unwrap();
        assert_eq!(Some(key.clone()), LibraryKey::of_contents(&context, &files));
        let manifest = Manifest::of(&context, &files).unwrap();
        assert_eq!(manifest.lookup(&cache.dir), None);
        // Settled: recorded.
        assert_eq!(
            cache.key_of_files(&context, &files, later()),
            Some(key.clone())
        );
        assert_eq!(manifest.lookup(&cache.dir), Some(key.clone()));
        // A manifest is trusted only while its entry exists; then the files
        // are not read (a manifest naming another key, with an entry, wins).
        let other = LibraryKey([9; 32]);
        manifest.record(&cache.dir, &other);
        assert_eq!(
            cache.key_of_files(&context, &files, later()),
            Some(key.clone())
        );
        // (that fallback recorded the hashed key again)
        assert_eq!(manifest.lookup(&cache.dir), Some(key.clone()));
        manifest.record(&cache.dir, &other);
        std::fs::write(cache.path(&other), b"entry").unwrap();
        assert_eq!(cache.key_of_files(&context, &files, later()), Some(other));
        // The same length and the modification time set back: still noticed.
        let mtime = std::fs::metadata(&clip).unwrap().modified().unwrap();
        std::thread::sleep(std::time::Duration::from_millis(20));
        std::fs::write(&clip, "HIERARCHY 2").unwrap();
        let file = std::fs::File::options().append(true).open(&clip).unwrap();
        file.set_modified(mtime).unwrap();
        let edited = cache.key_of_files(&context, &files, later()).unwrap();
        assert_ne!(edited, key);
        assert_eq!(Some(edited), LibraryKey::of_contents(&context, &files));
    }

    #[test]
    fn at_most_the_limit_of_libraries_is_kept() {
        let dir = tempfile::tempdir().unwrap();
        let cache = LibraryCache {
            dir: dir.path().to_path_buf(),
        };
        for i in 0..MAX_LIBRARY_CACHE_ENTRIES + 2 {
            let path = dir.path().join(format!("{i:064}.{EXTENSION}"));
            std::fs::write(&path, b"x").unwrap();
            let age = std::time::Duration::from_secs(1000 - i as u64);
            let file = std::fs::File::options().append(true).open(&path).unwrap();
            file.set_modified(std::time::SystemTime::now() - age)
                .unwrap();
        }
        let derived = dir.path().join(format!("{:064}-abc.{DERIVED}", 0));
        std::fs::write(&derived, b"x").unwrap();
        let keep = dir.path().join(format!("{:064}.{EXTENSION}", 99));
        std::fs::write(&keep, b"x").unwrap();
        cache.evict(&keep);
        let left = std::fs::read_dir(dir.path())
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .path()
                    .extension()
                    .is_some_and(|x| x == EXTENSION)
            })
            .count();
        assert_eq!(left, MAX_LIBRARY_CACHE_ENTRIES);
        assert!(keep.is_file());
        assert!(
            !derived.exists(),
            "what was derived from a removed entry goes with it"
        );
        assert!(!dir.path().join(format!("{:064}.{EXTENSION}", 0)).exists());
    }
}
