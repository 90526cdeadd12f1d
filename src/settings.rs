//! Every tuning knob of the stages after the checker, in one documented
//! tree: [`Settings`] holds the lifting stage's ([`crate::lift::settings`])
//! and the synthesis stage's ([`crate::synth::settings`]), each leaf with
//! its unit and provenance in the stage's `PROVENANCE` table.
//!
//! Two presets: [`Settings::storyboard`] is what `ekonte build` (and
//! `eval storyboard`) compiles with, [`Settings::benchmark`] what `eval
//! lift` and `eval inbetween` measure. `ekonte settings` prints them
//! ([`render`]); `--settings FILE.json` on the `eval` commands merges a
//! partial tree over a preset ([`merge`]).

pub mod merge;
pub mod render;

use serde::{Deserialize, Serialize};

pub use merge::{merged, over_preset, read_overrides};
pub use render::{leaves, Leaf};

/// The settings of every stage.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// Lifting drawn figures to key poses.
    pub lift: crate::lift::settings::Settings,
    /// Synthesising the motion between the keys.
    pub synth: crate::synth::settings::Settings,
}

/// The named presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Preset {
    /// What `ekonte build` uses.
    #[default]
    Storyboard,
    /// What `ekonte eval lift` and `eval inbetween` use.
    Benchmark,
}

impl Preset {
    /// The preset's settings.
    pub fn settings(self) -> Settings {
        match self {
            Preset::Storyboard => Settings::storyboard(),
            Preset::Benchmark => Settings::benchmark(),
        }
    }

    /// The preset's name as the command line writes it.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Storyboard => "storyboard",
            Preset::Benchmark => "benchmark",
        }
    }
}

impl Settings {
    /// What `ekonte build` uses.
    pub fn storyboard() -> Settings {
        Settings {
            lift: crate::lift::settings::Settings::storyboard(),
            synth: crate::synth::settings::Settings::storyboard(),
        }
    }

    /// What `ekonte eval lift` and `ekonte eval inbetween` use.
    pub fn benchmark() -> Settings {
        Settings {
            lift: crate::lift::settings::Settings::benchmark(),
            synth: crate::synth::settings::Settings::benchmark(),
        }
    }

    /// The unit and provenance of the leaf at `path` (e.g.
    /// `lift.figure.candidates`), from the stages' tables.
    pub fn provenance(path: &str) -> Option<(&'static str, &'static str)> {
        let (stage, rest) = path.split_once('.')?;
        let table = match stage {
            "lift" => crate::lift::settings::PROVENANCE,
            "synth" => crate::synth::settings::PROVENANCE,
            _ => return None,
        };
        table
            .iter()
            .find(|(p, _, _)| *p == rest)
            .map(|(_, unit, how)| (*unit, *how))
    }
}

impl Default for Settings {
    /// The storyboard preset.
    fn default() -> Settings {
        Settings::storyboard()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    fn paths(settings: &Settings) -> BTreeSet<String> {
        leaves(settings).into_iter().map(|l| l.path).collect()
    }

    #[test]
    fn every_leaf_of_both_presets_has_a_unit_and_a_provenance() {
        for preset in [Settings::storyboard(), Settings::benchmark()] {
            let missing: Vec<String> = paths(&preset)
                .into_iter()
                .filter(|p| {
                    Settings::provenance(p).is_none_or(|(u, h)| u.is_empty() || h.is_empty())
                })
                .collect();
            assert!(
                missing.is_empty(),
                "document these knobs in PROVENANCE: {missing:?}"
            );
        }
    }

    #[test]
    fn every_provenance_entry_names_a_leaf() {
        let known = paths(&Settings::storyboard());
        for (stage, table) in [
            ("lift", crate::lift::settings::PROVENANCE),
            ("synth", crate::synth::settings::PROVENANCE),
        ] {
            for (path, _, _) in table {
                let full = format!("{stage}.{path}");
                assert!(
                    known.contains(&full),
                    "`{full}` is in PROVENANCE but not a knob"
                );
            }
        }
    }

    #[test]
    fn the_presets_are_todays_options() {
        let s = Settings::storyboard();
        assert_eq!(
            s.lift.board_options(),
            crate::lift::BoardLiftOptions::default()
        );
        assert_eq!(s.lift.prior_stride, 3);
        assert_eq!(s.synth.inbetween.matching.k, 512);
        assert_eq!(s.synth.inbetween.blend, 32);
        assert_eq!(s.synth.inbetween.fallback_cost, 400.0);
        let b = Settings::benchmark();
        assert_eq!(b.lift.figure, crate::lift::LiftOptions::default());
        assert_eq!(b.lift.prior, crate::lift::PriorOptions::default());
        assert_eq!(b.lift.prior_stride, 1);
        assert_eq!(
            b.synth.inbetween,
            crate::synth::inbetween::InbetweenOptions::default()
        );
    }

    #[test]
    fn a_preset_survives_json() {
        for preset in [Settings::storyboard(), Settings::benchmark()] {
            let text = serde_json::to_string(&preset).unwrap();
            assert_eq!(serde_json::from_str::<Settings>(&text).unwrap(), preset);
        }
    }
}
