//! JSON text in the layout of the shipped storyboard benchmark files
//! (`bench/storyboard-dev`): keys in insertion order, one-space indent,
//! objects always expanded, arrays of numbers or of number pairs written on
//! one line, floats written as Python's `repr` writes them (`7.0`, `0.5`,
//! `1e-05`). Used by the case generator so that its files read like the
//! shipped ones and are byte-deterministic.

/// A JSON value whose objects keep their key order.
#[derive(Debug, Clone, PartialEq)]
pub enum Json {
    /// `true` or `false`.
    Bool(bool),
    /// An integer, written without a decimal point.
    Int(i128),
    /// A float, written like Python's `repr`.
    Num(f64),
    /// A string.
    Str(String),
    /// An array.
    Arr(Vec<Json>),
    /// An object, keys in this order.
    Obj(Vec<(String, Json)>),
}

impl Json {
    /// A string value.
    pub fn str(s: impl Into<String>) -> Json {
        Json::Str(s.into())
    }

    /// An integer value from a count.
    pub fn int(n: usize) -> Json {
        Json::Int(n as i128)
    }

    /// A float rounded to `decimals` decimals.
    pub fn round(v: f64, decimals: usize) -> Json {
        Json::Num(round(v, decimals))
    }

    /// An array of floats, each rounded to `decimals` decimals.
    pub fn nums(vs: &[f64], decimals: usize) -> Json {
        Json::Arr(vs.iter().map(|&v| Json::round(v, decimals)).collect())
    }

    /// An array of counts.
    pub fn ints(vs: &[usize]) -> Json {
        Json::Arr(vs.iter().map(|&v| Json::int(v)).collect())
    }

    /// An array of strings.
    pub fn strs<S: AsRef<str>>(vs: &[S]) -> Json {
        Json::Arr(vs.iter().map(|s| Json::str(s.as_ref())).collect())
    }

    /// An object from `(key, value)` pairs, in that order.
    pub fn obj<K: Into<String>>(pairs: Vec<(K, Json)>) -> Json {
        Json::Obj(pairs.into_iter().map(|(k, v)| (k.into(), v)).collect())
    }

    fn is_inline(&self) -> bool {
        match self {
            Json::Obj(_) => false,
            Json::Arr(items) => items.iter().all(Json::is_inline),
            _ => true,
        }
    }
}

/// `v` correctly rounded to `decimals` decimals (as Python's `round`: on the
/// exact binary value, ties to even).
pub fn round(v: f64, decimals: usize) -> f64 {
    if !v.is_finite() {
        return v;
    }
    format!("{v:.decimals$}").parse().unwrap_or(v)
}

/// A float as Python's `repr` writes it.
pub fn float_text(v: f64) -> String {
    if !v.is_finite() {
        // JSON has no NaN or infinity; the generator never writes one.
        return "null".into();
    }
    let a = v.abs();
    if a != 0.0 && !(1e-4..1e16).contains(&a) {
        let s = format!("{v:e}");
        let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
        let (sign, digits) = match exp.strip_prefix('-') {
            Some(d) => ('-', d),
            None => ('+', exp),
        };
        return format!("{mantissa}e{sign}{digits:0>2}");
    }
    let s = format!("{v}");
    if s.contains('.') {
        s
    } else {
        format!("{s}.0")
    }
}

fn string_text(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into())
}

fn write(v: &Json, indent: usize, out: &mut String) {
    match v {
        Json::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        Json::Int(n) => out.push_str(&n.to_string()),
        Json::Num(x) => out.push_str(&float_text(*x)),
        Json::Str(s) => out.push_str(&string_text(s)),
        Json::Arr(items) if items.is_empty() => out.push_str("[]"),
        Json::Arr(items) if v.is_inline() => {
            out.push('[');
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                write(item, indent, out);
            }
            out.push(']');
        }
        Json::Arr(items) => {
            out.push('[');
            for (i, item) in items.iter().enumerate() {
                out.push_str(if i > 0 { ",\n" } else { "\n" });
                out.push_str(&" ".repeat(indent + 1));
                write(item, indent + 1, out);
            }
            out.push('\n');
            out.push_str(&" ".repeat(indent));
            out.push(']');
        }
        Json::Obj(pairs) if pairs.is_empty() => out.push_str("{}"),
        Json::Obj(pairs) => {
            out.push('{');
            for (i, (key, item)) in pairs.iter().enumerate() {
                out.push_str(if i > 0 { ",\n" } else { "\n" });
                out.push_str(&" ".repeat(indent + 1));
                out.push_str(&string_text(key));
                out.push_str(": ");
                write(item, indent + 1, out);
            }
            out.push('\n');
            out.push_str(&" ".repeat(indent));
            out.push('}');
        }
    }
}

/// The text of `v`, with a final newline.
pub fn to_text(v: &Json) -> String {
    let mut out = String::new();
    write(v, 0, &mut out);
    out.push('\n');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_read_like_python() {
        assert_eq!(float_text(7.0), "7.0");
        assert_eq!(float_text(0.5), "0.5");
        assert_eq!(float_text(-0.0), "-0.0");
        assert_eq!(float_text(1e-5), "1e-05");
        assert_eq!(float_text(0.033333), "0.033333");
        assert_eq!(round(1.87307, 4), 1.8731);
    }

    #[test]
    fn layout_matches_the_benchmark() {
        let v = Json::obj(vec![
            ("a", Json::ints(&[480, 360])),
            (
                "p",
                Json::Arr(vec![Json::nums(&[1.0, 2.5], 3), Json::nums(&[3.0, 4.0], 3)]),
            ),
            (
                "o",
                Json::Arr(vec![Json::obj(vec![("k", Json::Bool(true))])]),
            ),
        ]);
        assert_eq!(
            to_text(&v),
            "{\n \"a\": [480, 360],\n \"p\": [[1.0, 2.5], [3.0, 4.0]],\n \"o\": [\n  {\n   \"k\": true\n  }\n ]\n}\n"
        );
    }
}
