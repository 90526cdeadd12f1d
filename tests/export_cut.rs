//! `ekonte export --otio --edl` on every example: the timeline read back
//! has one clip per panel with the panel's name and frames, the dialogue as
//! markers, and the EDL's timecodes match. With `EKONTE_OTIO_PYTHON` (a
//! Python with the reference `opentimelineio` package; CI sets it and
//! `EKONTE_REQUIRE_OTIO`) the reference implementation reads the file too.

use ekonte::board::Board;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn examples() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "ekonte"))
        .collect();
    out.sort();
    assert!(out.len() >= 3, "examples found: {out:?}");
    out
}

fn board(path: &Path) -> Board {
    let checked = ekonte::check::check_file(path);
    match checked.result {
        Ok(w) => w.value,
        Err(d) => panic!("{} does not check: {d:?}", path.display()),
    }
}

/// Exports `example` into `dir`, returning the OTIO and EDL paths.
fn export(example: &Path, dir: &Path) -> (PathBuf, PathBuf) {
    let stem = example.file_stem().unwrap().to_string_lossy().into_owned();
    let otio = dir.join(format!("{stem}.otio"));
    let edl = dir.join(format!("{stem}.edl"));
    let status = Command::new(env!("CARGO_BIN_EXE_ekonte"))
        .arg("export")
        .arg(example)
        .arg("--otio")
        .arg(&otio)
        .arg("--edl")
        .arg(&edl)
        .status()
        .unwrap();
    assert!(status.success(), "export of {} failed", example.display());
    (otio, edl)
}

fn name(board: &Board, i: usize) -> String {
    board.panels[i]
        .name
        .clone()
        .unwrap_or_else(|| format!("Panel {}", i + 1))
}

#[test]
fn every_example_exports_one_clip_per_panel_with_matching_edl_timecodes() {
    let dir = tempfile::tempdir().unwrap();
    for example in examples() {
        let board = board(&example);
        let (otio, edl) = export(&example, dir.path());
        let timeline: Value =
            serde_json::from_str(&std::fs::read_to_string(&otio).unwrap()).unwrap();
        assert_eq!(timeline["OTIO_SCHEMA"], "Timeline.1");
        let track = &timeline["tracks"]["children"][0]["children"];
        let clips: Vec<&Value> = track
            .as_array()
            .unwrap()
            .iter()
            .filter(|c| c["OTIO_SCHEMA"] == "Clip.2")
            .collect();
        assert_eq!(clips.len(), board.panels.len(), "{}", example.display());
        // Clips and gaps laid end to end give every panel's start.
        let mut at = 0.0;
        let mut k = 0;
        for item in track.as_array().unwrap() {
            let d = item["source_range"]["duration"]["value"].as_f64().unwrap();
            if item["OTIO_SCHEMA"] == "Clip.2" {
                let p = &board.panels[k];
                assert_eq!(item["name"], name(&board, k).as_str());
                assert_eq!(at, p.start_frame as f64, "{} panel {k}", example.display());
                assert_eq!(d, (p.end_frame - p.start_frame) as f64);
                assert_eq!(
                    item["source_range"]["start_time"]["rate"],
                    f64::from(board.fps)
                );
                assert_eq!(
                    item["metadata"]["ekonte"]["id"],
                    format!("panel-{}", k + 1).as_str()
                );
                let markers = item["markers"].as_array().unwrap();
                assert_eq!(markers.len(), p.dialogue.len());
                for (m, line) in markers.iter().zip(&p.dialogue) {
                    assert_eq!(m["comment"], line.text.as_str());
                    assert_eq!(m["name"], board.cast[line.speaker].name.as_str());
                }
                assert_eq!(
                    item["metadata"]["ekonte"]["directions"]
                        .as_array()
                        .unwrap()
                        .len(),
                    p.directions.len()
                );
                k += 1;
            }
            at += d;
        }
        // The EDL: one event per panel, source and record at its frames.
        let text = std::fs::read_to_string(&edl).unwrap();
        let events: Vec<&str> = text
            .lines()
            .filter(|l| l.starts_with(|c: char| c.is_ascii_digit()))
            .collect();
        assert_eq!(events.len(), board.panels.len());
        for (i, e) in events.iter().enumerate() {
            let p = &board.panels[i];
            let tc: Vec<&str> = e.split_whitespace().skip(4).collect();
            let start = ekonte::export::edl::timecode(p.start_frame, u64::from(board.fps));
            let end = ekonte::export::edl::timecode(p.end_frame, u64::from(board.fps));
            assert_eq!(
                tc,
                [start.as_str(), end.as_str(), start.as_str(), end.as_str()],
                "{e}"
            );
        }
        assert!(text.contains(&format!("* FROM CLIP NAME: {}", name(&board, 0))));
        // Exporting again gives the same bytes.
        let again = tempfile::tempdir().unwrap();
        let (otio2, _) = export(&example, again.path());
        assert_eq!(
            std::fs::read(&otio).unwrap(),
            std::fs::read(&otio2).unwrap()
        );
    }
}

const READ_BACK: &str = r#"
import json, sys
import opentimelineio as otio
t = otio.adapters.read_from_file(sys.argv[1])
out = []
for clip in t.find_clips():
    r = clip.range_in_parent()
    out.append({
        "name": clip.name,
        "start": r.start_time.to_frames(),
        "duration": r.duration.to_frames(),
        "rate": r.duration.rate,
        "markers": [m.comment for m in clip.markers],
    })
print(json.dumps({"clips": out, "duration": t.duration().to_frames()}))
"#;

#[test]
fn the_reference_opentimelineio_reads_every_export() {
    let Some(python) = std::env::var_os("EKONTE_OTIO_PYTHON") else {
        assert!(
            std::env::var_os("EKONTE_REQUIRE_OTIO").is_none(),
            "EKONTE_REQUIRE_OTIO is set but EKONTE_OTIO_PYTHON (a Python with opentimelineio) is not"
        );
        eprintln!("skipped: set EKONTE_OTIO_PYTHON to a Python with opentimelineio (.ci/run does)");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    for example in examples() {
        let board = board(&example);
        let (otio, _) = export(&example, dir.path());
        let out = Command::new(&python)
            .arg("-c")
            .arg(READ_BACK)
            .arg(&otio)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let read: Value = serde_json::from_slice(&out.stdout).unwrap();
        let clips = read["clips"].as_array().unwrap();
        assert_eq!(clips.len(), board.panels.len(), "{}", example.display());
        for (k, (c, p)) in clips.iter().zip(&board.panels).enumerate() {
            assert_eq!(c["name"], name(&board, k).as_str());
            assert_eq!(c["start"], p.start_frame);
            assert_eq!(c["duration"], p.end_frame - p.start_frame);
            assert_eq!(c["rate"], f64::from(board.fps));
            let texts: Vec<&str> = p.dialogue.iter().map(|l| l.text.as_str()).collect();
            assert_eq!(c["markers"], serde_json::json!(texts));
        }
        assert_eq!(
            read["duration"],
            board.panels.iter().map(|p| p.end_frame).max().unwrap()
        );
    }
}
