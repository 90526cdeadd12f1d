//! Motion capture: BVH import and export, normalisation and retargeting.
//!
//! Data flows: [`bvh_parse`] reads a file into a [`Clip`]; [`quirks`] and
//! [`normalise`] bring it to metres, Y up and one frame rate; [`retarget`]
//! moves it onto the stdlib humanoid through a [`retarget_map`]; [`library`]
//! gathers clips and [`posture`] turns their frames into the vectors θ(t) the
//! ICA stage fits on.

pub mod bvh_parse;
pub mod bvh_write;
pub mod clip;
pub mod euler;
pub mod labels;
pub mod library;
pub mod normalise;
pub mod posture;
pub mod proportions;
pub mod quirks;
pub mod resample;
pub mod retarget;
pub mod retarget_map;
pub mod rig;

pub use bvh_parse::{parse_bvh, read_bvh, BvhLimits};
pub use bvh_write::write_bvh;
pub use clip::{Channel, Clip, ClipJoint, ClipSkeleton, GlobalPose};
pub use labels::Labels;
pub use library::{load_library, Library, LibraryClip, LibraryOptions};
pub use normalise::{normalise, LengthUnit, NormaliseOptions, Normalised, UpAxis};
pub use posture::{PostureSpace, RootStart};
pub use quirks::apply_quirks;
pub use resample::resample;
pub use retarget::{neutral_pose, retarget, retarget_with, Reference, RetargetOptions};
pub use retarget_map::{choose_stdlib_map, parse_map, stdlib_map, RetargetMap};
pub use rig::{rig, Rig};
