//! Emitters: the [`Animation`] and the [`Board`] it came from, written as
//! glTF 2.0 ([`gltf`]), BVH ([`bvh`]) and WebVTT ([`vtt`]).
//!
//! [`outputs`] computes every requested file in memory; the caller writes
//! them only when all succeeded, so a failed build writes nothing.

pub mod animation_pointer;
pub mod body;
pub mod body_shapes;
pub mod buffer;
pub mod bvh;
pub mod camera;
pub mod container;
pub mod extras;
pub mod gltf;
pub mod vtt;

use crate::animation::Animation;
use crate::board::Board;
use std::path::{Path, PathBuf};

/// Which files a build writes.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Request {
    /// The glTF output, `.glb` or `.gltf` (with a `.bin` beside it).
    pub gltf: Option<PathBuf>,
    /// The BVH output; with several characters each gets its name inserted
    /// before the extension (see [`bvh_path`]).
    pub bvh: Option<PathBuf>,
    /// The WebVTT output.
    pub vtt: Option<PathBuf>,
    /// How the glTF is written.
    pub gltf_options: gltf::GltfOptions,
}

/// One file to write.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputFile {
    /// Where it goes.
    pub path: PathBuf,
    /// Its contents.
    pub bytes: Vec<u8>,
}

/// The two glTF forms, chosen by the output's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GltfForm {
    /// One binary `.glb` file.
    Binary,
    /// A `.gltf` JSON file and a `.bin` buffer beside it.
    Text,
}

/// The glTF form `path`'s extension asks for (case-insensitive), if any.
pub fn gltf_form(path: &Path) -> Option<GltfForm> {
    let ext = path.extension()?.to_str()?.to_ascii_lowercase();
    match ext.as_str() {
        "glb" => Some(GltfForm::Binary),
        "gltf" => Some(GltfForm::Text),
        _ => None,
    }
}

/// The BVH file of `character`: `out` itself when it is the only one,
/// otherwise `out` with the name inserted before the extension
/// (`scene.bvh` → `scene.aki.bvh`).
pub fn bvh_path(out: &Path, character: &str, several: bool) -> PathBuf {
    if !several {
        return out.to_path_buf();
    }
    let stem = out
        .file_stem()
        .map_or(String::new(), |s| s.to_string_lossy().into_owned());
    let name = match out.extension() {
        Some(ext) => format!("{stem}.{character}.{}", ext.to_string_lossy()),
        None => format!("{stem}.{character}"),
    };
    out.with_file_name(name)
}

/// The paths of every file `request` asks for, as [`outputs`] will name
/// them, known before the animation is synthesised (so that an output that
/// would overwrite an input is refused before the work).
pub fn planned_paths(board: &Board, request: &Request) -> Vec<PathBuf> {
    let mut paths = Vec::new();
    if let Some(path) = &request.gltf {
        paths.push(path.clone());
        if gltf_form(path) == Some(GltfForm::Text) {
            paths.push(path.with_extension("bin"));
        }
    }
    if let Some(out) = &request.bvh {
        let several = board.cast.len() > 1;
        paths.extend(board.cast.iter().map(|c| bvh_path(out, &c.name, several)));
    }
    paths.extend(request.vtt.iter().cloned());
    paths
}

/// Every file `request` asks for, computed in memory.
///
/// Fails (with a message for the user) when the glTF output's extension is
/// neither `.glb` nor `.gltf`.
pub fn outputs(
    board: &Board,
    anim: &Animation,
    request: &Request,
) -> Result<Vec<OutputFile>, String> {
    let mut files = Vec::new();
    if let Some(path) = &request.gltf {
        let doc = gltf::document_with(board, anim, request.gltf_options);
        match gltf_form(path) {
            Some(GltfForm::Binary) => files.push(OutputFile {
                path: path.clone(),
                bytes: doc.to_glb(),
            }),
            Some(GltfForm::Text) => {
                let bin_path = path.with_extension("bin");
                let bin_name = bin_path
                    .file_name()
                    .map_or("scene.bin".into(), |n| n.to_string_lossy().into_owned());
                let (json, bin) = doc.to_gltf(&bin_name);
                files.push(OutputFile {
                    path: path.clone(),
                    bytes: json,
                });
                if !bin.is_empty() {
                    files.push(OutputFile {
                        path: bin_path,
                        bytes: bin,
                    });
                }
            }
            None => {
                return Err(format!(
                    "the glTF output `{}` must end in `.glb` or `.gltf`",
                    path.display()
                ))
            }
        }
    }
    if let Some(out) = &request.bvh {
        let several = anim.tracks.len() > 1;
        for track in &anim.tracks {
            let character = &board.cast[track.character];
            files.push(OutputFile {
                path: bvh_path(out, &character.name, several),
                bytes: bvh::bvh(character, track, anim.fps).into_bytes(),
            });
        }
    }
    if let Some(out) = &request.vtt {
        files.push(OutputFile {
            path: out.clone(),
            bytes: vtt::vtt(board).into_bytes(),
        });
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bvh_paths_get_the_character_name_when_there_are_several() {
        let p = Path::new("out/scene.bvh");
        assert_eq!(bvh_path(p, "aki", false), PathBuf::from("out/scene.bvh"));
        assert_eq!(bvh_path(p, "aki", true), PathBuf::from("out/scene.aki.bvh"));
        assert_eq!(
            bvh_path(Path::new("motion"), "ren", true),
            PathBuf::from("motion.ren")
        );
    }

    #[test]
    fn the_form_follows_the_extension() {
        assert_eq!(gltf_form(Path::new("a.GLB")), Some(GltfForm::Binary));
        assert_eq!(gltf_form(Path::new("a.gltf")), Some(GltfForm::Text));
        assert_eq!(gltf_form(Path::new("a.json")), None);
    }
}
