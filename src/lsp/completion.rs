//! Completion: the words that may come next where the cursor is. The lists
//! come from the checker, the syntax and the index (so the stdlib's and the
//! user's poses, styles, shots, angles and cameras, and any skeleton's
//! limbs, are offered as they are defined).

use super::analysis::Analysis;
use super::context::{self, Block, Context};
use super::index::Kind;
use crate::board::Verb;
use crate::syntax::ast::Unit;
use lsp_types::{
    CompletionItem, CompletionItemKind, CompletionTextEdit, Position, Range, TextEdit,
};

/// The units a number may carry, as written after it.
pub const UNITS: [&str; 10] = [
    "s", "ms", "frames", "m", "cm", "mm", "deg", "rad", "px", "%",
];

/// What may follow a character's name in a panel, besides the verbs.
const CHARACTER_WORDS: [&str; 5] = ["at", "facing", "draws", "sketch", "pose"];

/// The completions at `position` of the analysed document.
pub fn complete(analysis: &Analysis, position: Position) -> Vec<CompletionItem> {
    let text = analysis.text();
    let lines = analysis.main_lines();
    let offset = lines.offset(text, position);
    if let Some(items) = units_after_number(text, offset, position) {
        return items;
    }
    let cx = context::at(text, offset);
    if cx.in_text {
        return Vec::new();
    }
    candidates(analysis, &cx)
}

/// The units, when the cursor follows a number (`2|`, `1.5c|`): each
/// replacing the letters typed after the digits.
fn units_after_number(
    text: &str,
    offset: usize,
    position: Position,
) -> Option<Vec<CompletionItem>> {
    let before = &text[..offset];
    let letters = before
        .chars()
        .rev()
        .take_while(|c| c.is_ascii_alphabetic() || *c == '%')
        .count();
    let number_end = offset - letters;
    let last = before[..number_end].chars().next_back()?;
    if !last.is_ascii_digit() {
        return None;
    }
    // A digit ending a name (`ic2`, `arm2`) is not a number.
    let word: String = before[..number_end]
        .chars()
        .rev()
        .take_while(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'))
        .collect();
    if !word
        .chars()
        .last()
        .is_some_and(|c| c.is_ascii_digit() || c == '-' || c == '.')
    {
        return None;
    }
    let start = Position::new(position.line, position.character - letters as u32);
    let range = Range::new(start, position);
    Some(
        UNITS
            .iter()
            .map(|u| {
                let unit = Unit::parse(u).expect("every listed unit parses");
                let insert = unit.as_str().to_string();
                CompletionItem {
                    label: u.to_string(),
                    kind: Some(CompletionItemKind::UNIT),
                    detail: Some(unit_meaning(unit).into()),
                    filter_text: Some(u.to_string()),
                    text_edit: Some(CompletionTextEdit::Edit(TextEdit::new(range, insert))),
                    ..Default::default()
                }
            })
            .collect(),
    )
}

/// What a unit measures, for the completion's detail.
pub fn unit_meaning(unit: Unit) -> &'static str {
    match unit {
        Unit::Seconds | Unit::Milliseconds | Unit::Frames => "time",
        Unit::Metres | Unit::Centimetres | Unit::Millimetres => "length",
        Unit::Degrees | Unit::Radians => "angle",
        Unit::Pixels => "drawing coordinate",
        Unit::Percent => "ratio",
    }
}

/// The candidates for the word at `cx`.
fn candidates(analysis: &Analysis, cx: &Context) -> Vec<CompletionItem> {
    let index = &analysis.names;
    let characters = || {
        words(
            index.names(Kind::Character),
            CompletionItemKind::VARIABLE,
            "character",
        )
    };
    let w: Vec<&str> = cx.words.iter().map(String::as_str).collect();
    let is_character = |name: &str| index.names(Kind::Character).contains(&name);
    match (&cx.block, w.as_slice()) {
        (Block::File, []) => words(
            crate::syntax::ITEM_KEYWORDS.to_vec(),
            CompletionItemKind::KEYWORD,
            "item",
        ),
        (Block::Cast, [_name]) | (Block::Cast, [_name, ":"]) => words(
            index.names(Kind::Skeleton),
            CompletionItemKind::CLASS,
            "skeleton",
        ),
        (Block::Panel, []) => {
            let mut out = words(
                crate::syntax::PANEL_KEYWORDS.to_vec(),
                CompletionItemKind::KEYWORD,
                "statement",
            );
            out.extend(characters());
            out
        }
        (Block::Panel, ["say" | "style"]) => characters(),
        (Block::Panel, ["style", _who]) => words(
            index.names(Kind::Style),
            CompletionItemKind::CONSTANT,
            "style",
        ),
        (Block::Panel, ["camera"]) => {
            let mut out = words(
                index.names(Kind::Shot),
                CompletionItemKind::ENUM_MEMBER,
                "shot",
            );
            out.extend(words(
                index.names(Kind::Camera),
                CompletionItemKind::CONSTANT,
                "camera",
            ));
            out.extend(words(
                vec!["two-shot"],
                CompletionItemKind::ENUM_MEMBER,
                "two characters, from one side of the line between them",
            ));
            out
        }
        (Block::Panel, ["camera", _shot]) => {
            let mut out = words(
                index.names(Kind::Angle),
                CompletionItemKind::ENUM_MEMBER,
                "angle",
            );
            out.extend(words(
                crate::check::STAGED_ANGLES.to_vec(),
                CompletionItemKind::ENUM_MEMBER,
                "staged angle, on one side of the line of action",
            ));
            out.extend(words(
                vec!["on"],
                CompletionItemKind::KEYWORD,
                "aim at a character",
            ));
            out
        }
        (Block::Panel, [.., "on" | "toward"]) => characters(),
        (Block::Panel, [who, "pose"]) if is_character(who) => words(
            index.names(Kind::Pose),
            CompletionItemKind::CONSTANT,
            "pose",
        ),
        (Block::Panel, [.., "facing"]) => {
            let mut f: Vec<&str> = crate::check::FACINGS.iter().map(|(n, _)| *n).collect();
            f.push("toward");
            words(f, CompletionItemKind::ENUM_MEMBER, "facing")
        }
        (Block::Panel, [who]) if is_character(who) => {
            let mut out = words(
                Verb::ALL.iter().map(|(n, _)| *n).collect(),
                CompletionItemKind::FUNCTION,
                "verb",
            );
            out.extend(words(
                CHARACTER_WORDS.to_vec(),
                CompletionItemKind::KEYWORD,
                "statement",
            ));
            out
        }
        (Block::Panel, [who, verb])
            if is_character(who) && Verb::ALL.iter().any(|(n, _)| n == verb) =>
        {
            words(
                vec!["to", "toward"],
                CompletionItemKind::KEYWORD,
                "where to",
            )
        }
        (Block::Draws(who), []) => limbs(analysis, who),
        (Block::Style, []) => words(vec!["ic", "use"], CompletionItemKind::KEYWORD, "style edit"),
        (Block::Style, ["use"]) => words(
            index.names(Kind::Style),
            CompletionItemKind::CONSTANT,
            "style",
        ),
        _ => Vec::new(),
    }
}

/// The limbs of `who`'s skeleton.
fn limbs(analysis: &Analysis, who: &str) -> Vec<CompletionItem> {
    let index = &analysis.names;
    let Some(skeleton) = index
        .definitions(Kind::Character, who)
        .next()
        .and_then(|c| c.detail.first())
    else {
        return Vec::new();
    };
    let Some(def) = index.definitions(Kind::Skeleton, skeleton).next() else {
        return Vec::new();
    };
    let detail = format!("limb of {skeleton}");
    def.detail
        .iter()
        .map(|l| CompletionItem {
            label: l.clone(),
            kind: Some(CompletionItemKind::FIELD),
            detail: Some(detail.clone()),
            ..Default::default()
        })
        .collect()
}

fn words(names: Vec<&str>, kind: CompletionItemKind, detail: &str) -> Vec<CompletionItem> {
    names
        .into_iter()
        .map(|n| CompletionItem {
            label: n.to_string(),
            kind: Some(kind),
            detail: Some(detail.to_string()),
            ..Default::default()
        })
        .collect()
}
