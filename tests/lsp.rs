//! `ekonte lsp` driven by real LSP JSON-RPC messages over its stdin and
//! stdout: every feature of the server, on a storyboard with Japanese text
//! and an emoji (UTF-16 columns differ from bytes and characters there).

mod lsp_common;

use lsp_common::{file_uri, Client};
use serde_json::{json, Value};

const CAST: &str = "cast {\n  aki: humanoid(height: 1.62m)\n  ren: humanoid(height: 1.80m)\n}\n\nstyle shy {\n  ic 1 gain 0.8\n}\n";

const MAIN: &str = r#"title "出会い"
fps 30
include "shared/cast.ekonte"

pose salute {
  upper_arm.r (0deg, 0deg, -80deg)
}

panel "二人😀" 2s {
  camera wide front
  say aki "こんにちは😀、元気?"
  aki at (-1m, 0m) facing right
  ren at (150cm, 0m) facing left
}

panel "Aki" 2.5s {
  camera medium three-quarter.r on aki
  aki sketch "panels/aki.svg#aki"
  ren pose salute
  style ren shy
}

panel "Ren" 1s {
  ren pose salute
  say ren "はい"
}
"#;

const SVG: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" width="640" height="640"><g id="aki"><polyline id="spine" points="320,400 322,260 325,220"/><polyline id="leg.l" points="320,400 305,500 300,600"/></g></svg>"#;

/// A folder with the storyboard, its include and its sketch.
fn fixture() -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("shared")).unwrap();
    std::fs::create_dir_all(dir.path().join("panels")).unwrap();
    std::fs::write(dir.path().join("shared/cast.ekonte"), CAST).unwrap();
    std::fs::write(dir.path().join("panels/aki.svg"), SVG).unwrap();
    std::fs::write(dir.path().join("main.ekonte"), MAIN).unwrap();
    let uri = file_uri(&dir.path().join("main.ekonte"));
    (dir, uri)
}

/// The LSP position (line, UTF-16 column) of the `nth` occurrence of
/// `needle` in `text`, plus `shift` UTF-16 units.
fn pos(text: &str, needle: &str, nth: usize, shift: usize) -> Value {
    let at = text
        .match_indices(needle)
        .nth(nth)
        .expect("needle present")
        .0;
    let line = text[..at].matches('\n').count();
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let col = text[start..at].encode_utf16().count() + shift;
    json!({ "line": line, "character": col })
}

fn doc_pos(uri: &str, position: Value) -> Value {
    json!({ "textDocument": { "uri": uri }, "position": position })
}

/// Opens `text` at `uri` and returns its first diagnostics.
fn open(client: &mut Client, uri: &str, text: &str) -> Vec<Value> {
    client.open(uri, text);
    let u = uri.to_string();
    let p = client.wait_for("textDocument/publishDiagnostics", |p| {
        p["uri"] == u.as_str()
    });
    p["diagnostics"].as_array().unwrap().clone()
}

fn labels(items: &Value) -> Vec<String> {
    items
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["label"].as_str().unwrap().to_string())
        .collect()
}

fn complete(client: &mut Client, uri: &str, position: Value) -> Vec<String> {
    labels(&client.request("textDocument/completion", doc_pos(uri, position)))
}

#[test]
fn a_clean_storyboard_has_no_diagnostics_and_an_outline_of_panels() {
    let (dir, uri) = fixture();
    let mut c = Client::start(dir.path());
    let diags = open(&mut c, &uri, MAIN);
    assert!(diags.is_empty(), "{diags:?}");
    let symbols = c.request(
        "textDocument/documentSymbol",
        json!({ "textDocument": { "uri": uri } }),
    );
    let names: Vec<&str> = symbols
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["1 二人😀", "2 Aki", "3 Ren"]);
    let second = &symbols[1];
    assert_eq!(second["detail"], "2.00s–4.50s");
    assert_eq!(
        second["range"]["start"],
        json!({ "line": 15, "character": 0 })
    );
    assert_eq!(second["range"]["end"]["line"], 20);
    // The selection is `panel "二人😀"`: 7 + 2 kana + 2 units for the emoji + 2 quotes.
    assert_eq!(
        symbols[0]["selectionRange"]["end"],
        json!({ "line": 8, "character": 12 })
    );
    c.shutdown();
}

#[test]
fn diagnostics_as_you_type_carry_codes_related_spans_and_quick_fixes() {
    let (dir, uri) = fixture();
    let mut c = Client::start(dir.path());
    open(&mut c, &uri, MAIN);
    // A misspelt character after Japanese text on the same line, and a
    // second `fps` (E0413, whose first `fps` is a related span).
    let text = MAIN
        .replace("  aki at (-1m", "  say aki \"走る\"; akii at (-1m")
        .replace("fps 30\n", "fps 30\nfps 24\n");
    c.change(&uri, 2, &text);
    let u = uri.clone();
    let p = c.wait_for("textDocument/publishDiagnostics", |p| {
        p["uri"] == u.as_str() && p["version"] == 2
    });
    let diags = p["diagnostics"].as_array().unwrap();
    let e0201 = diags
        .iter()
        .find(|d| d["code"] == "E0201")
        .unwrap_or_else(|| panic!("{diags:?}"));
    assert_eq!(e0201["severity"], 1);
    assert!(e0201["message"]
        .as_str()
        .unwrap()
        .contains("did you mean `aki`?"));
    let start = pos(&text, "akii", 0, 0);
    let end = pos(&text, "akii", 0, 4);
    assert_eq!(e0201["range"], json!({ "start": start, "end": end }));
    let e0413 = diags.iter().find(|d| d["code"] == "E0413").expect("E0413");
    let related = &e0413["relatedInformation"][0];
    assert_eq!(related["location"]["uri"], uri.as_str());
    assert_eq!(
        related["location"]["range"]["start"],
        json!({ "line": 1, "character": 4 })
    );
    assert_eq!(related["message"], "first set here");

    let actions = c.request(
        "textDocument/codeAction",
        json!({
            "textDocument": { "uri": uri },
            "range": e0201["range"],
            "context": { "diagnostics": [e0201] },
        }),
    );
    let fix = &actions[0];
    assert_eq!(fix["kind"], "quickfix");
    let edit = &fix["edit"]["changes"][uri.as_str()][0];
    assert_eq!(edit["newText"], "aki");
    assert_eq!(edit["range"], e0201["range"]);
    // A diagnostic without a suggestion has no fix.
    let none = c.request(
        "textDocument/codeAction",
        json!({
            "textDocument": { "uri": uri },
            "range": e0413["range"],
            "context": { "diagnostics": [e0413] },
        }),
    );
    assert_eq!(none, json!([]));
    c.shutdown();
}

#[test]
fn completion_offers_the_words_that_fit_where_the_cursor_is() {
    let (dir, uri) = fixture();
    let mut c = Client::start(dir.path());
    // Statements being typed, each on a line of its own in the last panel.
    let typing = [
        ("    \n", "characters and statements"),
        ("    aki \n", "verbs"),
        ("    aki pose \n", "poses"),
        ("    style ren \n", "styles"),
        ("    camera \n", "shots"),
        ("    camera full \n", "angles"),
        ("    ren walks to (1\n", "units"),
        ("    say \"こんにちは\" \n", "nothing in a string"),
        ("    aki draws {\n      \n", "limbs"),
    ];
    let mut text = MAIN.trim_end().trim_end_matches('}').to_string();
    for (line, _) in typing {
        text.push_str(line);
    }
    text.push_str("    }\n}\n");
    // Typed into a clean file: the unclosed `(` keeps the text from
    // parsing, and the names read before are offered.
    open(&mut c, &uri, MAIN);
    c.change(&uri, 2, &text);
    let cursor = |line: &str, nth: usize| {
        let trimmed = line.trim_end_matches('\n');
        pos(&text, trimmed, nth, trimmed.encode_utf16().count())
    };
    let at = |c: &mut Client, line: &str| complete(c, &uri, cursor(line, 0));

    let start = complete(
        &mut c,
        &uri,
        json!({ "line": pos(&text, "    \n", 0, 0)["line"], "character": 4 }),
    );
    for w in ["aki", "ren", "say", "camera", "direction"] {
        assert!(start.contains(&w.to_string()), "{w} in {start:?}");
    }
    let verbs = at(&mut c, "    aki \n");
    for w in ["walks", "turns", "bows", "pose", "draws", "sketch"] {
        assert!(verbs.contains(&w.to_string()), "{w} in {verbs:?}");
    }
    let poses = at(&mut c, "    aki pose \n");
    assert!(
        poses.contains(&"salute".to_string()),
        "the file's own pose: {poses:?}"
    );
    assert!(
        poses.contains(&"bow".to_string()),
        "a stdlib pose: {poses:?}"
    );
    let styles = at(&mut c, "    style ren \n");
    assert!(
        styles.contains(&"shy".to_string()) && styles.contains(&"tired".to_string()),
        "{styles:?}"
    );
    let shots = at(&mut c, "    camera \n");
    assert!(
        shots.contains(&"close-up".to_string()) && shots.contains(&"wide".to_string()),
        "{shots:?}"
    );
    let angles = at(&mut c, "    camera full \n");
    assert!(
        angles.contains(&"three-quarter".to_string()) && angles.contains(&"on".to_string()),
        "{angles:?}"
    );
    assert!(!angles.contains(&"wide".to_string()));
    for staged in ["two-shot", "over-the-shoulder", "reverse"] {
        assert!(
            angles.contains(&staged.to_string()),
            "{staged} in {angles:?}"
        );
    }
    assert!(shots.contains(&"two-shot".to_string()), "{shots:?}");
    let units = at(&mut c, "    ren walks to (1\n");
    assert_eq!(
        units,
        ["s", "ms", "frames", "m", "cm", "mm", "deg", "rad", "px", "%"]
    );
    let in_string = at(&mut c, "    say \"こんにちは\" \n");
    assert!(in_string.is_empty(), "{in_string:?}");
    let limb_line = pos(&text, "      \n", 0, 6);
    let limbs = complete(&mut c, &uri, limb_line);
    for w in ["spine", "arm.l", "leg.r", "whole-arm.l", "head"] {
        assert!(limbs.contains(&w.to_string()), "{w} in {limbs:?}");
    }
    assert!(!limbs.contains(&"walks".to_string()));
    // A unit half typed replaces only its letters.
    let half = text.replace("to (1\n", "to (1c\n");
    c.change(&uri, 3, &half);
    let items = c.request(
        "textDocument/completion",
        doc_pos(&uri, pos(&half, "(1c", 0, 3)),
    );
    let cm = items
        .as_array()
        .unwrap()
        .iter()
        .find(|i| i["label"] == "cm")
        .unwrap();
    assert_eq!(cm["textEdit"]["range"]["start"], pos(&half, "(1c", 0, 2));
    c.shutdown();
}

#[test]
fn hover_shows_si_units_definitions_and_panel_times() {
    let (dir, uri) = fixture();
    let mut c = Client::start(dir.path());
    open(&mut c, &uri, MAIN);
    let hover = |c: &mut Client, at: Value| -> String {
        let h = c.request("textDocument/hover", doc_pos(&uri, at));
        h["contents"]["value"].as_str().unwrap_or("").to_string()
    };
    let cm = hover(&mut c, pos(MAIN, "150cm", 0, 2));
    assert!(cm.contains("**1.5 m**"), "{cm}");
    let deg = hover(&mut c, pos(MAIN, "-80deg", 0, 3));
    assert!(deg.contains("-1.396263 rad"), "{deg}");
    let secs = hover(&mut c, pos(MAIN, "2.5s", 0, 1));
    assert!(secs.contains("2.5 s (75 frames at 30 fps)"), "{secs}");
    // The pose's definition, from the file, and a stdlib style's.
    let pose = hover(&mut c, pos(MAIN, "salute", 1, 2));
    assert!(pose.contains("upper_arm.r (0deg, 0deg, -80deg)"), "{pose}");
    let style = hover(&mut c, pos(MAIN, "shy", 0, 1));
    assert!(
        style.contains("ic 1 gain 0.8") && style.contains("cast.ekonte"),
        "{style}"
    );
    let shot = hover(&mut c, pos(MAIN, "wide front", 0, 1));
    assert!(shot.contains("shot wide frames 5m"), "{shot}");
    // A panel's place on the timeline, hovering its name after the emoji.
    let panel = hover(&mut c, pos(MAIN, "\"Ren\"", 0, 2));
    assert!(
        panel.contains("panel 3") && panel.contains("4.500 s – 5.500 s"),
        "{panel}"
    );
    let first = hover(&mut c, pos(MAIN, "二人😀", 0, 3));
    assert!(first.contains("0.000 s – 2.000 s"), "{first}");
    c.shutdown();
}

#[test]
fn definitions_and_references_cross_includes_and_sketches() {
    let (dir, uri) = fixture();
    let mut c = Client::start(dir.path());
    open(&mut c, &uri, MAIN);
    let cast_uri = file_uri(&dir.path().join("shared/cast.ekonte"));
    let definition =
        |c: &mut Client, at: Value| c.request("textDocument/definition", doc_pos(&uri, at));
    // A character, defined in the included cast.
    let aki = definition(&mut c, pos(MAIN, "aki \"こんにちは", 0, 1));
    assert_eq!(aki[0]["uri"], cast_uri.as_str());
    assert_eq!(
        aki[0]["range"]["start"],
        json!({ "line": 1, "character": 2 })
    );
    // A pose of this file, a style of the include.
    let salute = definition(&mut c, pos(MAIN, "salute", 2, 0));
    assert_eq!(salute[0]["uri"], uri.as_str());
    assert_eq!(
        salute[0]["range"]["start"],
        json!({ "line": 4, "character": 5 })
    );
    let shy = definition(&mut c, pos(MAIN, "shy", 0, 0));
    assert_eq!(shy[0]["uri"], cast_uri.as_str());
    // The include and the sketch lead to their files.
    let include = definition(&mut c, pos(MAIN, "shared/cast", 0, 2));
    assert_eq!(include[0]["uri"], cast_uri.as_str());
    let sketch = definition(&mut c, pos(MAIN, "panels/aki.svg", 0, 3));
    assert_eq!(
        sketch[0]["uri"],
        file_uri(&dir.path().join("panels/aki.svg")).as_str()
    );
    // A stdlib camera shot has no file on the disk: no location.
    assert_eq!(definition(&mut c, pos(MAIN, "wide", 0, 1)), json!([]));

    let refs = |c: &mut Client, at: Value, decl: bool| -> Vec<(String, u64)> {
        let mut params = doc_pos(&uri, at);
        params["context"] = json!({ "includeDeclaration": decl });
        let r = c.request("textDocument/references", params);
        r.as_array()
            .unwrap()
            .iter()
            .map(|l| {
                (
                    l["uri"].as_str().unwrap().to_string(),
                    l["range"]["start"]["line"].as_u64().unwrap(),
                )
            })
            .collect()
    };
    let ren = refs(&mut c, pos(MAIN, "ren at", 0, 0), true);
    let main = uri.to_string();
    assert_eq!(
        ren,
        [
            (cast_uri.clone(), 2),
            (main.clone(), 12),
            (main.clone(), 18),
            (main.clone(), 19),
            (main.clone(), 23),
            (main.clone(), 24)
        ]
    );
    let salutes = refs(&mut c, pos(MAIN, "salute", 0, 0), false);
    assert_eq!(salutes, [(main.clone(), 18), (main.clone(), 23)]);
    c.shutdown();
}

#[test]
fn formatting_rewrites_the_document_in_the_canonical_layout() {
    let (dir, uri) = fixture();
    let mut c = Client::start(dir.path());
    let messy = MAIN
        .replace("  camera wide front", "      camera   wide front")
        .replace("(-1m, 0m)", "(-1m,0m)");
    open(&mut c, &uri, &messy);
    let edits = c.request(
        "textDocument/formatting",
        json!({ "textDocument": { "uri": uri }, "options": { "tabSize": 2, "insertSpaces": true } }),
    );
    assert_eq!(edits[0]["newText"], MAIN);
    assert_eq!(
        edits[0]["range"]["start"],
        json!({ "line": 0, "character": 0 })
    );
    let lines = messy.lines().count();
    assert_eq!(
        edits[0]["range"]["end"],
        json!({ "line": lines, "character": 0 })
    );
    c.change(&uri, 2, MAIN);
    let none = c.request(
        "textDocument/formatting",
        json!({ "textDocument": { "uri": uri }, "options": { "tabSize": 2, "insertSpaces": true } }),
    );
    assert_eq!(none, json!([]));
    c.shutdown();
}

#[test]
fn lifting_warnings_arrive_after_a_save() {
    let (dir, uri) = fixture();
    let mut c = Client::start(dir.path());
    // An arm drawn far longer than aki's arm: W0402 from the lifting stage.
    let text = MAIN.replace(
        "  aki sketch \"panels/aki.svg#aki\"",
        "  aki draws {\n    spine (320, 400) (322, 260) (325, 220)\n    arm.l (100, 100) (90, 150) (80, 200)\n  }",
    );
    std::fs::write(dir.path().join("main.ekonte"), &text).unwrap();
    let diags = open(&mut c, &uri, &text);
    assert!(
        diags.iter().all(|d| d["code"] != "W0402"),
        "not before a save: {diags:?}"
    );
    c.notify(
        "textDocument/didSave",
        json!({ "textDocument": { "uri": uri } }),
    );
    let u = uri.clone();
    let p = c.wait_for("textDocument/publishDiagnostics", |p| {
        p["uri"] == u.as_str()
            && p["diagnostics"]
                .as_array()
                .is_some_and(|d| d.iter().any(|d| d["code"] == "W0402"))
    });
    let w = p["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["code"] == "W0402")
        .unwrap()
        .clone();
    assert_eq!(w["severity"], 2);
    assert_eq!(
        w["range"]["start"]["line"],
        pos(&text, "arm.l (100", 0, 0)["line"]
    );
    c.shutdown();
}

#[test]
fn requests_on_documents_not_open_answer_null() {
    let dir = tempfile::tempdir().unwrap();
    let mut c = Client::start(dir.path());
    let uri = file_uri(&dir.path().join("nowhere.ekonte"));
    let h = c.request(
        "textDocument/hover",
        doc_pos(&uri, json!({ "line": 0, "character": 0 })),
    );
    assert_eq!(h, Value::Null);
    c.shutdown();
}
