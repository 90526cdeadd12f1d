//! Which bone lengths the refinement may fit when the given ones are only
//! proportions: one length per bone, shared by a left bone and its right
//! twin, and the chains that make up the figure's stature.

use super::skeleton::{LiftSkeleton, Role, Side};

/// The length groups of a tree: each bone with a length its own group, a
/// left bone and the right bone of the same role and depth one group. Per joint, its
/// group (`None` for the root and zero-length bones); and the group count.
pub fn length_groups(skeleton: &LiftSkeleton) -> (Vec<Option<usize>>, usize) {
    let mut group: Vec<Option<usize>> = vec![None; skeleton.len()];
    let mut count = 0;
    for j in 1..skeleton.len() {
        if skeleton.offsets[j].norm() <= 1e-9 || group[j].is_some() {
            continue;
        }
        group[j] = Some(count);
        let twin = skeleton.roles[j].and_then(mirror).and_then(|r| {
            (0..skeleton.len())
                .find(|&k| skeleton.roles[k] == Some(r) && depth(skeleton, k) == depth(skeleton, j))
        });
        if let Some(twin) = twin {
            if group[twin].is_none() && skeleton.offsets[twin].norm() > 1e-9 {
                group[twin] = Some(count);
            }
        }
        count += 1;
    }
    (group, count)
}

/// The bones from the root to the deepest trunk joint and to the left
/// ankle (the right one without a left): the chains whose lengths sum to
/// the figure's stature, less the foot and the top of the head.
pub fn stature_bones(skeleton: &LiftSkeleton) -> Vec<usize> {
    let top = (0..skeleton.len())
        .filter(|&j| skeleton.roles[j] == Some(Role::Trunk))
        .max_by_key(|&j| depth(skeleton, j));
    let ankle = skeleton
        .find(Role::Foot(Side::Left))
        .or_else(|| skeleton.find(Role::Foot(Side::Right)));
    let mut out = Vec::new();
    for end in [top, ankle].into_iter().flatten() {
        let mut j = end;
        while let Some(p) = skeleton.parents[j] {
            if skeleton.offsets[j].norm() > 1e-9 {
                out.push(j);
            }
            j = p;
        }
    }
    out
}

/// The same role on the other side of the body; `None` for unsided roles.
fn mirror(role: Role) -> Option<Role> {
    let flip = |s: Side| match s {
        Side::Left => Side::Right,
        Side::Right => Side::Left,
    };
    Some(match role {
        Role::Pelvis | Role::Trunk => return None,
        Role::Shoulder(s) => Role::Shoulder(flip(s)),
        Role::UpperArm(s) => Role::UpperArm(flip(s)),
        Role::Forearm(s) => Role::Forearm(flip(s)),
        Role::Hand(s) => Role::Hand(flip(s)),
        Role::Thigh(s) => Role::Thigh(flip(s)),
        Role::Shin(s) => Role::Shin(flip(s)),
        Role::Foot(s) => Role::Foot(flip(s)),
        Role::Toe(s) => Role::Toe(flip(s)),
    })
}

/// How many bones lie between joint `j` and the root.
fn depth(skeleton: &LiftSkeleton, mut j: usize) -> usize {
    let mut d = 0;
    while let Some(p) = skeleton.parents[j] {
        d += 1;
        j = p;
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn humanoid_twins_share_a_length_and_stature_runs_head_and_leg() {
        let s = LiftSkeleton::from_skeleton(crate::stdlib::humanoid(), 1.7);
        let (group, count) = length_groups(&s);
        let at = |name: &str| s.names.iter().position(|n| n == name).unwrap();
        assert_eq!(group[at("forearm.l")], group[at("forearm.r")]);
        assert_eq!(group[at("hand_end.l")], group[at("hand_end.r")]);
        assert_ne!(group[at("hand.l")], group[at("hand_end.l")]);
        assert_ne!(group[at("spine")], group[at("chest")]);
        assert_eq!(group[0], None);
        // 5 trunk bones and 10 left/right pairs.
        assert_eq!(count, 5 + 10);
        let stature = stature_bones(&s);
        for name in [
            "spine", "chest", "neck", "head", "head_end", "thigh.l", "shin.l", "foot.l",
        ] {
            assert!(stature.contains(&at(name)), "{name}");
        }
        assert_eq!(stature.len(), 8);
    }
}
