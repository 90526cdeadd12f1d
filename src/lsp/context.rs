//! Where the cursor is, read from the text before it (which is mid-edit and
//! rarely parses): the block around it and the words of its statement so
//! far.

/// The block the cursor is in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Block {
    /// The top level of the file.
    File,
    Cast,
    Panel,
    /// `NAME draws { … }`: strokes of this character.
    Draws(String),
    /// `style NAME { … }` or an inline style.
    Style,
    /// Any other block (a pose, a camera, a skeleton…).
    Other,
}

/// The cursor's place.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Context {
    pub block: Block,
    /// The complete words of the statement before the cursor.
    pub words: Vec<String>,
    /// The word being typed (up to the cursor).
    pub partial: String,
    /// The cursor stands inside a string or a comment.
    pub in_text: bool,
}

/// The context of byte `offset` of `text`.
pub fn at(text: &str, offset: usize) -> Context {
    let offset = floor(text, offset.min(text.len()));
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let before = &text[line_start..offset];
    let (code, in_text) = code_of(before);
    // The statement is what follows the last `;` or `{` on the line.
    let statement = code.rsplit([';', '{']).next().unwrap_or("");
    let mut words: Vec<String> = statement.split_whitespace().map(str::to_string).collect();
    let partial = if statement.ends_with(char::is_whitespace) || statement.is_empty() {
        String::new()
    } else {
        words.pop().unwrap_or_default()
    };
    let opened_here = code.matches('{').count() > code.matches('}').count();
    let block = if opened_here {
        header_block(code.rsplit_once('{').map_or("", |(h, _)| h))
    } else {
        enclosing(&text[..line_start])
    };
    Context {
        block,
        words,
        partial,
        in_text,
    }
}

/// The block that `text` (everything before the cursor's line) leaves open.
fn enclosing(text: &str) -> Block {
    let mut depth = 0i64;
    for line in text.lines().rev() {
        let (code, _) = code_of(line);
        for c in code.chars().rev() {
            match c {
                '}' => depth += 1,
                '{' if depth == 0 => {
                    let header = code.rsplit_once('{').map_or("", |(h, _)| h);
                    return header_block(header);
                }
                '{' => depth -= 1,
                _ => {}
            }
        }
    }
    Block::File
}

/// The kind of block a header line (the text before its `{`) opens.
fn header_block(header: &str) -> Block {
    let words: Vec<&str> = header.split_whitespace().collect();
    match words.as_slice() {
        ["cast", ..] => Block::Cast,
        ["panel", ..] => Block::Panel,
        [.., who, "draws"] => Block::Draws(who.to_string()),
        ["style", ..] => Block::Style,
        _ => Block::Other,
    }
}

/// The code of a line with its strings and comment blanked out, and whether
/// the line ends inside a string or a comment.
fn code_of(line: &str) -> (String, bool) {
    let mut out = String::with_capacity(line.len());
    let mut in_string = false;
    let mut escaped = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        if in_string {
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                in_string = false;
                out.push('"');
            }
            continue;
        }
        match c {
            '"' => {
                in_string = true;
                out.push('"');
            }
            '/' if chars.peek() == Some(&'/') => return (out, true),
            c => out.push(c),
        }
    }
    (out, in_string)
}

fn floor(s: &str, mut i: usize) -> usize {
    while i > 0 && !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx(text: &str) -> Context {
        at(text, text.find('|').expect("a cursor"))
    }

    #[test]
    fn reads_blocks_words_and_strings() {
        let c = ctx("cast {\n  aki: humanoid()\n}\npanel 2s {\n  aki wa|");
        assert_eq!(c.block, Block::Panel);
        assert_eq!(c.words, ["aki"]);
        assert_eq!(c.partial, "wa");
        let c = ctx("panel 2s {\n  aki draws {\n    arm.l (1, 2)\n    |");
        assert_eq!(c.block, Block::Draws("aki".into()));
        let c = ctx("panel 2s {\n  aki draws { spine (1,2) (3,4) }\n  |");
        assert_eq!(c.block, Block::Panel);
        let c = ctx("panel \"{\" 2s {\n  say aki \"走る |");
        assert!(c.in_text);
        let c = ctx("panel 2s { camera full }\n|");
        assert_eq!(c.block, Block::File);
        let c = ctx("panel 2s { camera |");
        assert_eq!(
            (c.block, c.words),
            (Block::Panel, vec!["camera".to_string()])
        );
    }
}
