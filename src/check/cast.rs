//! The cast: characters with a skeleton scaled to their height and proportions.

use super::load::SourcedItem;
use super::units::Dim;
use super::{Checker, KEYWORDS};
use crate::board::Character;
use crate::diag::{did_you_mean, Diagnostic};
use crate::limits::MAX_CHARACTERS;
use crate::skeleton::Skeleton;
use crate::syntax::ast::{CastEntry, Item};

/// The proportions a cast entry may set, as scale factors of body parts.
const PROPORTIONS: [&str; 5] = ["arms", "legs", "torso", "head", "shoulders"];

impl Checker<'_> {
    /// Reads every `cast` block into [`Checker::cast`].
    pub(crate) fn cast_members(&mut self, items: &[SourcedItem]) {
        for it in items {
            if let Item::Cast(block) = &it.item {
                for e in block.iter() {
                    self.cast_entry(e);
                }
            }
        }
    }

    fn cast_entry(&mut self, e: &CastEntry) {
        self.cast_entry_inner(e);
        // Not added: an error was reported (here, or in the parser for an
        // overflowing number), so uses of the name are not reported again.
        if !self.cast_index.contains_key(&e.name.name) {
            self.broken.insert(e.name.name.clone());
        }
    }

    fn cast_entry_inner(&mut self, e: &CastEntry) {
        if KEYWORDS.contains(&e.name.name.as_str()) {
            self.error(super::defs::keyword_error(&e.name, "character"));
            return;
        }
        if let Some(&i) = self.cast_index.get(&e.name.name) {
            let first = self.cast[i].span;
            self.error(
                Diagnostic::error(
                    "E0209",
                    format!("character `{}` is in the cast twice", e.name.name),
                )
                .at(e.name.span, "declared again here")
                .at(first, "first declared here")
                .with_help("give each character its own name"),
            );
            return;
        }
        if self.cast.len() >= MAX_CHARACTERS {
            self.error(
                Diagnostic::error(
                    "E0407",
                    format!("a cast has at most {MAX_CHARACTERS} characters"),
                )
                .at(e.name.span, "one character too many"),
            );
            return;
        }
        let Some((base, _)) = self.skeletons.get(&e.skeleton.name) else {
            let known: Vec<&str> = self.skeletons.keys().map(String::as_str).collect();
            let mut d =
                Diagnostic::error("E0203", format!("unknown skeleton `{}`", e.skeleton.name))
                    .at(e.skeleton.span, "no skeleton of this name");
            d = match did_you_mean(&e.skeleton.name, known.iter().copied()) {
                Some(s) => d.with_help(format!("did you mean `{s}`?")),
                None if known.is_empty() => {
                    d.with_help("define one with `skeleton NAME { joint … }`")
                }
                None => d.with_help(format!("the skeletons are {}", super::quoted_list(&known))),
            };
            self.error(d);
            return;
        };
        let mut skeleton = base.clone();
        let mut height = 1.7;
        let mut seen: Vec<&str> = Vec::new();
        let mut scales = [1.0; 5];
        let mut ok = true;
        for arg in &e.args {
            let name = arg.name.name.as_str();
            if seen.contains(&name) {
                self.error(
                    Diagnostic::error("E0413", format!("`{name}` is given twice"))
                        .at(arg.name.span, "given again here"),
                );
                ok = false;
                continue;
            }
            seen.push(name);
            if name == "height" {
                match self.quantity(&arg.value, Dim::Length) {
                    Some(h) if (0.3..=3.0).contains(&h) => height = h,
                    Some(_) => {
                        self.error(
                            Diagnostic::error("E0403", format!("height `{}{}` is not plausible", arg.value.raw, arg.value.unit.map_or("", |u| u.as_str())))
                                .at(arg.value.span, "not a human height")
                                .with_help("characters are between 0.3m and 3m tall; did you mean centimetres (`cm`)?"),
                        );
                        ok = false;
                    }
                    None => ok = false,
                }
            } else if let Some(k) = PROPORTIONS.iter().position(|p| *p == name) {
                match self.quantity(&arg.value, Dim::Ratio) {
                    Some(s) if (0.5..=1.5).contains(&s) => scales[k] = s,
                    Some(_) => {
                        self.error(
                            Diagnostic::error("E0410", format!("`{name}` scale is out of range"))
                                .at(arg.value.span, "too far from normal proportions")
                                .with_help("proportions scale a body part between 50% and 150% (0.5 to 1.5)"),
                        );
                        ok = false;
                    }
                    None => ok = false,
                }
            } else {
                let mut d = Diagnostic::error("E0213", format!("unknown cast argument `{name}`"))
                    .at(arg.name.span, "not a setting of a character");
                let all = std::iter::once("height").chain(PROPORTIONS);
                d = match did_you_mean(name, all) {
                    Some(s) => d.with_help(format!("did you mean `{s}`?")),
                    None => d.with_help("a character takes `height` and the proportions `arms`, `legs`, `torso`, `head`, `shoulders`"),
                };
                self.error(d);
                ok = false;
            }
        }
        if !ok {
            return;
        }
        apply_proportions(&mut skeleton, scales);
        self.cast_index.insert(e.name.name.clone(), self.cast.len());
        self.used.push(false);
        self.cast.push(Character {
            name: e.name.name.clone(),
            skeleton,
            height,
            span: e.name.span,
        });
    }
}

/// Scales body parts (by joint name) and renormalises so that the skeleton's
/// rest pose stands on the floor and is exactly one height tall.
fn apply_proportions(s: &mut Skeleton, scales: [f64; 5]) {
    if scales == [1.0; 5] {
        return;
    }
    let part = |name: &str| -> Option<usize> {
        let base = name.split('.').next().unwrap_or(name);
        match base {
            "upper_arm" | "forearm" | "hand" | "hand_end" => Some(0),
            "thigh" | "shin" | "foot" | "toe" | "toe_end" => Some(1),
            "spine" | "chest" | "neck" => Some(2),
            "head" | "head_end" => Some(3),
            "shoulder" => Some(4),
            _ => None,
        }
    };
    let before = s.rest_positions(1.0);
    let floor_before = before.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
    for j in &mut s.joints {
        if let Some(k) = part(&j.name) {
            for c in &mut j.offset {
                *c *= scales[k];
            }
        }
    }
    // Keep the lowest point on the floor, then make the figure one height tall.
    let after = s.rest_positions(1.0);
    let floor_after = after.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
    s.joints[0].offset[1] += floor_before - floor_after;
    let top = s
        .rest_positions(1.0)
        .iter()
        .map(|p| p[1])
        .fold(f64::NEG_INFINITY, f64::max);
    if top > 0.0 {
        for j in &mut s.joints {
            for c in &mut j.offset {
                *c /= top;
            }
        }
    }
}
