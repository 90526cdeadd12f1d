//! Reading an input file that may be hostile: only a regular file is read
//! (never a FIFO, a device or a folder, so nothing blocks and `/dev/zero`
//! is not read forever), and never more than a byte limit.
//!
//! The file is opened with `O_NONBLOCK` and checked again once open, so a
//! regular file swapped for a FIFO between the check and the open cannot
//! block the read either.

use std::fmt;
use std::io::Read;
use std::path::Path;

/// Why an input file was not read.
#[derive(Debug)]
pub enum ReadError {
    /// Nothing at the path.
    NotFound,
    /// A symbolic link whose target does not exist.
    DanglingSymlink,
    /// A symbolic link that leads back to itself.
    SymlinkLoop,
    /// Something other than a regular file: a folder, a FIFO, a device, a socket.
    NotRegular(&'static str),
    /// A regular file larger than the limit (its size in bytes).
    TooLarge(u64),
    /// Any other I/O error.
    Io(std::io::Error),
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadError::NotFound => f.write_str("not found"),
            ReadError::DanglingSymlink => f.write_str("a symbolic link to nothing"),
            ReadError::SymlinkLoop => f.write_str("a symbolic link loop"),
            ReadError::NotRegular(kind) => write!(f, "{kind}, not a regular file"),
            ReadError::TooLarge(len) => write!(f, "too large ({len} bytes)"),
            ReadError::Io(e) => write!(f, "{e}"),
        }
    }
}

/// What kind of thing `meta` describes, for a message.
fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    describe_kind(meta.file_type())
}

/// What a file of type `t` that is not a regular file is, in words (“a
/// named pipe (FIFO)”, “a folder”, …).
pub fn describe_kind(t: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a named pipe (FIFO)";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a folder"
    } else {
        "a special file"
    }
}

/// Why `path` cannot be read as a regular file, without opening it; `None`
/// when it is one (following symbolic links).
pub fn check_regular(path: &Path) -> Option<ReadError> {
    match std::fs::metadata(path) {
        Ok(meta) if meta.is_file() => None,
        Ok(meta) => Some(ReadError::NotRegular(kind_of(&meta))),
        Err(e) => Some(classify(path, e)),
    }
}

/// Turns the error of following `path` into a [`ReadError`], telling a
/// dangling link and a link loop from a missing file.
fn classify(path: &Path, e: std::io::Error) -> ReadError {
    // ELOOP: too many levels of symbolic links.
    if e.raw_os_error() == Some(40) {
        return ReadError::SymlinkLoop;
    }
    if e.kind() == std::io::ErrorKind::NotFound {
        return match std::fs::symlink_metadata(path) {
            Ok(m) if m.file_type().is_symlink() => ReadError::DanglingSymlink,
            _ => ReadError::NotFound,
        };
    }
    ReadError::Io(e)
}

/// The regular file at `path`, opened for reading: refused before opening
/// when it is not one, opened with `O_NONBLOCK` (a FIFO swapped in meanwhile
/// cannot block the open) and checked again once open.
pub fn open_regular(path: &Path) -> Result<std::fs::File, ReadError> {
    if let Some(e) = check_regular(path) {
        return Err(e);
    }
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path).map_err(|e| classify(path, e))?;
    let meta = file.metadata().map_err(ReadError::Io)?;
    if !meta.is_file() {
        return Err(ReadError::NotRegular(kind_of(&meta)));
    }
    Ok(file)
}

/// The bytes of the regular file at `path`, at most `max_bytes` of them.
pub fn read_regular(path: &Path, max_bytes: u64) -> Result<Vec<u8>, ReadError> {
    let mut bytes = Vec::new();
    read_regular_into(path, max_bytes, &mut bytes)?;
    Ok(bytes)
}

/// [`read_regular`] into `bytes` (cleared first), so that a caller reading
/// many files can reuse one buffer. The buffer is sized from the file's
/// length up front, so a large file is read in a few calls without copies.
pub fn read_regular_into(
    path: &Path,
    max_bytes: u64,
    bytes: &mut Vec<u8>,
) -> Result<(), ReadError> {
    bytes.clear();
    let file = open_regular(path)?;
    let len = file.metadata().map_err(ReadError::Io)?.len();
    if len > max_bytes {
        return Err(ReadError::TooLarge(len));
    }
    bytes.reserve(usize::try_from(len).unwrap_or(0).saturating_add(1));
    file.take(max_bytes.saturating_add(1))
        .read_to_end(bytes)
        .map_err(ReadError::Io)?;
    if bytes.len() as u64 > max_bytes {
        return Err(ReadError::TooLarge(bytes.len() as u64));
    }
    Ok(())
}

impl From<ReadError> for std::io::Error {
    /// An I/O error whose text is the reason (a missing file keeps the
    /// `NotFound` kind).
    fn from(e: ReadError) -> std::io::Error {
        match e {
            ReadError::Io(e) => e,
            ReadError::NotFound => std::io::Error::from(std::io::ErrorKind::NotFound),
            other => std::io::Error::other(other.to_string()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_regular_files_are_read() {
        let dir = std::env::temp_dir().join(format!("ekonte-input-file-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("a.txt");
        std::fs::write(&file, "hello").unwrap();
        assert_eq!(read_regular(&file, 5).unwrap(), b"hello");
        assert!(matches!(
            read_regular(&file, 4),
            Err(ReadError::TooLarge(5))
        ));
        assert!(matches!(
            read_regular(&dir, 10),
            Err(ReadError::NotRegular("a folder"))
        ));
        assert!(matches!(
            read_regular(Path::new("/dev/zero"), 10),
            Err(ReadError::NotRegular("a character device"))
        ));
        assert!(matches!(
            read_regular(&dir.join("none"), 10),
            Err(ReadError::NotFound)
        ));
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(dir.join("none"), dir.join("dangling")).unwrap();
            assert!(matches!(
                read_regular(&dir.join("dangling"), 10),
                Err(ReadError::DanglingSymlink)
            ));
            std::os::unix::fs::symlink(dir.join("loop"), dir.join("loop")).unwrap();
            assert!(matches!(
                read_regular(&dir.join("loop"), 10),
                Err(ReadError::SymlinkLoop)
            ));
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
