//! Stub.
use crate::eval::inbetween::NamedClip;
use crate::mocap::Clip;
use crate::diag::Diagnostics;
/// Stub.
pub struct ClipInbetweener;
impl ClipInbetweener {
    /// Stub.
    pub fn train(_c: &[NamedClip]) -> Result<Self, Diagnostics> { Ok(ClipInbetweener) }
    /// Stub.
    pub fn fill(&self, c: &Clip, k: &[usize]) -> Clip { crate::synth::baseline::inbetween(c, k, crate::synth::baseline::Baseline::Interp) }
}
