//! Styles: edits of independent-component curves, named or written in place.

use super::defs::Style;
use super::load::SourcedItem;
use super::units::Dim;
use super::Checker;
use crate::board::{HermitePoint, StyleEdit};
use crate::diag::{did_you_mean, Diagnostic};
use crate::syntax::ast::{self, Item};
use std::collections::{HashMap, HashSet};

/// Highest component index a style may name.
pub const MAX_IC: usize = 64;

impl Checker<'_> {
    /// Resolves every named style, following `use` (cycles are errors).
    pub(crate) fn style_defs(&mut self, items: &[SourcedItem]) {
        let mut defs: HashMap<String, &ast::StyleDef> = HashMap::new();
        for it in items {
            if let Item::Style(d) = &it.item {
                // The last definition wins: a user's shadows the stdlib's.
                defs.insert(d.name.name.clone(), d);
            }
        }
        let mut names: Vec<&String> = defs.keys().collect();
        names.sort();
        let mut failed = HashSet::new();
        for name in names {
            let mut stack = Vec::new();
            if let Some(edits) = self.resolve_style(name, &defs, &mut stack, &mut failed) {
                self.styles.insert(name.clone(), Style { edits });
            }
        }
    }

    fn resolve_style(
        &mut self,
        name: &str,
        defs: &HashMap<String, &ast::StyleDef>,
        stack: &mut Vec<String>,
        failed: &mut HashSet<String>,
    ) -> Option<Vec<StyleEdit>> {
        if let Some(s) = self.styles.get(name) {
            return Some(s.edits.clone());
        }
        // Styles already found broken (in a cycle) are reported once.
        if failed.contains(name) {
            return None;
        }
        let def = defs.get(name)?;
        stack.push(name.to_string());
        let mut edits = Vec::new();
        for e in def.edits.iter() {
            if let ast::StyleEdit::Use(other) = e {
                if stack.contains(&other.name) {
                    self.error(
                        Diagnostic::error("E0418", format!("style `{}` uses itself", other.name))
                            .at(other.span, "this `use` closes a cycle")
                            .with_help(format!(
                                "the chain is {} → {}",
                                stack.join(" → "),
                                other.name
                            )),
                    );
                    stack.pop();
                    failed.insert(name.to_string());
                    return None;
                }
                if !defs.contains_key(&other.name) {
                    self.unknown_style(other, defs.keys().map(String::as_str));
                    continue;
                }
                // Each style is resolved once from the top, so report cycles there only.
                if let Some(more) = self.resolve_style(&other.name, defs, stack, failed) {
                    edits.extend(more);
                } else {
                    stack.pop();
                    failed.insert(name.to_string());
                    return None;
                }
            } else if let Some(edit) = self.style_edit(e) {
                edits.push(edit);
            }
        }
        stack.pop();
        // Resolved once: a style used by others is not checked again.
        self.styles.insert(
            name.to_string(),
            Style {
                edits: edits.clone(),
            },
        );
        Some(edits)
    }

    pub(crate) fn unknown_style<'n>(
        &mut self,
        name: &ast::Ident,
        known: impl Iterator<Item = &'n str>,
    ) {
        let known: Vec<&str> = known.collect();
        let mut d = Diagnostic::error("E0205", format!("unknown style `{}`", name.name))
            .at(name.span, "no style of this name");
        if let Some(s) = did_you_mean(&name.name, known.iter().copied()) {
            d = d.with_help(format!("did you mean `{s}`?"));
        } else {
            let mut k = known.clone();
            k.sort_unstable();
            d = d.with_help(format!("the styles are {}", super::quoted_list(&k)));
        }
        self.error(d);
    }

    /// Resolves the edits of an inline style block.
    pub(crate) fn inline_style(&mut self, block: &ast::Block<ast::StyleEdit>) -> Vec<StyleEdit> {
        let mut out = Vec::new();
        for e in block.iter() {
            match e {
                ast::StyleEdit::Use(name) => match self.styles.get(&name.name) {
                    Some(s) => out.extend(s.edits.clone()),
                    None => {
                        let known: Vec<String> = self.styles.keys().cloned().collect();
                        self.unknown_style(name, known.iter().map(String::as_str));
                    }
                },
                other => out.extend(self.style_edit(other)),
            }
        }
        out
    }

    fn style_edit(&mut self, e: &ast::StyleEdit) -> Option<StyleEdit> {
        let ic_q = match e {
            ast::StyleEdit::Use(_) => return None,
            ast::StyleEdit::Gain { ic, .. }
            | ast::StyleEdit::Offset { ic, .. }
            | ast::StyleEdit::Speed { ic, .. }
            | ast::StyleEdit::Hermite { ic, .. } => ic,
        };
        let ic = self.quantity(ic_q, Dim::Number)?;
        if ic.fract() != 0.0 || ic < 1.0 || ic > MAX_IC as f64 {
            self.error(
                Diagnostic::error("E0409", format!("no independent component number {}", ic_q.raw))
                    .at(ic_q.span, "component index")
                    .with_help(format!("components are numbered from 1 to at most {MAX_IC}, by the variance they explain")),
            );
            return None;
        }
        let ic = ic as usize;
        Some(match e {
            ast::StyleEdit::Gain { value, .. } => StyleEdit::Gain {
                ic,
                gain: self.bounded(value, Dim::Number, -10.0, 10.0, "a gain between -10 and 10")?,
            },
            ast::StyleEdit::Offset { value, .. } => StyleEdit::Offset {
                ic,
                offset: self.bounded(
                    value,
                    Dim::Number,
                    -10.0,
                    10.0,
                    "an offset between -10 and 10",
                )?,
            },
            ast::StyleEdit::Speed { value, .. } => StyleEdit::Speed {
                ic,
                speed: self.bounded(
                    value,
                    Dim::Number,
                    0.05,
                    20.0,
                    "a speed between 0.05 and 20",
                )?,
            },
            ast::StyleEdit::Hermite { points, .. } => StyleEdit::Hermite {
                ic,
                points: self.hermite_points(points, ic_q.span)?,
            },
            ast::StyleEdit::Use(_) => return None,
        })
    }

    /// Converts a quantity and checks it lies in `[lo, hi]`.
    pub(crate) fn bounded(
        &mut self,
        q: &ast::Quantity,
        dim: Dim,
        lo: f64,
        hi: f64,
        allowed: &str,
    ) -> Option<f64> {
        let v = self.quantity(q, dim)?;
        if v < lo || v > hi {
            self.error(super::defs::range_error(q, allowed));
            return None;
        }
        Some(v)
    }

    /// Equations 15–18: pass points Qᵢ with tangent directions lᵢ and weights αᵢ.
    fn hermite_points(
        &mut self,
        block: &ast::Block<ast::HermitePoint>,
        at: crate::source::Span,
    ) -> Option<Vec<HermitePoint>> {
        let mut out: Vec<HermitePoint> = Vec::new();
        let mut prev_span = None;
        for p in block.iter() {
            let phase = self.bounded(&p.phase, Dim::Ratio, 0.0, 1.0, "a phase from 0% to 100%")?;
            let value = self.bounded(
                &p.value,
                Dim::Number,
                -10.0,
                10.0,
                "a value between -10 and 10",
            )?;
            let tangent = match &p.tangent {
                Some(t) => self.bounded(
                    t,
                    Dim::Angle,
                    -1.5,
                    1.5,
                    "a tangent direction between -85deg and 85deg",
                )?,
                None => 0.0,
            };
            let weight = match &p.weight {
                Some(w) => self.bounded(w, Dim::Number, 0.0, 10.0, "a weight between 0 and 10")?,
                None => 1.0,
            };
            if let Some(last) = out.last() {
                if phase <= last.phase {
                    let mut d =
                        Diagnostic::error("E0416", "pass points must be in increasing phase")
                            .at(p.phase.span, "not after the previous point");
                    if let Some(s) = prev_span {
                        d = d.at(s, "previous point");
                    }
                    self.error(d.with_help("order the points from 0% to 100%"));
                    return None;
                }
            }
            prev_span = Some(p.phase.span);
            out.push(HermitePoint {
                phase,
                value,
                tangent,
                weight,
            });
        }
        if out.len() < 2 {
            let span = block.entries.first().map_or(at, |e| e.span);
            self.error(
                Diagnostic::error("E0416", "a Hermite edit needs at least two pass points")
                    .at(span, format!("{} point given", out.len()))
                    .with_help("write `point 0% …` and `point 100% …` at least"),
            );
            return None;
        }
        Some(out)
    }
}
