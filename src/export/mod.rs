//! The animatic's cut for an editor of another kind (an NLE): the checked
//! Board's panels, in order, as an OpenTimelineIO timeline ([`otio`]) and a
//! CMX 3600 edit decision list ([`edl`]), at the storyboard's fps.
//!
//! Both are read from the Board alone (names, frames, dialogue,
//! directions, cameras, sketches) and are deterministic: the same storyboard
//! gives the same bytes, and every panel has a stable id (its number and
//! name), so a re-export diffs cleanly.

pub mod edl;
pub mod otio;

use crate::board::{Board, FigureSource, Panel};
use std::path::PathBuf;

/// The name a panel is shown by: its own, or `Panel N`.
pub fn panel_name(panel: &Panel, index: usize) -> String {
    match &panel.name {
        Some(n) if !n.trim().is_empty() => n.clone(),
        _ => format!("Panel {}", index + 1),
    }
}

/// The stable id of a panel: `panel-N` (1-based, in timeline order).
pub fn panel_id(index: usize) -> String {
    format!("panel-{}", index + 1)
}

/// The first SVG sketch a panel's figures are drawn in, if any: the
/// panel's picture.
pub fn sketch_of(panel: &Panel) -> Option<&PathBuf> {
    panel.figures.iter().find_map(|f| match &f.source {
        FigureSource::Sketch { path, .. } => Some(path),
        _ => None,
    })
}

/// The panels in timeline order (the Board keeps them so; sorted again by
/// start frame so an export never runs backwards).
pub fn ordered(board: &Board) -> Vec<(usize, &Panel)> {
    let mut panels: Vec<(usize, &Panel)> = board.panels.iter().enumerate().collect();
    panels.sort_by_key(|(i, p)| (p.start_frame, *i));
    panels
}
