//! glTF 2.0 output: per character a joint hierarchy, a skin and a boxy body
//! skinned to it; the panel cameras as one camera node cut at panel starts;
//! one animation holding every joint's rotation, every root's translation
//! and the camera cuts; the storyboard's text in the scene's `extras`.
//!
//! Layout chosen for the validator and the usual importers: joint nodes carry
//! translation and rotation (never `matrix`), the skinned mesh node sits at
//! the scene root without a transform of its own, the bind pose is the rest
//! (T-)pose so each inverse bind matrix is a pure translation, and each
//! character's joint nodes hang under an untransformed node named after the
//! character.
//!
//! The framed camera track (`Animation::camera`) is written as one camera
//! node keyed at every frame (linear, jumping at the cuts). Core glTF
//! cannot animate a camera's projection, so where the projection changes
//! between cuts there is one camera node per cut, each saying in its
//! `extras` when it is the one to look through (`active`, seconds); a zoom
//! inside a cut is listed there too (`yfov`), and with
//! [`GltfOptions::animation_pointer`] also animated by the
//! `KHR_animation_pointer` extension. Every cut's eye, target and
//! projection at its start are in the node's `extras` (`cuts`).

use super::animation_pointer::{self, PointerChannel};
use super::body::body;
use super::buffer::{Bin, Usage};
use super::camera;
use super::extras;
use crate::animation::{Animation, Track};
use crate::board::{Board, Character};
use gltf_json::accessor::Type;
use gltf_json::animation::{Channel, Interpolation, Property, Sampler, Target};
use gltf_json::material::{PbrBaseColorFactor, PbrMetallicRoughness, StrengthFactor};
use gltf_json::mesh::{Mode, Primitive, Semantic};
use gltf_json::scene::UnitQuaternion as NodeRotation;
use gltf_json::validation::{Checked, USize64};
use gltf_json::{Accessor, Index, Material, Mesh, Node, Root, Scene, Skin};
use std::collections::BTreeMap;

/// A glTF document before it is packed: the JSON tree and its one buffer.
#[derive(Debug)]
pub struct Document {
    /// The JSON tree; its buffer has no `uri` yet.
    pub root: Root,
    /// The buffer's bytes (length a multiple of 4).
    pub bin: Vec<u8>,
    /// Channels of `KHR_animation_pointer`, added to the JSON when it is
    /// written (empty unless [`GltfOptions::animation_pointer`]).
    pub pointers: Vec<PointerChannel>,
}

/// Choices in how the glTF is written.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct GltfOptions {
    /// Animate a zoom inside a cut (the camera's `yfov`) with the
    /// `KHR_animation_pointer` extension. Off by default: readers without
    /// the extension (the `gltf` crate, for one) refuse such a file.
    pub animation_pointer: bool,
}

/// Colours of the characters' bodies, in cast order (repeating).
const PALETTE: [[f32; 4]; 4] = [
    [0.80, 0.36, 0.30, 1.0],
    [0.27, 0.48, 0.78, 1.0],
    [0.36, 0.68, 0.40, 1.0],
    [0.85, 0.70, 0.30, 1.0],
];

/// The glTF document of `board` animated by `anim`, core glTF only.
pub fn document(board: &Board, anim: &Animation) -> Document {
    document_with(board, anim, GltfOptions::default())
}

/// The glTF document of `board` animated by `anim`, written as `options` say.
pub fn document_with(board: &Board, anim: &Animation, options: GltfOptions) -> Document {
    let mut root = Root {
        asset: gltf_json::Asset {
            copyright: None,
            extensions: None,
            extras: None,
            generator: Some(format!("ekonte {}", env!("CARGO_PKG_VERSION"))),
            min_version: None,
            version: "2.0".into(),
        },
        ..Root::default()
    };
    let mut bin = Bin::default();
    let mut scene_nodes = Vec::new();
    let mut animation = AnimationParts::default();
    if anim.frames > 0 {
        let times: Vec<f32> = (0..anim.frames)
            .map(|k| (k as f64 / anim.fps as f64) as f32)
            .collect();
        animation.times = Some(bin.f32s(&mut root, &times, Type::Scalar, Usage::Other, true));
    }
    for track in &anim.tracks {
        let character = &board.cast[track.character];
        let (armature, body) = add_character(&mut root, &mut bin, character, track.character);
        if let Some(times) = animation.times {
            animate_character(&mut root, &mut bin, &mut animation, times, track, armature);
        }
        scene_nodes.push(armature);
        scene_nodes.push(body);
    }
    let mut pointers = Vec::new();
    let zoom_pointers = options.animation_pointer.then_some(&mut pointers);
    scene_nodes.extend(add_cameras(
        &mut root,
        &mut bin,
        &mut animation,
        zoom_pointers,
        board,
        anim,
    ));
    if !animation.channels.is_empty() {
        root.push(gltf_json::Animation {
            extensions: None,
            extras: None,
            channels: animation.channels,
            name: Some(board.title.clone().unwrap_or_else(|| "storyboard".into())),
            samplers: animation.samplers,
        });
    }
    let scene = root.push(Scene {
        extensions: None,
        extras: extras::raw(&extras::storyboard(board)),
        name: board.title.clone(),
        nodes: scene_nodes,
    });
    root.scene = Some(scene);
    bin.pad();
    if !bin.bytes.is_empty() {
        root.push(gltf_json::Buffer {
            byte_length: USize64(bin.bytes.len() as u64),
            name: None,
            uri: None,
            extensions: None,
            extras: None,
        });
    }
    Document {
        root,
        bin: bin.bytes,
        pointers,
    }
}

impl Document {
    /// The document as one `.glb` file.
    pub fn to_glb(&self) -> Vec<u8> {
        let json = self.json(&self.root, false);
        super::container::glb(&json, &self.bin)
    }

    /// The document as a `.gltf` JSON text whose buffer is the file
    /// `bin_name` beside it, and that buffer's bytes.
    pub fn to_gltf(&self, bin_name: &str) -> (Vec<u8>, Vec<u8>) {
        let mut root = self.root.clone();
        if let Some(buffer) = root.buffers.first_mut() {
            buffer.uri = Some(uri_escape(bin_name));
        }
        let mut json = self.json(&root, true);
        json.push(b'\n');
        (json, self.bin.clone())
    }

    /// The JSON text of `root` with the pointer channels added.
    fn json(&self, root: &Root, pretty: bool) -> Vec<u8> {
        if self.pointers.is_empty() {
            return if pretty {
                root.to_vec_pretty()
            } else {
                root.to_vec()
            }
            .unwrap_or_default();
        }
        let tree = serde_json::to_value(root).unwrap_or_default();
        let tree = animation_pointer::add_channels(tree, &self.pointers);
        if pretty {
            serde_json::to_vec_pretty(&tree)
        } else {
            serde_json::to_vec(&tree)
        }
        .unwrap_or_default()
    }
}

#[derive(Default)]
struct AnimationParts {
    times: Option<Index<Accessor>>,
    channels: Vec<Channel>,
    samplers: Vec<Sampler>,
}

impl AnimationParts {
    fn add(
        &mut self,
        node: Index<Node>,
        path: Property,
        input: Index<Accessor>,
        output: Index<Accessor>,
        interpolation: Interpolation,
    ) {
        let sampler = Index::new(self.samplers.len() as u32);
        self.samplers.push(Sampler {
            extensions: None,
            extras: None,
            input,
            interpolation: Checked::Valid(interpolation),
            output,
        });
        self.channels.push(Channel {
            sampler,
            target: Target {
                extensions: None,
                extras: None,
                node,
                path: Checked::Valid(path),
            },
            extensions: None,
            extras: None,
        });
    }
}

/// Adds a character's joint nodes (first joint at `armature + 1`), armature
/// node, skin, material, mesh and mesh node; returns the armature and mesh
/// node indices.
fn add_character(
    root: &mut Root,
    bin: &mut Bin,
    character: &Character,
    index: usize,
) -> (Index<Node>, Index<Node>) {
    let skeleton = &character.skeleton;
    let h = character.height;
    let armature = Index::<Node>::new(root.nodes.len() as u32);
    let first = armature.value() as u32 + 1;
    root.push(Node {
        name: Some(character.name.clone()),
        children: Some(
            skeleton
                .joints
                .iter()
                .enumerate()
                .filter(|(_, j)| j.parent.is_none())
                .map(|(i, _)| Index::new(first + i as u32))
                .collect(),
        ),
        ..Node::default()
    });
    for (i, joint) in skeleton.joints.iter().enumerate() {
        let children: Vec<Index<Node>> = skeleton
            .children(i)
            .map(|c| Index::new(first + c as u32))
            .collect();
        root.push(Node {
            name: Some(joint.name.clone()),
            translation: Some(joint.offset.map(|o| (o * h) as f32)),
            children: (!children.is_empty()).then_some(children),
            ..Node::default()
        });
    }
    let rest = skeleton.rest_positions(h);
    let inverse_bind: Vec<f32> = rest
        .iter()
        .flat_map(|p| {
            let t = p.map(|v| -v as f32);
            [
                1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, t[0], t[1], t[2], 1.0,
            ]
        })
        .collect();
    let ibm = bin.f32s(root, &inverse_bind, Type::Mat4, Usage::Other, false);
    let root_joint = skeleton.joints.iter().position(|j| j.parent.is_none());
    let skin = root.push(Skin {
        extensions: None,
        extras: None,
        inverse_bind_matrices: Some(ibm),
        joints: (0..skeleton.joints.len())
            .map(|i| Index::new(first + i as u32))
            .collect(),
        name: Some(character.name.clone()),
        skeleton: root_joint.map(|r| Index::new(first + r as u32)),
    });
    let material = root.push(Material {
        name: Some(character.name.clone()),
        pbr_metallic_roughness: PbrMetallicRoughness {
            // The colours are the body's vertex colours (COLOR_0).
            base_color_factor: PbrBaseColorFactor([1.0; 4]),
            metallic_factor: StrengthFactor(0.0),
            roughness_factor: StrengthFactor(0.8),
            ..PbrMetallicRoughness::default()
        },
        ..Material::default()
    });
    let [r, g, b, _] = PALETTE[index % PALETTE.len()];
    let mesh = add_body_mesh(root, bin, character, material, [r, g, b]);
    let body_node = root.push(Node {
        name: Some(format!("{} body", character.name)),
        mesh: Some(mesh),
        skin: Some(skin),
        ..Node::default()
    });
    (armature, body_node)
}

fn add_body_mesh(
    root: &mut Root,
    bin: &mut Bin,
    character: &Character,
    material: Index<Material>,
    cloth: [f32; 3],
) -> Index<Mesh> {
    let b = body(&character.skeleton, character.height, cloth);
    let flat = |v: &[[f32; 3]]| v.iter().flatten().copied().collect::<Vec<f32>>();
    let positions = bin.f32s(root, &flat(&b.positions), Type::Vec3, Usage::Vertex, true);
    let normals = bin.f32s(root, &flat(&b.normals), Type::Vec3, Usage::Vertex, false);
    let colors = bin.f32s(root, &flat(&b.colors), Type::Vec3, Usage::Vertex, false);
    let joints: Vec<u16> = b.joints.iter().flat_map(|&j| [j, 0, 0, 0]).collect();
    let joints = bin.u16s(root, &joints, Type::Vec4, Usage::Vertex);
    let weights: Vec<f32> = b.joints.iter().flat_map(|_| [1.0, 0.0, 0.0, 0.0]).collect();
    let weights = bin.f32s(root, &weights, Type::Vec4, Usage::Vertex, false);
    let indices = if b.positions.len() <= usize::from(u16::MAX) {
        let small: Vec<u16> = b.indices.iter().map(|&i| i as u16).collect();
        bin.u16s(root, &small, Type::Scalar, Usage::Index)
    } else {
        bin.u32_indices(root, &b.indices)
    };
    let mut attributes = BTreeMap::new();
    attributes.insert(Checked::Valid(Semantic::Positions), positions);
    attributes.insert(Checked::Valid(Semantic::Normals), normals);
    attributes.insert(Checked::Valid(Semantic::Colors(0)), colors);
    attributes.insert(Checked::Valid(Semantic::Joints(0)), joints);
    attributes.insert(Checked::Valid(Semantic::Weights(0)), weights);
    root.push(Mesh {
        extensions: None,
        extras: None,
        name: Some(format!("{} body", character.name)),
        primitives: vec![Primitive {
            attributes,
            extensions: None,
            extras: None,
            indices: Some(indices),
            material: Some(material),
            mode: Checked::Valid(Mode::Triangles),
            targets: None,
        }],
        weights: None,
    })
}

/// Adds a rotation channel per joint and a translation channel per root.
fn animate_character(
    root: &mut Root,
    bin: &mut Bin,
    animation: &mut AnimationParts,
    times: Index<Accessor>,
    track: &Track,
    armature: Index<Node>,
) {
    let frames = track.root.len();
    let first = armature.value() as u32 + 1;
    let translations: Vec<f32> = track
        .root
        .iter()
        .flat_map(|p| p.map(|v| v as f32))
        .collect();
    for j in 0..track.joints {
        let node = Index::new(first + j as u32);
        let mut values = Vec::with_capacity(frames * 4);
        let mut previous = [0.0, 0.0, 0.0, 1.0];
        for k in 0..frames {
            let q = unit_f32(track.rotation(k, j), previous);
            values.extend_from_slice(&q);
            previous = q;
        }
        let output = bin.f32s(root, &values, Type::Vec4, Usage::Other, false);
        animation.add(
            node,
            Property::Rotation,
            times,
            output,
            Interpolation::Linear,
        );
        if j == 0 {
            let output = bin.f32s(root, &translations, Type::Vec3, Usage::Other, false);
            animation.add(
                node,
                Property::Translation,
                times,
                output,
                Interpolation::Linear,
            );
        }
    }
}

/// A unit quaternion in f32 on the same hemisphere as `previous`, so that
/// interpolating between samples takes the short way.
fn unit_f32(q: [f64; 4], previous: [f32; 4]) -> [f32; 4] {
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    let q = if n > 0.0 && n.is_finite() {
        q.map(|v| v / n)
    } else {
        [0.0, 0.0, 0.0, 1.0]
    };
    let dot: f64 = q.iter().zip(previous).map(|(a, b)| a * f64::from(b)).sum();
    let s = if dot < 0.0 { -1.0 } else { 1.0 };
    q.map(|v| (s * v) as f32)
}

/// Adds the camera nodes of the framed camera track (see
/// [`camera::keyed`]), or without one the panels' fixed cameras; with
/// `zoom_pointers`, a zoom inside a cut also becomes a pointer channel there.
fn add_cameras(
    root: &mut Root,
    bin: &mut Bin,
    animation: &mut AnimationParts,
    mut zoom_pointers: Option<&mut Vec<PointerChannel>>,
    board: &Board,
    anim: &Animation,
) -> Vec<Index<Node>> {
    let keyed = camera::keyed(&anim.camera, anim.fps);
    if keyed.is_empty() {
        return add_camera(root, bin, animation, board)
            .into_iter()
            .collect();
    }
    let several = keyed.len() > 1;
    let mut nodes = Vec::with_capacity(keyed.len());
    for keys in &keyed {
        let first = keys.panels[0];
        let name = match (several, &board.panels[first].name) {
            (false, _) => "storyboard camera".to_string(),
            (true, Some(n)) => format!("camera {n}"),
            (true, None) => format!("camera panel {}", first + 1),
        };
        let cam = root.push(camera::projection(&keys.projection, Some(name.clone())));
        let cuts: Vec<serde_json::Value> = keys
            .panels
            .iter()
            .map(|&i| {
                let p = &board.panels[i];
                serde_json::json!({"panel": i, "name": p.name, "start": p.start,
                    "camera": extras::camera(&p.camera)})
            })
            .collect();
        let zooms = keys.fov.windows(2).any(|w| w[0] != w[1]);
        let mut extra = serde_json::json!({ "cuts": cuts, "active": keys.span });
        if zooms {
            extra["yfov"] = serde_json::json!({ "times": keys.times, "values": keys.fov });
        }
        let r0 = keys.rotations[0];
        let node = root.push(Node {
            name: Some(if several { name } else { "camera".into() }),
            camera: Some(cam),
            translation: Some(keys.translations[0]),
            rotation: Some(NodeRotation(r0)),
            extras: extras::raw(&extra),
            ..Node::default()
        });
        if keys.times.len() > 1 {
            let input = bin.f32s(root, &keys.times, Type::Scalar, Usage::Other, true);
            if let (true, Some(pointers)) = (zooms, zoom_pointers.as_deref_mut()) {
                let fov = bin.f32s(root, &keys.fov, Type::Scalar, Usage::Other, false);
                pointers.push(PointerChannel {
                    pointer: format!("/cameras/{}/perspective/yfov", cam.value()),
                    input,
                    output: fov,
                });
            }
            let flat_t: Vec<f32> = keys.translations.iter().flatten().copied().collect();
            let flat_r: Vec<f32> = keys.rotations.iter().flatten().copied().collect();
            let t = bin.f32s(root, &flat_t, Type::Vec3, Usage::Other, false);
            let r = bin.f32s(root, &flat_r, Type::Vec4, Usage::Other, false);
            animation.add(node, Property::Translation, input, t, Interpolation::Linear);
            animation.add(node, Property::Rotation, input, r, Interpolation::Linear);
        }
        nodes.push(node);
    }
    nodes
}

/// Adds the camera object and node, cut at every panel start (STEP).
fn add_camera(
    root: &mut Root,
    bin: &mut Bin,
    animation: &mut AnimationParts,
    board: &Board,
) -> Option<Index<Node>> {
    let cuts = camera::cuts(board);
    let first = &board.panels.get(cuts.first()?.panel)?.camera;
    let cam = root.push(camera::projection(
        &first.projection,
        Some("storyboard camera".into()),
    ));
    let mut positions = Vec::with_capacity(cuts.len() * 3);
    let mut rotations = Vec::with_capacity(cuts.len() * 4);
    let mut previous = [0.0, 0.0, 0.0, 1.0];
    for cut in &cuts {
        let c = &board.panels[cut.panel].camera;
        positions.extend(c.eye.map(|v| v as f32));
        let q = camera::look_at(c).into_inner().coords;
        let q = unit_f32([q.x, q.y, q.z, q.w], previous);
        rotations.extend_from_slice(&q);
        previous = q;
    }
    let panel_cameras: Vec<serde_json::Value> = cuts
        .iter()
        .map(|cut| {
            let p = &board.panels[cut.panel];
            serde_json::json!({"panel": cut.panel, "name": p.name, "start": p.start,
                "camera": extras::camera(&p.camera)})
        })
        .collect();
    let node = root.push(Node {
        name: Some("camera".into()),
        camera: Some(cam),
        translation: Some([positions[0], positions[1], positions[2]]),
        rotation: Some(NodeRotation([
            rotations[0],
            rotations[1],
            rotations[2],
            rotations[3],
        ])),
        extras: extras::raw(&serde_json::json!({ "cuts": panel_cameras })),
        ..Node::default()
    });
    let times: Vec<f32> = cuts.iter().map(|c| c.time).collect();
    let input = bin.f32s(root, &times, Type::Scalar, Usage::Other, true);
    let t = bin.f32s(root, &positions, Type::Vec3, Usage::Other, false);
    let r = bin.f32s(root, &rotations, Type::Vec4, Usage::Other, false);
    animation.add(node, Property::Translation, input, t, Interpolation::Step);
    animation.add(node, Property::Rotation, input, r, Interpolation::Step);
    Some(node)
}

/// A file name as a relative URI: unreserved characters kept, the rest
/// percent-encoded.
fn uri_escape(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    for b in name.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uris_escape_spaces_and_non_ascii() {
        assert_eq!(uri_escape("a b.bin"), "a%20b.bin");
        assert_eq!(uri_escape("絵.bin"), "%E7%B5%B5.bin");
    }

    #[test]
    fn quaternions_stay_on_one_hemisphere() {
        let q = unit_f32([0.0, 0.0, 0.0, -2.0], [0.0, 0.0, 0.0, 1.0]);
        assert_eq!(q, [0.0, 0.0, 0.0, 1.0]);
    }
}
