//! Turning a line the grammar could not read into a helpful diagnostic.
//!
//! The recovering grammar marks such a line as `bad_line`; here the line is
//! parsed again with the same rules but without recovery, so pest can say
//! what it expected and where.

use super::grammar::{EkonteParser, Rule};
use crate::diag::{did_you_mean, Diagnostic};
use crate::source::{FileId, Span};
use crate::syntax::ast::Unit;
use pest::error::{ErrorVariant, InputLocation};
use pest::Parser;

/// The words that start a top-level item.
pub const ITEM_KEYWORDS: &[&str] = &[
    "title", "fps", "canvas", "library", "include", "cast", "panel", "pose", "style", "camera",
    "shot", "angle", "skeleton", "retarget",
];

/// The words that start a panel statement (besides a character's name).
pub const PANEL_KEYWORDS: &[&str] = &["camera", "canvas", "direction", "say", "style"];

/// Explains a bad line found in the block of kind `context`, starting at byte
/// `offset` of `file`.
pub fn explain_bad_line(file: FileId, offset: usize, line: &str, context: Rule) -> Diagnostic {
    let (rule, what) = match context {
        Rule::file => (Rule::item_line, "a top-level item"),
        Rule::cast_body => (
            Rule::cast_line,
            "a cast entry like `odette: humanoid(height: 1.62m)`",
        ),
        Rule::panel_body => (Rule::panel_line, "a panel statement"),
        Rule::camera_props => (
            Rule::camera_line,
            "a camera property (`eye`, `target`, `lens`, `fov`, `orthographic`)",
        ),
        Rule::draws_body => (
            Rule::stroke_line,
            "a stroke like `arm.l (210,185) (185,230)`",
        ),
        Rule::pose_body => (
            Rule::pose_line,
            "a joint rotation like `shin.l (40deg, 0deg, 0deg)`",
        ),
        Rule::style_body => (Rule::style_line, "a style edit like `ic 2 gain 1.4`"),
        Rule::hermite_body => (
            Rule::hermite_line,
            "a pass point like `point 50% 0.8 tangent 10deg weight 1`",
        ),
        Rule::skeleton_body => (Rule::skeleton_line, "a `joint` or `limb` definition"),
        _ => (
            Rule::retarget_line,
            "a mapping like `\"LeftUpLeg\" -> thigh.l`",
        ),
    };
    let trimmed = line.trim_end();
    let first_word: String = trimmed
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
        .collect();
    let keywords = match context {
        Rule::file => ITEM_KEYWORDS,
        Rule::panel_body => PANEL_KEYWORDS,
        _ => &[],
    };
    // Track the literal tokens (`:`, `,`, `)`, `->`) tried at the furthest
    // position, which pest leaves out of its list of expected rules. The
    // switch is process-wide and costly, so it is on only for this one line
    // (a parse reads it once, when it starts).
    pest::set_error_detail(true);
    let parsed = EkonteParser::parse(rule, trimmed);
    pest::set_error_detail(false);
    match parsed {
        Ok(_) => Diagnostic::error("E0010", format!("cannot read this line as {what}"))
            .at(Span::new(file, offset, offset + trimmed.len()), "here"),
        Err(e) => {
            let at = match e.location {
                InputLocation::Pos(p) => p,
                InputLocation::Span((s, _)) => s,
            };
            if at == 0 && context == Rule::file && !first_word.is_empty() {
                let mut d = Diagnostic::error("E0011", format!("unknown item `{first_word}`")).at(
                    Span::new(file, offset, offset + first_word.len()),
                    "expected an item keyword here",
                );
                d = match did_you_mean(&first_word, keywords.iter().copied()) {
                    Some(k) => d.with_help(format!("did you mean `{k}`?")),
                    None => d.with_help(format!("a file holds {}", keywords.join(", "))),
                };
                return d;
            }
            let mut d = from_pest(file, offset, trimmed, &e);
            if d.help.is_none() {
                d = d.with_help(format!("expected {what}"));
            }
            d
        }
    }
}

/// Converts a pest error from parsing `input`, found at `offset` of `file`,
/// into a diagnostic.
pub fn from_pest(
    file: FileId,
    offset: usize,
    input: &str,
    e: &pest::error::Error<Rule>,
) -> Diagnostic {
    let (start, end) = match e.location {
        InputLocation::Pos(p) => (p, p),
        InputLocation::Span((s, t)) => (s, t),
    };
    let expected = match &e.variant {
        ErrorVariant::ParsingError { positives, .. } => {
            let mut names: Vec<&str> = positives.iter().filter_map(|r| describe(*r)).collect();
            names.sort_unstable();
            names.dedup();
            names
        }
        ErrorVariant::CustomError { .. } => Vec::new(),
    };
    let mut token_len = found_token_len(e);
    let mut span = Span::new(file, offset + start, offset + end.max(start + token_len));
    // Punctuation tried further on than the rules pest names, e.g. the `:`
    // after `mika` in `mika humanoid`; single characters that may continue
    // a name or a number are left out.
    let attempts = e
        .parse_attempts()
        .filter(|a| a.max_position > start || expected.is_empty());
    let literals: Vec<String> = attempts.as_ref().map_or(Vec::new(), |a| {
        a.expected_tokens()
            .iter()
            .map(ToString::to_string)
            .filter(|t| !t.is_empty() && t.chars().all(|c| c.is_ascii_punctuation()))
            .filter(|t| !matches!(t.as_str(), "-" | "." | "_" | "+" | "%"))
            .map(|t| format!("`{t}`"))
            .collect()
    });
    let expected: Vec<&str> = if literals.is_empty() {
        expected
    } else {
        let at = attempts.map_or(start, |a| a.max_position);
        let rest = input.get(at..).unwrap_or("");
        token_len = rest.chars().next().map_or(0, char::len_utf8);
        span = Span::new(file, offset + at, offset + at + token_len);
        literals.iter().map(String::as_str).collect()
    };
    let message = match expected.as_slice() {
        [] => "syntax error".to_string(),
        [one] => format!("expected {one}"),
        many => format!(
            "expected {} or {}",
            many[..many.len() - 1].join(", "),
            many[many.len() - 1]
        ),
    };
    let label = if token_len == 0 {
        "the line ends here"
    } else if !literals.is_empty() {
        "missing before this"
    } else {
        "unexpected text"
    };
    let pos = span.start as usize - offset;
    if let Some(d) = spaced_unit(file, offset, input, pos) {
        return d;
    }
    let found = input.get(pos..).and_then(|r| r.chars().next());
    if let Some(c) = found.filter(|c| !c.is_ascii()) {
        let at = span.start as usize;
        return Diagnostic::error("E0012", format!("unexpected character `{c}`"))
            .at(
                Span::new(file, at, at + c.len_utf8()),
                "not allowed outside of strings and comments",
            )
            .with_help(match ascii_twin(c) {
                Some((ascii, what)) => format!(
                    "`{c}` is {what}; write the ASCII `{ascii}` instead (a half-width input mode types it)"
                ),
                None => "names are written with ASCII letters, digits, `_`, `-` and `.`".into(),
            });
    }
    Diagnostic::error("E0012", message).at(span, label)
}

/// The ASCII character that `c`, a full-width or typographic look-alike,
/// stands for, and what `c` is called.
fn ascii_twin(c: char) -> Option<(char, &'static str)> {
    let what = match c {
        '\u{ff10}'..='\u{ff19}' => "a full-width digit",
        '\u{ff21}'..='\u{ff3a}' | '\u{ff41}'..='\u{ff5a}' => "a full-width letter",
        '\u{ff1a}' => "a full-width colon",
        '\u{ff08}' | '\u{ff09}' => "a full-width parenthesis",
        '\u{ff0c}' => "a full-width comma",
        '\u{ff0e}' => "a full-width full stop",
        '\u{ff01}'..='\u{ff5e}' => "a full-width sign",
        '\u{3000}' => return Some((' ', "an ideographic space")),
        '\u{201c}' | '\u{201d}' => return Some(('"', "a typographic quote")),
        '\u{2212}' | '\u{2013}' => return Some(('-', "a typographic minus or dash")),
        _ => return None,
    };
    char::from_u32(c as u32 - 0xfee0).map(|ascii| (ascii, what))
}

/// `1.65 m`: a unit written apart from its number, found at `pos` of `input`.
fn spaced_unit(file: FileId, offset: usize, input: &str, pos: usize) -> Option<Diagnostic> {
    let rest = input.get(pos..)?;
    let unit: String = rest
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '%')
        .collect();
    // `12 frames` is allowed, so only the other units count.
    if unit == "frames" || Unit::parse(&unit).is_none() {
        return None;
    }
    let before = &input[..pos];
    let number = before.trim_end();
    if number.len() == before.len() || !number.ends_with(|c: char| c.is_ascii_digit()) {
        return None;
    }
    let digits = number
        .rfind(|c: char| !(c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '+')))
        .map_or(number, |i| &number[i + 1..]);
    Some(
        Diagnostic::error("E0012", "space between a number and its unit")
            .at(
                Span::new(
                    file,
                    offset + pos - (before.len() - number.len()),
                    offset + pos,
                ),
                "remove this space",
            )
            .with_help(format!("write `{digits}{unit}`")),
    )
}

/// The length of the token at an error position, so the label covers it.
fn found_token_len(e: &pest::error::Error<Rule>) -> usize {
    let line = e.line();
    let col = match e.line_col {
        pest::error::LineColLocation::Pos((_, c))
        | pest::error::LineColLocation::Span((_, c), _) => c,
    };
    let rest: String = line.chars().skip(col.saturating_sub(1)).collect();
    let rest = rest.trim_end_matches(['\n', '\r']);
    let word = rest
        .char_indices()
        .take_while(|(_, c)| c.is_alphanumeric() || matches!(c, '_' | '-' | '.' | '%'))
        .last()
        .map_or(0, |(i, c)| i + c.len_utf8());
    if word > 0 {
        word
    } else {
        rest.chars().next().map_or(0, char::len_utf8)
    }
}

/// A rule's name as a reader would say it; `None` for rules not worth naming.
fn describe(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::quantity | Rule::number => "a number",
        Rule::unit => "a unit",
        Rule::tuple => "a point like `(1m, 2m)`",
        Rule::string => "a string",
        Rule::ident | Rule::verb => "a name",
        Rule::comment | Rule::EOI => "the end of the line",
        Rule::arg => "an argument like `height: 1.7m`",
        Rule::cast_body
        | Rule::panel_body
        | Rule::camera_props
        | Rule::draws_body
        | Rule::pose_body
        | Rule::style_body
        | Rule::hermite_body
        | Rule::skeleton_body
        | Rule::retarget_body => "`{`",
        Rule::panel_start => "`at`",
        Rule::panel_for => "a duration",
        Rule::facing => "a facing (`left`, `right`, an angle, `toward NAME`)",
        Rule::at_clause => "`at`",
        Rule::facing_clause => "`facing`",
        Rule::action_arg => "a target",
        Rule::limit => "a limit like `x 0deg..150deg`",
        Rule::axis => "an axis (`x`, `y` or `z`)",
        Rule::kw_title => "`title`",
        Rule::kw_to => "`to`",
        Rule::kw_toward => "`toward`",
        Rule::kw_on => "`on`",
        Rule::kw_tangent => "`tangent`",
        Rule::kw_weight => "`weight`",
        Rule::kw_from => "`from`",
        Rule::kw_offset => "`offset`",
        Rule::kw_limits => "`limits`",
        Rule::kw_gain => "`gain`",
        Rule::kw_speed => "`speed`",
        Rule::kw_hermite => "`hermite`",
        Rule::kw_frames => "`frames`",
        Rule::kw_height => "`height`",
        Rule::kw_azimuth => "`azimuth`",
        Rule::kw_elevation => "`elevation`",
        Rule::kw_draws => "`draws`",
        Rule::kw_sketch => "`sketch`",
        Rule::kw_pose => "`pose`",
        Rule::kw_at => "`at`",
        Rule::kw_facing => "`facing`",
        Rule::kw_for => "`for`",
        _ => return None,
    })
}
