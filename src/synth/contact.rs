//! Foot contacts: detected in the sample clips by toe height and speed, and
//! kept after synthesis by a two-bone leg IK that holds each planted toe
//! where it landed (brief, "Synthesis": keep feet planted).

use crate::mocap::{Clip, ClipSkeleton};
use nalgebra::{Unit, UnitQuaternion, Vector3};

/// Height above the clip's lowest toe under which a toe may be planted, m.
pub const CONTACT_HEIGHT: f64 = 0.025;
/// Fastest horizontal toe speed of a planted toe, m/s.
pub const CONTACT_SPEED: f64 = 0.3;

/// The joints of one leg, hip to toe.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Leg {
    /// The thigh's joint (the hip).
    pub hip: usize,
    /// The shin's joint (the knee).
    pub knee: usize,
    /// The foot's joint (the ankle).
    pub ankle: usize,
    /// The toe joint.
    pub toe: usize,
}

/// Finds the left and right legs by their toe joints' names (Bandai Namco,
/// CMU or stdlib spellings), walking up three parents from each toe.
pub fn find_legs(skeleton: &ClipSkeleton) -> Option<[Leg; 2]> {
    let toe = |names: &[&str]| names.iter().find_map(|n| skeleton.joint(n));
    let leg = |t: usize| -> Option<Leg> {
        let ankle = skeleton.joints[t].parent?;
        let knee = skeleton.joints[ankle].parent?;
        let hip = skeleton.joints[knee].parent?;
        Some(Leg {
            hip,
            knee,
            ankle,
            toe: t,
        })
    };
    let l = toe(&["Toes_L", "LeftToe", "LeftToeBase", "toe.l"])?;
    let r = toe(&["Toes_R", "RightToe", "RightToeBase", "toe.r"])?;
    Some([leg(l)?, leg(r)?])
}

/// Per frame, whether each toe of `legs` is planted: within
/// [`CONTACT_HEIGHT`] of the clip's lowest toe and slower than
/// [`CONTACT_SPEED`] (a clip in metres).
pub fn detect(clip: &Clip, legs: &[Leg; 2]) -> Vec<[bool; 2]> {
    detect_above(clip, legs, f64::NAN, CONTACT_SPEED)
}

/// [`detect`] with the floor at `floor` (NaN: the clip's lowest toe) and
/// the fastest planted toe at `speed` m/s.
pub fn detect_above(clip: &Clip, legs: &[Leg; 2], floor: f64, speed: f64) -> Vec<[bool; 2]> {
    let top_speed = speed;
    let toes: Vec<[Vector3<f64>; 2]> = (0..clip.frames())
        .map(|f| {
            let p = clip.global_pose(f);
            [p.positions[legs[0].toe], p.positions[legs[1].toe]]
        })
        .collect();
    let lowest = toes
        .iter()
        .flat_map(|t| t.iter().map(|p| p.y))
        .fold(f64::INFINITY, f64::min);
    let lowest = if floor.is_nan() { lowest } else { floor };
    let fps = clip.fps();
    (0..toes.len())
        .map(|f| {
            let (a, b) = (f.saturating_sub(1), (f + 1).min(toes.len() - 1));
            let span = (b - a).max(1) as f64;
            [0, 1].map(|s| {
                let d = toes[b][s] - toes[a][s];
                let speed = (d.x * d.x + d.z * d.z).sqrt() * fps / span;
                toes[f][s].y < lowest + CONTACT_HEIGHT && speed < top_speed
            })
        })
        .collect()
}

/// Moves the leg of `clip` in frame `f` so that its ankle goes by
/// `shift` while the foot keeps its world rotation (two-bone IK in the
/// plane of the leg; Holden's analytic solution).
pub fn reach(clip: &mut Clip, f: usize, leg: &Leg, shift: Vector3<f64>) {
    let pose = clip.global_pose(f);
    let (a, b, c) = (
        pose.positions[leg.hip],
        pose.positions[leg.knee],
        pose.positions[leg.ankle],
    );
    let t = c + shift;
    let (lab, lcb) = ((b - a).norm(), (b - c).norm());
    let eps = 1e-4;
    let lat = (t - a).norm().clamp(eps, lab + lcb - eps);
    let angle = |u: Vector3<f64>, v: Vector3<f64>| {
        u.normalize().dot(&v.normalize()).clamp(-1.0, 1.0).acos()
    };
    let ac_ab_0 = angle(c - a, b - a);
    let ba_bc_0 = angle(a - b, c - b);
    let ac_at_0 = angle(c - a, t - a);
    let ac_ab_1 = ((lcb * lcb - lab * lab - lat * lat) / (-2.0 * lab * lat))
        .clamp(-1.0, 1.0)
        .acos();
    let ba_bc_1 = ((lat * lat - lab * lab - lcb * lcb) / (-2.0 * lab * lcb))
        .clamp(-1.0, 1.0)
        .acos();
    let (Some(axis0), Some(axis1)) = (
        Unit::try_new((c - a).cross(&(b - a)), 1e-12),
        Unit::try_new((c - a).cross(&(t - a)), 1e-12),
    ) else {
        return;
    };
    let (ga, gb) = (pose.rotations[leg.hip], pose.rotations[leg.knee]);
    let local = |g: &UnitQuaternion<f64>, axis: &Unit<Vector3<f64>>, angle: f64| {
        UnitQuaternion::from_axis_angle(
            &Unit::new_normalize(g.inverse() * axis.into_inner()),
            angle,
        )
    };
    let r0 = local(&ga, &axis0, ac_ab_1 - ac_ab_0);
    let r1 = local(&gb, &axis0, ba_bc_1 - ba_bc_0);
    let r2 = local(&ga, &axis1, ac_at_0);
    let n = clip.joint_count();
    let hip_local = clip.rotation(f, leg.hip) * r0 * r2;
    let knee_local = clip.rotation(f, leg.knee) * r1;
    let parent = ga * clip.rotation(f, leg.hip).inverse();
    let knee_global = parent * hip_local * knee_local;
    clip.rotations[f * n + leg.hip] = hip_local;
    clip.rotations[f * n + leg.knee] = knee_local;
    clip.rotations[f * n + leg.ankle] = knee_global.inverse() * pose.rotations[leg.ankle];
}

/// Runs of planted frames of toe `s` in `a..=b`, as (first, last) frames,
/// with breaks of fewer than [`MERGE`] frames closed.
fn runs(contacts: &[[bool; 2]], s: usize, a: usize, b: usize) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    for f in a..=b {
        if !contacts.get(f).is_some_and(|c| c[s]) {
            continue;
        }
        match out.last_mut() {
            Some(last) if f <= last.1 + MERGE => last.1 = f,
            _ => out.push((f, f)),
        }
    }
    out
}

/// Least height (m) above the floor, at the middle of its swing, of a toe
/// that moves from one plant to the next (a sine bump from plant to plant;
/// a toe already higher is left alone), so that it steps instead of sliding
/// along the floor. Chosen on a validation split of DEV-TRAIN.
const LIFT: f64 = 0.03;

/// `runs` with every run that spans the whole gap `a..=b` but whose toe
/// (positions `toes`, from frame `a`) is not at the same place at both
/// keys split in two: planted at key a's place while the toe is nearer it
/// than a third of the way, at key b's once it is nearer b's, free in
/// between (the toe steps there).
fn split_runs(
    toes: &[Vector3<f64>],
    runs: Vec<(usize, usize)>,
    a: usize,
    b: usize,
) -> Vec<(usize, usize)> {
    let flat = |d: Vector3<f64>| (d.x * d.x + d.z * d.z).sqrt();
    let (pa, pb) = (toes[0], toes[b - a]);
    let far = flat(pb - pa);
    let mut out = Vec::with_capacity(runs.len() + 1);
    for (start, end) in runs {
        if start != a || end != b || far < 2.0 * STEP {
            out.push((start, end));
            continue;
        }
        let near_a = (a..=b)
            .take_while(|&g| flat(toes[g - a] - pa) < far / 3.0)
            .last();
        let near_b = (a..=b)
            .rev()
            .take_while(|&g| flat(toes[g - a] - pb) < far / 3.0)
            .last();
        match (near_a, near_b) {
            (Some(p), Some(q)) if p + 1 < q => {
                out.push((a, p));
                out.push((q, b));
            }
            _ => out.push((start, end)),
        }
    }
    out
}

/// A toe that moves less than this (m) between two keys may stay planted.
const STEP: f64 = 0.01;

/// Breaks in a contact run shorter than this many frames are closed.
const MERGE: usize = 3;

/// Holds every planted toe of `clip` still (horizontally) during its contact
/// runs between consecutive `keys`; key frames are never changed.
/// `contacts` has one entry per frame of `clip`.
///
/// Per toe and gap, each run (short breaks closed) gets an anchor: the
/// toe's position at a key the run touches (keys stay as given; a run
/// touching both moves from one to the other), else its mean position over
/// the run. The horizontal shift that brings the toe onto its anchor is
/// applied in the run and carried smoothly across the free frames between
/// runs (fading to zero at the keys), so each frame is moved once and the
/// swing joins the plants without a jump; a toe that travels between two
/// plants is lifted to clear the floor (the lowest toe of the keys) by
/// [`LIFT`] at mid-swing.
pub fn plant(clip: &mut Clip, legs: &[Leg; 2], contacts: &[[bool; 2]], keys: &[usize]) {
    // The floor: the lowest toe of the keys.
    let floor = keys
        .iter()
        .filter(|&&f| f < clip.frames())
        .flat_map(|&f| {
            let p = clip.global_pose(f);
            legs.map(|l| p.positions[l.toe].y)
        })
        .fold(f64::INFINITY, f64::min);
    for w in keys.windows(2) {
        let (a, b) = (w[0], w[1]);
        for (s, leg) in legs.iter().enumerate() {
            let toes: Vec<Vector3<f64>> = (a..=b)
                .map(|f| clip.global_pose(f).positions[leg.toe])
                .collect();
            let toe = |f: usize| toes[f - a];
            let flat = |d: Vector3<f64>| Vector3::new(d.x, 0.0, d.z);
            let mut shift: Vec<Option<Vector3<f64>>> = vec![None; b - a + 1];
            shift[0] = Some(Vector3::zeros());
            shift[b - a] = Some(Vector3::zeros());
            for (start, end) in split_runs(&toes, runs(contacts, s, a, b), a, b) {
                let n = (end - start + 1) as f64;
                let mean = (start..=end).map(toe).sum::<Vector3<f64>>() / n;
                let anchor = |g: usize| -> Vector3<f64> {
                    match (start == a, end == b) {
                        (true, true) => {
                            toe(a).lerp(&toe(b), (g - a) as f64 / (b - a).max(1) as f64)
                        }
                        (true, false) => toe(a),
                        (false, true) => toe(b),
                        (false, false) => mean,
                    }
                };
                for g in start..=end {
                    shift[g - a] = Some(flat(anchor(g) - toe(g)));
                }
            }
            // Free frames: a smooth blend of the shifts at their ends.
            let mut free: Vec<(usize, usize)> = Vec::new();
            let mut f = a;
            while f < b {
                if shift[f + 1 - a].is_some() {
                    f += 1;
                    continue;
                }
                let from = f;
                let mut to = f + 1;
                while shift[to - a].is_none() {
                    to += 1;
                }
                let (p, q) = (
                    shift[from - a].unwrap_or_default(),
                    shift[to - a].unwrap_or_default(),
                );
                for g in from + 1..to {
                    let u = (g - from) as f64 / (to - from) as f64;
                    let u = u * u * (3.0 - 2.0 * u);
                    shift[g - a] = Some(p.lerp(&q, u));
                }
                free.push((from, to));
                f = to;
            }
            // A toe that travels between two plants steps: it clears the
            // floor by at least LIFT · sin(πu) on the way.
            for &(from, to) in &free {
                let at = |g: usize| toe(g) + shift[g - a].unwrap_or_default();
                if flat(at(to) - at(from)).norm() < 2.0 * STEP {
                    continue;
                }
                for g in from + 1..to {
                    let u = (g - from) as f64 / (to - from) as f64;
                    let clear = floor + LIFT * (std::f64::consts::PI * u).sin();
                    if let Some(d) = shift[g - a].as_mut() {
                        d.y = (clear - toe(g).y).max(0.0);
                    }
                }
            }
            for g in a + 1..b {
                if let Some(d) = shift[g - a] {
                    if d.norm_squared() > 0.0 {
                        reach(clip, g, leg, d);
                    }
                }
            }
        }
    }
}
