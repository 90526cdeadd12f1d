//! `ekonte ica` end to end: output, sources file and exit codes.

use ndarray::{array, Array2};
use ndarray_npy::{ReadNpyExt, WriteNpyExt};
use std::path::PathBuf;
use std::process::Command;

fn ekonte() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ekonte"))
}

fn temp_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ekonte-ica-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn fits_prints_json_and_writes_sources() {
    let dir = temp_dir();
    let input = dir.join("in.npy");
    let data = Array2::from_shape_fn((400, 5), |(t, j)| {
        ((t * (j + 3)) as f64 * 0.37).sin() + (t % (j + 2)) as f64 * 0.1
    });
    data.write_npy(std::fs::File::create(&input).unwrap())
        .unwrap();
    let out = dir.join("sources.npy");
    let run = ekonte()
        .args([
            "ica",
            "--npy",
            input.to_str().unwrap(),
            "--components",
            "3",
            "--json",
            "--sources-npy",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let summary: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(summary["frames"], 400);
    assert_eq!(summary["params"], 5);
    assert_eq!(summary["components"], 3);
    assert!(summary["iterations"].as_u64().unwrap() >= 1);
    assert!(summary["seconds_fit"].as_f64().unwrap() >= 0.0);
    let sources = Array2::<f64>::read_npy(std::fs::File::open(&out).unwrap()).unwrap();
    assert_eq!(sources.dim(), (400, 3));
}

#[test]
fn exit_codes_tell_bad_data_from_usage_and_io() {
    let dir = temp_dir();
    let code = |args: &[&str]| {
        ekonte()
            .arg("ica")
            .args(args)
            .output()
            .unwrap()
            .status
            .code()
    };
    let missing = dir.join("missing.npy");
    assert_eq!(code(&["--npy", missing.to_str().unwrap()]), Some(2));
    let nan = dir.join("nan.npy");
    array![[1.0, f64::NAN], [2.0, 3.0]]
        .write_npy(std::fs::File::create(&nan).unwrap())
        .unwrap();
    let run = ekonte()
        .args(["ica", "--npy", nan.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&run.stderr).contains("E0603"));
    let junk = dir.join("junk.npy");
    std::fs::write(&junk, b"junk").unwrap();
    assert_eq!(code(&["--npy", junk.to_str().unwrap()]), Some(1));
    assert_eq!(
        code(&["--npy", nan.to_str().unwrap(), "--variance", "1.5"]),
        Some(2)
    );
    assert_eq!(
        code(&[
            "--npy",
            nan.to_str().unwrap(),
            "--variance",
            "0.5",
            "--components",
            "2"
        ]),
        Some(2)
    );
}
