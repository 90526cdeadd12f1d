//! The lifting stage's settings in one tree: the single-figure lifter
//! ([`LiftOptions`]), the pose prior fitted on the library ([`PriorOptions`]
//! and how many of its frames), how a storyboard's drawings are read
//! ([`BoardSettings`]) and how one body is fitted per character
//! ([`BodyFitOptions`]); the unit and provenance of every value are in
//! [`PROVENANCE`].
//!
//! The presets differ only in the prior's stride: `ekonte build` fits the
//! prior on every third library frame, `ekonte eval lift` on every frame.

use super::board::body::BodyFitOptions;
use super::board::frame::DrawingFrame;
use super::board::BoardLiftOptions;
use super::prior::PriorOptions;
use super::solve::LiftOptions;
use serde::{Deserialize, Serialize};

/// Every knob of lifting.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// The single-figure lifter (sign search and refinement).
    pub figure: LiftOptions,
    /// The pose prior.
    pub prior: PriorOptions,
    /// Every how many library frames one goes into the pose prior (frames).
    pub prior_stride: usize,
    /// How a storyboard's drawn figures are read.
    pub board: BoardSettings,
    /// One body per character from its canvas drawings.
    pub body: BodyFitOptions,
}

/// How a storyboard's drawn figures are read (see [`BoardLiftOptions`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoardSettings {
    /// How a drawing without a canvas relates to the camera's picture
    /// (`"fitted"`, or `{"panel": {"width": px, "height": px}}`); a panel
    /// with a canvas is always read through its picture.
    pub frame: DrawingFrame,
    /// A character's key pose lifted at most this many seconds before a
    /// panel starts is a neighbour of the lift (seconds).
    pub coherence_seconds: f64,
    /// Fit the bone lengths of figures drawn on a canvas instead of holding
    /// them.
    pub fit_lengths: bool,
}

impl Settings {
    /// What `ekonte build` uses.
    pub fn storyboard() -> Settings {
        let board = BoardLiftOptions::default();
        Settings {
            figure: board.lift,
            prior: PriorOptions::default(),
            prior_stride: 3,
            board: BoardSettings {
                frame: board.frame,
                coherence_seconds: board.coherence_seconds,
                fit_lengths: board.fit_lengths,
            },
            body: board.body,
        }
    }

    /// What `ekonte eval lift` uses: the prior from every library frame
    /// (the board and body knobs are not used by the benchmark and keep
    /// their values).
    pub fn benchmark() -> Settings {
        Settings {
            prior_stride: 1,
            ..Settings::storyboard()
        }
    }

    /// The options of [`super::board::lift_board_fitted`].
    pub fn board_options(&self) -> BoardLiftOptions {
        BoardLiftOptions {
            frame: self.board.frame,
            lift: self.figure,
            coherence_seconds: self.board.coherence_seconds,
            fit_lengths: self.board.fit_lengths,
            body: self.body,
        }
    }
}

impl Default for Settings {
    /// The storyboard preset.
    fn default() -> Settings {
        Settings::storyboard()
    }
}

/// Where the single-figure lifter's hand-tuned values come from: chosen
/// while `eval lift` was written, whose test figures are DEV-TEST (issue 12
/// notes the lifter was tuned there).
const LIFTER: &str =
    "set with the lifter and `eval lift` (c7d11b8), judged on DEV-TEST figures, MPJPE; to be retuned on DEV-TRAIN validation";

/// Unit and provenance of every leaf of [`Settings`]: (path below `lift`,
/// unit, how the value was chosen). Commits are of this repository.
pub const PROVENANCE: &[(&str, &str, &str)] = &[
    (
        "figure.candidates",
        "library poses",
        "6: same accuracy, half the time on `eval lift` DEV-TEST (24e5162); to be retuned on DEV-TRAIN validation",
    ),
    (
        "figure.library_poses",
        "library poses",
        "6 (as many as the sign search starts from, so no extra search): `eval lift` DEV-TRAIN validation split with signs.library 10, depth order (ortho, clean, exact) 0.9544 / 0.9562 / 0.9568 with 6 / 24 / 64 poses, stdlib 2 % ortho 79.7 / 79.9 / 80.2 mm; storyboard validation split summed panel + in-between 687.9 mm with 64 (685.1 without the term), so the larger pools were not kept",
    ),
    (
        "figure.neighbour_facing",
        "weight per squared unit-direction distance, in squared hundredths of the summed bone length",
        "4: DEV-TRAIN validation split (held-out sad/old/active), fixed exact+sketch N15+N30, summed panel + in-between MPJPE 693.9 mm with 0, 688.4 with 4 (sketch N30 facing 14.0 → 12.7°); 1/4/16 were compared (692.2/686.1/692.1) when it applied to every figure, which pulled exact drawings toward a wrong stated facing",
    ),
    ("figure.signs.rules", "weight per squared rule violation", LIFTER),
    ("figure.signs.prior", "weight per squared Mahalanobis distance", LIFTER),
    ("figure.signs.temporal", "weight per squared unit-direction distance", LIFTER),
    (
        "figure.signs.facing",
        "weight per squared unit-direction distance (4 = turned about)",
        "hand-set: turning about costs two broken rules (1191968, FACING_WEIGHT); kept on the DEV-TRAIN validation split, fixed exact+sketch N15+N30, summed panel + in-between MPJPE 686.6/686.1/687.0 mm for 3/10/30 (no effect beyond noise)",
    ),
    (
        "figure.signs.library",
        "weight per squared unit-direction distance, summed over bones",
        "10: `eval lift` DEV-TRAIN validation split (library without sad/old/active, test those 33 clips, --every 4), stdlib proportions 2 % noise ortho/pinhole MPJPE 80.7/76.6 mm with 0, 80.1/76.5 with 2, 79.7/74.6 with 10, 78.8/74.9 with 30 (exact clean 9.3 → 10.5 mm, depth order 0.954 → 0.951 with 30); storyboard validation split (fixed exact+sketch N15+N30, summed panel + in-between MPJPE) 685.1 mm with 0, 686.0 with 10: no effect beyond noise there",
    ),
    (
        "figure.refine.reprojection_sigma",
        "metres at the pelvis (floor when estimate_noise)",
        "2 mm floor with the length fit (b828c04), judged on `eval lift` DEV-TEST; to be retuned on DEV-TRAIN validation",
    ),
    ("figure.refine.prior", "weight per squared Mahalanobis distance", LIFTER),
    (
        "figure.refine.temporal_sigma",
        "unit-direction distance",
        "0.6: chosen on the DEV-TRAIN validation split (held-out sad/old/active), fixed exact+sketch N15+N30, mean panel + in-between MPJPE (0.15/0.3/0.6/1.2/2.4 tried)",
    ),
    ("figure.refine.limit_sigma", "radians over a joint limit", LIFTER),
    (
        "figure.refine.length_sigma",
        "log-ratio (0: lengths held)",
        "0 with exact lengths; replaced by figure.approximate.length_sigma for proportions",
    ),
    (
        "figure.refine.stature_sigma",
        "relative (0: free)",
        "0 with exact lengths; replaced by figure.approximate.stature_sigma for proportions",
    ),
    (
        "figure.refine.facing_sigma",
        "sine of the facing error (0: the drawing alone)",
        "0.05: DEV-TRAIN storyboard validation split (held-out sad/old/active), fixed sketch N15+N30 (exact drawings mark the hips, so the row is not used), mean panel + in-between MPJPE 213.8 mm without, 205.0 with 0.02, 204.1 with 0.03, 203.4 with 0.05, 206.5 with 0.1, 210.5 with 0.2, 211.4 with 0.4 (sketch facing 11.8 → 3.4°); the cases state the true facing, so a written one a user only estimates is held as tightly",
    ),
    ("figure.estimate_noise", "on/off", LIFTER),
    ("figure.lm.max_iterations", "iterations", LIFTER),
    ("figure.lm.initial_damping", "fraction of diag(JᵀJ)", LIFTER),
    ("figure.lm.tolerance", "relative cost decrease", LIFTER),
    (
        "figure.approximate.length_sigma",
        "log-ratio",
        "hand-set wide from rig differences (Bandai Namco vs stdlib bones, b828c04), not tuned",
    ),
    (
        "figure.approximate.stature_sigma",
        "relative",
        "hand-set with the length fit (b828c04): the height is known; judged on `eval lift` DEV-TEST stdlib rows",
    ),
    ("prior.variance_floor", "squared unit-direction distance", LIFTER),
    (
        "prior.library_stride",
        "training poses",
        "8: same accuracy, half the time on `eval lift` DEV-TEST (24e5162)",
    ),
    (
        "prior_stride",
        "library frames",
        "storyboard 3: hand-set for build time when lifting entered builds (460c8b8), not tuned; benchmark 1: `eval lift` fits the prior on every frame",
    ),
    (
        "board.frame",
        "fitted | panel {width, height px}",
        "fitted: the language's behaviour without a canvas (e43b766)",
    ),
    (
        "board.coherence_seconds",
        "seconds",
        "hand-set with the board lifter (e43b766), not tuned",
    ),
    (
        "board.fit_lengths",
        "on/off",
        "on: one body per character (a16ab42)",
    ),
    (
        "body.ratio_bounds",
        "ratio to the declared bone [min, max]",
        "hand-set wider than real bodies differ from the stdlib's (a16ab42), not tuned",
    ),
    (
        "body.min_drawings",
        "drawings",
        "hand-set: one view leaves length and foreshortening entangled (1191968), not tuned",
    ),
    (
        "body.drawn_quantile",
        "quantile (0 to 1)",
        "0.5: chosen on the DEV-TRAIN validation split (held-out sad/old/active), fixed exact N15+N30, mean panel + in-between MPJPE (0.5/0.7/0.9 tried)",
    ),
    (
        "body.drawn_slack",
        "ratio",
        "hand-set (a16ab42), not tuned",
    ),
    (
        "body.scale_only",
        "on/off",
        "on: DEV-TRAIN validation split (held-out sad/old/active), exact N15+N30, mean panel + in-between MPJPE fixed 110.1 -> 91.3 mm, tracking 112.0 -> 90.8 mm (sketches mark no bones: unchanged)",
    ),
    (
        "body.unfitted_length_sigma",
        "log-ratio",
        "0.2: DEV-TRAIN validation split (held-out sad/old/active), fixed sketch N15+N30, mean panel + in-between MPJPE 233.0 (held) / 224.6 / 220.2 / 212.9 / 214.3 / 212.9 mm for 0 / 0.05 / 0.1 / 0.2 / 0.5 / 1.0",
    ),
    (
        "body.scale_quantile",
        "quantile (0 to 1)",
        "0.7: DEV-TRAIN validation split (held-out sad/old/active), fixed exact N15+N30, mean panel + in-between MPJPE 101.8/95.5/91.3/92.7/94.0/92.8/97.1/104.0/150.7 mm for 0.5/0.6/0.7/0.75/0.8/0.85/0.9/0.95/1.0",
    ),
];
