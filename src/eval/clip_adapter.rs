//! In-betweening on a BVH clip's own skeleton, for the benchmark: keys are
//! full poses of the clip, the library is a set of clips with the same
//! skeleton, and the result is mapped back to every joint and channel.
//!
//! Internally clips are in metres with a placeholder root folded into the
//! pelvis ([`crate::mocap::quirks`]); the posture space θ and the feature
//! space are fitted on the training clips.

use super::inbetween::NamedClip;
use crate::diag::{Diagnostic, Diagnostics, Warned};
use crate::ica::IcaSettings;
use crate::mocap::labels::labels_from_name;
use crate::mocap::normalise::{extent, infer_unit, scale};
use crate::mocap::posture::heading;
use crate::mocap::quirks::apply_quirks;
use crate::mocap::resample::slerp;
use crate::mocap::{Clip, PostureSpace};
use crate::synth::contact::{detect, detect_above, find_legs, plant, Leg};
use crate::synth::inbetween::{synthesize, InbetweenOptions, Key, Synthesis};
use crate::synth::matching::{MotionDatabase, SampleClip};
use crate::synth::root::{nearest_turn, RootState};
use nalgebra::{Vector2, Vector3};

/// Fastest toe (m/s) of the result that is planted when it is low: much
/// faster than in the clips, since the displacement and the blend of pieces
/// themselves make low feet slide; only a swinging foot is left alone.
pub const OUTPUT_CONTACT_SPEED: f64 = 2.0;

/// The ekonte in-betweener trained on clips of one skeleton.
#[derive(Debug, Clone)]
pub struct ClipInbetweener {
    /// The database of the training clips.
    pub db: MotionDatabase,
    /// Metres per unit of the clips.
    pub unit: f64,
    /// The legs, for planting feet (none found: feet are left alone).
    pub legs: Option<[Leg; 2]>,
    /// Search and fallback settings.
    pub options: InbetweenOptions,
}

/// `clip` in metres with a placeholder root folded away.
pub fn prepare(clip: &Clip, unit: f64) -> Clip {
    let mut c = clip.clone();
    apply_quirks(&mut c);
    scale(&mut c, unit);
    c
}

/// The root's forward axis in its own frame: the mean over all frames of
/// (pelvis rotation · right-to-left hip direction) × up, brought back into
/// the root's frame.
fn forward_axis(clips: &[Clip], legs: &[Leg; 2]) -> Vector3<f64> {
    let mut sum = Vector3::zeros();
    for c in clips {
        for f in 0..c.frames() {
            let q = c.rotation(f, 0);
            let lateral = q * (c.translation(f, legs[0].hip) - c.translation(f, legs[1].hip));
            if let Some(fw) = lateral.cross(&Vector3::y()).try_normalize(1e-12) {
                sum += q.inverse() * fw;
            }
        }
    }
    sum.try_normalize(1e-12).unwrap_or(Vector3::z())
}

impl ClipInbetweener {
    /// Trains on `train`: posture space, feature space (default ICA
    /// settings) and contacts of every clip.
    pub fn train(train: &[NamedClip]) -> Result<ClipInbetweener, Diagnostics> {
        let first = train
            .first()
            .ok_or_else(|| vec![Diagnostic::error("E0845", "no training clips")])?;
        let height = extent(&first.clip).y;
        let unit = infer_unit(height).map_or(1.0, |u| u.metres());
        let clips: Vec<Clip> = train.iter().map(|c| prepare(&c.clip, unit)).collect();
        let legs = find_legs(&clips[0].skeleton);
        let forward = legs.map_or(Vector3::z(), |l| forward_axis(&clips, &l));
        let refs: Vec<&Clip> = clips.iter().collect();
        let posture = PostureSpace::fit(&refs, forward);
        let contacts: Vec<Vec<[bool; 2]>> = clips
            .iter()
            .map(|c| legs.map(|l| detect(c, &l)).unwrap_or_default())
            .collect();
        let labels: Vec<_> = train.iter().map(|c| labels_from_name(&c.name)).collect();
        let samples: Vec<SampleClip<'_>> = train
            .iter()
            .enumerate()
            .map(|(i, c)| SampleClip {
                name: &c.name,
                content: labels[i].content.as_deref(),
                clip: &clips[i],
                contacts: &contacts[i],
            })
            .collect();
        let Warned { value: db, .. } =
            MotionDatabase::build(posture, &samples, &IcaSettings::default())?;
        Ok(ClipInbetweener {
            db,
            unit,
            legs,
            options: InbetweenOptions::default(),
        })
    }

    /// The keys of `clip` (prepared) at frames `frames`: θ from the key
    /// frames alone, root states with headings unwrapped along the keys.
    pub fn keys(&self, clip: &Clip, frames: &[usize]) -> Vec<Key> {
        let mut sub = Clip::rest(clip.skeleton.clone(), clip.frame_time, frames.len());
        let n = clip.joint_count();
        let mut table = Vec::with_capacity(frames.len() * n);
        for (i, &f) in frames.iter().enumerate() {
            sub.root_translation[i] = clip.root_translation[f];
            for j in 0..n {
                sub.rotations[i * n + j] = clip.rotation(f, j);
                table.push(clip.translation(f, j));
            }
        }
        sub.translations = Some(table);
        let theta = self.db.posture.encode(&sub);
        let mut previous: Option<f64> = None;
        frames
            .iter()
            .enumerate()
            .map(|(i, &f)| {
                let p = clip.root_translation[f];
                let mut psi = heading(&clip.rotation(f, 0), &self.db.posture.forward);
                if let Some(prev) = previous {
                    psi = nearest_turn(psi, prev);
                }
                previous = Some(psi);
                Key {
                    theta: theta.row(i).to_owned(),
                    root: RootState {
                        position: Vector2::new(p.x, p.z),
                        heading: psi,
                    },
                    frame: f,
                    label: format!("frame {f}"),
                }
            })
            .collect()
    }

    /// Writes a synthesis into the frames of `out` (prepared) from the first
    /// key on; local translations below the root are interpolated between
    /// the keys.
    pub fn decode(&self, synthesis: &Synthesis, keys: &[usize], out: &mut Clip) {
        let n = out.joint_count();
        let first = keys[0];
        for w in keys.windows(2) {
            for f in w[0] + 1..w[1] {
                synthesis.write_frame(&self.db.posture, f - first, out, f);
                let u = (f - w[0]) as f64 / (w[1] - w[0]) as f64;
                if let Some(t) = out.translations.as_mut() {
                    for j in 1..n {
                        t[f * n + j] = t[w[0] * n + j].lerp(&t[w[1] * n + j], u);
                    }
                }
            }
        }
    }

    /// Fills the frames strictly between `keys` of `clip` from the keys
    /// alone (the benchmark's [`Method`](crate::eval::inbetween::Method)).
    pub fn fill(&self, clip: &Clip, keys: &[usize]) -> Clip {
        self.fill_warned(clip, keys).value
    }

    /// [`fill`](Self::fill) with the synthesis warnings.
    pub fn fill_warned(&self, clip: &Clip, keys: &[usize]) -> Warned<Clip> {
        if keys.len() < 2 {
            return Warned {
                value: clip.clone(),
                warnings: Vec::new(),
            };
        }
        let mut work = prepare(clip, self.unit);
        let key_poses = self.keys(&work, keys);
        let Warned {
            value: synthesis,
            warnings,
        } = synthesize(&self.db, &key_poses, &self.options);
        self.decode(&synthesis, keys, &mut work);
        if let Some(legs) = &self.legs {
            let mut contacts = vec![[false; 2]; work.frames()];
            contacts[keys[0]..=keys[keys.len() - 1]].copy_from_slice(&synthesis.contacts);
            // A toe that is low and slow in the result is planted too, the
            // floor being the lowest toe of the keys.
            let floor = keys
                .iter()
                .flat_map(|&f| {
                    let p = work.global_pose(f);
                    legs.map(|l| p.positions[l.toe].y)
                })
                .fold(f64::INFINITY, f64::min);
            let own = detect_above(&work, legs, floor, OUTPUT_CONTACT_SPEED);
            for (c, o) in contacts.iter_mut().zip(own) {
                c[0] |= o[0];
                c[1] |= o[1];
            }
            plant(&mut work, legs, &contacts, keys);
        }
        Warned {
            value: unprepare(clip, &work, keys, self.unit),
            warnings,
        }
    }
}

/// The frames between `keys` of `work` (prepared from `original`) mapped
/// back onto `original`'s skeleton and unit: a folded placeholder root is
/// interpolated between the keys and the pelvis expressed under it.
pub fn unprepare(original: &Clip, work: &Clip, keys: &[usize], unit: f64) -> Clip {
    let mut out = original.clone();
    let n = original.joint_count();
    let folded = work.joint_count() + 1 == n;
    let index: Vec<Option<usize>> = original
        .skeleton
        .joints
        .iter()
        .map(|j| work.skeleton.joint(&j.name))
        .collect();
    for w in keys.windows(2) {
        for f in w[0] + 1..w[1] {
            let u = (f - w[0]) as f64 / (w[1] - w[0]) as f64;
            let (root_q, root_t) = if folded {
                (
                    slerp(&original.rotation(w[0], 0), &original.rotation(w[1], 0), u),
                    original
                        .translation(w[0], 0)
                        .lerp(&original.translation(w[1], 0), u),
                )
            } else {
                (Default::default(), Vector3::zeros())
            };
            for (j, k) in index.iter().enumerate() {
                let Some(k) = *k else { continue };
                let mut q = work.rotation(f, k);
                let mut t = work.translation(f, k) / unit;
                if folded && k == 0 {
                    q = root_q.inverse() * q;
                    t = root_q.inverse() * (t - root_t);
                }
                out.rotations[f * n + j] = q;
                crate::synth::baseline::set_translation(&mut out, f, j, t);
            }
        }
    }
    out
}
