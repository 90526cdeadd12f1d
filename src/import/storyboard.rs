//! A screenplay's elements written as a storyboard skeleton: a cast of the
//! speaking characters, a panel per scene heading and per action paragraph,
//! dialogue as `say`, action as `direction`, everything else kept as
//! comments; durations from [`super::timing`].
//!
//! Where each element goes:
//! - a scene heading opens a panel named by its number and heading, shot
//!   `camera wide front` (an establishing shot);
//! - an action paragraph or centered text opens a panel with it as the
//!   `direction`;
//! - a dialogue block is a `say` in the open panel (one is opened when none
//!   is), after a comment with the cue as written when it has extensions,
//!   parentheticals or is dual dialogue;
//! - a note `[[panel]]` (or `[[panel: NAME]]`) opens a panel that the next
//!   action fills; other notes, sections, synopses and the title page's
//!   other keys are comments; a transition or a lyric outside dialogue is a
//!   `direction` of the open panel; page breaks and boneyard are left out.

use super::fountain::{Dialogue, DialogueLine, Element, Located};
use super::inline::plain;
use super::names::Names;
use super::timing::Timing;
use crate::source::Span;

/// A storyboard skeleton before it is printed.
#[derive(Debug, Default)]
pub struct Skeleton {
    /// The title page's title.
    pub title: Option<String>,
    /// Comments at the top (the title page's other keys).
    pub header: Vec<String>,
    /// The cast: ekonte name, the name as the script first writes it.
    pub cast: Vec<(String, String)>,
    /// Panels and the comments between them, in order.
    pub items: Vec<Item>,
    /// Characters whose names had nothing ASCII: the made-up name and the cue.
    pub made_up: Vec<(String, String, Span)>,
    /// Dialogue blocks with spoken words (each is one `say`).
    pub dialogue_blocks: usize,
}

/// A top-level item of the storyboard.
#[derive(Debug)]
pub enum Item {
    /// A comment line (without `//`).
    Comment(String),
    /// A panel.
    Panel(Panel),
}

/// One panel.
#[derive(Debug, Default)]
pub struct Panel {
    /// Its name.
    pub name: String,
    /// Whether it opens a scene (shot wide).
    pub establishing: bool,
    /// Its statements in order.
    pub body: Vec<Stmt>,
    /// Whether a `[[panel]]` note opened it and nothing has filled it yet.
    fresh: bool,
}

/// A statement of a panel.
#[derive(Debug)]
pub enum Stmt {
    /// `direction "…"`.
    Direction(String),
    /// `say NAME "…"`.
    Say(String, String),
    /// A comment line.
    Comment(String),
}

impl Panel {
    /// The panel's spoken lines.
    pub fn lines(&self) -> impl Iterator<Item = &str> {
        self.body.iter().filter_map(|s| match s {
            Stmt::Say(_, t) => Some(t.as_str()),
            _ => None,
        })
    }
}

/// Lays out the elements of a script.
pub fn skeleton(elements: &[Located]) -> Skeleton {
    let mut b = Builder::default();
    for located in elements {
        b.element(located);
    }
    b.close();
    b.out.items.extend(b.pending.drain(..).map(Item::Comment));
    b.out
}

#[derive(Default)]
struct Builder {
    out: Skeleton,
    names: Names,
    open: Option<Panel>,
    /// Comments waiting for the next panel or statement.
    pending: Vec<String>,
    /// The current scene's label (its number) and how many panels it has.
    scene: String,
    scene_panels: usize,
    scenes: usize,
}

impl Builder {
    fn element(&mut self, located: &Located) {
        match &located.element {
            Element::TitlePage(pairs) => {
                for (key, value) in pairs {
                    let value = plain(value);
                    if key.eq_ignore_ascii_case("title") && self.out.title.is_none() {
                        self.out.title = Some(value);
                    } else {
                        self.out.header.push(format!("{key}: {value}"));
                    }
                }
            }
            Element::SceneHeading { text, number } => {
                self.close();
                self.scenes += 1;
                self.scene = number.clone().unwrap_or_else(|| self.scenes.to_string());
                self.scene_panels = 1;
                let name = format!("{} {}", self.scene, plain(text));
                self.open_panel(name, true);
            }
            Element::Action(lines) => {
                let text = plain(&lines.join(" "));
                if text.is_empty() {
                    return;
                }
                self.fill_or_open(Stmt::Direction(text));
            }
            Element::Centered(text) => {
                let text = plain(text);
                if !text.is_empty() {
                    self.fill_or_open(Stmt::Direction(text));
                }
            }
            Element::Dialogue(d) => self.dialogue(d, located.span),
            Element::Transition(text) | Element::Lyric(text) => {
                let text = plain(text);
                if text.is_empty() {
                    return;
                }
                if self.open.is_some() {
                    self.stmt(Stmt::Direction(text));
                } else {
                    self.pending.push(text);
                }
            }
            Element::Note(text) => match panel_note(text) {
                Some(name) => {
                    self.close();
                    let name = name.unwrap_or_else(|| self.next_name());
                    self.open_panel(name, false);
                    if let Some(p) = &mut self.open {
                        p.fresh = true;
                    }
                }
                None => self.comment(format!("Note: {}", plain(text))),
            },
            Element::Section { depth, text } => {
                self.pending
                    .push(format!("{} {}", "#".repeat(*depth), plain(text)));
            }
            Element::Synopsis(text) => self.pending.push(format!("= {}", plain(text))),
            Element::PageBreak => {}
        }
    }

    /// The name of the next panel of the current scene.
    fn next_name(&mut self) -> String {
        if self.scene.is_empty() {
            self.scene = "0".into();
        }
        self.scene_panels += 1;
        format!("{}.{}", self.scene, self.scene_panels)
    }

    fn open_panel(&mut self, name: String, establishing: bool) {
        self.close();
        self.out
            .items
            .extend(self.pending.drain(..).map(Item::Comment));
        self.open = Some(Panel {
            name,
            establishing,
            ..Panel::default()
        });
    }

    fn close(&mut self) {
        if let Some(panel) = self.open.take() {
            self.out.items.push(Item::Panel(panel));
        }
    }

    /// A statement that opens its own panel, unless a `[[panel]]` note has
    /// just opened one.
    fn fill_or_open(&mut self, stmt: Stmt) {
        if !self.open.as_ref().is_some_and(|p| p.fresh) {
            let name = self.next_name();
            self.open_panel(name, false);
        }
        self.stmt(stmt);
    }

    /// A statement of the open panel (one is opened when none is).
    fn stmt(&mut self, stmt: Stmt) {
        if self.open.is_none() {
            let name = self.next_name();
            self.open_panel(name, false);
        }
        let panel = self.open.as_mut().expect("a panel is open");
        panel.body.extend(self.pending.drain(..).map(Stmt::Comment));
        panel.fresh = false;
        panel.body.push(stmt);
    }

    /// A comment in the open panel, or before the next one.
    fn comment(&mut self, text: String) {
        match &mut self.open {
            Some(panel) => {
                panel.body.extend(self.pending.drain(..).map(Stmt::Comment));
                panel.body.push(Stmt::Comment(text));
            }
            None => self.pending.push(text),
        }
    }

    fn dialogue(&mut self, d: &Dialogue, span: Span) {
        let named = self.names.name(&d.name);
        let shown = plain(&d.name);
        if named.first {
            if named.made_up {
                self.out
                    .made_up
                    .push((named.name.clone(), shown.clone(), span));
            }
            self.out.cast.push((named.name.clone(), shown.clone()));
        }
        let mut cue = shown;
        for e in &d.extensions {
            cue.push_str(&format!(" ({})", plain(e)));
        }
        let parentheticals: Vec<String> = d
            .lines
            .iter()
            .filter_map(|l| match l {
                DialogueLine::Parenthetical(p) => Some(format!("({})", plain(p))),
                _ => None,
            })
            .collect();
        let spoken = plain(&d.spoken());
        let mut note = Vec::new();
        if !d.extensions.is_empty() || !parentheticals.is_empty() || d.dual || spoken.is_empty() {
            note.push(cue);
            note.extend(parentheticals);
        }
        if d.dual {
            note.push("at the same time as the line before (dual dialogue)".into());
        }
        if !note.is_empty() {
            let note = note.join(" ");
            self.stmt(Stmt::Comment(note));
        }
        if !spoken.is_empty() {
            self.out.dialogue_blocks += 1;
            self.stmt(Stmt::Say(named.name, spoken));
        }
    }
}

/// Whether a note asks for a panel: `[[panel]]`, or `[[panel: NAME]]`
/// with the panel's name.
fn panel_note(text: &str) -> Option<Option<String>> {
    let t = text.trim();
    let head = t.get(..5)?;
    if !head.eq_ignore_ascii_case("panel") {
        return None;
    }
    let rest = t[5..].trim();
    if rest.is_empty() {
        return Some(None);
    }
    let name = plain(rest.strip_prefix(':')?.trim());
    Some((!name.is_empty()).then_some(name))
}

/// A string of the storyboard language, quoted and escaped.
pub fn quoted(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push(' '),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A comment's text on one line.
fn comment_text(text: &str) -> String {
    text.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect::<String>()
        .trim()
        .to_string()
}

/// Seconds as the language writes them: `2.4s`.
fn seconds(s: f64) -> String {
    let tenths = (s * 10.0).round() as u64;
    if tenths.is_multiple_of(10) {
        format!("{}s", tenths / 10)
    } else {
        format!("{}.{}s", tenths / 10, tenths % 10)
    }
}

/// Prints the skeleton as storyboard text (not yet in the canonical
/// layout), headed by `intro` comment lines.
pub fn print(skeleton: &Skeleton, intro: &[String], timing: &Timing) -> String {
    let mut out = String::new();
    for line in intro {
        out.push_str(&format!("// {}\n", comment_text(line)));
    }
    if let Some(title) = &skeleton.title {
        out.push_str(&format!("title {}\n", quoted(title)));
    }
    for line in &skeleton.header {
        out.push_str(&format!("// {}\n", comment_text(line)));
    }
    out.push_str("fps 24\n");
    if !skeleton.cast.is_empty() {
        out.push_str("\ncast {\n");
        for (name, shown) in &skeleton.cast {
            out.push_str(&format!("  {name}: humanoid // {}\n", comment_text(shown)));
        }
        out.push_str("}\n");
    }
    let mut first_panel = true;
    for item in &skeleton.items {
        match item {
            Item::Comment(c) => out.push_str(&format!("\n// {}", comment_text(c))),
            Item::Panel(p) => {
                let duration = timing.panel(p.lines());
                out.push_str(&format!(
                    "\n\npanel {} {} {{\n",
                    quoted(&p.name),
                    seconds(duration)
                ));
                if p.establishing || first_panel {
                    out.push_str("  camera wide front\n");
                }
                first_panel = false;
                for stmt in &p.body {
                    match stmt {
                        Stmt::Direction(t) => out.push_str(&format!("  direction {}\n", quoted(t))),
                        Stmt::Say(n, t) => out.push_str(&format!("  say {n} {}\n", quoted(t))),
                        Stmt::Comment(c) => out.push_str(&format!("  // {}\n", comment_text(c))),
                    }
                }
                out.push('}');
            }
        }
    }
    out.push('\n');
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::import::fountain::parse;
    use crate::source::FileId;

    fn board(script: &str) -> Skeleton {
        skeleton(&parse(FileId(0), script).0)
    }

    #[test]
    fn headings_and_action_open_panels_and_dialogue_joins_them() {
        let s = board("INT. ROOM - DAY\n\nAna sits.\n\nANA\nHello.\n\nBEN\nHi.\n");
        let panels: Vec<&Panel> = s
            .items
            .iter()
            .filter_map(|i| match i {
                Item::Panel(p) => Some(p),
                _ => None,
            })
            .collect();
        assert_eq!(panels.len(), 2);
        assert_eq!(panels[0].name, "1 INT. ROOM - DAY");
        assert_eq!(panels[1].lines().collect::<Vec<_>>(), ["Hello.", "Hi."]);
        assert_eq!(s.cast.len(), 2);
        assert_eq!(s.dialogue_blocks, 2);
    }

    #[test]
    fn a_panel_note_forces_a_panel() {
        let s = board("ANA\nOne.\n\n[[panel: Close]]\n\nANA\nTwo.\n");
        let names: Vec<&str> = s
            .items
            .iter()
            .filter_map(|i| match i {
                Item::Panel(p) => Some(p.name.as_str()),
                _ => None,
            })
            .collect();
        assert_eq!(names, ["0.1", "Close"]);
    }

    #[test]
    fn strings_are_escaped() {
        assert_eq!(quoted("say \"hi\" \\ now"), "\"say \\\"hi\\\" \\\\ now\"");
        assert_eq!(seconds(2.0), "2s");
        assert_eq!(seconds(4.3), "4.3s");
    }
}
