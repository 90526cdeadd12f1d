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
    /// Only clips with these content labels (comma-separated, e.g.
    /// `walk-left,walk-right`); clips are paired by content.
    #[arg(long, value_delimiter = ',')]
    pub content: Vec<String>,
    /// Kinds of edit to learn, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = ["gain".to_string(), "offset".to_string()], value_parser = ["gain", "offset", "speed"])]
    pub kinds: Vec<String>,
    /// Report how close the style brings this content's --from clip to its
    /// --to clip (joint position error after time alignment, with and
    /// without the style).
    #[arg(long, value_name = "CONTENT")]
    pub check: Option<String>,
    /// Learn without the clips of the --check content (a held-out check).
    #[arg(long, requires = "check")]
    pub holdout: bool,
    /// Smallest change printed (gain and speed relative, offset in std).
    #[arg(long, default_value_t = 0.05)]
    pub threshold: f64,
}

fn fail(sources: &SourceMap, diags: &[Diagnostic], code: u8) -> ExitCode {
    let color = std::io::stderr().is_terminal();
    stderr!("{}", diag::render(sources, diags, color, 100));
    ExitCode::from(code)
}

/// The sources of the library's clips with `style` (and `content`, and not
/// `without`).
/// Pairs of (`from`, `to`) sources of the library's clips of one content,
/// keeping the contents in `content` (all when empty) and not `without`.
fn pairs_of(
    lib: &Library,
    space: &FeatureSpace,
    (from, to): (&str, &str),
    content: &[String],
    without: Option<&str>,
) -> Vec<(Array2<f64>, Array2<f64>)> {
    let find = |style: &str, what: &str| {
        lib.clips.iter().position(|c| {
            c.labels.style.as_deref() == Some(style) && c.labels.content.as_deref() == Some(what)
        })
    };
    let mut contents: Vec<&str> = lib
        .clips
        .iter()
        .filter_map(|c| c.labels.content.as_deref())
        .filter(|c| content.is_empty() || content.iter().any(|x| x == c))
        .filter(|c| without != Some(*c))
        .collect();
    contents.sort_unstable();
    contents.dedup();
    contents
        .into_iter()
        .filter_map(|what| Some((find(from, what)?, find(to, what)?)))
        .map(|(a, b)| {
            (
                space.project_all(lib.clip_theta(a)),
                space.project_all(lib.clip_theta(b)),
            )
        })
        .collect()
}

/// Joint positions of a θ motion on the library's humanoid, relative to the
/// root's floor point and heading at each frame.
fn local_positions(
    lib: &Library,
    clip: usize,
    theta: ArrayView2<f64>,
) -> Vec<Vec<nalgebra::Vector3<f64>>> {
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
        a[i].iter()
            .zip(&b[j])
            .map(|(p, q)| (p - q).norm())
            .sum::<f64>()
            / a[i].len().max(1) as f64
    };
    let mut dp = vec![vec![(f64::INFINITY, 0usize); m]; n];
    for i in 0..n {
        for j in 0..m {
            let c = cost(i, j);
            let best = if i == 0 && j == 0 {
                (0.0, 0)
            } else {
                let mut b = (f64::INFINITY, 0);
                for (x, y) in [
                    (i.wrapping_sub(1), j),
                    (i, j.wrapping_sub(1)),
                    (i.wrapping_sub(1), j.wrapping_sub(1)),
                ] {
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
    let lib = match load_library(
        &args.dir,
        crate::stdlib::humanoid(),
        &LibraryOptions::default(),
        &mut sources,
    ) {
        Ok(l) => l,
        Err(d) => return fail(&sources, &d, 1),
    };
    if !lib.warnings.is_empty() {
        let color = std::io::stderr().is_terminal();
        eprint!("{}", diag::render(&sources, &lib.warnings, color, 100));
    }
    let space = match FeatureSpace::fit(lib.theta.view(), &IcaSettings::default()) {
        Ok(w) => w.value,
        Err(d) => return fail(&sources, &d, 1),
    };
    let pairs = pairs_of(
        &lib,
        &space,
        (&args.from, &args.to),
        &args.content,
        args.check.as_deref().filter(|_| args.holdout),
    );
    if pairs.is_empty() {
        let d = Diagnostic::error(
            "E0846",
            format!(
                "the library has no content with clips of both styles `{}` and `{}`",
                args.from, args.to
            ),
        )
        .with_help("styles and contents come from file names (`dataset-1_walk_tired_001.bvh`) or labels.txt");
        return fail(&sources, &[d], 1);
    }
    let mut edits = learn_style(&pairs, args.threshold);
    edits.retain(|e| {
        let kind = match e {
            crate::board::StyleEdit::Gain { .. } => "gain",
            crate::board::StyleEdit::Offset { .. } => "offset",
            crate::board::StyleEdit::Speed { .. } => "speed",
            crate::board::StyleEdit::Hermite { .. } => "hermite",
        };
        args.kinds.iter().any(|k| k == kind)
    });
    stdout!(
        "{}",
        render_style(args.name.as_deref().unwrap_or(&args.to), &edits)
    );
    if let Some(held) = &args.check {
        let pick = |style: &str| {
            lib.clips.iter().position(|c| {
                c.labels.style.as_deref() == Some(style)
                    && c.labels.content.as_deref() == Some(held)
            })
        };
        let (Some(a), Some(b)) = (pick(&args.from), pick(&args.to)) else {
            let d = Diagnostic::error(
                "E0847",
                format!("no `{held}` clips of both styles to check on"),
            );
            return fail(&sources, &[d], 1);
        };
        let target = local_positions(&lib, b, lib.clip_theta(b));
        let plain = local_positions(&lib, a, lib.clip_theta(a));
        let styled_theta = apply_style(&space, lib.clip_theta(a), &edits);
        let styled = local_positions(&lib, a, styled_theta.view());
        let (e0, e1) = (
            aligned_error(&plain, &target),
            aligned_error(&styled, &target),
        );
        stdoutln!(
            "// {} `{held}`: {} → {}: joint position error after time alignment {:.1} mm unedited, {:.1} mm with the style ({})",
            if args.holdout { "held-out" } else { "learnt-on" },
            lib.clips[a].name,
            lib.clips[b].name,
            e0 * 1000.0,
            e1 * 1000.0,
            if e1 < e0 { "closer" } else { "not closer" }
        );
    }
    ExitCode::SUCCESS
}
