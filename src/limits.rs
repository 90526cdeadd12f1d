//! Limits that keep memory and time bounded whatever the input.

/// Largest storyboard file read, in bytes.
pub const MAX_FILE_BYTES: usize = 8 * 1024 * 1024;
/// Deepest nesting of brackets and braces.
pub const MAX_NESTING: usize = 32;
/// Most files one storyboard may include, directly or not.
pub const MAX_INCLUDES: usize = 256;
/// Deepest include chain.
pub const MAX_INCLUDE_DEPTH: usize = 16;
/// Most panels in a storyboard.
pub const MAX_PANELS: usize = 100_000;
/// Most frames in the whole animation.
pub const MAX_FRAMES: u64 = 2_000_000;
/// Most points in one stroke.
pub const MAX_POINTS_PER_STROKE: usize = 4096;
/// Most points in all strokes of a storyboard.
pub const MAX_POINTS: usize = 2_000_000;
/// Most characters in a cast.
pub const MAX_CHARACTERS: usize = 256;
/// Most diagnostics reported for one compilation; the rest are counted.
pub const MAX_DIAGNOSTICS: usize = 200;
/// Most joint-frames (frames × joints) in one motion clip once resampled to
/// the library's frame rate: 4 million, about 130 MB of rotations, or 37
/// minutes of a 60-joint skeleton at 30 fps. A BVH header whose frame time
/// is long (`Frame Time: 10` is valid) would otherwise make a small file
/// resample to gigabytes.
pub const MAX_CLIP_SAMPLES: usize = 4_000_000;
/// Most joint samples (frames × joints, summed over the cast) one animation
/// may hold; past this the motion would need gigabytes.
pub const MAX_JOINT_SAMPLES: u64 = 20_000_000;
/// Largest feature-space cache entry read, in bytes: a space of 512
/// parameters written as JSON is about 40 MB.
pub const MAX_CACHE_ENTRY_BYTES: u64 = 64 * 1024 * 1024;
/// Largest retargeted-library cache entry read, in bytes: the 177 clips of
/// Bandai-Namco-1 (26,000 frames) take about 60 MB.
pub const MAX_LIBRARY_CACHE_ENTRY_BYTES: u64 = 1024 * 1024 * 1024;
/// Most retargeted libraries kept in the cache; storing one more removes
/// the least recently used.
pub const MAX_LIBRARY_CACHE_ENTRIES: usize = 4;
