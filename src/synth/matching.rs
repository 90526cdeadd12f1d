//! The motion database of the sample clips in the ICA feature space, and the
//! search for the clip piece that best joins two key poses (paper section
//! 3.3; brief, "Synthesis").
//!
//! For keys a, b with gap d frames the cost of clip c and times τa < τb is
//! ‖y_c(τa) − y_a‖² + ‖y_c(τb) − y_b‖² + λ·log²((τb−τa)/d) plus
//! μ·‖r_c(τa, τb) − r_ab‖², where the last term, our addition, compares the
//! root's travel (displacement in the heading frame and turn) of the piece
//! with the one between the keys.

use super::contact::find_legs;
use super::root::{relative_turned, root_path, RootState};
use crate::diag::{Diagnostics, Warned};
use crate::ica::{FeatureSpace, IcaSettings};
use crate::mocap::posture::ROOT_PARAMS;
use crate::mocap::{Clip, PostureSpace};
use ndarray::{s, Array1, Array2, ArrayView1, ArrayView2, Axis};

/// Indices of θ that are rates of the root (velocity x, z and yaw rate):
/// a single key pose does not know them, so they are not pose features.
pub const ROOT_RATES: std::ops::Range<usize> = 1..ROOT_PARAMS;

/// The pose features of θ: every entry except the root's rates.
pub fn pose_features(theta: ArrayView1<f64>) -> Array1<f64> {
    theta
        .iter()
        .enumerate()
        .filter(|(i, _)| !ROOT_RATES.contains(i))
        .map(|(_, v)| *v)
        .collect()
}

/// θ (rates zero) of pose features.
pub fn theta_of_features(features: ArrayView1<f64>) -> Array1<f64> {
    let mut out = Array1::zeros(features.len() + ROOT_RATES.len());
    out[0] = features[0];
    out.slice_mut(s![ROOT_PARAMS..])
        .assign(&features.slice(s![1..]));
    out
}

/// One sample clip of the database.
#[derive(Debug, Clone)]
pub struct DbClip {
    /// The clip's name.
    pub name: String,
    /// Its content label (`walk`, `bow`, …) where known.
    pub content: Option<String>,
    /// θ of every frame (T × n).
    pub theta: Array2<f64>,
    /// Feature-space sources of every frame (T × m).
    pub y: Array2<f64>,
    /// Root state of every frame.
    pub root: Vec<RootState>,
    /// Per frame, whether the left and right toe are planted.
    pub contacts: Vec<[bool; 2]>,
    /// Per frame, the cosine and sine of the root's heading (the search
    /// compares root travel millions of times).
    pub heading_cos_sin: Vec<(f64, f64)>,
}

impl DbClip {
    /// [`relative`](super::root::relative) of the root states of frames
    /// `from` and `to`.
    pub fn relative(&self, from: usize, to: usize) -> [f64; 3] {
        relative_turned(&self.root[from], self.heading_cos_sin[from], &self.root[to])
    }

    /// The root states of `frames` as a matrix of rows (x, z, heading), for
    /// warping.
    pub fn root_rows(&self, frames: std::ops::RangeInclusive<usize>) -> Array2<f64> {
        let states = &self.root[frames];
        let mut out = Array2::zeros((states.len(), 3));
        for (mut row, s) in out.axis_iter_mut(Axis(0)).zip(states) {
            row.assign(&ndarray::arr1(&s.channels()));
        }
        out
    }
}

/// A clip given to [`MotionDatabase::build`].
#[derive(Debug, Clone, Copy)]
pub struct SampleClip<'a> {
    /// Its name.
    pub name: &'a str,
    /// Its content label.
    pub content: Option<&'a str>,
    /// The motion, on the skeleton of the posture space.
    pub clip: &'a Clip,
    /// Per frame, whether each toe is planted (empty: none).
    pub contacts: &'a [[bool; 2]],
}

/// The sample clips in posture and feature space.
#[derive(Debug, Clone)]
pub struct MotionDatabase {
    /// The posture parametrisation θ.
    pub posture: PostureSpace,
    /// The ICA feature space fitted on the pose features of every frame.
    pub features: FeatureSpace,
    /// The clips.
    pub clips: Vec<DbClip>,
    /// The θ columns of both legs' joints, hip to toe (empty when the
    /// skeleton has no legs [`find_legs`] recognises).
    pub legs: Vec<usize>,
    /// Every frame's sources stacked, with (clip, frame) of each row.
    stacked: Array2<f64>,
    owners: Vec<(usize, usize)>,
}

/// Knobs of the piece search.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MatchOptions {
    /// Nearest frames kept for τa.
    pub k: usize,
    /// Weight λ of the time-stretch term.
    pub lambda: f64,
    /// Weight μ of the root-travel term (per m² and rad²).
    pub mu: f64,
    /// Shortest and longest piece relative to the gap.
    pub stretch: (f64, f64),
    /// Weight of the neighbouring keys' terms (see [`Context`]); 0 ignores
    /// them.
    pub context: f64,
}

/// A key next to the gap, seen from the gap's nearer key: its sources, how
/// many frames lie between the two keys and the root travel from the
/// earlier of the two to the later (see [`relative`](super::root::relative)).
#[derive(Debug, Clone, Copy)]
pub struct Neighbour<'a> {
    /// The neighbouring key's sources.
    pub y: ArrayView1<'a, f64>,
    /// Frames from the earlier to the later key.
    pub frames: usize,
    /// Root travel from the earlier key to the later.
    pub travel: [f64; 3],
}

/// The keys around a gap: the one before its first key and the one after
/// its last, where they exist. A piece is also charged for how far its
/// clip, continued at the piece's pace, is from them (pose and root
/// travel), which tells apart pieces that join the two keys equally well
/// but move differently around them (e.g. the phase of a walk cycle).
#[derive(Debug, Clone, Copy, Default)]
pub struct Context<'a> {
    /// The key before the gap.
    pub before: Option<Neighbour<'a>>,
    /// The key after the gap.
    pub after: Option<Neighbour<'a>>,
}

impl Default for MatchOptions {
    fn default() -> MatchOptions {
        MatchOptions {
            k: 2048,
            lambda: 64.0,
            mu: 5.0,
            stretch: (0.5, 2.0),
            context: 0.25,
        }
    }
}

/// The piece of a clip chosen for one gap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Index of the clip in the database.
    pub clip: usize,
    /// Start frame τa.
    pub ta: usize,
    /// End frame τb.
    pub tb: usize,
    /// Its cost.
    pub cost: f64,
}

/// Squared distance of two source vectors.
fn distance2(a: ArrayView1<f64>, b: ArrayView1<f64>) -> f64 {
    a.iter().zip(b.iter()).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// Squared distances of the database's frames to one source vector, each
/// computed the first time it is asked for: the pieces of one search share
/// most of their end frames, so each distance is summed once, not once per
/// piece.
struct FrameDistances<'a> {
    to: ArrayView1<'a, f64>,
    /// Per stacked frame, the distance, or NaN until it is computed.
    memo: Vec<f64>,
}

impl<'a> FrameDistances<'a> {
    fn new(to: ArrayView1<'a, f64>, frames: usize) -> Self {
        FrameDistances {
            to,
            memo: vec![f64::NAN; frames],
        }
    }

    /// The squared distance of frame `frame` of `clip`, whose first frame
    /// is stacked row `start`.
    fn get(&mut self, clip: &DbClip, start: usize, frame: usize) -> f64 {
        let d = &mut self.memo[start + frame];
        if d.is_nan() {
            *d = distance2(clip.y.row(frame), self.to);
        }
        *d
    }
}

/// The neighbouring keys' cost of the piece `ta..tb` of `clip` (stacked
/// from row `start`) played at `rate` clip frames per output frame: for
/// each neighbour, the pose distance of the clip frame where it would fall
/// (clamped to the clip) plus `mu` times the root-travel error up to it.
/// `near` holds the distances to the neighbours' sources (before, after).
#[allow(clippy::too_many_arguments)]
fn context_cost(
    clip: &DbClip,
    start: usize,
    ta: usize,
    tb: usize,
    rate: f64,
    context: &Context<'_>,
    near: &mut [Option<FrameDistances<'_>>; 2],
    mu: f64,
) -> f64 {
    let last = clip.y.nrows().saturating_sub(1);
    let at = |t: f64| (t.round().max(0.0) as usize).min(last);
    let travel = |n: &Neighbour<'_>, from: usize, to: usize| -> f64 {
        let r = clip.relative(from, to);
        r.iter().zip(&n.travel).map(|(a, b)| (a - b).powi(2)).sum()
    };
    let mut cost = 0.0;
    if let (Some(n), Some(d)) = (&context.before, &mut near[0]) {
        let t = at(ta as f64 - rate * n.frames as f64);
        cost += d.get(clip, start, t) + mu * travel(n, t, ta);
    }
    if let (Some(n), Some(d)) = (&context.after, &mut near[1]) {
        let t = at(tb as f64 + rate * n.frames as f64);
        cost += d.get(clip, start, t) + mu * travel(n, tb, t);
    }
    cost
}

impl MotionDatabase {
    /// Builds the database: θ of every clip, the feature space fitted on
    /// their pose features with `settings`, and every frame's sources.
    pub fn build(
        posture: PostureSpace,
        samples: &[SampleClip<'_>],
        settings: &IcaSettings,
    ) -> Result<Warned<MotionDatabase>, Diagnostics> {
        Self::build_with(posture, samples, |data| FeatureSpace::fit(data, settings))
    }

    /// [`MotionDatabase::build`] with the feature space fitted by `fit` on
    /// the pose features of every frame (e.g. through [`crate::ica::Cache`]).
    pub fn build_with(
        posture: PostureSpace,
        samples: &[SampleClip<'_>],
        fit: impl FnOnce(ArrayView2<f64>) -> Result<Warned<FeatureSpace>, Diagnostics>,
    ) -> Result<Warned<MotionDatabase>, Diagnostics> {
        let thetas: Vec<Array2<f64>> = samples.iter().map(|c| posture.encode(c.clip)).collect();
        let rows: usize = thetas.iter().map(|t| t.nrows()).sum();
        let width = posture.dim() - ROOT_RATES.len();
        let mut data = Array2::zeros((rows, width));
        let mut r = 0;
        for t in &thetas {
            for row in t.rows() {
                data.row_mut(r).assign(&pose_features(row));
                r += 1;
            }
        }
        let Warned {
            value: features,
            warnings,
        } = fit(data.view())?;
        let stacked = features.project_all(data.view());
        let legs = samples
            .first()
            .and_then(|c| find_legs(&c.clip.skeleton))
            .map(|legs| {
                legs.iter()
                    .flat_map(|l| [l.hip, l.knee, l.ankle, l.toe])
                    .flat_map(|j| (0..3).map(move |c| ROOT_PARAMS + 3 * j + c))
                    .filter(|&i| i < posture.dim())
                    .collect()
            })
            .unwrap_or_default();
        let mut owners = Vec::with_capacity(rows);
        let mut clips = Vec::with_capacity(samples.len());
        let mut start = 0;
        for (c, (sample, theta)) in samples.iter().zip(thetas).enumerate() {
            let t = theta.nrows();
            owners.extend((0..t).map(|f| (c, f)));
            let mut contacts = sample.contacts.to_vec();
            contacts.resize(t, [false; 2]);
            let root = root_path(sample.clip, &posture.forward);
            let heading_cos_sin = root
                .iter()
                .map(|r| (r.heading.cos(), r.heading.sin()))
                .collect();
            clips.push(DbClip {
                name: sample.name.to_string(),
                content: sample.content.map(str::to_string),
                y: stacked.slice(s![start..start + t, ..]).to_owned(),
                theta,
                root,
                contacts,
                heading_cos_sin,
            });
            start += t;
        }
        Ok(Warned {
            value: MotionDatabase {
                posture,
                features,
                clips,
                legs,
                stacked,
                owners,
            },
            warnings,
        })
    }

    /// The database [`MotionDatabase::build_with`] made, from its parts as
    /// a cache stored them: the stacked sources are the clips' sources in
    /// order, so the result is the built database bit for bit.
    pub fn from_parts(
        posture: PostureSpace,
        features: FeatureSpace,
        clips: Vec<DbClip>,
        legs: Vec<usize>,
    ) -> MotionDatabase {
        let rows: usize = clips.iter().map(|c| c.y.nrows()).sum();
        let mut stacked = Array2::zeros((rows, features.components()));
        let mut owners = Vec::with_capacity(rows);
        let mut start = 0;
        for (c, clip) in clips.iter().enumerate() {
            let t = clip.y.nrows();
            stacked.slice_mut(s![start..start + t, ..]).assign(&clip.y);
            owners.extend((0..t).map(|f| (c, f)));
            start += t;
        }
        MotionDatabase {
            posture,
            features,
            clips,
            legs,
            stacked,
            owners,
        }
    }

    /// The squared distance of the legs' θ of `piece`'s first and last
    /// frames from those of `a` and `b`.
    pub fn leg_distance(&self, piece: &Piece, a: ArrayView1<f64>, b: ArrayView1<f64>) -> f64 {
        let theta = &self.clips[piece.clip].theta;
        self.legs
            .iter()
            .map(|&i| (theta[[piece.ta, i]] - a[i]).powi(2) + (theta[[piece.tb, i]] - b[i]).powi(2))
            .sum()
    }

    /// The sources y of a posture θ (section 3.1).
    pub fn project(&self, theta: ArrayView1<f64>) -> Array1<f64> {
        self.features.project(pose_features(theta).view())
    }

    /// The `k` frames nearest `y` as (squared distance, clip, frame), nearest
    /// first; exact, by a scan that drops a frame as soon as its partial
    /// distance exceeds the k-th best (ties broken by frame order).
    pub fn nearest(&self, y: ArrayView1<f64>, k: usize) -> Vec<(f64, usize, usize)> {
        self.nearest_among(y, k, None)
    }

    /// [`nearest`](Self::nearest) among the frames of `among` (database
    /// indices of clips) only, or of every clip for `None`.
    pub fn nearest_among(
        &self,
        y: ArrayView1<f64>,
        k: usize,
        among: Option<&[usize]>,
    ) -> Vec<(f64, usize, usize)> {
        let mut best: Vec<(f64, usize)> = Vec::with_capacity(k + 1);
        for (i, row) in self.stacked.rows().into_iter().enumerate() {
            if among.is_some_and(|a| !a.contains(&self.owners[i].0)) {
                continue;
            }
            let bound = if best.len() == k {
                best[k - 1].0
            } else {
                f64::INFINITY
            };
            let mut d = 0.0;
            for (a, b) in row.iter().zip(y.iter()) {
                d += (a - b) * (a - b);
                if d >= bound {
                    break;
                }
            }
            if d < bound {
                let at = best.partition_point(|(x, _)| *x <= d);
                best.insert(at, (d, i));
                best.truncate(k);
            }
        }
        best.into_iter()
            .map(|(d, i)| (d, self.owners[i].0, self.owners[i].1))
            .collect()
    }

    /// The cheapest piece joining sources `ya` to `yb` over `gap` frames with
    /// the root travel `travel` (see [`relative`](super::root::relative)), or `None` when no clip
    /// is long enough.
    pub fn best_piece(
        &self,
        ya: ArrayView1<f64>,
        yb: ArrayView1<f64>,
        travel: [f64; 3],
        gap: usize,
        options: &MatchOptions,
    ) -> Option<Piece> {
        self.best_pieces(ya, yb, travel, gap, options, 1)
            .into_iter()
            .next()
    }

    /// Up to `count` cheapest pieces, cheapest first, each the best end τb
    /// for its start τa, and no two starting within three frames of each
    /// other in the same clip.
    pub fn best_pieces(
        &self,
        ya: ArrayView1<f64>,
        yb: ArrayView1<f64>,
        travel: [f64; 3],
        gap: usize,
        options: &MatchOptions,
        count: usize,
    ) -> Vec<Piece> {
        let context = Context::default();
        self.best_pieces_among(ya, yb, travel, gap, &context, options, count, None)
    }

    /// [`best_pieces`](Self::best_pieces) with the neighbouring keys' terms
    /// of `context` added to the cost, among the clips `among` (database
    /// indices) only, or every clip for `None`.
    #[allow(clippy::too_many_arguments)]
    pub fn best_pieces_among(
        &self,
        ya: ArrayView1<f64>,
        yb: ArrayView1<f64>,
        travel: [f64; 3],
        gap: usize,
        context: &Context<'_>,
        options: &MatchOptions,
        count: usize,
        among: Option<&[usize]>,
    ) -> Vec<Piece> {
        let d = gap.max(1) as f64;
        let shortest = ((options.stretch.0 * d).ceil() as usize).max(1);
        let longest = ((options.stretch.1 * d).floor() as usize).max(shortest);
        let stretch_log: Vec<f64> = (shortest..=longest)
            .map(|len| (len as f64 / d).ln())
            .collect();
        let frames = self.stacked.nrows();
        let starts: Vec<usize> = self
            .clips
            .iter()
            .scan(0, |row, clip| {
                let start = *row;
                *row += clip.y.nrows();
                Some(start)
            })
            .collect();
        let mut to_b = FrameDistances::new(yb, frames);
        let mut near = [
            context.before.map(|n| FrameDistances::new(n.y, frames)),
            context.after.map(|n| FrameDistances::new(n.y, frames)),
        ];
        let mut found: Vec<Piece> = Vec::new();
        for (da, c, ta) in self.nearest_among(ya, options.k.max(1), among) {
            let clip = &self.clips[c];
            let last = clip.y.nrows().saturating_sub(1);
            let mut best: Option<Piece> = None;
            for tb in ta + shortest..=(ta + longest).min(last) {
                let db = to_b.get(clip, starts[c], tb);
                let stretch = stretch_log[tb - ta - shortest];
                let r = clip.relative(ta, tb);
                let travel_err: f64 = r.iter().zip(&travel).map(|(a, b)| (a - b).powi(2)).sum();
                let around = if options.context > 0.0 {
                    options.context
                        * context_cost(
                            clip,
                            starts[c],
                            ta,
                            tb,
                            (tb - ta) as f64 / d,
                            context,
                            &mut near,
                            options.mu,
                        )
                } else {
                    0.0
                };
                let cost =
                    da + db + options.lambda * stretch * stretch + options.mu * travel_err + around;
                if best.is_none_or(|p| cost < p.cost) {
                    best = Some(Piece {
                        clip: c,
                        ta,
                        tb,
                        cost,
                    });
                }
            }
            found.extend(best);
        }
        found.sort_by(|a, b| {
            a.cost
                .total_cmp(&b.cost)
                .then(a.clip.cmp(&b.clip))
                .then(a.ta.cmp(&b.ta))
        });
        let mut kept: Vec<Piece> = Vec::with_capacity(count);
        for p in found {
            if kept.len() == count {
                break;
            }
            if !kept
                .iter()
                .any(|q| q.clip == p.clip && q.ta.abs_diff(p.ta) <= 3)
            {
                kept.push(p);
            }
        }
        kept
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::root::relative;
    use nalgebra::Vector2;

    #[test]
    fn cached_travel_equals_relative() {
        let root: Vec<RootState> = (0..5)
            .map(|i| RootState {
                position: Vector2::new(0.3 * i as f64, -0.1 * (i * i) as f64),
                heading: 0.7 * i as f64 - 1.0,
            })
            .collect();
        let clip = DbClip {
            name: "test".into(),
            content: None,
            theta: Array2::zeros((5, 1)),
            y: Array2::zeros((5, 1)),
            heading_cos_sin: root
                .iter()
                .map(|r| (r.heading.cos(), r.heading.sin()))
                .collect(),
            root: root.clone(),
            contacts: vec![[false; 2]; 5],
        };
        for (a, b) in [(0, 4), (3, 1), (2, 2)] {
            let (x, y) = (clip.relative(a, b), relative(&root[a], &root[b]));
            for k in 0..3 {
                assert!((x[k] - y[k]).abs() < 1e-12, "{a}->{b}: {x:?} vs {y:?}");
            }
        }
    }
}
