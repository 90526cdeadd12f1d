//! Clips of two skeletons in one in-betweening benchmark: training clips on
//! the stdlib humanoid (the default library) and test clips from a mocap
//! set (Bandai Namco) are both moved onto the humanoid, as a library
//! retargets them, so that every method is trained and scored on one
//! skeleton.

use super::inbetween::NamedClip;
use crate::diag::{Diagnostic, Diagnostics};
use crate::mocap::quirks::apply_quirks;
use crate::mocap::retarget::{neutral_pose, retarget_with, RetargetOptions};
use crate::mocap::retarget_map::{choose_stdlib_map, STDLIB_MAPS};
use crate::mocap::{normalise, NormaliseOptions};

/// Whether two clips have the same joints (by name, in order).
pub fn same_skeleton(a: &NamedClip, b: &NamedClip) -> bool {
    a.clip.skeleton.names() == b.clip.skeleton.names()
}

/// `clips` retargeted onto the stdlib humanoid (1.75 m, metres, their own
/// frame rate) through the stdlib map that fits each, every clip of one
/// skeleton calibrated on the most neutral pose of any of them.
pub fn onto_humanoid(clips: &[NamedClip]) -> Result<Vec<NamedClip>, Diagnostics> {
    let humanoid = crate::stdlib::humanoid();
    let mut prepared = Vec::with_capacity(clips.len());
    for c in clips {
        let mut clip = c.clip.clone();
        apply_quirks(&mut clip);
        let (clip, _) = normalise(&clip, &NormaliseOptions::default()).map_err(|d| {
            vec![Diagnostic {
                message: format!("{}: {}", c.name, d.message),
                ..d
            }]
        })?;
        let names = clip.skeleton.names();
        let map = choose_stdlib_map(names.iter().copied()).ok_or_else(|| {
            let known: Vec<&str> = STDLIB_MAPS.iter().map(|(n, _)| *n).collect();
            vec![Diagnostic::error(
                "E0533",
                format!("no retarget map fits the skeleton of `{}`", c.name),
            )
            .with_help(format!("the stdlib maps are {}", known.join(", ")))]
        })?;
        prepared.push((clip, map));
    }
    // The most neutral pose of each skeleton (by its joint names).
    let mut references: Vec<(Vec<&str>, crate::mocap::retarget::Reference)> = Vec::new();
    for (clip, map) in &prepared {
        let r = neutral_pose(clip, map, humanoid)?;
        let names = clip.skeleton.names();
        match references.iter_mut().find(|(n, _)| *n == names) {
            Some((_, best)) if r.score < best.score => *best = r,
            Some(_) => {}
            None => references.push((names, r)),
        }
    }
    let options = RetargetOptions::default();
    clips
        .iter()
        .zip(&prepared)
        .map(|(c, (clip, map))| {
            let names = clip.skeleton.names();
            let reference = references
                .iter()
                .find(|(n, _)| *n == names)
                .map(|(_, r)| &r.pose);
            Ok(NamedClip {
                name: c.name.clone(),
                clip: retarget_with(clip, map, humanoid, &options, reference)?,
            })
        })
        .collect()
}
