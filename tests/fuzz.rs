//! Property tests: no input makes the front end panic, every error is a
//! diagnostic with a code and a span inside its file, and the formatter is
//! idempotent.
//!
//! Inputs are random sequences of grammar-ish tokens, and the example
//! storyboards with random bytes deleted, inserted, duplicated or swapped.
//! Sizes are small and the case count bounded, so each property runs in a
//! few seconds.

use ekonte::check::{self, Checked, Disk};
use ekonte::diag::Severity;
use ekonte::fmt::format_source;
use ekonte::source::FileId;
use proptest::prelude::*;
use std::path::Path;

/// Where the fuzzed storyboards pretend to live (a folder that does not
/// exist, so includes and sketches are not found rather than read).
const PATH: &str = "tests/fuzz-inputs/input.ekonte";

/// The storyboards mutated: the example, and one that touches every kind of
/// item so mutations reach every part of the grammar and the checker.
const SEEDS: [&str; 2] = [
    include_str!("../examples/walk.ekonte"),
    r#"// Every kind of item.
title "All of it"
fps 24
pose lunge {
  thigh.l (-40deg, 0deg, 0deg)
  shin.l (60deg, 0deg, 0deg)
}
style sway {
  use tired
  ic 2 gain 1.4; ic 3 offset -0.2
  ic 4 hermite {
    point 0% 0.1
    point 50% 0.8 tangent 10deg weight 1
    point 100% 0.1
  }
}
camera crane {
  eye (0m, 4m, 6m)
  target (0m, 1m, 0m)
  lens 24mm
}
shot knees frames 1.3m height 60%
angle dutch azimuth 20deg elevation 5deg
skeleton stick {
  joint root offset (0, 0.5, 0)
  joint top from root offset (0, 0.5, 0) limits x -30deg..30deg
  limb body: root top
}
retarget cmu {
  "LeftUpLeg" -> thigh.l
  Hips -> pelvis
}
cast {
  odette: humanoid(height: 1.62m, arms: 105%)
  rot: humanoid(height: 185cm)
}
panel "One" 2s {
  camera crane
  direction "She drifts in."
  odette at (-2m, 0m) facing toward rot
  odette draws {
    arm.l (210, 185) (185, 230) (170, 270)
    leg.r (210, 300) (225px, 380) (240, 455)
  }
  rot pose lunge
  say rot "Who goes there?\n"
  style odette sway
}
panel at 2s for 48 frames {
  camera medium-close-up high on odette
  odette walks to (1m, 0m)
  rot turns 90deg
  style rot { ic 1 speed 0.9 }
}
"#,
];

/// Tokens random storyboards are made of, besides the keywords
/// ([`ekonte::check::KEYWORDS`]).
const OTHER_TOKENS: &[&str] = &[
    "gain",
    "offset",
    "speed",
    "hermite",
    "point",
    "tangent",
    "weight",
    "frames",
    "height",
    "azimuth",
    "elevation",
    "joint",
    "from",
    "limits",
    "limb",
    "eye",
    "target",
    "lens",
    "fov",
    "orthographic",
    "x",
    "y",
    "mika",
    "odette",
    "humanoid",
    "arm.l",
    "leg.r",
    "spine",
    "full",
    "front",
    "three-quarter",
    "walks",
    "turns",
    "left",
    "stand",
    "tired",
    "0",
    "1",
    "-2",
    "1.65m",
    "2s",
    "30",
    "12 frames",
    "90deg",
    "50%",
    "1e999999",
    "1e9s",
    "0s",
    "-1s",
    "200px",
    "NaN",
    "inf",
    "{",
    "}",
    "(",
    ")",
    ",",
    ":",
    ";",
    "..",
    "->",
    "{}",
    "()",
    "\"",
    "\"text\"",
    "\"a.svg#mika\"",
    "\"x.ekonte\"",
    "\\",
    "//",
    "// note",
    "é",
    "\u{FFFD}",
    "\t",
    "\r",
    "\0",
    "\u{7}",
];

/// The keywords and the other tokens.
fn tokens() -> Vec<&'static str> {
    ekonte::check::KEYWORDS
        .iter()
        .chain(OTHER_TOKENS)
        .copied()
        .collect()
}

/// A random storyboard made of [`tokens`] and separators.
fn token_soup() -> impl Strategy<Value = String> {
    let piece = (
        prop::sample::select(tokens()),
        prop::sample::select(&[" ", " ", "\n", "", "\n  ", "\r\n"][..]),
    );
    prop::collection::vec(piece, 0..80).prop_map(|pieces| {
        pieces
            .into_iter()
            .flat_map(|(t, sep)| [t, sep])
            .collect::<String>()
    })
}

/// One edit of a byte string; positions are taken modulo its length.
#[derive(Debug, Clone)]
enum Mutation {
    Delete { at: usize, len: usize },
    Insert { at: usize, bytes: Vec<u8> },
    Duplicate { at: usize, len: usize },
    Swap { a: usize, b: usize, len: usize },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let special = prop::sample::select(&[b'{', b'}', b'"', b'(', b')', b'\n', b';', 0xff][..]);
    prop_oneof![
        (any::<usize>(), 1..40usize).prop_map(|(at, len)| Mutation::Delete { at, len }),
        (any::<usize>(), prop::collection::vec(any::<u8>(), 1..8))
            .prop_map(|(at, bytes)| Mutation::Insert { at, bytes }),
        (any::<usize>(), special).prop_map(|(at, b)| Mutation::Insert { at, bytes: vec![b] }),
        (any::<usize>(), 1..80usize).prop_map(|(at, len)| Mutation::Duplicate { at, len }),
        (any::<usize>(), any::<usize>(), 1..30usize).prop_map(|(a, b, len)| Mutation::Swap {
            a,
            b,
            len
        }),
    ]
}

impl Mutation {
    fn apply(&self, s: &mut Vec<u8>) {
        let n = s.len();
        let pos = |at: usize| if n == 0 { 0 } else { at % (n + 1) };
        match self {
            Mutation::Delete { at, len } => {
                let a = pos(*at);
                let b = (a + len).min(n);
                s.drain(a..b);
            }
            Mutation::Insert { at, bytes } => {
                let a = pos(*at);
                s.splice(a..a, bytes.iter().copied());
            }
            Mutation::Duplicate { at, len } => {
                let a = pos(*at);
                let b = (a + len).min(n);
                let copy = s[a..b].to_vec();
                s.splice(b..b, copy);
            }
            Mutation::Swap { a, b, len } => {
                let (mut a, mut b) = (pos(*a), pos(*b));
                if a > b {
                    std::mem::swap(&mut a, &mut b);
                }
                // Two non-overlapping ranges of equal length.
                let len = (*len).min(b - a).min(n - b);
                let first = s[a..a + len].to_vec();
                let second = s[b..b + len].to_vec();
                s[a..a + len].copy_from_slice(&second);
                s[b..b + len].copy_from_slice(&first);
            }
        }
    }
}

/// A quantity with a random (often wrong or extreme) value and unit.
fn quantity() -> impl Strategy<Value = String> {
    let number = prop_oneof![
        prop::sample::select(
            &["0", "1", "-1", "2", "30", "0.5", "1e308", "-1e308", "1e-308", "1e999", "3600"][..]
        )
        .prop_map(str::to_string),
        (-500.0..500.0f64).prop_map(|x| format!("{x:.2}")),
    ];
    let unit = prop::sample::select(
        &[
            "", "", "s", "ms", " frames", "m", "cm", "mm", "deg", "rad", "px", "%",
        ][..],
    );
    (number, unit).prop_map(|(n, u)| format!("{n}{u}"))
}

/// A point of 1 to 4 quantities.
fn point() -> impl Strategy<Value = String> {
    prop::collection::vec(quantity(), 1..5).prop_map(|q| format!("({})", q.join(", ")))
}

/// A name: one of the cast, a stdlib name, or a keyword.
fn name() -> impl Strategy<Value = &'static str> {
    prop::sample::select(
        &[
            "mika", "lea", "mika", "arm.l", "leg.r", "spine", "head", "full", "close-up", "front",
            "high", "stand", "bow", "tired", "proud", "left", "around", "camera", "style", "x",
        ][..],
    )
}

/// One panel statement built from the grammar's shapes with random parts.
fn statement() -> impl Strategy<Value = String> {
    let verb = prop::sample::select(
        &[
            "walks", "runs", "turns", "waves", "bows", "jumps", "sits", "flies",
        ][..],
    );
    prop_oneof![
        (name(), name()).prop_map(|(a, b)| format!("camera {a} {b}")),
        (name(), name(), name()).prop_map(|(a, b, c)| format!("camera {a} {b} on {c}")),
        (point(), point(), quantity()).prop_map(|(e, t, l)| format!(
            "camera {{\n    eye {e}\n    target {t}\n    lens {l}\n  }}"
        )),
        (name(), point()).prop_map(|(n, p)| format!("{n} at {p}")),
        (name(), point(), quantity()).prop_map(|(n, p, f)| format!("{n} at {p} facing {f}")),
        (name(), name()).prop_map(|(n, m)| format!("{n} at (0m, 0m) facing toward {m}")),
        (
            name(),
            prop::collection::vec((name(), prop::collection::vec(point(), 0..4)), 0..4)
        )
            .prop_map(|(n, strokes)| {
                let lines: Vec<String> = strokes
                    .into_iter()
                    .map(|(limb, pts)| format!("    {limb} {}", pts.join(" ")))
                    .collect();
                format!("{n} draws {{\n{}\n  }}", lines.join("\n"))
            }),
        (name(), name()).prop_map(|(n, p)| format!("{n} pose {p}")),
        (name(), name()).prop_map(|(n, st)| format!("style {n} {st}")),
        (name(), quantity(), quantity())
            .prop_map(|(n, ic, g)| format!("style {n} {{ ic {ic} gain {g} }}")),
        (name(), verb, prop::option::of(point())).prop_map(|(n, v, p)| format!(
            "{n} {v}{}",
            p.map_or(String::new(), |p| format!(" to {p}"))
        )),
        (name(), quantity()).prop_map(|(n, q)| format!("{n} turns {q}")),
        name().prop_map(|n| format!("say {n} \"Hello\"")),
        name().prop_map(|n| format!("{n} sketch \"missing.svg#{n}\"")),
    ]
}

/// A storyboard assembled from valid shapes with random parts, to reach the
/// checker (random bytes mostly stop at the prelexer).
fn structured() -> impl Strategy<Value = String> {
    let cast = prop::collection::vec((name(), prop::option::of(quantity())), 0..4);
    let panel = (
        prop::option::of(quantity()),
        prop::option::of(quantity()),
        prop::collection::vec(statement(), 0..6),
    );
    (
        prop::option::of(quantity()),
        cast,
        prop::collection::vec(panel, 0..5),
    )
        .prop_map(|(fps, cast, panels)| {
            let mut s = String::new();
            if let Some(f) = fps {
                s.push_str(&format!("fps {f}\n"));
            }
            s.push_str("cast {\n");
            for (n, h) in cast {
                let h = h.map_or(String::new(), |h| format!("(height: {h})"));
                s.push_str(&format!("  {n}: humanoid{h}\n"));
            }
            s.push_str("}\n");
            for (start, dur, stmts) in panels {
                s.push_str("panel \"p\"");
                if let Some(a) = start {
                    s.push_str(&format!(" at {a}"));
                }
                if let Some(d) = dur {
                    s.push_str(&format!(" {d}"));
                }
                s.push_str(" {\n");
                for st in stmts {
                    s.push_str(&format!("  {st}\n"));
                }
                s.push_str("}\n");
            }
            s
        })
}

/// An example storyboard with a few random edits, as bytes (possibly not UTF-8).
fn mutated_seed() -> impl Strategy<Value = Vec<u8>> {
    (
        prop::sample::select(&SEEDS[..]),
        prop::collection::vec(mutation(), 1..5),
    )
        .prop_map(|(seed, edits)| {
            let mut bytes = seed.as_bytes().to_vec();
            for e in &edits {
                e.apply(&mut bytes);
            }
            bytes
        })
}

/// The invariants of a check result, as a description of the first broken one.
fn check_invariants(checked: &Checked) -> Result<(), String> {
    let diags = checked.diagnostics();
    if let Err(errs) = &checked.result {
        if !errs.iter().any(|d| d.severity == Severity::Error) {
            return Err(format!("failed without an error: {errs:?}"));
        }
    }
    if let Ok(w) = &checked.result {
        if w.warnings.iter().any(|d| d.severity == Severity::Error) {
            return Err("succeeded with an error among the warnings".into());
        }
    }
    let files = checked.sources.files().count() as u32;
    for d in diags {
        let code = d.code.as_bytes();
        let well_formed = code.len() == 5
            && matches!(code[0], b'E' | b'W')
            && code[1..].iter().all(u8::is_ascii_digit);
        if !well_formed {
            return Err(format!("malformed code {:?} in {d:?}", d.code));
        }
        for l in &d.labels {
            if l.span.file.0 >= files {
                return Err(format!("label in an unknown file: {d:?}"));
            }
            let file = checked.sources.get(l.span.file);
            // The stdlib checks clean: a label in it points at the wrong file.
            if file.path.starts_with("<stdlib>") {
                return Err(format!("label in the stdlib: {d:?}"));
            }
            let text = &file.text;
            let (s, e) = (l.span.start as usize, l.span.end as usize);
            if s > e || e > text.len() || !text.is_char_boundary(s) || !text.is_char_boundary(e) {
                return Err(format!(
                    "span {s}..{e} outside its file of {} bytes: {d:?}",
                    text.len()
                ));
            }
        }
    }
    // Rendering must not panic either.
    let _ = ekonte::diag::render(&checked.sources, diags, false, 80);
    Ok(())
}

/// Formatting is idempotent: a formatted file formats to itself.
fn check_fmt(text: &str) -> Result<(), String> {
    let Ok(once) = format_source(FileId(0), text) else {
        return Ok(());
    };
    match format_source(FileId(0), &once) {
        Ok(twice) if twice == once => Ok(()),
        Ok(twice) => Err(format!(
            "not idempotent:\n--- once\n{once}\n--- twice\n{twice}"
        )),
        Err(d) => Err(format!(
            "formatted output does not parse:\n{once}\n{:?}",
            d.first()
        )),
    }
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        max_shrink_iters: 2048,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn token_soup_is_checked_without_panic(text in token_soup()) {
        let checked = check::check_text(Path::new(PATH), &text);
        prop_assert!(check_invariants(&checked).is_ok(), "{}", check_invariants(&checked).unwrap_err());
    }

    #[test]
    fn mutated_storyboards_are_checked_without_panic(bytes in mutated_seed()) {
        let checked = check::check_bytes(&Disk, Path::new(PATH), &bytes);
        prop_assert!(check_invariants(&checked).is_ok(), "{}", check_invariants(&checked).unwrap_err());
        let text = String::from_utf8_lossy(&bytes);
        let checked = check::check_text(Path::new(PATH), &text);
        prop_assert!(check_invariants(&checked).is_ok(), "{}", check_invariants(&checked).unwrap_err());
    }

    #[test]
    fn structured_storyboards_are_checked_without_panic(text in structured()) {
        let checked = check::check_text(Path::new(PATH), &text);
        prop_assert!(check_invariants(&checked).is_ok(), "{}", check_invariants(&checked).unwrap_err());
        let r = check_fmt(&text);
        prop_assert!(r.is_ok(), "{}", r.unwrap_err());
    }

    #[test]
    fn fmt_is_idempotent_on_token_soup(text in token_soup()) {
        let r = check_fmt(&text);
        prop_assert!(r.is_ok(), "{}", r.unwrap_err());
    }

    #[test]
    fn fmt_is_idempotent_on_mutated_storyboards(bytes in mutated_seed()) {
        let text = String::from_utf8_lossy(&bytes);
        let r = check_fmt(&text);
        prop_assert!(r.is_ok(), "{}", r.unwrap_err());
    }
}

/// The seeds themselves are valid and formatted storyboards' fixed points,
/// so the mutations start from the interesting case.
#[test]
fn seeds_check_clean() {
    for seed in SEEDS {
        let checked = check::check_text(Path::new(PATH), seed);
        assert!(
            checked.result.is_ok(),
            "seed does not check: {:?}",
            checked.diagnostics()
        );
        assert!(check_fmt(seed).is_ok());
    }
}

/// Inputs the properties once failed on, kept as plain tests.
#[test]
fn regressions() {
    // Read as the action `r` of a character `style`, formatted as
    // `style r to (1m, 0m)`, which then read as a style statement.
    check_fmt("panel 1s {\n  style r(1m, 0m)\n}\n").unwrap();
    check_fmt("panel 1s {\n  say r(1m, 0m)\n}\n").unwrap();
    // An empty drawing was labelled at the start of the first stdlib file.
    let text = "cast {\n  mika: humanoid(height: 1.65m)\n}\npanel 1s {\n  mika draws {}\n}\n";
    check_invariants(&check::check_text(Path::new(PATH), text)).unwrap();
    // A string ending in `\` at the end of the file: the span ran past it.
    check_invariants(&check::check_text(Path::new(PATH), "\" \\")).unwrap();
}
