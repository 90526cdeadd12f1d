//! BVH writer: a [`Clip`] back to Biovision text.
//!
//! Position channels are written as the skeleton declares them. Rotation
//! channels keep the file's order when it has three distinct axes; any other
//! layout is written as `Zrotation Xrotation Yrotation`, which loses nothing.

use super::clip::{Channel, Clip, ClipSkeleton};
use super::euler;
use std::fmt::Write;

/// The BVH text of `clip`.
pub fn write_bvh(clip: &Clip) -> String {
    let layouts: Vec<Vec<Channel>> = clip
        .skeleton
        .joints
        .iter()
        .map(|j| output_channels(&j.channels, j.parent.is_none()))
        .collect();
    let mut out = String::from("HIERARCHY\n");
    write_joint(&clip.skeleton, &layouts, 0, 0, &mut out);
    let _ = writeln!(
        out,
        "MOTION\nFrames: {}\nFrame Time: {}",
        clip.frames(),
        number(clip.frame_time)
    );
    let mut line = String::new();
    for f in 0..clip.frames() {
        line.clear();
        for (j, layout) in layouts.iter().enumerate() {
            let t = clip.translation(f, j);
            let rot_axes: Vec<usize> = layout
                .iter()
                .filter(|c| c.is_rotation())
                .map(|c| c.axis())
                .collect();
            let angles = if rot_axes.len() == 3 {
                euler::decompose(
                    &clip.rotation(f, j),
                    [rot_axes[0], rot_axes[1], rot_axes[2]],
                )
            } else {
                [0.0; 3]
            };
            let mut k = 0;
            for c in layout {
                let v = if c.is_rotation() {
                    k += 1;
                    angles[k - 1].to_degrees()
                } else {
                    t[c.axis()]
                };
                if !line.is_empty() {
                    line.push(' ');
                }
                line.push_str(&number(v));
            }
        }
        out.push_str(&line);
        out.push('\n');
    }
    out
}

/// The channels written for a joint that declared `channels`.
fn output_channels(channels: &[Channel], root: bool) -> Vec<Channel> {
    let mut out: Vec<Channel> = channels
        .iter()
        .copied()
        .filter(|c| !c.is_rotation())
        .collect();
    if root && out.is_empty() {
        out = vec![Channel::Xposition, Channel::Yposition, Channel::Zposition];
    }
    let rot: Vec<Channel> = channels
        .iter()
        .copied()
        .filter(|c| c.is_rotation())
        .collect();
    if rot.len() == 3 {
        out.extend(rot);
    } else {
        out.extend([Channel::Zrotation, Channel::Xrotation, Channel::Yrotation]);
    }
    out
}

fn write_joint(
    skeleton: &ClipSkeleton,
    layouts: &[Vec<Channel>],
    j: usize,
    depth: usize,
    out: &mut String,
) {
    let joint = &skeleton.joints[j];
    let pad = "  ".repeat(depth);
    let kind = if joint.parent.is_none() {
        "ROOT"
    } else {
        "JOINT"
    };
    let _ = writeln!(out, "{pad}{kind} {}\n{pad}{{", joint.name);
    let _ = writeln!(out, "{pad}  OFFSET {}", vector(&joint.offset));
    let names: Vec<&str> = layouts[j].iter().map(|c| c.name()).collect();
    let _ = writeln!(out, "{pad}  CHANNELS {} {}", names.len(), names.join(" "));
    for c in skeleton.children(j) {
        write_joint(skeleton, layouts, c, depth + 1, out);
    }
    for e in &joint.end_sites {
        let _ = writeln!(
            out,
            "{pad}  End Site\n{pad}  {{\n{pad}    OFFSET {}\n{pad}  }}",
            vector(e)
        );
    }
    let _ = writeln!(out, "{pad}}}");
}

fn vector(v: &nalgebra::Vector3<f64>) -> String {
    format!("{} {} {}", number(v.x), number(v.y), number(v.z))
}

/// A number with nine decimals, trailing zeros dropped.
fn number(v: f64) -> String {
    let s = format!("{v:.9}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" || s.is_empty() {
        "0".to_string()
    } else {
        s.to_string()
    }
}
