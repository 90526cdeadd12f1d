//! BVH reader: the `HIERARCHY` and `MOTION` sections of a Biovision file,
//! any channel order, position channels on any joint, tabs and CRLF.
//!
//! Every problem is a diagnostic pointing at the offending bytes. Nothing is
//! allocated in proportion to a count read from the file before that count is
//! checked against [`BvhLimits`], and frames are stored as they are read.

use super::clip::{Channel, Clip, ClipJoint, ClipSkeleton};
use super::euler;
use crate::diag::{Diagnostic, Diagnostics};
use crate::input_file::{read_regular, ReadError};
use crate::source::{FileId, SourceMap, Span};
use nalgebra::{UnitQuaternion, Vector3};
use std::path::Path;

/// Bounds on what a BVH file may contain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BvhLimits {
    /// Largest file read, in bytes.
    pub max_bytes: usize,
    /// Most joints (End Sites not counted).
    pub max_joints: usize,
    /// Most frames.
    pub max_frames: usize,
    /// Longest joint name, in bytes.
    pub max_name: usize,
}

impl Default for BvhLimits {
    fn default() -> BvhLimits {
        BvhLimits {
            max_bytes: 256 * 1024 * 1024,
            max_joints: 512,
            max_frames: 1_000_000,
            max_name: 256,
        }
    }
}

/// Largest magnitude accepted for any number in a BVH file.
const MAX_MAGNITUDE: f64 = 1e9;
/// Errors collected from the motion section before giving up.
const MAX_ERRORS: usize = 20;

/// Reads and parses the BVH file at `path`, adding its text to `map`.
pub fn read_bvh(path: &Path, map: &mut SourceMap) -> Result<(FileId, Clip), Diagnostics> {
    read_bvh_with(path, map, &BvhLimits::default())
}

/// [`read_bvh`] with explicit limits.
pub fn read_bvh_with(
    path: &Path,
    map: &mut SourceMap,
    limits: &BvhLimits,
) -> Result<(FileId, Clip), Diagnostics> {
    let bytes = read_regular(path, limits.max_bytes as u64).map_err(|e| match e {
        ReadError::TooLarge(len) => vec![Diagnostic::error(
            "E0501",
            format!(
                "`{}` is {len} bytes, more than the {} allowed for a BVH file",
                path.display(),
                limits.max_bytes
            ),
        )],
        e => vec![Diagnostic::error(
            "E0530",
            format!("cannot read `{}`: {e}", path.display()),
        )],
    })?;
    let text = String::from_utf8_lossy(&bytes).into_owned();
    let file = map.add(path, text);
    let clip = parse_bvh_with(&map.get(file).text, file, limits)?;
    Ok((file, clip))
}

/// Parses BVH `text`, the contents of `file`.
pub fn parse_bvh(text: &str, file: FileId) -> Result<Clip, Diagnostics> {
    parse_bvh_with(text, file, &BvhLimits::default())
}

/// [`parse_bvh`] with explicit limits.
pub fn parse_bvh_with(text: &str, file: FileId, limits: &BvhLimits) -> Result<Clip, Diagnostics> {
    if text.len() > limits.max_bytes {
        return Err(vec![Diagnostic::error(
            "E0501",
            format!(
                "the BVH text is {} bytes, more than the {} allowed",
                text.len(),
                limits.max_bytes
            ),
        )]);
    }
    let mut p = Parser {
        text,
        // A UTF-8 byte order mark, as some Windows tools write, is skipped.
        pos: if text.starts_with('\u{feff}') { 3 } else { 0 },
        file,
        limits,
    };
    let skeleton = p.hierarchy().map_err(|d| vec![d])?;
    p.motion(skeleton)
}

struct Parser<'a> {
    text: &'a str,
    pos: usize,
    file: FileId,
    limits: &'a BvhLimits,
}

impl<'a> Parser<'a> {
    fn span(&self, start: usize, end: usize) -> Span {
        Span::new(self.file, start, end)
    }

    /// An empty span at the end of the text, for "unexpected end of file".
    fn eof_span(&self) -> Span {
        let end = self.text.len();
        let start = self.text[..end].trim_end().len();
        self.span(start.min(end), end)
    }

    fn skip_ws(&mut self) {
        let b = self.text.as_bytes();
        while self.pos < b.len() && b[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
    }

    /// The next token (a run of non-blank bytes; braces stand alone).
    fn token(&mut self) -> Option<(&'a str, Span)> {
        self.skip_ws();
        let b = self.text.as_bytes();
        let start = self.pos;
        if start >= b.len() {
            return None;
        }
        if b[start] == b'{' || b[start] == b'}' {
            self.pos += 1;
        } else {
            while self.pos < b.len()
                && !b[self.pos].is_ascii_whitespace()
                && b[self.pos] != b'{'
                && b[self.pos] != b'}'
            {
                self.pos += 1;
            }
        }
        // Token boundaries are ASCII bytes, so slicing stays on char boundaries.
        Some((&self.text[start..self.pos], self.span(start, self.pos)))
    }

    fn expect_token(&mut self, what: &str) -> Result<(&'a str, Span), Diagnostic> {
        self.token().ok_or_else(|| {
            Diagnostic::error("E0502", format!("unexpected end of file, expected {what}"))
                .at(self.eof_span(), "the file ends here")
                .with_help("the file may be truncated")
        })
    }

    fn expect_word(&mut self, word: &str) -> Result<Span, Diagnostic> {
        let (tok, span) = self.expect_token(&format!("`{word}`"))?;
        if tok.eq_ignore_ascii_case(word) {
            Ok(span)
        } else {
            Err(Diagnostic::error(
                "E0502",
                format!("expected `{word}`, found `{}`", clip_text(tok)),
            )
            .at(span, format!("expected `{word}`")))
        }
    }

    fn number(&mut self, what: &str) -> Result<(f64, Span), Diagnostic> {
        let (tok, span) = self.expect_token(what)?;
        parse_number(tok, span, what).map(|v| (v, span))
    }

    /// The rest of the line (up to a brace), trimmed: a joint name.
    fn name(&mut self, keyword: Span) -> Result<(String, Span), Diagnostic> {
        let b = self.text.as_bytes();
        while self.pos < b.len() && (b[self.pos] == b' ' || b[self.pos] == b'\t') {
            self.pos += 1;
        }
        let start = self.pos;
        while self.pos < b.len() && !matches!(b[self.pos], b'\n' | b'\r' | b'{' | b'}') {
            self.pos += 1;
        }
        let raw = &self.text[start..self.pos];
        let name = raw.trim_end();
        let span = self.span(start, start + name.len());
        if name.is_empty() {
            return Err(Diagnostic::error("E0502", "a joint needs a name")
                .at(keyword, "no name after this"));
        }
        if name.len() > self.limits.max_name {
            return Err(Diagnostic::error(
                "E0514",
                format!("joint name longer than {} bytes", self.limits.max_name),
            )
            .at(span, "this name"));
        }
        Ok((name.to_string(), span))
    }

    fn offset(&mut self) -> Result<Vector3<f64>, Diagnostic> {
        self.expect_word("OFFSET")?;
        let (x, _) = self.number("the offset's X")?;
        let (y, _) = self.number("the offset's Y")?;
        let (z, _) = self.number("the offset's Z")?;
        Ok(Vector3::new(x, y, z))
    }

    fn channels(&mut self) -> Result<Vec<Channel>, Diagnostic> {
        self.expect_word("CHANNELS")?;
        let (count, span) = self.number("the channel count")?;
        if count.fract() != 0.0 || !(0.0..=6.0).contains(&count) {
            return Err(Diagnostic::error(
                "E0505",
                format!("a joint has 0 to 6 channels, not {count}"),
            )
            .at(span, "channel count"));
        }
        let mut out: Vec<Channel> = Vec::with_capacity(count as usize);
        for _ in 0..count as usize {
            let (tok, tspan) = self.expect_token("a channel name")?;
            let Some(c) = Channel::from_name(tok) else {
                let names = [
                    "Xposition",
                    "Yposition",
                    "Zposition",
                    "Xrotation",
                    "Yrotation",
                    "Zrotation",
                ];
                let mut d =
                    Diagnostic::error("E0504", format!("unknown channel `{}`", clip_text(tok)))
                        .at(tspan, "not a BVH channel");
                d = match crate::diag::did_you_mean(tok, names) {
                    Some(s) => d.with_help(format!(
                        "did you mean `{s}`? (or the CHANNELS count {count} is too large)"
                    )),
                    None => d.with_help(format!("channels are {}", names.join(", "))),
                };
                return Err(d);
            };
            if out.contains(&c) {
                return Err(Diagnostic::error(
                    "E0505",
                    format!("channel `{}` listed twice", c.name()),
                )
                .at(tspan, "repeated channel"));
            }
            out.push(c);
        }
        Ok(out)
    }

    fn hierarchy(&mut self) -> Result<ClipSkeleton, Diagnostic> {
        self.expect_word("HIERARCHY")?;
        let root_kw = self.expect_word("ROOT")?;
        let mut joints: Vec<ClipJoint> = Vec::new();
        // Indices of the joints whose `{` body is open, innermost last.
        let mut stack: Vec<usize> = Vec::new();
        self.joint_header(None, root_kw, &mut joints, &mut stack)?;
        while let Some(&parent) = stack.last() {
            let (tok, span) = self.expect_token("`JOINT`, `End Site` or `}`")?;
            if tok == "}" {
                stack.pop();
            } else if tok.eq_ignore_ascii_case("JOINT") {
                if joints.len() >= self.limits.max_joints {
                    return Err(Diagnostic::error(
                        "E0506",
                        format!("more than {} joints", self.limits.max_joints),
                    )
                    .at(span, "one joint too many"));
                }
                self.joint_header(Some(parent), span, &mut joints, &mut stack)?;
            } else if tok.eq_ignore_ascii_case("End") {
                self.expect_word("Site")?;
                self.expect_word("{")?;
                let offset = self.offset()?;
                self.expect_word("}")?;
                if joints[parent].end_sites.len() >= 16 {
                    return Err(Diagnostic::error(
                        "E0506",
                        "more than 16 End Sites under one joint",
                    )
                    .at(span, "here"));
                }
                joints[parent].end_sites.push(offset);
            } else {
                return Err(Diagnostic::error(
                    "E0502",
                    format!(
                        "expected `JOINT`, `End Site` or `}}`, found `{}`",
                        clip_text(tok)
                    ),
                )
                .at(span, "unexpected")
                .with_help(
                    "a joint's body holds OFFSET, CHANNELS, then child joints and End Sites",
                ));
            }
        }
        Ok(ClipSkeleton { joints })
    }

    fn joint_header(
        &mut self,
        parent: Option<usize>,
        keyword: Span,
        joints: &mut Vec<ClipJoint>,
        stack: &mut Vec<usize>,
    ) -> Result<(), Diagnostic> {
        let (name, name_span) = self.name(keyword)?;
        if joints.iter().any(|j| j.name == name) {
            return Err(
                Diagnostic::error("E0514", format!("two joints are named `{name}`"))
                    .at(name_span, "repeated name"),
            );
        }
        self.expect_word("{")?;
        let offset = self.offset()?;
        let channels = self.channels()?;
        joints.push(ClipJoint {
            name,
            parent,
            offset,
            channels,
            end_sites: Vec::new(),
        });
        stack.push(joints.len() - 1);
        Ok(())
    }

    fn motion(&mut self, skeleton: ClipSkeleton) -> Result<Clip, Diagnostics> {
        let one = |d: Diagnostic| vec![d];
        self.expect_word("MOTION").map_err(|d| {
            vec![d.with_help("after the last `}` of the hierarchy comes `MOTION`; a second ROOT is not supported")]
        })?;
        self.expect_word("Frames:").map_err(one)?;
        let (frames, frames_span) = self.number("the frame count").map_err(one)?;
        if frames.fract() != 0.0 || frames < 0.0 {
            return Err(vec![Diagnostic::error(
                "E0503",
                "the frame count must be a whole number",
            )
            .at(frames_span, "here")]);
        }
        if frames > self.limits.max_frames as f64 {
            return Err(vec![Diagnostic::error(
                "E0507",
                format!(
                    "{frames} frames, more than the {} allowed",
                    self.limits.max_frames
                ),
            )
            .at(frames_span, "frame count")]);
        }
        let frames = frames as usize;
        self.expect_word("Frame").map_err(one)?;
        self.expect_word("Time:").map_err(one)?;
        let (frame_time, ft_span) = self.number("the frame time").map_err(one)?;
        if !(1e-5..=10.0).contains(&frame_time) {
            return Err(vec![Diagnostic::error(
                "E0512",
                format!("frame time {frame_time} s is not between 0.00001 and 10"),
            )
            .at(ft_span, "frame time in seconds")]);
        }
        let plan = ChannelPlan::new(&skeleton);
        let n = skeleton.joints.len();
        let mut clip = Clip {
            frame_time,
            root_translation: Vec::new(),
            rotations: Vec::new(),
            translations: plan.translations.then(Vec::new),
            skeleton,
        };
        // The rest of the line after the frame time belongs to the header.
        let rest = &self.text[self.pos..];
        let mut line_start = self.pos + rest.find('\n').map_or(rest.len(), |i| i + 1);
        let mut errors: Diagnostics = Vec::new();
        let mut values: Vec<f64> = Vec::with_capacity(plan.count);
        let mut read = 0usize;
        while line_start < self.text.len() && errors.len() < MAX_ERRORS {
            let rest = &self.text[line_start..];
            let line_len = rest.find('\n').unwrap_or(rest.len());
            let line = &rest[..line_len];
            let this_start = line_start;
            line_start += line_len + 1;
            if line.trim().is_empty() {
                continue;
            }
            let trimmed_len = line.trim_end().len();
            let line_span = self.span(this_start, this_start + trimmed_len);
            if read == frames {
                errors.push(
                    Diagnostic::error(
                        "E0511",
                        format!("more frame lines than the {frames} the header declares"),
                    )
                    .at(line_span, "extra frame line")
                    .at(frames_span, "frame count declared here"),
                );
                break;
            }
            values.clear();
            let mut bad = false;
            let mut offset = 0usize;
            for tok in line.split_ascii_whitespace() {
                let at = offset + line[offset..].find(tok).unwrap_or(0);
                offset = at + tok.len();
                let span = self.span(this_start + at, this_start + offset);
                match parse_number(tok, span, "a channel value") {
                    Ok(v) => values.push(v),
                    Err(d) => {
                        errors.push(d);
                        bad = true;
                        break;
                    }
                }
                if values.len() > plan.count {
                    break;
                }
            }
            if !bad && values.len() != plan.count {
                let found = if values.len() > plan.count {
                    format!("more than {}", plan.count)
                } else {
                    values.len().to_string()
                };
                errors.push(
                    Diagnostic::error(
                        "E0509",
                        format!(
                            "frame {} has {found} values, the hierarchy declares {} channels",
                            read + 1,
                            plan.count
                        ),
                    )
                    .at(line_span, format!("expected {} values", plan.count))
                    .with_help("every frame line holds one value per channel, in hierarchy order"),
                );
            }
            if errors.is_empty() {
                plan.apply(&values, &mut clip, n);
            }
            read += 1;
        }
        if errors.is_empty() && read < frames {
            errors.push(
                Diagnostic::error("E0508", format!("truncated motion: the header declares {frames} frames, the file has {read}"))
                    .at(self.eof_span(), "the file ends here")
                    .at(frames_span, "frame count declared here")
                    .with_help("the file may have been cut off; re-export it or correct `Frames:`"),
            );
        }
        if errors.is_empty() {
            Ok(clip)
        } else {
            Err(errors)
        }
    }
}

/// Where each value of a frame line goes.
struct ChannelPlan {
    /// Total values per frame line.
    count: usize,
    /// Per joint: index of its first value, its channels.
    joints: Vec<(usize, Vec<Channel>)>,
    /// Whether a joint below the root has position channels.
    translations: bool,
}

impl ChannelPlan {
    fn new(skeleton: &ClipSkeleton) -> ChannelPlan {
        let mut first = 0;
        let joints = skeleton
            .joints
            .iter()
            .map(|j| {
                let entry = (first, j.channels.clone());
                first += j.channels.len();
                entry
            })
            .collect();
        let translations = skeleton.joints.iter().skip(1).any(ClipJoint::has_position);
        ChannelPlan {
            count: first,
            joints,
            translations,
        }
    }

    fn apply(&self, values: &[f64], clip: &mut Clip, n: usize) {
        let mut axes = [0usize; 6];
        let mut radians = [0f64; 6];
        for (j, (first, channels)) in self.joints.iter().enumerate() {
            let mut t = clip.skeleton.joints[j].offset;
            let mut k = 0;
            for (c, v) in channels.iter().zip(&values[*first..]) {
                if c.is_rotation() {
                    axes[k] = c.axis();
                    radians[k] = v.to_radians();
                    k += 1;
                } else {
                    t[c.axis()] = *v;
                }
            }
            let q: UnitQuaternion<f64> = euler::compose(&axes[..k], &radians[..k]);
            clip.rotations.push(q);
            if j == 0 {
                clip.root_translation.push(t);
            }
            if let Some(tr) = clip.translations.as_mut() {
                tr.push(t);
            }
        }
        debug_assert_eq!(clip.rotations.len() % n.max(1), 0);
    }
}

fn parse_number(tok: &str, span: Span, what: &str) -> Result<f64, Diagnostic> {
    match tok.parse::<f64>() {
        Ok(v) if v.is_finite() && v.abs() <= MAX_MAGNITUDE => Ok(v),
        Ok(_) => Err(Diagnostic::error(
            "E0510",
            format!("`{}` is out of range for {what}", clip_text(tok)),
        )
        .at(span, "not a finite number of sensible size")),
        Err(_) => Err(Diagnostic::error(
            "E0503",
            format!("expected {what}, found `{}`", clip_text(tok)),
        )
        .at(span, "not a number")),
    }
}

/// At most 40 characters of user text, for messages.
fn clip_text(s: &str) -> String {
    if s.chars().count() <= 40 {
        s.to_string()
    } else {
        format!("{}…", s.chars().take(40).collect::<String>())
    }
}
