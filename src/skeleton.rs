//! Skeletons: joint hierarchies with rest offsets, joint limits and the limbs
//! a stick figure's strokes trace.
//!
//! The stdlib's `humanoid` is written in the storyboard language
//! (`stdlib/humanoid.ekonte`) and turned into a [`Skeleton`] by the checker.
//! Conventions: metres, Y up, the character faces +Z, its left is +X, the rest
//! pose is a T-pose.

use serde::Serialize;

/// A joint hierarchy. Joints are stored parents first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Skeleton {
    pub name: String,
    pub joints: Vec<Joint>,
    pub limbs: Vec<Limb>,
}

/// One joint: where it sits relative to its parent in the rest pose, and how
/// far it may rotate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Joint {
    pub name: String,
    /// Index of the parent joint; `None` for the root.
    pub parent: Option<usize>,
    /// Rest offset from the parent (for the root: from the floor origin), in
    /// units of the character's height.
    pub offset: [f64; 3],
    /// Allowed rotation about the joint's X, Y and Z axes, in radians
    /// (`(min, max)`), as Euler angles relative to the rest pose composed as
    /// `R = Rx(x) · Ry(y) · Rz(z)` (about X, then the new Y, then the new Z).
    pub limits: [(f64, f64); 3],
}

/// A named chain of joints that one drawn stroke traces, e.g. `arm.l` =
/// upper_arm.l → forearm.l → hand.l.
///
/// A limb declared with `chain` (e.g. `whole-arm.l` = chest → shoulder.l →
/// upper_arm.l → forearm.l → hand.l) is a long run of joints drawn as one
/// stroke, the way stick figures are drawn: its stroke needs at least
/// [`Limb::MIN_CHAIN_POINTS`] points, and when it starts on a joint that
/// another stroke runs through (an arm from the body line's chest) it
/// branches off that stroke (see `lift::figure`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Limb {
    pub name: String,
    /// Joint indices from the chain's start to its end.
    pub joints: Vec<usize>,
    /// Declared with `chain` rather than `limb`.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub chain: bool,
}

impl Limb {
    /// Fewest points of a stroke under a chain: two points are a straight
    /// line that says nothing about the joints between its ends.
    pub const MIN_CHAIN_POINTS: usize = 3;
}

impl Skeleton {
    /// Index of the joint with this name.
    pub fn joint(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// The limb (or chain) with this name.
    pub fn limb(&self, name: &str) -> Option<&Limb> {
        self.limbs.iter().find(|l| l.name == name)
    }

    /// The names of the limbs declared with `limb`, then those declared
    /// with `chain`, in declaration order.
    pub fn limb_names(&self) -> (Vec<&str>, Vec<&str>) {
        let names = |chain: bool| {
            self.limbs
                .iter()
                .filter(|l| l.chain == chain)
                .map(|l| l.name.as_str())
                .collect()
        };
        (names(false), names(true))
    }

    /// Rest positions of every joint in metres for a character of `height`.
    pub fn rest_positions(&self, height: f64) -> Vec<[f64; 3]> {
        let mut out: Vec<[f64; 3]> = Vec::with_capacity(self.joints.len());
        for j in &self.joints {
            let base = j.parent.map_or([0.0; 3], |p| out[p]);
            out.push([
                base[0] + j.offset[0] * height,
                base[1] + j.offset[1] * height,
                base[2] + j.offset[2] * height,
            ]);
        }
        out
    }

    /// Length of the bone from each joint's parent to it, in metres.
    pub fn bone_lengths(&self, height: f64) -> Vec<f64> {
        self.joints
            .iter()
            .map(|j| {
                if j.parent.is_none() {
                    0.0
                } else {
                    height
                        * (j.offset[0].powi(2) + j.offset[1].powi(2) + j.offset[2].powi(2)).sqrt()
                }
            })
            .collect()
    }

    /// Indices of the children of joint `i`.
    pub fn children(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        self.joints
            .iter()
            .enumerate()
            .filter(move |(_, j)| j.parent == Some(i))
            .map(|(k, _)| k)
    }
}
