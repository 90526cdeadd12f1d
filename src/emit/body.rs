//! A simple body for a skeleton that reads at a glance: a cuboid along every
//! bone, each end bound to the joint at that end (so limbs bend without
//! gaps; a bone to a leaf joint follows its parent wholly); for the stdlib humanoid a broad trunk, a head with a face, eyes
//! and a nose on the side it faces, flat hands, and shoes whose soles lie
//! at the toe joints' height, where the feet meet the floor.

use super::body_shapes::{add_cuboid, Cuboid};
use crate::skeleton::Skeleton;
use nalgebra::Vector3;

/// Vertex and index data of a body mesh, in the rest (bind) pose, metres.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Body {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals (flat: four vertices per face).
    pub normals: Vec<[f32; 3]>,
    /// Linear RGB vertex colours.
    pub colors: Vec<[f32; 3]>,
    /// The joint each vertex follows (one influence, weight one).
    pub joints: Vec<u16>,
    /// Triangles, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
}

/// Thinnest and thickest half-width of a bone's cuboid, in units of height.
const HALF_WIDTH: (f64, f64) = (0.012, 0.03);
/// A cuboid's half-width as a fraction of its bone's length.
const SLENDERNESS: f64 = 0.22;

/// Skin, for the head, neck and hands.
pub const SKIN: [f32; 3] = [0.93, 0.74, 0.6];
/// The face: lighter than the skin, so the facing reads from afar.
pub const FACE: [f32; 3] = [1.0, 0.9, 0.8];
/// Eyes.
pub const EYES: [f32; 3] = [0.05, 0.05, 0.08];
/// The nose.
pub const NOSE: [f32; 3] = [0.85, 0.35, 0.3];
/// Shoes.
pub const SHOES: [f32; 3] = [0.12, 0.1, 0.09];

/// The trunk's cuboids: (from joint, to joint, half-width sideways, half
/// depth), in units of height.
const TRUNK: [(&str, &str, f64, f64); 3] = [
    ("pelvis", "spine", 0.075, 0.05),
    ("spine", "chest", 0.07, 0.045),
    ("chest", "neck", 0.085, 0.05),
];

/// The body of `skeleton` at `height` metres, its clothes in `cloth`.
pub fn body(skeleton: &Skeleton, height: f64, cloth: [f32; 3]) -> Body {
    let rest: Vec<Vector3<f64>> = skeleton
        .rest_positions(height)
        .into_iter()
        .map(Vector3::from)
        .collect();
    let name = |j: usize| skeleton.joints[j].name.as_str();
    let mut out = Body::default();
    for (j, joint) in skeleton.joints.iter().enumerate() {
        let Some(p) = joint.parent else { continue };
        // A leaf's own rotation moves nothing of the skeleton (and a
        // retargeted clip may leave any there): its bone follows the parent.
        let leaf = skeleton.children(j).next().is_none();
        let ends = [p as u16, if leaf { p as u16 } else { j as u16 }];
        let part = match (name(p), name(j)) {
            (a, b) if TRUNK.iter().any(|t| t.0 == a && t.1 == b) => {
                let &(_, _, side, depth) =
                    TRUNK.iter().find(|t| t.0 == a && t.1 == b).expect("found");
                Some(vec![Cuboid {
                    start: rest[p],
                    end: rest[j],
                    across: Vector3::x(),
                    half: [side * height, depth * height],
                    half_end: [side * height, depth * height],
                    joints: ends,
                    color: cloth,
                }])
            }
            ("head", "head_end") => Some(head(rest[p], rest[j], height, p as u16)),
            (a, b) if a.starts_with("hand.") && b.starts_with("hand_end.") => {
                Some(vec![hand(rest[p], rest[j], height, ends)])
            }
            (a, b) if a.starts_with("foot.") && b.starts_with("toe.") => {
                Some(vec![shoe(rest[p], rest[j], height, ends)])
            }
            (a, b) if a.starts_with("toe.") && b.starts_with("toe_end.") => {
                Some(vec![toe_cap(rest[p], rest[j], height, ends)])
            }
            _ => None,
        };
        let parts = part.unwrap_or_else(|| {
            let color = if name(p) == "neck" { SKIN } else { cloth };
            bone(rest[p], rest[j], height, ends, color)
                .into_iter()
                .collect()
        });
        for c in &parts {
            add_cuboid(&mut out, c);
        }
    }
    out
}

/// The plain cuboid of a bone from `a` to `b` (none under a millimetre).
fn bone(
    a: Vector3<f64>,
    b: Vector3<f64>,
    height: f64,
    joints: [u16; 2],
    color: [f32; 3],
) -> Option<Cuboid> {
    let length = (b - a).norm();
    if length < 1e-3 {
        return None;
    }
    let w = (SLENDERNESS * length).clamp(HALF_WIDTH.0 * height, HALF_WIDTH.1 * height);
    let d = (b - a) / length;
    Some(Cuboid {
        start: a,
        end: b,
        across: if d.y.abs() < 0.9 {
            Vector3::y()
        } else {
            Vector3::x()
        },
        half: [w, w],
        half_end: [w, w],
        joints,
        color,
    })
}

/// The head from the `head` joint (`a`) to its top (`b`), facing +Z: a
/// block of skin with a lighter face, two eyes and a nose on its front.
fn head(a: Vector3<f64>, b: Vector3<f64>, h: f64, joint: u16) -> Vec<Cuboid> {
    let forward = Vector3::z() * (0.008 * h);
    let (side, depth) = (0.05 * h, 0.058 * h);
    let front = a.z + forward.z + depth;
    let block = Cuboid {
        start: a + forward - Vector3::y() * (0.005 * h),
        end: b + forward,
        across: Vector3::x(),
        half: [side, depth],
        half_end: [side, depth],
        joints: [joint; 2],
        color: SKIN,
    };
    let on_face = |x: (f64, f64), y: (f64, f64), z: (f64, f64), color| {
        Cuboid::aligned(
            Vector3::new(a.x + x.0 * h, a.y + y.0 * h, front + z.0 * h),
            Vector3::new(a.x + x.1 * h, a.y + y.1 * h, front + z.1 * h),
            [joint; 2],
            color,
        )
    };
    vec![
        block,
        on_face((-0.04, 0.04), (0.015, 0.095), (-0.002, 0.003), FACE),
        on_face((0.01, 0.026), (0.062, 0.072), (0.003, 0.006), EYES),
        on_face((-0.026, -0.01), (0.062, 0.072), (0.003, 0.006), EYES),
        on_face((-0.008, 0.008), (0.035, 0.06), (0.003, 0.025), NOSE),
    ]
}

/// A flat hand from the wrist (`a`) to the fingertips (`b`), the palm's
/// width across the front-back direction of the T-pose.
fn hand(a: Vector3<f64>, b: Vector3<f64>, h: f64, joints: [u16; 2]) -> Cuboid {
    Cuboid {
        start: a,
        end: b,
        across: Vector3::z(),
        half: [0.025 * h, 0.011 * h],
        half_end: [0.022 * h, 0.008 * h],
        joints,
        color: SKIN,
    }
}

/// A shoe from the heel, behind the ankle (`ankle`), to the toe joint
/// (`toe`): its sole lies at the toe joint's height all along, its top
/// slopes from above the ankle down to the toe.
fn shoe(ankle: Vector3<f64>, toe: Vector3<f64>, h: f64, joints: [u16; 2]) -> Cuboid {
    let sole = toe.y;
    let top = ankle.y + 0.012 * h;
    let toe_half = 0.0125 * h;
    Cuboid {
        start: Vector3::new(ankle.x, (sole + top) / 2.0, ankle.z - 0.035 * h),
        end: Vector3::new(toe.x, sole + toe_half, toe.z),
        across: Vector3::x(),
        half: [0.028 * h, (top - sole) / 2.0],
        half_end: [0.031 * h, toe_half],
        joints,
        color: SHOES,
    }
}

/// The front of a shoe, from the toe joint to the tip, its sole at the toe
/// joint's height.
fn toe_cap(toe: Vector3<f64>, tip: Vector3<f64>, h: f64, joints: [u16; 2]) -> Cuboid {
    let (half, tip_half) = (0.0125 * h, 0.009 * h);
    Cuboid {
        start: Vector3::new(toe.x, toe.y + half, toe.z),
        end: Vector3::new(tip.x, toe.y + tip_half, tip.z + 0.008 * h),
        across: Vector3::x(),
        half: [0.031 * h, half],
        half_end: [0.027 * h, tip_half],
        joints,
        color: SHOES,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faces_are_counter_clockwise_outward_with_unit_normals() {
        let sk = crate::stdlib::humanoid();
        let body = body(sk, 1.7, [1.0; 3]);
        assert_eq!(body.positions.len() % 24, 0);
        assert_eq!(body.colors.len(), body.positions.len());
        for tri in body.indices.chunks_exact(3) {
            let p = |i: u32| Vector3::from(body.positions[i as usize]).cast::<f64>();
            let n = Vector3::from(body.normals[tri[0] as usize]).cast::<f64>();
            let face = (p(tri[1]) - p(tri[0])).cross(&(p(tri[2]) - p(tri[0])));
            assert!(face.dot(&n) > 0.0);
            assert!((n.norm() - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn the_soles_lie_at_the_toe_joints_height_and_nothing_lower() {
        let sk = crate::stdlib::humanoid();
        let rest = sk.rest_positions(1.7);
        let toe = rest[sk.joint("toe.l").unwrap()][1];
        let body = body(sk, 1.7, [1.0; 3]);
        let lowest = body
            .positions
            .iter()
            .map(|p| p[1] as f64)
            .fold(f64::INFINITY, f64::min);
        assert!((lowest - toe).abs() < 1e-4, "lowest {lowest}, toe {toe}");
    }

    #[test]
    fn the_nose_is_in_front_of_the_head() {
        let sk = crate::stdlib::humanoid();
        let body = body(sk, 1.7, [1.0; 3]);
        let head = sk.joint("head").unwrap() as u16;
        let nose_z = body
            .positions
            .iter()
            .zip(&body.colors)
            .filter(|(_, c)| **c == NOSE)
            .map(|(p, _)| p[2])
            .fold(f32::MIN, f32::max);
        let head_back = body
            .positions
            .iter()
            .zip(&body.joints)
            .filter(|(_, j)| **j == head)
            .map(|(p, _)| p[2])
            .fold(f32::MAX, f32::min);
        assert!(nose_z > 0.1 && head_back < 0.0, "{nose_z} {head_back}");
    }
}
