//! `ekonte library`: build a motion library's feature space and inspect it.

use super::compile::{fail, report};
use super::learn_style;
use super::Format;
use crate::ica::{FeatureSpace, IcaSettings};
use crate::mocap::library::{load_library, Library, LibraryOptions};
use crate::source::SourceMap;
use clap::Subcommand;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `ekonte library`.
#[derive(Debug, clap::Args)]
pub struct LibraryArgs {
    #[command(subcommand)]
    pub command: LibraryCommand,
}

/// The `library` subcommands.
#[derive(Debug, Subcommand)]
pub enum LibraryCommand {
    /// Import a folder of BVH clips, retarget them onto the humanoid and fit
    /// the ICA feature space; write both to FILE.
    Build(BuildArgs),
    /// Print what a library holds: clips, parameters, components, the
    /// variance each explains and the joints each moves most.
    Inspect(InspectArgs),
    /// Derive a named style from labelled clips and print it in the
    /// storyboard language (`style tired { ic 1 gain … }`).
    LearnStyle(learn_style::LearnStyleArgs),
}

/// Arguments of `ekonte library build`.
#[derive(Debug, clap::Args)]
pub struct BuildArgs {
    /// The folder of clips (labels from file names or a `labels.txt`).
    pub dir: PathBuf,
    /// Where to write the built library (JSON).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Keep the components that explain this share of the variance.
    #[arg(long, default_value_t = 0.9, conflicts_with = "components")]
    pub variance: f64,
    /// Keep exactly this many components.
    #[arg(long)]
    pub components: Option<usize>,
}

/// Arguments of `ekonte library inspect`.
#[derive(Debug, clap::Args)]
pub struct InspectArgs {
    /// A built library file, or a folder of clips (fitted on the fly).
    pub path: PathBuf,
    /// Also draw a clip's component curves and one component's effect on the
    /// skeleton (the paper's Fig. 5 and 6) into this SVG file.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// The clip drawn in the SVG (its file stem); the first clip by default.
    #[arg(long)]
    pub clip: Option<String>,
    /// The component whose effect is drawn (1-based).
    #[arg(long, default_value_t = 1)]
    pub component: usize,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// A built library: which clips, how θ is laid out, and the fitted space.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BuiltLibrary {
    pub format: u32,
    pub clips: Vec<BuiltClip>,
    pub parameters: Vec<String>,
    /// The posture parametrisation: joint names, each joint's mean
    /// rotation `[x, y, z, w]` and the root's forward axis.
    pub posture_joints: Vec<String>,
    pub posture_means: Vec<[f64; 4]>,
    pub forward: [f64; 3],
    pub space: FeatureSpace,
    /// The components' curves over all frames (frames × components), so
    /// inspection needs no refit.
    pub sources: Vec<Vec<f64>>,
}

/// One clip of a built library.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BuiltClip {
    pub name: String,
    pub content: Option<String>,
    pub style: Option<String>,
    pub frames: [usize; 2],
}

/// Runs `ekonte library`.
pub fn run(args: LibraryArgs) -> ExitCode {
    match args.command {
        LibraryCommand::Build(a) => build(a),
        LibraryCommand::Inspect(a) => inspect(a),
        LibraryCommand::LearnStyle(a) => learn_style::run(a),
    }
}

fn settings(variance: f64, components: Option<usize>) -> IcaSettings {
    IcaSettings {
        components: match components {
            Some(m) => crate::ica::ComponentRule::Fixed(m),
            None => crate::ica::ComponentRule::Variance(variance),
        },
        ..IcaSettings::default()
    }
}

/// Imports a folder and fits its feature space, printing diagnostics.
fn fit_folder(dir: &Path, settings: &IcaSettings) -> Result<(Library, BuiltLibrary), ExitCode> {
    if !dir.is_dir() {
        return Err(fail(format!(
            "`{}` is not a folder of clips",
            dir.display()
        )));
    }
    let mut sources = SourceMap::new();
    let library = load_library(
        dir,
        crate::stdlib::humanoid(),
        &LibraryOptions::default(),
        &mut sources,
    )
    .map_err(|d| {
        report(&sources, &d, Format::Human);
        ExitCode::from(1)
    })?;
    // Clips skipped while loading (W0530–W0533).
    report(&sources, &library.warnings, Format::Human);
    let fitted = FeatureSpace::fit(library.theta.view(), settings).map_err(|d| {
        report(&sources, &d, Format::Human);
        ExitCode::from(1)
    })?;
    report(&sources, &fitted.warnings, Format::Human);
    let space = fitted.value;
    let y = space.project_all(library.theta.view());
    let built = BuiltLibrary {
        format: 1,
        clips: library
            .clips
            .iter()
            .map(|c| BuiltClip {
                name: c.name.clone(),
                content: c.labels.content.clone(),
                style: c.labels.style.clone(),
                frames: [c.frames.start, c.frames.end],
            })
            .collect(),
        parameters: library.posture.parameter_names(),
        posture_joints: library.posture.joints.clone(),
        posture_means: library
            .posture
            .means
            .iter()
            .map(|q| [q.i, q.j, q.k, q.w])
            .collect(),
        forward: [
            library.posture.forward.x,
            library.posture.forward.y,
            library.posture.forward.z,
        ],
        sources: y.rows().into_iter().map(|r| r.to_vec()).collect(),
        space,
    };
    Ok((library, built))
}

fn build(a: BuildArgs) -> ExitCode {
    let (_, built) = match fit_folder(&a.dir, &settings(a.variance, a.components)) {
        Ok(x) => x,
        Err(code) => return code,
    };
    let json = match serde_json::to_vec(&built) {
        Ok(j) => j,
        Err(e) => return fail(format!("cannot encode the library: {e}")),
    };
    if let Err(e) = crate::disk::write_file(&a.output, &json) {
        return fail(format!("cannot write `{}`: {e}", a.output.display()));
    }
    stderrln!(
        "{} clips, {} frames, {} parameters, {} components → {}",
        built.clips.len(),
        built.space.frames(),
        built.space.params(),
        built.space.components(),
        a.output.display()
    );
    ExitCode::SUCCESS
}

/// The share of θ's variance each component explains, and the joints it
/// moves most (by the squared loadings of its column of A, summed per joint).
#[derive(Debug, Serialize)]
struct ComponentSummary {
    component: usize,
    variance: f64,
    joints: Vec<String>,
}

fn summarise(built: &BuiltLibrary) -> Vec<ComponentSummary> {
    let a = built.space.mixing();
    let total: f64 = built.space.eigenvalues().sum();
    (0..a.ncols())
        .map(|k| {
            let col = a.column(k);
            let mut per_joint: Vec<(String, f64)> = Vec::new();
            for (name, v) in built.parameters.iter().zip(col.iter()) {
                let joint = name
                    .rsplit_once('.')
                    .map_or(name.as_str(), |(j, _)| j)
                    .to_string();
                match per_joint.iter_mut().find(|(j, _)| *j == joint) {
                    Some((_, s)) => *s += v * v,
                    None => per_joint.push((joint, v * v)),
                }
            }
            per_joint.sort_by(|x, y| y.1.total_cmp(&x.1).then(x.0.cmp(&y.0)));
            ComponentSummary {
                component: k + 1,
                variance: col.iter().map(|v| v * v).sum::<f64>() / total.max(f64::MIN_POSITIVE),
                joints: per_joint.into_iter().take(3).map(|(j, _)| j).collect(),
            }
        })
        .collect()
}

fn inspect(a: InspectArgs) -> ExitCode {
    let built = if a.path.is_dir() {
        match fit_folder(&a.path, &settings(0.9, None)) {
            Ok((_, b)) => b,
            Err(code) => return code,
        }
    } else {
        let bytes = match crate::disk::open_regular(&a.path).and_then(|mut f| {
            let mut bytes = Vec::new();
            std::io::Read::read_to_end(&mut f, &mut bytes).map(|_| bytes)
        }) {
            Ok(b) => b,
            Err(e) => return fail(format!("cannot read `{}`: {e}", a.path.display())),
        };
        match serde_json::from_slice::<BuiltLibrary>(&bytes) {
            Ok(b) if b.format == 1 => b,
            Ok(_) => {
                return fail(format!(
                    "`{}` was built by another version of ekonte; rebuild it",
                    a.path.display()
                ))
            }
            Err(e) => {
                return fail(format!(
                    "`{}` is not a built library: {e}",
                    a.path.display()
                ))
            }
        }
    };
    let summary = summarise(&built);
    if a.json {
        let out = serde_json::json!({
            "clips": built.clips.len(),
            "frames": built.space.frames(),
            "parameters": built.space.params(),
            "components": built.space.components(),
            "contribution": built.space.contribution(),
            "per_component": summary,
        });
        stdoutln!("{}", serde_json::to_string_pretty(&out).unwrap_or_default());
    } else {
        stdoutln!(
            "{} clips, {} frames, {} parameters, {} components ({:.1} % of the variance)",
            built.clips.len(),
            built.space.frames(),
            built.space.params(),
            built.space.components(),
            100.0 * built.space.contribution()
        );
        stdoutln!("component  variance  joints it moves most");
        for c in &summary {
            stdoutln!(
                "{:>9}  {:>7.1} %  {}",
                c.component,
                100.0 * c.variance,
                c.joints.join(", ")
            );
        }
    }
    if let Some(out) = &a.svg {
        let clip = match &a.clip {
            Some(name) => match built.clips.iter().position(|c| &c.name == name) {
                Some(i) => i,
                None => return fail(format!("no clip `{name}` in the library")),
            },
            None => 0,
        };
        if a.component == 0 || a.component > built.space.components() {
            return fail(format!(
                "component {} does not exist (1 to {})",
                a.component,
                built.space.components()
            ));
        }
        let svg = super::library_svg::figures(&built, clip, a.component - 1);
        if let Err(e) = crate::disk::write_file(out, svg.as_bytes()) {
            return fail(format!("cannot write `{}`: {e}", out.display()));
        }
        stderrln!("wrote {}", out.display());
    }
    ExitCode::SUCCESS
}

impl BuiltLibrary {
    /// The posture parametrisation the library was built with.
    pub fn posture(&self) -> crate::mocap::posture::PostureSpace {
        use nalgebra::{Quaternion, UnitQuaternion, Vector3};
        crate::mocap::posture::PostureSpace {
            joints: self.posture_joints.clone(),
            means: self
                .posture_means
                .iter()
                .map(|q| UnitQuaternion::from_quaternion(Quaternion::new(q[3], q[0], q[1], q[2])))
                .collect(),
            forward: Vector3::from(self.forward),
        }
    }
}
