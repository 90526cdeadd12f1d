//! From source text to the syntax tree ([`parse`]), reporting every syntax
//! error of the file.

use super::ast::*;
use super::explain::explain_bad_line;
use super::grammar::{EkonteParser, Rule};
use super::prelex;
use crate::diag::{Diagnostic, Diagnostics};
use crate::limits::MAX_DIAGNOSTICS;
use crate::source::{FileId, Span};
use pest::iterators::Pair;
use pest::Parser;

/// Parses one file. Syntax errors come back beside the tree: every line that
/// could not be read is left out of the tree and explained by a diagnostic.
pub fn parse(file: FileId, text: &str) -> (File, Diagnostics) {
    let pre = prelex::scan(file, text);
    if !pre.is_empty() {
        return (
            File {
                items: Block::default(),
            },
            pre,
        );
    }
    if let Some(items) = parse_in_parts(file, text) {
        return (File { items }, Vec::new());
    }
    parse_whole(file, text)
}

/// [`parse`] of the whole text at once, after the pre-lexer found nothing.
pub(crate) fn parse_whole(file: FileId, text: &str) -> (File, Diagnostics) {
    let mut builder = Builder {
        file,
        text,
        base: 0,
        diags: Vec::new(),
        unexplained: None,
    };
    let items = match EkonteParser::parse(Rule::file, text) {
        Ok(mut pairs) => {
            let root = pairs.next().expect("the file rule always yields one pair");
            builder.block(root, Rule::file, |b, p| b.item(p))
        }
        Err(e) => {
            // Recovery makes this unreachable in practice; report it anyway.
            builder
                .diags
                .push(super::explain::from_pest(file, 0, text, &e));
            Block::default()
        }
    };
    if let Some((count, first)) = builder.unexplained {
        builder.diags.push(
            Diagnostic::error(
                "E0099",
                format!("{count} more lines could not be read; fix these first"),
            )
            .at(first, "the first of them"),
        );
    }
    (File { items }, builder.diags)
}

/// How many parts a large file is parsed in: the cores, at most 4. Asked
/// once per process: `available_parallelism` reads the cgroup's CPU quota
/// from files, which cost an eighth of checking a small storyboard.
fn parse_threads() -> usize {
    static THREADS: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *THREADS.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get().min(4)))
}

/// The items of a large file parsed in parts on all cores: the text is cut
/// just after a `}` that closes a top-level item and ends its line
/// ([`super::split::cut_points`]), each part is parsed as a file of its own
/// with its spans moved to where it stands, and the parts' items are put
/// together. Each part starts a fresh item, as the whole file's parse
/// would at that point, so the tree is the same. `None` (parse the whole
/// file instead) for a small file, when a part has any syntax error (its
/// messages and their count are the whole file's to give), or when a part
/// does not end in an item that closes at the cut.
fn parse_in_parts(file: FileId, text: &str) -> Option<Block<Item>> {
    let cuts = super::split::cut_points(text, parse_threads())?;
    let parts: Vec<(usize, usize)> = std::iter::once(0)
        .chain(cuts.iter().copied())
        .zip(cuts.iter().copied().chain(std::iter::once(text.len())))
        .collect();
    let one = |&(start, end): &(usize, usize)| -> Option<Block<Item>> {
        let part = &text[start..end];
        let mut builder = Builder {
            file,
            text: part,
            base: start,
            diags: Vec::new(),
            unexplained: None,
        };
        let root = EkonteParser::parse(Rule::file, part).ok()?.next()?;
        let block = builder.block(root, Rule::file, |b, p| b.item(p));
        let closes_at_cut = end == text.len()
            || block
                .entries
                .last()
                .is_some_and(|e| e.span.end as usize == end && block.end_comments.is_empty());
        (builder.diags.is_empty() && builder.unexplained.is_none() && closes_at_cut)
            .then_some(block)
    };
    let blocks: Vec<Option<Block<Item>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = parts[1..]
            .iter()
            .map(|p| scope.spawn(move || one(p)))
            .collect();
        let mut out = vec![one(&parts[0])];
        out.extend(handles.into_iter().map(|h| h.join().ok().flatten()));
        out
    });
    let mut items = Block::default();
    for block in blocks {
        let block = block?;
        items.entries.extend(block.entries);
        items.end_comments = block.end_comments;
    }
    Some(items)
}

struct Builder<'t> {
    file: FileId,
    text: &'t str,
    /// Where `text` starts in the file (a part of a large file parsed on
    /// its own, [`parse_in_parts`]): added to every span.
    base: usize,
    diags: Diagnostics,
    /// Bad lines past [`MAX_DIAGNOSTICS`], counted but not explained (a file
    /// of millions of bad lines must not build millions of diagnostics),
    /// with the span of the first.
    unexplained: Option<(usize, Span)>,
}

impl<'t> Builder<'t> {
    fn span(&self, pair: &Pair<Rule>) -> Span {
        let s = pair.as_span();
        Span::new(self.file, self.base + s.start(), self.base + s.end())
    }

    /// Whether the text between two offsets holds an empty line.
    fn blank_between(&self, from: usize, to: usize) -> bool {
        let gap = &self.text[from.min(to)..to];
        gap.matches('\n').count() >= 2
    }

    fn on_same_line(&self, from: usize, to: usize) -> bool {
        !self.text[from.min(to)..to].contains('\n')
    }

    /// Builds a block from a `*_body` (or `file`) pair: comments, entries and
    /// bad lines, in order.
    fn block<T>(
        &mut self,
        body: Pair<'t, Rule>,
        context: Rule,
        mut entry: impl FnMut(&mut Self, Pair<'t, Rule>) -> Option<T>,
    ) -> Block<T> {
        let mut block = Block::default();
        let mut pending: Vec<Comment> = Vec::new();
        let open = body.as_span().start();
        let mut last_end = if context == Rule::file { 0 } else { open + 1 };
        let mut last_entry_end: Option<usize> = None;
        for child in body.into_inner() {
            let span = child.as_span();
            match child.as_rule() {
                Rule::EOI => {}
                Rule::comment => {
                    let comment = Comment {
                        text: child.as_str().trim_end().to_string(),
                        span: self.span(&child),
                        blank_before: self.blank_between(last_end, span.start()),
                    };
                    let trailing =
                        last_entry_end.is_some_and(|e| self.on_same_line(e, span.start()));
                    match block.entries.last_mut() {
                        Some(last) if trailing && pending.is_empty() && last.trailing.is_none() => {
                            last.trailing = Some(comment)
                        }
                        _ => pending.push(comment),
                    }
                    last_entry_end = None;
                    last_end = span.end();
                }
                Rule::bad_line | Rule::bad_item => {
                    if self.diags.len() + 1 < MAX_DIAGNOSTICS {
                        let d = explain_bad_line(
                            self.file,
                            self.base + span.start(),
                            child.as_str(),
                            context,
                        );
                        self.diags.push(d);
                    } else {
                        let first = self.unexplained.map_or(self.span(&child), |(_, s)| s);
                        let count = self.unexplained.map_or(0, |(n, _)| n);
                        self.unexplained = Some((count + 1, first));
                    }
                    last_entry_end = None;
                    last_end = span.end();
                }
                _ => {
                    let blank_before = self.blank_between(last_end, span.start());
                    let sp = self.span(&child);
                    if let Some(value) = entry(self, child) {
                        block.entries.push(Entry {
                            value,
                            span: sp,
                            comments_before: std::mem::take(&mut pending),
                            trailing: None,
                            blank_before,
                        });
                    }
                    last_entry_end = Some(span.end());
                    last_end = span.end();
                }
            }
        }
        block.end_comments = pending;
        block
    }

    fn ident(&self, pair: Pair<Rule>) -> Ident {
        Ident {
            name: pair.as_str().to_string(),
            span: self.span(&pair),
        }
    }

    fn string(&mut self, pair: Pair<Rule>) -> Str {
        let span = self.span(&pair);
        let raw = pair
            .into_inner()
            .next()
            .map_or("", |p| p.as_str())
            .to_string();
        let mut value = String::with_capacity(raw.len());
        let mut chars = raw.chars();
        while let Some(c) = chars.next() {
            if c != '\\' {
                value.push(c);
                continue;
            }
            match chars.next() {
                Some('n') => value.push('\n'),
                Some('t') => value.push('\t'),
                Some('"') => value.push('"'),
                Some('\\') => value.push('\\'),
                other => {
                    let shown = other.map_or(String::new(), |c| c.to_string());
                    self.diags.push(
                        Diagnostic::error(
                            "E0009",
                            format!("unknown escape `\\{shown}` in a string"),
                        )
                        .at(span, "in this string")
                        .with_help("the escapes are `\\n`, `\\t`, `\\\"` and `\\\\`"),
                    );
                }
            }
        }
        Str { value, raw, span }
    }

    fn quantity(&mut self, pair: Pair<Rule>) -> Quantity {
        let span = self.span(&pair);
        let mut inner = pair.into_inner().peekable();
        let number = inner.next().expect("a quantity starts with a number");
        let raw = number.as_str().to_string();
        let number_has_unit = inner.peek().is_some();
        let unit = inner.next().and_then(|u| {
            let parsed = Unit::parse(u.as_str());
            if parsed.is_none() {
                let known = [
                    "s", "ms", "frames", "m", "cm", "mm", "deg", "rad", "px", "%",
                ];
                let written = u.as_str().trim();
                let mut d = Diagnostic::error("E0013", format!("unknown unit `{written}`"))
                    .at(self.span(&u), "not a unit");
                // Spellings people reach for, then near misses.
                const ALIASES: [(&str, &str); 19] = [
                    ("sec", "s"),
                    ("secs", "s"),
                    ("second", "s"),
                    ("seconds", "s"),
                    ("msec", "ms"),
                    ("frame", "frames"),
                    ("f", "frames"),
                    ("meter", "m"),
                    ("meters", "m"),
                    ("metre", "m"),
                    ("metres", "m"),
                    ("degree", "deg"),
                    ("degrees", "deg"),
                    ("dgr", "deg"),
                    ("radian", "rad"),
                    ("radians", "rad"),
                    ("pixel", "px"),
                    ("pixels", "px"),
                    ("percent", "%"),
                ];
                let alias = ALIASES
                    .iter()
                    .find(|(a, _)| a.eq_ignore_ascii_case(written))
                    .map(|(_, u)| *u);
                d = match alias.or_else(|| crate::diag::did_you_mean(written, known)) {
                    Some(k) => d.with_help(format!("did you mean `{k}`?")),
                    None => {
                        d.with_help("the units are s, ms, frames, m, cm, mm, deg, rad, px and %")
                    }
                };
                self.diags.push(d);
            }
            parsed
        });
        // An unknown unit was reported: NaN tells the checker to stay quiet.
        let unknown_unit = unit.is_none() && number_has_unit;
        let value: f64 = raw.parse().unwrap_or(f64::INFINITY);
        if !value.is_finite() {
            self.diags.push(
                Diagnostic::error("E0008", format!("number `{raw}` is too large"))
                    .at(span, "does not fit in a 64-bit float")
                    .with_help("numbers must be finite; no quantity in a storyboard needs more than a few digits"),
            );
        }
        Quantity {
            value: if unknown_unit { f64::NAN } else { value },
            unit,
            raw,
            span,
        }
    }

    /// `480x360` (each side a number of pixels, `px` optional).
    fn canvas(&mut self, pair: Pair<Rule>) -> Canvas {
        let span = self.span(&pair);
        let mut sides = pair.into_inner().map(|dim| {
            let span = self.span(&dim);
            let text = dim.as_str();
            let raw = text.strip_suffix("px").unwrap_or(text).to_string();
            Quantity {
                value: raw.parse().unwrap_or(f64::INFINITY),
                unit: Some(Unit::Pixels),
                raw,
                span,
            }
        });
        let width = sides.next().expect("grammar guarantees a width");
        let height = sides.next().expect("grammar guarantees a height");
        Canvas {
            width,
            height,
            span,
        }
    }

    fn tuple(&mut self, pair: Pair<Rule>) -> Tuple {
        let span = self.span(&pair);
        let items = pair.into_inner().map(|q| self.quantity(q)).collect();
        Tuple { items, span }
    }

    fn item(&mut self, pair: Pair<'t, Rule>) -> Option<Item> {
        let rule = pair.as_rule();
        let start = pair.as_span().start();
        let mut inner = pair.into_inner().filter(|p| !is_keyword(p.as_rule()));
        let mut next = || inner.next().expect("grammar guarantees this child");
        Some(match rule {
            Rule::title => Item::Title(self.string(next())),
            Rule::fps => Item::Fps(self.quantity(next())),
            Rule::canvas => Item::Canvas(self.canvas(next())),
            Rule::library => Item::Library(self.string(next())),
            Rule::include => Item::Include(self.string(next())),
            Rule::cast => {
                Item::Cast(self.block(next(), Rule::cast_body, |b, p| Some(b.cast_entry(p))))
            }
            Rule::panel => {
                let mut panel = Panel {
                    keyword: Span::new(
                        self.file,
                        self.base + start,
                        self.base + start + "panel".len(),
                    ),
                    name: None,
                    start: None,
                    duration: None,
                    body: Block::default(),
                };
                for child in inner {
                    match child.as_rule() {
                        Rule::string => panel.name = Some(self.string(child)),
                        Rule::panel_start => panel.start = Some(self.quantity(last_child(child))),
                        Rule::panel_for => panel.duration = Some(self.quantity(last_child(child))),
                        Rule::panel_body => {
                            panel.body = self.block(child, Rule::panel_body, |b, p| b.panel_stmt(p))
                        }
                        _ => {}
                    }
                }
                return Some(Item::Panel(panel));
            }
            Rule::pose_def => {
                let name = self.ident(next());
                let joints = self.block(next(), Rule::pose_body, |b, p| {
                    let mut i = p.into_inner();
                    let joint = b.ident(i.next()?);
                    let angles = b.tuple(i.next()?);
                    Some(PoseJoint { joint, angles })
                });
                Item::Pose(PoseDef { name, joints })
            }
            Rule::style_def => {
                let name = self.ident(next());
                let edits = self.style_body(next());
                Item::Style(StyleDef { name, edits })
            }
            Rule::camera_def => {
                let name = self.ident(next());
                let props = self.camera_props(next());
                Item::Camera(CameraDef { name, props })
            }
            Rule::shot_def => {
                let name = self.ident(next());
                let frames = self.quantity(next());
                let height = self.quantity(next());
                Item::Shot(ShotDef {
                    name,
                    frames,
                    height,
                })
            }
            Rule::angle_def => {
                let name = self.ident(next());
                let azimuth = self.quantity(next());
                let elevation = self.quantity(next());
                Item::Angle(AngleDef {
                    name,
                    azimuth,
                    elevation,
                })
            }
            Rule::skeleton_def => {
                let name = self.ident(next());
                let stmts = self.block(next(), Rule::skeleton_body, |b, p| b.skeleton_stmt(p));
                Item::Skeleton(SkeletonDef { name, stmts })
            }
            Rule::retarget_def => {
                let name = self.ident(next());
                let entries = self.block(next(), Rule::retarget_body, |b, p| {
                    let mut i = p.into_inner();
                    let src = i.next()?;
                    let quoted = src.as_rule() == Rule::string;
                    let source = if quoted {
                        b.string(src)
                    } else {
                        let id = b.ident(src);
                        Str {
                            value: id.name.clone(),
                            raw: id.name,
                            span: id.span,
                        }
                    };
                    let target = b.ident(i.next()?);
                    Some(RetargetEntry {
                        source,
                        quoted,
                        target,
                    })
                });
                Item::Retarget(RetargetDef { name, entries })
            }
            _ => return None,
        })
    }

    fn cast_entry(&mut self, pair: Pair<Rule>) -> CastEntry {
        let mut inner = pair.into_inner();
        let name = self.ident(inner.next().expect("name"));
        let skeleton = self.ident(inner.next().expect("skeleton"));
        let args = inner
            .map(|a| {
                let mut i = a.into_inner();
                let name = self.ident(i.next().expect("arg name"));
                let value = self.quantity(i.next().expect("arg value"));
                Arg { name, value }
            })
            .collect();
        CastEntry {
            name,
            skeleton,
            args,
        }
    }

    fn style_body(&mut self, pair: Pair<'t, Rule>) -> Block<StyleEdit> {
        self.block(pair, Rule::style_body, |b, p| {
            let edit = p.into_inner().next()?;
            let rule = edit.as_rule();
            let mut i = edit.into_inner().filter(|p| !is_keyword(p.as_rule()));
            if rule == Rule::use_style {
                return Some(StyleEdit::Use(b.ident(i.next()?)));
            }
            let ic = b.quantity(i.next()?);
            let arg = i.next()?;
            Some(match rule {
                Rule::ic_gain => StyleEdit::Gain {
                    ic,
                    value: b.quantity(arg),
                },
                Rule::ic_offset => StyleEdit::Offset {
                    ic,
                    value: b.quantity(arg),
                },
                Rule::ic_speed => StyleEdit::Speed {
                    ic,
                    value: b.quantity(arg),
                },
                _ => StyleEdit::Hermite {
                    ic,
                    points: b.block(arg, Rule::hermite_body, |b, p| b.hermite_point(p)),
                },
            })
        })
    }

    fn hermite_point(&mut self, pair: Pair<Rule>) -> Option<HermitePoint> {
        let mut point = HermitePoint {
            phase: Quantity {
                value: 0.0,
                unit: None,
                raw: String::new(),
                span: Span::new(self.file, 0, 0),
            },
            value: Quantity {
                value: 0.0,
                unit: None,
                raw: String::new(),
                span: Span::new(self.file, 0, 0),
            },
            tangent: None,
            weight: None,
        };
        let mut slot = 0;
        let mut after: Option<Rule> = None;
        for child in pair.into_inner() {
            match child.as_rule() {
                Rule::kw_tangent | Rule::kw_weight => after = Some(child.as_rule()),
                Rule::quantity => {
                    let q = self.quantity(child);
                    match after {
                        Some(Rule::kw_tangent) => point.tangent = Some(q),
                        Some(_) => point.weight = Some(q),
                        None if slot == 0 => {
                            point.phase = q;
                            slot = 1;
                        }
                        None => point.value = q,
                    }
                }
                _ => {}
            }
        }
        Some(point)
    }

    fn camera_props(&mut self, pair: Pair<'t, Rule>) -> Block<CameraProp> {
        self.block(pair, Rule::camera_props, |b, p| {
            let prop = p.into_inner().next()?;
            let rule = prop.as_rule();
            let arg = prop.into_inner().find(|p| !is_keyword(p.as_rule()))?;
            Some(match rule {
                Rule::prop_eye => CameraProp::Eye(b.tuple(arg)),
                Rule::prop_target => CameraProp::Target(b.tuple(arg)),
                Rule::prop_lens => CameraProp::Lens(b.quantity(arg)),
                Rule::prop_fov => CameraProp::Fov(b.quantity(arg)),
                _ => CameraProp::Orthographic(b.quantity(arg)),
            })
        })
    }

    fn skeleton_stmt(&mut self, pair: Pair<Rule>) -> Option<SkeletonStmt> {
        let stmt = pair.into_inner().next()?;
        match stmt.as_rule() {
            Rule::joint_def => {
                let mut name = None;
                let mut parent = None;
                let mut offset = None;
                let mut limits = Vec::new();
                let mut after_from = false;
                for child in stmt.into_inner() {
                    match child.as_rule() {
                        Rule::kw_from => after_from = true,
                        Rule::ident if after_from => {
                            parent = Some(self.ident(child));
                            after_from = false;
                        }
                        Rule::ident => name = Some(self.ident(child)),
                        Rule::tuple => offset = Some(self.tuple(child)),
                        Rule::limit => {
                            let mut i = child.into_inner();
                            let axis = self.ident(i.next()?);
                            let min = self.quantity(i.next()?);
                            let max = self.quantity(i.next()?);
                            limits.push(LimitDef { axis, min, max });
                        }
                        _ => {}
                    }
                }
                Some(SkeletonStmt::Joint(JointDef {
                    name: name?,
                    parent,
                    offset: offset?,
                    limits,
                }))
            }
            _ => {
                let chain = stmt
                    .clone()
                    .into_inner()
                    .any(|p| p.as_rule() == Rule::kw_chain);
                let mut idents = stmt
                    .into_inner()
                    .filter(|p| p.as_rule() == Rule::ident)
                    .map(|p| self.ident(p));
                let name = idents.next()?;
                Some(SkeletonStmt::Limb {
                    name,
                    joints: idents.collect(),
                    chain,
                })
            }
        }
    }

    fn camera_preset(&mut self, spec: Pair<'t, Rule>) -> Option<PanelStmt> {
        let mut words = Vec::new();
        let (mut on, mut more, mut follow) = (None, Vec::new(), None);
        for c in spec.into_inner() {
            match c.as_rule() {
                Rule::ident => words.push(self.ident(c)),
                Rule::camera_on => {
                    for (i, who) in c
                        .into_inner()
                        .filter(|p| p.as_rule() == Rule::ident)
                        .enumerate()
                    {
                        let who = self.ident(who);
                        if i == 0 {
                            on = Some(who);
                        } else {
                            more.push(who);
                        }
                    }
                }
                Rule::camera_follow => follow = Some(self.ident(c)),
                _ => {}
            }
        }
        let mut words = words.into_iter();
        let shot = words.next()?;
        Some(PanelStmt::Camera(CameraSpec::Preset {
            shot,
            angle: words.next(),
            angle_of: words.next(),
            on,
            more,
            follow,
        }))
    }

    fn camera_move(&mut self, spec: Pair<'t, Rule>) -> Option<MoveSpec> {
        let mut verb = None;
        let (mut way, mut to, mut arg, mut timing) = (None, false, None, Vec::new());
        for c in spec.into_inner() {
            match c.as_rule() {
                Rule::move_verb => verb = Some(self.ident(c)),
                Rule::move_way => way = Some(self.ident(c)),
                Rule::move_arg => {
                    let mut word: Option<Ident> = None;
                    for a in c.into_inner() {
                        match a.as_rule() {
                            Rule::kw_to => to = true,
                            Rule::tuple => arg = Some(MoveArg::Point(self.tuple(a))),
                            Rule::ident => word = Some(self.ident(a)),
                            Rule::quantity => {
                                let q = self.quantity(a);
                                arg = Some(match word.take() {
                                    Some(w) => MoveArg::Word(w, Some(q)),
                                    None => MoveArg::Amount(q),
                                });
                            }
                            _ => {}
                        }
                    }
                    if let Some(w) = word {
                        arg = Some(MoveArg::Word(w, None));
                    }
                }
                Rule::move_timing => {
                    let mut kw = None;
                    for t in c.into_inner() {
                        match t.as_rule() {
                            Rule::kw_over | Rule::kw_from => kw = Some(t.as_rule()),
                            Rule::move_ease => timing.push(MoveTiming::Ease(self.ident(t))),
                            Rule::quantity => {
                                let q = self.quantity(t);
                                timing.push(if kw == Some(Rule::kw_over) {
                                    MoveTiming::Over(q)
                                } else {
                                    MoveTiming::From(q)
                                });
                            }
                            _ => {}
                        }
                    }
                }
                _ => {}
            }
        }
        Some(MoveSpec {
            verb: verb?,
            way,
            to,
            arg,
            timing,
        })
    }

    fn panel_stmt(&mut self, pair: Pair<'t, Rule>) -> Option<PanelStmt> {
        let rule = pair.as_rule();
        let mut inner = pair.into_inner().filter(|p| !is_keyword(p.as_rule()));
        Some(match rule {
            Rule::camera_stmt => {
                let spec = inner.next()?;
                match spec.as_rule() {
                    Rule::camera_props => {
                        PanelStmt::Camera(CameraSpec::Explicit(self.camera_props(spec)))
                    }
                    Rule::camera_move => PanelStmt::CameraMove(self.camera_move(spec)?),
                    _ => self.camera_preset(spec)?,
                }
            }
            Rule::canvas => PanelStmt::Canvas(self.canvas(inner.next()?)),
            Rule::direction => PanelStmt::Direction(self.string(inner.next()?)),
            Rule::say => {
                let speaker = self.ident(inner.next()?);
                let line = self.string(inner.next()?);
                PanelStmt::Say { speaker, line }
            }
            Rule::style_stmt => {
                let who = self.ident(inner.next()?);
                let style = inner.next()?;
                let style = match style.as_rule() {
                    Rule::style_body => StyleRef::Inline(self.style_body(style)),
                    _ => StyleRef::Named(self.ident(style)),
                };
                PanelStmt::Style { who, style }
            }
            Rule::char_stmt => {
                let who = self.ident(inner.next()?);
                let rest = inner.next()?;
                let rule = rest.as_rule();
                let mut inner = rest.into_inner().filter(|p| !is_keyword(p.as_rule()));
                match rule {
                    Rule::placement => {
                        let mut at = None;
                        let mut facing = None;
                        for clause in inner {
                            match clause.as_rule() {
                                Rule::at_clause => at = Some(self.tuple(last_child(clause))),
                                Rule::facing_clause => {
                                    facing = Some(self.facing(last_child(clause)))
                                }
                                _ => {}
                            }
                        }
                        PanelStmt::Place { who, at, facing }
                    }
                    Rule::draws => {
                        let strokes = self.block(inner.next()?, Rule::draws_body, |b, p| {
                            let mut i = p.into_inner();
                            let limb = b.ident(i.next()?);
                            let mut points = Vec::new();
                            let mut circle = None;
                            for t in i {
                                if t.as_rule() == Rule::circle {
                                    let span = b.span(&t);
                                    let mut c = t.into_inner().filter(|p| !is_keyword(p.as_rule()));
                                    let centre = b.tuple(c.next()?);
                                    let radius = b.quantity(c.next()?);
                                    circle = Some(Circle {
                                        centre,
                                        radius,
                                        span,
                                    });
                                } else {
                                    points.push(b.tuple(t));
                                }
                            }
                            Some(Stroke {
                                limb,
                                points,
                                circle,
                            })
                        });
                        PanelStmt::Draws { who, strokes }
                    }
                    Rule::sketch => PanelStmt::Sketch {
                        who,
                        path: self.string(inner.next()?),
                    },
                    Rule::pose_stmt => PanelStmt::Pose {
                        who,
                        pose: self.ident(inner.next()?),
                    },
                    _ => {
                        let verb = self.ident(inner.next()?);
                        let arg = inner.next().and_then(|a| {
                            let a = a.into_inner().find(|p| !is_keyword(p.as_rule()))?;
                            Some(match a.as_rule() {
                                Rule::tuple => ActionArg::Point(self.tuple(a)),
                                Rule::toward => ActionArg::Toward(self.ident(last_child(a))),
                                Rule::quantity => ActionArg::Amount(self.quantity(a)),
                                _ => ActionArg::Word(self.ident(a)),
                            })
                        });
                        PanelStmt::Action { who, verb, arg }
                    }
                }
            }
            _ => return None,
        })
    }

    fn facing(&mut self, pair: Pair<Rule>) -> Facing {
        let inner = pair.into_inner().next().expect("facing has one child");
        match inner.as_rule() {
            Rule::toward => Facing::Toward(self.ident(last_child(inner))),
            Rule::quantity => Facing::Angle(self.quantity(inner)),
            _ => Facing::Word(self.ident(inner)),
        }
    }
}

fn last_child(pair: Pair<Rule>) -> Pair<Rule> {
    pair.into_inner().last().expect("rule has a child")
}

/// Whether a rule is a keyword token (skipped when reading children).
pub(super) fn is_keyword(rule: Rule) -> bool {
    matches!(
        rule,
        Rule::kw_title
            | Rule::kw_fps
            | Rule::kw_library
            | Rule::kw_canvas
            | Rule::kw_include
            | Rule::kw_cast
            | Rule::kw_panel
            | Rule::kw_at
            | Rule::kw_for
            | Rule::kw_camera
            | Rule::kw_on
            | Rule::kw_over
            | Rule::kw_eye
            | Rule::kw_target
            | Rule::kw_lens
            | Rule::kw_fov
            | Rule::kw_orthographic
            | Rule::kw_direction
            | Rule::kw_say
            | Rule::kw_facing
            | Rule::kw_toward
            | Rule::kw_draws
            | Rule::kw_sketch
            | Rule::kw_pose
            | Rule::kw_style
            | Rule::kw_to
            | Rule::kw_use
            | Rule::kw_ic
            | Rule::kw_gain
            | Rule::kw_offset
            | Rule::kw_speed
            | Rule::kw_hermite
            | Rule::kw_point
            | Rule::kw_tangent
            | Rule::kw_weight
            | Rule::kw_shot
            | Rule::kw_frames
            | Rule::kw_height
            | Rule::kw_angle
            | Rule::kw_azimuth
            | Rule::kw_elevation
            | Rule::kw_skeleton
            | Rule::kw_joint
            | Rule::kw_from
            | Rule::kw_limits
            | Rule::kw_limb
            | Rule::kw_chain
            | Rule::kw_circle
            | Rule::kw_r
            | Rule::kw_retarget
    )
}
