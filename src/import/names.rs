//! Character names of a screenplay made into ekonte names: `MRS. O'HARA`
//! becomes `mrs_o_hara`, `ÉLODIE` becomes `elodie`. A name of the language
//! is ASCII (a letter, then letters, digits, `_`, `.` or `-` before a
//! letter) and not a keyword; two characters never get the same name.

use std::collections::{BTreeMap, BTreeSet};

/// The names given so far: original (as the script writes it, upper-cased)
/// to ekonte name.
#[derive(Debug, Default)]
pub struct Names {
    given: BTreeMap<String, String>,
    taken: BTreeSet<String>,
}

/// What naming a character gave.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Named {
    /// The ekonte name.
    pub name: String,
    /// Whether this is the character's first cue.
    pub first: bool,
    /// Whether the script's name had no ASCII letter to keep, so the name is
    /// made up (`character_N`).
    pub made_up: bool,
}

impl Names {
    /// The ekonte name of the character the script calls `original` (a
    /// cue's name without extensions): the same for every cue that writes
    /// the name alike, whatever its case and spacing.
    pub fn name(&mut self, original: &str) -> Named {
        let key = original
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
            .to_uppercase();
        if let Some(name) = self.given.get(&key) {
            return Named {
                name: name.clone(),
                first: false,
                made_up: false,
            };
        }
        let base = sanitize(&key);
        let made_up = base.is_none();
        let base = base.unwrap_or_else(|| format!("character_{}", self.given.len() + 1));
        let mut name = base.clone();
        let mut n = 2;
        while self.taken.contains(&name) {
            name = format!("{base}_{n}");
            n += 1;
        }
        self.taken.insert(name.clone());
        self.given.insert(key, name.clone());
        Named {
            name,
            first: true,
            made_up,
        }
    }
}

/// An ekonte name for `original`, or `None` when nothing of it is ASCII.
pub fn sanitize(original: &str) -> Option<String> {
    let mut out = String::new();
    let mut gap = false;
    for c in original.chars() {
        let ascii = fold(c);
        match ascii {
            Some(s) => {
                if gap && !out.is_empty() {
                    out.push('_');
                }
                gap = false;
                out.push_str(&s.to_ascii_lowercase());
            }
            None => gap = true,
        }
    }
    // A name starts with a letter: words starting with a digit go to the
    // end (`2ND COP` → `cop_2nd`), and so do the digits of a name that is
    // one such word (`3PO` → `po_3`).
    out.find(|c: char| c.is_ascii_alphabetic())?;
    let (digits, words): (Vec<&str>, Vec<&str>) = out
        .split('_')
        .partition(|w| w.starts_with(|c: char| c.is_ascii_digit()));
    let mut name = if words.is_empty() {
        let word = digits[0];
        let at = word.find(|c: char| c.is_ascii_alphabetic())?;
        let mut rest: Vec<&str> = vec![&word[at..], &word[..at]];
        rest.extend(&digits[1..]);
        rest.join("_")
    } else if out.starts_with(|c: char| c.is_ascii_digit()) {
        let mut all = words.clone();
        all.extend(&digits);
        all.join("_")
    } else {
        out
    };
    if crate::check::KEYWORDS.contains(&name.as_str()) {
        name.push('_');
    }
    Some(name)
}

/// `c` as ASCII letters or digits: itself, or a Latin letter without its
/// accent (`É` → `E`, `ß` → `ss`); `None` for anything else, which
/// separates words.
fn fold(c: char) -> Option<String> {
    if c.is_ascii_alphanumeric() {
        return Some(c.to_string());
    }
    let s = match c.to_lowercase().next().unwrap_or(c) {
        'à' | 'á' | 'â' | 'ã' | 'ä' | 'å' | 'ā' | 'ă' | 'ą' => "a",
        'æ' => "ae",
        'ç' | 'ć' | 'č' => "c",
        'ď' | 'đ' | 'ð' => "d",
        'è' | 'é' | 'ê' | 'ë' | 'ē' | 'ė' | 'ę' | 'ě' => "e",
        'ğ' => "g",
        'ì' | 'í' | 'î' | 'ï' | 'ī' | 'į' | 'ı' => "i",
        'ł' | 'ľ' | 'ĺ' => "l",
        'ñ' | 'ń' | 'ň' => "n",
        'ò' | 'ó' | 'ô' | 'õ' | 'ö' | 'ø' | 'ō' | 'ő' => "o",
        'œ' => "oe",
        'ř' | 'ŕ' => "r",
        'ś' | 'š' | 'ş' | 'ș' => "s",
        'ß' => "ss",
        'ť' | 'ţ' | 'ț' => "t",
        'þ' => "th",
        'ù' | 'ú' | 'û' | 'ü' | 'ū' | 'ů' | 'ű' | 'ų' => "u",
        'ý' | 'ÿ' => "y",
        'ź' | 'ż' | 'ž' => "z",
        _ => return None,
    };
    Some(s.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_become_ascii_identifiers() {
        assert_eq!(sanitize("MRS. O'HARA").as_deref(), Some("mrs_o_hara"));
        assert_eq!(sanitize("ÉLODIE").as_deref(), Some("elodie"));
        assert_eq!(sanitize("2ND COP").as_deref(), Some("cop_2nd"));
        assert_eq!(sanitize("PANEL").as_deref(), Some("panel_"));
        assert_eq!(sanitize("李"), None);
        assert_eq!(sanitize("R2-D2").as_deref(), Some("r2_d2"));
        assert_eq!(sanitize("3PO").as_deref(), Some("po_3"));
    }

    #[test]
    fn each_character_gets_one_name() {
        let mut names = Names::default();
        assert_eq!(names.name("BOB").name, "bob");
        assert!(!names.name("Bob").first, "the same character");
        assert_eq!(
            names.name("BOB!").name,
            "bob_2",
            "another one, same letters"
        );
        let made = names.name("李");
        assert!(made.made_up && made.name.starts_with("character_"));
    }
}
