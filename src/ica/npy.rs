//! Reading and writing 2-D float64 `.npy` files (NumPy's array format).
//!
//! The header is checked against the file size before any data is read,
//! so a hostile header cannot make us allocate more than the file holds.

use crate::diag::Diagnostic;
use ndarray::{Array2, ArrayView2, ShapeBuilder};
use ndarray_npy::npy::header::Header;
use ndarray_npy::{ReadableElement, WriteNpyExt};
use std::fs::File;
use std::io::{BufReader, Read, Seek, Write};
use std::path::Path;

/// Why a `.npy` file could not be read.
#[derive(Debug, Clone, PartialEq)]
pub enum NpyError {
    /// The file could not be opened or read (an I/O problem, code E0620).
    Io(Diagnostic),
    /// The file was read but is not a 2-D float64 array (bad data, E0621–E0624).
    Format(Diagnostic),
}

impl NpyError {
    /// The diagnostic, whatever the kind.
    pub fn diagnostic(&self) -> &Diagnostic {
        match self {
            NpyError::Io(d) | NpyError::Format(d) => d,
        }
    }
}

/// Reads a 2-D float64 array (little- or big-endian, C or Fortran order).
pub fn read_matrix(path: &Path) -> Result<Array2<f64>, NpyError> {
    let shown = path.display();
    let io = |e: std::io::Error| {
        NpyError::Io(Diagnostic::error(
            "E0620",
            format!("cannot read {shown}: {e}"),
        ))
    };
    let format =
        |code, what: String| NpyError::Format(Diagnostic::error(code, format!("{shown}: {what}")));
    let file = File::open(path).map_err(io)?;
    let metadata = file.metadata().map_err(io)?;
    if metadata.is_dir() {
        return Err(io(std::io::Error::other("it is a directory")));
    }
    let size = metadata.len();
    let mut reader = BufReader::new(file);
    let header = Header::from_reader(&mut reader)
        .map_err(|e| format("E0621", format!("not a valid .npy file ({e})")))?;
    let data_bytes = size.saturating_sub(reader.stream_position().map_err(io)?);
    // With no data to read, the element reader only checks the descriptor.
    if let Err(e) = f64::read_to_end_exact_vec(std::io::empty(), &header.type_descriptor, 0) {
        return Err(format(
            "E0624",
            format!("expected float64 data (descriptor '<f8'), {e}"),
        ));
    }
    let &[rows, cols] = header.shape.as_slice() else {
        return Err(format(
            "E0622",
            format!("expected a 2-D array, found shape {:?}", header.shape),
        ));
    };
    let len = rows
        .checked_mul(cols)
        .filter(|len| len.checked_mul(8).is_some_and(|bytes| bytes as u64 == data_bytes))
        .ok_or_else(|| {
            format(
                "E0623",
                format!("the header promises {rows} × {cols} values but the file holds {data_bytes} bytes of data"),
            )
        })?;
    let data =
        f64::read_to_end_exact_vec(reader.by_ref(), &header.type_descriptor, len).map_err(|e| {
            match e {
                ndarray_npy::ReadDataError::Io(e) => io(e),
                other => format(
                    "E0623",
                    format!("the data does not match the header ({other})"),
                ),
            }
        })?;
    let shape = (rows, cols).set_f(header.layout.is_fortran());
    Ok(Array2::from_shape_vec(shape, data).expect("length checked above"))
}

/// Writes a 2-D float64 array atomically: to a temporary file in the same
/// folder, then renamed over `path`. Errors are I/O errors (E0625).
pub fn write_matrix(path: &Path, matrix: ArrayView2<f64>) -> Result<(), Diagnostic> {
    let fail = |e: &dyn std::fmt::Display| {
        Diagnostic::error("E0625", format!("cannot write {}: {e}", path.display()))
    };
    crate::disk::write_with(path, |w| {
        matrix
            .as_standard_layout()
            .write_npy(&mut *w)
            .map_err(std::io::Error::other)?;
        w.flush()
    })
    .map_err(|e| fail(&e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::array;

    fn temp_dir(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("ekonte-npy-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn round_trips_c_and_fortran_order() {
        let dir = temp_dir("rt");
        let m = array![[1.0, -2.5, 3.0], [f64::MIN_POSITIVE, 5.0, -0.0]];
        let p = dir.join("m.npy");
        write_matrix(&p, m.view()).unwrap();
        let back = read_matrix(&p).unwrap();
        assert_eq!(back, m);
        let f = m.t().as_standard_layout().to_owned().reversed_axes();
        assert!(f.t().is_standard_layout());
        let mut file = File::create(dir.join("f.npy")).unwrap();
        f.write_npy(&mut file).unwrap();
        assert_eq!(read_matrix(&dir.join("f.npy")).unwrap(), m);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn bad_files_are_diagnosed() {
        let dir = temp_dir("bad");
        let missing = read_matrix(&dir.join("nope.npy")).unwrap_err();
        assert!(
            matches!(&missing, NpyError::Io(d) if d.code == "E0620" && d.message.contains("nope.npy"))
        );
        std::fs::write(dir.join("junk.npy"), b"hello, not numpy").unwrap();
        assert_eq!(
            read_matrix(&dir.join("junk.npy"))
                .unwrap_err()
                .diagnostic()
                .code,
            "E0621"
        );
        let v = ndarray::arr1(&[1.0f64, 2.0]);
        v.write_npy(File::create(dir.join("1d.npy")).unwrap())
            .unwrap();
        assert_eq!(
            read_matrix(&dir.join("1d.npy"))
                .unwrap_err()
                .diagnostic()
                .code,
            "E0622"
        );
        let mut m = Vec::new();
        array![[1.0f64, 2.0], [3.0, 4.0]].write_npy(&mut m).unwrap();
        m.truncate(m.len() - 3);
        std::fs::write(dir.join("short.npy"), &m).unwrap();
        assert_eq!(
            read_matrix(&dir.join("short.npy"))
                .unwrap_err()
                .diagnostic()
                .code,
            "E0623"
        );
        let i = array![[1i64, 2], [3, 4]];
        i.write_npy(File::create(dir.join("i64.npy")).unwrap())
            .unwrap();
        assert_eq!(
            read_matrix(&dir.join("i64.npy"))
                .unwrap_err()
                .diagnostic()
                .code,
            "E0624"
        );
        // A header that promises far more data than the file holds.
        let mut bytes = Vec::new();
        array![[1.0f64]].write_npy(&mut bytes).unwrap();
        let (from, to) = (&b"(1, 1)}          "[..], &b"(99999999999, 9)}"[..]);
        let at = bytes.windows(from.len()).position(|w| w == from).unwrap();
        let mut forged = bytes.clone();
        forged.splice(at..at + from.len(), to.iter().copied());
        assert_eq!(forged.len(), bytes.len(), "the header keeps its length");
        std::fs::write(dir.join("huge.npy"), forged).unwrap();
        assert_eq!(
            read_matrix(&dir.join("huge.npy"))
                .unwrap_err()
                .diagnostic()
                .code,
            "E0623"
        );
        std::fs::remove_dir_all(dir).unwrap();
    }
}
