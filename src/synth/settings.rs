//! The synthesis stage's settings in one tree: the example-based
//! in-betweener ([`InbetweenOptions`], with its piece search) and the knobs
//! of the storyboard path around it ([`StoryboardOptions`]), with the unit
//! and provenance of every value in [`PROVENANCE`].
//!
//! The two presets differ only in the in-betweener: `ekonte build` searches
//! a quarter of the benchmark's starts and blends a quarter of its pieces
//! ([`Settings::storyboard`]); `ekonte eval inbetween` uses the defaults
//! ([`Settings::benchmark`]).

use super::inbetween::InbetweenOptions;
use super::matching::MatchOptions;
use serde::{Deserialize, Serialize};

/// Every knob of synthesis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// The in-betweener between two keys.
    pub inbetween: InbetweenOptions,
    /// The storyboard path: keys taken from a verb's clip, feet.
    pub storyboard: StoryboardOptions,
}

/// Knobs of the storyboard path ([`super::storyboard`]) around the
/// in-betweener.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StoryboardOptions {
    /// Shortest stretch of a clip between two keys taken from it, output
    /// frames; a clip nearer its end than this loops back first.
    pub min_stretch: usize,
    /// Longest stretch between two keys taken from a clip, output frames.
    pub max_stretch: usize,
    /// How near a key (frames) a contact run must end or start to be
    /// dropped when its toe slides: the planting's fade length.
    pub key_margin: usize,
    /// Farthest a toe may travel during a contact run near a key that is
    /// still planted, metres.
    pub max_plant_travel: f64,
    /// Fastest toe (m/s) of the result that is planted when it is low,
    /// beside the contacts of the clips.
    pub contact_speed: f64,
    /// Half-width (frames) of the smoothing that keeps the toes above the
    /// floor.
    pub floor_window: usize,
    /// How fast a character speaks its lines, words a second: a character
    /// who speaks in a panel holds its pose for the time its lines take
    /// there and acts after them (issue 13).
    pub line_words_per_second: f64,
    /// Least time (s) a speaker keeps after its lines for what it does
    /// next in the panel; a line that would leave less is cut short there.
    pub after_line: f64,
    /// Frames on either side of the frame a character stops in after a
    /// walk or run, in a library without idle clips, through which both
    /// toes of the clip must be planted (the stillest such frame is the
    /// stop's pose).
    pub standing_half: usize,
}

impl Default for StoryboardOptions {
    fn default() -> StoryboardOptions {
        StoryboardOptions {
            min_stretch: 8,
            max_stretch: 45,
            key_margin: 4,
            max_plant_travel: 0.2,
            contact_speed: 0.4,
            floor_window: 4,
            line_words_per_second: 2.5,
            after_line: 0.6,
            standing_half: 3,
        }
    }
}

impl Settings {
    /// What `ekonte build` uses: a piece is refused for the spline only
    /// when it is far off, since the keys taken from a verb's clip already
    /// chose the motion and a bent clip beats a spline; a quarter of the
    /// benchmark's search and blend, which cost three times the build time
    /// for a root path a few centimetres closer, so that builds and watch
    /// rebuilds stay within their time goals (`cargo bench --bench build`,
    /// `--bench watch_latency`); rechecked on the storyboard validation
    /// split and the artefact suite (see the provenance of `matching.k`).
    pub fn storyboard() -> Settings {
        let defaults = InbetweenOptions::default();
        Settings {
            inbetween: InbetweenOptions {
                fallback_cost: 400.0,
                matching: MatchOptions {
                    k: 512,
                    ..defaults.matching
                },
                blend: 32,
                ..defaults
            },
            storyboard: StoryboardOptions::default(),
        }
    }

    /// What `ekonte eval inbetween` uses: the in-betweener's defaults (the
    /// storyboard knobs are not used by the benchmark and keep their
    /// values).
    pub fn benchmark() -> Settings {
        Settings {
            inbetween: InbetweenOptions::default(),
            storyboard: StoryboardOptions::default(),
        }
    }
}

impl Default for Settings {
    /// The storyboard preset.
    fn default() -> Settings {
        Settings::storyboard()
    }
}

/// Unit and provenance of every leaf of [`Settings`]: (path below `synth`,
/// unit, how the value was chosen). Commits are of this repository.
pub const PROVENANCE: &[(&str, &str, &str)] = &[
    (
        "inbetween.matching.k",
        "frames",
        "benchmark 2048 set with the leg weights (e769987, no tuning recorded); storyboard 512: 1024 → 512 on the validation split of DEV-TRAIN, L2P 15.67 → 15.20 at gap 30 (c397028), kept for build time (79d68fb); rechecked with `blend` on the storyboard validation split (issue 12: exact and sketch, N 15 and 30, fixed cameras; mean in-between MPJPE, exact toe skate at N30 against the truth's 10.9 cm/s) and the artefact suite (`eval artefacts --suite examples/*.ekonte`, default library): 512 / 32 56.4 / 110.5 mm, skate 10.5 cm/s, 56 of 64 verbs visible; 512 / 64 55.7 / 109.7 mm, 11.4 cm/s, 56 of 64; 2048 / 64 54.5 / 109.3 mm, 54 of 64 (a walk's stops repeat a plant); 2048 / 32 55.5 / 110.4 mm, 55 of 64: more pieces buy under a millimetre for more foot skate, so the preset stays",
    ),
    (
        "inbetween.matching.lambda",
        "cost per squared log stretch",
        "tuned on the DEV-TRAIN validation split, L2P (a46b44e)",
    ),
    (
        "inbetween.matching.mu",
        "cost per m² and rad² of root travel",
        "tuned on the DEV-TRAIN validation split, L2P (a46b44e)",
    ),
    (
        "inbetween.matching.stretch",
        "ratio of piece length to gap [min, max]",
        "hand-set with the first in-betweener (ff82bb1), not tuned",
    ),
    (
        "inbetween.matching.context",
        "weight, relative to the gap's own terms",
        "tuned on a validation split of DEV-TRAIN (2af3d6e)",
    ),
    (
        "inbetween.fallback_cost",
        "piece cost",
        "benchmark 60 hand-set with the first in-betweener (ff82bb1); storyboard 400 hand-set so that a bent clip beats the spline (3bef91e); neither tuned",
    ),
    (
        "inbetween.blend",
        "pieces",
        "benchmark 128 set with the leg weights (e769987, no tuning recorded); storyboard 32 for build and watch time (79d68fb); rechecked with `matching.k` (see there)",
    ),
    (
        "inbetween.temperature",
        "piece cost",
        "introduced with the root blend (a46b44e), whose commit records DEV-TRAIN validation tuning for λ and μ only",
    ),
    (
        "inbetween.pose_temperature",
        "piece cost",
        "introduced with the root blend (a46b44e), whose commit records DEV-TRAIN validation tuning for λ and μ only",
    ),
    (
        "inbetween.key_velocity",
        "fraction (0 to 1)",
        "introduced with the root blend (a46b44e), whose commit records DEV-TRAIN validation tuning for λ and μ only",
    ),
    (
        "inbetween.chord",
        "metres of root travel",
        "introduced with the chord fit (2af3d6e); the commit records tuning only for the context weight",
    ),
    (
        "inbetween.travel_weight",
        "weight per log ratio of travel lengths",
        "introduced with the root blend (a46b44e), whose commit records DEV-TRAIN validation tuning for λ and μ only",
    ),
    (
        "inbetween.travel_vector_weight",
        "weight per relative travel difference",
        "introduced with the heading-frame travel weight (f60541d), no tuning recorded",
    ),
    (
        "inbetween.median_steps",
        "Weiszfeld iterations",
        "introduced with the root blend (a46b44e), whose commit records DEV-TRAIN validation tuning for λ and μ only",
    ),
    (
        "inbetween.sway_gain",
        "ratio",
        "introduced with the root blend (a46b44e), whose commit records DEV-TRAIN validation tuning for λ and μ only",
    ),
    (
        "inbetween.still_travel",
        "metres of root travel",
        "introduced with the root blend (a46b44e), whose commit records DEV-TRAIN validation tuning for λ and μ only",
    ),
    (
        "inbetween.leg_temperature",
        "metres of leg distance",
        "introduced with the leg weights (e769987), no tuning recorded",
    ),
    (
        "storyboard.min_stretch",
        "output frames",
        "hand-set with the storyboard synthesis (3bef91e), not tuned",
    ),
    (
        "storyboard.max_stretch",
        "output frames",
        "hand-set with the storyboard synthesis (3bef91e), not tuned",
    ),
    (
        "storyboard.key_margin",
        "frames",
        "hand-set to the planting's fade length (2dabd1a), not tuned",
    ),
    (
        "storyboard.max_plant_travel",
        "metres",
        "hand-set with the sliding-run rule (680decd), not tuned",
    ),
    (
        "storyboard.contact_speed",
        "m/s",
        "hand-set with the sliding-run rule (680decd), not tuned",
    ),
    (
        "storyboard.floor_window",
        "frames",
        "hand-set with the feet kept above the floor (fa1dfe4), not tuned",
    ),
    (
        "storyboard.line_words_per_second",
        "words a second",
        "assumed 150 words a minute, an often-quoted conversational rate (not checked against a source); not tuned: no validation case has dialogue",
    ),
    (
        "storyboard.after_line",
        "seconds",
        "hand-set so that a 1 s bow or wave still fits after a line (issue 13, suite `dialogue`); not tuned: no validation case has dialogue",
    ),
    (
        "storyboard.standing_half",
        "output frames",
        "hand-set (issue 13: 0.1 s at 30 fps either side, so a frame mid-stride with both toes down for an instant is not taken); not tuned: every validation case draws its stops",
    ),
];
