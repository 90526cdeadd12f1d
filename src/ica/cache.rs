//! An on-disk cache of fitted feature spaces, keyed by a blake3 hash of the
//! input matrix and the settings, so an unchanged library is never refitted.
//!
//! One JSON file per entry, `<key>.json`, holding a format tag, a version,
//! the key and the space. serde_json's `float_roundtrip` makes every f64
//! come back bit for bit. Files are written to a temporary name in the same
//! folder and renamed, so a reader never sees half an entry.

use super::{FeatureSpace, IcaSettings};
use crate::diag::{Diagnostic, Diagnostics, Warned};
use crate::disk::write_with;
use crate::input_file::{read_regular, ReadError};
use crate::limits::MAX_CACHE_ENTRY_BYTES;
use ndarray::ArrayView2;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The version of the cache format and of the fitting algorithm; bump it
/// whenever either changes so that old entries miss.
pub const FORMAT_VERSION: u32 = 2;
const FORMAT_TAG: &str = "ekonte-ica-feature-space";

/// The content hash naming one cache entry (64 hex digits).
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct CacheKey(
    /// The hash in lowercase hexadecimal, also the entry's file stem.
    pub String,
);

impl CacheKey {
    /// The key of fitting `data` with `settings`: blake3 over the format
    /// version, the crate version, the shape, every value's bits in row-major
    /// order and the settings as JSON.
    pub fn new(data: ArrayView2<f64>, settings: &IcaSettings) -> CacheKey {
        let mut h = blake3::Hasher::new();
        h.update(FORMAT_TAG.as_bytes());
        h.update(&FORMAT_VERSION.to_le_bytes());
        h.update(env!("CARGO_PKG_VERSION").as_bytes());
        h.update(&(data.nrows() as u64).to_le_bytes());
        h.update(&(data.ncols() as u64).to_le_bytes());
        let mut buffer = Vec::with_capacity(8 * 1024);
        for row in data.rows() {
            for v in row {
                buffer.extend_from_slice(&v.to_le_bytes());
            }
            if buffer.len() >= 8 * 1024 - 8 * data.ncols() {
                h.update(&buffer);
                buffer.clear();
            }
        }
        h.update(&buffer);
        h.update(
            serde_json::to_string(settings)
                .expect("settings serialise")
                .as_bytes(),
        );
        CacheKey(h.finalize().to_hex().to_string())
    }
}

/// One cache file.
#[derive(Serialize, Deserialize)]
struct Entry {
    format: String,
    version: u32,
    key: CacheKey,
    space: FeatureSpace,
}

/// Whether [`Cache::fit`] found the space in the cache.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lookup {
    /// Loaded from the cache.
    Hit,
    /// Fitted (and stored, unless storing failed with a warning).
    Miss,
}

/// A folder of cached feature spaces.
#[derive(Debug, Clone)]
pub struct Cache {
    dir: PathBuf,
}

impl Cache {
    /// A cache in `dir` (created when the first entry is stored).
    pub fn new(dir: impl Into<PathBuf>) -> Cache {
        Cache { dir: dir.into() }
    }

    /// The folder the entries are kept in (other caches keep theirs beside).
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn path(&self, key: &CacheKey) -> PathBuf {
        self.dir.join(format!("{}.json", key.0))
    }

    /// The space stored under `key`: `Ok(None)` when there is none (or it
    /// was written by another format version), a warning W0620 when the
    /// entry exists but cannot be read: it is not a regular file (a FIFO,
    /// `/dev/zero`), is larger than [`MAX_CACHE_ENTRY_BYTES`], or does not
    /// hold a consistent space. Only the regular file is read, and at most
    /// the limit, so a hostile entry can neither block nor fill memory.
    pub fn load(&self, key: &CacheKey) -> Result<Option<FeatureSpace>, Diagnostic> {
        let path = self.path(key);
        let text = match read_regular(&path, MAX_CACHE_ENTRY_BYTES) {
            Ok(text) => text,
            Err(ReadError::NotFound) => return Ok(None),
            Err(e) => return Err(warn("W0620", &path, &e)),
        };
        #[derive(Deserialize)]
        struct Version {
            format: String,
            version: u32,
        }
        let v: Version = serde_json::from_slice(&text).map_err(|e| warn("W0620", &path, &e))?;
        if v.format != FORMAT_TAG || v.version != FORMAT_VERSION {
            return Ok(None);
        }
        let entry: Entry = serde_json::from_slice(&text).map_err(|e| warn("W0620", &path, &e))?;
        if entry.key != *key {
            return Ok(None);
        }
        if !entry.space.is_consistent() {
            return Err(warn(
                "W0620",
                &path,
                &"the stored matrices do not fit together",
            ));
        }
        Ok(Some(entry.space))
    }

    /// Stores `space` under `key`, atomically; a warning W0621 when it cannot.
    pub fn store(&self, key: &CacheKey, space: &FeatureSpace) -> Result<(), Diagnostic> {
        let path = self.path(key);
        let entry = Entry {
            format: FORMAT_TAG.into(),
            version: FORMAT_VERSION,
            key: key.clone(),
            space: space.clone(),
        };
        std::fs::create_dir_all(&self.dir).map_err(|e| warn("W0621", &path, &e))?;
        write_with(&path, |w| {
            serde_json::to_writer(&mut *w, &entry)?;
            w.flush()
        })
        .map_err(|e| warn("W0621", &path, &e))
    }

    /// The feature space of `data` with `settings`, from the cache when it is
    /// there, else fitted and stored. Cache trouble only adds warnings.
    pub fn fit(
        &self,
        data: ArrayView2<f64>,
        settings: &IcaSettings,
    ) -> Result<Warned<(FeatureSpace, Lookup)>, Diagnostics> {
        let key = CacheKey::new(data, settings);
        let mut warnings = Vec::new();
        match self.load(&key) {
            Ok(Some(space)) if !space.fits(data) => warnings.push(warn(
                "W0620",
                &self.path(&key),
                &"the stored space is not the one fitted on this data",
            )),
            Ok(Some(space)) => {
                return Ok(Warned {
                    value: (space, Lookup::Hit),
                    warnings,
                })
            }
            Ok(None) => {}
            Err(w) => warnings.push(w),
        }
        let fitted = FeatureSpace::fit(data, settings)?;
        warnings.extend(fitted.warnings);
        if let Err(w) = self.store(&key, &fitted.value) {
            warnings.push(w);
        }
        Ok(Warned {
            value: (fitted.value, Lookup::Miss),
            warnings,
        })
    }
}

fn warn(code: &'static str, path: &Path, e: &dyn std::fmt::Display) -> Diagnostic {
    let verb = if code == "W0620" { "read" } else { "write" };
    Diagnostic::warning(
        code,
        format!("cannot {verb} the ICA cache entry {}: {e}", path.display()),
    )
    .with_help("the feature space is fitted anew; delete the cache folder if this persists")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ica::ComponentRule;
    use ndarray::Array2;

    #[test]
    fn keys_change_with_data_and_settings() {
        let data = Array2::from_shape_fn((20, 3), |(i, j)| (i * 3 + j) as f64);
        let s = IcaSettings::default();
        let k = CacheKey::new(data.view(), &s);
        assert_eq!(k, CacheKey::new(data.view(), &s));
        let fortran = data.t().as_standard_layout().into_owned().reversed_axes();
        assert!(!fortran.is_standard_layout());
        assert_eq!(
            k,
            CacheKey::new(fortran.view(), &s),
            "layout does not matter"
        );
        let mut other = data.clone();
        other[[19, 2]] += 1e-12;
        assert_ne!(k, CacheKey::new(other.view(), &s));
        assert_ne!(k, CacheKey::new(data.view(), &IcaSettings { seed: 1, ..s }));
        assert_ne!(
            k,
            CacheKey::new(
                data.view(),
                &IcaSettings {
                    components: ComponentRule::Fixed(2),
                    ..s
                }
            )
        );
        assert_ne!(k, CacheKey::new(data.slice(ndarray::s![..19, ..]), &s));
    }

    #[test]
    fn json_round_trips_awkward_floats_exactly() {
        let values = [
            0.1,
            -0.0,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            1.0 / 3.0,
            123456.789e-300,
            std::f64::consts::PI,
        ];
        let text = serde_json::to_string(&values).unwrap();
        let back: Vec<f64> = serde_json::from_str(&text).unwrap();
        for (a, b) in values.iter().zip(&back) {
            assert_eq!(a.to_bits(), b.to_bits(), "{a} came back as {b}");
        }
    }
}
