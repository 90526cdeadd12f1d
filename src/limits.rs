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
