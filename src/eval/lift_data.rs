//! The test material of the lifting benchmark: clips read from a folder,
//! the joint tree below each clip's pelvis, its poses and the stdlib
//! humanoid's bone lengths mapped onto it.

use crate::diag::{Diagnostic, Diagnostics};
use crate::lift::{LiftSkeleton, Role};
use crate::mocap::normalise::{extent, infer_unit};
use crate::mocap::{choose_stdlib_map, read_bvh, Clip, RetargetMap};
use crate::source::SourceMap;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

/// Which clips of a folder a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, Default)]
pub enum Split {
    /// Every clip of `--library` builds the prior; every clip of `--test`
    /// is tested.
    #[default]
    All,
    /// The DEV split of the Bandai Namco data: clips in the styles `happy`,
    /// `tired` and `proud` are tested, all others build the prior (so both
    /// folders may be the same).
    Dev,
}

/// The styles of the DEV-TEST clips.
pub const DEV_TEST_STYLES: [&str; 3] = ["happy", "tired", "proud"];

/// Whether a clip file belongs to the test side (`true`) or the library
/// side of `split`.
fn is_test_clip(path: &Path) -> bool {
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
    let labels = crate::mocap::labels::labels_from_name(stem);
    labels
        .style
        .is_some_and(|s| DEV_TEST_STYLES.contains(&s.as_str()))
}

/// The `.bvh` files of `dir` in sorted order that `split` gives to the test
/// side (`test = true`) or the library side.
pub fn clip_files(dir: &Path, split: Split, test: bool) -> Result<Vec<PathBuf>, Diagnostics> {
    let read = std::fs::read_dir(dir).map_err(|e| {
        vec![Diagnostic::error(
            "E0530",
            format!("cannot read `{}`: {e}", dir.display()),
        )]
    })?;
    let mut files: Vec<PathBuf> = read
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("bvh")))
        .filter(|p| split == Split::All || is_test_clip(p) == test)
        .collect();
    files.sort();
    Ok(files)
}

/// A clip reduced to the joints from its pelvis down, in metres.
#[derive(Debug, Clone)]
pub struct ClipTree {
    /// The file stem.
    pub name: String,
    /// The tree with the clip's rest offsets (metres) and roles from the
    /// retarget map.
    pub skeleton: LiftSkeleton,
    /// Clip joint index of each tree joint.
    pub joints: Vec<usize>,
    /// The humanoid joint each tree joint maps to, where the map names it.
    pub humanoid: Vec<Option<String>>,
    /// The clip, in file units.
    pub clip: Clip,
    /// Metres per file unit.
    pub unit: f64,
}

impl ClipTree {
    /// World positions (metres) of the tree's joints in frame `f`.
    pub fn positions(&self, f: usize) -> Vec<Vector3<f64>> {
        let pose = self.clip.global_pose(f);
        self.joints
            .iter()
            .map(|&j| pose.positions[j] * self.unit)
            .collect()
    }
}

/// Reads a clip and finds its pelvis through the stdlib retarget map that
/// fits it (Bandai Namco: `Hips`; `joint_Root` is a floor marker).
pub fn load_tree(path: &Path, sources: &mut SourceMap) -> Result<ClipTree, Diagnostics> {
    let (_, clip) = read_bvh(path, sources)?;
    let skeleton = &clip.skeleton;
    let names = skeleton.names();
    let map: Option<RetargetMap> = choose_stdlib_map(names.iter().copied());
    let target = |name: &str| {
        map.as_ref()
            .and_then(|m| m.target_of(name))
            .map(str::to_string)
    };
    let pelvis = skeleton
        .joints
        .iter()
        .position(|j| target(&j.name).as_deref() == Some("pelvis"))
        .unwrap_or(0);
    let unit = infer_unit(extent(&clip).y).map_or(1.0, |u| u.metres());
    let mut joints = vec![pelvis];
    for j in pelvis + 1..skeleton.joints.len() {
        if skeleton.joints[j]
            .parent
            .is_some_and(|p| joints.contains(&p))
        {
            joints.push(j);
        }
    }
    let humanoid: Vec<Option<String>> = joints
        .iter()
        .map(|&j| target(&skeleton.joints[j].name))
        .collect();
    let tree = LiftSkeleton {
        names: joints
            .iter()
            .map(|&j| skeleton.joints[j].name.clone())
            .collect(),
        parents: joints
            .iter()
            .map(|&j| {
                let p = skeleton.joints[j].parent?;
                joints.iter().position(|&k| k == p).filter(|_| j != pelvis)
            })
            .collect(),
        offsets: joints
            .iter()
            .map(|&j| {
                if j == pelvis {
                    Vector3::zeros()
                } else {
                    skeleton.joints[j].offset * unit
                }
            })
            .collect(),
        roles: humanoid
            .iter()
            .map(|h| h.as_deref().and_then(Role::from_humanoid))
            .collect(),
        limits: vec![None; joints.len()],
    };
    Ok(ClipTree {
        name: path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("")
            .to_string(),
        skeleton: tree,
        joints,
        humanoid,
        clip,
        unit,
    })
}

/// Bone lengths (per tree joint) of the stdlib humanoid scaled to the
/// subject's height, each clip bone taking the length between the humanoid
/// joints its ends map to. The height is chosen so the humanoid's
/// pelvis-to-head and pelvis-to-left-ankle chains sum to the clip's. Bones
/// whose ends do not map keep the clip's length.
pub fn stdlib_lengths(tree: &ClipTree) -> Vec<f64> {
    let humanoid = crate::stdlib::humanoid();
    let rest = humanoid.rest_positions(1.0);
    let skeleton = &tree.skeleton;
    let own = skeleton.lengths();
    let unit_length = |j: usize| -> Option<f64> {
        let p = skeleton.parents[j]?;
        let a = humanoid.joint(tree.humanoid[j].as_deref()?)?;
        let b = humanoid.joint(tree.humanoid[p].as_deref()?)?;
        Some(Vector3::from(rest[a]).metric_distance(&Vector3::from(rest[b])))
    };
    let mut chain_clip = 0.0;
    let mut chain_unit = 0.0;
    for end in ["head", "foot.l"] {
        let Some(mut j) = tree.humanoid.iter().position(|h| h.as_deref() == Some(end)) else {
            continue;
        };
        while skeleton.parents[j].is_some() {
            if let Some(u) = unit_length(j) {
                chain_clip += own[j];
                chain_unit += u;
            }
            j = skeleton.parents[j].expect("checked");
        }
    }
    let height = if chain_unit > 0.0 {
        chain_clip / chain_unit
    } else {
        1.0
    };
    (0..skeleton.len())
        .map(|j| unit_length(j).map_or(own[j], |u| u * height))
        .collect()
}
