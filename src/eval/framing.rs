//! `ekonte eval framing` (issue 14; brief, "What a viewer shows"): for every
//! panel whose camera frames subjects by a body-framed shot size, in how
//! many of its frames every framed landmark of the subjects is inside the
//! picture, and whether the headroom above the highest is inside the
//! shot's band. Frames while a move other than a push or pull runs (or
//! after it) are left out: the move takes the camera where the user said;
//! during a push or pull the frames are left out, after it they are judged
//! by the shot it ends on.

use crate::animation::{Animation, CameraFrame};
use crate::board::{Board, Follow, MoveKind, Projection};
use crate::framing::fit::View;
use crate::framing::follow::subject_landmarks;
use crate::framing::moves::progress;
use crate::framing::shots::{body_shot, BodyShot};
use crate::skeleton::Skeleton;
use nalgebra::Vector3;
use serde::Serialize;

/// The share of frames that must pass, for a panel to pass.
pub const PASS_SHARE: f64 = 0.99;

/// A subject is framed from the front when the camera's azimuth is within
/// this of the facing the subject is staged with (radians, 75°): `front`,
/// the three-quarters, `high`, `low`, an over-the-shoulder or reverse on
/// someone facing its partner — not a profile.
pub const FRONT_ANGLE: f64 = 75.0 * std::f64::consts::PI / 180.0;

/// A subject whose pelvis ends its panel this far (metres) from where it
/// began travels: it faces its way, and is not judged for facing.
pub const TRAVELS: f64 = 0.5;

/// The horizontal direction the body of a character of `skeleton` faces
/// with its joints at `positions`: across its shoulders and hips, from
/// right to left, turned a quarter about the vertical (`None` without
/// those joints).
pub fn body_forward(skeleton: &Skeleton, positions: &[[f64; 3]]) -> Option<Vector3<f64>> {
    let at = |n: &str| {
        skeleton
            .joint(n)
            .and_then(|j| positions.get(j))
            .map(|p| Vector3::from(*p))
    };
    let across = (at("shoulder.l")? - at("shoulder.r")?) + (at("thigh.l")? - at("thigh.r")?);
    // Facing +z, a character's left is at +x: forward = left × up.
    let f = across.cross(&Vector3::y());
    let f = Vector3::new(f.x, 0.0, f.z);
    f.try_normalize(1e-9)
}

/// The smallest angle between two azimuths, radians.
fn angle_between(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

/// The framing of one panel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PanelFraming {
    /// The panel's name, or its number from 1.
    pub panel: String,
    /// The shot size (the last one, after a push or pull).
    pub shot: String,
    /// The names of the characters framed.
    pub subjects: Vec<String>,
    /// Frames judged.
    pub frames: usize,
    /// Frames with every framed landmark inside the picture.
    pub inside: usize,
    /// Frames whose headroom is inside the shot's band.
    pub in_band: usize,
    /// The smallest and largest headroom, fractions of the frame's height.
    pub headroom: [f64; 2],
    /// The band the headroom should keep to.
    pub band: [f64; 2],
    /// Subject-frames judged for facing: those of subjects the camera is
    /// meant to see from the front (the angle within [`FRONT_ANGLE`] of
    /// the facing they are staged with) and who stay where they stand
    /// (within [`TRAVELS`]), over the panel's frames.
    pub front_frames: usize,
    /// Of those, the subject-frames whose body faces the camera (the eye
    /// on the side the chest points to), so the face is seen.
    pub facing: usize,
    /// How the camera follows: only a tracking camera keeps the shot's
    /// size (a panning or locked one holds its place, so the subject's
    /// size and headroom change as it moves, by design).
    pub follow: Follow,
}

impl PanelFraming {
    /// Share of judged frames with every landmark inside (1 when none).
    pub fn inside_share(&self) -> f64 {
        share(self.inside, self.frames)
    }

    /// Share of judged frames with the headroom in its band.
    pub fn band_share(&self) -> f64 {
        share(self.in_band, self.frames)
    }

    /// Share of the front subject-frames seen from the front.
    pub fn facing_share(&self) -> f64 {
        share(self.facing, self.front_frames)
    }

    /// Whether the landmarks are inside in [`PASS_SHARE`] of the frames,
    /// for a tracking camera the headroom in its band too, and a subject
    /// framed from the front faces the camera in as many.
    pub fn passes(&self) -> bool {
        self.inside_share() >= PASS_SHARE
            && (self.follow != Follow::Tracking || self.band_share() >= PASS_SHARE)
            && self.facing_share() >= PASS_SHARE
    }
}

fn share(n: usize, of: usize) -> f64 {
    if of == 0 {
        1.0
    } else {
        n as f64 / of as f64
    }
}

/// Where a frame's landmarks are in its camera's picture: whether all are
/// inside and the headroom above the highest (`None` without landmarks or
/// with one behind the camera).
pub fn judge(camera: &CameraFrame, points: &[nalgebra::Vector3<f64>]) -> Option<(bool, f64)> {
    let Projection::Perspective { fov_y } = camera.projection else {
        return None;
    };
    let eye = nalgebra::Vector3::from(camera.eye);
    let view = View::looking(nalgebra::Vector3::from(camera.target) - eye, fov_y);
    let mut inside = true;
    let mut top = f64::NEG_INFINITY;
    for p in points {
        let [x, y] = view.project(&eye, p)?;
        inside &= x.abs() <= 1.0 && y.abs() <= 1.0;
        top = top.max(y);
    }
    top.is_finite().then_some((inside, (1.0 - top) / 2.0))
}

/// The framing of every framed panel of `board` in `anim`.
pub fn measure(board: &Board, anim: &Animation) -> Vec<PanelFraming> {
    let fps = board.fps.max(1) as f64;
    let mut out = Vec::new();
    for (p, panel) in board.panels.iter().enumerate() {
        let Some(framing) = &panel.framing else {
            continue;
        };
        let Some(first) = body_shot(&framing.shot) else {
            continue;
        };
        let mut result = PanelFraming {
            panel: panel.name.clone().unwrap_or_else(|| format!("{}", p + 1)),
            shot: first.name.to_string(),
            subjects: framing
                .subjects
                .iter()
                .filter_map(|&c| board.cast.get(c).map(|c| c.name.clone()))
                .collect(),
            frames: 0,
            inside: 0,
            in_band: 0,
            headroom: [f64::INFINITY, f64::NEG_INFINITY],
            band: first.band,
            front_frames: 0,
            facing: 0,
            follow: framing.follow,
        };
        // Subjects meant to be seen from the front, and staying where they
        // stand (one who travels faces where it goes, not its stated facing).
        let stays = |c: usize| {
            anim.tracks
                .iter()
                .find(|t| t.character == c)
                .is_some_and(|t| {
                    let at = |k: u64| t.root.get((k as usize).min(t.root.len().saturating_sub(1)));
                    match (at(panel.start_frame), at(panel.end_frame.saturating_sub(1))) {
                        (Some(a), Some(b)) => (a[0] - b[0]).hypot(a[2] - b[2]) < TRAVELS,
                        _ => false,
                    }
                })
        };
        let front: Vec<usize> = framing
            .subjects
            .iter()
            .copied()
            .filter(|&c| {
                stays(c)
                    && panel.stage.iter().any(|s| {
                        s.character == c && angle_between(framing.azimuth, s.facing) < FRONT_ANGLE
                    })
            })
            .collect();
        for k in panel.start_frame as usize..(panel.end_frame as usize).min(anim.frames) {
            let Some(camera) = anim.camera.get(k) else {
                continue;
            };
            if camera.panel != p {
                continue;
            }
            for &c in &front {
                let (Some(track), Some(ch)) = (
                    anim.tracks.iter().find(|t| t.character == c),
                    board.cast.get(c),
                ) else {
                    continue;
                };
                if k >= track.root.len() {
                    continue;
                }
                let positions = track.world_positions(&ch.skeleton, ch.height, k);
                let (Some(forward), Some(neck)) = (
                    body_forward(&ch.skeleton, &positions),
                    ch.skeleton.joint("neck").and_then(|j| positions.get(j)),
                ) else {
                    continue;
                };
                let to_eye = Vector3::from(camera.eye) - Vector3::from(*neck);
                result.front_frames += 1;
                result.facing += usize::from(forward.dot(&to_eye) > 0.0);
            }
            let t = k as f64 / fps - panel.start;
            let Some(shot) = shot_at(panel, first, t) else {
                continue;
            };
            let marks = subject_landmarks(board, anim, framing, shot, k);
            let Some((inside, headroom)) = judge(camera, &marks.framed) else {
                result.frames += 1;
                continue;
            };
            result.shot = shot.name.to_string();
            result.band = shot.band;
            result.frames += 1;
            result.inside += usize::from(inside);
            result.in_band += usize::from(shot.band[0] <= headroom && headroom <= shot.band[1]);
            result.headroom[0] = result.headroom[0].min(headroom);
            result.headroom[1] = result.headroom[1].max(headroom);
        }
        out.push(result);
    }
    out
}

/// The shot in effect `t` seconds into `panel`: `None` while a move runs
/// or after a move that is not a push or pull has begun.
fn shot_at(
    panel: &crate::board::Panel,
    first: &'static BodyShot,
    t: f64,
) -> Option<&'static BodyShot> {
    let mut shot = first;
    for m in &panel.moves {
        let p = progress(m, t);
        if t < m.from {
            continue;
        }
        match &m.kind {
            MoveKind::Reframe { shot: s, .. } if p >= 1.0 => shot = body_shot(s)?,
            _ => return None,
        }
    }
    Some(shot)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_character_standing_at_rest_faces_the_audience_and_turned_faces_its_facing() {
        let humanoid = crate::stdlib::humanoid().clone();
        for facing in [0.0, 1.0, -2.0, 3.0] {
            let pose = crate::board::StagePose {
                character: 0,
                position: [0.5, -1.0],
                facing,
                facing_stated: true,
            };
            let p = crate::framing::follow::standing_positions(&humanoid, 1.7, &pose);
            let f = body_forward(&humanoid, &p).unwrap();
            // Facing 0 is towards +z; the facing angle is measured as the
            // azimuth (sin, cos).
            assert!(
                (f.x - facing.sin()).abs() < 1e-6 && (f.z - facing.cos()).abs() < 1e-6,
                "{facing}: {f:?}"
            );
        }
    }

    #[test]
    fn angles_between_azimuths_wrap_round() {
        assert!((angle_between(3.0, -3.0) - (std::f64::consts::TAU - 6.0)).abs() < 1e-12);
        assert!((angle_between(0.5, 0.2) - 0.3).abs() < 1e-12);
    }
}
