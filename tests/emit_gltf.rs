//! glTF output of every example: read back with the `gltf` crate, the joint
//! world positions at sampled frames agree with `Track::world_positions`
//! within 0.1 mm, frame count and duration agree with the Board, and two
//! builds give the same bytes.

mod emit_common;

use emit_common::{board, build, edge_cases, examples, scratch, stem};
use gltf::animation::util::ReadOutputs;
use gltf::Gltf;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::path::Path;

/// A glTF file and its buffer, loaded.
struct Loaded {
    gltf: Gltf,
    buffer: Vec<u8>,
}

fn load(path: &Path) -> Loaded {
    let bytes = std::fs::read(path).unwrap();
    let gltf = Gltf::from_slice(&bytes).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let buffer = match gltf.buffers().next().map(|b| b.source()) {
        Some(gltf::buffer::Source::Bin) => gltf.blob.clone().expect("a BIN chunk"),
        Some(gltf::buffer::Source::Uri(uri)) => {
            assert!(!uri.contains('/'), "the buffer is a file beside the .gltf");
            std::fs::read(path.with_file_name(uri)).unwrap()
        }
        None => Vec::new(),
    };
    Loaded { gltf, buffer }
}

/// Per node: rest translation and rotation, and the animated samples.
struct Sampled {
    translation: Vector3<f64>,
    rotation: UnitQuaternion<f64>,
    /// Sampled translation per frame, when animated.
    moves: Option<Vec<Vector3<f64>>>,
    /// Sampled rotation per frame, when animated.
    turns: Option<Vec<UnitQuaternion<f64>>>,
}

fn sampled(l: &Loaded) -> (Vec<Sampled>, Vec<f32>) {
    let mut nodes: Vec<Sampled> = l
        .gltf
        .nodes()
        .map(|n| {
            let (t, r, s) = n.transform().decomposed();
            assert_eq!(s, [1.0; 3], "no scale");
            Sampled {
                translation: Vector3::from(t).cast(),
                rotation: UnitQuaternion::from_quaternion(Quaternion::new(r[3], r[0], r[1], r[2]))
                    .cast(),
                moves: None,
                turns: None,
            }
        })
        .collect();
    let anim = l.gltf.animations().next().expect("one animation");
    assert_eq!(l.gltf.animations().count(), 1);
    let mut times = Vec::new();
    for ch in anim.channels() {
        let reader = ch.reader(|_| Some(&l.buffer));
        let node = ch.target().node().index();
        let input: Vec<f32> = reader.read_inputs().unwrap().collect();
        if ch.target().node().camera().is_none() {
            if times.is_empty() {
                times = input.clone();
            }
            assert_eq!(input, times, "joint channels share one time line");
        }
        match reader.read_outputs().unwrap() {
            ReadOutputs::Translations(t) => {
                nodes[node].moves = Some(t.map(|v| Vector3::from(v).cast()).collect())
            }
            ReadOutputs::Rotations(r) => {
                nodes[node].turns = Some(
                    r.into_f32()
                        .map(|q| {
                            let n = (q.iter().map(|v| v * v).sum::<f32>()).sqrt();
                            assert!((n - 1.0).abs() < 1e-5, "unit quaternion");
                            UnitQuaternion::from_quaternion(
                                Quaternion::new(q[3], q[0], q[1], q[2]).cast(),
                            )
                        })
                        .collect(),
                )
            }
            other => panic!("unexpected channel {:?}", std::mem::discriminant(&other)),
        }
    }
    (nodes, times)
}

/// World positions of a skin's joints at frame `k` (the rest pose for
/// `None`), in the skin's joint order.
fn world(l: &Loaded, nodes: &[Sampled], skin: &gltf::Skin, k: Option<usize>) -> Vec<Vector3<f64>> {
    let mut parent = vec![None; nodes.len()];
    for n in l.gltf.nodes() {
        for c in n.children() {
            parent[c.index()] = Some(n.index());
        }
    }
    let global = |mut i: usize| {
        let mut p = Vector3::zeros();
        loop {
            let s = &nodes[i];
            let (t, r) = match k {
                None => (s.translation, s.rotation),
                Some(k) => (
                    s.moves.as_ref().map_or(s.translation, |m| m[k]),
                    s.turns.as_ref().map_or(s.rotation, |m| m[k]),
                ),
            };
            // p is in i's frame: move it to i's parent frame.
            p = t + r * p;
            match parent[i] {
                Some(q) => i = q,
                None => return p,
            }
        }
    };
    skin.joints().map(|j| global(j.index())).collect()
}

fn check_readback(file: &Path, out: &Path) {
    let board = board(file);
    let anim = ekonte::pipeline::animate(&board).unwrap();
    let l = load(out);
    let (nodes, times) = sampled(&l);
    assert_eq!(times.len() as u64, board.frames, "{}", out.display());
    let fps = f64::from(board.fps);
    assert!((f64::from(*times.last().unwrap()) - (board.frames - 1) as f64 / fps).abs() < 1e-4);
    assert!((board.frames as f64 / fps - board.duration).abs() < 0.5 / fps);
    let extras: serde_json::Value = serde_json::from_str(
        l.gltf
            .scenes()
            .next()
            .unwrap()
            .extras()
            .as_ref()
            .unwrap()
            .get(),
    )
    .unwrap();
    assert_eq!(extras["frames"], board.frames);
    assert_eq!(extras["duration"], board.duration);
    assert_eq!(
        extras["panels"].as_array().unwrap().len(),
        board.panels.len()
    );
    assert_eq!(l.gltf.skins().count(), board.cast.len());
    let frames = board.frames as usize;
    for (skin, track) in l.gltf.skins().zip(&anim.tracks) {
        let character = &board.cast[track.character];
        assert_eq!(skin.name(), Some(character.name.as_str()));
        let names: Vec<&str> = skin.joints().map(|j| j.name().unwrap()).collect();
        let want: Vec<&str> = character
            .skeleton
            .joints
            .iter()
            .map(|j| j.name.as_str())
            .collect();
        assert_eq!(names, want, "stdlib joint names");
        // The bind pose is the rest pose: each inverse bind matrix undoes its
        // joint's rest transform (a translation, as rest rotations are identity).
        let rest = world(&l, &nodes, &skin, None);
        let ibms: Vec<[[f32; 4]; 4]> = skin
            .reader(|_| Some(&l.buffer))
            .read_inverse_bind_matrices()
            .unwrap()
            .collect();
        assert_eq!(ibms.len(), rest.len());
        for (m, p) in ibms.iter().zip(&rest) {
            let m = nalgebra::Matrix4::from(*m).cast::<f64>();
            let t = nalgebra::Matrix4::new_translation(p);
            assert!((m * t - nalgebra::Matrix4::identity()).norm() < 1e-5);
        }
        for k in [0, 1, frames / 3, frames / 2, 2 * frames / 3, frames - 1] {
            let got = world(&l, &nodes, &skin, Some(k));
            let expected = track.world_positions(&character.skeleton, character.height, k);
            for (j, (g, e)) in got.iter().zip(&expected).enumerate() {
                let d = (g - Vector3::from(*e)).norm();
                assert!(
                    d < 1e-4,
                    "{} {} joint {} frame {k}: off by {d} m",
                    out.display(),
                    character.name,
                    names[j]
                );
            }
        }
    }
}

#[test]
fn every_example_reads_back_with_the_synthesised_joint_positions() {
    let dir = scratch("emit_gltf_readback");
    for file in examples()
        .into_iter()
        .chain(edge_cases().into_iter().take(1))
    {
        for ext in ["glb", "gltf"] {
            let out = dir.join(format!("{}.{ext}", stem(&file)));
            build(&file, &["-o", out.to_str().unwrap()]);
            check_readback(&file, &out);
        }
    }
}

#[test]
fn the_default_output_is_the_input_with_glb() {
    let dir = scratch("emit_gltf_default");
    let src = examples()[0].clone();
    let copy = dir.join("scene.ekonte");
    std::fs::copy(&src, &copy).unwrap();
    for entry in std::fs::read_dir(src.parent().unwrap()).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            // Includes and sketches the example may refer to.
            copy_dir(&p, &dir.join(p.file_name().unwrap()));
        }
    }
    build(&copy, &[]);
    let glb = std::fs::read(dir.join("scene.glb")).unwrap();
    assert_eq!(&glb[..4], b"glTF");
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let p = entry.unwrap().path();
        if p.is_file() {
            std::fs::copy(&p, to.join(p.file_name().unwrap())).unwrap();
        }
    }
}

#[test]
fn two_builds_are_byte_identical() {
    let dir = scratch("emit_gltf_determinism");
    for file in examples() {
        for name in ["a.glb", "a.gltf"] {
            let out = dir.join(name);
            let bin = out.with_extension("bin");
            build(
                &file,
                &[
                    "-o",
                    out.to_str().unwrap(),
                    "--bvh",
                    dir.join("a.bvh").to_str().unwrap(),
                ],
            );
            let first = (std::fs::read(&out).unwrap(), std::fs::read(&bin).ok());
            std::fs::remove_file(&out).unwrap();
            build(
                &file,
                &[
                    "-o",
                    out.to_str().unwrap(),
                    "--bvh",
                    dir.join("a.bvh").to_str().unwrap(),
                ],
            );
            let second = (std::fs::read(&out).unwrap(), std::fs::read(&bin).ok());
            assert!(
                first == second,
                "{} {name} differs between builds",
                file.display()
            );
        }
    }
}

#[test]
fn a_storyboard_without_panels_has_bodies_but_no_animation() {
    let file = &edge_cases()[1];
    let dir = scratch("emit_gltf_no_panels");
    let out = dir.join("n.glb");
    build(file, &["-o", out.to_str().unwrap()]);
    let l = load(&out);
    assert_eq!(l.gltf.animations().count(), 0);
    assert_eq!(l.gltf.cameras().count(), 0);
    assert_eq!(l.gltf.skins().count(), 1);
}

#[test]
fn the_camera_follows_its_subjects_and_cuts_at_every_panel_start() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/dialogue.ekonte");
    let board = board(&file);
    let anim = ekonte::pipeline::animate(&board).unwrap();
    assert_eq!(anim.camera.len(), anim.frames, "a camera at every frame");
    let doc = ekonte::emit::gltf::document(&board, &anim);
    let dir = scratch("emit_gltf_camera");
    let out = dir.join("d.glb");
    std::fs::write(&out, doc.to_glb()).unwrap();
    let l = load(&out);
    let cam = l.gltf.nodes().find(|n| n.camera().is_some()).unwrap();
    let gltf_anim = l.gltf.animations().next().unwrap();
    let channels: Vec<_> = gltf_anim
        .channels()
        .filter(|c| c.target().node().index() == cam.index())
        .collect();
    assert_eq!(channels.len(), 2);
    let fps = f64::from(anim.fps);
    // Every panel starts with a key on the camera node that shows it (one
    // node per run of cuts through one lens).
    let all: Vec<f32> = gltf_anim
        .channels()
        .filter(|c| c.target().node().camera().is_some())
        .flat_map(|c| {
            c.reader(|_| Some(&l.buffer))
                .read_inputs()
                .unwrap()
                .collect::<Vec<f32>>()
        })
        .collect();
    for p in &board.panels {
        assert!(all.contains(&((p.start_frame as f64 / fps) as f32)));
    }
    for ch in channels {
        assert_eq!(
            ch.sampler().interpolation(),
            gltf::animation::Interpolation::Linear
        );
        let times: Vec<f32> = ch
            .reader(|_| Some(&l.buffer))
            .read_inputs()
            .unwrap()
            .collect();
        assert!(times.windows(2).all(|w| w[0] < w[1]));
        if let Some(ReadOutputs::Translations(t)) = ch.reader(|_| Some(&l.buffer)).read_outputs() {
            let t: Vec<[f32; 3]> = t.collect();
            for (i, time) in times.iter().enumerate() {
                let k = (f64::from(*time) * fps).round() as usize;
                if (f64::from(*time) * fps - k as f64).abs() > 1e-3 {
                    // The outgoing shot held just before a cut.
                    assert_eq!(t[i], t[i - 1]);
                    continue;
                }
                assert_eq!(t[i], anim.camera[k].eye.map(|v| v as f32));
            }
            // The camera moves inside a panel where Ren walks in.
            assert_ne!(t[0], t[10]);
        }
    }
}
