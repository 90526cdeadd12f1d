//! `ekonte watch --serve`: the preview serves its generated resources and
//! nothing else, and `/events` announces every rebuild.

mod preview_common;

use preview_common::{project, storyboard, Served, BROKEN, PATIENCE};
use std::io::{BufRead, BufReader, Write};
use std::net::TcpStream;
use std::time::Instant;

#[test]
fn the_generated_resources_are_served() {
    let dir = project("resources");
    let served = Served::start(&dir);
    let (code, page) = served.get("/");
    assert_eq!(code, 200);
    assert!(page.contains("<canvas") && page.contains("/preview.js"));
    assert!(page.contains("<svg"), "the sheet is in the page");
    assert!(page.contains("Hello &lt;there&gt; &amp; welcome"));
    let (code, js) = served.get("/preview.js");
    assert_eq!(code, 200);
    assert!(js.contains("EventSource"));
    let (code, sheet) = served.get("/sheet.svg");
    assert_eq!(code, 200);
    assert!(sheet.starts_with("<svg"));
    let (code, json) = served.get("/animation.json");
    assert_eq!(code, 200);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["frames"], 60);
    let aki = &v["characters"][0];
    assert_eq!(aki["positions"].as_array().unwrap().len(), 60);
    let joints = aki["joints"].as_array().unwrap().len();
    assert_eq!(aki["positions"][0].as_array().unwrap().len(), 3 * joints);
    assert_eq!(aki["bones"].as_array().unwrap().len(), joints - 1);
    assert_eq!(v["panels"][1]["start_frame"], 30);
    assert_eq!(v["dialogue"][0]["text"], "Hello <there> & welcome");
}

#[test]
fn every_other_path_is_not_found() {
    let dir = project("paths");
    std::fs::write(dir.join("secret.txt"), "secret").unwrap();
    let served = Served::start(&dir);
    for target in [
        "/../etc/passwd",
        "/%2e%2e/",
        "/%2e%2e/%2e%2e/etc/passwd",
        "/%2E%2E%2Fetc%2Fpasswd",
        "//etc/passwd",
        "/animation.json/../x",
        "/animation.json/",
        "/animation.json?x=1",
        "/./animation.json",
        "/etc/passwd",
        "/secret.txt",
        "/scene.ekonte",
        "/out.glb",
        "/index.html",
        "/..",
        "/\\..\\secret.txt",
        "http://localhost/secret.txt",
        "*",
    ] {
        let (code, body) = served.get(target);
        assert_eq!(code, 404, "{target}");
        assert!(
            !body.contains("secret") && !body.contains("root:"),
            "{target}"
        );
    }
}

/// Reads server-sent events until one `update` with a data line other than
/// `seen`; returns its generation.
fn next_update(lines: &mut impl Iterator<Item = String>, seen: u64) -> u64 {
    let start = Instant::now();
    let mut event = String::new();
    for line in lines {
        assert!(start.elapsed() < PATIENCE, "no update after {seen}");
        if let Some(name) = line.strip_prefix("event: ") {
            event = name.to_string();
        } else if let Some(data) = line.strip_prefix("data: ") {
            let g: u64 = data.parse().unwrap();
            if event == "update" && g != seen {
                return g;
            }
        }
    }
    panic!("the event stream ended");
}

#[test]
fn events_announce_a_reload_after_each_edit_and_the_banner_after_a_broken_one() {
    let dir = project("events");
    let served = Served::start(&dir);
    let mut s = TcpStream::connect(served.addr).unwrap();
    s.set_read_timeout(Some(PATIENCE)).unwrap();
    write!(s, "GET /events HTTP/1.1\r\nHost: localhost\r\n\r\n").unwrap();
    let mut lines = BufReader::new(s).lines().map_while(Result::ok);
    assert_eq!(lines.next().as_deref(), Some("HTTP/1.1 200 OK"));
    let first = next_update(&mut lines, 0);
    assert_eq!(first, 1);

    std::fs::write(dir.join("scene.ekonte"), storyboard("v1")).unwrap();
    let second = next_update(&mut lines, first);
    assert!(second > first);
    let (_, page) = served.get("/");
    assert!(page.contains("<title>v1 — ekonte preview"), "{page}");
    assert!(!page.contains("id=\"banner\""));

    std::fs::write(dir.join("scene.ekonte"), BROKEN).unwrap();
    let third = next_update(&mut lines, second);
    assert!(third > second);
    let (_, page) = served.get("/");
    assert!(page.contains("id=\"banner\""), "{page}");
    assert!(page.contains("nobody"), "the diagnostic is shown: {page}");
    assert!(!page.contains('\u{1b}'));
    // The last good build is still served.
    let (code, json) = served.get("/animation.json");
    assert_eq!(code, 200);
    assert!(json.contains("\"title\":\"v1\""));
}
