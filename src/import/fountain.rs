//! A reader of Fountain screenplays (the plain-text format of fountain.io,
//! version 1.1): the text to a list of [`Element`]s, each with its span.
//!
//! Boneyard (`/* … */`) is removed first and notes (`[[ … ]]`) taken out of
//! the text, both possibly across lines; then the remaining lines are read
//! block by block, as the syntax guide describes: a title page of
//! `Key: value` lines at the very start; scene headings (`INT.`, `EXT.`,
//! `EST.`, `INT./EXT.`, `I/E` after a blank line, or forced with `.`, with an
//! optional scene number `#1A#`); a character cue (a line in capitals after
//! a blank line and before a non-blank one, or forced with `@`, with
//! extensions such as `(V.O.)` and `^` for dual dialogue) and its dialogue,
//! parentheticals and lyrics up to the next blank line (a line of two
//! spaces keeps the block going); transitions (capitals ending in `TO:`
//! between blank lines, or forced with `>`); centered text (`>THE END<`);
//! lyrics (`~`); sections (`#`); synopses (`=`); page breaks (`===`); and
//! action, everything else (forced with `!`). Inline emphasis is left in
//! the text (see [`super::inline`]).

use crate::source::{FileId, Span};

/// One element of a screenplay.
#[derive(Debug, Clone, PartialEq)]
pub enum Element {
    /// The title page's `Key: value` pairs, in order.
    TitlePage(Vec<(String, String)>),
    /// A scene heading and its scene number (`#1A#`), if any.
    SceneHeading {
        /// The heading without its number or forcing `.`.
        text: String,
        /// The scene number, without the `#`s.
        number: Option<String>,
    },
    /// An action paragraph, its lines in order.
    Action(Vec<String>),
    /// A character cue and its dialogue.
    Dialogue(Dialogue),
    /// A transition such as `CUT TO:`.
    Transition(String),
    /// Centered text (`>THE END<`).
    Centered(String),
    /// A lyric line outside dialogue (`~`).
    Lyric(String),
    /// A note (`[[ … ]]`), its text trimmed.
    Note(String),
    /// A section heading (`#`, `##`, …) and its depth.
    Section {
        /// How many `#`s.
        depth: usize,
        /// The heading.
        text: String,
    },
    /// A synopsis (`= …`).
    Synopsis(String),
    /// A page break (`===`).
    PageBreak,
}

/// A character's block of dialogue.
#[derive(Debug, Clone, PartialEq)]
pub struct Dialogue {
    /// The name as written in the cue, without `@`, extensions or `^`.
    pub name: String,
    /// The extensions, such as `V.O.` or `CONT'D`, without parentheses.
    pub extensions: Vec<String>,
    /// Whether the cue ends in `^`: spoken at the same time as the block before.
    pub dual: bool,
    /// The lines under the cue, in order.
    pub lines: Vec<DialogueLine>,
}

/// One line of a dialogue block.
#[derive(Debug, Clone, PartialEq)]
pub enum DialogueLine {
    /// Spoken words.
    Speech(String),
    /// A parenthetical such as `(quietly)`, without its parentheses.
    Parenthetical(String),
    /// A sung line (`~`), without its `~`.
    Lyric(String),
}

impl Dialogue {
    /// The spoken and sung words of the block, in order, joined by spaces.
    pub fn spoken(&self) -> String {
        let mut out = String::new();
        for line in &self.lines {
            if let DialogueLine::Speech(t) | DialogueLine::Lyric(t) = line {
                let t = t.trim();
                if t.is_empty() {
                    continue;
                }
                if !out.is_empty() {
                    out.push(' ');
                }
                out.push_str(t);
            }
        }
        out
    }
}

/// An element and where it is in the script.
#[derive(Debug, Clone, PartialEq)]
pub struct Located {
    /// The element.
    pub element: Element,
    /// Its text in the script (for a note, the `[[ … ]]`).
    pub span: Span,
}

/// What reading a script found besides its elements.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Unclosed {
    /// Where a boneyard `/*` without its `*/` starts (the rest of the script
    /// is then boneyard).
    pub boneyard: Option<usize>,
    /// Where a note `[[` without its `]]` starts (it is then read as text).
    pub note: Option<usize>,
}

/// One line of the script once boneyard and notes are taken out.
#[derive(Debug, Clone)]
struct Line {
    /// The visible text, without its line break.
    text: String,
    /// Byte offsets of the line in the script.
    start: usize,
    end: usize,
}

impl Line {
    fn trimmed(&self) -> &str {
        self.text.trim()
    }
    fn is_blank(&self) -> bool {
        self.trimmed().is_empty()
    }
    /// A line of nothing but two or more spaces: inside dialogue it keeps
    /// the block going (the syntax guide's way to put a blank line in it).
    fn is_spaces(&self) -> bool {
        self.text.len() >= 2 && self.text.bytes().all(|b| b == b' ')
    }
}

/// Reads a script: its elements in order, and the boneyard or note left open.
pub fn parse(file: FileId, text: &str) -> (Vec<Located>, Unclosed) {
    let (hidden, notes, unclosed) = hide_boneyard_and_notes(text);
    let lines = visible_lines(text, &hidden);
    let mut elements = Reader {
        file,
        lines: &lines,
        at: 0,
        out: Vec::new(),
    }
    .read();
    for (start, end, note) in notes {
        elements.push(Located {
            element: Element::Note(note),
            span: Span::new(file, start, end),
        });
    }
    // Notes are taken out of the text; put them back where they were. A sort
    // by start keeps blocks whole, since a note inside a block starts after it.
    elements.sort_by_key(|e| e.span.start);
    (elements, unclosed)
}

/// Marks the bytes of boneyard and notes as hidden, and collects the notes
/// (start, end, text).
fn hide_boneyard_and_notes(text: &str) -> (Vec<bool>, Vec<(usize, usize, String)>, Unclosed) {
    let bytes = text.as_bytes();
    let mut hidden = vec![false; bytes.len()];
    let mut notes = Vec::new();
    let mut unclosed = Unclosed::default();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'\\' {
            i += 2;
            continue;
        }
        if bytes[i..].starts_with(b"/*") {
            let end = find(bytes, i + 2, b"*/").map_or(bytes.len(), |e| e + 2);
            if end == bytes.len() && !bytes.ends_with(b"*/") {
                unclosed.boneyard = Some(i);
            }
            hidden[i..end].iter_mut().for_each(|h| *h = true);
            i = end;
            continue;
        }
        if bytes[i..].starts_with(b"[[") {
            // A note ends at `]]`; one left open is read as text (an editor
            // would show it so), and named in a warning.
            match find(bytes, i + 2, b"]]") {
                Some(e) if !text[i + 2..e].contains("\n\n") => {
                    let inner = text[i + 2..e].split_whitespace().collect::<Vec<_>>();
                    notes.push((i, e + 2, inner.join(" ")));
                    hidden[i..e + 2].iter_mut().for_each(|h| *h = true);
                    i = e + 2;
                    continue;
                }
                _ => {
                    if unclosed.note.is_none() {
                        unclosed.note = Some(i);
                    }
                }
            }
        }
        i += 1;
    }
    (hidden, notes, unclosed)
}

/// The first index at or after `from` where `needle` starts.
fn find(bytes: &[u8], from: usize, needle: &[u8]) -> Option<usize> {
    (from..bytes.len().saturating_sub(needle.len() - 1)).find(|&j| bytes[j..].starts_with(needle))
}

/// The lines of `text` with hidden bytes removed. A line that was all
/// boneyard or notes is dropped (it does not break a block as a blank line
/// would); a carriage return before a line break is dropped.
fn visible_lines(text: &str, hidden: &[bool]) -> Vec<Line> {
    let mut lines = Vec::new();
    let mut start = 0;
    for raw in text.split_inclusive('\n') {
        let end = start + raw.len();
        let content_end = start + raw.trim_end_matches(['\n', '\r']).len();
        let break_hidden = end > content_end && hidden[content_end];
        let all_hidden = (start..content_end).all(|i| hidden[i]);
        if all_hidden && (content_end > start || break_hidden) {
            start = end;
            continue;
        }
        let visible: String = text[start..content_end]
            .char_indices()
            .filter(|(i, _)| !hidden[start + i])
            .map(|(_, c)| c)
            .collect();
        lines.push(Line {
            text: visible,
            start,
            end: content_end,
        });
        start = end;
    }
    lines
}

/// Reads the visible lines block by block.
struct Reader<'a> {
    file: FileId,
    lines: &'a [Line],
    at: usize,
    out: Vec<Located>,
}

impl Reader<'_> {
    fn read(mut self) -> Vec<Located> {
        self.title_page();
        let mut after_blank = true;
        while self.at < self.lines.len() {
            let line = &self.lines[self.at];
            if line.is_blank() {
                after_blank = true;
                self.at += 1;
                continue;
            }
            self.block(after_blank);
            after_blank = false;
        }
        self.out
    }

    fn push(&mut self, element: Element, first: usize, last: usize) {
        let span = Span::new(self.file, self.lines[first].start, self.lines[last].end);
        self.out.push(Located { element, span });
    }

    fn next_is_blank(&self) -> bool {
        self.lines.get(self.at + 1).is_none_or(Line::is_blank)
    }

    /// `Key: value` lines at the very start, values possibly on indented
    /// lines below their key, up to the first blank line.
    fn title_page(&mut self) {
        let Some(first) = self.lines.first() else {
            return;
        };
        if title_key(&first.text).is_none() {
            return;
        }
        let mut pairs: Vec<(String, String)> = Vec::new();
        let mut i = 0;
        while i < self.lines.len() && !self.lines[i].is_blank() {
            let line = &self.lines[i];
            match title_key(&line.text) {
                Some((key, value)) if !line.text.starts_with([' ', '\t']) => {
                    pairs.push((key.to_string(), value.trim().to_string()));
                }
                _ => {
                    if let Some((_, value)) = pairs.last_mut() {
                        if !value.is_empty() {
                            value.push(' ');
                        }
                        value.push_str(line.trimmed());
                    }
                }
            }
            i += 1;
        }
        self.push(Element::TitlePage(pairs), 0, i - 1);
        self.at = i;
    }

    /// One block starting at the current line (not blank).
    fn block(&mut self, after_blank: bool) {
        let at = self.at;
        let t = self.lines[at].trimmed().to_string();
        let single = |element| (element, 1);
        let (element, taken) = if t.len() >= 3 && t.bytes().all(|b| b == b'=') {
            single(Element::PageBreak)
        } else if let Some(rest) = t.strip_prefix('#') {
            let depth = 1 + rest.bytes().take_while(|&b| b == b'#').count();
            single(Element::Section {
                depth,
                text: t[depth..].trim().to_string(),
            })
        } else if let Some(rest) = t.strip_prefix('=') {
            single(Element::Synopsis(rest.trim().to_string()))
        } else if t.starts_with('>') && t.ends_with('<') && t.len() >= 2 {
            single(Element::Centered(t[1..t.len() - 1].trim().to_string()))
        } else if let Some(rest) = t.strip_prefix('>') {
            single(Element::Transition(rest.trim().to_string()))
        } else if let Some(heading) = forced_heading(&t)
            .or_else(|| (after_blank && is_scene_heading(&t)).then_some(t.as_str()))
        {
            let (text, number) = scene_number(heading);
            single(Element::SceneHeading { text, number })
        } else if after_blank && self.next_is_blank() && is_transition(&t) {
            single(Element::Transition(t.clone()))
        } else if let Some(rest) = t.strip_prefix('~') {
            single(Element::Lyric(rest.trim().to_string()))
        } else if after_blank && !self.next_is_blank() && !t.starts_with('!') && is_cue(&t) {
            self.dialogue(&t)
        } else {
            self.action()
        };
        self.push(element, at, at + taken - 1);
        self.at = at + taken;
    }

    /// The cue at the current line and its dialogue, up to a blank line.
    fn dialogue(&self, cue: &str) -> (Element, usize) {
        let mut cue = cue.strip_prefix('@').unwrap_or(cue).trim();
        let dual = cue.ends_with('^');
        if dual {
            cue = cue[..cue.len() - 1].trim_end();
        }
        let (name, extensions) = split_extensions(cue);
        let mut lines = Vec::new();
        let mut i = self.at + 1;
        while let Some(line) = self.lines.get(i) {
            if line.is_blank() && !line.is_spaces() {
                break;
            }
            let t = line.trimmed();
            lines.push(if t.starts_with('(') && t.ends_with(')') {
                DialogueLine::Parenthetical(t[1..t.len() - 1].trim().to_string())
            } else if let Some(rest) = t.strip_prefix('~') {
                DialogueLine::Lyric(rest.trim().to_string())
            } else {
                DialogueLine::Speech(t.to_string())
            });
            i += 1;
        }
        let taken = i - self.at;
        let dialogue = Dialogue {
            name,
            extensions,
            dual,
            lines,
        };
        (Element::Dialogue(dialogue), taken)
    }

    /// An action paragraph: lines up to a blank one, a `!` forcing a line
    /// removed, leading spaces and tabs kept out.
    fn action(&self) -> (Element, usize) {
        let mut lines = Vec::new();
        let mut i = self.at;
        while let Some(line) = self.lines.get(i) {
            if line.is_blank() {
                break;
            }
            let t = line.trimmed();
            lines.push(t.strip_prefix('!').unwrap_or(t).trim().to_string());
            i += 1;
        }
        (Element::Action(lines), i - self.at)
    }
}

/// A title page line's key and value: a key of letters, digits and spaces
/// (`Draft date`) before a `:`, at the start of the line. A transition
/// (`CUT TO:`) is not a key.
fn title_key(line: &str) -> Option<(&str, &str)> {
    let (key, value) = line.split_once(':')?;
    let key = key.trim();
    let ok = !key.is_empty()
        && key.starts_with(|c: char| c.is_alphabetic())
        && key
            .chars()
            .all(|c| c.is_alphanumeric() || c == ' ' || c == '_')
        && !is_transition(line.trim());
    ok.then_some((key, value))
}

/// A heading forced with `.` (but not `...`, an ellipsis).
fn forced_heading(t: &str) -> Option<&str> {
    let rest = t.strip_prefix('.')?;
    (!rest.starts_with('.') && !rest.trim().is_empty()).then_some(rest.trim())
}

/// Whether a line is a scene heading by its start: `INT`, `EXT`, `EST`,
/// `INT./EXT`, `INT/EXT` or `I/E`, then a `.` or a space (any case).
fn is_scene_heading(t: &str) -> bool {
    let upper = t.to_ascii_uppercase();
    ["INT./EXT", "INT/EXT", "INT", "EXT", "EST", "I/E"]
        .iter()
        .any(|p| {
            upper
                .strip_prefix(p)
                .is_some_and(|rest| rest.starts_with(['.', ' ']))
        })
}

/// A heading's scene number: `INT. HOUSE - DAY #1A#` → (`INT. HOUSE - DAY`, `1A`).
fn scene_number(heading: &str) -> (String, Option<String>) {
    let h = heading.trim();
    if let Some(body) = h.strip_suffix('#') {
        if let Some(open) = body.rfind('#') {
            let number = &body[open + 1..];
            let ok = !number.is_empty()
                && number
                    .chars()
                    .all(|c| c.is_alphanumeric() || matches!(c, '.' | '-'));
            if ok {
                return (body[..open].trim().to_string(), Some(number.to_string()));
            }
        }
    }
    (h.to_string(), None)
}

/// A transition: capitals ending in `TO:`.
fn is_transition(t: &str) -> bool {
    t.ends_with("TO:") && !t.chars().any(char::is_lowercase)
}

/// Whether a line is a character cue: its name (before any extension in
/// parentheses) has a letter and no lower-case one; `@` forces one.
fn is_cue(t: &str) -> bool {
    if t.starts_with('@') {
        return t.len() > 1;
    }
    let t = t.strip_suffix('^').unwrap_or(t).trim_end();
    let name = t.split('(').next().unwrap_or("").trim();
    name.chars().any(char::is_alphabetic)
        && !name.chars().any(char::is_lowercase)
        && !name.ends_with(':')
}

/// A cue's name and its extensions: `MOM (V.O.) (CONT'D)` → `MOM`, [`V.O.`, `CONT'D`].
fn split_extensions(cue: &str) -> (String, Vec<String>) {
    let Some(open) = cue.find('(') else {
        return (cue.trim().to_string(), Vec::new());
    };
    let name = cue[..open].trim().to_string();
    let mut extensions = Vec::new();
    let mut rest = &cue[open..];
    while let Some(start) = rest.find('(') {
        let Some(len) = rest[start..].find(')') else {
            extensions.push(rest[start + 1..].trim().to_string());
            break;
        };
        extensions.push(rest[start + 1..start + len].trim().to_string());
        rest = &rest[start + len + 1..];
    }
    extensions.retain(|e| !e.is_empty());
    (name, extensions)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn elements(text: &str) -> Vec<Element> {
        parse(FileId(0), text)
            .0
            .into_iter()
            .map(|l| l.element)
            .collect()
    }

    #[test]
    fn reads_headings_action_and_dialogue() {
        let got = elements(
            "INT. HOUSE - DAY #4#\n\nMia waits.\nShe sighs.\n\nMIA (V.O.)\n(quietly)\nHello.\n",
        );
        assert_eq!(
            got[0],
            Element::SceneHeading {
                text: "INT. HOUSE - DAY".into(),
                number: Some("4".into())
            }
        );
        assert_eq!(
            got[1],
            Element::Action(vec!["Mia waits.".into(), "She sighs.".into()])
        );
        let Element::Dialogue(d) = &got[2] else {
            panic!("{got:?}")
        };
        assert_eq!(d.name, "MIA");
        assert_eq!(d.extensions, ["V.O."]);
        assert_eq!(d.spoken(), "Hello.");
    }

    #[test]
    fn forced_elements_and_transitions() {
        let got = elements(".FLASHBACK\n\n@McCLANE\nYippee.\n\n!SCREAMS\nloud.\n\nCUT TO:\n\n> FADE OUT.\n\n>THE END<\n");
        assert!(matches!(&got[0], Element::SceneHeading { text, .. } if text == "FLASHBACK"));
        assert!(matches!(&got[1], Element::Dialogue(d) if d.name == "McCLANE"));
        assert_eq!(
            got[2],
            Element::Action(vec!["SCREAMS".into(), "loud.".into()])
        );
        assert_eq!(got[3], Element::Transition("CUT TO:".into()));
        assert_eq!(got[4], Element::Transition("FADE OUT.".into()));
        assert_eq!(got[5], Element::Centered("THE END".into()));
    }

    #[test]
    fn boneyard_and_notes_are_taken_out() {
        let got = elements("BOB\nOne. /* cut\nthis */\nTwo. [[a\nnote]]\n");
        let Element::Dialogue(d) = &got[0] else {
            panic!("{got:?}")
        };
        assert_eq!(d.spoken(), "One. Two.");
        assert_eq!(got[1], Element::Note("a note".into()));
    }

    #[test]
    fn title_page_dual_dialogue_and_sections() {
        let got = elements(
            "Title: Big\n    Fish\nAuthor: Me\n\n# Act\n\n= gist\n\nA\nHi.\n\nB ^\nHo.\n\n===\n",
        );
        assert_eq!(
            got[0],
            Element::TitlePage(vec![
                ("Title".into(), "Big Fish".into()),
                ("Author".into(), "Me".into())
            ])
        );
        assert_eq!(
            got[1],
            Element::Section {
                depth: 1,
                text: "Act".into()
            }
        );
        assert_eq!(got[2], Element::Synopsis("gist".into()));
        assert!(matches!(&got[4], Element::Dialogue(d) if d.dual && d.name == "B"));
        assert_eq!(got[5], Element::PageBreak);
    }

    #[test]
    fn unclosed_boneyard_is_reported() {
        let (_, unclosed) = parse(FileId(0), "A.\n/* open\n");
        assert_eq!(unclosed.boneyard, Some(3));
    }
}
