//! The preview page: the banner with the diagnostics when the sources are
//! broken, the 3D player (drawn by [`SCRIPT`]) and the storyboard sheet.
//! Everything that comes from the storyboard is escaped.

use super::state::Snapshot;
use crate::sheet::svg::escape;

/// The page's script, compiled into the binary: no CDN, nothing fetched but
/// `/animation.json` and `/events`.
pub const SCRIPT: &str = include_str!("preview.js");

/// The page's style sheet, inlined into the page.
const STYLE: &str = include_str!("preview.css");

/// The HTML of `/` for the state `snap`.
pub fn page(snap: &Snapshot) -> String {
    let title = snap
        .build
        .as_ref()
        .map_or("ekonte preview", |b| b.title.as_str());
    let banner = match &snap.broken {
        Some(diagnostics) => format!(
            "<div id=\"banner\" role=\"alert\"><strong>The storyboard has errors{}.</strong><pre>{}</pre></div>\n",
            if snap.build.is_some() {
                "; showing the last good build"
            } else {
                ""
            },
            escape(diagnostics)
        ),
        None => String::new(),
    };
    let body = match &snap.build {
        Some(b) => format!(
            "<main id=\"player\">\n<canvas id=\"view\" width=\"960\" height=\"540\"></canvas>\n\
             <div id=\"hud\"></div>\n\
             <div id=\"subtitle\" aria-live=\"polite\"></div>\n\
             <div id=\"controls\"><button id=\"play\" type=\"button\">Pause</button>\
             <button id=\"orbit\" type=\"button\" aria-pressed=\"false\">Orbit</button>\
             <div id=\"timeline\"><input id=\"scrub\" type=\"range\" min=\"0\" max=\"0\" value=\"0\">\
             <div id=\"markers\"></div></div><span id=\"clock\">0.00 s</span></div>\n\
             <p class=\"hint\">Seen through the storyboard's camera; Orbit (or O, or a drag) to look around, wheel to zoom, space to play or pause.</p>\n</main>\n\
             <section id=\"sheet\">\n{}</section>\n",
            b.sheet
        ),
        None if snap.broken.is_none() => "<p id=\"waiting\">Compiling…</p>\n".into(),
        None => String::new(),
    };
    format!(
        "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{} — ekonte preview #{}</title>\n<style>\n{STYLE}</style>\n</head>\n\
         <body data-generation=\"{}\">\n<h1>{}</h1>\n{banner}{body}\
         <script src=\"/preview.js\"></script>\n</body>\n</html>\n",
        escape(title),
        snap.generation,
        snap.generation,
        escape(title)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preview::Build;
    use std::sync::Arc;

    #[test]
    fn the_banner_escapes_the_diagnostics_and_the_title_is_escaped() {
        let snap = Snapshot {
            generation: 3,
            build: Some(Arc::new(Build {
                title: "<i>x</i>".into(),
                sheet: "<svg></svg>".into(),
                animation: "{}".into(),
            })),
            broken: Some("error: `<script>` & more".into()),
        };
        let html = page(&snap);
        assert!(html.contains("`&lt;script&gt;` &amp; more"));
        assert!(!html.contains("<script>`"));
        assert!(html.contains("&lt;i&gt;x&lt;/i&gt; — ekonte preview #3"));
        assert!(html.contains("id=\"banner\""));
        assert!(!page(&Snapshot::default()).contains("id=\"banner\""));
    }
}
