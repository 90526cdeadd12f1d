//! A scanner for the number lists of SVG attributes (`d`, `points`,
//! `transform`, `viewBox`), with byte offsets for diagnostics.

use super::limits::MAX_NUMBER;

/// A problem at a byte range of the scanned text.
#[derive(Debug, Clone, PartialEq)]
pub struct Bad {
    pub start: usize,
    pub end: usize,
    pub message: String,
}

impl Bad {
    /// A problem at `start..end` of the scanned text.
    pub fn new(start: usize, end: usize, message: impl Into<String>) -> Bad {
        Bad {
            start,
            end: end.max(start + 1),
            message: message.into(),
        }
    }
}

/// A cursor over an attribute value.
pub struct Scanner<'a> {
    text: &'a str,
    pos: usize,
}

impl<'a> Scanner<'a> {
    /// A scanner at the start of `text`.
    pub fn new(text: &'a str) -> Scanner<'a> {
        Scanner { text, pos: 0 }
    }

    /// The byte offset of the cursor.
    pub fn pos(&self) -> usize {
        self.pos
    }

    /// The text from the cursor on.
    pub fn rest(&self) -> &'a str {
        &self.text[self.pos..]
    }

    /// Skips white space.
    pub fn skip_ws(&mut self) {
        while self
            .peek()
            .is_some_and(|b| matches!(b, b' ' | b'\t' | b'\n' | b'\r'))
        {
            self.pos += 1;
        }
    }

    /// Skips white space and at most one comma.
    pub fn skip_separator(&mut self) {
        self.skip_ws();
        if self.peek() == Some(b',') {
            self.pos += 1;
            self.skip_ws();
        }
    }

    /// Whether only white space is left.
    pub fn at_end(&mut self) -> bool {
        self.skip_ws();
        self.pos >= self.text.len()
    }

    /// The next byte, if any.
    pub fn peek(&self) -> Option<u8> {
        self.text.as_bytes().get(self.pos).copied()
    }

    /// Moves past one byte (the caller has peeked an ASCII byte).
    pub fn bump(&mut self) {
        self.pos += 1;
    }

    /// Whether a number starts at the cursor (after white space).
    pub fn number_ahead(&mut self) -> bool {
        self.skip_ws();
        self.peek()
            .is_some_and(|b| b.is_ascii_digit() || matches!(b, b'-' | b'+' | b'.'))
    }

    /// Reads a number: `[+-]digits[.digits][e[+-]digits]`, finite and at
    /// most [`MAX_NUMBER`] in size.
    pub fn number(&mut self) -> Result<f64, Bad> {
        self.skip_ws();
        let b = self.text.as_bytes();
        let start = self.pos;
        let mut i = start;
        if matches!(b.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        let int_start = i;
        while b.get(i).is_some_and(u8::is_ascii_digit) {
            i += 1;
        }
        let mut digits = i > int_start;
        if b.get(i) == Some(&b'.') {
            let frac_start = i + 1;
            let mut j = frac_start;
            while b.get(j).is_some_and(u8::is_ascii_digit) {
                j += 1;
            }
            if j > frac_start || digits {
                digits |= j > frac_start;
                i = j;
            }
        }
        if !digits {
            return Err(self.expected_number(start));
        }
        // An exponent only if digits follow, so `2em` is not half a number.
        if matches!(b.get(i), Some(b'e' | b'E')) {
            let mut j = i + 1;
            if matches!(b.get(j), Some(b'+' | b'-')) {
                j += 1;
            }
            let exp_start = j;
            while b.get(j).is_some_and(u8::is_ascii_digit) {
                j += 1;
            }
            if j > exp_start {
                i = j;
            }
        }
        self.pos = i;
        let v: f64 = self.text[start..i]
            .parse()
            .map_err(|_| self.expected_number(start))?;
        if !v.is_finite() || v.abs() > MAX_NUMBER {
            return Err(Bad::new(
                start,
                i,
                format!("number too large (the limit is ±{MAX_NUMBER:e})"),
            ));
        }
        Ok(v)
    }

    /// Reads a number preceded by an optional separator.
    pub fn next_number(&mut self) -> Result<f64, Bad> {
        self.skip_separator();
        self.number()
    }

    /// Reads an arc flag, `0` or `1`, which needs no separator after it.
    pub fn flag(&mut self) -> Result<bool, Bad> {
        self.skip_separator();
        match self.peek() {
            Some(b'0') => {
                self.pos += 1;
                Ok(false)
            }
            Some(b'1') => {
                self.pos += 1;
                Ok(true)
            }
            _ => Err(Bad::new(
                self.pos,
                self.char_end(),
                "expected an arc flag, `0` or `1`",
            )),
        }
    }

    /// The end of the character at the cursor, for a one-character span.
    pub fn char_end(&self) -> usize {
        self.rest()
            .chars()
            .next()
            .map_or(self.pos, |c| self.pos + c.len_utf8())
    }

    fn expected_number(&self, start: usize) -> Bad {
        let message = match self.rest().chars().next() {
            Some(c) => format!("expected a number, found `{c}`"),
            None => "expected a number, found the end".to_string(),
        };
        Bad::new(start, self.char_end(), message)
    }
}

/// Reads a whole list of numbers (as in `points` or `viewBox`).
pub fn numbers(text: &str) -> Result<Vec<f64>, Bad> {
    let mut s = Scanner::new(text);
    let mut out = Vec::new();
    while !s.at_end() {
        if !out.is_empty() {
            s.skip_separator();
        }
        out.push(s.number()?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_svg_number_syntax() {
        assert_eq!(
            numbers("1,2 -3.5e1 .5.5 +4").unwrap(),
            [1.0, 2.0, -35.0, 0.5, 0.5, 4.0]
        );
        assert_eq!(numbers("1-2").unwrap(), [1.0, -2.0]);
        assert!(numbers("1 x").is_err());
        assert!(numbers("1e999").is_err());
        assert_eq!(numbers("").unwrap(), Vec::<f64>::new());
    }
}
