//! Motion capture: BVH import and export, normalisation and retargeting.
