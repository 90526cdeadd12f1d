//! The binary buffer of a glTF file and the buffer views and accessors that
//! point into it.
//!
//! Every view starts on a 4-byte boundary (the largest component here is 4
//! bytes), vertex attributes get their own view with an explicit
//! `byteStride`, and `min`/`max` are computed from the f32 values actually
//! stored, so the validator's bounds check compares equal numbers.

use gltf_json::accessor::{ComponentType, GenericComponentType, Type};
use gltf_json::buffer::{Stride, Target, View};
use gltf_json::validation::{Checked, USize64};
use gltf_json::{Accessor, Index, Root};

/// The bytes of the one buffer, growing as accessors are added.
#[derive(Debug, Default)]
pub struct Bin {
    /// The buffer's bytes so far.
    pub bytes: Vec<u8>,
}

/// What a view holds, which decides its `target` and `byteStride`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Usage {
    /// A vertex attribute (`ARRAY_BUFFER`, strided).
    Vertex,
    /// Triangle indices (`ELEMENT_ARRAY_BUFFER`, no stride).
    Index,
    /// Anything else: animation samples, inverse bind matrices.
    Other,
}

impl Bin {
    /// Adds an accessor of f32 elements with `type_.multiplicity()`
    /// components each, with `min`/`max` when `bounds` is set.
    pub fn f32s(
        &mut self,
        root: &mut Root,
        values: &[f32],
        type_: Type,
        usage: Usage,
        bounds: bool,
    ) -> Index<Accessor> {
        let width = type_.multiplicity();
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(root, &bytes, usage, 4 * width);
        let (min, max) = if bounds {
            let (lo, hi) = bounds_of(values, width);
            (Some(lo), Some(hi))
        } else {
            (None, None)
        };
        push_accessor(
            root,
            view,
            values.len() / width,
            ComponentType::F32,
            type_,
            min,
            max,
        )
    }

    /// Adds an accessor of u16 elements (joint indices or triangle indices).
    pub fn u16s(
        &mut self,
        root: &mut Root,
        values: &[u16],
        type_: Type,
        usage: Usage,
    ) -> Index<Accessor> {
        let width = type_.multiplicity();
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(root, &bytes, usage, 2 * width);
        push_accessor(
            root,
            view,
            values.len() / width,
            ComponentType::U16,
            type_,
            None,
            None,
        )
    }

    /// Adds an accessor of u32 triangle indices.
    pub fn u32_indices(&mut self, root: &mut Root, values: &[u32]) -> Index<Accessor> {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(root, &bytes, Usage::Index, 4);
        push_accessor(
            root,
            view,
            values.len(),
            ComponentType::U32,
            Type::Scalar,
            None,
            None,
        )
    }

    /// Appends `data` on a 4-byte boundary as a new buffer view.
    fn view(&mut self, root: &mut Root, data: &[u8], usage: Usage, element: usize) -> Index<View> {
        self.pad();
        let offset = self.bytes.len();
        self.bytes.extend_from_slice(data);
        let (target, stride) = match usage {
            // A vertex stride must be a multiple of 4 (u16 VEC4 is 8).
            Usage::Vertex => (Some(Target::ArrayBuffer), Some(Stride(element.max(4)))),
            Usage::Index => (Some(Target::ElementArrayBuffer), None),
            Usage::Other => (None, None),
        };
        root.push(View {
            buffer: Index::new(0),
            byte_length: USize64(data.len() as u64),
            byte_offset: Some(USize64(offset as u64)),
            byte_stride: stride,
            name: None,
            target: target.map(Checked::Valid),
            extensions: None,
            extras: None,
        })
    }

    /// Pads the buffer with zeros to a multiple of 4 bytes.
    pub fn pad(&mut self) {
        while !self.bytes.len().is_multiple_of(4) {
            self.bytes.push(0);
        }
    }
}

fn push_accessor(
    root: &mut Root,
    view: Index<View>,
    count: usize,
    component: ComponentType,
    type_: Type,
    min: Option<serde_json::Value>,
    max: Option<serde_json::Value>,
) -> Index<Accessor> {
    root.push(Accessor {
        buffer_view: Some(view),
        byte_offset: None,
        count: USize64(count as u64),
        component_type: Checked::Valid(GenericComponentType(component)),
        extensions: None,
        extras: None,
        type_: Checked::Valid(type_),
        min,
        max,
        name: None,
        normalized: false,
        sparse: None,
    })
}

/// Per-component minimum and maximum of interleaved `values`, as JSON arrays.
fn bounds_of(values: &[f32], width: usize) -> (serde_json::Value, serde_json::Value) {
    let mut lo = vec![f32::INFINITY; width];
    let mut hi = vec![f32::NEG_INFINITY; width];
    for chunk in values.chunks_exact(width) {
        for (i, &v) in chunk.iter().enumerate() {
            lo[i] = lo[i].min(v);
            hi[i] = hi[i].max(v);
        }
    }
    let json =
        |v: Vec<f32>| serde_json::Value::from(v.into_iter().map(f64::from).collect::<Vec<_>>());
    (json(lo), json(hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn views_are_aligned_and_bounds_are_the_stored_values() {
        let mut root = Root::default();
        let mut bin = Bin::default();
        bin.u16s(&mut root, &[1, 2, 3], Type::Scalar, Usage::Index);
        let a = bin.f32s(
            &mut root,
            &[0.1, 5.0, -0.3, 2.0],
            Type::Vec2,
            Usage::Vertex,
            true,
        );
        assert_eq!(root.buffer_views[1].byte_offset, Some(USize64(8)));
        assert_eq!(root.buffer_views[1].byte_stride, Some(Stride(8)));
        let acc = &root.accessors[a.value()];
        assert_eq!(acc.count, USize64(2));
        assert_eq!(acc.min, Some(serde_json::json!([f64::from(-0.3f32), 2.0])));
        assert_eq!(acc.max, Some(serde_json::json!([f64::from(0.1f32), 5.0])));
    }
}
