//! Reading sources: only regular files, never a FIFO (which would block
//! forever), a device (`/dev/zero` never ends) or a folder.

use std::fs::File;
use std::io::Read;
use std::path::Path;

/// Opens `path` for reading if it is a regular file (after following
/// symbolic links), through [`crate::input_file::open_regular`]: opened
/// without blocking and checked once open, so a FIFO put in its place
/// between a check and the open cannot block the reader. What is not a
/// regular file (a FIFO, a device, a folder, a dangling link or a link
/// loop) is an error that names it.
pub fn open_regular(path: &Path) -> std::io::Result<File> {
    use crate::input_file::ReadError;
    crate::input_file::open_regular(path).map_err(|e| match e {
        ReadError::Io(e) => e,
        ReadError::NotFound => std::io::Error::new(std::io::ErrorKind::NotFound, "not found"),
        other => std::io::Error::new(std::io::ErrorKind::InvalidInput, format!("it is {other}")),
    })
}

/// The bytes of the regular file at `path`, at most `limit + 1` of them (so
/// that a caller can tell a file over the limit from one at it).
pub fn read_regular(path: &Path, limit: usize) -> std::io::Result<Vec<u8>> {
    let mut buf = Vec::new();
    open_regular(path)?
        .take(limit as u64 + 1)
        .read_to_end(&mut buf)?;
    Ok(buf)
}

/// The error for something that is not a regular file, naming what it is.
pub(crate) fn not_a_file(kind: std::fs::FileType) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        format!("it is {}, not a regular file", describe(kind)),
    )
}

/// What a file that is not a regular file is, in words.
pub(crate) fn describe(kind: std::fs::FileType) -> &'static str {
    crate::input_file::describe_kind(kind)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regular_files_are_read_folders_and_devices_are_refused() {
        let bytes = read_regular(Path::new("Cargo.toml"), 10).unwrap();
        assert_eq!(bytes.len(), 11, "one byte past the limit");
        let e = read_regular(Path::new("src"), 10).unwrap_err();
        assert!(e.to_string().contains("a folder"), "{e}");
        #[cfg(unix)]
        {
            let e = read_regular(Path::new("/dev/zero"), 10).unwrap_err();
            assert!(e.to_string().contains("device"), "{e}");
        }
    }
}
