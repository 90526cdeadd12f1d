//! Shared helpers of the mocap tests: the data folder and a stand-in humanoid.
#![allow(dead_code)]

use ekonte::skeleton::Skeleton;
use std::path::{Path, PathBuf};

#[path = "../shared_data/mod.rs"]
pub mod shared_data;

/// The shared mocap folder, or `None` (with a message) when it is absent;
/// a panic instead with `EKONTE_REQUIRE_MOCAP=1`.
pub fn data_dir() -> Option<PathBuf> {
    shared_data::mocap("")
}

/// The stdlib humanoid.
pub fn humanoid() -> &'static Skeleton {
    ekonte::stdlib::humanoid()
}

use ekonte::mocap::{apply_quirks, normalise, read_bvh, Clip, NormaliseOptions};
use ekonte::source::SourceMap;
use nalgebra::Vector3;

/// Reads a clip, folds quirks and normalises it to metres, Y up and `fps`.
pub fn load(path: &Path, fps: f64) -> Clip {
    let mut map = SourceMap::new();
    let (_, mut clip) =
        read_bvh(path, &mut map).unwrap_or_else(|d| panic!("{}: {d:?}", path.display()));
    apply_quirks(&mut clip);
    let options = NormaliseOptions {
        fps: Some(fps),
        ..NormaliseOptions::default()
    };
    normalise(&clip, &options).expect("normalises").0
}

/// World positions of named joints over all frames of a clip.
pub fn track(clip: &Clip, name: &str) -> Vec<Vector3<f64>> {
    let j = clip
        .skeleton
        .joint(name)
        .unwrap_or_else(|| panic!("no joint {name}"));
    (0..clip.frames())
        .map(|f| clip.global_pose(f).positions[j])
        .collect()
}

/// Gait measures of a walking clip.
#[derive(Debug, Clone, Copy)]
pub struct Gait {
    /// 5th to 95th percentile range of the thigh's forward angle from the
    /// vertical while walking, in degrees, averaged over both legs.
    pub thigh_swing_deg: f64,
    /// Median step length (half the distance between successive plants of
    /// one foot, during steady walking) divided by the leg length.
    pub step_per_leg: f64,
    /// Number of steady strides measured.
    pub strides: usize,
}

fn percentile(mut v: Vec<f64>, p: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * p).round() as usize]
}

fn horizontal(v: Vector3<f64>) -> f64 {
    (v.x * v.x + v.z * v.z).sqrt()
}

/// Measures the gait of `clip`, whose joint names are the humanoid's.
pub fn gait(clip: &Clip) -> Gait {
    gait_named(clip, &|n: &str| n.to_string())
}

/// Measures the gait of `clip`, whose joint called `name(n)` plays humanoid joint `n`.
pub fn gait_named(clip: &Clip, name: &dyn Fn(&str) -> String) -> Gait {
    let track = |n: &str| track(clip, &name(n));
    let pelvis = track("pelvis");
    let dt = clip.frame_time;
    let last = pelvis.len() - 1;
    let speed: Vec<f64> = (0..=last)
        .map(|f| {
            let (a, b) = (f.saturating_sub(3), (f + 3).min(last));
            horizontal(pelvis[b] - pelvis[a]) / ((b - a).max(1) as f64 * dt)
        })
        .collect();
    let top = percentile(speed.clone(), 0.9);
    let walking: Vec<usize> = (0..=last).filter(|&f| speed[f] > 0.5 * top).collect();
    let mut swings = Vec::new();
    let mut steps = Vec::new();
    let leg_of = |s: &str| {
        let (hip, knee, ankle) = (
            track(&format!("thigh.{s}")),
            track(&format!("shin.{s}")),
            track(&format!("foot.{s}")),
        );
        (knee[0] - hip[0]).norm() + (ankle[0] - knee[0]).norm()
    };
    let leg = (leg_of("l") + leg_of("r")) / 2.0;
    for (s, o) in [("l", "r"), ("r", "l")] {
        let hip = track(&format!("thigh.{s}"));
        let other = track(&format!("thigh.{o}"));
        let knee = track(&format!("shin.{s}"));
        let ankle = track(&format!("foot.{s}"));
        let sign = if s == "l" { 1.0 } else { -1.0 };
        let angles: Vec<f64> = walking
            .iter()
            .map(|&f| {
                let forward = ((hip[f] - other[f]) * sign)
                    .cross(&Vector3::y())
                    .normalize();
                let d = knee[f] - hip[f];
                d.dot(&forward).atan2(-d.y).to_degrees()
            })
            .collect();
        swings.push(percentile(angles.clone(), 0.95) - percentile(angles, 0.05));
        // Swings: runs of at least three frames where the ankle moves faster
        // than the pelvis; the foot's travel over a swing is one stride.
        let ankle_speed = |f: usize| {
            horizontal(ankle[(f + 1).min(last)] - ankle[f.saturating_sub(1)]) / (2.0 * dt)
        };
        let mut start = None;
        for f in 0..=last + 1 {
            let swinging = f <= last && ankle_speed(f) > speed[f].max(0.2 * top);
            match (swinging, start) {
                (true, None) => start = Some(f),
                (false, Some(a)) => {
                    start = None;
                    let b = f - 1;
                    let mean_speed = speed[a..=b].iter().sum::<f64>() / (b - a + 1) as f64;
                    let step =
                        horizontal(ankle[(b + 1).min(last)] - ankle[a.saturating_sub(1)]) / 2.0;
                    // Shuffles on the spot (under a tenth of the leg) are not steps.
                    if b - a >= 2 && mean_speed >= 0.5 * top && step > 0.1 * leg {
                        steps.push(step);
                    }
                }
                _ => {}
            }
        }
    }
    Gait {
        thigh_swing_deg: (swings[0] + swings[1]) / 2.0,
        step_per_leg: percentile(steps.clone(), 0.5) / leg,
        strides: steps.len(),
    }
}
