//! A drawn figure's strokes to one 2D point per joint, in panel pixels
//! (y down), ready to be mapped into a lift camera's image.
//!
//! Each stroke traces a limb chain of the character's skeleton (its
//! `joints`, from the stroke's first point to its last):
//!
//! - a stroke with as many points as joints maps one to one;
//! - one with more points, or with fewer but at least three, is resampled
//!   along its polyline, the joints at arc lengths in proportion to the
//!   bone lengths between them (the points of a stroke are its shape: the
//!   bend of a three-point spine is where the drawer saw the back bend,
//!   not necessarily a joint);
//! - a two-point stroke of a longer chain puts its ends on the chain's
//!   ends; the joints between stay undrawn (a bare segment says nothing
//!   about them).
//!
//! Strokes that place the same joint (the spine's end and the head's start
//! at the neck) are joined: the joint takes the mean of their points, with
//! a warning (W0403) when they are further apart than [`JOIN_TOLERANCE`].
//! A stroke that starts on a stroke of its trunk (an arm drawn from the
//! spine, a leg from the pelvis, as stick figures are drawn) leaves its
//! first joint undrawn: the short bone that attaches the limb (collar, hip)
//! was not drawn, and putting its end on the trunk would twist the body.
//! A figure whose pelvis is not drawn but whose two hips are gets the
//! pelvis between them.
//!
//! Chains (limbs declared with `chain`, e.g. the humanoid's `body`,
//! `whole-arm.l`, `whole-leg.l`) are placed by the same rule, along the
//! whole stroke; instead of the trunk rule, a chain whose first joint is
//! an inner joint of another stroke (a whole arm starting at the body
//! line's chest) branches off that stroke: the other stroke places the
//! joint, and the chain only the joints after it.
//!
//! A closed stroke (at least four points, its ends within
//! [`CLOSED_TOLERANCE`] of its length: a head drawn as a circle) draws its
//! limb's last bone as the circle's diameter: the bone's start on the
//! circle's edge towards the joint before it (the neck, as placed by the
//! other strokes; straight down the panel without one), its end on the
//! opposite edge. For `head` = neck → head → head_end that puts `head` at
//! the bottom of the circle and `head_end` at its top.

use crate::board::Stroke;
use crate::diag::{Diagnostic, Warned};
use crate::skeleton::Skeleton;
use nalgebra::Vector2;

/// Farthest apart (as a fraction of the figure's size, the diagonal of its
/// bounding box) two strokes' points for one joint may be before a warning.
pub const JOIN_TOLERANCE: f64 = 0.05;
/// Nearest (as a fraction of the figure's size) a stroke's start must come
/// to a stroke of its trunk to count as drawn from it.
pub const ATTACH_TOLERANCE: f64 = 0.02;

/// The 2D joints of one drawn figure.
#[derive(Debug, Clone, PartialEq)]
pub struct FigurePoints {
    /// Every joint's point in panel pixels (y down); `None` where nothing
    /// places it.
    pub points: Vec<Option<Vector2<f64>>>,
    /// Which joints a stroke drew (a limb's first joint drawn on the trunk
    /// is drawn, though it has no point; a pelvis put between the hips is
    /// not drawn, though it has a point).
    pub drawn: Vec<bool>,
    /// The stroke (index into the figure's strokes) that placed each joint,
    /// the first one where several did.
    pub strokes: Vec<Option<usize>>,
    /// Which joints a stroke marked with a point of their own: one point
    /// per joint, a stroke's ends, a circle's edges. A joint a chain stroke
    /// places along its line by the bone lengths is drawn but not marked:
    /// where it lies says nothing about the body's proportions.
    pub marked: Vec<bool>,
}

impl FigurePoints {
    /// The size of the figure: the diagonal of the bounding box of its
    /// points (0 without points).
    pub fn size(&self) -> f64 {
        size(self.points.iter().flatten().copied())
    }

    /// The stroke that drew the bone from joint `from` to joint `to`: one
    /// that placed both, else the one that placed `to`.
    pub fn stroke_of_bone(&self, strokes: &[Stroke], from: usize, to: usize) -> Option<usize> {
        strokes
            .iter()
            .position(|s| s.joints.contains(&from) && s.joints.contains(&to))
            .or(self.strokes.get(to).copied().flatten())
    }
}

/// The diagonal of the bounding box of `points` (0 when empty).
fn size(points: impl Iterator<Item = Vector2<f64>>) -> f64 {
    let mut lo = Vector2::repeat(f64::INFINITY);
    let mut hi = Vector2::repeat(f64::NEG_INFINITY);
    let mut any = false;
    for p in points {
        lo = lo.inf(&p);
        hi = hi.sup(&p);
        any = true;
    }
    if any {
        (hi - lo).norm()
    } else {
        0.0
    }
}

/// Length (in units of the character's height) of the path through the
/// joint tree from joint `a` to joint `b`.
pub fn path_length(skeleton: &Skeleton, a: usize, b: usize) -> f64 {
    let bone = |j: usize| {
        let o = skeleton.joints[j].offset;
        (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]).sqrt()
    };
    let ancestors = |mut j: usize| {
        let mut out = vec![j];
        while let Some(p) = skeleton.joints[j].parent {
            // Joints are stored parents first; anything else is a broken
            // tree, walked no further.
            if p >= j {
                break;
            }
            out.push(p);
            j = p;
        }
        out
    };
    let (up_a, up_b) = (ancestors(a), ancestors(b));
    let Some((ia, ib)) = up_a
        .iter()
        .enumerate()
        .find_map(|(i, j)| up_b.iter().position(|k| k == j).map(|k| (i, k)))
    else {
        return 0.0;
    };
    let sum = |chain: &[usize]| chain.iter().map(|&j| bone(j)).sum::<f64>();
    sum(&up_a[..ia]) + sum(&up_b[..ib])
}

/// Where one stroke puts the joints of its chain: (joint, point) pairs;
/// the joints between a stroke's ends are marked by it only when it has one
/// point per joint ([`stroke_marks`]).
fn place_stroke(
    stroke: &[Vector2<f64>],
    chain: &[usize],
    skeleton: &Skeleton,
) -> Vec<(usize, Vector2<f64>)> {
    let (n, m) = (stroke.len(), chain.len());
    if n == 0 || m == 0 {
        return Vec::new();
    }
    if m == 1 || n == 1 {
        return vec![(chain[0], stroke[0])];
    }
    if n == m {
        return chain.iter().copied().zip(stroke.iter().copied()).collect();
    }
    let arc = cumulative(stroke.windows(2).map(|w| (w[1] - w[0]).norm()));
    let bones = cumulative(chain.windows(2).map(|w| path_length(skeleton, w[0], w[1])));
    let (arc_total, bone_total) = (arc[n - 1], bones[m - 1]);
    if n == 2 {
        return vec![(chain[0], stroke[0]), (chain[m - 1], stroke[1])];
    }
    (0..m)
        .map(|i| {
            let share = if bone_total > 0.0 {
                bones[i] / bone_total
            } else {
                i as f64 / (m - 1) as f64
            };
            let at = share * arc_total;
            (chain[i], point_at(stroke, &arc, at))
        })
        .collect()
}

/// Whether the `i`-th joint of a chain of `m` joints drawn with `n` points
/// has a point of its own: with one point per joint every joint has; else
/// only the stroke's ends do.
fn stroke_marks(n: usize, m: usize, i: usize) -> bool {
    n == m || i == 0 || (n >= 2 && i + 1 == m)
}

/// Nearest (as a fraction of a stroke's length) its first and last points
/// must be for the stroke to be closed: a circle or an ellipse.
pub const CLOSED_TOLERANCE: f64 = 0.1;

/// Whether a stroke is closed: at least four points, its ends together.
fn is_closed(line: &[Vector2<f64>]) -> bool {
    if line.len() < 4 {
        return false;
    }
    let length: f64 = line.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    length > 0.0 && (line[line.len() - 1] - line[0]).norm() <= CLOSED_TOLERANCE * length
}

/// The joint whose point says which way is "down" for a circle drawing the
/// last bone of `chain`: the joint before that bone's start (for `head` =
/// neck → head → head_end, the neck).
fn circle_reference(skeleton: &Skeleton, chain: &[usize]) -> Option<usize> {
    match chain.len() {
        0 | 1 => None,
        2 => skeleton.joints.get(chain[0])?.parent,
        m => Some(chain[m - 3]),
    }
}

/// The mean of a joint's placements so far.
fn mean_of(list: &[(Vector2<f64>, usize)]) -> Option<Vector2<f64>> {
    (!list.is_empty())
        .then(|| list.iter().map(|(p, _)| p).sum::<Vector2<f64>>() / list.len() as f64)
}

/// Where a closed stroke puts the joints of its chain: the last bone is
/// the circle's (or ellipse's) diameter along the direction from the
/// centre towards `toward` (the point of the joint before the bone, the
/// neck for a head), else straight down the panel: the bone's start at the
/// circle's edge on that side, its end on the opposite edge.
fn place_circle(
    line: &[Vector2<f64>],
    chain: &[usize],
    toward: Option<Vector2<f64>>,
) -> Vec<(usize, Vector2<f64>)> {
    let m = chain.len();
    if m < 2 || line.len() < 2 {
        return Vec::new();
    }
    // The closing point repeats the first.
    let ring = &line[..line.len() - 1];
    let centre = ring.iter().sum::<Vector2<f64>>() / ring.len() as f64;
    let down = toward
        .map(|t| t - centre)
        .filter(|d| d.norm() > 1e-9)
        .map_or(Vector2::new(0.0, 1.0), |d| d.normalize());
    let reach = |d: Vector2<f64>| {
        ring.iter()
            .map(|p| (p - centre).dot(&d))
            .fold(0.0, f64::max)
    };
    vec![
        (chain[m - 2], centre + down * reach(down)),
        (chain[m - 1], centre - down * reach(-down)),
    ]
}

/// Running sums starting at 0.
fn cumulative(steps: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut out = vec![0.0];
    for s in steps {
        let last = *out.last().expect("starts with 0");
        out.push(last + s);
    }
    out
}

/// The point at arc length `at` along the polyline `stroke` whose
/// cumulative lengths are `arc`.
fn point_at(stroke: &[Vector2<f64>], arc: &[f64], at: f64) -> Vector2<f64> {
    let last = stroke.len() - 1;
    if at >= arc[last] {
        return stroke[last];
    }
    let k = arc.partition_point(|&a| a <= at).clamp(1, last);
    let piece = arc[k] - arc[k - 1];
    let t = if piece > 0.0 {
        (at - arc[k - 1]) / piece
    } else {
        0.0
    };
    stroke[k - 1] + (stroke[k] - stroke[k - 1]) * t
}

/// Distance from `p` to the polyline `line`.
fn distance_to_polyline(p: Vector2<f64>, line: &[Vector2<f64>]) -> f64 {
    match line {
        [] => f64::INFINITY,
        [one] => (p - one).norm(),
        _ => line
            .windows(2)
            .map(|w| {
                let d = w[1] - w[0];
                let len2 = d.norm_squared();
                let t = if len2 > 0.0 {
                    ((p - w[0]).dot(&d) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (p - (w[0] + d * t)).norm()
            })
            .fold(f64::INFINITY, f64::min),
    }
}

/// Whether joint `a` is a proper ancestor of joint `j`.
fn is_ancestor(skeleton: &Skeleton, a: usize, mut j: usize) -> bool {
    while let Some(p) = skeleton.joints[j].parent {
        if p >= j {
            return false;
        }
        if p == a {
            return true;
        }
        j = p;
    }
    false
}

/// The 2D joints of a figure drawn with `strokes` on `skeleton` (see the
/// module documentation). Joint indices outside the skeleton and points
/// that are not finite are ignored.
pub fn joint_points(strokes: &[Stroke], skeleton: &Skeleton) -> Warned<FigurePoints> {
    let n = skeleton.joints.len();
    let polylines: Vec<Vec<Vector2<f64>>> = strokes
        .iter()
        .map(|s| {
            s.points
                .iter()
                .filter(|p| p.iter().all(|x| x.is_finite()))
                .map(|p| Vector2::new(p[0], p[1]))
                .collect()
        })
        .collect();
    let chains: Vec<Vec<usize>> = strokes
        .iter()
        .map(|s| s.joints.iter().copied().filter(|&j| j < n).collect())
        .collect();
    let figure_size = size(polylines.iter().flatten().copied());

    // Every placement of every joint, stroke by stroke.
    let mut placed: Vec<Vec<(Vector2<f64>, usize)>> = vec![Vec::new(); n];
    let mut marked = vec![false; n];
    // Joints drawn on the trunk: drawn, but given no point.
    let mut on_trunk_by: Vec<Option<usize>> = vec![None; n];
    let closed: Vec<bool> = polylines.iter().map(|l| is_closed(l)).collect();
    for (k, (line, chain)) in polylines.iter().zip(&chains).enumerate() {
        if closed[k] {
            continue;
        }
        let mut pairs = place_stroke(line, chain, skeleton);
        let is_chain = skeleton
            .limb(&strokes[k].limb)
            .is_some_and(|l| l.chain && l.joints == strokes[k].joints);
        if let (true, Some(&first)) = (is_chain, chain.first()) {
            // A chain that starts on a joint another stroke runs through
            // (an arm from the body line's chest) branches off it there.
            let branches = chains.iter().enumerate().any(|(o, c)| {
                o != k && c.len() > 2 && c[1..c.len() - 1].contains(&first) && !closed[o]
            });
            if branches && chain.len() > 1 {
                pairs.retain(|(j, _)| *j != first);
                on_trunk_by[first].get_or_insert(k);
            }
        } else if let (Some(&first), Some(&start)) = (chain.first(), line.first()) {
            let shared = chains
                .iter()
                .enumerate()
                .any(|(o, c)| o != k && c.contains(&first));
            let on_trunk = !shared
                && chains
                    .iter()
                    .zip(&polylines)
                    .enumerate()
                    .any(|(o, (c, l))| {
                        o != k
                            && c.iter().any(|&a| is_ancestor(skeleton, a, first))
                            && distance_to_polyline(start, l) <= ATTACH_TOLERANCE * figure_size
                    });
            // Not a collar (two joints): its first point is the shoulder itself.
            if on_trunk && chain.len() > 2 {
                pairs.retain(|(j, _)| *j != first);
                on_trunk_by[first] = Some(k);
            }
        }
        for (j, p) in pairs {
            let i = chain.iter().position(|&c| c == j).unwrap_or(0);
            marked[j] |= stroke_marks(line.len(), chain.len(), i);
            placed[j].push((p, k));
        }
    }

    // Closed strokes (a head drawn as a circle), once the others are placed.
    for (k, (line, chain)) in polylines.iter().zip(&chains).enumerate() {
        if closed[k] {
            let toward = circle_reference(skeleton, chain)
                .and_then(|r| mean_of(&placed[r]))
                .filter(|_| !chain.is_empty());
            for (j, p) in place_circle(line, chain, toward) {
                marked[j] = true;
                placed[j].push((p, k));
            }
        }
    }

    let mut warnings = Vec::new();
    let mut points: Vec<Option<Vector2<f64>>> = vec![None; n];
    let mut drawn = vec![false; n];
    let mut sources: Vec<Option<usize>> = vec![None; n];
    for j in 0..n {
        let list = &placed[j];
        let Some(&(_, first)) = list.first() else {
            if let Some(k) = on_trunk_by[j] {
                drawn[j] = true;
                sources[j] = Some(k);
            }
            continue;
        };
        let mean = list.iter().map(|(p, _)| p).sum::<Vector2<f64>>() / list.len() as f64;
        let spread = list
            .iter()
            .map(|(p, _)| (p - mean).norm() * 2.0)
            .fold(0.0, f64::max);
        if spread > JOIN_TOLERANCE * figure_size {
            warnings.push(not_joined(strokes, skeleton, j, list, spread));
        }
        points[j] = Some(mean);
        drawn[j] = true;
        sources[j] = Some(first);
    }
    place_pelvis_between_hips(skeleton, &mut points, &drawn, figure_size);
    Warned {
        value: FigurePoints {
            marked: (0..n).map(|j| marked[j] && points[j].is_some()).collect(),
            points,
            drawn,
            strokes: sources,
        },
        warnings,
    }
}

/// A pelvis not drawn goes between the drawn hips (`thigh.l`, `thigh.r`).
fn place_pelvis_between_hips(
    skeleton: &Skeleton,
    points: &mut [Option<Vector2<f64>>],
    drawn: &[bool],
    figure_size: f64,
) {
    let Some(root) = skeleton.joints.iter().position(|j| j.parent.is_none()) else {
        return;
    };
    if points[root].is_some() {
        return;
    }
    let (Some(l), Some(r)) = (skeleton.joint("thigh.l"), skeleton.joint("thigh.r")) else {
        return;
    };
    if let (true, true, Some(a), Some(b)) = (drawn[l], drawn[r], points[l], points[r]) {
        points[root] = Some((a + b) / 2.0);
        // Both legs drawn from one point: that point is the pelvis, and the
        // hips were not drawn.
        if (a - b).norm() <= ATTACH_TOLERANCE * figure_size {
            points[l] = None;
            points[r] = None;
        }
    }
}

/// W0403: strokes that place one joint do not meet there.
fn not_joined(
    strokes: &[Stroke],
    skeleton: &Skeleton,
    joint: usize,
    list: &[(Vector2<f64>, usize)],
    spread: f64,
) -> Diagnostic {
    let name = &skeleton.joints[joint].name;
    let mut d = Diagnostic::warning(
        "W0403",
        format!(
            "the strokes that meet at `{name}` are {:.0} px apart",
            spread
        ),
    );
    let mut seen: Vec<usize> = Vec::new();
    for &(_, k) in list {
        if !seen.contains(&k) {
            seen.push(k);
            d = d.at(
                strokes[k].span,
                format!("`{}` puts `{name}` here", strokes[k].limb),
            );
        }
    }
    d.with_help(format!(
        "start and end these strokes at the same point; `{name}` is placed between them"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::{FileId, Span};

    fn stroke(skeleton: &Skeleton, limb: &str, points: &[[f64; 2]]) -> Stroke {
        Stroke {
            limb: limb.to_string(),
            joints: skeleton.limb(limb).expect("a humanoid limb").joints.clone(),
            points: points.to_vec(),
            span: Span::new(FileId(0), 0, 1),
        }
    }

    fn at(f: &FigurePoints, s: &Skeleton, name: &str) -> Option<[f64; 2]> {
        f.points[s.joint(name).expect("a joint")].map(|p| [p.x, p.y])
    }

    #[test]
    fn one_point_per_joint_maps_one_to_one() {
        let s = crate::stdlib::humanoid();
        let f = joint_points(
            &[stroke(s, "arm.l", &[[0.0, 0.0], [10.0, 0.0], [20.0, 5.0]])],
            s,
        );
        assert!(f.warnings.is_empty());
        assert_eq!(at(&f.value, s, "upper_arm.l"), Some([0.0, 0.0]));
        assert_eq!(at(&f.value, s, "forearm.l"), Some([10.0, 0.0]));
        assert_eq!(at(&f.value, s, "hand.l"), Some([20.0, 5.0]));
        assert_eq!(at(&f.value, s, "pelvis"), None);
    }

    #[test]
    fn many_points_are_resampled_by_bone_length() {
        let s = crate::stdlib::humanoid();
        // A straight leg drawn with 101 points from y = 0 to y = 491 px:
        // thigh 0.245 and shin 0.246 of the height, so the knee is at 245.
        let pts: Vec<[f64; 2]> = (0..=100).map(|i| [0.0, 4.91 * i as f64]).collect();
        let f = joint_points(&[stroke(s, "leg.l", &pts)], s).value;
        let knee = at(&f, s, "shin.l").unwrap();
        assert!((knee[1] - 245.0).abs() < 1e-9, "{knee:?}");
        assert_eq!(at(&f, s, "foot.l"), Some([0.0, 491.0]));
        // Along a bent polyline the knee is at its share of the arc length.
        let bent = [[0.0, 0.0], [0.0, 100.0], [100.0, 100.0], [100.0, 191.0]];
        let f = joint_points(&[stroke(s, "leg.l", &bent)], s).value;
        let knee = at(&f, s, "shin.l").unwrap();
        let share = 0.245 / 0.491 * 291.0;
        assert!(
            (knee[0] - (share - 100.0)).abs() < 1e-9 && knee[1] == 100.0,
            "{knee:?}"
        );
    }

    #[test]
    fn fewer_points_resample_and_two_points_place_the_ends() {
        let s = crate::stdlib::humanoid();
        // pelvis → spine 0.06, → chest 0.12, → neck 0.11 of the height:
        // along 290 px of straight spine, the chest is 180 px up.
        let spine = stroke(s, "spine", &[[0.0, 290.0], [0.0, 40.0], [0.0, 0.0]]);
        let f = joint_points(&[spine], s).value;
        assert_eq!(at(&f, s, "pelvis"), Some([0.0, 290.0]));
        let chest = at(&f, s, "chest").unwrap();
        assert!((chest[1] - 110.0).abs() < 1e-9, "{chest:?}");
        assert_eq!(at(&f, s, "neck"), Some([0.0, 0.0]));
        let arm = stroke(s, "arm.l", &[[0.0, 0.0], [100.0, 0.0]]);
        let f = joint_points(&[arm], s).value;
        assert_eq!(at(&f, s, "upper_arm.l"), Some([0.0, 0.0]));
        assert_eq!(at(&f, s, "forearm.l"), None);
        assert_eq!(at(&f, s, "hand.l"), Some([100.0, 0.0]));
    }

    #[test]
    fn shared_ends_are_joined_and_limbs_drawn_from_the_trunk_leave_their_first_joint() {
        let s = crate::stdlib::humanoid();
        let strokes = [
            stroke(
                s,
                "spine",
                &[[210.0, 300.0], [210.0, 180.0], [212.0, 150.0]],
            ),
            stroke(s, "head", &[[214.0, 152.0], [214.0, 120.0]]),
            stroke(
                s,
                "arm.l",
                &[[210.0, 185.0], [185.0, 230.0], [170.0, 270.0]],
            ),
            stroke(
                s,
                "leg.l",
                &[[210.0, 300.0], [200.0, 380.0], [195.0, 460.0]],
            ),
        ];
        let f = joint_points(&strokes, s);
        assert!(f.warnings.is_empty(), "{:?}", f.warnings);
        assert_eq!(at(&f.value, s, "neck"), Some([213.0, 151.0]));
        assert_eq!(at(&f.value, s, "upper_arm.l"), None);
        assert!(f.value.drawn[s.joint("upper_arm.l").unwrap()]);
        assert_eq!(at(&f.value, s, "forearm.l"), Some([185.0, 230.0]));
        assert_eq!(at(&f.value, s, "thigh.l"), None);
        assert_eq!(at(&f.value, s, "shin.l"), Some([200.0, 380.0]));
    }

    #[test]
    fn strokes_that_miss_each_other_are_joined_with_a_warning() {
        let s = crate::stdlib::humanoid();
        let strokes = [
            stroke(s, "spine", &[[0.0, 300.0], [0.0, 180.0], [0.0, 150.0]]),
            stroke(s, "head", &[[60.0, 150.0], [60.0, 120.0]]),
        ];
        let f = joint_points(&strokes, s);
        assert_eq!(f.warnings.len(), 1);
        assert_eq!(f.warnings[0].code, "W0403");
        assert_eq!(f.warnings[0].labels.len(), 2);
        assert_eq!(at(&f.value, s, "neck"), Some([30.0, 150.0]));
    }

    #[test]
    fn a_pelvis_goes_between_the_hips() {
        let s = crate::stdlib::humanoid();
        let strokes = [
            stroke(s, "leg.l", &[[10.0, 0.0], [10.0, 100.0], [10.0, 200.0]]),
            stroke(s, "leg.r", &[[-10.0, 0.0], [-10.0, 100.0], [-10.0, 200.0]]),
        ];
        let f = joint_points(&strokes, s).value;
        assert_eq!(at(&f, s, "pelvis"), Some([0.0, 0.0]));
        assert!(!f.drawn[0]);
        assert_eq!(at(&f, s, "thigh.l"), Some([10.0, 0.0]));
    }

    #[test]
    fn broken_input_does_not_panic() {
        let s = crate::stdlib::humanoid();
        let mut bad = stroke(s, "arm.l", &[[f64::NAN, 0.0], [1.0, 1.0]]);
        bad.joints.push(10_000);
        let empty = Stroke {
            points: Vec::new(),
            ..stroke(s, "leg.r", &[])
        };
        let f = joint_points(&[bad, empty], s);
        assert_eq!(f.value.points.len(), s.joints.len());
    }

    /// The joints of `chain` from `a` along a straight line in direction
    /// `dir`, at `scale` px per unit of height.
    fn straight(
        s: &Skeleton,
        chain: &[&str],
        a: [f64; 2],
        dir: [f64; 2],
        scale: f64,
    ) -> Vec<[f64; 2]> {
        let mut at = 0.0;
        let mut out = vec![a];
        for w in chain.windows(2) {
            at += path_length(s, s.joint(w[0]).unwrap(), s.joint(w[1]).unwrap()) * scale;
            out.push([a[0] + dir[0] * at, a[1] + dir[1] * at]);
        }
        out
    }

    fn close(a: Option<[f64; 2]>, b: [f64; 2], tol: f64) -> bool {
        a.is_some_and(|a| (a[0] - b[0]).abs() <= tol && (a[1] - b[1]).abs() <= tol)
    }

    #[test]
    fn chains_place_their_joints_by_arc_length_in_proportion_to_bone_lengths() {
        let s = crate::stdlib::humanoid();
        let names = ["pelvis", "spine", "chest", "neck", "head"];
        let want = straight(s, &names, [100.0, 400.0], [0.0, -1.0], 500.0);
        // 11 unmarked points evenly along the same line, from the pelvis
        // to the head: each joint lands at its share of the bone lengths.
        let top = want[4][1];
        let pts: Vec<[f64; 2]> = (0..=10)
            .map(|i| [100.0, 400.0 + (top - 400.0) * i as f64 / 10.0])
            .collect();
        let f = joint_points(&[stroke(s, "body", &pts)], s);
        assert!(f.warnings.is_empty(), "{:?}", f.warnings);
        for (name, w) in names.iter().zip(&want) {
            assert!(
                close(at(&f.value, s, name), *w, 1e-9),
                "{name}: {:?} vs {w:?}",
                at(&f.value, s, name)
            );
        }
        // Along a bent arm (chest → shoulder → upper arm → forearm → hand)
        // with 9 points, the elbow is at its share of the arc length.
        let bent: Vec<[f64; 2]> = (0..9)
            .map(|i| {
                let t = i as f64 / 8.0;
                [300.0 * t, 100.0 * (std::f64::consts::PI * t).sin()]
            })
            .collect();
        let f = joint_points(&[stroke(s, "whole-arm.l", &bent)], s).value;
        let arc = cumulative(
            bent.windows(2)
                .map(|w| (Vector2::from(w[1]) - Vector2::from(w[0])).norm()),
        );
        let line: Vec<Vector2<f64>> = bent.iter().map(|p| Vector2::from(*p)).collect();
        let chest = s.joint("chest").unwrap();
        let elbow = s.joint("forearm.l").unwrap();
        let hand = s.joint("hand.l").unwrap();
        let share = path_length(s, chest, elbow) / path_length(s, chest, hand);
        let expect = point_at(&line, &arc, share * arc[8]);
        assert!(close(at(&f, s, "forearm.l"), [expect.x, expect.y], 1e-9));
        assert_eq!(at(&f, s, "hand.l"), Some([300.0, bent[8][1]]));
    }

    #[test]
    fn only_points_of_their_own_mark_joints() {
        let s = crate::stdlib::humanoid();
        let j = |name: &str| s.joint(name).unwrap();
        // Nine points along a whole arm: its ends are marked, the joints
        // placed between them by the bone lengths are drawn but not marked.
        let bent: Vec<[f64; 2]> = (0..9).map(|i| [30.0 * i as f64, 5.0 * i as f64]).collect();
        let f = joint_points(&[stroke(s, "whole-arm.l", &bent)], s).value;
        assert!(f.marked[j("chest")] && f.marked[j("hand.l")]);
        for name in ["shoulder.l", "upper_arm.l", "forearm.l"] {
            assert!(f.drawn[j(name)] && !f.marked[j(name)], "{name}");
        }
        // One point per joint marks every joint of the stroke.
        let arm = [
            [0.0, 0.0],
            [20.0, 0.0],
            [50.0, 0.0],
            [80.0, 10.0],
            [110.0, 20.0],
        ];
        let f = joint_points(&[stroke(s, "whole-arm.l", &arm)], s).value;
        for name in ["chest", "shoulder.l", "upper_arm.l", "forearm.l", "hand.l"] {
            assert!(f.marked[j(name)], "{name}");
        }
        assert!(!f.marked[j("pelvis")]);
    }

    #[test]
    fn a_chain_with_one_point_per_joint_puts_the_joints_on_the_points() {
        let s = crate::stdlib::humanoid();
        let pts = [
            [0.0, 0.0],
            [3.0, 40.0],
            [-2.0, 90.0],
            [5.0, 150.0],
            [20.0, 160.0],
        ];
        let f = joint_points(&[stroke(s, "whole-leg.l", &pts)], s).value;
        for (name, p) in ["pelvis", "thigh.l", "shin.l", "foot.l", "toe.l"]
            .iter()
            .zip(pts)
        {
            assert_eq!(at(&f, s, name), Some(p), "{name}");
        }
    }

    #[test]
    fn an_arm_chain_branches_off_the_body_line() {
        let s = crate::stdlib::humanoid();
        let body = stroke(
            s,
            "body",
            &[
                [0.0, 300.0],
                [0.0, 250.0],
                [0.0, 200.0],
                [0.0, 150.0],
                [0.0, 130.0],
            ],
        );
        // Starts 12 px off the body's chest: the body places the chest, the
        // arm only its own joints, and no joining warning.
        let arm = stroke(
            s,
            "whole-arm.l",
            &[
                [12.0, 205.0],
                [30.0, 200.0],
                [60.0, 220.0],
                [90.0, 250.0],
                [110.0, 280.0],
            ],
        );
        let f = joint_points(&[body, arm], s);
        assert!(f.warnings.is_empty(), "{:?}", f.warnings);
        assert_eq!(at(&f.value, s, "chest"), Some([0.0, 200.0]));
        assert_eq!(at(&f.value, s, "shoulder.l"), Some([30.0, 200.0]));
        assert_eq!(at(&f.value, s, "hand.l"), Some([110.0, 280.0]));
    }

    #[test]
    fn a_closed_head_stroke_is_a_circle_from_the_neck_up() {
        let s = crate::stdlib::humanoid();
        let ring: Vec<[f64; 2]> = (0..=16)
            .map(|i| {
                let a = std::f64::consts::TAU * (i % 16) as f64 / 16.0;
                [100.0 + 20.0 * a.sin(), 100.0 + 20.0 * a.cos()]
            })
            .collect();
        // Alone, the head hangs down the panel: head at the bottom, its end
        // at the top.
        let f = joint_points(&[stroke(s, "head", &ring)], s).value;
        assert!(close(at(&f, s, "head"), [100.0, 120.0], 1e-9));
        assert!(close(at(&f, s, "head_end"), [100.0, 80.0], 1e-9));
        assert_eq!(at(&f, s, "neck"), None);
        // With a spine leaning right, "down" is towards the neck.
        let spine = stroke(
            s,
            "spine",
            &[
                [160.0, 240.0],
                [130.0, 160.0],
                [100.0 + 60.0 * 0.6, 100.0 + 60.0 * 0.8],
            ],
        );
        let f = joint_points(&[spine, stroke(s, "head", &ring)], s).value;
        assert!(
            close(at(&f, s, "head"), [112.0, 116.0], 1.0),
            "{:?}",
            at(&f, s, "head")
        );
        assert!(
            close(at(&f, s, "head_end"), [88.0, 84.0], 1.0),
            "{:?}",
            at(&f, s, "head_end")
        );
    }

    #[test]
    fn path_lengths_go_through_the_common_ancestor() {
        let s = crate::stdlib::humanoid();
        let (l, r) = (s.joint("thigh.l").unwrap(), s.joint("thigh.r").unwrap());
        let hip = (0.055f64.powi(2) + 0.02f64.powi(2)).sqrt();
        assert!((path_length(s, l, r) - 2.0 * hip).abs() < 1e-12);
        assert_eq!(path_length(s, l, l), 0.0);
    }
}
