//! The preview in a real browser: headless Chromium, driven by
//! `tests/preview_browser.mjs` through playwright-core.
//!
//! Needs `node`, Chromium (`/usr/bin/chromium` or `EKONTE_CHROMIUM`) and
//! playwright-core installed under `target/node` (or `EKONTE_NODE_PREFIX`),
//! as `.ci/run` does. Without them the test says so and passes, unless
//! `EKONTE_REQUIRE_BROWSER=1`, as in CI.

mod preview_common;

use preview_common::{project, storyboard, Served, BROKEN};
use std::path::{Path, PathBuf};
use std::process::Command;

/// What the test needs, or why it cannot run.
fn tools() -> Result<(PathBuf, PathBuf), String> {
    let chromium = std::env::var_os("EKONTE_CHROMIUM")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/bin/chromium"));
    if !chromium.is_file() {
        return Err(format!("no Chromium at {}", chromium.display()));
    }
    let node = Command::new("node").arg("--version").output();
    if !node.is_ok_and(|o| o.status.success()) {
        return Err("no node on PATH".into());
    }
    let prefix = std::env::var_os("EKONTE_NODE_PREFIX")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target/node"));
    if !prefix.join("node_modules/playwright-core").is_dir() {
        return Err(format!(
            "no playwright-core under {} (npm install --no-save --prefix target/node playwright-core)",
            prefix.display()
        ));
    }
    Ok((chromium, prefix))
}

#[test]
fn the_page_draws_plays_reloads_after_an_edit_and_shows_a_broken_one() {
    let (chromium, prefix) = match tools() {
        Ok(t) => t,
        Err(why) if std::env::var_os("EKONTE_REQUIRE_BROWSER").is_none_or(|v| v != "1") => {
            eprintln!("skipped: {why} (EKONTE_REQUIRE_BROWSER=1 makes this a failure)");
            return;
        }
        Err(why) => panic!("EKONTE_REQUIRE_BROWSER=1 but {why}"),
    };
    let dir = project("browser");
    std::fs::write(dir.join("good.txt"), storyboard("Edited")).unwrap();
    std::fs::write(dir.join("broken.txt"), BROKEN).unwrap();
    let profile = dir.join("chromium-profile");
    let served = Served::start(&dir);
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/preview_browser.mjs");
    let out = Command::new("node")
        .arg(&script)
        .arg(format!("http://{}/", served.addr))
        .arg(dir.join("scene.ekonte"))
        .arg(dir.join("good.txt"))
        .arg(dir.join("broken.txt"))
        .arg(&profile)
        .args(std::env::var_os("EKONTE_PREVIEW_SCREENSHOT"))
        .env("EKONTE_NODE_PREFIX", &prefix)
        .env("EKONTE_CHROMIUM", &chromium)
        .output()
        .expect("node runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "the browser test failed:\n{stdout}\n{stderr}\nwatch:\n{}",
        served.log()
    );
    assert!(stdout.contains("ok: drawn"), "{stdout}");
}
