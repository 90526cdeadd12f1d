//! Every diagnostic code, defined once: its code, a title and a one-line
//! explanation, for `ekonte explain CODE` and for readers of the source.
//!
//! Codes are grouped by stage: `E00xx` syntax, `E01xx` files, `E02xx` names,
//! `E03xx` units, `E04xx` values, `E05xx` motion clips, `E06xx` ICA,
//! `E07xx` sketches, `E08xx` synthesis and benchmarks; `Wxxxx` are the
//! warnings of the same stages. A test (`tests/diagnostic_codes.rs`) keeps
//! every code used in `src/` in this table, and every code here in use.

/// One diagnostic code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Code {
    /// The code, e.g. `E0201`.
    pub code: &'static str,
    /// A few words naming the problem.
    pub title: &'static str,
    /// One line saying what it means and what to do.
    pub explanation: &'static str,
}

/// The table, sorted by code.
pub const CODES: &[Code] = &[
    Code {
        code: "E0001",
        title: "file too large",
        explanation: "A storyboard file is larger than the 8 MiB limit.",
    },
    Code {
        code: "E0002",
        title: "not UTF-8",
        explanation: "A storyboard must be UTF-8 text.",
    },
    Code {
        code: "E0003",
        title: "control character",
        explanation: "The source holds a control or invisible character that is not allowed.",
    },
    Code {
        code: "E0004",
        title: "unterminated string",
        explanation: "A string is opened with `\"` but not closed on the same line.",
    },
    Code {
        code: "E0005",
        title: "nesting too deep",
        explanation: "Brackets and braces nest deeper than the limit.",
    },
    Code {
        code: "E0006",
        title: "unclosed parenthesis",
        explanation: "A `(` has no matching `)`.",
    },
    Code {
        code: "E0007",
        title: "unexpected closing bracket",
        explanation: "A `)`, `]` or `}` has nothing to close.",
    },
    Code {
        code: "E0008",
        title: "number too large",
        explanation: "A number literal does not fit a 64-bit float.",
    },
    Code {
        code: "E0009",
        title: "unknown escape",
        explanation: "A string holds a backslash escape that is not `\\\"`, `\\\\`, `\\n` or `\\t`.",
    },
    Code {
        code: "E0010",
        title: "unreadable line",
        explanation: "The line does not match what the block expects; the message says what was expected.",
    },
    Code {
        code: "E0011",
        title: "unknown item",
        explanation: "A top-level line starts with a word that is not an item keyword.",
    },
    Code {
        code: "E0012",
        title: "unexpected character",
        explanation: "A character that has no meaning in the language, often a full-width or typographic variant.",
    },
    Code {
        code: "E0013",
        title: "unknown unit",
        explanation: "A quantity carries a unit that is not one of s ms frames m cm mm deg rad px %.",
    },
    Code {
        code: "E0099",
        title: "more problems not shown",
        explanation: "More problems were found than are shown (at most 200); fix the ones shown first.",
    },
    Code {
        code: "E0101",
        title: "file unreadable",
        explanation: "The storyboard or an included file cannot be read (missing, a folder, a FIFO, a symlink loop).",
    },
    Code {
        code: "E0102",
        title: "include cycle",
        explanation: "Files include each other in a loop.",
    },
    Code {
        code: "E0103",
        title: "too many includes",
        explanation: "More files are included, directly or not, than the limit allows.",
    },
    Code {
        code: "E0104",
        title: "sketch not found",
        explanation: "The SVG file a `sketch` names does not exist.",
    },
    Code {
        code: "E0105",
        title: "not an SVG reference",
        explanation: "A `sketch` must name an `.svg` file, optionally with `#group`.",
    },
    Code {
        code: "E0106",
        title: "motion library not found",
        explanation: "The folder a `library` names does not exist.",
    },
    Code {
        code: "E0107",
        title: "include is not an .ekonte file",
        explanation: "An `include` must name an `.ekonte` file.",
    },
    Code {
        code: "E0201",
        title: "unknown character",
        explanation: "A name used as a character is not in the cast.",
    },
    Code {
        code: "E0202",
        title: "unknown limb",
        explanation: "A stroke names a limb the character's skeleton does not have.",
    },
    Code {
        code: "E0203",
        title: "unknown skeleton",
        explanation: "A cast entry names a skeleton that is not defined.",
    },
    Code {
        code: "E0204",
        title: "unknown pose",
        explanation: "A named pose is not defined in the storyboard or the stdlib.",
    },
    Code {
        code: "E0205",
        title: "unknown style",
        explanation: "A style name is not defined in the storyboard or the stdlib.",
    },
    Code {
        code: "E0206",
        title: "unknown shot or camera",
        explanation: "A camera names a shot or camera that is not defined.",
    },
    Code {
        code: "E0207",
        title: "unknown camera angle",
        explanation: "A camera names an angle that is not defined.",
    },
    Code {
        code: "E0208",
        title: "unknown joint",
        explanation: "A name used as a joint is not a joint of the skeleton.",
    },
    Code {
        code: "E0209",
        title: "joint defined twice",
        explanation: "Two joints or two definitions share one name.",
    },
    Code {
        code: "E0210",
        title: "unknown action",
        explanation: "A character statement uses a verb ekonte does not know.",
    },
    Code {
        code: "E0211",
        title: "unknown facing",
        explanation: "A facing is not one of the known directions.",
    },
    Code {
        code: "E0212",
        title: "keyword as a name",
        explanation: "A keyword of the language cannot name a character, pose, style or camera.",
    },
    Code {
        code: "E0213",
        title: "unknown cast argument",
        explanation: "A cast entry has an argument other than the known ones (height, …).",
    },
    Code {
        code: "E0301",
        title: "missing unit",
        explanation: "A quantity needs a unit (every quantity has one).",
    },
    Code {
        code: "E0302",
        title: "wrong kind of quantity",
        explanation: "A value of another dimension was given (a length where a duration is expected, …).",
    },
    Code {
        code: "E0303",
        title: "unit not allowed",
        explanation: "This value is a plain number and takes no unit.",
    },
    Code {
        code: "E0304",
        title: "wrong number of coordinates",
        explanation: "A point or vector has the wrong number of coordinates.",
    },
    Code {
        code: "E0401",
        title: "fps out of range",
        explanation: "fps is a whole number from 1 to 240.",
    },
    Code {
        code: "E0402",
        title: "panel duration not positive",
        explanation: "A panel must last longer than zero.",
    },
    Code {
        code: "E0403",
        title: "implausible height",
        explanation: "A character's height is outside the plausible range.",
    },
    Code {
        code: "E0404",
        title: "panels overlap",
        explanation: "A panel starts before the previous one ends.",
    },
    Code {
        code: "E0405",
        title: "panel has no duration",
        explanation: "A panel needs a duration such as `2s` or `12frames`.",
    },
    Code {
        code: "E0406",
        title: "stroke with one point",
        explanation: "A stroke needs at least two points.",
    },
    Code {
        code: "E0407",
        title: "too many characters",
        explanation: "A cast or a panel has more characters than the limit.",
    },
    Code {
        code: "E0408",
        title: "rotation over a full turn",
        explanation: "A joint rotation is larger than 360°.",
    },
    Code {
        code: "E0409",
        title: "no such independent component",
        explanation: "A style edits a component number the feature space does not have.",
    },
    Code {
        code: "E0410",
        title: "scale out of range",
        explanation: "A scale factor is outside the allowed range.",
    },
    Code {
        code: "E0411",
        title: "camera eye at its target",
        explanation: "A camera's eye and target are the same point, so it has no direction.",
    },
    Code {
        code: "E0412",
        title: "camera too far away",
        explanation: "A camera is placed farther away than the limit.",
    },
    Code {
        code: "E0413",
        title: "set twice",
        explanation: "A property, limit or key is given twice.",
    },
    Code {
        code: "E0414",
        title: "character drawn twice",
        explanation: "A character is drawn twice in one panel.",
    },
    Code {
        code: "E0415",
        title: "joint without parent",
        explanation: "A joint other than the root names no parent.",
    },
    Code {
        code: "E0416",
        title: "pass points out of order",
        explanation: "The pass points of a style must be in increasing phase.",
    },
    Code {
        code: "E0417",
        title: "limb drawn twice",
        explanation: "A limb is drawn by two strokes in one figure.",
    },
    Code {
        code: "E0418",
        title: "style uses itself",
        explanation: "A style includes itself, directly or not.",
    },
    Code {
        code: "E0419",
        title: "turn without direction",
        explanation: "`turns` needs `left`, `right` or an angle.",
    },
    Code {
        code: "E0420",
        title: "camera without eye or target",
        explanation: "A camera definition needs both an `eye` and a `target`.",
    },
    Code {
        code: "E0421",
        title: "joint offset out of range",
        explanation: "A joint offset is larger than the limit.",
    },
    Code {
        code: "E0422",
        title: "too many joints",
        explanation: "A skeleton has more joints than the limit.",
    },
    Code {
        code: "E0423",
        title: "bad joint limit",
        explanation: "A joint limit range is empty or wider than a full turn.",
    },
    Code {
        code: "E0424",
        title: "chain stroke too short",
        explanation: "A stroke drawing a chain of limbs has too few points.",
    },
    Code {
        code: "E0425",
        title: "canvas size out of range",
        explanation: "A canvas side is outside the allowed range of pixels.",
    },
    Code {
        code: "E0430",
        title: "angle names no character",
        explanation: "A camera angle is followed by a character's name, but this angle takes none (only `over-the-shoulder` does).",
    },
    Code {
        code: "E0431",
        title: "character framed twice",
        explanation: "A character is named twice after a camera's `on`; name each framed character once.",
    },
    Code {
        code: "E0432",
        title: "bad camera move",
        explanation: "A camera move lacks its amount or has one of the wrong kind (pans, tilts and orbits take angles; dollies, trucks and cranes distances; zooms a lens).",
    },
    Code {
        code: "E0433",
        title: "move timing given twice",
        explanation: "A camera move gives `from`, `over` or its easing more than once.",
    },
    Code {
        code: "E0434",
        title: "move outside its panel",
        explanation: "A camera move starts outside its panel or takes no time.",
    },
    Code {
        code: "E0435",
        title: "push or pull without framing",
        explanation: "A push in or pull out reframes the camera's subjects by another shot size, so the panel's camera must be a preset camera.",
    },
    Code {
        code: "E0436",
        title: "over-the-shoulder without a shoulder",
        explanation: "`over-the-shoulder` frames its subjects past the shoulder of another character in the foreground: name that character after the angle (`camera medium over-the-shoulder ren on aki`), and not one of the characters framed.",
    },
    Code {
        code: "E0437",
        title: "two-shot of fewer than two",
        explanation: "A `two-shot` frames two characters from one side of the line of action between them, so the panel must frame two characters (`camera two-shot on aki, ren`, or a panel about both).",
    },
    Code {
        code: "E0438",
        title: "reverse without a partner",
        explanation: "A `reverse` angle looks at its subject from the side of the character it is talking to, on the side of the line of action established: name that character after the angle (`camera medium reverse ren on aki`) unless the cast has only two characters.",
    },
    Code {
        code: "E0501",
        title: "BVH file too large",
        explanation: "A BVH file is larger than the limit for one clip.",
    },
    Code {
        code: "E0502",
        title: "unexpected token in BVH",
        explanation: "The BVH file ends early or has a token where another was expected.",
    },
    Code {
        code: "E0503",
        title: "bad BVH number",
        explanation: "A count or value in the BVH file is not a valid number.",
    },
    Code {
        code: "E0504",
        title: "unknown BVH channel",
        explanation: "A CHANNELS line names a channel other than X/Y/Z position and rotation.",
    },
    Code {
        code: "E0505",
        title: "bad channel count",
        explanation: "A BVH joint has a channel count outside 0 to 6, or a different number of names.",
    },
    Code {
        code: "E0506",
        title: "too many BVH joints",
        explanation: "The BVH hierarchy has more joints than the limit.",
    },
    Code {
        code: "E0507",
        title: "too many BVH frames",
        explanation: "The BVH header declares more frames than the limit.",
    },
    Code {
        code: "E0508",
        title: "truncated BVH motion",
        explanation: "The BVH file has fewer frame lines than its header declares.",
    },
    Code {
        code: "E0509",
        title: "wrong number of values in a frame",
        explanation: "A BVH frame line does not hold one value per channel.",
    },
    Code {
        code: "E0510",
        title: "BVH value out of range",
        explanation: "A BVH number is not finite or is too large.",
    },
    Code {
        code: "E0511",
        title: "extra BVH frames",
        explanation: "The BVH file has more frame lines than its header declares.",
    },
    Code {
        code: "E0512",
        title: "bad frame time",
        explanation: "The BVH frame time is outside 0.00001 to 10 seconds.",
    },
    Code {
        code: "E0514",
        title: "bad BVH joint name",
        explanation: "A BVH joint name is missing, too long or used twice.",
    },
    Code {
        code: "E0520",
        title: "bad retarget line",
        explanation: "A retarget map line is not `SourceJoint = humanoid_joint`.",
    },
    Code {
        code: "E0521",
        title: "source joint mapped twice",
        explanation: "A retarget map maps one source joint twice.",
    },
    Code {
        code: "E0522",
        title: "target mapped twice",
        explanation: "Two source joints map to the same humanoid joint.",
    },
    Code {
        code: "E0523",
        title: "not a humanoid joint",
        explanation: "A retarget map names a target that is not a joint of the humanoid.",
    },
    Code {
        code: "E0530",
        title: "cannot read",
        explanation: "A motion file or folder cannot be read.",
    },
    Code {
        code: "E0531",
        title: "no joint for a humanoid joint",
        explanation: "No joint of the clip maps to a humanoid joint the retargeting needs.",
    },
    Code {
        code: "E0532",
        title: "clip without frames",
        explanation: "A clip has no frames.",
    },
    Code {
        code: "E0533",
        title: "no retarget map fits",
        explanation: "No retarget map names this skeleton's hips; write a map for it.",
    },
    Code {
        code: "E0534",
        title: "no usable clips",
        explanation: "The motion library holds no usable clip (or more clips than the limit).",
    },
    Code {
        code: "E0535",
        title: "bad labels.txt line",
        explanation: "A labels.txt line is not `file content style`.",
    },
    Code {
        code: "E0536",
        title: "clip labelled twice",
        explanation: "labels.txt labels one clip twice.",
    },
    Code {
        code: "E0540",
        title: "unknown length unit",
        explanation: "The length unit of a clip cannot be told from its height; declare it.",
    },
    Code {
        code: "E0541",
        title: "clip too long once resampled",
        explanation: "A clip resampled to the library's frame rate would be too large (often a wrong `Frame Time:`).",
    },
    Code {
        code: "E0601",
        title: "empty posture matrix",
        explanation: "The data to fit a feature space on has no frames or no parameters.",
    },
    Code {
        code: "E0602",
        title: "one frame",
        explanation: "A feature space needs at least two frames.",
    },
    Code {
        code: "E0603",
        title: "non-finite posture values",
        explanation: "The posture data holds NaN or infinite values.",
    },
    Code {
        code: "E0604",
        title: "no variance",
        explanation: "Every frame is the same posture, so there is nothing to separate.",
    },
    Code {
        code: "E0605",
        title: "covariance overflows",
        explanation: "The posture values are too large for their covariance to be computed.",
    },
    Code {
        code: "E0606",
        title: "eigendecomposition failed",
        explanation: "The eigendecomposition of the covariance did not converge.",
    },
    Code {
        code: "E0610",
        title: "bad ICA settings",
        explanation: "An ICA setting is outside its valid range.",
    },
    Code {
        code: "E0620",
        title: "cannot read .npy",
        explanation: "A `.npy` file cannot be read.",
    },
    Code {
        code: "E0621",
        title: "not a .npy file",
        explanation: "The file is not a valid NumPy `.npy` file.",
    },
    Code {
        code: "E0622",
        title: "not a 2-D array",
        explanation: "The `.npy` file does not hold a 2-D array.",
    },
    Code {
        code: "E0623",
        title: ".npy size mismatch",
        explanation: "The `.npy` header promises more or fewer values than the file holds.",
    },
    Code {
        code: "E0624",
        title: "not float64",
        explanation: "The `.npy` file does not hold float64 data.",
    },
    Code {
        code: "E0625",
        title: "cannot write .npy",
        explanation: "A `.npy` file cannot be written.",
    },
    Code {
        code: "E0701",
        title: "sketch unreadable",
        explanation: "A sketch file cannot be read (a folder, a FIFO, too large, a symlink loop).",
    },
    Code {
        code: "E0702",
        title: "sketch is not XML",
        explanation: "The sketch is not well-formed XML.",
    },
    Code {
        code: "E0703",
        title: "entity in sketch",
        explanation: "A sketch declares XML entities, which are refused.",
    },
    Code {
        code: "E0704",
        title: "too many strokes",
        explanation: "A sketch has more strokes or points than the limit.",
    },
    Code {
        code: "E0705",
        title: "no such group in sketch",
        explanation: "The sketch has no group with the id or label named after `#`, or several.",
    },
    Code {
        code: "E0706",
        title: "bad SVG value",
        explanation: "An SVG attribute holds a value that cannot be read.",
    },
    Code {
        code: "E0707",
        title: "unknown limb in sketch",
        explanation: "A stroke in the sketch is labelled with a limb the skeleton does not have.",
    },
    Code {
        code: "E0708",
        title: "limb drawn twice in sketch",
        explanation: "Two strokes in the sketch draw the same limb.",
    },
    Code {
        code: "E0709",
        title: "ambiguous limb",
        explanation: "The strokes of the sketch cannot be told apart as limbs; label them.",
    },
    Code {
        code: "E0710",
        title: "figure without size",
        explanation: "All points of the figure are the same point.",
    },
    Code {
        code: "E0711",
        title: "stroke outside the panel",
        explanation: "A stroke lies far outside the panel.",
    },
    Code {
        code: "E0712",
        title: "no strokes",
        explanation: "The sketch has no strokes for this figure.",
    },
    Code {
        code: "E0713",
        title: "limb in pieces",
        explanation: "A limb is drawn as several separate strokes.",
    },
    Code {
        code: "E0801",
        title: "animation too large",
        explanation: "frames × joints of the whole animation exceed the limit; shorten it or lower the fps.",
    },
    Code {
        code: "E0840",
        title: "clip lacks a joint",
        explanation: "An evaluation clip has no joint for a part the benchmark needs.",
    },
    Code {
        code: "E0841",
        title: "no clips to evaluate",
        explanation: "The evaluation found no clips.",
    },
    Code {
        code: "E0842",
        title: "missing evaluation data",
        explanation: "`eval inbetween` needs --train and --test, or --split dev --data DIR.",
    },
    Code {
        code: "E0843",
        title: "gap too short",
        explanation: "Every evaluation gap must be at least one frame.",
    },
    Code {
        code: "E0844",
        title: "cannot write evaluation output",
        explanation: "An evaluation result cannot be written.",
    },
    Code {
        code: "E0845",
        title: "no training clips",
        explanation: "The in-betweening benchmark found no training clips.",
    },
    Code {
        code: "E0846",
        title: "no content in both styles",
        explanation: "learn-style needs a content recorded in both styles.",
    },
    Code {
        code: "E0847",
        title: "no held-out clips",
        explanation: "learn-style found no held-out clips of both styles to check on.",
    },
    Code {
        code: "E0860",
        title: "clip folder unreadable",
        explanation: "`eval storyboard-cases` could not read the folder of clips given by `--clips`.",
    },
    Code {
        code: "E0861",
        title: "no matching clips",
        explanation: "No clip of the folder has one of the requested contents and styles.",
    },
    Code {
        code: "E0862",
        title: "bad panel spacing",
        explanation: "`--n` must list whole numbers of frames between panels, at least 2.",
    },
    Code {
        code: "E0863",
        title: "cannot write a case",
        explanation: "A generated case, truth or index file could not be written; check the output folder.",
    },
    Code {
        code: "E0864",
        title: "not a Bandai Namco clip",
        explanation: "The clip lacks the joints of the benchmark's 21-joint Bandai Namco skeleton.",
    },
    Code {
        code: "E0865",
        title: "DEV-TEST clips refused",
        explanation: "Cases from the happy, tired or proud clips are DEV-TEST; pass `--allow-dev-test` only to check the generator.",
    },
    Code {
        code: "E0866",
        title: "bad camera source",
        explanation: "A case file named by `--cameras-from` could not be read as a benchmark case.",
    },
    Code {
        code: "E0871",
        title: "unknown setting",
        explanation: "A settings file names a key the settings tree does not have; the help lists the keys allowed there.",
    },
    Code {
        code: "E0872",
        title: "invalid setting",
        explanation: "A settings value has the wrong kind or range, or a settings node is not an object.",
    },
    Code {
        code: "E0873",
        title: "unreadable settings file",
        explanation: "The settings file could not be read or is not JSON.",
    },
    Code {
        code: "E0880",
        title: "unreadable script",
        explanation: "`ekonte import` could not read the screenplay: it is missing, a folder, a FIFO or a device, or not readable.",
    },
    Code {
        code: "E0881",
        title: "script not UTF-8",
        explanation: "A Fountain screenplay must be UTF-8 text; a Final Draft or PDF file must be exported to Fountain first.",
    },
    Code {
        code: "E0882",
        title: "nothing to import",
        explanation: "The screenplay has no scene heading, action paragraph or dialogue to make panels of.",
    },
    Code {
        code: "E0883",
        title: "script too large",
        explanation: "The screenplay is larger than the 8 MiB limit; import it in parts.",
    },
    Code {
        code: "E0884",
        title: "import output exists",
        explanation: "`ekonte import` does not replace an existing storyboard (it may have been edited) unless `--force` is given.",
    },
    Code {
        code: "E0885",
        title: "script too long for a storyboard",
        explanation: "The screenplay makes more panels or speaking characters than a storyboard may hold; import it in parts.",
    },
    Code {
        code: "E0886",
        title: "imported storyboard does not check",
        explanation: "The storyboard written by `ekonte import` would not pass `ekonte check`; nothing was written. This is a bug of the importer.",
    },
    Code {
        code: "E0901",
        title: "output is an input",
        explanation: "An output path names a file the compile reads (the storyboard, an include, a sketch, a clip); choose another path.",
    },
    Code {
        code: "E0902",
        title: "outputs collide",
        explanation: "Two outputs are the same file (by path or inode, a `.gltf`'s `.bin` included).",
    },
    Code {
        code: "E0903",
        title: "output is not a regular file",
        explanation: "Outputs are written only to regular files (or stdout with `-`), never to a device, FIFO or folder.",
    },
    Code {
        code: "E0904",
        title: "cannot write outputs",
        explanation: "An output could not be written; no output was replaced.",
    },
    Code {
        code: "W0099",
        title: "more warnings not shown",
        explanation: "More warnings were found than are shown (at most 200).",
    },
    Code {
        code: "W0101",
        title: "character never appears",
        explanation: "A cast member appears in no panel.",
    },
    Code {
        code: "W0102",
        title: "gap before a panel",
        explanation: "A panel starts after a gap in time.",
    },
    Code {
        code: "W0103",
        title: "no panel",
        explanation: "The storyboard has no panel, so its animation is empty.",
    },
    Code {
        code: "W0402",
        title: "limb drawn too long",
        explanation: "A limb is drawn much longer than the skeleton's, so the pose is a compromise.",
    },
    Code {
        code: "W0403",
        title: "strokes do not meet",
        explanation: "Strokes that should meet at a joint are drawn apart.",
    },
    Code {
        code: "W0404",
        title: "figure not lifted",
        explanation: "A drawn figure could not be lifted to 3D; the message says why.",
    },
    Code {
        code: "W0405",
        title: "pelvis not drawn",
        explanation: "A figure without a pelvis cannot be lifted.",
    },
    Code {
        code: "W0406",
        title: "character behind the camera",
        explanation: "A figure whose character stands behind the camera cannot be lifted.",
    },
    Code {
        code: "W0407",
        title: "drawing faces away",
        explanation: "The drawing faces away from the facing the storyboard states.",
    },
    Code {
        code: "W0430",
        title: "move ends after its panel",
        explanation: "A camera move runs past its panel's end, so the cut comes before the move reaches its end state.",
    },
    Code {
        code: "W0431",
        title: "cut crosses the line of action",
        explanation: "Two consecutive panels are staged on the same two characters, and their cameras stand on opposite sides of the line joining them: screen direction flips at the cut (who looked right now looks left). Put both cameras on one side, for example with `two-shot`, `over-the-shoulder` or `reverse`, which keep to the side established.",
    },
    Code {
        code: "W0501",
        title: "no clip for a transition",
        explanation: "No library clip joins two poses in time; the motion is a spline.",
    },
    Code {
        code: "W0502",
        title: "no clip of a kind",
        explanation: "The library has no clip of the motion asked for; others are used.",
    },
    Code {
        code: "W0503",
        title: "skeleton not retargeted",
        explanation: "A character's skeleton is not the one the library was retargeted to; its motion is interpolated.",
    },
    Code {
        code: "W0530",
        title: "clip skipped",
        explanation: "A clip of the library is damaged and is skipped; the other clips are used.",
    },
    Code {
        code: "W0531",
        title: "library entry skipped",
        explanation: "A `.bvh` entry of the library is not a regular file (a dangling link, a FIFO, a device, a folder) and is not read.",
    },
    Code {
        code: "W0532",
        title: "label for a missing clip",
        explanation: "labels.txt labels a file that is not a clip of the library.",
    },
    Code {
        code: "W0533",
        title: "labels.txt ignored",
        explanation: "labels.txt is not a regular file; clips are labelled by their file names.",
    },
    Code {
        code: "W0601",
        title: "FastICA did not converge",
        explanation: "FastICA stopped before converging; the components may be poorly separated.",
    },
    Code {
        code: "W0602",
        title: "fewer components",
        explanation: "Fewer independent components exist than were asked for.",
    },
    Code {
        code: "W0620",
        title: "cache entry unreadable",
        explanation: "A cached feature space cannot be used (unreadable, too large, damaged or forged); it is fitted anew.",
    },
    Code {
        code: "W0621",
        title: "cache entry not written",
        explanation: "A fitted feature space cannot be stored in the cache.",
    },
    Code {
        code: "W0630",
        title: "library cache entry unreadable",
        explanation: "A cached retargeted motion library cannot be used (not a regular file, too large, damaged, or stored under another key); the library is read from its BVH files instead.",
    },
    Code {
        code: "W0631",
        title: "library cache entry not written",
        explanation: "A retargeted motion library cannot be stored in the cache; the next build reads the BVH files again.",
    },
    Code {
        code: "W0701",
        title: "sketch element ignored",
        explanation: "An element of the sketch is not a stroke ekonte reads, and is ignored.",
    },
    Code {
        code: "W0860",
        title: "missing validation clip",
        explanation: "No clip has one of the requested content and style pairs; the others are generated.",
    },
    Code {
        code: "W0880",
        title: "character without a Latin name",
        explanation: "A character's name has no letter that can be written in ASCII; it is given a made-up name (`character_N`) and the script's name is kept as a comment.",
    },
    Code {
        code: "W0881",
        title: "unclosed boneyard",
        explanation: "A `/*` in the screenplay is never closed by `*/`; the rest of the script is left out.",
    },
    Code {
        code: "W0882",
        title: "unclosed note",
        explanation: "A `[[` in the screenplay is never closed by `]]` (or the note holds a blank line); it is read as text.",
    },
];

/// The entry for `code` (case-insensitive), if it is one.
pub fn lookup(code: &str) -> Option<&'static Code> {
    CODES
        .iter()
        .find(|c| c.code.eq_ignore_ascii_case(code.trim()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_sorted_without_duplicates() {
        for pair in CODES.windows(2) {
            assert!(
                pair[0].code < pair[1].code,
                "{} before {}",
                pair[0].code,
                pair[1].code
            );
        }
        assert_eq!(lookup("e0201").map(|c| c.title), Some("unknown character"));
        assert!(lookup("E9999").is_none());
    }
}
