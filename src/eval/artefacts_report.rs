//! The artefacts of a built storyboard summed up: one row per storyboard
//! (the worst of its characters and panels) and the verbs that do not read.

use super::artefacts::{LibraryReference, PanelArtefacts};
use super::artefacts_motion::quantile;
use serde::Serialize;
use std::fmt::Write;

/// The artefacts of one storyboard, summed over its characters and panels.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The storyboard (a file or a suite case).
    pub name: String,
    /// Frames of knee or elbow hyperextension (per character, summed).
    pub hyperextension_frames: usize,
    /// The worst backward bend, degrees, with where and when.
    pub hyperextension_worst_deg: f64,
    pub hyperextension_at: Option<String>,
    /// Frames of other joints past their limits (per character, summed).
    pub limit_frames: usize,
    /// Number of plants, their median and largest slide, cm.
    pub plants: usize,
    pub slide_median_cm: f64,
    pub slide_max_cm: f64,
    /// The library clips' own median plant slide, cm.
    pub library_slide_median_cm: f64,
    /// Number of frames with a pop, the worst one's travel over its
    /// threshold, and where and when.
    pub pops: usize,
    pub pop_worst_ratio: f64,
    pub pop_at: Option<String>,
    /// The largest drift of a waiting character in a panel, cm (none
    /// waited: `None`).
    pub drift_max_cm: Option<f64>,
    /// The deepest the body goes into the floor, cm, with where and when.
    pub penetration_max_cm: f64,
    pub penetration_at: Option<String>,
    /// Verbs visible by their rule, of all checked.
    pub verbs_visible: usize,
    pub verbs: usize,
    /// The verbs that are not visible: `character, panel: verb (rule: measured)`.
    pub unreadable: Vec<String>,
}

/// Sums up the artefacts of a storyboard called `name`.
pub fn summarise(name: &str, panels: &[PanelArtefacts], reference: &LibraryReference) -> Summary {
    let at = |p: &PanelArtefacts, time: Option<f64>, what: &str| {
        format!(
            "{} {what} in \"{}\" at {:.2} s",
            p.character,
            p.panel,
            time.unwrap_or(p.start)
        )
    };
    let mut s = Summary {
        name: name.to_string(),
        hyperextension_frames: 0,
        hyperextension_worst_deg: 0.0,
        hyperextension_at: None,
        limit_frames: 0,
        plants: 0,
        slide_median_cm: f64::NAN,
        slide_max_cm: 0.0,
        library_slide_median_cm: reference.plant_slide_median_cm,
        pops: 0,
        pop_worst_ratio: 0.0,
        pop_at: None,
        drift_max_cm: None,
        penetration_max_cm: 0.0,
        penetration_at: None,
        verbs_visible: 0,
        verbs: 0,
        unreadable: Vec::new(),
    };
    let mut slides = Vec::new();
    for p in panels {
        let h = &p.hyperextension;
        s.hyperextension_frames += h.frames;
        if h.frames > 0 && h.worst_deg > s.hyperextension_worst_deg {
            s.hyperextension_worst_deg = h.worst_deg;
            s.hyperextension_at = Some(at(p, h.time, h.joint.as_deref().unwrap_or("")));
        }
        s.limit_frames += p.limits.frames;
        slides.extend(p.plants.iter().map(|pl| pl.slide_cm));
        s.pops += p.pops.len();
        for pop in &p.pops {
            let ratio = pop.travel_cm / pop.threshold_cm;
            if ratio > s.pop_worst_ratio {
                s.pop_worst_ratio = ratio;
                s.pop_at = Some(at(
                    p,
                    Some(pop.time),
                    &format!("{} {:.1} cm/frame", pop.joint, pop.travel_cm),
                ));
            }
        }
        if let Some(d) = p.drift_cm {
            s.drift_max_cm = Some(s.drift_max_cm.map_or(d, |m: f64| m.max(d)));
        }
        if p.penetration_cm > s.penetration_max_cm {
            s.penetration_max_cm = p.penetration_cm;
            let joint = p.penetration_joint.as_deref().unwrap_or("body");
            s.penetration_at = Some(at(
                p,
                p.penetration_time,
                &format!("{joint} {:.1} cm deep", p.penetration_cm),
            ));
        }
        for v in &p.verbs {
            s.verbs += 1;
            if v.visible {
                s.verbs_visible += 1;
            } else {
                s.unreadable.push(format!(
                    "{}, \"{}\": {} ({}: {:.1})",
                    p.character, p.panel, v.verb, v.rule, v.measured
                ));
            }
        }
    }
    s.plants = slides.len();
    s.slide_median_cm = quantile(&slides, 0.5);
    s.slide_max_cm = slides.iter().copied().fold(0.0, f64::max);
    s
}

/// The summaries as a table, then the worst places and unreadable verbs.
pub fn table(summaries: &[Summary]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<28} {:>6} {:>7} {:>6} {:>6} {:>7} {:>7} {:>7} {:>5} {:>6} {:>6} {:>6} {:>6}",
        "storyboard",
        "hyper",
        "worst°",
        "limit",
        "plants",
        "slide~",
        "max",
        "lib~",
        "pops",
        "pop×",
        "drift",
        "floor",
        "verbs"
    );
    let cm = |v: f64| {
        if v.is_finite() {
            format!("{v:.1}")
        } else {
            "-".to_string()
        }
    };
    for s in summaries {
        let _ = writeln!(
            out,
            "{:<28} {:>6} {:>7.1} {:>6} {:>6} {:>7} {:>7} {:>7} {:>5} {:>6.2} {:>6} {:>6.1} {:>6}",
            truncate(&s.name, 28),
            s.hyperextension_frames,
            s.hyperextension_worst_deg,
            s.limit_frames,
            s.plants,
            cm(s.slide_median_cm),
            cm(s.slide_max_cm),
            cm(s.library_slide_median_cm),
            s.pops,
            s.pop_worst_ratio,
            s.drift_max_cm.map_or("-".to_string(), cm),
            s.penetration_max_cm,
            format!("{}/{}", s.verbs_visible, s.verbs)
        );
    }
    let _ = writeln!(
        out,
        "\nhyper: frames of knee/elbow hyperextension, worst° its angle; limit: frames past other limits by > 10°;\n\
         slide~/max/lib~: median and largest planted-toe slide per plant and the library clips' own median, cm;\n\
         pops: frames with a joint beyond the 99th percentile travel of the clips of the panel's verbs (at least all clips'), pop×: the worst travel over it;\n\
         drift: largest pelvis drift of a waiting character in a panel, cm; floor: deepest body vertex below y = 0, cm"
    );
    for s in summaries {
        let places = [
            ("hyperextension", &s.hyperextension_at),
            ("pop", &s.pop_at),
            ("floor", &s.penetration_at),
        ];
        for (what, place) in places {
            if let Some(place) = place {
                let _ = writeln!(out, "{}: worst {what}: {place}", s.name);
            }
        }
        for u in &s.unreadable {
            let _ = writeln!(out, "{}: not visible: {u}", s.name);
        }
    }
    out
}

fn truncate(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        let tail: String = s
            .chars()
            .rev()
            .take(n - 1)
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect();
        format!("…{tail}")
    }
}
