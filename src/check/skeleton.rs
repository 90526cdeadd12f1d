//! `skeleton NAME { joint … limb … }` to a [`Skeleton`].

use super::units::Dim;
use super::Checker;
use crate::diag::{did_you_mean, Diagnostic};
use crate::skeleton::{Joint, Limb, Skeleton};
use crate::syntax::ast::{self, SkeletonStmt};

/// Most joints in one skeleton.
const MAX_JOINTS: usize = 256;

impl Checker<'_> {
    pub(crate) fn skeleton_def(&mut self, def: &ast::SkeletonDef) -> Option<Skeleton> {
        let mut joints: Vec<Joint> = Vec::new();
        let mut spans = Vec::new();
        let mut limbs = Vec::new();
        let mut ok = true;
        for stmt in def.stmts.iter() {
            match stmt {
                SkeletonStmt::Joint(j) => {
                    if joints.len() >= MAX_JOINTS {
                        self.error(
                            Diagnostic::error(
                                "E0422",
                                format!("a skeleton has at most {MAX_JOINTS} joints"),
                            )
                            .at(j.name.span, "one joint too many"),
                        );
                        return None;
                    }
                    if let Some(i) = joints.iter().position(|x| x.name == j.name.name) {
                        self.error(
                            Diagnostic::error(
                                "E0209",
                                format!("joint `{}` is defined twice", j.name.name),
                            )
                            .at(j.name.span, "defined again here")
                            .at(spans[i], "first defined here"),
                        );
                        ok = false;
                        continue;
                    }
                    let parent = match &j.parent {
                        None if joints.is_empty() => None,
                        None => {
                            self.error(
                                Diagnostic::error("E0415", format!("joint `{}` has no parent", j.name.name))
                                    .at(j.name.span, "a second root")
                                    .with_help(format!(
                                        "only the first joint is the root; write `joint {} from PARENT …`",
                                        j.name.name
                                    )),
                            );
                            ok = false;
                            continue;
                        }
                        Some(p) => match joints.iter().position(|x| x.name == p.name) {
                            Some(i) => Some(i),
                            None => {
                                let mut d = Diagnostic::error(
                                    "E0208",
                                    format!("unknown joint `{}`", p.name),
                                )
                                .at(p.span, "no joint of this name is defined above");
                                if let Some(s) =
                                    did_you_mean(&p.name, joints.iter().map(|x| x.name.as_str()))
                                {
                                    d = d.with_help(format!("did you mean `{s}`? a parent must be defined before its children"));
                                } else {
                                    d = d.with_help("a parent must be defined before its children");
                                }
                                self.error(d);
                                ok = false;
                                continue;
                            }
                        },
                    };
                    let offset = match self.tuple(&j.offset, 3, "a joint offset", Dim::Number) {
                        Some(v) if v.iter().all(|x| x.abs() <= 2.0) => [v[0], v[1], v[2]],
                        Some(_) => {
                            self.error(
                                Diagnostic::error("E0421", "joint offset out of range")
                                    .at(j.offset.span, "offsets are fractions of the height")
                                    .with_help("each coordinate must be within ±2 heights"),
                            );
                            ok = false;
                            continue;
                        }
                        None => {
                            ok = false;
                            continue;
                        }
                    };
                    // Unwritten axes do not rotate, except at the root.
                    let free = (-std::f64::consts::PI, std::f64::consts::PI);
                    let mut limits = if parent.is_none() {
                        [free; 3]
                    } else {
                        [(0.0, 0.0); 3]
                    };
                    let mut given = [false; 3];
                    for l in &j.limits {
                        let axis = match l.axis.name.as_str() {
                            "x" => 0,
                            "y" => 1,
                            _ => 2,
                        };
                        if given[axis] {
                            self.error(
                                Diagnostic::error(
                                    "E0413",
                                    format!("limit on `{}` is set twice", l.axis.name),
                                )
                                .at(l.axis.span, "set again here"),
                            );
                            ok = false;
                        }
                        given[axis] = true;
                        let (Some(min), Some(max)) = (
                            self.quantity(&l.min, Dim::Angle),
                            self.quantity(&l.max, Dim::Angle),
                        ) else {
                            ok = false;
                            continue;
                        };
                        if min > max
                            || min < -std::f64::consts::PI - 1e-9
                            || max > std::f64::consts::PI + 1e-9
                        {
                            self.error(
                                Diagnostic::error(
                                    "E0423",
                                    "joint limit range is empty or wider than a turn",
                                )
                                .at(l.min.span.join(l.max.span), "invalid range")
                                .with_help("write `MIN..MAX` with MIN ≤ MAX, both within ±180deg"),
                            );
                            ok = false;
                            continue;
                        }
                        limits[axis] = (min, max);
                    }
                    joints.push(Joint {
                        name: j.name.name.clone(),
                        parent,
                        offset,
                        limits,
                    });
                    spans.push(j.name.span);
                }
                SkeletonStmt::Limb {
                    name,
                    joints: chain,
                    chain: is_chain,
                } => {
                    let mut idx = Vec::new();
                    for (k, id) in chain.iter().enumerate() {
                        let Some(i) = joints.iter().position(|x| x.name == id.name) else {
                            let mut d =
                                Diagnostic::error("E0208", format!("unknown joint `{}`", id.name))
                                    .at(id.span, "not a joint of this skeleton");
                            if let Some(s) =
                                did_you_mean(&id.name, joints.iter().map(|x| x.name.as_str()))
                            {
                                d = d.with_help(format!("did you mean `{s}`?"));
                            }
                            self.error(d);
                            ok = false;
                            break;
                        };
                        if k > 0 {
                            let prev = idx[k - 1];
                            let linked =
                                joints[i].parent == Some(prev) || joints[prev].parent == Some(i);
                            if !linked {
                                self.error(
                                    Diagnostic::error("E0415", format!("limb `{}` is not a chain", name.name))
                                        .at(id.span, format!("`{}` is not next to `{}`", id.name, chain[k - 1].name))
                                        .with_help("each joint of a limb must be the parent or a child of the one before"),
                                );
                                ok = false;
                                break;
                            }
                        }
                        idx.push(i);
                    }
                    if chain.len() < 2 {
                        self.error(
                            Diagnostic::error(
                                "E0415",
                                format!("limb `{}` needs at least two joints", name.name),
                            )
                            .at(name.span, "too short"),
                        );
                        ok = false;
                    }
                    limbs.push(Limb {
                        name: name.name.clone(),
                        joints: idx,
                        chain: *is_chain,
                    });
                }
            }
        }
        if joints.is_empty() {
            self.error(
                Diagnostic::error(
                    "E0415",
                    format!("skeleton `{}` has no joints", def.name.name),
                )
                .at(def.name.span, "empty skeleton"),
            );
            return None;
        }
        ok.then(|| Skeleton {
            name: def.name.name.clone(),
            joints,
            limbs,
        })
    }
}
