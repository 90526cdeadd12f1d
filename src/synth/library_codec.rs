//! A [`MotionLibrary`] (less its origin) as bytes and back, bit for bit,
//! for the on-disk library cache ([`super::library_cache`]).
//!
//! Decoding checks what the rest of ekonte assumes of a library: every
//! number finite, every rotation a unit quaternion, joints listed parents
//! first, each clip's frames and θ rows agreeing, the database's matrices
//! of the feature space's shape and the feature space consistent. What
//! fails is an error, so a damaged entry is rebuilt instead of used.

use super::bytes::{Bad, Reader, Writer};
use super::contact::Leg;
use super::library::{LibraryOrigin, MotionLibrary};
use super::library_cache::LibraryKey;
use super::matching::{pose_features, DbClip, MotionDatabase, ROOT_RATES};
use super::root::RootState;
use crate::ica::FeatureSpace;
use crate::mocap::clip::{Channel, ClipJoint, ClipSkeleton};
use crate::mocap::labels::Labels;
use crate::mocap::posture::PostureSpace;
use crate::mocap::{Clip, Library, LibraryClip};
use nalgebra::Vector2;
use ndarray::Array2;
use std::path::PathBuf;

/// The bytes of `lib`, or `None` when its parts do not have the shape
/// decoding expects (the database's θ must be the library's).
pub fn encode(lib: &MotionLibrary) -> Option<Vec<u8>> {
    let library = &lib.library;
    let db = &lib.all;
    if db.clips.len() != library.clips.len()
        || db
            .clips
            .iter()
            .enumerate()
            .any(|(c, d)| d.theta != library.clip_theta(c))
    {
        return None;
    }
    let mut w = Writer::default();
    w.f64(lib.height);
    w.u64(u64::from(lib.fps));
    w.f64(lib.floor);
    match lib.legs {
        None => w.u8(0),
        Some(legs) => {
            w.u8(1);
            for l in legs {
                for j in [l.hip, l.knee, l.ankle, l.toe] {
                    w.usize(j);
                }
            }
        }
    }
    posture(&mut w, &library.posture);
    // Three sections, each after its length, so that decoding can share
    // them out: θ, the clips, the database.
    let mut theta = Writer::default();
    theta.array2(&library.theta);
    w.blob(&theta.bytes);
    w.blob(&clips_section(library));
    w.blob(&database_section(db)?);
    Some(w.bytes)
}

/// The bone lengths and the clips of a library.
fn clips_section(library: &Library) -> Vec<u8> {
    let mut w = Writer::default();
    w.usize(library.proportions.bones.len());
    for bone in &library.proportions.bones {
        match bone {
            None => w.u8(0),
            Some(length) => {
                w.u8(1);
                w.f64(*length);
            }
        }
    }
    w.usize(library.clips.len());
    for c in &library.clips {
        w.str(&c.name);
        w.blob(path_bytes(&c.path).as_ref());
        w.opt_str(c.labels.content.as_deref());
        w.opt_str(c.labels.style.as_deref());
        w.str(&c.map);
        w.usize(c.frames.start);
        w.usize(c.frames.end);
        clip(&mut w, &c.clip);
    }
    w.bytes
}

/// The motion database less its clips' θ (the library's own rows).
fn database_section(db: &MotionDatabase) -> Option<Vec<u8>> {
    let mut w = Writer::default();
    posture(&mut w, &db.posture);
    w.blob(&serde_json::to_vec(&db.features).ok()?);
    w.usize(db.legs.len());
    for &l in &db.legs {
        w.usize(l);
    }
    for d in &db.clips {
        w.str(&d.name);
        w.opt_str(d.content.as_deref());
        w.array2(&d.y);
        w.f64s(
            d.root
                .iter()
                .flat_map(|r| [r.position.x, r.position.y, r.heading])
                .collect::<Vec<_>>()
                .into_iter(),
        );
        w.blob(
            &d.contacts
                .iter()
                .map(|c| u8::from(c[0]) | u8::from(c[1]) << 1)
                .collect::<Vec<_>>(),
        );
        w.f64s(
            d.heading_cos_sin
                .iter()
                .flat_map(|&(c, s)| [c, s])
                .collect::<Vec<_>>()
                .into_iter(),
        );
    }
    Some(w.bytes)
}

/// The library `encode` wrote, with `origin`; an error when the bytes are
/// damaged or do not describe a consistent library.
///
/// The sections are decoded on two threads: θ and the clips on this one,
/// the database (its clips' rows of θ read straight from θ's section) on
/// the other. Most of the time is the fresh memory the decoded numbers
/// fill, which two cores fault in at once.
pub fn decode(
    bytes: &[u8],
    origin: LibraryOrigin,
    cache_key: Option<LibraryKey>,
) -> Result<MotionLibrary, Bad> {
    let mut r = Reader::new(bytes);
    let height = r.f64()?;
    let fps = u32::try_from(r.u64()?).map_err(|_| Bad("the frame rate is too large"))?;
    let floor = r.f64()?;
    let legs = if r.bool()? {
        let mut read_leg = || -> Result<Leg, Bad> {
            Ok(Leg {
                hip: r.usize()?,
                knee: r.usize()?,
                ankle: r.usize()?,
                toe: r.usize()?,
            })
        };
        Some([read_leg()?, read_leg()?])
    } else {
        None
    };
    let lib_posture = read_posture(&mut r)?;
    let theta_bytes = r.blob()?;
    let clips_bytes = r.blob()?;
    let db_bytes = r.blob()?;
    if !r.at_end() {
        return Err(Bad("the entry has bytes after its end"));
    }
    let (library, database) = std::thread::scope(|scope| {
        let other = scope.spawn(|| read_database(db_bytes, theta_bytes));
        let here = read_library(theta_bytes, clips_bytes, lib_posture);
        let there = other
            .join()
            .unwrap_or(Err(Bad("the decoding thread stopped")));
        (here, there)
    });
    let (library, (db_posture, features, db_clips, db_legs)) = (library?, database?);
    if db_clips.len() != library.clips.len()
        || db_clips
            .iter()
            .zip(&library.clips)
            .any(|(d, c)| d.theta.nrows() != c.frames.len())
    {
        return Err(Bad("a clip of the database does not have its frames"));
    }
    if let Some(legs) = legs {
        let joints = library.posture.joints.len();
        if legs
            .iter()
            .flat_map(|l| [l.hip, l.knee, l.ankle, l.toe])
            .any(|j| j >= joints)
        {
            return Err(Bad("a leg names a joint the skeleton lacks"));
        }
    }
    spot_check(&features, &db_clips)?;
    Ok(MotionLibrary {
        origin,
        library,
        all: MotionDatabase::from_parts(db_posture, features, db_clips, db_legs),
        legs,
        height,
        fps,
        floor,
        cache_key,
    })
}

/// θ and the clips of a library, in `lib_posture`.
fn read_library(
    theta_bytes: &[u8],
    clips_bytes: &[u8],
    lib_posture: PostureSpace,
) -> Result<Library, Bad> {
    let mut t = Reader::new(theta_bytes);
    let theta = t.array2()?;
    if !t.at_end() {
        return Err(Bad("θ has bytes after its end"));
    }
    let mut r = Reader::new(clips_bytes);
    let bone_count = r.count(1)?;
    let mut bones = Vec::with_capacity(bone_count);
    for _ in 0..bone_count {
        bones.push(match r.u8()? {
            0 => None,
            1 => Some(r.f64()?).filter(|l| l.is_finite() && *l >= 0.0),
            _ => return Err(Bad("a bone length is neither given nor absent")),
        });
    }
    let proportions = crate::mocap::proportions::Proportions { bones };
    if theta.ncols() != lib_posture.dim() {
        return Err(Bad("θ does not have the posture space's width"));
    }
    let count = r.count(8)?;
    let mut clips = Vec::with_capacity(count);
    let mut next_row = 0;
    for _ in 0..count {
        let name = r.str()?;
        let path = bytes_path(r.blob()?)?;
        let labels = Labels {
            content: r.opt_str()?,
            style: r.opt_str()?,
        };
        let map = r.str()?;
        let frames = r.usize()?..r.usize()?;
        let clip = read_clip(&mut r)?;
        if frames.start != next_row || frames.end < frames.start || frames.end > theta.nrows() {
            return Err(Bad("the clips' rows of θ do not follow each other"));
        }
        if clip.frames() != frames.len() || clip.skeleton.joints.len() != lib_posture.joints.len() {
            return Err(Bad("a clip does not match its rows of θ"));
        }
        next_row = frames.end;
        clips.push(LibraryClip {
            name,
            path,
            labels,
            map,
            clip,
            frames,
        });
    }
    if next_row != theta.nrows() || clips.is_empty() {
        return Err(Bad("the clips do not cover θ"));
    }
    if !r.at_end() {
        return Err(Bad("the clips have bytes after their end"));
    }
    Ok(Library {
        clips,
        posture: lib_posture,
        theta,
        proportions,
        warnings: Vec::new(),
    })
}

/// The parts of a motion database: its posture space, feature space, clips
/// and leg parameters. Each clip's θ is the next rows of θ's section (as
/// many as the clip's sources); [`decode`] checks they are its library
/// clip's frames.
type DatabaseParts = (PostureSpace, FeatureSpace, Vec<DbClip>, Vec<usize>);

fn read_database(db_bytes: &[u8], theta_bytes: &[u8]) -> Result<DatabaseParts, Bad> {
    let mut r = Reader::new(db_bytes);
    let db_posture = read_posture(&mut r)?;
    let features: FeatureSpace =
        serde_json::from_slice(r.blob()?).map_err(|_| Bad("the feature space cannot be read"))?;
    let width = db_posture.dim().saturating_sub(ROOT_RATES.len());
    if !features.is_consistent() || features.params() != width {
        return Err(Bad("the feature space does not fit the posture space"));
    }
    let leg_count = r.count(8)?;
    let db_legs = (0..leg_count)
        .map(|_| r.usize())
        .collect::<Result<Vec<_>, _>>()?;
    if db_legs.iter().any(|&i| i >= db_posture.dim()) {
        return Err(Bad("a leg parameter is out of range"));
    }
    let mut theta = ThetaRows::new(theta_bytes)?;
    let mut db_clips = Vec::new();
    while !r.at_end() {
        let name = r.str()?;
        let content = r.opt_str()?;
        let y = r.array2()?;
        let t = y.nrows();
        let root_flat = r.f64s()?;
        let contacts = r.blob()?;
        let heading_flat = r.f64s()?;
        if y.ncols() != features.components()
            || root_flat.len() != 3 * t
            || contacts.len() != t
            || heading_flat.len() != 2 * t
            || contacts.iter().any(|&b| b > 3)
        {
            return Err(Bad("a clip of the database does not have its frames"));
        }
        db_clips.push(DbClip {
            name,
            content,
            theta: theta.next(t)?,
            y,
            root: root_flat
                .chunks_exact(3)
                .map(|v| RootState {
                    position: Vector2::new(v[0], v[1]),
                    heading: v[2],
                })
                .collect(),
            contacts: contacts.iter().map(|&b| [b & 1 != 0, b & 2 != 0]).collect(),
            heading_cos_sin: heading_flat.chunks_exact(2).map(|v| (v[0], v[1])).collect(),
        });
    }
    Ok((db_posture, features, db_clips, db_legs))
}

/// Consecutive rows of θ read from its section ([`Writer::array2`]'s layout).
struct ThetaRows<'a> {
    cols: usize,
    rest: Reader<'a>,
}

impl<'a> ThetaRows<'a> {
    fn new(theta_bytes: &'a [u8]) -> Result<ThetaRows<'a>, Bad> {
        let mut rest = Reader::new(theta_bytes);
        let _rows = rest.usize()?;
        let cols = rest.usize()?;
        Ok(ThetaRows { cols, rest })
    }

    /// The next `t` rows, every number finite.
    fn next(&mut self, t: usize) -> Result<Array2<f64>, Bad> {
        let len = t
            .checked_mul(self.cols)
            .and_then(|n| n.checked_mul(8))
            .ok_or(Bad("a clip is larger than θ"))?;
        let bytes = self.rest.take(len)?;
        let values: Vec<f64> = bytes
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
            .collect();
        if !values.iter().all(|v| v.is_finite()) {
            return Err(Bad("a number is not finite"));
        }
        Array2::from_shape_vec((t, self.cols), values).map_err(|_| Bad("a matrix has a bad shape"))
    }
}

/// The stored sources of each clip's first and last frames are those of
/// its θ in the stored feature space: a space and data that do not belong
/// together are refused.
fn spot_check(features: &FeatureSpace, clips: &[DbClip]) -> Result<(), Bad> {
    for c in clips {
        for f in [0, c.theta.nrows().saturating_sub(1)] {
            if f >= c.theta.nrows() {
                continue;
            }
            let y = features.project(pose_features(c.theta.row(f)).view());
            let stored = c.y.row(f);
            let scale = y.iter().fold(1.0f64, |s, v| s.max(v.abs()));
            if y.iter()
                .zip(stored)
                .any(|(a, b)| (a - b).abs() > 1e-9 * scale)
            {
                return Err(Bad("the stored sources are not those of the stored θ"));
            }
        }
    }
    Ok(())
}

fn posture(w: &mut Writer, p: &PostureSpace) {
    w.usize(p.joints.len());
    for j in &p.joints {
        w.str(j);
    }
    w.quats(&p.means);
    w.f64s([p.forward.x, p.forward.y, p.forward.z].into_iter());
}

fn read_posture(r: &mut Reader<'_>) -> Result<PostureSpace, Bad> {
    let n = r.count(8)?;
    let joints = (0..n).map(|_| r.str()).collect::<Result<Vec<_>, _>>()?;
    let means = r.quats()?;
    let forward = r.vec3s()?;
    if means.len() != joints.len() || forward.len() != 1 {
        return Err(Bad("the posture space is malformed"));
    }
    Ok(PostureSpace {
        joints,
        means,
        forward: forward[0],
    })
}

fn clip(w: &mut Writer, c: &Clip) {
    w.usize(c.skeleton.joints.len());
    for j in &c.skeleton.joints {
        w.str(&j.name);
        w.u64(j.parent.map_or(u64::MAX, |p| p as u64));
        w.vec3s(&[j.offset]);
        w.blob(
            &j.channels
                .iter()
                .map(|&c| channel_byte(c))
                .collect::<Vec<_>>(),
        );
        w.vec3s(&j.end_sites);
    }
    w.f64(c.frame_time);
    w.vec3s(&c.root_translation);
    w.quats(&c.rotations);
    match &c.translations {
        None => w.u8(0),
        Some(t) => {
            w.u8(1);
            w.vec3s(t);
        }
    }
}

fn read_clip(r: &mut Reader<'_>) -> Result<Clip, Bad> {
    let n = r.count(8)?;
    let mut joints = Vec::with_capacity(n);
    for i in 0..n {
        let name = r.str()?;
        let parent = match r.u64()? {
            u64::MAX => None,
            p if (p as usize) < i => Some(p as usize),
            _ => return Err(Bad("a joint is listed before its parent")),
        };
        if (i == 0) != parent.is_none() {
            return Err(Bad("the skeleton does not have one root, first"));
        }
        let offset = r.vec3s()?;
        let channels = r
            .blob()?
            .iter()
            .map(|&b| byte_channel(b))
            .collect::<Result<Vec<_>, _>>()?;
        let end_sites = r.vec3s()?;
        if offset.len() != 1 {
            return Err(Bad("a joint's offset is malformed"));
        }
        joints.push(ClipJoint {
            name,
            parent,
            offset: offset[0],
            channels,
            end_sites,
        });
    }
    let frame_time = r.f64()?;
    let root_translation = r.vec3s()?;
    let rotations = r.quats()?;
    let translations = if r.bool()? { Some(r.vec3s()?) } else { None };
    let frames = root_translation.len();
    if n == 0
        || rotations.len() != frames * n
        || translations.as_ref().is_some_and(|t| t.len() != frames * n)
        || frame_time <= 0.0
    {
        return Err(Bad("a clip's motion does not fit its skeleton"));
    }
    Ok(Clip {
        skeleton: ClipSkeleton { joints },
        frame_time,
        root_translation,
        rotations,
        translations,
    })
}

const CHANNELS: [Channel; 6] = [
    Channel::Xposition,
    Channel::Yposition,
    Channel::Zposition,
    Channel::Xrotation,
    Channel::Yrotation,
    Channel::Zrotation,
];

fn channel_byte(c: Channel) -> u8 {
    CHANNELS
        .iter()
        .position(|&k| k == c)
        .expect("every channel") as u8
}

fn byte_channel(b: u8) -> Result<Channel, Bad> {
    CHANNELS
        .get(usize::from(b))
        .copied()
        .ok_or(Bad("a channel is unknown"))
}

#[cfg(unix)]
fn path_bytes(p: &std::path::Path) -> std::borrow::Cow<'_, [u8]> {
    use std::os::unix::ffi::OsStrExt;
    std::borrow::Cow::Borrowed(p.as_os_str().as_bytes())
}

#[cfg(not(unix))]
fn path_bytes(p: &std::path::Path) -> std::borrow::Cow<'_, [u8]> {
    std::borrow::Cow::Owned(p.to_string_lossy().into_owned().into_bytes())
}

#[cfg(unix)]
fn bytes_path(b: &[u8]) -> Result<PathBuf, Bad> {
    use std::os::unix::ffi::OsStrExt;
    Ok(PathBuf::from(std::ffi::OsStr::from_bytes(b)))
}

#[cfg(not(unix))]
fn bytes_path(b: &[u8]) -> Result<PathBuf, Bad> {
    String::from_utf8(b.to_vec())
        .map(PathBuf::from)
        .map_err(|_| Bad("a path is not UTF-8"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::SourceMap;

    fn stdlib_library() -> MotionLibrary {
        let text =
            "fps 30\ncast {\n  a: humanoid(height: 1.7m)\n}\npanel 1s {\n  a at (0m, 0m)\n}\n";
        let board = crate::check::check_text(std::path::Path::new("t.ekonte"), text)
            .result
            .expect("checks")
            .value;
        MotionLibrary::load(&board, None, &mut SourceMap::new())
            .expect("the stdlib loads")
            .value
    }

    #[test]
    fn a_library_round_trips_bit_for_bit() {
        let lib = stdlib_library();
        let bytes = encode(&lib).expect("encodes");
        let back = decode(&bytes, lib.origin.clone(), None).expect("decodes");
        assert_eq!(encode(&back).expect("encodes"), bytes);
        assert_eq!(back.library.theta, lib.library.theta);
        assert_eq!(back.all.clips.len(), lib.all.clips.len());
        for (a, b) in back.library.clips.iter().zip(&lib.library.clips) {
            assert_eq!(a.clip, b.clip);
            assert_eq!(
                (&a.name, &a.labels, &a.frames),
                (&b.name, &b.labels, &b.frames)
            );
        }
        assert_eq!(back.all.features, lib.all.features);
        assert_eq!(back.floor.to_bits(), lib.floor.to_bits());
    }

    #[test]
    fn damaged_entries_are_refused_without_panicking() {
        let lib = stdlib_library();
        let bytes = encode(&lib).expect("encodes");
        assert!(decode(&bytes[..bytes.len() - 1], lib.origin.clone(), None).is_err());
        let mut longer = bytes.clone();
        longer.push(0);
        assert!(decode(&longer, lib.origin.clone(), None).is_err());
        // Every 997th byte replaced by a count so large no entry can hold it,
        // one at a time: each decode returns (an error or a library), never panics.
        let mut refused = 0;
        for at in (0..bytes.len()).step_by(997) {
            let mut bad = bytes.clone();
            bad[at] ^= 0xFF;
            if decode(&bad, lib.origin.clone(), None).is_err() {
                refused += 1;
            }
        }
        assert!(refused > 0);
    }
}
