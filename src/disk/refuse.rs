//! The outputs a compilation must not write, found before anything is
//! written: an output that is one of the compilation's inputs (the
//! storyboard, an include, a sketch, a clip), two outputs that are the same
//! file, and an output that exists but is not a regular file (a device, a
//! FIFO, a folder).

use super::read::describe;
use crate::diag::Diagnostic;
use std::path::{Path, PathBuf};

/// The code of an output that is also an input of the compilation.
pub const OUTPUT_IS_INPUT: &str = "E0901";
/// The code of two outputs that are the same file.
pub const OUTPUTS_COLLIDE: &str = "E0902";
/// The code of an output that exists and is not a regular file.
pub const OUTPUT_NOT_A_FILE: &str = "E0903";

/// A file as the system knows it: its path with the folder resolved, and
/// its device and inode when it exists (so hard links and symbolic links to
/// one file are seen to be the same).
#[derive(Debug, PartialEq)]
struct Identity {
    path: PathBuf,
    inode: Option<(u64, u64)>,
}

impl Identity {
    fn of(path: &Path) -> Identity {
        let folder = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let folder = std::fs::canonicalize(folder).unwrap_or_else(|_| folder.to_path_buf());
        let path = match path.file_name() {
            Some(name) => folder.join(name),
            None => path.to_path_buf(),
        };
        Identity {
            inode: inode(&path),
            path,
        }
    }

    fn same(&self, other: &Identity) -> bool {
        self.path == other.path || (self.inode.is_some() && self.inode == other.inode)
    }
}

#[cfg(unix)]
fn inode(path: &Path) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}

#[cfg(not(unix))]
fn inode(_: &Path) -> Option<(u64, u64)> {
    None
}

/// Checks `outputs` before any is written: each must be a regular file or
/// not exist yet, be none of `inputs` (folders among them are skipped), and
/// be a different file from every other output. The first problem found is
/// returned as an error diagnostic.
pub fn refuse_outputs(outputs: &[&Path], inputs: &[PathBuf]) -> Result<(), Diagnostic> {
    for out in outputs {
        if let Ok(m) = std::fs::metadata(out) {
            if !m.is_file() {
                return Err(Diagnostic::error(
                    OUTPUT_NOT_A_FILE,
                    format!(
                        "the output `{}` is {}, not a regular file",
                        out.display(),
                        describe(m.file_type())
                    ),
                )
                .with_help("outputs are written only to regular files; use `-o -` to write the main output to stdout"));
            }
        }
    }
    let inputs: Vec<(&PathBuf, Identity)> = inputs
        .iter()
        .filter(|p| !p.is_dir())
        .map(|p| (p, Identity::of(p)))
        .collect();
    let mut seen: Vec<(&Path, Identity)> = Vec::new();
    for out in outputs {
        let id = Identity::of(out);
        if let Some((input, _)) = inputs.iter().find(|(_, i)| i.same(&id)) {
            let message = if out.display().to_string() == input.display().to_string() {
                format!(
                    "the output `{}` is an input of this compilation",
                    out.display()
                )
            } else {
                format!(
                    "the output `{}` is `{}`, an input of this compilation",
                    out.display(),
                    input.display()
                )
            };
            return Err(Diagnostic::error(OUTPUT_IS_INPUT, message)
                .with_help("writing it would destroy a source; choose another output name"));
        }
        if let Some((first, _)) = seen.iter().find(|(_, i)| i.same(&id)) {
            let message = if first.display().to_string() == out.display().to_string() {
                format!("two outputs are both `{}`", out.display())
            } else {
                format!(
                    "two outputs are the same file: `{}` and `{}`",
                    first.display(),
                    out.display()
                )
            };
            return Err(Diagnostic::error(OUTPUTS_COLLIDE, message)
            .with_help("a `.gltf` writes its buffer to the `.bin` of the same name, and several characters' BVH go to `OUT.NAME.bvh`; give each output its own name"));
        }
        seen.push((out, id));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_other_outputs_and_folders_are_refused() {
        let input = vec![PathBuf::from("Cargo.toml")];
        let code = |outs: &[&str]| {
            let outs: Vec<&Path> = outs.iter().map(Path::new).collect();
            refuse_outputs(&outs, &input).err().map(|d| d.code)
        };
        assert_eq!(code(&["x.glb", "x.vtt"]), None);
        assert_eq!(code(&["./Cargo.toml"]), Some(OUTPUT_IS_INPUT));
        assert_eq!(code(&["src/../Cargo.toml"]), Some(OUTPUT_IS_INPUT));
        assert_eq!(code(&["x.glb", "./x.glb"]), Some(OUTPUTS_COLLIDE));
        assert_eq!(code(&["src"]), Some(OUTPUT_NOT_A_FILE));
    }
}
