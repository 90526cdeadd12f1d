//! The in-betweening benchmark's baselines reproduce the DEV reference table
//! of `bench/README.md` within 3 %, on the full DEV split.

#[path = "shared_data/mod.rs"]
mod shared_data;

use ekonte::eval::inbetween::{dev_split, evaluate, read_clips, Method, Scores};
use ekonte::source::SourceMap;
use ekonte::synth::baseline::{inbetween, Baseline};
use std::path::Path;

fn bandai() -> Option<&'static Path> {
    static DIR: std::sync::OnceLock<Option<std::path::PathBuf>> = std::sync::OnceLock::new();
    DIR.get_or_init(|| shared_data::mocap("bandai-1"))
        .as_deref()
}

/// bench/README.md, "DEV reference": per method L2Q, L2P, MPJPE cm, NPSS and
/// foot skate at N = 5, 15, 30, 45.
const REFERENCE: &[(&str, [[f64; 4]; 5])] = &[
    (
        "interp",
        [
            [0.196, 0.572, 0.843, 0.905],
            [3.86, 12.33, 19.08, 22.86],
            [1.49, 4.83, 7.38, 8.04],
            [0.0022, 0.0397, 0.1846, 0.3184],
            [36.7, 61.3, 55.2, 54.5],
        ],
    ),
    (
        "spline",
        [
            [0.164, 0.571, 0.871, 0.930],
            [3.03, 12.95, 22.93, 30.61],
            [1.13, 4.87, 8.00, 9.23],
            [0.0021, 0.0397, 0.1855, 0.3169],
            [27.7, 63.9, 54.9, 53.8],
        ],
    ),
    (
        "zerov",
        [
            [0.487, 0.915, 1.037, 1.062],
            [38.7, 101.8, 193.7, 281.8],
            [7.92, 20.08, 37.46, 54.49],
            [0.0047, 0.0463, 0.1964, 0.3457],
            [f64::NAN; 4],
        ],
    ),
];

fn rows(s: &Scores) -> [&Vec<f64>; 5] {
    [&s.l2q, &s.l2p, &s.mpjpe_cm, &s.npss, &s.foot_skate]
}

/// Within 3 %, or within half a unit of the last printed digit for values
/// printed with few significant digits (NPSS at N = 5: 0.0022 ± 0.00005).
fn close(ours: f64, reference: f64) -> bool {
    let digits = if reference < 0.01 { 0.00006 } else { 0.0 };
    (ours - reference).abs() <= 0.03 * reference.abs() + digits
}

#[test]
fn baselines_reproduce_the_dev_reference() {
    let Some(dir) = bandai() else { return };
    let (train, test) = dev_split(dir).expect("split");
    assert_eq!(test.len(), 33);
    let mut sources = SourceMap::default();
    let train = read_clips(&train, &mut sources).expect("train clips");
    let test = read_clips(&test, &mut sources).expect("test clips");
    let frames: usize = test.iter().map(|c| c.clip.frames()).sum();
    assert_eq!(frames, 5996);
    let methods: Vec<(&str, Method<'_>)> = [
        ("interp", Baseline::Interp),
        ("spline", Baseline::Spline),
        ("zerov", Baseline::ZeroV),
    ]
    .into_iter()
    .map(|(n, b)| {
        (
            n,
            Box::new(move |c: &_, k: &[usize]| inbetween(c, k, b)) as Method<'_>,
        )
    })
    .collect();
    let report = evaluate(&train, &test, &[5, 15, 30, 45], &methods).expect("evaluate");
    assert_eq!(report.windows, vec![2917, 1040, 495, 307]);
    let names = ["L2Q", "L2P", "MPJPE", "NPSS", "foot skate"];
    for (method, reference) in REFERENCE {
        let ours = rows(&report.methods[*method]);
        for (m, name) in names.iter().enumerate() {
            for g in 0..4 {
                let r = reference[m][g];
                if r.is_nan() {
                    continue;
                }
                assert!(
                    close(ours[m][g], r),
                    "{method} {name} gap #{g}: {} vs reference {r}",
                    ours[m][g]
                );
            }
        }
    }
    for (g, r) in [9.1, 8.9, 8.8, 8.9].iter().enumerate() {
        assert!(
            close(report.foot_skate_gt[g], *r),
            "gt foot skate {:?}",
            report.foot_skate_gt
        );
    }
}

/// Training clips on the humanoid (the default library) against Bandai
/// Namco walks: both are retargeted onto the humanoid and scored there, in
/// centimetres although the clips are now in metres.
#[test]
fn a_humanoid_library_against_bandai_walks_is_scored_on_the_humanoid() {
    use ekonte::eval::inbetween_retarget::{onto_humanoid, same_skeleton};
    let Some(dir) = bandai() else {
        return;
    };
    let stdlib = Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib/motions");
    let pick = |d: &Path, prefix: &str| -> Vec<std::path::PathBuf> {
        let mut v: Vec<_> = std::fs::read_dir(d)
            .unwrap()
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.file_name().unwrap().to_string_lossy().contains(prefix))
            .collect();
        v.sort();
        v.truncate(3);
        v
    };
    let mut sources = SourceMap::default();
    let train = read_clips(&pick(&stdlib, "_walk_"), &mut sources).unwrap();
    let test = read_clips(&pick(dir, "dataset-1_walk_"), &mut sources).unwrap();
    assert!(!same_skeleton(&train[0], &test[0]));
    let (train, test) = (
        onto_humanoid(&train).unwrap(),
        onto_humanoid(&test).unwrap(),
    );
    assert!(same_skeleton(&train[0], &test[0]));
    assert!(test[0].clip.skeleton.joint("toe.l").is_some());
    let methods: Vec<(&str, Method<'_>)> = vec![(
        "interp",
        Box::new(|c: &ekonte::mocap::Clip, k: &[usize]| inbetween(c, k, Baseline::Interp)),
    )];
    let report = evaluate(&train, &test, &[15], &methods).unwrap();
    let s = &report.methods["interp"];
    // Bandai's own DEV numbers at N = 15: MPJPE 4.83 cm, foot skate 61.3
    // cm/s, ground truth a few cm/s; metres read as centimetres would give
    // a hundredth of that, and a 2 m contact height every frame in contact.
    assert!((2.0..15.0).contains(&s.mpjpe_cm[0]), "{s:?}");
    assert!((20.0..200.0).contains(&s.foot_skate[0]), "{s:?}");
    assert!(report.foot_skate_gt[0] < 20.0, "{:?}", report.foot_skate_gt);
}
