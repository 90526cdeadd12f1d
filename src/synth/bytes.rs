//! A little-endian byte writer and a bounds-checked reader, for the binary
//! cache of retargeted libraries ([`super::library_codec`]).
//!
//! The reader never trusts a length it reads: every count is checked
//! against the bytes that remain before anything is allocated, and every
//! float must be finite, so a damaged or forged file gives an error, never
//! a panic or a huge allocation.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use ndarray::Array2;

/// Why bytes could not be decoded.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Bad(pub &'static str);

impl std::fmt::Display for Bad {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.0)
    }
}

/// Appends values to a byte buffer.
#[derive(Debug, Default)]
pub struct Writer {
    /// The bytes written so far.
    pub bytes: Vec<u8>,
}

impl Writer {
    /// A `u64`.
    pub fn u64(&mut self, v: u64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    /// A `usize`, as a `u64`.
    pub fn usize(&mut self, v: usize) {
        self.u64(v as u64);
    }
    /// An `f64`, bit for bit.
    pub fn f64(&mut self, v: f64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    /// A byte.
    pub fn u8(&mut self, v: u8) {
        self.bytes.push(v);
    }
    /// Bytes, after their length.
    pub fn blob(&mut self, v: &[u8]) {
        self.usize(v.len());
        self.bytes.extend_from_slice(v);
    }
    /// A string.
    pub fn str(&mut self, v: &str) {
        self.blob(v.as_bytes());
    }
    /// An optional string.
    pub fn opt_str(&mut self, v: Option<&str>) {
        match v {
            None => self.u8(0),
            Some(s) => {
                self.u8(1);
                self.str(s);
            }
        }
    }
    /// Floats, after their count.
    pub fn f64s(&mut self, v: impl ExactSizeIterator<Item = f64>) {
        self.usize(v.len());
        self.bytes.reserve(8 * v.len());
        for x in v {
            self.f64(x);
        }
    }
    /// Vectors, after their count.
    pub fn vec3s(&mut self, v: &[Vector3<f64>]) {
        self.f64s(
            v.iter()
                .flat_map(|p| [p.x, p.y, p.z])
                .collect::<Vec<_>>()
                .into_iter(),
        );
    }
    /// Unit quaternions (i, j, k, w), after their count.
    pub fn quats(&mut self, v: &[UnitQuaternion<f64>]) {
        self.usize(v.len());
        self.bytes.reserve(32 * v.len());
        for q in v {
            for c in q.coords.iter() {
                self.f64(*c);
            }
        }
    }
    /// A matrix: rows, columns, then the entries row by row.
    pub fn array2(&mut self, a: &Array2<f64>) {
        self.usize(a.nrows());
        self.usize(a.ncols());
        self.bytes.reserve(8 * a.len());
        for v in a.iter() {
            self.f64(*v);
        }
    }
}

/// Reads values back from bytes a [`Writer`] wrote.
#[derive(Debug)]
pub struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    /// A reader at the start of `bytes`.
    pub fn new(bytes: &'a [u8]) -> Reader<'a> {
        Reader { bytes }
    }

    /// Whether every byte was read.
    pub fn at_end(&self) -> bool {
        self.bytes.is_empty()
    }

    /// The next `n` bytes.
    pub fn take(&mut self, n: usize) -> Result<&'a [u8], Bad> {
        if n > self.bytes.len() {
            return Err(Bad("the entry ends early"));
        }
        let (head, rest) = self.bytes.split_at(n);
        self.bytes = rest;
        Ok(head)
    }

    /// A `u64`.
    pub fn u64(&mut self) -> Result<u64, Bad> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    /// A `usize`.
    pub fn usize(&mut self) -> Result<usize, Bad> {
        usize::try_from(self.u64()?).map_err(|_| Bad("a count is too large"))
    }
    /// A count of items of `size` bytes each that the rest can hold.
    pub fn count(&mut self, size: usize) -> Result<usize, Bad> {
        let n = self.usize()?;
        if n.checked_mul(size.max(1))
            .is_none_or(|b| b > self.bytes.len())
        {
            return Err(Bad("a count is larger than the entry"));
        }
        Ok(n)
    }
    /// A byte.
    pub fn u8(&mut self) -> Result<u8, Bad> {
        Ok(self.take(1)?[0])
    }
    /// A flag written as 0 or 1.
    pub fn bool(&mut self) -> Result<bool, Bad> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(Bad("a flag is neither 0 nor 1")),
        }
    }
    /// A finite `f64`.
    pub fn f64(&mut self) -> Result<f64, Bad> {
        finite(f64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    /// Bytes written by [`Writer::blob`].
    pub fn blob(&mut self) -> Result<&'a [u8], Bad> {
        let n = self.count(1)?;
        self.take(n)
    }
    /// A string.
    pub fn str(&mut self) -> Result<String, Bad> {
        String::from_utf8(self.blob()?.to_vec()).map_err(|_| Bad("a name is not UTF-8"))
    }
    /// An optional string.
    pub fn opt_str(&mut self) -> Result<Option<String>, Bad> {
        Ok(if self.bool()? {
            Some(self.str()?)
        } else {
            None
        })
    }
    /// Finite floats.
    pub fn f64s(&mut self) -> Result<Vec<f64>, Bad> {
        let n = self.count(8)?;
        floats(self.take(8 * n)?)
    }
    /// Vectors.
    pub fn vec3s(&mut self) -> Result<Vec<Vector3<f64>>, Bad> {
        let n = self.count(8)?;
        if n % 3 != 0 {
            return Err(Bad("a list of vectors is not a multiple of three"));
        }
        let mut out: Vec<Vector3<f64>> = roomy(n / 3);
        out.extend(
            self.take(8 * n)?
                .chunks_exact(24)
                .map(|c| Vector3::new(le(&c[..8]), le(&c[8..16]), le(&c[16..]))),
        );
        if out.iter().all(|v| v.iter().all(|x| x.is_finite())) {
            Ok(out)
        } else {
            Err(Bad("a number is not finite"))
        }
    }
    /// Unit quaternions; each must have a norm within 1e-9 of 1 (which
    /// also refuses NaN and infinities).
    pub fn quats(&mut self) -> Result<Vec<UnitQuaternion<f64>>, Bad> {
        let n = self.count(32)?;
        let mut out: Vec<UnitQuaternion<f64>> = roomy(n);
        out.extend(self.take(32 * n)?.chunks_exact(32).map(|c| {
            UnitQuaternion::new_unchecked(Quaternion::new(
                le(&c[24..]),
                le(&c[..8]),
                le(&c[8..16]),
                le(&c[16..24]),
            ))
        }));
        if out.iter().all(|q| (q.norm_squared() - 1.0).abs() <= 1e-9) {
            Ok(out)
        } else {
            Err(Bad("a rotation is not a unit quaternion"))
        }
    }
    /// A matrix written by [`Writer::array2`].
    pub fn array2(&mut self) -> Result<Array2<f64>, Bad> {
        let rows = self.usize()?;
        let cols = self.usize()?;
        let len = rows
            .checked_mul(cols)
            .filter(|&n| n.checked_mul(8).is_some_and(|b| b <= self.bytes.len()))
            .ok_or(Bad("a matrix is larger than the entry"))?;
        let flat = floats(self.take(8 * len)?)?;
        Array2::from_shape_vec((rows, cols), flat).map_err(|_| Bad("a matrix has a bad shape"))
    }
}

/// An empty vector with room for `n` items; a large one is asked to be
/// backed by huge pages, which makes filling it fault a few hundred times
/// instead of thousands (a library entry holds some 50 MB).
pub fn roomy<T>(n: usize) -> Vec<T> {
    let mut v = Vec::with_capacity(n);
    advise_huge_pages(&mut v);
    v
}

/// Advises the kernel to back the buffer of `v` with huge pages (Linux;
/// elsewhere, or for small buffers, nothing happens). Only advice: the
/// contents and the results do not depend on it.
pub fn advise_huge_pages<T>(v: &mut Vec<T>) {
    #[cfg(target_os = "linux")]
    {
        const HUGE: usize = 2 * 1024 * 1024;
        let bytes = v.capacity() * std::mem::size_of::<T>();
        if bytes < 2 * HUGE {
            return;
        }
        let start = v.as_mut_ptr() as usize;
        let aligned = start.next_multiple_of(HUGE);
        let end = (start + bytes) / HUGE * HUGE;
        if end > aligned {
            // SAFETY: madvise only advises on pages of this vector's own
            // allocation; MADV_HUGEPAGE changes no contents.
            unsafe {
                libc::madvise(
                    aligned as *mut libc::c_void,
                    end - aligned,
                    libc::MADV_HUGEPAGE,
                );
            }
        }
    }
}

fn le(b: &[u8]) -> f64 {
    f64::from_le_bytes(b.try_into().expect("8 bytes"))
}

fn finite(v: f64) -> Result<f64, Bad> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Bad("a number is not finite"))
    }
}

fn floats(bytes: &[u8]) -> Result<Vec<f64>, Bad> {
    let mut out: Vec<f64> = roomy(bytes.len() / 8);
    out.extend(bytes.chunks_exact(8).map(le));
    if out.iter().all(|v| v.is_finite()) {
        Ok(out)
    } else {
        Err(Bad("a number is not finite"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_round_trip_bit_for_bit() {
        let mut w = Writer::default();
        w.str("hip");
        w.opt_str(None);
        w.opt_str(Some("walk"));
        w.f64(0.1);
        w.vec3s(&[Vector3::new(1.0, -0.0, 5e-324)]);
        let q = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
        w.quats(&[q]);
        let a = Array2::from_shape_fn((3, 2), |(i, j)| i as f64 / 3.0 + j as f64);
        w.array2(&a);
        let mut r = Reader::new(&w.bytes);
        assert_eq!(r.str().unwrap(), "hip");
        assert_eq!(r.opt_str().unwrap(), None);
        assert_eq!(r.opt_str().unwrap().as_deref(), Some("walk"));
        assert_eq!(r.f64().unwrap().to_bits(), 0.1f64.to_bits());
        let v = r.vec3s().unwrap();
        assert_eq!(v[0].y.to_bits(), (-0.0f64).to_bits());
        assert_eq!(r.quats().unwrap()[0], q);
        assert_eq!(r.array2().unwrap(), a);
        assert!(r.at_end());
    }

    #[test]
    fn damaged_bytes_are_errors_not_panics() {
        let mut w = Writer::default();
        w.u64(u64::MAX);
        assert!(Reader::new(&w.bytes).f64s().is_err());
        assert!(Reader::new(&w.bytes).array2().is_err());
        assert!(Reader::new(&w.bytes[..3]).u64().is_err());
        let mut w = Writer::default();
        w.f64s([f64::NAN].into_iter());
        assert!(Reader::new(&w.bytes).f64s().is_err());
        let mut w = Writer::default();
        w.quats(&[UnitQuaternion::identity()]);
        let n = w.bytes.len();
        w.bytes[n - 8..].copy_from_slice(&2.0f64.to_le_bytes());
        assert!(Reader::new(&w.bytes).quats().is_err());
    }
}
