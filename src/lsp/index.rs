//! The names of a storyboard and of everything it reads: where each
//! character, pose, style, camera, shot, angle and skeleton is defined, and
//! every place a name, an include or a sketch is used. Built from the
//! syntax trees, so it also serves a file the checker rejects.

use crate::check::resolve;
use crate::source::{FileId, Span};
use crate::syntax::ast::*;
use std::path::Path;

/// What a name names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Kind {
    Character,
    Pose,
    Style,
    /// A named camera (`camera crane { … }`).
    Camera,
    Shot,
    Angle,
    Skeleton,
    /// An included file; the name is its resolved path.
    Include,
    /// A sketch's SVG file; the name is its resolved path.
    Sketch,
}

impl Kind {
    /// The word for it in hover texts.
    pub fn word(self) -> &'static str {
        match self {
            Kind::Character => "character",
            Kind::Pose => "pose",
            Kind::Style => "style",
            Kind::Camera => "camera",
            Kind::Shot => "shot",
            Kind::Angle => "angle",
            Kind::Skeleton => "skeleton",
            Kind::Include => "include",
            Kind::Sketch => "sketch",
        }
    }

    /// Whether a use written as `self` may name a definition of `other`:
    /// `camera full` names a shot or a named camera.
    pub fn matches(self, other: Kind) -> bool {
        self == other
            || matches!(
                (self, other),
                (Kind::Camera, Kind::Shot) | (Kind::Shot, Kind::Camera)
            )
    }
}

/// A definition.
#[derive(Debug, Clone, PartialEq)]
pub struct Symbol {
    pub kind: Kind,
    pub name: String,
    /// The name as written.
    pub span: Span,
    /// The whole definition (shown on hover).
    pub whole: Span,
    /// The skeleton of a character; the limbs of a skeleton.
    pub detail: Vec<String>,
}

/// A use of a name, an include or a sketch.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    pub kind: Kind,
    pub name: String,
    pub span: Span,
}

/// A panel of a file: where it is written.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelSite {
    pub name: Option<String>,
    /// The `panel` keyword.
    pub keyword: Span,
    /// The name's string, if any.
    pub name_span: Option<Span>,
    /// The whole panel, up to its closing brace.
    pub whole: Span,
}

/// Everything the index holds.
#[derive(Debug, Clone, Default)]
pub struct Index {
    pub symbols: Vec<Symbol>,
    pub references: Vec<Reference>,
    pub panels: Vec<PanelSite>,
}

impl Index {
    /// Adds the names of `file` (written at `path`).
    pub fn add_file(&mut self, file: &File, path: &Path) {
        for entry in &file.items.entries {
            self.item(&entry.value, entry.span, path);
        }
    }

    /// The definition or use at byte `offset` of `file`: its kind and name.
    pub fn at(&self, file: FileId, offset: usize) -> Option<(Kind, &str, Span)> {
        let inside =
            |s: &Span| s.file == file && (s.start as usize) <= offset && offset <= s.end as usize;
        self.symbols
            .iter()
            .find(|s| inside(&s.span))
            .map(|s| (s.kind, s.name.as_str(), s.span))
            .or_else(|| {
                self.references
                    .iter()
                    .find(|r| inside(&r.span))
                    .map(|r| (r.kind, r.name.as_str(), r.span))
            })
    }

    /// The definitions a use of `kind` named `name` may mean, user files
    /// first (they shadow the stdlib's).
    pub fn definitions<'a>(
        &'a self,
        kind: Kind,
        name: &'a str,
    ) -> impl Iterator<Item = &'a Symbol> + 'a {
        self.symbols
            .iter()
            .filter(move |s| kind.matches(s.kind) && s.name == name)
    }

    /// The names defined of `kind`, each once, in order of definition.
    pub fn names(&self, kind: Kind) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for s in self.symbols.iter().filter(|s| s.kind == kind) {
            if !out.contains(&s.name.as_str()) {
                out.push(&s.name);
            }
        }
        out
    }

    fn define(&mut self, kind: Kind, name: &Ident, whole: Span, detail: Vec<String>) {
        self.symbols.push(Symbol {
            kind,
            name: name.name.clone(),
            span: name.span,
            whole,
            detail,
        });
    }

    fn refer(&mut self, kind: Kind, name: &Ident) {
        self.references.push(Reference {
            kind,
            name: name.name.clone(),
            span: name.span,
        });
    }

    /// A path written in a string: the include or sketch it names, with the
    /// span of the string.
    fn refer_path(&mut self, kind: Kind, from: &Path, s: &Str) {
        let written = s.value.split('#').next().unwrap_or("");
        self.references.push(Reference {
            kind,
            name: resolve(from, written).display().to_string(),
            span: s.span,
        });
    }

    fn item(&mut self, item: &Item, whole: Span, path: &Path) {
        match item {
            Item::Include(s) => self.refer_path(Kind::Include, path, s),
            Item::Cast(block) => {
                for e in &block.entries {
                    let c = &e.value;
                    self.define(
                        Kind::Character,
                        &c.name,
                        e.span,
                        vec![c.skeleton.name.clone()],
                    );
                    self.refer(Kind::Skeleton, &c.skeleton);
                }
            }
            Item::Panel(p) => {
                self.panels.push(PanelSite {
                    name: p.name.as_ref().map(|n| n.value.clone()),
                    keyword: p.keyword,
                    name_span: p.name.as_ref().map(|n| n.span),
                    whole,
                });
                for stmt in p.body.iter() {
                    self.statement(stmt, path);
                }
            }
            Item::Pose(d) => self.define(Kind::Pose, &d.name, whole, Vec::new()),
            Item::Style(d) => {
                self.define(Kind::Style, &d.name, whole, Vec::new());
                self.style_edits(&d.edits);
            }
            Item::Camera(d) => self.define(Kind::Camera, &d.name, whole, Vec::new()),
            Item::Shot(d) => self.define(Kind::Shot, &d.name, whole, Vec::new()),
            Item::Angle(d) => self.define(Kind::Angle, &d.name, whole, Vec::new()),
            Item::Skeleton(d) => {
                let limbs = d
                    .stmts
                    .iter()
                    .filter_map(|s| match s {
                        SkeletonStmt::Limb { name, .. } => Some(name.name.clone()),
                        SkeletonStmt::Joint(_) => None,
                    })
                    .collect();
                self.define(Kind::Skeleton, &d.name, whole, limbs);
            }
            Item::Title(_)
            | Item::Fps(_)
            | Item::Canvas(_)
            | Item::Library(_)
            | Item::Retarget(_) => {}
        }
    }

    fn style_edits(&mut self, edits: &Block<StyleEdit>) {
        for e in edits.iter() {
            if let StyleEdit::Use(name) = e {
                self.refer(Kind::Style, name);
            }
        }
    }

    fn statement(&mut self, stmt: &PanelStmt, path: &Path) {
        match stmt {
            PanelStmt::Canvas(_) | PanelStmt::Direction(_) | PanelStmt::CameraMove(_) => {}
            PanelStmt::Camera(CameraSpec::Preset {
                shot,
                angle,
                angle_of,
                on,
                more,
                ..
            }) => {
                self.refer(Kind::Camera, shot);
                if let Some(a) = angle {
                    self.refer(Kind::Angle, a);
                }
                for who in angle_of.iter().chain(on).chain(more) {
                    self.refer(Kind::Character, who);
                }
            }
            PanelStmt::Camera(CameraSpec::Explicit(_)) => {}
            PanelStmt::Say { speaker, .. } => self.refer(Kind::Character, speaker),
            PanelStmt::Place { who, facing, .. } => {
                self.refer(Kind::Character, who);
                if let Some(Facing::Toward(other)) = facing {
                    self.refer(Kind::Character, other);
                }
            }
            PanelStmt::Draws { who, .. } => self.refer(Kind::Character, who),
            PanelStmt::Sketch { who, path: svg } => {
                self.refer(Kind::Character, who);
                self.refer_path(Kind::Sketch, path, svg);
            }
            PanelStmt::Pose { who, pose } => {
                self.refer(Kind::Character, who);
                self.refer(Kind::Pose, pose);
            }
            PanelStmt::Style { who, style } => {
                self.refer(Kind::Character, who);
                match style {
                    StyleRef::Named(name) => self.refer(Kind::Style, name),
                    StyleRef::Inline(edits) => self.style_edits(edits),
                }
            }
            PanelStmt::Action { who, arg, .. } => {
                self.refer(Kind::Character, who);
                if let Some(ActionArg::Toward(other)) = arg {
                    self.refer(Kind::Character, other);
                }
            }
        }
    }
}
