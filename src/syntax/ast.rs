//! The syntax tree of a storyboard file: what was written, with spans and
//! comments, before any name is resolved or unit checked.

use crate::source::Span;

/// A parsed `.ekonte` file.
#[derive(Debug, Clone, PartialEq)]
pub struct File {
    pub items: Block<Item>,
}

/// A list of entries (a file, or the inside of a `{ … }`) with the comments
/// that stand on their own lines after the last entry.
#[derive(Debug, Clone, PartialEq)]
pub struct Block<T> {
    pub entries: Vec<Entry<T>>,
    pub end_comments: Vec<Comment>,
}

impl<T> Default for Block<T> {
    fn default() -> Self {
        Block {
            entries: Vec::new(),
            end_comments: Vec::new(),
        }
    }
}

impl<T> Block<T> {
    /// The entries' values, without comments.
    pub fn iter(&self) -> impl Iterator<Item = &T> {
        self.entries.iter().map(|e| &e.value)
    }
}

/// One entry of a block with the comments around it.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry<T> {
    pub value: T,
    pub span: Span,
    /// Comments on their own lines just before the entry.
    pub comments_before: Vec<Comment>,
    /// A comment at the end of the entry's line.
    pub trailing: Option<Comment>,
    /// Whether an empty line separates this entry from the previous one.
    pub blank_before: bool,
}

/// A `// …` comment (the text includes the slashes).
#[derive(Debug, Clone, PartialEq)]
pub struct Comment {
    pub text: String,
    pub span: Span,
    pub blank_before: bool,
}

/// A name as written.
#[derive(Debug, Clone, PartialEq)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

/// A string literal, escapes resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct Str {
    pub value: String,
    /// The text between the quotes as written.
    pub raw: String,
    pub span: Span,
}

/// A unit written after a number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Unit {
    Seconds,
    Milliseconds,
    Frames,
    Metres,
    Centimetres,
    Millimetres,
    Degrees,
    Radians,
    Pixels,
    Percent,
}

impl Unit {
    /// The unit's spelling in the language.
    pub fn as_str(self) -> &'static str {
        match self {
            Unit::Seconds => "s",
            Unit::Milliseconds => "ms",
            Unit::Frames => " frames",
            Unit::Metres => "m",
            Unit::Centimetres => "cm",
            Unit::Millimetres => "mm",
            Unit::Degrees => "deg",
            Unit::Radians => "rad",
            Unit::Pixels => "px",
            Unit::Percent => "%",
        }
    }

    /// The unit named by its spelling (`frames` may be written after a space).
    pub fn parse(text: &str) -> Option<Unit> {
        Some(match text.trim_start() {
            "s" => Unit::Seconds,
            "ms" => Unit::Milliseconds,
            "frames" => Unit::Frames,
            "m" => Unit::Metres,
            "cm" => Unit::Centimetres,
            "mm" => Unit::Millimetres,
            "deg" => Unit::Degrees,
            "rad" => Unit::Radians,
            "px" => Unit::Pixels,
            "%" => Unit::Percent,
            _ => return None,
        })
    }
}

/// A number with an optional unit, e.g. `1.62m`, `30`, `12 frames`.
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    /// The value as parsed; may be infinite when the literal overflows (the
    /// checker reports that).
    pub value: f64,
    pub unit: Option<Unit>,
    /// The number as written, so the formatter keeps it.
    pub raw: String,
    pub span: Span,
}

/// A parenthesised list of quantities: a 2D or 3D point, or angles.
#[derive(Debug, Clone, PartialEq)]
pub struct Tuple {
    pub items: Vec<Quantity>,
    pub span: Span,
}

/// A top-level item.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    Title(Str),
    Fps(Quantity),
    Canvas(Canvas),
    Library(Str),
    Include(Str),
    Cast(Block<CastEntry>),
    Panel(Panel),
    Pose(PoseDef),
    Style(StyleDef),
    Camera(CameraDef),
    Shot(ShotDef),
    Angle(AngleDef),
    Skeleton(SkeletonDef),
    Retarget(RetargetDef),
}

/// `odette: humanoid(height: 1.62m, arms: 1.05)`.
#[derive(Debug, Clone, PartialEq)]
pub struct CastEntry {
    pub name: Ident,
    pub skeleton: Ident,
    pub args: Vec<Arg>,
}

/// `name: quantity` inside a call.
#[derive(Debug, Clone, PartialEq)]
pub struct Arg {
    pub name: Ident,
    pub value: Quantity,
}

/// `panel "name" at 3s for 2s { … }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub keyword: Span,
    pub name: Option<Str>,
    pub start: Option<Quantity>,
    pub duration: Option<Quantity>,
    pub body: Block<PanelStmt>,
}

/// `canvas 480x360`: the size in pixels of the pictures drawings are drawn
/// in (at the top of a file for every panel, or in one panel for itself).
#[derive(Debug, Clone, PartialEq)]
pub struct Canvas {
    /// Width and height as written (pixels; a `px` may follow each).
    pub width: Quantity,
    pub height: Quantity,
    pub span: Span,
}

/// A statement inside a panel.
#[derive(Debug, Clone, PartialEq)]
pub enum PanelStmt {
    Canvas(Canvas),
    Camera(CameraSpec),
    /// `camera pans 30deg over 2s`.
    CameraMove(MoveSpec),
    Direction(Str),
    Say {
        speaker: Ident,
        line: Str,
    },
    Place {
        who: Ident,
        at: Option<Tuple>,
        facing: Option<Facing>,
    },
    Draws {
        who: Ident,
        strokes: Block<Stroke>,
    },
    Sketch {
        who: Ident,
        path: Str,
    },
    Pose {
        who: Ident,
        pose: Ident,
    },
    Style {
        who: Ident,
        style: StyleRef,
    },
    Action {
        who: Ident,
        verb: Ident,
        arg: Option<ActionArg>,
    },
}

/// The camera of a panel.
#[derive(Debug, Clone, PartialEq)]
pub enum CameraSpec {
    /// `camera full three-quarter on odette`, or a named camera `camera crane`.
    Preset {
        shot: Ident,
        angle: Option<Ident>,
        /// The character an angle names (`over-the-shoulder ren`).
        angle_of: Option<Ident>,
        /// The first subject after `on`.
        on: Option<Ident>,
        /// Further subjects (`on aki, ren`).
        more: Vec<Ident>,
        /// `locked`, `tracking` or `panning`.
        follow: Option<Ident>,
    },
    /// `camera { eye (…) target (…) lens 35mm }`.
    Explicit(Block<CameraProp>),
}

/// A camera move inside a panel: `camera pushes in to close-up over 1s`.
#[derive(Debug, Clone, PartialEq)]
pub struct MoveSpec {
    /// `pushes`, `pulls`, `pans`, `tilts`, `dollies`, `trucks`, `cranes`,
    /// `zooms` or `orbits`.
    pub verb: Ident,
    /// `in` or `out`.
    pub way: Option<Ident>,
    /// Whether `to` was written before the argument.
    pub to: bool,
    pub arg: Option<MoveArg>,
    /// `over 1s`, `from 0.5s` and easings, in the order written.
    pub timing: Vec<MoveTiming>,
}

/// What a camera move goes to or by.
#[derive(Debug, Clone, PartialEq)]
pub enum MoveArg {
    /// A point `(x, y, z)`.
    Point(Tuple),
    /// An angle, a length or a focal length.
    Amount(Quantity),
    /// A word (a shot size, a direction), with an amount after a direction
    /// (`right 1m`).
    Word(Ident, Option<Quantity>),
}

/// A move's timing clause.
#[derive(Debug, Clone, PartialEq)]
pub enum MoveTiming {
    Over(Quantity),
    From(Quantity),
    /// `linear`, `ease-in`, `ease-out` or `ease-in-out`.
    Ease(Ident),
}

/// One property of an explicit camera.
#[derive(Debug, Clone, PartialEq)]
pub enum CameraProp {
    Eye(Tuple),
    Target(Tuple),
    Lens(Quantity),
    Fov(Quantity),
    /// `orthographic 3m`: an orthographic view framing this height.
    Orthographic(Quantity),
}

/// Which way a character faces.
#[derive(Debug, Clone, PartialEq)]
pub enum Facing {
    /// `left`, `right`, `front`, `back`, `camera`.
    Word(Ident),
    /// A heading angle.
    Angle(Quantity),
    /// `toward siegfried`.
    Toward(Ident),
}

/// `arm.l (210,185) (185,230) (170,270)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Stroke {
    pub limb: Ident,
    pub points: Vec<Tuple>,
    /// `head circle (212, 130) r 15px`: the centre and the radius of a
    /// closed stroke, instead of points.
    pub circle: Option<Circle>,
}

/// The centre and radius of `head circle (212, 130) r 15px`.
#[derive(Debug, Clone, PartialEq)]
pub struct Circle {
    pub centre: Tuple,
    pub radius: Quantity,
    pub span: Span,
}

/// A style used in a panel: a named one or edits written in place.
#[derive(Debug, Clone, PartialEq)]
pub enum StyleRef {
    Named(Ident),
    Inline(Block<StyleEdit>),
}

/// The argument of an action verb.
#[derive(Debug, Clone, PartialEq)]
pub enum ActionArg {
    /// `to (1m, 0m)`.
    Point(Tuple),
    /// `toward siegfried`.
    Toward(Ident),
    /// `turns 90deg`.
    Amount(Quantity),
    /// `turns left`.
    Word(Ident),
}

/// `pose arabesque { thigh.r (80deg, 0deg, 0deg) … }`.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseDef {
    pub name: Ident,
    pub joints: Block<PoseJoint>,
}

/// A joint rotation in a named pose.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseJoint {
    pub joint: Ident,
    pub angles: Tuple,
}

/// `style tired { ic 1 gain 0.7 … }`.
#[derive(Debug, Clone, PartialEq)]
pub struct StyleDef {
    pub name: Ident,
    pub edits: Block<StyleEdit>,
}

/// One edit of a style.
#[derive(Debug, Clone, PartialEq)]
pub enum StyleEdit {
    /// `use tired`: the edits of another named style.
    Use(Ident),
    /// `ic 2 gain 1.4`: scale a component curve about its mean.
    Gain { ic: Quantity, value: Quantity },
    /// `ic 2 offset 0.3`: shift a component curve.
    Offset { ic: Quantity, value: Quantity },
    /// `ic 2 speed 0.8`: play a component curve faster or slower.
    Speed { ic: Quantity, value: Quantity },
    /// `ic 3 hermite { point 0% 0.1 tangent 0deg weight 1 … }` (equations 15–18).
    Hermite {
        ic: Quantity,
        points: Block<HermitePoint>,
    },
}

/// A pass point of a Hermite edit.
#[derive(Debug, Clone, PartialEq)]
pub struct HermitePoint {
    pub phase: Quantity,
    pub value: Quantity,
    pub tangent: Option<Quantity>,
    pub weight: Option<Quantity>,
}

/// `camera crane { eye (…) target (…) lens 24mm }`.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraDef {
    pub name: Ident,
    pub props: Block<CameraProp>,
}

/// `shot full frames 2.2m height 50%`: a preset shot size.
#[derive(Debug, Clone, PartialEq)]
pub struct ShotDef {
    pub name: Ident,
    pub frames: Quantity,
    pub height: Quantity,
}

/// `angle high azimuth 0deg elevation 30deg`: a preset camera angle.
#[derive(Debug, Clone, PartialEq)]
pub struct AngleDef {
    pub name: Ident,
    pub azimuth: Quantity,
    pub elevation: Quantity,
}

/// `skeleton humanoid { joint … limb … }`.
#[derive(Debug, Clone, PartialEq)]
pub struct SkeletonDef {
    pub name: Ident,
    pub stmts: Block<SkeletonStmt>,
}

/// A statement of a skeleton definition.
#[derive(Debug, Clone, PartialEq)]
pub enum SkeletonStmt {
    Joint(JointDef),
    /// `limb NAME: JOINT…`, or `chain NAME: JOINT…` (`chain` true).
    Limb {
        name: Ident,
        joints: Vec<Ident>,
        chain: bool,
    },
}

/// `joint shin.l from thigh.l offset (0, -0.245, 0) limits x 0deg..150deg`.
#[derive(Debug, Clone, PartialEq)]
pub struct JointDef {
    pub name: Ident,
    pub parent: Option<Ident>,
    pub offset: Tuple,
    pub limits: Vec<LimitDef>,
}

/// `x -30deg..45deg`.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitDef {
    pub axis: Ident,
    pub min: Quantity,
    pub max: Quantity,
}

/// `retarget cmu { "LeftUpLeg" -> thigh.l … }`.
#[derive(Debug, Clone, PartialEq)]
pub struct RetargetDef {
    pub name: Ident,
    pub entries: Block<RetargetEntry>,
}

/// One joint-name mapping.
#[derive(Debug, Clone, PartialEq)]
pub struct RetargetEntry {
    /// The source joint name (written as a name or a string).
    pub source: Str,
    pub quoted: bool,
    pub target: Ident,
}
