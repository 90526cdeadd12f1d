//! The pose prior from a motion library's clips, already on the
//! character's joint tree.

use crate::lift::prior::{PosePrior, PriorOptions};
use crate::lift::skeleton::LiftSkeleton;
use crate::mocap::Clip;
use nalgebra::Vector3;

/// The pose prior of `skeleton` fitted on every `stride`-th frame of
/// `clips`, motion already on the character's joint tree (as a
/// [`crate::mocap::Library`] holds it: joints named as the skeleton's, the
/// joints without children as End Sites of their parents). Clips missing a
/// joint are left out.
pub fn prior_from_clips(skeleton: &LiftSkeleton, clips: &[&Clip], stride: usize) -> PosePrior {
    prior_from_clips_with(skeleton, clips, stride, &PriorOptions::default())
}

/// [`prior_from_clips`] with the prior's `options`.
pub fn prior_from_clips_with(
    skeleton: &LiftSkeleton,
    clips: &[&Clip],
    stride: usize,
    options: &PriorOptions,
) -> PosePrior {
    let mut poses: Vec<Vec<Vector3<f64>>> = Vec::new();
    for clip in clips {
        let Some(index) = joint_sources(skeleton, clip) else {
            continue;
        };
        for f in (0..clip.frames()).step_by(stride.max(1)) {
            let pose = clip.global_pose(f);
            let ends = clip.end_site_positions(&pose);
            poses.push(
                index
                    .iter()
                    .map(|source| match *source {
                        Source::Joint(i) => pose.positions[i],
                        Source::EndSite(k) => ends[k].1,
                    })
                    .collect(),
            );
        }
    }
    PosePrior::fit(skeleton, &poses, options)
}

/// Where a clip has a skeleton joint's position.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Source {
    /// The clip joint of that index.
    Joint(usize),
    /// The end site of that index in [`Clip::end_site_positions`].
    EndSite(usize),
}

/// Where `clip` has each joint of `skeleton`: the joint of the same name,
/// else the only end site of its parent's.
fn joint_sources(skeleton: &LiftSkeleton, clip: &Clip) -> Option<Vec<Source>> {
    let joints = &clip.skeleton.joints;
    let mut first_end = Vec::with_capacity(joints.len());
    let mut count = 0;
    for j in joints {
        first_end.push(count);
        count += j.end_sites.len();
    }
    (0..skeleton.len())
        .map(|j| {
            if let Some(i) = clip.skeleton.joint(&skeleton.names[j]) {
                return Some(Source::Joint(i));
            }
            let parent = clip.skeleton.joint(&skeleton.names[skeleton.parents[j]?])?;
            (joints[parent].end_sites.len() == 1).then(|| Source::EndSite(first_end[parent]))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lift::board::prior_fits;

    #[test]
    fn a_prior_from_humanoid_clips_keeps_every_joint() {
        let humanoid = crate::stdlib::humanoid();
        let rig = crate::mocap::rig::rig(humanoid, 1.7);
        let clip = Clip::rest(rig.skeleton, 1.0 / 30.0, 10);
        let skeleton = LiftSkeleton::from_skeleton(humanoid, 1.7);
        let sources = joint_sources(&skeleton, &clip).expect("every joint found");
        assert_eq!(sources.len(), skeleton.len());
        let prior = prior_from_clips(&skeleton, &[&clip], 3);
        assert!(prior_fits(&prior, &skeleton));
        // Frames 0, 3, 6, 9 with the default library stride of 8: 1 kept.
        assert_eq!(prior.library.len(), 1);
        let head_end = skeleton.names.iter().position(|n| n == "head_end").unwrap();
        let rest = humanoid.rest_positions(1.7);
        let p = prior.library[0][head_end];
        assert!(p.iter().all(|x| x.is_finite()));
        assert!(rest[head_end][1] > rest[0][1] && p.y > 0.0);
    }
}
