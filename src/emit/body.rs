//! A simple body for a skeleton: one box along every bone, in the rest pose,
//! each box bound wholly to the joint the bone hangs from, so that every
//! viewer shows a figure that moves with the joints.

use crate::skeleton::Skeleton;
use nalgebra::Vector3;

/// Vertex and index data of a body mesh, in the rest (bind) pose, metres.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Body {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals (flat: four vertices per box face).
    pub normals: Vec<[f32; 3]>,
    /// The joint each vertex follows (one influence, weight one).
    pub joints: Vec<u16>,
    /// Triangles, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
}

/// Thinnest and thickest half-width of a bone's box, in units of height.
const HALF_WIDTH: (f64, f64) = (0.012, 0.03);
/// A box's half-width as a fraction of its bone's length.
const SLENDERNESS: f64 = 0.22;

/// The body of `skeleton` at `height` metres: a box per bone longer than a
/// millimetre.
pub fn body(skeleton: &Skeleton, height: f64) -> Body {
    let rest = skeleton.rest_positions(height);
    let mut out = Body::default();
    for (j, joint) in skeleton.joints.iter().enumerate() {
        let Some(p) = joint.parent else { continue };
        let a = Vector3::from(rest[p]);
        let b = Vector3::from(rest[j]);
        let length = (b - a).norm();
        if length < 1e-3 {
            continue;
        }
        let w = (SLENDERNESS * length).clamp(HALF_WIDTH.0 * height, HALF_WIDTH.1 * height);
        add_box(&mut out, a, b, w, p as u16);
    }
    out
}

/// Appends a box of half-width `w` from `a` to `b`, bound to `joint`.
fn add_box(out: &mut Body, a: Vector3<f64>, b: Vector3<f64>, w: f64, joint: u16) {
    let d = (b - a).normalize();
    // Any direction not along the bone gives the box's sides.
    let helper = if d.y.abs() < 0.9 {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let u = d.cross(&helper).normalize();
    let v = d.cross(&u);
    let corner = |s: f64, t: f64, end: bool| (if end { b } else { a }) + u * (s * w) + v * (t * w);
    // Faces as (outward normal, four corners counter-clockwise seen from outside).
    let faces: [(Vector3<f64>, [Vector3<f64>; 4]); 6] = [
        (
            u,
            [
                corner(1.0, -1.0, false),
                corner(1.0, 1.0, false),
                corner(1.0, 1.0, true),
                corner(1.0, -1.0, true),
            ],
        ),
        (
            -u,
            [
                corner(-1.0, 1.0, false),
                corner(-1.0, -1.0, false),
                corner(-1.0, -1.0, true),
                corner(-1.0, 1.0, true),
            ],
        ),
        (
            v,
            [
                corner(1.0, 1.0, false),
                corner(-1.0, 1.0, false),
                corner(-1.0, 1.0, true),
                corner(1.0, 1.0, true),
            ],
        ),
        (
            -v,
            [
                corner(-1.0, -1.0, false),
                corner(1.0, -1.0, false),
                corner(1.0, -1.0, true),
                corner(-1.0, -1.0, true),
            ],
        ),
        (
            d,
            [
                corner(1.0, -1.0, true),
                corner(1.0, 1.0, true),
                corner(-1.0, 1.0, true),
                corner(-1.0, -1.0, true),
            ],
        ),
        (
            -d,
            [
                corner(-1.0, -1.0, false),
                corner(-1.0, 1.0, false),
                corner(1.0, 1.0, false),
                corner(1.0, -1.0, false),
            ],
        ),
    ];
    for (normal, corners) in faces {
        let base = out.positions.len() as u32;
        let (p0, p1, p2) = (corners[0], corners[1], corners[2]);
        // Keep the winding counter-clockwise about the outward normal.
        let flip = (p1 - p0).cross(&(p2 - p0)).dot(&normal) < 0.0;
        for c in corners {
            out.positions.push([c.x as f32, c.y as f32, c.z as f32]);
            out.normals
                .push([normal.x as f32, normal.y as f32, normal.z as f32]);
            out.joints.push(joint);
        }
        let quad = if flip {
            [0, 2, 1, 0, 3, 2]
        } else {
            [0, 1, 2, 0, 2, 3]
        };
        out.indices.extend(quad.iter().map(|i| base + i));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_box_per_bone_with_outward_counter_clockwise_faces() {
        let sk = crate::stdlib::humanoid();
        let body = body(sk, 1.7);
        let bones = sk.joints.iter().filter(|j| j.parent.is_some()).count();
        assert_eq!(body.positions.len(), bones * 24);
        assert_eq!(body.indices.len(), bones * 36);
        for tri in body.indices.chunks_exact(3) {
            let p = |i: u32| Vector3::from(body.positions[i as usize]).cast::<f64>();
            let n = Vector3::from(body.normals[tri[0] as usize]).cast::<f64>();
            let face = (p(tri[1]) - p(tri[0])).cross(&(p(tri[2]) - p(tri[0])));
            assert!(face.dot(&n) > 0.0);
            assert!((n.norm() - 1.0).abs() < 1e-6);
        }
    }
}
