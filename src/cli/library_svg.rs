//! The pictures of `ekonte library inspect --svg`: a clip's component curves
//! (the paper's Fig. 5) and one component's effect on the skeleton (Fig. 6).

use super::library::BuiltLibrary;
use crate::mocap::rig::rig;
use ndarray::Array1;
use std::fmt::Write;

/// Colours of the curves, one per component.
const COLOURS: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
];

/// The SVG document with both figures side by side.
pub fn figures(lib: &BuiltLibrary, clip: usize, component: usize) -> String {
    let mut svg = String::new();
    let _ = write!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="1000" height="420" viewBox="0 0 1000 420" font-family="sans-serif" font-size="12">
<rect width="1000" height="420" fill="white"/>
"#
    );
    curves(&mut svg, lib, clip);
    skeletons(&mut svg, lib, component);
    svg.push_str("</svg>\n");
    svg
}

/// Fig. 5: the first components of one clip over time, stacked.
fn curves(svg: &mut String, lib: &BuiltLibrary, clip: usize) {
    let c = &lib.clips[clip];
    let rows = &lib.sources[c.frames[0]..c.frames[1]];
    let shown = lib.space.components().min(COLOURS.len());
    let (x0, y0, w, h) = (40.0, 40.0, 520.0, 340.0);
    let band = h / shown as f64;
    let _ = writeln!(
        svg,
        r#"<text x="{x0}" y="24">{} — components 1 to {shown}</text>"#,
        escape(&c.name)
    );
    for k in 0..shown {
        let mid = y0 + band * (k as f64 + 0.5);
        let _ = writeln!(svg, r#"<text x="8" y="{:.1}">y{}</text>"#, mid + 4.0, k + 1);
        let _ = writeln!(
            svg,
            r##"<line x1="{x0}" y1="{mid:.1}" x2="{:.1}" y2="{mid:.1}" stroke="#ccc"/>"##,
            x0 + w
        );
        let n = rows.len().max(2);
        let points: Vec<String> = rows
            .iter()
            .enumerate()
            .map(|(t, r)| {
                // Sources have unit variance: ±3 fills the band.
                let y = mid - (r[k] / 3.0).clamp(-1.0, 1.0) * band * 0.45;
                format!("{:.1},{y:.1}", x0 + w * t as f64 / (n - 1) as f64)
            })
            .collect();
        let _ = writeln!(
            svg,
            r#"<polyline fill="none" stroke="{}" stroke-width="1.5" points="{}"/>"#,
            COLOURS[k],
            points.join(" ")
        );
    }
}

/// Fig. 6: the skeleton at the mean posture and moved by ±2 along one
/// component, seen from the side and from the front.
fn skeletons(svg: &mut String, lib: &BuiltLibrary, component: usize) {
    let posture = lib.posture();
    let humanoid = crate::stdlib::humanoid();
    let r = rig(humanoid, 1.7);
    let _ = writeln!(
        svg,
        r#"<text x="600" y="24">component {} at −2, 0, +2 (side and front)</text>"#,
        component + 1
    );
    for (i, amount) in [-2.0, 0.0, 2.0].into_iter().enumerate() {
        let mut y = Array1::zeros(lib.space.components());
        y[component] = amount;
        let theta = lib.space.reconstruct(y.view());
        let (rotations, _) = posture.decode_pose(theta.view());
        let mut clip = crate::mocap::clip::Clip::rest(r.skeleton.clone(), 1.0 / 30.0, 1);
        for (j, q) in rotations.iter().enumerate().take(clip.joint_count()) {
            clip.rotations[j] = *q;
        }
        let pose = clip.global_pose(0);
        let colour = ["#d62728", "#333", "#1f77b4"][i];
        for (view, x_off) in [(2usize, 660.0), (0usize, 860.0)] {
            for (j, joint) in r.skeleton.joints.iter().enumerate() {
                let Some(p) = joint.parent else { continue };
                let (a, b) = (pose.positions[p], pose.positions[j]);
                let sx =
                    |v: &nalgebra::Vector3<f64>| x_off + 110.0 * if view == 2 { v.z } else { -v.x };
                let sy =
                    |v: &nalgebra::Vector3<f64>| 390.0 - 180.0 * (v.y - pose.positions[0].y + 0.95);
                let _ = writeln!(
                    svg,
                    r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{colour}" stroke-width="2" opacity="0.8"/>"#,
                    sx(&a),
                    sy(&a),
                    sx(&b),
                    sy(&b)
                );
            }
        }
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
