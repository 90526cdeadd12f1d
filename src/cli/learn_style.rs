//! `ekonte library learn-style`: a named style from labelled clips (paper
//! section 3.4): the change of each independent component's statistics
//! between the clips of one style and those of another.

use crate::diag::{self, Diagnostic};
use crate::ica::{FeatureSpace, IcaSettings};
use crate::mocap::{load_library, Library, LibraryOptions, RootStart};
use crate::source::SourceMap;
use crate::synth::style::{apply_style, learn_style, render_style};
use ndarray::{Array2, ArrayView2};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `ekonte library learn-style`.
#[derive(Debug, clap::Args)]
pub struct LearnStyleArgs {
    /// The library folder (BVH clips, labelled by file name or labels.txt).
    pub dir: PathBuf,
    /// The style to learn (its clips' style label), e.g. `tired`.
    #[arg(long)]
    pub to: String,
    /// The style it is learnt relative to.
    #[arg(long, default_value = "normal")]
    pub from: String,
    /// The name printed; defaults to --to.
    #[arg(long)]
    pub name: Option<String>,
    /// Only clips with this content label (e.g. `walk`).
    #[arg(long)]
    pub content: Option<String>,
    /// Learn without clips of this content, then report how close the style
    /// brings that content's --from clip to its --to clip (joint position
    /// error after time alignment, with and without the style).
    #[arg(long, value_name = "CONTENT")]
    pub holdout: Option<String>,
    /// Smallest change printed (gain and speed relative, offset in std).
    #[arg(long, default_value_t = 0.05)]
    pub threshold: f64,
}

fn fail(sources: &SourceMap, diags: &[Diagnostic], code: u8) -> ExitCode {
    let color = std::io::stderr().is_terminal();
    eprint!("{}", diag::render(sources, diags, color, 100));
    ExitCode::from(code)
}

/// The sources of the library's clips with `style` (and `content`, and not
/// `without`).
fn sources_of(
    lib: &Library,
    space: &FeatureSpace,
    style: &str,
    content: Option<&str>,
    without: Option<&str>,
) -> Vec<(usize, Array2<f64>)> {
    lib.clips
        .iter()
        .enumerate()
        .filter(|(_, c)| c.labels.style.as_deref() == Some(style))
        .filter(|(_, c)| content.is_none_or(|x| c.labels.content.as_deref() == Some(x)))
        .filter(|(_, c)| without.is_none_or(|x| c.labels.content.as_deref() != Some(x)))
        .map(|(i, _)| (i, space.project_all(lib.clip_theta(i))))
        .collect()
}

/// Joint positions of a θ motion on the library's humanoid, relative to the
/// root's floor point and heading at each frame.
fn local_positions(lib: &Library, clip: usize, theta: ArrayView2<f64>) -> Vec<Vec<nalgebra::Vector3<f64>>> {
    let c = &lib.clips[clip].clip;
    let motion = lib
        .posture
        .decode(theta, &c.skeleton, c.frame_time, RootStart::default());
    (0..motion.frames())
        .map(|f| {
            let pose = motion.global_pose(f);
            let root = pose.positions[0];
            let psi = crate::mocap::posture::heading(&motion.rotation(f, 0), &lib.posture.forward);
            let r = crate::mocap::posture::yaw(-psi);
            pose.positions
                .iter()
                .map(|p| r * nalgebra::Vector3::new(p.x - root.x, p.y, p.z - root.z))
                .collect()
        })
        .collect()
}

/// Mean joint position error (m) between two motions after dynamic time
/// warping (each frame of either matched to a frame of the other, in order).
pub fn aligned_error(a: &[Vec<nalgebra::Vector3<f64>>], b: &[Vec<nalgebra::Vector3<f64>>]) -> f64 {
    let (n, m) = (a.len(), b.len());
    if n == 0 || m == 0 {
        return f64::NAN;
    }
    let cost = |i: usize, j: usize| {
        a[i].iter().zip(&b[j]).map(|(p, q)| (p - q).norm()).sum::<f64>() / a[i].len().max(1) as f64
    };
    let mut dp = vec![vec![(f64::INFINITY, 0usize); m]; n];
    for i in 0..n {
        for j in 0..m {
            let c = cost(i, j);
            let best = if i == 0 && j == 0 {
                (0.0, 0)
            } else {
                let mut b = (f64::INFINITY, 0);
                for (x, y) in [(i.wrapping_sub(1), j), (i, j.wrapping_sub(1)), (i.wrapping_sub(1), j.wrapping_sub(1))] {
                    if x < n && y < m && dp[x][y].0 < b.0 {
                        b = dp[x][y];
                    }
                }
                b
            };
            dp[i][j] = (best.0 + c, best.1 + 1);
        }
    }
    let (sum, steps) = dp[n - 1][m - 1];
    sum / steps.max(1) as f64
}

/// Runs `ekonte library learn-style`.
pub fn run(args: LearnStyleArgs) -> ExitCode {
    let mut sources = SourceMap::default();
    let lib = match load_library(&args.dir, crate::stdlib::humanoid(), &LibraryOptions::default(), &mut sources) {
        Ok(l) => l,
        Err(d) => return fail(&sources, &d, 1),
    };
    let space = match FeatureSpace::fit(lib.theta.view(), &IcaSettings::default()) {
        Ok(w) => w.value,
        Err(d) => return fail(&sources, &d, 1),
    };
    let content = args.content.as_deref();
    let without = args.holdout.as_deref();
    let from = sources_of(&lib, &space, &args.from, content, without);
    let to = sources_of(&lib, &space, &args.to, content, without);
    if from.is_empty() || to.is_empty() {
        let missing = if from.is_empty() { &args.from } else { &args.to };
        let d = Diagnostic::error("E0546", format!("the library has no clips of style `{missing}`"))
            .with_help("styles come from file names (`dataset-1_walk_tired_001.bvh`) or labels.txt");
        return fail(&sources, &[d], 1);
    }
    let strip = |v: Vec<(usize, Array2<f64>)>| v.into_iter().map(|(_, y)| y).collect::<Vec<_>>();
    let edits = learn_style(&strip(from), &strip(to), args.threshold);
    print!("{}", render_style(args.name.as_deref().unwrap_or(&args.to), &edits));
    if let Some(held) = &args.holdout {
        let pick = |style: &str| {
            lib.clips.iter().position(|c| {
                c.labels.style.as_deref() == Some(style) && c.labels.content.as_deref() == Some(held)
            })
        };
        let (Some(a), Some(b)) = (pick(&args.from), pick(&args.to)) else {
            let d = Diagnostic::error("E0547", format!("no `{held}` clips of both styles to check on"));
            return fail(&sources, &[d], 1);
        };
        let target = local_positions(&lib, b, lib.clip_theta(b));
        let plain = local_positions(&lib, a, lib.clip_theta(a));
        let styled_theta = apply_style(&space, lib.clip_theta(a), &edits);
        let styled = local_positions(&lib, a, styled_theta.view());
        let (e0, e1) = (aligned_error(&plain, &target), aligned_error(&styled, &target));
        println!(
            "// held-out `{held}`: {} → {}: joint position error after time alignment {:.1} mm unedited, {:.1} mm with the style ({})",
            lib.clips[a].name,
            lib.clips[b].name,
            e0 * 1000.0,
            e1 * 1000.0,
            if e1 < e0 { "closer" } else { "not closer" }
        );
    }
    ExitCode::SUCCESS
}
