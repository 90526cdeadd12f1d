//! Example-based in-betweening in the ICA feature space (paper section 3.3;
//! brief, "Synthesis"), for any skeleton a [`PostureSpace`] describes.
//!
//! For each pair of consecutive keys: project both into the feature space,
//! find the cheapest clip piece ([`MotionDatabase::best_piece`]), time-warp
//! it to the gap, place its root path at the first key (the root paths of
//! many pieces combined as [`root_blend`](super::root_blend) describes),
//! and bend posture and root through both keys with a smooth displacement
//! whose slopes give one velocity at every key, so that consecutive pieces
//! join without a jump.
//! Where no piece is cheap enough, a spline in feature space is used instead
//! and a warning names the two keys.

use super::action::{fade, Action};
use super::displacement::{displace, Base, Ends};
use super::hermite::segment;
use super::matching::{
    theta_of_features, Context, MatchOptions, MotionDatabase, Neighbour, Piece, ROOT_RATES,
};
use super::root::{nearest_turn, relative, ChordMap, RootState};
use super::root_blend::{
    deviation_gain, from_logs, leg_log_weight, median_weights, scale_deviation, travel_log_weight,
};
use super::timewarp::{sample_row, slope, warp, warp_times};
use crate::diag::{Diagnostic, Warned};
use crate::mocap::posture::{unwrap, yaw, ROOT_PARAMS};
use crate::mocap::{Clip, PostureSpace};
use nalgebra::{Vector2, Vector3};
use ndarray::{s, Array1, Array2, ArrayView1, ArrayView2};

/// A key pose: its θ (the root's rates are ignored), where the root is and
/// at which output frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Key {
    /// The posture θ.
    pub theta: Array1<f64>,
    /// The root on the floor.
    pub root: RootState,
    /// The output frame of the key; keys are in increasing frame order.
    pub frame: usize,
    /// How warnings name the key (e.g. the panel's name).
    pub label: String,
}

/// Knobs of [`synthesize`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InbetweenOptions {
    /// The piece search.
    pub matching: MatchOptions,
    /// A piece costing more than this is refused for the spline fallback.
    pub fallback_cost: f64,
    /// How many of the cheapest pieces are averaged (1: the best only).
    pub blend: usize,
    /// Weight of a piece's root path: exp(−(cost − best cost) / temperature).
    pub temperature: f64,
    /// The same for its posture (lower: fewer pieces, whose steps are not
    /// smeared by averaging pieces out of phase).
    pub pose_temperature: f64,
    /// How far the root's velocity at a key is pulled from the pieces'
    /// towards the mean velocity between its neighbouring keys (0 to 1).
    pub key_velocity: f64,
    /// Shortest root travel (m) of a gap and of its piece for which the
    /// piece's root path is fitted onto the line between the keys (see
    /// [`ChordMap`]); 0 never fits it.
    pub chord: f64,
    /// How strongly a piece's root weight falls with the log ratio of its
    /// root travel's length to the keys' (see [`travel_log_weight`]).
    pub travel_weight: f64,
    /// How strongly it falls with the difference of the two travels
    /// relative to the keys' (see [`travel_log_weight`]).
    pub travel_vector_weight: f64,
    /// Weiszfeld steps pulling the blended root path towards the pieces'
    /// geometric median (see [`median_weights`]); 0: the weighted mean.
    pub median_steps: usize,
    /// Scale of the blended root path's deviation from the straight line
    /// between the keys (see [`deviation_gain`]).
    pub sway_gain: f64,
    /// Root travel (m) between two keys below which that deviation fades
    /// out (0: never).
    pub still_travel: f64,
    /// A piece's root weight also falls as exp(−Δ / leg_temperature) with
    /// Δ how much further its legs are from the keys' than the closest
    /// piece's ([`MotionDatabase::leg_distance`]); 0 ignores the legs.
    pub leg_temperature: f64,
}

impl Default for InbetweenOptions {
    fn default() -> InbetweenOptions {
        InbetweenOptions {
            matching: MatchOptions::default(),
            fallback_cost: 60.0,
            blend: 128,
            temperature: 8.0,
            pose_temperature: 8.0,
            key_velocity: 0.15,
            chord: 0.1,
            travel_weight: 3.0,
            travel_vector_weight: 1.0,
            median_steps: 3,
            sway_gain: 1.15,
            still_travel: 0.15,
            leg_temperature: 0.5,
        }
    }
}

/// The synthesised motion from the first key's frame to the last's.
#[derive(Debug, Clone, PartialEq)]
pub struct Synthesis {
    /// θ of every frame (the root's rates are those of `root`).
    pub theta: Array2<f64>,
    /// The root on the floor in every frame.
    pub root: Vec<RootState>,
    /// Per frame, whether each toe is planted (from the pieces' clips).
    pub contacts: Vec<[bool; 2]>,
    /// The piece used for each gap (`None`: the spline fallback).
    pub pieces: Vec<Option<Piece>>,
}

impl Synthesis {
    /// Writes frame `i` of the synthesis (decoded through `posture`) into
    /// frame `f` of `out`: every joint's rotation, the root's with its
    /// heading, and the root's position.
    pub fn write_frame(&self, posture: &PostureSpace, i: usize, out: &mut Clip, f: usize) {
        let n = out.joint_count();
        let (rotations, height) = posture.decode_pose(self.theta.row(i));
        let r = self.root[i];
        for (j, q) in rotations.iter().enumerate().take(n) {
            out.rotations[f * n + j] = if j == 0 { yaw(r.heading) * q } else { *q };
        }
        out.root_translation[f] = Vector3::new(r.position.x, height, r.position.y);
    }
}

/// One gap's curves before the displacement: posture, root and contacts.
struct Segment {
    theta: Base,
    root: Base,
    contacts: Vec<[bool; 2]>,
    piece: Option<Piece>,
}

/// `key`'s θ with every joint's rotation vector unwrapped to the one nearest
/// `near` (the same rotation, without a jump of a full turn).
fn unwrapped(key: ArrayView1<f64>, near: ArrayView1<f64>) -> Vec<f64> {
    let mut out = key.to_vec();
    let mut i = ROOT_PARAMS;
    while i + 3 <= out.len() {
        let v = unwrap(
            Vector3::new(out[i], out[i + 1], out[i + 2]),
            &Vector3::new(near[i], near[i + 1], near[i + 2]),
        );
        out[i..i + 3].copy_from_slice(v.as_slice());
        i += 3;
    }
    out
}

/// The time-warped piece of `piece`'s clip, its root path moved onto the
/// keys `a` and `b` (see [`root_placer`]).
fn piece_segment(
    db: &MotionDatabase,
    piece: Piece,
    (a, b): (&Key, &Key),
    gap: usize,
    chord: f64,
) -> Segment {
    let clip = &db.clips[piece.clip];
    let (ta, tb) = (piece.ta as f64, piece.tb as f64);
    let rate = (tb - ta) / gap as f64;
    let times = warp_times(ta, tb, gap);
    let theta = warp(clip.theta.view(), &times);
    let scale = |v: Vec<f64>| v.into_iter().map(|x| x * rate).collect::<Vec<f64>>();
    let theta = Base {
        start_slope: scale(slope(clip.theta.view(), ta)),
        end_slope: scale(slope(clip.theta.view(), tb)),
        rows: theta,
    };
    // The root channels from a frame before the piece to one after it (all
    // the slopes need), times counted from the first of them.
    let from = piece.ta.saturating_sub(1);
    let rows = clip.root_rows(from..=(piece.tb + 1).min(clip.root.len() - 1));
    let (ta, tb) = (ta - from as f64, tb - from as f64);
    let place = root_placer(rows.view(), (ta, tb), (a, b), chord);
    let mut root = Array2::zeros((times.len(), 3));
    for (i, &t) in times.iter().enumerate() {
        root.row_mut(i).assign(&ndarray::arr1(&place(&sample_row(
            rows.view(),
            t - from as f64,
        ))));
    }
    let placed_slope = |t: f64| -> Vec<f64> {
        let last = (rows.nrows() - 1) as f64;
        let (x, y) = ((t - 0.5).max(0.0), (t + 0.5).min(last));
        if y <= x {
            return vec![0.0; 3];
        }
        let (p, q) = (
            place(&sample_row(rows.view(), x)),
            place(&sample_row(rows.view(), y)),
        );
        (0..3).map(|k| (q[k] - p[k]) / (y - x) * rate).collect()
    };
    let root = Base {
        start_slope: placed_slope(ta),
        end_slope: placed_slope(tb),
        rows: root,
    };
    let contacts = times
        .iter()
        .map(|t| clip.contacts[(t.round() as usize).min(clip.contacts.len() - 1)])
        .collect();
    Segment {
        theta,
        root,
        contacts,
        piece: Some(piece),
    }
}

/// The map of a clip's root channels (x, z, heading) onto the output floor
/// for the piece `ta..tb` joining keys `a` and `b`: turned and shifted so
/// that it starts at key a with a's heading; and where both the piece and
/// the keys travel at least `chord` metres, its positions instead mapped by
/// the [`ChordMap`] of the piece's chord onto the keys' (so that it ends at
/// key b too, its sway relative to the line of travel kept), blended in
/// between `chord` and twice that.
fn root_placer<'a>(
    rows: ArrayView2<'a, f64>,
    (ta, tb): (f64, f64),
    (a, b): (&'a Key, &'a Key),
    chord: f64,
) -> impl Fn(&[f64]) -> [f64; 3] + 'a {
    let state =
        |t: f64| RootState::from_channels(sample_row(rows, t).try_into().unwrap_or([0.0; 3]));
    let (start, end) = (state(ta), state(tb));
    let turn = a.root.heading - start.heading;
    let map = (chord > 0.0)
        .then(|| {
            ChordMap::new(
                (start.position, end.position),
                (a.root.position, b.root.position),
                chord,
            )
        })
        .flatten();
    let shortest = (end.position - start.position)
        .norm()
        .min((b.root.position - a.root.position).norm());
    let weight = map.map_or(0.0, |_| {
        ((shortest - chord) / chord.max(1e-9)).clamp(0.0, 1.0)
    });
    let weight = weight * weight * (3.0 - 2.0 * weight);
    move |c: &[f64]| -> [f64; 3] {
        let s = RootState::from_channels([c[0], c[1], c[2]]);
        let r = relative(&start, &s);
        let v = crate::mocap::posture::yaw(a.root.heading) * Vector3::new(r[0], 0.0, r[1]);
        let mut p = a.root.position + Vector2::new(v.x, v.z);
        if let Some(m) = &map {
            p = p.lerp(&m.apply(s.position), weight);
        }
        [p.x, p.y, s.heading + turn]
    }
}

/// `parts` with their root weights moved towards the geometric median of
/// their root paths (see [`median_weights`]).
fn median_root_weights(
    mut parts: Vec<([f64; 2], Segment)>,
    steps: usize,
) -> Vec<([f64; 2], Segment)> {
    let prior: Vec<f64> = parts.iter().map(|(w, _)| w[1]).collect();
    let paths: Vec<ArrayView2<f64>> = parts
        .iter()
        .map(|(_, seg)| seg.root.rows.slice(s![.., 0..2]))
        .collect();
    let weights = median_weights(&paths, &prior, steps);
    for ((w, _), x) in parts.iter_mut().zip(weights) {
        w[1] = x;
    }
    parts
}

/// The weighted mean of several pieces' curves, each part with one weight
/// for its posture (and contacts, by weighted vote) and one for its root
/// path; the piece reported is the first, the cheapest.
fn blend(parts: Vec<([f64; 2], Segment)>) -> Segment {
    let total = parts
        .iter()
        .fold([0.0; 2], |t, (w, _)| [t[0] + w[0], t[1] + w[1]]);
    let mut iter = parts.into_iter();
    let Some((w0, mut out)) = iter.next() else {
        unreachable!("blend of no pieces")
    };
    let scale_base = |b: &mut Base, w: f64| {
        b.rows *= w;
        b.start_slope.iter_mut().for_each(|v| *v *= w);
        b.end_slope.iter_mut().for_each(|v| *v *= w);
    };
    let add_base = |b: &mut Base, o: &Base, w: f64| {
        b.rows.scaled_add(w, &o.rows);
        b.start_slope
            .iter_mut()
            .zip(&o.start_slope)
            .for_each(|(v, x)| *v += w * x);
        b.end_slope
            .iter_mut()
            .zip(&o.end_slope)
            .for_each(|(v, x)| *v += w * x);
    };
    let w0 = [w0[0] / total[0], w0[1] / total[1]];
    scale_base(&mut out.theta, w0[0]);
    scale_base(&mut out.root, w0[1]);
    let mut votes: Vec<[f64; 2]> = out
        .contacts
        .iter()
        .map(|c| c.map(|x| if x { w0[0] } else { 0.0 }))
        .collect();
    for (w, seg) in iter {
        let w = [w[0] / total[0], w[1] / total[1]];
        add_base(&mut out.theta, &seg.theta, w[0]);
        add_base(&mut out.root, &seg.root, w[1]);
        for (v, c) in votes.iter_mut().zip(&seg.contacts) {
            for s in 0..2 {
                if c[s] {
                    v[s] += w[0];
                }
            }
        }
    }
    out.contacts = votes.iter().map(|v| v.map(|x| x > 0.5)).collect();
    out
}

/// The fallback: a cubic spline in feature space from key `k` to `k + 1`
/// (Catmull-Rom slopes from the neighbouring keys), the root in a straight
/// line.
fn spline_segment(db: &MotionDatabase, keys: &[Key], ys: &[Array1<f64>], k: usize) -> Segment {
    let (a, b) = (&keys[k], &keys[k + 1]);
    let gap = b.frame - a.frame;
    let (p, n) = (k.saturating_sub(1), (k + 2).min(keys.len() - 1));
    let span = |i: usize, j: usize| (keys[j].frame - keys[i].frame).max(1) as f64;
    let m = ys[k].len();
    let ma: Vec<f64> = (0..m)
        .map(|c| (ys[k + 1][c] - ys[p][c]) / span(p, k + 1))
        .collect();
    let mb: Vec<f64> = (0..m).map(|c| (ys[n][c] - ys[k][c]) / span(k, n)).collect();
    let d = gap as f64;
    let y_at = |u: f64| -> Array1<f64> {
        (0..m)
            .map(|c| segment(ys[k][c], ys[k + 1][c], ma[c] * d, mb[c] * d, u))
            .collect()
    };
    let theta_at = |u: f64| theta_of_features(db.features.reconstruct(y_at(u).view()).view());
    let dim = a.theta.len();
    let mut rows = Array2::zeros((gap + 1, dim));
    for i in 0..=gap {
        rows.row_mut(i).assign(&theta_at(i as f64 / d));
    }
    let h = 0.5 / d;
    let slope_at = |u: f64| -> Vec<f64> {
        let (x, y) = ((u - h).max(0.0), (u + h).min(1.0));
        let (p, q) = (theta_at(x), theta_at(y));
        (0..dim).map(|c| (q[c] - p[c]) / ((y - x) * d)).collect()
    };
    let (ra, rb) = (a.root.channels(), b.root.channels());
    let line = (0..3).map(|c| (rb[c] - ra[c]) / d).collect::<Vec<f64>>();
    let mut root = Array2::zeros((gap + 1, 3));
    for i in 0..=gap {
        for c in 0..3 {
            root[[i, c]] = ra[c] + line[c] * i as f64;
        }
    }
    Segment {
        theta: Base {
            rows,
            start_slope: slope_at(0.0),
            end_slope: slope_at(1.0),
        },
        root: Base {
            rows: root,
            start_slope: line.clone(),
            end_slope: line,
        },
        contacts: vec![[false; 2]; gap + 1],
        piece: None,
    }
}

/// The warning of a gap filled by the spline fallback.
fn fallback_warning(db: &MotionDatabase, a: &Key, b: &Key, piece: Option<&Piece>) -> Diagnostic {
    let near = piece
        .and_then(|p| db.clips[p.clip].content.clone())
        .map(|c| format!(" (the closest is a `{c}` clip)"))
        .unwrap_or_default();
    Diagnostic::warning(
        "W0501",
        format!(
            "no clip of the library moves from the pose of {} to the pose of {} in {} frames{near}; the motion between them is a spline",
            a.label,
            b.label,
            b.frame - a.frame
        ),
    )
    .with_help("add a clip with this kind of motion (from the first pose to the second at this pace) to the library")
}

/// How the piece of one gap between two keys is found.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Guide {
    /// The cheapest pieces of every clip (the default).
    #[default]
    Search,
    /// The cheapest pieces of these clips only (database indices).
    Among(Vec<usize>),
    /// This section of a clip, faded in and out as [`super::action`]
    /// describes, and no search.
    Action(Action),
    /// The first key's pose and place held still to the second's frame,
    /// feet planted, and no search: a character that waits for its line
    /// to end.
    Hold,
}

/// The segment of a [`Guide::Hold`] gap of `gap` frames: key `a` held.
fn hold_segment(a: &Key, gap: usize) -> Segment {
    let still = |row: &[f64]| Base {
        rows: Array2::from_shape_fn((gap + 1, row.len()), |(_, c)| row[c]),
        start_slope: vec![0.0; row.len()],
        end_slope: vec![0.0; row.len()],
    };
    Segment {
        theta: still(&a.theta.to_vec()),
        root: still(&a.root.channels()),
        contacts: vec![[true; 2]; gap + 1],
        piece: None,
    }
}

/// The segment of a gap given by an [`Action`]: its piece time-warped and
/// placed like a searched one, faded in from the clip's first pose and out
/// to its last.
fn action_segment(
    db: &MotionDatabase,
    action: &Action,
    (a, b): (&Key, &Key),
    gap: usize,
    options: &InbetweenOptions,
) -> Segment {
    let mut segment = piece_segment(db, action.piece, (a, b), gap, options.chord);
    let theta = &db.clips[action.piece.clip].theta;
    let (first, last) = action.rest;
    fade(
        &mut segment.theta,
        theta.row(first),
        theta.row(last),
        action.fade,
    );
    let span = (b.root.position - a.root.position).norm();
    let gain = deviation_gain(span, options.still_travel, options.sway_gain);
    if gain != 1.0 {
        let ends = (a.root.position, b.root.position);
        scale_deviation(&mut segment.root, ends, gain);
    }
    segment
}

/// Synthesises the motion through `keys` (at least one; frames increasing).
pub fn synthesize(
    db: &MotionDatabase,
    keys: &[Key],
    options: &InbetweenOptions,
) -> Warned<Synthesis> {
    synthesize_guided(db, keys, options, &[])
}

/// [`synthesize`] with the piece of gap k (from key k to k + 1) found as
/// `guides[k]` says ([`Guide::Search`] for gaps past the end of `guides`).
pub fn synthesize_guided(
    db: &MotionDatabase,
    keys: &[Key],
    options: &InbetweenOptions,
    guides: &[Guide],
) -> Warned<Synthesis> {
    let mut warnings = Vec::new();
    let ys: Vec<Array1<f64>> = keys.iter().map(|k| db.project(k.theta.view())).collect();
    let mut segments: Vec<Segment> = Vec::new();
    for k in 0..keys.len().saturating_sub(1) {
        let (a, b) = (&keys[k], &keys[k + 1]);
        let gap = b.frame.saturating_sub(a.frame).max(1);
        let travel = relative(&a.root, &b.root);
        let context = Context {
            before: k.checked_sub(1).map(|p| Neighbour {
                y: ys[p].view(),
                frames: keys[k].frame.saturating_sub(keys[p].frame),
                travel: relative(&keys[p].root, &a.root),
            }),
            after: keys.get(k + 2).map(|n| Neighbour {
                y: ys[k + 2].view(),
                frames: n.frame.saturating_sub(b.frame),
                travel: relative(&b.root, &n.root),
            }),
        };
        let among = match guides.get(k) {
            Some(Guide::Action(action)) => {
                segments.push(action_segment(db, action, (a, b), gap, options));
                continue;
            }
            Some(Guide::Hold) => {
                segments.push(hold_segment(a, gap));
                continue;
            }
            Some(Guide::Among(clips)) => Some(clips.as_slice()),
            _ => None,
        };
        let pieces = db.best_pieces_among(
            ys[k].view(),
            ys[k + 1].view(),
            travel,
            gap,
            &context,
            &options.matching,
            options.blend.max(1),
            among,
        );
        let segment = match pieces.first() {
            Some(p) if p.cost <= options.fallback_cost => {
                let span = (b.root.position - a.root.position).norm();
                let legs: Vec<f64> = pieces
                    .iter()
                    .map(|q| db.leg_distance(q, a.theta.view(), b.theta.view()))
                    .collect();
                let closest = legs.iter().copied().fold(f64::INFINITY, f64::min);
                // The root's weights in logs: cost, travel and legs.
                let root_logs: Vec<f64> = pieces
                    .iter()
                    .zip(&legs)
                    .map(|(q, legs)| {
                        -(q.cost - p.cost) / options.temperature.max(1e-9)
                            + travel_log_weight(
                                db.clips[q.clip].relative(q.ta, q.tb),
                                travel,
                                (options.travel_weight, options.travel_vector_weight),
                            )
                            + leg_log_weight(legs - closest, options.leg_temperature)
                    })
                    .collect();
                let parts: Vec<([f64; 2], Segment)> = pieces
                    .iter()
                    .zip(from_logs(&root_logs))
                    .map(|(q, root)| {
                        let pose = (-(q.cost - p.cost) / options.pose_temperature.max(1e-9)).exp();
                        (
                            [pose, root],
                            piece_segment(db, *q, (a, b), gap, options.chord),
                        )
                    })
                    .collect();
                let mut segment = blend(median_root_weights(parts, options.median_steps));
                let gain = deviation_gain(span, options.still_travel, options.sway_gain);
                if gain != 1.0 {
                    let ends = (a.root.position, b.root.position);
                    scale_deviation(&mut segment.root, ends, gain);
                }
                segment
            }
            first => {
                warnings.push(fallback_warning(db, a, b, first));
                spline_segment(db, keys, &ys, k)
            }
        };
        segments.push(segment);
    }
    // The keys' values, unwrapped and with headings nearest each piece's.
    let key_theta = |k: usize, near: ArrayView1<f64>| unwrapped(keys[k].theta.view(), near);
    let key_root = |k: usize, near: ArrayView1<f64>| {
        let mut c = keys[k].root.channels();
        c[2] = nearest_turn(c[2], near[2]);
        c.to_vec()
    };
    // One velocity per key: the mean of the two pieces' velocities there.
    let velocity = |k: usize, pick: fn(&Segment) -> &Base| -> Vec<f64> {
        let before = k.checked_sub(1).map(|i| &pick(&segments[i]).end_slope);
        let after = segments.get(k).map(|s| &pick(s).start_slope);
        match (before, after) {
            (Some(x), Some(y)) => x.iter().zip(y).map(|(p, q)| 0.5 * (p + q)).collect(),
            (Some(x), None) | (None, Some(x)) => x.clone(),
            (None, None) => Vec::new(),
        }
    };
    // The root's velocity at a key: the pieces', blended with the keys' own
    // (the travel between the neighbouring keys, per frame) by
    // `options.key_velocity`.
    let root_velocity = |k: usize| -> Vec<f64> {
        let mut v = velocity(k, |s| &s.root);
        let (p, n) = (k.saturating_sub(1), (k + 1).min(keys.len() - 1));
        let span = keys[n].frame.saturating_sub(keys[p].frame);
        if options.key_velocity > 0.0 && span > 0 && v.len() >= 2 {
            let d = (keys[n].root.position - keys[p].root.position) / span as f64;
            for (c, x) in [d.x, d.y].into_iter().enumerate() {
                v[c] += options.key_velocity * (x - v[c]);
            }
        }
        v
    };
    let first = keys.first().map_or(0, |k| k.frame);
    let frames = keys.last().map_or(0, |k| k.frame + 1 - first);
    let dim = db.posture.dim();
    let mut theta = Array2::zeros((frames, dim));
    let mut root = vec![RootState::default(); frames];
    let mut contacts = vec![[false; 2]; frames];
    for (k, seg) in segments.iter().enumerate() {
        let last = seg.theta.rows.nrows() - 1;
        let (ta, tb) = (
            key_theta(k, seg.theta.rows.row(0)),
            key_theta(k + 1, seg.theta.rows.row(last)),
        );
        let (ra, rb) = (
            key_root(k, seg.root.rows.row(0)),
            key_root(k + 1, seg.root.rows.row(last)),
        );
        let mut bent = displace(
            &seg.theta,
            &Ends {
                values: (&ta, &tb),
                velocities: (&velocity(k, |s| &s.theta), &velocity(k + 1, |s| &s.theta)),
            },
        );
        let path = displace(
            &seg.root,
            &Ends {
                values: (&ra, &rb),
                velocities: (&root_velocity(k), &root_velocity(k + 1)),
            },
        );
        bent.slice_mut(s![.., ROOT_RATES]).fill(0.0);
        let offset = keys[k].frame - first;
        for i in 0..=last {
            theta.row_mut(offset + i).assign(&bent.row(i));
            let r = path.row(i);
            root[offset + i] = RootState::from_channels([r[0], r[1], r[2]]);
            contacts[offset + i] = seg.contacts[i];
        }
    }
    // Keys exactly as given (their θ as encoded, not unwrapped).
    for key in keys {
        let f = key.frame - first;
        theta.row_mut(f).assign(&key.theta);
        root[f] = key.root;
    }
    Warned {
        value: Synthesis {
            theta,
            root,
            contacts,
            pieces: segments.iter().map(|s| s.piece).collect(),
        },
        warnings,
    }
}
