//! The one shape bodies are made of: a cuboid between two cross-sections,
//! each end bound to its own joint, with flat outward normals and a colour.

use super::body::Body;
use nalgebra::Vector3;

/// A cuboid along an axis: its two end faces are the rectangles
/// `start ± u·half[0] ± v·half[1]` and `end ± …`; the vertices of the start
/// face follow `joints[0]`, those of the end face `joints[1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cuboid {
    /// Centre of the start face, metres.
    pub start: Vector3<f64>,
    /// Centre of the end face, metres.
    pub end: Vector3<f64>,
    /// A unit direction across the cuboid (made perpendicular to its axis).
    pub across: Vector3<f64>,
    /// Half-extents of the start face along `across` and along the third
    /// direction.
    pub half: [f64; 2],
    /// Half-extents of the end face (a tapered cuboid when they differ).
    pub half_end: [f64; 2],
    /// The joints the start and end faces follow.
    pub joints: [u16; 2],
    /// Linear RGB colour.
    pub color: [f32; 3],
}

impl Cuboid {
    /// An axis-aligned box from `min` to `max` (rest pose), running along Z
    /// from its back face (bound to `joints[0]`) to its front face
    /// (`joints[1]`).
    pub fn aligned(
        min: Vector3<f64>,
        max: Vector3<f64>,
        joints: [u16; 2],
        color: [f32; 3],
    ) -> Cuboid {
        let mid = (min + max) / 2.0;
        Cuboid {
            start: Vector3::new(mid.x, mid.y, min.z),
            end: Vector3::new(mid.x, mid.y, max.z),
            across: Vector3::x(),
            half: [(max.x - min.x) / 2.0, (max.y - min.y) / 2.0],
            half_end: [(max.x - min.x) / 2.0, (max.y - min.y) / 2.0],
            joints,
            color,
        }
    }
}

/// Appends `c` to `out`: six faces of four vertices, counter-clockwise
/// seen from outside. A cuboid shorter than a tenth of a millimetre or
/// whose `across` is along its axis is skipped.
pub fn add_cuboid(out: &mut Body, c: &Cuboid) {
    let Some(d) = (c.end - c.start).try_normalize(1e-4) else {
        return;
    };
    let Some(u) = (c.across - d * c.across.dot(&d)).try_normalize(1e-6) else {
        return;
    };
    let v = d.cross(&u);
    let corner = |s: f64, t: f64, end: bool| {
        let (centre, half) = if end {
            (c.end, c.half_end)
        } else {
            (c.start, c.half)
        };
        (centre + u * (s * half[0]) + v * (t * half[1]), end)
    };
    let middle = (c.start + c.end) / 2.0;
    // Faces as (the outward direction of an untapered cuboid, four corners).
    let faces = [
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
    for (axis, corners) in faces {
        let base = out.positions.len() as u32;
        let (p0, p1, p2, p3) = (corners[0].0, corners[1].0, corners[2].0, corners[3].0);
        // The face's own normal (a tapered side leans), pointing away from
        // the middle; the winding kept counter-clockwise about it.
        let centroid = (p0 + p1 + p2 + p3) / 4.0;
        let mut normal = (p2 - p0)
            .cross(&(p3 - p1))
            .try_normalize(1e-12)
            .unwrap_or(axis);
        if normal.dot(&(centroid - middle)) < 0.0 {
            normal = -normal;
        }
        let flip = (p1 - p0).cross(&(p2 - p0)).dot(&normal) < 0.0;
        for (p, end) in corners {
            out.positions.push([p.x as f32, p.y as f32, p.z as f32]);
            out.normals
                .push([normal.x as f32, normal.y as f32, normal.z as f32]);
            out.colors.push(c.color);
            out.joints.push(c.joints[usize::from(end)]);
        }
        let quad = if flip {
            [0, 2, 1, 0, 3, 2]
        } else {
            [0, 1, 2, 0, 2, 3]
        };
        out.indices.extend(quad.iter().map(|i| base + i));
    }
}
