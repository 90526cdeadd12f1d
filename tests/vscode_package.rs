//! The VS Code extension (`editors/vscode/`) packaged with the official
//! tool, `vsce package` (`@vscode/vsce`, pinned in `.ci/run`), and the
//! `.vsix` read back: its manifest names the extension and every file the
//! extension needs is inside, with its runtime dependency
//! (`vscode-languageclient`). Nothing is published.
//!
//! The tool and the dependency are found through `EKONTE_VSCE_NODE_MODULES`
//! (the `node_modules` holding `@vscode/vsce`) and
//! `EKONTE_VSCODE_EXT_MODULES` (the extension's own `node_modules`, as
//! `npm install` makes it from `package.json`); `.ci/run` installs both
//! and sets `EKONTE_REQUIRE_VSCODE=1`, which makes their absence a
//! failure instead of a skip.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The folder an environment variable names, or `None` (a skip, or a
/// failure when CI requires the VS Code tools).
fn tool_dir(var: &str, inside: &str) -> Option<PathBuf> {
    let required = std::env::var("EKONTE_REQUIRE_VSCODE").is_ok_and(|v| v == "1");
    match std::env::var_os(var).map(PathBuf::from) {
        Some(dir) if dir.join(inside).exists() => Some(dir),
        found => {
            let why = match found {
                Some(dir) => format!("{var}={} has no {inside}", dir.display()),
                None => format!("{var} is not set"),
            };
            assert!(
                !required,
                "EKONTE_REQUIRE_VSCODE=1 but {why}; .ci/run installs it"
            );
            eprintln!("skipped: {why} (install as .ci/run does to run this test)");
            None
        }
    }
}

/// Copies the folder `from` into `to`, recursively.
fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap().flatten() {
        let path = entry.path();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&path, &target);
        } else {
            std::fs::copy(&path, &target).unwrap();
        }
    }
}

/// The entries of a zip file and the text of one of them, read with the
/// zip reader `vsce` itself uses (`yauzl`).
fn zip_entries(modules: &Path, vsix: &Path, text_of: &str) -> (Vec<String>, String) {
    let script = r#"
const yauzl = require(process.argv[1] + "/yauzl");
const [vsix, wanted] = process.argv.slice(2);
const names = []; let text = "";
yauzl.open(vsix, { lazyEntries: true }, (err, zip) => {
  if (err) throw err;
  zip.readEntry();
  zip.on("entry", (e) => {
    names.push(e.fileName);
    if (e.fileName !== wanted) return zip.readEntry();
    zip.openReadStream(e, (err, s) => {
      if (err) throw err;
      s.on("data", (d) => (text += d)); s.on("end", () => zip.readEntry());
    });
  });
  zip.on("end", () => console.log(JSON.stringify({ names, text })));
});
"#;
    let out = Command::new("node")
        .arg("-e")
        .arg(script)
        .arg(modules)
        .arg(vsix)
        .arg(text_of)
        .output()
        .expect("node runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let names = v["names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap().to_string())
        .collect();
    (names, v["text"].as_str().unwrap().to_string())
}

#[test]
fn the_extension_packages_with_vsce_and_holds_what_it_needs() {
    let Some(vsce) = tool_dir("EKONTE_VSCE_NODE_MODULES", "@vscode/vsce/vsce") else {
        return;
    };
    let Some(deps) = tool_dir("EKONTE_VSCODE_EXT_MODULES", "vscode-languageclient") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let ext = tmp.path().join("ext");
    copy_dir(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("editors/vscode"),
        &ext,
    );
    copy_dir(&deps, &ext.join("node_modules"));
    let vsix = tmp.path().join("ekonte.vsix");
    let out = Command::new("node")
        .arg(vsce.join("@vscode/vsce/vsce"))
        .args(["package", "--skip-license", "--out"])
        .arg(&vsix)
        .current_dir(&ext)
        .stdin(std::process::Stdio::null())
        .output()
        .expect("node runs");
    assert!(
        out.status.success(),
        "vsce package failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let (names, manifest) = zip_entries(&vsce, &vsix, "extension.vsixmanifest");
    for want in [
        "extension.vsixmanifest",
        "[Content_Types].xml",
        "extension/package.json",
        "extension/extension.js",
        "extension/language-configuration.json",
        "extension/syntaxes/ekonte.tmLanguage.json",
        "extension/node_modules/vscode-languageclient/package.json",
        "extension/node_modules/vscode-languageclient/node.js",
    ] {
        assert!(
            names.iter().any(|n| n == want),
            "{want} not in the .vsix: {names:?}"
        );
    }
    assert!(
        !names.iter().any(|n| n.starts_with("extension/test/")),
        "the grammar test is left out (.vscodeignore): {names:?}"
    );
    let package: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(ext.join("package.json")).unwrap()).unwrap();
    for (key, attr) in [
        ("name", "Id"),
        ("version", "Version"),
        ("publisher", "Publisher"),
    ] {
        let want = format!("{attr}=\"{}\"", package[key].as_str().unwrap());
        assert!(
            manifest.contains(&want),
            "{want} not in the manifest:\n{manifest}"
        );
    }
    assert!(
        manifest.contains("Microsoft.VisualStudio.Code"),
        "{manifest}"
    );
}
