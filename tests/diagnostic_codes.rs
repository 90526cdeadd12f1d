//! Every diagnostic code is defined once, in `src/codes.rs`: each code used
//! in `src/` is in the table, each code in the table is used, and `ekonte
//! explain CODE` prints its entry.

use ekonte::codes::{lookup, CODES};
use std::collections::BTreeSet;
use std::path::Path;

/// The `"E0123"` / `"W0123"` literals of every `.rs` file under `dir`.
fn codes_in(dir: &Path, out: &mut BTreeSet<String>) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            codes_in(&path, out);
            continue;
        }
        if path.extension().is_none_or(|e| e != "rs") || path.ends_with("codes.rs") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let b = text.as_bytes();
        for i in 0..b.len().saturating_sub(6) {
            let lit = &b[i..i + 7];
            if lit[0] == b'"'
                && matches!(lit[1], b'E' | b'W')
                && lit[2..6].iter().all(u8::is_ascii_digit)
                && lit[6] == b'"'
            {
                out.insert(String::from_utf8_lossy(&lit[1..6]).into_owned());
            }
        }
    }
}

#[test]
fn every_code_used_in_src_is_in_the_table_and_every_entry_is_used() {
    let mut used = BTreeSet::new();
    codes_in(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
        &mut used,
    );
    assert!(used.len() > 100, "found only {} codes", used.len());
    let missing: Vec<&String> = used.iter().filter(|c| lookup(c).is_none()).collect();
    assert!(missing.is_empty(), "add to src/codes.rs: {missing:?}");
    let unused: Vec<&str> = CODES
        .iter()
        .map(|c| c.code)
        .filter(|c| !used.contains(*c))
        .collect();
    assert!(unused.is_empty(), "not used in src/: {unused:?}");
    for c in CODES {
        assert!(
            !c.title.is_empty() && !c.explanation.is_empty(),
            "{}",
            c.code
        );
        assert!(!c.explanation.contains('\n'), "{}: one line", c.code);
    }
}

#[test]
fn explain_prints_a_code_and_refuses_an_unknown_one() {
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_ekonte"))
            .args(args)
            .output()
            .unwrap()
    };
    let out = run(&["explain", "e0201"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("E0201: unknown character\n"), "{text}");
    assert!(text.contains("not in the cast"), "{text}");
    let out = run(&["explain", "E9999"]);
    assert_eq!(out.status.code(), Some(2));
    let out = run(&["explain"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.lines().count(), CODES.len());
}
