//! A framed panel's camera at every frame of the panel (issue 14): the shot
//! composed on the subjects' synthesised landmarks and kept as they move —
//! tracking alongside with the gait's bob and sway filtered out of the aim,
//! panning from where the panel starts, or locked on everywhere they go.

use super::fit::{
    bounds, compose, horizontal_range, landmarks, required_distance, vertical_range, Bound,
    Landmarks, Tightness, View,
};
use super::shots::{body_shot, BodyShot};
use super::smooth::{gaussian, local_linear, sliding_max};
use crate::animation::{Animation, CameraFrame};
use crate::board::{Board, Follow, Framing, Projection, StagePose};
use crate::skeleton::Skeleton;
use nalgebra::{Rotation3, Vector3};

/// The standard deviation of the aim's filter, seconds: the step's bob
/// (about 2 Hz) and the stride's sway (about 1 Hz) are taken out.
pub const AIM_SIGMA: f64 = 0.5;

/// A shot of a user's own definition (`shot NAME frames 1m height 60%`):
/// an extent around an aim height, framed edge to edge.
const EXTENT: BodyShot = BodyShot {
    name: "extent",
    framed: &[],
    arms: false,
    cut: None,
    cut_y: -1.0,
    headroom: 0.0,
    band: [-0.05, 0.05],
};

/// The shot `framing` names: a body-framed one, or its extent.
pub fn shot_of(framing: &Framing) -> &'static BodyShot {
    body_shot(&framing.shot).unwrap_or(&EXTENT)
}

/// The landmarks of `framing`'s subjects at frame `k` of `anim` (a
/// subject without a track is left out).
pub fn subject_landmarks(
    board: &Board,
    anim: &Animation,
    framing: &Framing,
    shot: &BodyShot,
    k: usize,
) -> Landmarks {
    let mut out = Landmarks::default();
    for &c in &framing.subjects {
        let (Some(track), Some(character)) = (
            anim.tracks.iter().find(|t| t.character == c),
            board.cast.get(c),
        ) else {
            continue;
        };
        if k >= track.root.len() {
            continue;
        }
        let positions = track.world_positions(&character.skeleton, character.height, k);
        out.extend(if shot.name == EXTENT.name {
            extent_landmarks(framing, track.root[k], character.height)
        } else {
            landmarks(shot, &character.skeleton, &positions)
        });
    }
    out
}

/// An extent shot's two points: above and below the aim height, over the
/// pelvis.
fn extent_landmarks(framing: &Framing, root: [f64; 3], height: f64) -> Landmarks {
    let [frames, aim] = framing.extent;
    let y = aim * height;
    Landmarks {
        framed: vec![
            Vector3::new(root[0], y + frames / 2.0, root[2]),
            Vector3::new(root[0], y - frames / 2.0, root[2]),
        ],
        cut: Vec::new(),
    }
}

/// The camera of panel `p` framed by `framing`, one per frame from the
/// panel's first frame to its last (none when the animation has no frames
/// there). A panning camera stands where a locked one would and turns to
/// look where a tracking one looks.
pub fn framed_track(
    board: &Board,
    anim: &Animation,
    p: usize,
    framing: &Framing,
) -> Vec<CameraFrame> {
    let panel = &board.panels[p];
    let frames: Vec<usize> =
        (panel.start_frame as usize..(panel.end_frame as usize).min(anim.frames)).collect();
    if frames.is_empty() {
        return Vec::new();
    }
    let shot = shot_of(framing);
    let view = View::of(framing.azimuth, framing.elevation, framing.fov_y);
    let marks: Vec<Landmarks> = frames
        .iter()
        .map(|&k| subject_landmarks(board, anim, framing, shot, k))
        .collect();
    let projection = Projection::Perspective {
        fov_y: framing.fov_y,
    };
    let frame = |eye: Vector3<f64>, target: Vector3<f64>| CameraFrame {
        panel: p,
        eye: eye.into(),
        target: target.into(),
        projection,
    };
    match framing.follow {
        Follow::Locked => {
            let pooled: Vec<Bound> = marks
                .iter()
                .flat_map(|m| bounds(shot, m, Tightness::Composed))
                .collect();
            let place = compose(&view, &pooled);
            let eye = view.eye(place.s, place.v, place.d);
            let target = eye + view.forward * depth(&view, &eye, &pooled);
            vec![frame(eye, target); frames.len()]
        }
        Follow::Tracking | Follow::Panning => {
            let eyes = tracking(&view, shot, &marks, board.fps as f64);
            let depths: Vec<f64> = eyes
                .iter()
                .zip(&marks)
                .map(|(e, m)| depth(&view, e, &bounds(shot, m, Tightness::Composed)))
                .collect();
            let sigma = AIM_SIGMA * board.fps as f64;
            let depths = gaussian(&depths, sigma, (3.0 * sigma).ceil() as usize);
            let looks: Vec<Vector3<f64>> = eyes
                .iter()
                .zip(&depths)
                .map(|(e, d)| e + view.forward * *d)
                .collect();
            if framing.follow == Follow::Tracking {
                eyes.iter()
                    .zip(&looks)
                    .map(|(e, t)| frame(*e, *t))
                    .collect()
            } else {
                // From where a locked camera would frame the whole panel,
                // turned towards where the tracking camera looks.
                let pooled: Vec<Bound> = marks
                    .iter()
                    .flat_map(|m| bounds(shot, m, Tightness::Composed))
                    .collect();
                let place = compose(&view, &pooled);
                let eye = view.eye(place.s, place.v, place.d);
                looks.iter().map(|t| frame(eye, *t)).collect()
            }
        }
    }
}

/// The mean depth of `bounds`' points seen from `eye` (at least a metre).
fn depth(view: &View, eye: &Vector3<f64>, bounds: &[Bound]) -> f64 {
    if bounds.is_empty() {
        return 1.0;
    }
    let sum: f64 = bounds
        .iter()
        .map(|b| (b.point - eye).dot(&view.forward))
        .sum();
    (sum / bounds.len() as f64).max(1.0)
}

/// The eyes of a tracking camera: at every frame at least as far as the
/// shot needs within the filter's reach, aimed by the filtered composition
/// and kept within what is acceptable.
fn tracking(view: &View, shot: &BodyShot, marks: &[Landmarks], fps: f64) -> Vec<Vector3<f64>> {
    let sigma = AIM_SIGMA * fps;
    let half = (3.0 * sigma).ceil() as usize;
    let composed: Vec<Vec<Bound>> = marks
        .iter()
        .map(|m| bounds(shot, m, Tightness::Composed))
        .collect();
    let acceptable: Vec<Vec<Bound>> = marks
        .iter()
        .map(|m| bounds(shot, m, Tightness::Acceptable))
        .collect();
    let needed: Vec<f64> = composed
        .iter()
        .zip(&acceptable)
        .map(|(c, a)| required_distance(view, c).max(required_distance(view, a)))
        .collect();
    let least: Vec<f64> = acceptable
        .iter()
        .map(|a| required_distance(view, a))
        .collect();
    // The distance is filtered relative to the subjects' (filtered) depth,
    // so that a subject walking towards or away from the camera is
    // followed, not waited for.
    let depth: Vec<f64> = composed
        .iter()
        .map(|b| {
            let n = b.len().max(1) as f64;
            b.iter().map(|b| b.point.dot(&view.forward)).sum::<f64>() / n
        })
        .collect();
    let depth_smooth = local_linear(&depth, sigma, half);
    let relative: Vec<f64> = needed.iter().zip(&depth).map(|(n, c)| n + c).collect();
    let relative = gaussian(&sliding_max(&relative, half), sigma, half);
    let d: Vec<f64> = relative
        .iter()
        .zip(&depth_smooth)
        .zip(&least)
        .map(|((r, c), l)| (r - c).max(*l))
        .collect();
    let (mut vs, mut ss) = (Vec::new(), Vec::new());
    for (k, b) in composed.iter().enumerate() {
        let (v, _) = vertical_range(view, b, d[k]);
        let (lo, hi) = horizontal_range(view, b, d[k]);
        vs.push(if v.is_finite() { v } else { 0.0 });
        ss.push(if lo.is_finite() && hi.is_finite() {
            0.5 * (lo + hi)
        } else {
            0.0
        });
    }
    let vs = local_linear(&vs, sigma, half);
    let ss = local_linear(&ss, sigma, half);
    (0..marks.len())
        .map(|k| {
            let (vlo, vhi) = vertical_range(view, &acceptable[k], d[k]);
            let vhi = vhi.min(highest_allowed(view, shot, &marks[k], d[k]));
            let (slo, shi) = horizontal_range(view, &acceptable[k], d[k]);
            view.eye(clamp(ss[k], slo, shi), clamp(vs[k], vlo, vhi), d[k])
        })
        .collect()
}

/// The highest vertical aim at which the highest framed landmark still has
/// no more headroom than the shot's band allows.
fn highest_allowed(view: &View, shot: &BodyShot, marks: &Landmarks, d: f64) -> f64 {
    let y_top = 1.0 - 2.0 * (shot.band[1] - super::fit::BAND_MARGIN);
    marks
        .framed
        .iter()
        .map(|p| p.dot(&view.up) - view.tan_half * y_top * (p.dot(&view.forward) + d))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// `x` within [lo, hi] (lo when the range is empty, or `x` when unbounded).
fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    if lo > hi {
        return if lo.is_finite() { lo } else { x };
    }
    x.max(lo).min(hi)
}

/// The positions of a character of `skeleton` and `height` standing in
/// its rest pose at `pose`'s stage place, turned to its facing.
pub fn standing_positions(skeleton: &Skeleton, height: f64, pose: &StagePose) -> Vec<[f64; 3]> {
    let turn = Rotation3::from_axis_angle(&Vector3::y_axis(), pose.facing);
    let rest = skeleton.rest_positions(height);
    let root = rest.first().copied().unwrap_or([0.0; 3]);
    rest.iter()
        .map(|p| {
            let local = Vector3::new(p[0] - root[0], p[1], p[2] - root[2]);
            let w = turn * local;
            [w.x + pose.position[0], w.y, w.z + pose.position[1]]
        })
        .collect()
}

/// The eye and target of `framing` composed on its subjects standing at
/// their stage places (arms left out: the rest pose holds them out
/// sideways), as the checker places a panel's camera before any motion.
pub fn standing_camera(
    framing: &Framing,
    standing: &[(&Skeleton, f64, &StagePose)],
) -> ([f64; 3], [f64; 3]) {
    let shot = shot_of(framing);
    let armless = BodyShot {
        arms: false,
        ..*shot
    };
    let mut marks = Landmarks::default();
    for &(skeleton, height, pose) in standing {
        let positions = standing_positions(skeleton, height, pose);
        marks.extend(if shot.name == EXTENT.name {
            extent_landmarks(framing, positions[0], height)
        } else {
            landmarks(&armless, skeleton, &positions)
        });
    }
    if marks.framed.is_empty() {
        // No one to frame: the stage's centre at eye height.
        marks.framed = vec![Vector3::new(0.0, 1.7, 0.0), Vector3::new(0.0, 0.0, 0.0)];
    }
    let view = View::of(framing.azimuth, framing.elevation, framing.fov_y);
    let b = bounds(&armless, &marks, Tightness::Composed);
    let place = compose(&view, &b);
    let eye = view.eye(place.s, place.v, place.d);
    let target = eye + view.forward * depth(&view, &eye, &b);
    (eye.into(), target.into())
}
