//! The Board: the whole checked storyboard, the typed IR every later stage
//! reads. Everything here is resolved: names are indices, quantities are in
//! SI units (seconds, metres, radians), times are absolute.

use crate::diag::Diagnostic;
use crate::skeleton::Skeleton;
use crate::source::Span;
use serde::Serialize;
use std::path::PathBuf;

/// A checked storyboard.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Board {
    pub title: Option<String>,
    pub fps: u32,
    /// The motion library the storyboard asked for.
    pub library: LibraryRef,
    pub cast: Vec<Character>,
    pub panels: Vec<Panel>,
    /// End time of the last panel, in seconds.
    pub duration: f64,
    /// Number of frames of the whole animation.
    pub frames: u64,
    /// Every file this compilation read (storyboards, includes, stdlib files
    /// on disk, referenced sketches), for watching.
    pub inputs: Vec<PathBuf>,
}

/// Which motion library to use.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum LibraryRef {
    /// The default library shipped in `stdlib/motions`.
    Stdlib,
    /// A folder of clips, resolved against the storyboard's folder.
    Folder { path: PathBuf, span: Span },
}

/// A member of the cast.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Character {
    pub name: String,
    /// The skeleton, already scaled to this character's proportions (offsets
    /// still in units of `height`).
    pub skeleton: Skeleton,
    /// Standing height in metres.
    pub height: f64,
    pub span: Span,
}

/// One panel of the storyboard, at its place on the timeline.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Panel {
    pub name: Option<String>,
    /// Start and end time in seconds.
    pub start: f64,
    pub end: f64,
    /// First frame and one past the last frame.
    pub start_frame: u64,
    pub end_frame: u64,
    pub camera: Camera,
    /// How the camera frames and follows its subjects through the panel,
    /// for a preset camera (`camera medium three-quarter on aki`); `None`
    /// for an explicit or named camera, which stays where it is put.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub framing: Option<Framing>,
    /// The camera's moves inside the panel, in the order written.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub moves: Vec<CameraMove>,
    /// The size (width, height) in pixels of the picture the panel's
    /// drawings are drawn in (`canvas`): drawings are then read through the
    /// camera's own picture. `None`: each drawing is fitted to the stage.
    pub canvas: Option<[f64; 2]>,
    pub directions: Vec<String>,
    pub dialogue: Vec<Line>,
    /// Where every character on stage stands at the panel's start.
    pub stage: Vec<StagePose>,
    pub figures: Vec<Figure>,
    pub actions: Vec<Action>,
    pub styles: Vec<StyleUse>,
    pub span: Span,
}

/// A line of dialogue.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Line {
    /// Index into [`Board::cast`].
    pub speaker: usize,
    pub text: String,
    pub span: Span,
}

/// A character's place on the stage floor.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StagePose {
    pub character: usize,
    /// Position on the floor (x, z) in metres; +z is towards the audience.
    pub position: [f64; 2],
    /// Heading in radians: 0 faces the audience (+z), positive turns to the
    /// character's left (counter-clockwise seen from above).
    pub facing: f64,
    /// Whether the storyboard states the facing (a `facing` clause here or
    /// earlier, or a verb that turned the character), rather than the
    /// default: a stated facing is a prior of the drawing's lifted heading.
    pub facing_stated: bool,
}

/// A panel camera, fully resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Camera {
    pub eye: [f64; 3],
    pub target: [f64; 3],
    pub projection: Projection,
    /// The preset it came from, e.g. `full three-quarter`, if any.
    pub preset: Option<String>,
    pub span: Span,
}

/// A preset camera's framing: which shot size of which subjects, from
/// which side, and how it follows them (issue 14).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Framing {
    /// The shot size's name (`close-up`, `medium`, `full`, …).
    pub shot: String,
    /// The vertical extent (metres) and aim height (fraction of the
    /// subjects' height) of the shot's definition, used for a shot that is
    /// not one of the stdlib's body-framed sizes.
    pub extent: [f64; 2],
    /// Indices into [`Board::cast`] of the characters framed.
    pub subjects: Vec<usize>,
    /// The direction from the subjects to the camera on the stage (radians,
    /// as [`StagePose::facing`]: 0 is towards +z, the audience) and its
    /// elevation above the horizon.
    pub azimuth: f64,
    pub elevation: f64,
    /// Vertical field of view, radians.
    pub fov_y: f64,
    /// How the camera keeps its subjects framed.
    pub follow: Follow,
    /// For an over-the-shoulder shot, the character whose shoulder is in
    /// the foreground (framed with the subjects, at the frame's side).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shoulder: Option<usize>,
}

/// How a framed camera follows its subjects during a panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Follow {
    /// The camera travels alongside its subjects (the default): the shot
    /// size stays, the gait's bob and sway filtered out.
    Tracking,
    /// The camera stays where the panel starts it and pans and tilts to
    /// keep its subjects in the frame.
    Panning,
    /// A fixed camera framing everywhere its subjects go in the panel.
    Locked,
}

/// A camera move inside a panel: what changes, when and how it eases.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CameraMove {
    pub kind: MoveKind,
    /// Start, seconds after the panel's start.
    pub from: f64,
    /// Duration, seconds (at least one frame).
    pub over: f64,
    pub easing: Easing,
    pub span: Span,
}

/// What a camera move changes; angles in radians, lengths in metres.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum MoveKind {
    /// Push in or pull out to another shot size of the same subjects.
    Reframe { shot: String, extent: [f64; 2] },
    /// Turn the view about the vertical through the eye (positive to the
    /// left, counter-clockwise seen from above).
    Pan { angle: f64 },
    /// Turn the view up (positive) or down about the camera's right axis.
    Tilt { angle: f64 },
    /// Move the camera along its view by a distance (positive forward).
    Dolly { distance: f64 },
    /// Move the camera to a point, keeping its view direction.
    DollyTo { point: [f64; 3] },
    /// Move the camera sideways (positive to its right).
    Truck { distance: f64 },
    /// Raise (positive) or lower the camera, still looking at its target.
    Crane { distance: f64 },
    /// Change the vertical field of view to that of a focal length.
    Zoom { fov_y: f64 },
    /// Circle the target about the vertical (positive counter-clockwise
    /// seen from above).
    Orbit { angle: f64 },
}

/// How a move's progress runs from 0 to 1 over its duration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Easing {
    Linear,
    EaseIn,
    EaseOut,
    EaseInOut,
}

impl Easing {
    /// The eased progress of a linear progress `x` (clamped to [0, 1]).
    pub fn apply(self, x: f64) -> f64 {
        let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
        match self {
            Easing::Linear => x,
            Easing::EaseIn => x * x,
            Easing::EaseOut => 1.0 - (1.0 - x) * (1.0 - x),
            // Smoothstep: zero velocity at both ends.
            Easing::EaseInOut => x * x * (3.0 - 2.0 * x),
        }
    }
}

impl Board {
    /// E0801 when the animation would be too large to hold in memory: more
    /// than [`crate::limits::MAX_JOINT_SAMPLES`] frames × joints. `check`
    /// and `build` both ask, so that `check` never says ok to a storyboard
    /// `build` refuses.
    pub fn check_size(&self) -> Result<(), Diagnostic> {
        use crate::limits::MAX_JOINT_SAMPLES;
        let joints: u64 = self
            .cast
            .iter()
            .map(|c| c.skeleton.joints.len() as u64)
            .sum();
        let samples = joints.saturating_mul(self.frames);
        if samples <= MAX_JOINT_SAMPLES {
            return Ok(());
        }
        let mut d = Diagnostic::error(
            "E0801",
            format!(
                "the animation is too large to synthesise ({} frames × {joints} joints)",
                self.frames
            ),
        )
        .with_help(format!(
            "keep frames × joints of all characters under {MAX_JOINT_SAMPLES}: shorten the panels, lower the fps or split the storyboard"
        ));
        if let Some(last) = self.panels.last() {
            d = d.at(
                last.span,
                format!("the animation ends here, at frame {}", self.frames),
            );
        }
        Err(d)
    }
}

impl Camera {
    /// The camera's axes in stage coordinates: right, up and forward (unit,
    /// right-handed). Looking straight up or down, up is −Z; a camera whose
    /// eye is on its target looks along −Z.
    pub fn axes(&self) -> [nalgebra::Vector3<f64>; 3] {
        use nalgebra::Vector3;
        let forward = Vector3::from(self.target) - Vector3::from(self.eye);
        let forward = if forward.norm() < 1e-9 || !forward.iter().all(|x| x.is_finite()) {
            -Vector3::z()
        } else {
            forward.normalize()
        };
        let up = if forward.y.abs() > 0.999 {
            -Vector3::z()
        } else {
            Vector3::y()
        };
        let right = forward.cross(&up).normalize();
        [right, right.cross(&forward), forward]
    }

    /// Where the stage point `p` is in this camera's picture of `aspect`
    /// (width over height), in unit coordinates: 0..1 across, 0..1 down;
    /// `None` when it is behind the camera.
    pub fn picture(&self, aspect: f64, p: [f64; 3]) -> Option<[f64; 2]> {
        use nalgebra::Vector3;
        let [right, up, forward] = self.axes();
        let d = Vector3::from(p) - Vector3::from(self.eye);
        let (x, y, z) = (d.dot(&right), d.dot(&up), d.dot(&forward));
        let (nx, ny) = match self.projection {
            Projection::Perspective { fov_y } => {
                if z < 1e-3 {
                    return None;
                }
                let t = (fov_y / 2.0).tan().max(1e-6);
                (x / (z * t * aspect), y / (z * t))
            }
            Projection::Orthographic { height } => {
                let half = (height / 2.0).max(1e-6);
                (x / (half * aspect), y / half)
            }
        };
        Some([(nx + 1.0) / 2.0, (1.0 - ny) / 2.0])
    }
}

/// How a camera projects the stage.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Projection {
    /// A pinhole camera with this vertical field of view (radians).
    Perspective { fov_y: f64 },
    /// An orthographic view framing this vertical extent (metres).
    Orthographic { height: f64 },
}

/// A drawing of one character in one panel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figure {
    pub character: usize,
    pub source: FigureSource,
    pub span: Span,
}

/// Where a figure's drawing comes from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum FigureSource {
    /// Strokes written in the storyboard.
    Strokes { strokes: Vec<Stroke> },
    /// A group of an SVG file, read by the sketch stage: its strokes, with
    /// spans into the SVG file.
    Sketch {
        path: PathBuf,
        id: Option<String>,
        span: Span,
        strokes: Vec<Stroke>,
    },
    /// A named pose: joint rotations relative to the rest pose.
    Pose {
        name: String,
        joints: Vec<JointRotation>,
    },
}

/// One drawn stroke: the 2D points of a limb chain, in panel pixels (y down).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stroke {
    pub limb: String,
    /// Joint indices of the limb chain in the character's skeleton.
    pub joints: Vec<usize>,
    pub points: Vec<[f64; 2]>,
    pub span: Span,
}

/// A joint's rotation in a named pose, as X-Y-Z Euler angles in radians.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointRotation {
    pub joint: usize,
    pub angles: [f64; 3],
}

/// Something a character does during a panel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Action {
    pub character: usize,
    pub verb: Verb,
    pub target: Option<ActionTarget>,
    pub span: Span,
}

/// The action verbs; each picks clips by a content label.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verb {
    Walks,
    Runs,
    Turns,
    Waves,
    Bows,
    Jumps,
    Sits,
    Stands,
    Reaches,
    Conducts,
    Dances,
    Idles,
}

impl Verb {
    /// Every verb with its spelling.
    pub const ALL: [(&'static str, Verb); 12] = [
        ("walks", Verb::Walks),
        ("runs", Verb::Runs),
        ("turns", Verb::Turns),
        ("waves", Verb::Waves),
        ("bows", Verb::Bows),
        ("jumps", Verb::Jumps),
        ("sits", Verb::Sits),
        ("stands", Verb::Stands),
        ("reaches", Verb::Reaches),
        ("conducts", Verb::Conducts),
        ("dances", Verb::Dances),
        ("idles", Verb::Idles),
    ];

    /// The content label of the clips this verb picks (`walk`, `run`, …).
    pub fn label(self) -> &'static str {
        match self {
            Verb::Walks => "walk",
            Verb::Runs => "run",
            Verb::Turns => "turn",
            Verb::Waves => "wave",
            Verb::Bows => "bow",
            Verb::Jumps => "jump",
            Verb::Sits => "sit",
            Verb::Stands => "stand",
            Verb::Reaches => "reach",
            Verb::Conducts => "conduct",
            Verb::Dances => "dance",
            Verb::Idles => "idle",
        }
    }
}

/// Where an action goes.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum ActionTarget {
    /// A point on the stage floor (x, z) in metres.
    Point { position: [f64; 2] },
    /// Another character.
    Character { character: usize },
    /// A heading (radians, as in [`StagePose::facing`]).
    Heading { facing: f64 },
}

/// A style applied to a character from a panel on.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StyleUse {
    pub character: usize,
    /// The named style, if it was one.
    pub name: Option<String>,
    pub edits: Vec<StyleEdit>,
    pub span: Span,
}

/// One edit of an independent component's curve (1-based component index).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum StyleEdit {
    Gain {
        ic: usize,
        gain: f64,
    },
    Offset {
        ic: usize,
        offset: f64,
    },
    Speed {
        ic: usize,
        speed: f64,
    },
    /// Equations 15–18: pass points with tangent directions and weights.
    Hermite {
        ic: usize,
        points: Vec<HermitePoint>,
    },
}

/// A pass point Qᵢ of a Hermite edit: phase in [0, 1] of the curve, value,
/// tangent direction lᵢ (radians) and weight αᵢ.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HermitePoint {
    pub phase: f64,
    pub value: f64,
    pub tangent: f64,
    pub weight: f64,
}
