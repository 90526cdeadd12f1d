//! Hostile and broken SVG sketches through the checker: each is refused
//! quickly with a clear diagnostic whose spans lie in their files, and
//! nothing panics.

use ekonte::check::check_file;
use std::fs;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// The longest one check may take (the test profile is barely optimised).
const LIMIT: Duration = Duration::from_secs(5);

/// A scratch folder in the system's temporary folder, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("ekonte-sketch-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// Checks a storyboard whose panel sketches `mika` from `svg`; returns the
/// codes of the errors, after asserting the time limit and the spans.
fn refuse(name: &str, svg: impl AsRef<[u8]>) -> Vec<&'static str> {
    let dir = Scratch::new(name);
    fs::write(dir.0.join("figure.svg"), svg).unwrap();
    let board = dir.0.join("board.ekonte");
    fs::write(
        &board,
        "cast {\n  mika: humanoid(height: 1.65m)\n}\n\npanel 2s {\n  mika sketch \"figure.svg#mika\"\n}\n",
    )
    .unwrap();
    let start = Instant::now();
    let checked = check_file(&board);
    let took = start.elapsed();
    assert!(took < LIMIT, "{name}: took {took:?}");
    let diags = match &checked.result {
        Ok(_) => panic!("{name}: the sketch was accepted"),
        Err(d) => d,
    };
    for d in diags {
        assert!(!d.labels.is_empty(), "{name}: {} has no span", d.code);
        for l in &d.labels {
            let text = &checked.sources.get(l.span.file).text;
            assert!(
                l.span.end as usize <= text.len(),
                "{name}: {} span past its file",
                d.code
            );
        }
    }
    // Rendering must not fail either, nor print a huge line.
    let rendered = ekonte::diag::render(&checked.sources, diags, false, 80);
    assert!(
        rendered.len() < 20_000,
        "{name}: {} bytes rendered",
        rendered.len()
    );
    diags
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.code)
        .collect()
}

/// An SVG whose group `mika` holds `body`.
fn figure(body: &str) -> String {
    format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"400\" height=\"500\"><g id=\"mika\">{body}</g></svg>")
}

#[test]
fn billion_laughs() {
    let mut dtd =
        String::from("<?xml version=\"1.0\"?>\n<!DOCTYPE svg [\n  <!ENTITY lol \"lol\">\n");
    for i in 1..10 {
        let prev = if i == 1 {
            "lol".to_string()
        } else {
            format!("lol{}", i - 1)
        };
        dtd += &format!(
            "  <!ENTITY lol{i} \"{}\">\n",
            format!("&{prev};").repeat(10)
        );
    }
    dtd += "]>\n";
    let svg = format!(
        "{dtd}{}",
        figure("<text>&lol9;</text><polyline id=\"spine\" points=\"0,0 0,10\"/>")
    );
    assert_eq!(refuse("laughs", &svg), ["E0703"]);
    // Without the declarations, the references are simply unknown.
    let svg = figure("<text>&lol9;</text>");
    assert_eq!(refuse("laughs-undeclared", svg), ["E0702"]);
}

#[test]
fn fifty_megabytes_are_refused_by_size() {
    let mut svg = figure("<polyline id=\"spine\" points=\"").into_bytes();
    svg.truncate(svg.len() - "\"></g></svg>".len() + 1);
    while svg.len() < 50 << 20 {
        svg.extend_from_slice(b"1,1 2,2 3,3 4,4 5,5 6,6 7,7 8,8 ");
    }
    svg.extend_from_slice(b"\"/></g></svg>");
    assert_eq!(refuse("huge", &svg), ["E0701"]);
}

#[test]
fn a_million_path_commands() {
    let d = format!("M0 0{}", "h1".repeat(1_000_000));
    assert_eq!(
        refuse(
            "commands",
            figure(&format!("<path id=\"spine\" d=\"{d}\"/>"))
        ),
        ["E0704"]
    );
}

#[test]
fn too_many_nodes_points_and_levels() {
    assert_eq!(refuse("nodes", figure(&"<g/>".repeat(200_000))), ["E0704"]);
    let points: String = (0..5000).map(|i| format!("{i},{} ", i % 7)).collect();
    assert_eq!(
        refuse(
            "points",
            figure(&format!("<polyline id=\"spine\" points=\"{points}\"/>"))
        ),
        ["E0704"]
    );
    let deep = format!(
        "{}<polyline id=\"spine\" points=\"0,0 0,9\"/>{}",
        "<g>".repeat(10_000),
        "</g>".repeat(10_000)
    );
    assert_eq!(refuse("deep", figure(&deep)), ["E0704"]);
    let strokes: String = (0..100)
        .map(|i| format!("<line x1=\"{i}\" x2=\"{i}\" y2=\"9\"/>"))
        .collect();
    assert_eq!(refuse("strokes", figure(&strokes)), ["E0704"]);
}

#[test]
fn a_figure_with_all_points_equal() {
    let body = "<polyline id=\"spine\" points=\"200,200 200,200\"/><line id=\"arm.l\" x1=\"200\" y1=\"200\" x2=\"200\" y2=\"200\"/><path d=\"M200 200 C200 200 200 200 200 200\"/>";
    assert_eq!(refuse("point", figure(body)), ["E0710"]);
    // One dot among real strokes is reported on its own.
    let body = "<polyline id=\"spine\" points=\"200,300 200,200\"/><polyline id=\"head\" points=\"5,5 5,5\"/>";
    assert_eq!(refuse("dot", figure(body)), ["E0710"]);
}

#[test]
fn a_figure_a_million_times_larger_than_the_panel() {
    let body = "<g transform=\"scale(1000000)\"><polyline id=\"spine\" points=\"200,300 200,180\"/><polyline id=\"head\" points=\"200,180 200,150\"/></g>";
    assert_eq!(refuse("large", figure(body)), ["E0711", "E0711"]);
    let body = "<polyline id=\"spine\" points=\"2e12,300 200,180\"/>";
    assert_eq!(refuse("large-number", figure(body)), ["E0706"]);
}

#[test]
fn malformed_xml() {
    assert_eq!(
        refuse(
            "truncated",
            "<svg xmlns=\"http://www.w3.org/2000/svg\"><g id=\"mika\"><polyline points=\"1,2"
        ),
        ["E0702"]
    );
    assert_eq!(refuse("empty", ""), ["E0702"]);
    assert_eq!(refuse("binary", [0xff, 0xfe, 0x00, 0x3c, 0x80]), ["E0701"]);
    assert_eq!(
        refuse(
            "unknown-prefix",
            figure("<polyline inkscape:label=\"spine\" points=\"0,0 0,9\"/>")
        ),
        ["E0702"]
    );
}

#[test]
fn garbage_in_attributes() {
    let bad = [
        "<path id=\"spine\" d=\"M 0 0 L 10 10 @@@ ∞\"/>",
        "<path id=\"spine\" d=\"L 0 0\"/>",
        "<path id=\"spine\" d=\"M 0 0 A 5 5 0 2 0 9 9\"/>",
        "<polyline id=\"spine\" points=\"NaN,1 2,3\"/>",
        "<polyline id=\"spine\" points=\"0,0 0,9\" transform=\"rotate(1 2)\"/>",
        "<line id=\"spine\" x1=\"3em\" y2=\"9\"/>",
    ];
    for (i, body) in bad.iter().enumerate() {
        assert_eq!(
            refuse(&format!("garbage{i}"), figure(body)),
            ["E0706"],
            "{body}"
        );
    }
    let svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 0 10\"><g id=\"mika\"><line id=\"spine\" y2=\"9\"/></g></svg>";
    assert_eq!(refuse("viewbox", svg), ["E0706"]);
}

#[test]
fn nothing_to_read() {
    assert_eq!(refuse("no-strokes", figure("<circle r=\"5\"/>")), ["E0712"]);
    assert_eq!(
        refuse("no-group", "<svg xmlns=\"http://www.w3.org/2000/svg\"/>"),
        ["E0705"]
    );
}

#[test]
fn the_largest_figure_is_inferred_quickly() {
    // As many unlabelled strokes as allowed, each with nearly the most points.
    let strokes: String = (0..64)
        .map(|i| {
            let points: String = (0..4000)
                .map(|k| format!("{},{} ", i * 3 + k % 2, k / 10))
                .collect();
            format!("<polyline points=\"{points}\"/>")
        })
        .collect();
    assert_eq!(refuse("largest", figure(&strokes)), ["E0709"]);
}

#[test]
fn a_minified_sketch_is_reported_by_line_and_column() {
    // One line of 100,000 bytes: too long to show, and past miette's columns.
    let padding = "<g/>".repeat(25_000);
    let svg = figure(&format!(
        "{padding}<polyline id=\"arm.k\" points=\"0,0 9,9\"/>"
    ));
    let mut sources = ekonte::source::SourceMap::new();
    let file = sources.add("figure.svg", svg.clone());
    let diags = ekonte::sketch::read_figure(&ekonte::sketch::Request {
        file,
        text: &svg,
        group: Some("mika"),
        character: "mika",
        skeleton: ekonte::stdlib::humanoid(),
        reference: ekonte::source::Span::new(file, 0, 0),
    })
    .unwrap_err();
    let rendered = ekonte::diag::render(&sources, &diags, false, 80);
    let col = svg.find("arm.k").unwrap() + 1;
    assert!(
        rendered.contains(&format!("figure.svg:1:{col}: not a limb")),
        "{rendered}"
    );
    assert!(rendered.len() < 1000, "{rendered}");
}

#[test]
fn a_limb_twice_or_in_pieces() {
    let body =
        "<polyline id=\"spine\" points=\"0,0 0,9\"/><polyline id=\"spine-2\" points=\"5,0 5,9\"/>";
    assert_eq!(refuse("twice", figure(body)), ["E0708"]);
    let body = "<path id=\"spine\" d=\"M0 0 V9 M5 0 V9\"/>";
    assert_eq!(refuse("pieces", figure(body)), ["E0713"]);
}
