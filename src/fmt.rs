//! `ekonte fmt`: one canonical layout for storyboards, so they diff cleanly.
//!
//! The layout: one item or statement per line, blocks indented by two
//! spaces, single spaces between words, `, ` between coordinates, at most one
//! empty line between entries (none at the start of a block). Comments, the
//! spelling of numbers and the escapes of strings are kept as written, so
//! formatting never changes what a storyboard means.

use crate::diag::{has_errors, Diagnostics};
use crate::source::{FileId, SourceMap};
use crate::syntax::ast::*;
use crate::syntax::{parse, prelex};
use std::fmt::Write as _;
use std::path::Path;

/// Formats a file's bytes, or returns its syntax errors.
pub fn format_bytes(
    sources: &mut SourceMap,
    path: &Path,
    bytes: &[u8],
) -> Result<String, Diagnostics> {
    // The id the file gets when added below, so the diagnostic points at it.
    let id = FileId(sources.files().count() as u32);
    let text = match prelex::decode(id, bytes) {
        Ok(t) => t,
        Err((t, d)) => {
            sources.add(path, t);
            return Err(vec![d]);
        }
    };
    let id = sources.add(path, text);
    format_source(id, &sources.get(id).text)
}

/// Formats source text (of file `file`), or returns its syntax errors.
pub fn format_source(file: FileId, text: &str) -> Result<String, Diagnostics> {
    let (ast, diags) = parse(file, text);
    if has_errors(&diags) {
        return Err(diags);
    }
    Ok(format_file(&ast))
}

/// Prints a syntax tree in the canonical layout.
pub fn format_file(file: &File) -> String {
    let mut p = Printer { out: String::new() };
    p.block(&file.items, 0, |p, item, d| p.item(item, d));
    p.out
}

struct Printer {
    out: String,
}

impl Printer {
    fn indent(&mut self, depth: usize) {
        for _ in 0..depth {
            self.out.push_str("  ");
        }
    }

    fn comment(&mut self, c: &Comment, depth: usize, first: bool) {
        if c.blank_before && !first {
            self.out.push('\n');
        }
        self.indent(depth);
        self.out.push_str(&c.text);
        self.out.push('\n');
    }

    /// Prints the entries of a block at `depth`, each on its own line.
    fn block<T>(
        &mut self,
        block: &Block<T>,
        depth: usize,
        mut entry: impl FnMut(&mut Self, &T, usize),
    ) {
        let mut first = true;
        for e in &block.entries {
            for c in &e.comments_before {
                self.comment(c, depth, first);
                first = false;
            }
            if e.blank_before && !first {
                self.out.push('\n');
            }
            first = false;
            self.indent(depth);
            entry(self, &e.value, depth);
            if let Some(c) = &e.trailing {
                self.out.push(' ');
                self.out.push_str(&c.text);
            }
            self.out.push('\n');
        }
        for c in &block.end_comments {
            self.comment(c, depth, first);
            first = false;
        }
    }

    /// Prints `{`, the block's entries one level deeper, and `}`.
    fn braced<T>(
        &mut self,
        block: &Block<T>,
        depth: usize,
        entry: impl FnMut(&mut Self, &T, usize),
    ) {
        if block.entries.is_empty() && block.end_comments.is_empty() {
            self.out.push_str("{}");
            return;
        }
        self.out.push_str("{\n");
        self.block(block, depth + 1, entry);
        self.indent(depth);
        self.out.push('}');
    }

    fn word(&mut self, w: &str) {
        self.out.push_str(w);
    }

    fn string(&mut self, s: &Str) {
        let _ = write!(self.out, "\"{}\"", s.raw);
    }

    fn quantity(&mut self, q: &Quantity) {
        self.out.push_str(&q.raw);
        if let Some(u) = q.unit {
            self.out.push_str(u.as_str());
        }
    }

    fn tuple(&mut self, t: &Tuple) {
        self.out.push('(');
        for (i, q) in t.items.iter().enumerate() {
            if i > 0 {
                self.out.push_str(", ");
            }
            self.quantity(q);
        }
        self.out.push(')');
    }

    /// `canvas 480x360`, the sides' numbers as written.
    fn canvas(&mut self, c: &Canvas) {
        let _ = write!(self.out, "canvas {}x{}", c.width.raw, c.height.raw);
    }

    fn item(&mut self, item: &Item, d: usize) {
        match item {
            Item::Title(s) => {
                self.word("title ");
                self.string(s);
            }
            Item::Fps(q) => {
                self.word("fps ");
                self.quantity(q);
            }
            Item::Canvas(c) => self.canvas(c),
            Item::Library(s) => {
                self.word("library ");
                self.string(s);
            }
            Item::Include(s) => {
                self.word("include ");
                self.string(s);
            }
            Item::Cast(b) => {
                self.word("cast ");
                self.braced(b, d, |p, e, _| p.cast_entry(e));
            }
            Item::Panel(panel) => {
                self.word("panel ");
                if let Some(n) = &panel.name {
                    self.string(n);
                    self.word(" ");
                }
                if let Some(s) = &panel.start {
                    self.word("at ");
                    self.quantity(s);
                    self.word(if panel.duration.is_some() {
                        " for "
                    } else {
                        " "
                    });
                }
                if let Some(q) = &panel.duration {
                    self.quantity(q);
                    self.word(" ");
                }
                self.braced(&panel.body, d, |p, s, d| p.panel_stmt(s, d));
            }
            Item::Pose(def) => {
                let _ = write!(self.out, "pose {} ", def.name.name);
                self.braced(&def.joints, d, |p, j, _| {
                    let _ = write!(p.out, "{} ", j.joint.name);
                    p.tuple(&j.angles);
                });
            }
            Item::Style(def) => {
                let _ = write!(self.out, "style {} ", def.name.name);
                self.braced(&def.edits, d, |p, e, d| p.style_edit(e, d));
            }
            Item::Camera(def) => {
                let _ = write!(self.out, "camera {} ", def.name.name);
                self.braced(&def.props, d, |p, c, _| p.camera_prop(c));
            }
            Item::Shot(s) => {
                let _ = write!(self.out, "shot {} frames ", s.name.name);
                self.quantity(&s.frames);
                self.word(" height ");
                self.quantity(&s.height);
            }
            Item::Angle(a) => {
                let _ = write!(self.out, "angle {} azimuth ", a.name.name);
                self.quantity(&a.azimuth);
                self.word(" elevation ");
                self.quantity(&a.elevation);
            }
            Item::Skeleton(def) => {
                let _ = write!(self.out, "skeleton {} ", def.name.name);
                self.braced(&def.stmts, d, |p, s, _| p.skeleton_stmt(s));
            }
            Item::Retarget(def) => {
                let _ = write!(self.out, "retarget {} ", def.name.name);
                self.braced(&def.entries, d, |p, e, _| {
                    if e.quoted {
                        p.string(&e.source);
                    } else {
                        p.word(&e.source.raw);
                    }
                    let _ = write!(p.out, " -> {}", e.target.name);
                });
            }
        }
    }

    fn cast_entry(&mut self, e: &CastEntry) {
        let _ = write!(self.out, "{}: {}", e.name.name, e.skeleton.name);
        if !e.args.is_empty() {
            self.out.push('(');
            for (i, a) in e.args.iter().enumerate() {
                if i > 0 {
                    self.out.push_str(", ");
                }
                let _ = write!(self.out, "{}: ", a.name.name);
                self.quantity(&a.value);
            }
            self.out.push(')');
        }
    }

    fn panel_stmt(&mut self, s: &PanelStmt, d: usize) {
        match s {
            PanelStmt::Camera(CameraSpec::Preset {
                shot,
                angle,
                angle_of,
                on,
                more,
                follow,
            }) => {
                let _ = write!(self.out, "camera {}", shot.name);
                for w in [angle, angle_of].into_iter().flatten() {
                    let _ = write!(self.out, " {}", w.name);
                }
                if let Some(o) = on {
                    let _ = write!(self.out, " on {}", o.name);
                    for m in more {
                        let _ = write!(self.out, ", {}", m.name);
                    }
                }
                if let Some(f) = follow {
                    let _ = write!(self.out, " {}", f.name);
                }
            }
            PanelStmt::CameraMove(m) => self.camera_move(m),
            PanelStmt::Camera(CameraSpec::Explicit(b)) => {
                self.word("camera ");
                self.braced(b, d, |p, c, _| p.camera_prop(c));
            }
            PanelStmt::Canvas(c) => self.canvas(c),
            PanelStmt::Direction(s) => {
                self.word("direction ");
                self.string(s);
            }
            PanelStmt::Say { speaker, line } => {
                let _ = write!(self.out, "say {} ", speaker.name);
                self.string(line);
            }
            PanelStmt::Place { who, at, facing } => {
                self.word(&who.name);
                if let Some(t) = at {
                    self.word(" at ");
                    self.tuple(t);
                }
                if let Some(f) = facing {
                    self.word(" facing ");
                    match f {
                        Facing::Word(w) => self.word(&w.name),
                        Facing::Angle(q) => self.quantity(q),
                        Facing::Toward(w) => {
                            let _ = write!(self.out, "toward {}", w.name);
                        }
                    }
                }
            }
            PanelStmt::Draws { who, strokes } => {
                let _ = write!(self.out, "{} draws ", who.name);
                self.braced(strokes, d, |p, s, _| {
                    p.word(&s.limb.name);
                    if let Some(c) = &s.circle {
                        p.word(" circle ");
                        p.tuple(&c.centre);
                        p.word(" r ");
                        p.quantity(&c.radius);
                    }
                    for t in &s.points {
                        p.word(" ");
                        p.tuple(t);
                    }
                });
            }
            PanelStmt::Sketch { who, path } => {
                let _ = write!(self.out, "{} sketch ", who.name);
                self.string(path);
            }
            PanelStmt::Pose { who, pose } => {
                let _ = write!(self.out, "{} pose {}", who.name, pose.name);
            }
            PanelStmt::Style { who, style } => {
                let _ = write!(self.out, "style {} ", who.name);
                match style {
                    StyleRef::Named(n) => self.word(&n.name),
                    StyleRef::Inline(b) => self.braced(b, d, |p, e, d| p.style_edit(e, d)),
                }
            }
            PanelStmt::Action { who, verb, arg } => {
                let _ = write!(self.out, "{} {}", who.name, verb.name);
                match arg {
                    None => {}
                    Some(ActionArg::Point(t)) => {
                        self.word(" to ");
                        self.tuple(t);
                    }
                    Some(ActionArg::Toward(w)) => {
                        let _ = write!(self.out, " toward {}", w.name);
                    }
                    Some(ActionArg::Amount(q)) => {
                        self.word(" ");
                        self.quantity(q);
                    }
                    Some(ActionArg::Word(w)) => {
                        let _ = write!(self.out, " {}", w.name);
                    }
                }
            }
        }
    }

    fn camera_move(&mut self, m: &MoveSpec) {
        let _ = write!(self.out, "camera {}", m.verb.name);
        if let Some(w) = &m.way {
            let _ = write!(self.out, " {}", w.name);
        }
        if let Some(arg) = &m.arg {
            self.word(if m.to { " to " } else { " " });
            match arg {
                MoveArg::Point(t) => self.tuple(t),
                MoveArg::Amount(q) => self.quantity(q),
                MoveArg::Word(w, q) => {
                    self.word(&w.name);
                    if let Some(q) = q {
                        self.word(" ");
                        self.quantity(q);
                    }
                }
            }
        }
        for t in &m.timing {
            match t {
                MoveTiming::Over(q) => {
                    self.word(" over ");
                    self.quantity(q);
                }
                MoveTiming::From(q) => {
                    self.word(" from ");
                    self.quantity(q);
                }
                MoveTiming::Ease(e) => {
                    let _ = write!(self.out, " {}", e.name);
                }
            }
        }
    }

    fn camera_prop(&mut self, c: &CameraProp) {
        match c {
            CameraProp::Eye(t) => {
                self.word("eye ");
                self.tuple(t);
            }
            CameraProp::Target(t) => {
                self.word("target ");
                self.tuple(t);
            }
            CameraProp::Lens(q) => {
                self.word("lens ");
                self.quantity(q);
            }
            CameraProp::Fov(q) => {
                self.word("fov ");
                self.quantity(q);
            }
            CameraProp::Orthographic(q) => {
                self.word("orthographic ");
                self.quantity(q);
            }
        }
    }

    fn style_edit(&mut self, e: &StyleEdit, d: usize) {
        let (ic, word, value) = match e {
            StyleEdit::Use(n) => {
                let _ = write!(self.out, "use {}", n.name);
                return;
            }
            StyleEdit::Gain { ic, value } => (ic, "gain", value),
            StyleEdit::Offset { ic, value } => (ic, "offset", value),
            StyleEdit::Speed { ic, value } => (ic, "speed", value),
            StyleEdit::Hermite { ic, points } => {
                self.word("ic ");
                self.quantity(ic);
                self.word(" hermite ");
                self.braced(points, d, |p, pt, _| {
                    p.word("point ");
                    p.quantity(&pt.phase);
                    p.word(" ");
                    p.quantity(&pt.value);
                    if let Some(t) = &pt.tangent {
                        p.word(" tangent ");
                        p.quantity(t);
                    }
                    if let Some(w) = &pt.weight {
                        p.word(" weight ");
                        p.quantity(w);
                    }
                });
                return;
            }
        };
        self.word("ic ");
        self.quantity(ic);
        let _ = write!(self.out, " {word} ");
        self.quantity(value);
    }

    fn skeleton_stmt(&mut self, s: &SkeletonStmt) {
        match s {
            SkeletonStmt::Joint(j) => {
                let _ = write!(self.out, "joint {}", j.name.name);
                if let Some(p) = &j.parent {
                    let _ = write!(self.out, " from {}", p.name);
                }
                self.word(" offset ");
                self.tuple(&j.offset);
                if !j.limits.is_empty() {
                    self.word(" limits");
                    for l in &j.limits {
                        let _ = write!(self.out, " {} ", l.axis.name);
                        self.quantity(&l.min);
                        self.word("..");
                        self.quantity(&l.max);
                    }
                }
            }
            SkeletonStmt::Limb {
                name,
                joints,
                chain,
            } => {
                let keyword = if *chain { "chain" } else { "limb" };
                let _ = write!(self.out, "{keyword} {}:", name.name);
                for j in joints {
                    let _ = write!(self.out, " {}", j.name);
                }
            }
        }
    }
}
