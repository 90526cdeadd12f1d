//! Shared by the preview tests: a project in a temporary folder and a running
//! `ekonte watch --serve` on a free loopback port.
#![allow(dead_code)] // each test uses a part

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How long any one condition may take on a loaded machine; polled.
pub const PATIENCE: Duration = Duration::from_secs(20);

/// A storyboard titled `title`, with one line of dialogue.
pub fn storyboard(title: &str) -> String {
    format!(
        "title \"{title}\"\nfps 30\ncast {{\n  aki: humanoid(height: 1.62m)\n}}\n\n\
         panel \"One\" 1s {{\n  camera full three-quarter\n  aki at (0m, 0m) facing right\n  \
         say aki \"Hello <there> & welcome\"\n}}\n\n\
         panel \"Two\" 1s {{\n  aki walks to (1m, 0m)\n}}\n"
    )
}

/// A storyboard with an error (an unknown character).
pub const BROKEN: &str = "title \"Broken\"\ncast {\n  aki: humanoid(height: 1.62m)\n}\n\
                          panel 1s {\n  nobody waves\n}\n";

/// A fresh folder named after the test holding `scene.ekonte`.
pub fn project(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("preview-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("scene.ekonte"), storyboard("v0")).unwrap();
    dir
}

/// A running `ekonte watch scene.ekonte --serve 127.0.0.1:0`.
pub struct Served {
    child: Child,
    stderr: Arc<Mutex<String>>,
    /// Where the preview listens.
    pub addr: SocketAddr,
}

impl Served {
    /// Starts the watcher in `dir` and waits for its first compilation.
    pub fn start(dir: &Path) -> Served {
        Served::start_on(dir, "127.0.0.1:0")
    }

    /// Starts the watcher in `dir` serving on `addr`, and waits for its
    /// first compilation.
    pub fn start_on(dir: &Path, addr: &str) -> Served {
        let mut child = Command::new(env!("CARGO_BIN_EXE_ekonte"))
            .args(["watch", "scene.ekonte", "-o", "out.glb", "--serve", addr])
            .current_dir(dir)
            .env("NO_COLOR", "1")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("ekonte runs");
        let stderr = Arc::new(Mutex::new(String::new()));
        let pipe = child.stderr.take().unwrap();
        let sink = Arc::clone(&stderr);
        std::thread::spawn(move || {
            for line in BufReader::new(pipe).lines().map_while(Result::ok) {
                let mut s = sink.lock().unwrap();
                s.push_str(&line);
                s.push('\n');
            }
        });
        let mut served = Served {
            child,
            stderr,
            addr: "127.0.0.1:1".parse().unwrap(),
        };
        served.wait_for("compiled in");
        let log = served.log();
        let at = log
            .find("preview at http://")
            .expect("the address is printed")
            + 18;
        let addr = log[at..].split('/').next().unwrap();
        served.addr = addr.parse().expect("an address");
        served
    }

    /// Everything the watcher printed so far.
    pub fn log(&self) -> String {
        self.stderr.lock().unwrap().clone()
    }

    /// Waits until the watcher printed `text`.
    pub fn wait_for(&mut self, text: &str) {
        let start = Instant::now();
        while !self.log().contains(text) {
            if let Ok(Some(status)) = self.child.try_wait() {
                panic!("ekonte exited ({status}):\n{}", self.log());
            }
            assert!(
                start.elapsed() < PATIENCE,
                "no `{text}` in:\n{}",
                self.log()
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// The status code and body of a raw HTTP request for `target`.
    pub fn get(&self, target: &str) -> (u16, String) {
        let mut s = TcpStream::connect(self.addr).unwrap();
        s.set_read_timeout(Some(PATIENCE)).unwrap();
        write!(s, "GET {target} HTTP/1.1\r\nHost: localhost\r\n\r\n").unwrap();
        let mut response = String::new();
        s.read_to_string(&mut response).unwrap();
        let code = response
            .split(' ')
            .nth(1)
            .and_then(|c| c.parse().ok())
            .unwrap_or_else(|| panic!("not HTTP: {response:?}"));
        let body = response
            .split_once("\r\n\r\n")
            .map_or(String::new(), |(_, b)| b.to_string());
        (code, body)
    }
}

impl Drop for Served {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
