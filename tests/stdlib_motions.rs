//! The default motion library: the committed `stdlib/motions/*.bvh` are
//! exactly what `ekonte::motions` makes (set `UPDATE_MOTIONS=1` to rewrite
//! them), every clip imports as a library, and the authored motions keep
//! their feet on the floor without sliding.

use ekonte::mocap::library::{load_library, LibraryOptions};
use ekonte::motions::{library, write_library, FPS};
use ekonte::source::SourceMap;
use std::path::Path;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/stdlib/motions");

#[test]
fn committed_clips_are_what_the_generator_makes() {
    let humanoid = ekonte::stdlib::humanoid();
    if std::env::var_os("UPDATE_MOTIONS").is_some() {
        write_library(humanoid, Path::new(DIR)).unwrap();
    }
    for m in library(humanoid) {
        let path = Path::new(DIR).join(m.file_name());
        let committed = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{}: {e} (run with UPDATE_MOTIONS=1)", path.display()));
        let made = ekonte::mocap::bvh_write::write_bvh(&m.clip);
        assert!(
            committed == made,
            "{} differs from the generator (run with UPDATE_MOTIONS=1)",
            path.display()
        );
    }
}

#[test]
fn feet_stand_on_the_floor_and_do_not_slide() {
    let humanoid = ekonte::stdlib::humanoid();
    let mut report = Vec::new();
    for m in library(humanoid) {
        let clip = &m.clip;
        let toes: Vec<usize> = ["toe.l", "toe.r"]
            .iter()
            .map(|n| clip.skeleton.joint(n).unwrap())
            .collect();
        let mut lowest = f64::INFINITY;
        let mut skate = Vec::new();
        for f in 1..clip.frames() {
            let now = clip.global_pose(f);
            let before = clip.global_pose(f - 1);
            for &t in &toes {
                lowest = lowest.min(now.positions[t].y);
            }
            // The lower ball of the feet bears the weight when it is on the
            // floor (within 2 cm): it should not slide.
            let t = *toes
                .iter()
                .min_by(|a, b| now.positions[**a].y.total_cmp(&now.positions[**b].y))
                .unwrap();
            if now.positions[t].y < 0.02 && before.positions[t].y < 0.02 {
                let d = now.positions[t] - before.positions[t];
                skate.push(d.x.hypot(d.z) * FPS * 100.0);
            }
        }
        let mean = if skate.is_empty() {
            0.0
        } else {
            skate.iter().sum::<f64>() / skate.len() as f64
        };
        eprintln!(
            "{:40} lowest toe {:+.3} m, planted toe speed {:5.1} cm/s over {} samples",
            m.file_name(),
            lowest,
            mean,
            skate.len()
        );
        report.push((m.file_name(), lowest, mean, m.content));
    }
    for (name, lowest, mean, content) in report {
        assert!(
            lowest > -0.02,
            "{name}: a toe goes {lowest:.3} m below the floor"
        );
        if !matches!(content, "pirouette" | "turn") {
            assert!(mean < 10.0, "{name}: planted toes slide at {mean:.1} cm/s");
        }
    }
}

#[test]
fn the_library_loads_with_its_labels() {
    let mut sources = SourceMap::new();
    let lib = load_library(
        Path::new(DIR),
        ekonte::stdlib::humanoid(),
        &LibraryOptions::default(),
        &mut sources,
    )
    .unwrap_or_else(|d| panic!("{}", ekonte::diag::render(&sources, &d, false, 100)));
    assert_eq!(lib.clips.len(), library(ekonte::stdlib::humanoid()).len());
    for content in [
        "walk",
        "run",
        "idle",
        "turn",
        "wave",
        "bow",
        "jump",
        "sit",
        "stand",
        "reach",
        "conduct",
        "plie",
        "releve",
        "arabesque",
        "pirouette",
    ] {
        assert!(
            lib.with_content(content).next().is_some(),
            "no `{content}` clip"
        );
    }
}
