//! Channels of the `KHR_animation_pointer` extension: an animation channel
//! whose target is a JSON pointer into the document (here a camera's
//! `yfov`) instead of a node's transform. Core glTF cannot animate a
//! camera's projection, so a zoom inside a cut needs it; Blender 4.x reads
//! it, while readers without the extension (the `gltf` crate among them)
//! refuse a channel whose `path` is `pointer`, so ekonte writes these only
//! when asked (`ekonte build --animation-pointer`).
//!
//! `gltf-json` has no type for such a channel, so they are added to the
//! serialised JSON tree, after the core document is complete.

use gltf_json::{Accessor, Index};
use serde_json::{json, Value};

/// The name of the extension, as listed in `extensionsUsed`.
pub const EXTENSION: &str = "KHR_animation_pointer";

/// One animated property reached by a JSON pointer, with its linear sampler.
#[derive(Debug, Clone, PartialEq)]
pub struct PointerChannel {
    /// The JSON pointer of the animated value, e.g. `/cameras/0/perspective/yfov`.
    pub pointer: String,
    /// The key times (a scalar accessor with min and max).
    pub input: Index<Accessor>,
    /// The values at those times (a scalar accessor).
    pub output: Index<Accessor>,
}

/// Adds `channels` to the document's first animation (making one when
/// there is none) and lists the extension as used; a document without such
/// channels is returned unchanged.
pub fn add_channels(mut doc: Value, channels: &[PointerChannel]) -> Value {
    if channels.is_empty() {
        return doc;
    }
    let Some(root) = doc.as_object_mut() else {
        return doc;
    };
    let animations = root.entry("animations").or_insert_with(|| json!([]));
    if let Some(list) = animations.as_array_mut() {
        if list.is_empty() {
            list.push(json!({"name": "camera zoom", "channels": [], "samplers": []}));
        }
        let animation = &mut list[0];
        for channel in channels {
            let sampler = animation["samplers"].as_array().map_or(0, Vec::len);
            animation["samplers"]
                .as_array_mut()
                .expect("an animation has samplers")
                .push(json!({
                    "input": channel.input.value(),
                    "output": channel.output.value(),
                    "interpolation": "LINEAR",
                }));
            animation["channels"]
                .as_array_mut()
                .expect("an animation has channels")
                .push(json!({
                    "sampler": sampler,
                    "target": {
                        "path": "pointer",
                        "extensions": { EXTENSION: { "pointer": channel.pointer } },
                    },
                }));
        }
    }
    let used = root.entry("extensionsUsed").or_insert_with(|| json!([]));
    if let Some(list) = used.as_array_mut() {
        if !list.iter().any(|e| e == EXTENSION) {
            list.push(json!(EXTENSION));
        }
    }
    doc
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_channel_goes_into_the_first_animation_with_its_sampler() {
        let doc = json!({"animations": [{"channels": [{"sampler": 0, "target": {"node": 1, "path": "rotation"}}],
            "samplers": [{"input": 0, "output": 1}]}]});
        let out = add_channels(
            doc,
            &[PointerChannel {
                pointer: "/cameras/0/perspective/yfov".into(),
                input: Index::new(4),
                output: Index::new(7),
            }],
        );
        let animation = &out["animations"][0];
        assert_eq!(animation["channels"].as_array().unwrap().len(), 2);
        assert_eq!(animation["channels"][1]["sampler"], 1);
        assert_eq!(animation["channels"][1]["target"]["path"], "pointer");
        assert_eq!(
            animation["channels"][1]["target"]["extensions"][EXTENSION]["pointer"],
            "/cameras/0/perspective/yfov"
        );
        assert!(animation["channels"][1]["target"].get("node").is_none());
        assert_eq!(animation["samplers"][1]["output"], 7);
        assert_eq!(out["extensionsUsed"], json!([EXTENSION]));
    }

    #[test]
    fn without_channels_the_document_is_unchanged() {
        let doc = json!({"asset": {"version": "2.0"}});
        assert_eq!(add_channels(doc.clone(), &[]), doc);
    }
}
