//! Latency of `ekonte watch`: from saving a storyboard to its new glTF on
//! the disk (checked, lifted, synthesised from the motion library kept in
//! memory, packed), over 50 saves of each example.
//!
//! Run with `cargo bench --bench watch_latency`. It prints, per example, the
//! median and 95th percentile of the save-to-output time and of the compile
//! time the watcher reports. The floor is the debounce
//! ([`ekonte::watch::DEBOUNCE`], delivered on a tick of a quarter of it).

use std::fs;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

const SAVES: usize = 50;
const EXAMPLES: [&str; 5] = ["walk", "dialogue", "ballet", "walk-styles", "conductor"];

fn main() {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let work = Path::new(env!("CARGO_TARGET_TMPDIR")).join("watch-latency");
    let _ = fs::remove_dir_all(&work);
    copy_dir(&examples, &work);
    println!("save → output over {SAVES} saves (ms)");
    println!(
        "{:<12} {:>8} {:>8} {:>12} {:>12}",
        "example", "median", "p95", "compile med", "compile p95"
    );
    for name in EXAMPLES {
        let (mut latency, mut compile) = measure(&work, name);
        println!(
            "{name:<12} {:>8.1} {:>8.1} {:>12.1} {:>12.1}",
            percentile(&mut latency, 0.5),
            percentile(&mut latency, 0.95),
            percentile(&mut compile, 0.5),
            percentile(&mut compile, 0.95),
        );
    }
}

/// Saves `name.ekonte` with a new title `SAVES` times, each time waiting for
/// the title in the output: the save-to-output times and the compile times
/// the watcher printed, in milliseconds.
fn measure(dir: &Path, name: &str) -> (Vec<f64>, Vec<f64>) {
    let file = dir.join(format!("{name}.ekonte"));
    let out = dir.join(format!("{name}.glb"));
    let original = fs::read_to_string(&file).unwrap();
    let (mut child, log) = start(dir, name);
    wait_for(|| compiled(&log) == 1);
    let mut latency = Vec::with_capacity(SAVES);
    for i in 0..SAVES {
        let marker = format!("title \"save {i}\"");
        let text = retitle(&original, &marker);
        let needle = format!("\"save {i}\"");
        let start = Instant::now();
        fs::write(&file, text).unwrap();
        wait_for(|| fs::read(&out).is_ok_and(|b| String::from_utf8_lossy(&b).contains(&needle)));
        latency.push(start.elapsed().as_secs_f64() * 1e3);
        // Saves a person makes are apart; let the watcher settle.
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = child.kill();
    let _ = child.wait();
    fs::write(&file, original).unwrap();
    let compile = log
        .lock()
        .unwrap()
        .lines()
        .skip(1)
        .filter_map(|l| {
            l.strip_prefix("compiled in ")?
                .split(' ')
                .next()?
                .parse()
                .ok()
        })
        .collect();
    (latency, compile)
}

/// The storyboard with its `title` line replaced.
fn retitle(text: &str, title: &str) -> String {
    text.lines()
        .map(|l| if l.starts_with("title ") { title } else { l })
        .collect::<Vec<_>>()
        .join("\n")
}

fn start(dir: &Path, name: &str) -> (Child, Arc<Mutex<String>>) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ekonte"))
        .args(["watch", &format!("{name}.ekonte")])
        .args(["-o", &format!("{name}.glb")])
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("ekonte starts");
    let log = Arc::new(Mutex::new(String::new()));
    let sink = log.clone();
    let pipe = child.stderr.take().unwrap();
    std::thread::spawn(move || {
        for line in BufReader::new(pipe).lines().map_while(Result::ok) {
            let mut s = sink.lock().unwrap();
            s.push_str(&line);
            s.push('\n');
        }
    });
    (child, log)
}

fn compiled(log: &Mutex<String>) -> usize {
    log.lock().unwrap().matches("compiled in ").count()
}

/// Polls every millisecond, for at most 10 s.
fn wait_for(mut condition: impl FnMut() -> bool) {
    let start = Instant::now();
    while !condition() {
        assert!(start.elapsed() < Duration::from_secs(10), "timed out");
        std::thread::sleep(Duration::from_millis(1));
    }
}

fn percentile(values: &mut [f64], p: f64) -> f64 {
    values.sort_by(f64::total_cmp);
    let i = ((values.len() - 1) as f64 * p).round() as usize;
    values[i]
}

fn copy_dir(from: &Path, to: &Path) {
    fs::create_dir_all(to).unwrap();
    for entry in fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target: PathBuf = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            fs::copy(entry.path(), &target).unwrap();
        }
    }
}
