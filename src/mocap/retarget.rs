//! Retargeting a clip onto the stdlib humanoid.
//!
//! Every humanoid joint takes the world rotation of the source joint mapped to
//! it, corrected by a constant per-joint rotation that lines up the two
//! skeletons' bone frames (so a Bandai bone along local +X and a humanoid bone
//! along −Y agree), then swung so that its bone points exactly where the
//! source bone points in that frame. World bone directions therefore match the
//! source frame by frame, while twist follows the source joint.
//!
//! The constant rotation is calibrated on one frame of the clip itself, the
//! one closest to standing straight (limbs down, spine up), which mocap takes
//! usually start or pass through: there the humanoid takes the source's bone
//! directions by the smallest bend from each parent, with the pelvis facing
//! the body's forward direction. This needs no rest pose (mocap skeletons
//! rarely share one, and Bandai's has every bone along +X) and keeps twists
//! consistent down each chain, so an elbow still bends about its hinge.

use super::clip::{Clip, GlobalPose};
use super::retarget_map::RetargetMap;
use super::rig::{is_end, rig};
use crate::diag::{Diagnostic, Diagnostics};
use crate::skeleton::Skeleton;
use nalgebra::{Matrix3, Rotation3, Unit, UnitQuaternion, Vector3};

/// Settings of [`retarget`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RetargetOptions {
    /// Height of the humanoid in metres.
    pub height: f64,
}

impl Default for RetargetOptions {
    fn default() -> RetargetOptions {
        RetargetOptions { height: 1.75 }
    }
}

/// Segments shorter than this (metres) give no direction.
const MIN_SEGMENT: f64 = 1e-4;

/// The source point a humanoid bone ends at.
#[derive(Debug, Clone, Copy)]
enum Tip {
    /// A source joint's position.
    Joint(usize),
    /// An End Site of a source joint, offset in that joint's frame.
    EndSite(usize, Vector3<f64>),
    /// No usable point: the bone keeps its calibrated direction.
    None,
}

/// How one rotating humanoid joint follows the source.
#[derive(Debug, Clone)]
struct Follow {
    source: usize,
    tip: Tip,
    /// Rest direction of the humanoid bone (world = local at rest).
    rest_dir: Unit<Vector3<f64>>,
    /// The bone's direction in the source joint's frame when there is no
    /// tip: along the joint's own offset, the convention of rigs whose end
    /// sites have no length (Bandai: +X on the left, −X on the right).
    own_axis: Vector3<f64>,
    /// Maps humanoid bone-frame axes to the source joint's local axes.
    calibration: UnitQuaternion<f64>,
}

/// The pose of a clip closest to standing straight, which calibrates the
/// retargeting of every clip of the same skeleton.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// The source skeleton's world pose.
    pub pose: GlobalPose,
    /// Total angle (radians) of its limbs and trunk from straight; lower is
    /// more neutral.
    pub score: f64,
}

/// For each humanoid joint, the source joint mapped to it; and the source
/// joint mapped to the humanoid's root.
pub(crate) fn resolve(
    source: &Clip,
    map: &RetargetMap,
    humanoid: &Skeleton,
) -> Result<(Vec<Option<usize>>, usize), Diagnostics> {
    let errors = map.check(humanoid);
    if !errors.is_empty() {
        return Err(errors);
    }
    let source_of: Vec<Option<usize>> = humanoid
        .joints
        .iter()
        .map(|hj| {
            source
                .skeleton
                .joints
                .iter()
                .position(|sj| map.target_of(&sj.name) == Some(hj.name.as_str()))
        })
        .collect();
    let pelvis = humanoid
        .joints
        .iter()
        .position(|j| j.parent.is_none())
        .unwrap_or(0);
    let Some(source_pelvis) = source_of[pelvis] else {
        return Err(vec![Diagnostic::error(
            "E0531",
            format!(
                "no joint of the clip maps to the humanoid's `{}` with map `{}`",
                humanoid.joints[pelvis].name, map.name
            ),
        )
        .with_help("add a line `SourcePelvis = pelvis` to the map")]);
    };
    if source.frames() == 0 {
        return Err(vec![Diagnostic::error(
            "E0532",
            "the clip has no frames to retarget",
        )]);
    }
    Ok((source_of, source_pelvis))
}

/// Rest positions of the humanoid's joints at `height`.
fn rest_positions(humanoid: &Skeleton, height: f64) -> Vec<Vector3<f64>> {
    humanoid
        .rest_positions(height)
        .into_iter()
        .map(Vector3::from)
        .collect()
}

/// The most neutral pose of `source` (see [`Reference`]).
pub fn neutral_pose(
    source: &Clip,
    map: &RetargetMap,
    humanoid: &Skeleton,
) -> Result<Reference, Diagnostics> {
    let (source_of, _) = resolve(source, map, humanoid)?;
    let plans = plan(source, humanoid, &source_of, &rest_positions(humanoid, 1.0));
    let (frame, score) = neutral_frame(&plans, source);
    Ok(Reference {
        pose: source.global_pose(frame),
        score,
    })
}

/// `source` (metres, Y up) moved onto `humanoid` at `options.height` through
/// `map`, calibrated on the clip's own most neutral pose. The result is a
/// clip on the humanoid's [`rig`](super::rig::rig).
pub fn retarget(
    source: &Clip,
    map: &RetargetMap,
    humanoid: &Skeleton,
    options: &RetargetOptions,
) -> Result<Clip, Diagnostics> {
    retarget_with(source, map, humanoid, options, None)
}

/// [`retarget`] calibrated on `reference`, a pose of the same skeleton
/// (usually the most neutral of several clips), so that every clip of one
/// actor is retargeted alike.
pub fn retarget_with(
    source: &Clip,
    map: &RetargetMap,
    humanoid: &Skeleton,
    options: &RetargetOptions,
    reference: Option<&GlobalPose>,
) -> Result<Clip, Diagnostics> {
    let (source_of, source_pelvis) = resolve(source, map, humanoid)?;
    let rest = rest_positions(humanoid, options.height);
    let mut plans = plan(source, humanoid, &source_of, &rest);
    // Poses are recomputed in each pass rather than stored: a long clip's
    // poses would take far more memory than the clip.
    let own;
    let reference = match reference {
        Some(r) if r.positions.len() == source.joint_count() => r,
        _ => {
            own = source.global_pose(neutral_frame(&plans, source).0);
            &own
        }
    };
    let forward = body_forward(reference, humanoid, &source_of);
    calibrate(&mut plans, reference, forward, humanoid);

    let rig = rig(humanoid, options.height);
    let k = leg_scale(&source.global_pose(0), humanoid, &source_of, &rest).unwrap_or(1.0);
    let mut out = Clip::rest(rig.skeleton.clone(), source.frame_time, source.frames());
    let n = out.joint_count();
    let mut world = vec![UnitQuaternion::identity(); humanoid.joints.len()];
    for f in 0..source.frames() {
        let pose = source.global_pose(f);
        for (h, hj) in humanoid.joints.iter().enumerate() {
            let parent = hj.parent.map_or(UnitQuaternion::identity(), |p| world[p]);
            world[h] = match &plans[h] {
                Some(follow) => follow_rotation(follow, &pose),
                None => parent,
            };
            if let Some(c) = rig.clip_index[h] {
                out.rotations[f * n + c] = parent.inverse() * world[h];
            }
        }
        out.root_translation[f] = pose.positions[source_pelvis] * k;
    }
    settle_on_floor(&mut out, source, humanoid, &source_of, &rig.clip_index, k);
    Ok(out)
}

/// Which source point each rotating humanoid joint aims at.
fn plan(
    source: &Clip,
    humanoid: &Skeleton,
    source_of: &[Option<usize>],
    rest: &[Vector3<f64>],
) -> Vec<Option<Follow>> {
    (0..humanoid.joints.len())
        .map(|h| {
            let s = source_of[h]?;
            if is_end(humanoid, h) {
                return None;
            }
            // Walk down first children until a mapped joint or an end point.
            let mut c = humanoid.children(h).next()?;
            let tip = loop {
                if let Some(sc) = source_of[c] {
                    break Tip::Joint(sc);
                }
                if is_end(humanoid, c) {
                    let site = source.skeleton.joints[s].end_sites.first().copied();
                    break match site {
                        Some(e) if e.norm() > MIN_SEGMENT => Tip::EndSite(s, e),
                        _ => Tip::None,
                    };
                }
                match humanoid.children(c).next() {
                    Some(next) => c = next,
                    None => break Tip::None,
                }
            };
            let rest_dir = Unit::try_new(rest[c] - rest[h], 1e-12).unwrap_or(Vector3::y_axis());
            Some(Follow {
                source: s,
                tip,
                rest_dir,
                own_axis: source.skeleton.joints[s]
                    .offset
                    .try_normalize(1e-12)
                    .unwrap_or(Vector3::x()),
                calibration: UnitQuaternion::identity(),
            })
        })
        .collect()
}

/// World position of a bone's tip in a source pose.
fn tip_position(tip: Tip, pose: &GlobalPose) -> Option<Vector3<f64>> {
    match tip {
        Tip::Joint(j) => Some(pose.positions[j]),
        Tip::EndSite(j, e) => Some(pose.positions[j] + pose.rotations[j] * e),
        Tip::None => None,
    }
}

/// Direction of the bone from source joint `s` to `tip`, if long enough.
fn source_direction(s: usize, tip: Tip, pose: &GlobalPose) -> Option<Unit<Vector3<f64>>> {
    Unit::try_new(tip_position(tip, pose)? - pose.positions[s], MIN_SEGMENT)
}

/// The body's horizontal forward direction: the left hip minus the right
/// hip, crossed with up (left is +X and forward +Z in the humanoid).
fn body_forward(
    pose: &GlobalPose,
    humanoid: &Skeleton,
    source_of: &[Option<usize>],
) -> Vector3<f64> {
    let pairs = [
        ("thigh.l", "thigh.r"),
        ("upper_arm.l", "upper_arm.r"),
        ("shoulder.l", "shoulder.r"),
    ];
    for (l, r) in pairs {
        let (Some(l), Some(r)) = (humanoid.joint(l), humanoid.joint(r)) else {
            continue;
        };
        let (Some(sl), Some(sr)) = (source_of[l], source_of[r]) else {
            continue;
        };
        let f = (pose.positions[sl] - pose.positions[sr]).cross(&Vector3::y());
        let f = Vector3::new(f.x, 0.0, f.z);
        if let Some(f) = f.try_normalize(1e-9) {
            return f;
        }
    }
    Vector3::z()
}

/// The frame closest to standing straight (legs and arms hanging, the trunk
/// upright: least total angle of those bones from straight down or up) and
/// its score.
fn neutral_frame(plans: &[Option<Follow>], source: &Clip) -> (usize, f64) {
    let score = |pose: &GlobalPose| -> f64 {
        plans
            .iter()
            .flatten()
            .filter_map(|follow| {
                // Legs and trunk run along ±Y at the humanoid's rest and still
                // do when standing straight; arms run along ±X and hang down.
                let rest = follow.rest_dir;
                let straight = if rest.y.abs() > 0.7 {
                    rest.y.signum()
                } else if rest.x.abs() > 0.7 {
                    -1.0
                } else {
                    return None;
                };
                let d = source_direction(follow.source, follow.tip, pose)?;
                Some((d.y * straight).clamp(-1.0, 1.0).acos())
            })
            .sum()
    };
    (0..source.frames())
        .map(|f| (f, score(&source.global_pose(f))))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, 0.0))
}

/// Sets each plan's calibration so that in the `reference` pose the humanoid
/// takes the source's bone directions by the smallest bend from its parent,
/// the pelvis facing `forward`.
fn calibrate(
    plans: &mut [Option<Follow>],
    reference: &GlobalPose,
    forward: Vector3<f64>,
    humanoid: &Skeleton,
) {
    let mut world = vec![UnitQuaternion::identity(); humanoid.joints.len()];
    for (h, joint) in humanoid.joints.iter().enumerate() {
        let parent = joint.parent.map(|p| world[p]);
        let Some(follow) = plans[h].as_mut() else {
            world[h] = parent.unwrap_or_else(UnitQuaternion::identity);
            continue;
        };
        let source = reference.rotations[follow.source];
        let direction = source_direction(follow.source, follow.tip, reference)
            .map_or_else(|| source * follow.own_axis, |d| d.into_inner());
        let g = match parent {
            None => {
                let humanoid_frame = frame(follow.rest_dir, Vector3::z());
                let source_frame = frame(Unit::new_normalize(direction), forward);
                let m = source_frame * humanoid_frame.transpose();
                renormalise(UnitQuaternion::from_rotation_matrix(
                    &Rotation3::from_matrix_unchecked(m),
                ))
            }
            Some(p) => renormalise(swing(&(p * follow.rest_dir.into_inner()), &direction) * p),
        };
        world[h] = g;
        follow.calibration = renormalise(source.inverse() * g);
    }
}

/// A right-handed orthonormal frame whose first axis is `primary` and whose
/// second lies in the plane of `primary` and `secondary`.
fn frame(primary: Unit<Vector3<f64>>, secondary: Vector3<f64>) -> Matrix3<f64> {
    let a = primary.into_inner();
    let mut b = secondary - a * a.dot(&secondary);
    if b.norm() < 1e-9 {
        // Any perpendicular will do when the reference is parallel to the bone.
        let helper = if a.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        b = helper - a * a.dot(&helper);
    }
    let b = b.normalize();
    Matrix3::from_columns(&[a, b, a.cross(&b)])
}

/// World rotation of a humanoid joint in one source pose.
fn follow_rotation(follow: &Follow, pose: &GlobalPose) -> UnitQuaternion<f64> {
    let g = renormalise(pose.rotations[follow.source] * follow.calibration);
    let Some(target) = source_direction(follow.source, follow.tip, pose) else {
        return g;
    };
    let now = g * follow.rest_dir.into_inner();
    renormalise(swing(&now, &target) * g)
}

/// The shortest rotation taking direction `a` to `b`.
///
/// The angle comes from `atan2(|a×b|, a·b)` of the renormalised vectors:
/// `acos(a·b)` would turn a rounding error of 1e-9 in a length into a
/// rotation of 1e-4 rad.
pub fn swing(a: &Vector3<f64>, b: &Vector3<f64>) -> UnitQuaternion<f64> {
    let (a, b) = (a.normalize(), b.normalize());
    let c = a.cross(&b);
    let (sin, cos) = (c.norm(), a.dot(&b));
    if sin > 1e-15 {
        return UnitQuaternion::from_axis_angle(&Unit::new_unchecked(c / sin), sin.atan2(cos));
    }
    if cos > 0.0 {
        return UnitQuaternion::identity();
    }
    // Opposite directions: half a turn about any perpendicular axis.
    let helper = if a.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    UnitQuaternion::from_axis_angle(&Unit::new_normalize(a.cross(&helper)), std::f64::consts::PI)
}

/// `q` scaled back to unit length, undoing accumulated rounding.
fn renormalise(q: UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(q.into_inner())
}

/// Ratio of the humanoid's leg length to the source's (hip to ankle).
fn leg_scale(
    pose: &GlobalPose,
    humanoid: &Skeleton,
    source_of: &[Option<usize>],
    rest: &[Vector3<f64>],
) -> Option<f64> {
    let chain = ["thigh.l", "shin.l", "foot.l"].map(|n| humanoid.joint(n));
    let mut hum = 0.0;
    let mut src = 0.0;
    for w in chain.windows(2) {
        let (a, b) = (w[0]?, w[1]?);
        hum += (rest[b] - rest[a]).norm();
        src += (pose.positions[source_of[b]?] - pose.positions[source_of[a]?]).norm();
    }
    (src > MIN_SEGMENT).then(|| hum / src)
}

/// Shifts the root up or down so that the humanoid's lowest ankle over the
/// clip is as high as the source's, scaled.
fn settle_on_floor(
    out: &mut Clip,
    source: &Clip,
    humanoid: &Skeleton,
    source_of: &[Option<usize>],
    clip_index: &[Option<usize>],
    k: f64,
) {
    let ankles: Vec<(usize, usize)> = ["foot.l", "foot.r"]
        .iter()
        .filter_map(|n| {
            let h = humanoid.joint(n)?;
            Some((source_of[h]?, clip_index[h]?))
        })
        .collect();
    if ankles.is_empty() {
        return;
    }
    let mut src_min = f64::INFINITY;
    let mut hum_min = f64::INFINITY;
    for f in 0..source.frames() {
        let pose = source.global_pose(f);
        let hp = out.global_pose(f);
        for &(s, c) in &ankles {
            src_min = src_min.min(pose.positions[s].y * k);
            hum_min = hum_min.min(hp.positions[c].y);
        }
    }
    let dy = src_min - hum_min;
    if dy.is_finite() {
        out.root_translation.iter_mut().for_each(|t| t.y += dy);
    }
}
