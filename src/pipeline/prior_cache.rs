//! The pose prior of a cached motion library, stored beside the library's
//! entry ([`LibraryCache::store_derived`]) so that a build does not walk
//! every clip's frames again to fit it.

use crate::lift::{LiftSkeleton, PosePrior, PriorOptions};
use crate::synth::bytes::{Bad, Reader, Writer};
use crate::synth::library_cache::{LibraryCache, LibraryKey};
use nalgebra::{DMatrix, DVector, Vector3};

/// What the prior depends on besides the library: the joint tree, the
/// sampling stride and the prior's options.
fn description(skeleton: &LiftSkeleton, stride: usize, options: &PriorOptions) -> Vec<u8> {
    format!(
        "pose-prior-1 {skeleton:?} {stride} {}",
        serde_json::to_string(options).unwrap_or_default()
    )
    .into_bytes()
}

/// The prior stored for the library of `key`, when one is there and reads
/// back whole; warnings of unreadable entries are dropped (the prior is
/// then fitted again, which is what would happen without a cache).
pub fn load(
    cache: &LibraryCache,
    key: &LibraryKey,
    skeleton: &LiftSkeleton,
    stride: usize,
    options: &PriorOptions,
) -> Option<PosePrior> {
    let what = description(skeleton, stride, options);
    let bytes = cache.load_derived(key, &what).ok()??;
    decode(&bytes).ok()
}

/// Stores `prior` for the library of `key` (failures only mean it is
/// fitted again next time).
pub fn store(
    cache: &LibraryCache,
    key: &LibraryKey,
    skeleton: &LiftSkeleton,
    stride: usize,
    options: &PriorOptions,
    prior: &PosePrior,
) {
    let what = description(skeleton, stride, options);
    let _ = cache.store_derived(key, &what, &encode(prior));
}

fn encode(p: &PosePrior) -> Vec<u8> {
    let mut w = Writer::default();
    w.usize(p.bones.len());
    for &b in &p.bones {
        w.usize(b);
    }
    w.f64s(p.mean.iter().copied().collect::<Vec<_>>().into_iter());
    w.usize(p.whiten.nrows());
    w.f64s(p.whiten.iter().copied().collect::<Vec<_>>().into_iter());
    w.usize(p.library.len());
    for pose in &p.library {
        w.vec3s(pose);
    }
    w.bytes
}

fn decode(bytes: &[u8]) -> Result<PosePrior, Bad> {
    let mut r = Reader::new(bytes);
    let n = r.count(8)?;
    let bones = (0..n).map(|_| r.usize()).collect::<Result<Vec<_>, _>>()?;
    let mean = DVector::from_vec(r.f64s()?);
    let rows = r.usize()?;
    let flat = r.f64s()?;
    if rows == 0 || flat.len() % rows != 0 || flat.len() / rows != mean.len() {
        return Err(Bad("the whitening matrix does not fit the mean"));
    }
    let whiten = DMatrix::from_vec(rows, flat.len() / rows, flat);
    let poses = r.count(8)?;
    let library: Vec<Vec<Vector3<f64>>> =
        (0..poses).map(|_| r.vec3s()).collect::<Result<_, _>>()?;
    let joints = library.first().map_or(0, Vec::len);
    if !r.at_end()
        || mean.len() != 3 * bones.len()
        || library.iter().any(|p| p.len() != joints)
        || bones.iter().any(|&b| b >= joints)
    {
        return Err(Bad("the prior's parts do not fit together"));
    }
    Ok(PosePrior::from_parts(bones, mean, whiten, library))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_prior_round_trips_and_damage_is_refused() {
        let prior = PosePrior::from_parts(
            vec![1, 2],
            DVector::from_vec(vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6]),
            DMatrix::from_fn(6, 6, |i, j| (i * 6 + j) as f64 / 7.0),
            vec![vec![Vector3::new(0.0, 1.0, 2.0); 3]; 4],
        );
        let bytes = encode(&prior);
        assert_eq!(decode(&bytes).unwrap(), prior);
        assert!(decode(&bytes[..bytes.len() - 1]).is_err());
        let mut wrong = bytes.clone();
        wrong[8] = 9; // the first bone names a joint the poses lack
        assert!(decode(&wrong).is_err());
    }
}
