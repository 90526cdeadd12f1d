//! Limits that keep reading an SVG bounded in time and memory, whatever the file.

/// Largest SVG file read, in bytes.
pub const MAX_SVG_BYTES: usize = 4 * 1024 * 1024;
/// Most XML nodes (elements, text, comments) in one file.
pub const MAX_NODES: u32 = 100_000;
/// Deepest nesting of elements.
pub const MAX_DEPTH: usize = 128;
/// Most path commands (counting implicit repeats) in one file.
pub const MAX_PATH_COMMANDS: usize = 200_000;
/// Most strokes in one figure.
pub const MAX_STROKES: usize = 64;
/// Most points in one stroke after curves are flattened (as for strokes
/// written in the storyboard).
pub const MAX_POINTS_PER_STROKE: usize = crate::limits::MAX_POINTS_PER_STROKE;
/// Most line pieces one curve segment is flattened into.
pub const MAX_PIECES_PER_CURVE: usize = 64;
/// Largest drawing coordinate in panel pixels (as for strokes written in the
/// storyboard).
pub const MAX_PIXELS: f64 = 1.0e7;
/// Largest number accepted in an attribute, before any transform.
pub const MAX_NUMBER: f64 = 1.0e9;
/// How far a flattened curve may stray from the true curve, in panel pixels.
pub const TOLERANCE: f64 = 0.1;
