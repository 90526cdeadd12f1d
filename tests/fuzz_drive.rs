//! A long-running mutational fuzzing driver for the four parsers of hostile
//! input: the storyboard front end (syntax and check), SVG sketches, BVH
//! clips (parse, quirks, normalisation and the resampling bound) and
//! feature-space cache entries. `cargo fuzz` needs a nightly toolchain and
//! `cargo-fuzz`, which CI does not have, so this is a plain driver outside
//! the normal `cargo test` (every test here is `#[ignore]`d):
//!
//! ```text
//! EKONTE_FUZZ_EXECS=1000000 EKONTE_FUZZ_SECS=600 \
//!   cargo test --release --test fuzz_drive -- --ignored --nocapture
//! ```
//!
//! Each execution takes an input of the committed corpus
//! (`tests/fuzz_corpus/TARGET/`), applies one to four random mutations (bit
//! flips, interesting bytes, deletions, duplications, dictionary tokens,
//! splices with another input) and runs the target under `catch_unwind`.
//! A crash is a panic, or a diagnostic whose span lies outside its file or
//! off a character boundary; each is saved to
//! `target/fuzz-crashes/TARGET-N` and the test fails at the end. It stops
//! after `EKONTE_FUZZ_EXECS` executions (default 20,000) or
//! `EKONTE_FUZZ_SECS` seconds, whichever comes first, and prints the
//! executions, time and crashes. `EKONTE_FUZZ_SEED` changes the sequence.
//! There is no coverage feedback: this is black-box mutation.
//!
//! Every target runs in process and the storyboard target runs the front
//! end only (syntax and check, no lifting or synthesis); the stdlib prelude
//! is parsed once per process, not per execution. The cache target writes
//! its entry to a memory file system (`/dev/shm`, or `EKONTE_FUZZ_TMP`):
//! on ext4 each rewritten entry was flushed at close. `EKONTE_FUZZ_THREADS`
//! runs a target on several threads.
//!
//! 10⁷ executions per target, measured on the shared 2-core machine with
//! `EKONTE_FUZZ_EXECS=10000000`, one thread, `nice -n 10` beside other
//! sessions' builds (load average 8-16), 2026-12-17: storyboard 3,211 s
//! (3,114/s, seed 2), SVG 1,404 s (7,122/s), BVH 496 s (20,176/s), cache
//! entries 659 s (15,182/s); 0 crashes in each.

use ekonte::check::{check_bytes, Disk};
use ekonte::diag::Diagnostic;
use ekonte::ica::{Cache, CacheKey, FeatureSpace, IcaSettings};
use ekonte::source::{SourceMap, Span};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// SplitMix64: small, fast and reproducible.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

fn env_number(key: &str, default: u64) -> u64 {
    std::env::var(key)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The inputs of `tests/fuzz_corpus/TARGET`, sorted by name.
fn corpus(target: &str) -> Vec<Vec<u8>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz_corpus")
        .join(target);
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .flatten()
        .map(|e| e.path())
        .collect();
    paths.sort();
    let inputs: Vec<Vec<u8>> = paths.iter().map(|p| std::fs::read(p).unwrap()).collect();
    assert!(!inputs.is_empty(), "no corpus in {}", dir.display());
    inputs
}

const INTERESTING: &[&[u8]] = &[
    b"\0",
    b"\xff",
    b"\n",
    b"\r\n",
    b"{",
    b"}",
    b"(",
    b")",
    b"\"",
    b"#",
    b" ",
    b"-",
    b"\xef\xbb\xbf",
    b"\xef\xbc\x9a",
    b"\xe3\x80\x80",
    b"1e308",
    b"-1e308",
    b"NaN",
    b"inf",
    b"-0",
    b"0",
    b"99999999999999999999",
    b"4294967296",
];

/// One to four random mutations of `input`, drawing tokens from `dict` and
/// splices from `corpus`; at most 64 KiB.
fn mutate(rng: &mut Rng, input: &[u8], dict: &[&[u8]], corpus: &[Vec<u8>]) -> Vec<u8> {
    let mut s = input.to_vec();
    for _ in 0..1 + rng.below(4) {
        let len = s.len();
        let at = rng.below(len + 1);
        match rng.below(7) {
            0 if len > 0 => {
                let i = rng.below(len);
                s[i] ^= 1 << rng.below(8);
            }
            1 => {
                let token = INTERESTING[rng.below(INTERESTING.len())];
                s.splice(at..at, token.iter().copied());
            }
            2 if len > 0 => {
                let end = (at + 1 + rng.below(16)).min(len);
                s.drain(at.min(len - 1)..end);
            }
            3 if len > 0 => {
                let start = rng.below(len);
                let end = (start + 1 + rng.below(64)).min(len);
                let chunk: Vec<u8> = s[start..end].to_vec();
                let times = 1 + rng.below(4);
                for _ in 0..times {
                    s.splice(at..at, chunk.iter().copied());
                }
            }
            4 => {
                let token = dict[rng.below(dict.len())];
                s.splice(at..at, token.iter().copied());
            }
            5 => {
                let other = &corpus[rng.below(corpus.len())];
                let from = rng.below(other.len());
                s.truncate(at);
                s.extend_from_slice(&other[from..]);
            }
            _ if len > 0 => {
                // Replace a byte by a digit or a sign: numbers are where the
                // limits live.
                let i = rng.below(len);
                s[i] = b"0123456789.-+e"[rng.below(14)];
            }
            _ => {}
        }
    }
    s.truncate(64 * 1024);
    s
}

/// Whether every span of `diags` lies inside its file in `sources`, on
/// character boundaries.
fn spans_inside(sources: &SourceMap, diags: &[Diagnostic]) -> Result<(), String> {
    for d in diags {
        if d.code.len() != 5 {
            return Err(format!("bad code {:?}", d.code));
        }
        for l in &d.labels {
            let text = &sources.get(l.span.file).text;
            let (s, e) = (l.span.start as usize, l.span.end as usize);
            if s > e || e > text.len() || !text.is_char_boundary(s) || !text.is_char_boundary(e) {
                return Err(format!(
                    "{}: span {s}..{e} outside a file of {} bytes",
                    d.code,
                    text.len()
                ));
            }
        }
    }
    Ok(())
}

/// What one fuzzing thread did: its executions and the crashes it saved.
struct Tally {
    done: u64,
    crashes: Vec<String>,
}

/// Runs `target` on mutations of its corpus until the budget is spent, on
/// `EKONTE_FUZZ_THREADS` threads (default 1), each with its own sequence;
/// `run` gets the thread's index so that a target with scratch files can
/// keep them apart. Fails when any execution crashed.
fn drive(target: &str, dict: &[&[u8]], run: impl Fn(usize, &[u8]) -> Result<(), String> + Sync) {
    let corpus = corpus(target);
    let execs = env_number("EKONTE_FUZZ_EXECS", 20_000);
    let budget = Duration::from_secs(env_number("EKONTE_FUZZ_SECS", 3600));
    let threads = env_number("EKONTE_FUZZ_THREADS", 1).clamp(1, 64) as usize;
    let seed = env_number("EKONTE_FUZZ_SEED", 0x5eed) ^ target.len() as u64;
    let crash_dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("../fuzz-crashes");
    let start = Instant::now();
    // Panics are caught and counted; their messages are kept for the report.
    std::panic::set_hook(Box::new(|_| {}));
    let fuzz_thread = |index: usize| {
        let mut rng = Rng(seed.wrapping_add(index as u64 * 0x1000_0000_0000));
        // The budget is shared: thread i takes every threads-th execution.
        let quota = execs / threads as u64 + u64::from((index as u64) < execs % threads as u64);
        let mut tally = Tally {
            done: 0,
            crashes: Vec::new(),
        };
        while tally.done < quota && start.elapsed() < budget {
            let seed = &corpus[rng.below(corpus.len())];
            let input = mutate(&mut rng, seed, dict, &corpus);
            let outcome = catch_unwind(AssertUnwindSafe(|| run(index, &input)));
            let problem = match outcome {
                Ok(Ok(())) => None,
                Ok(Err(why)) => Some(why),
                Err(panic) => Some(format!(
                    "panic: {}",
                    panic
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_default()
                )),
            };
            if let Some(why) = problem {
                std::fs::create_dir_all(&crash_dir).unwrap();
                let path = crash_dir.join(format!("{target}-{index}-{}", tally.crashes.len()));
                std::fs::write(&path, &input).unwrap();
                tally.crashes.push(format!("{}: {why}", path.display()));
            }
            tally.done += 1;
            if tally.done.is_multiple_of(500_000) {
                // Progress for long runs: a killed run still says how far it got.
                eprintln!(
                    "fuzz {target}: thread {index} at {} executions after {:.0} s, {} crashes",
                    tally.done,
                    start.elapsed().as_secs_f64(),
                    tally.crashes.len()
                );
            }
        }
        tally
    };
    let tallies: Vec<Tally> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|i| scope.spawn(move || fuzz_thread(i)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let _ = std::panic::take_hook();
    let secs = start.elapsed().as_secs_f64();
    let done: u64 = tallies.iter().map(|t| t.done).sum();
    let crashes: Vec<String> = tallies.into_iter().flat_map(|t| t.crashes).collect();
    println!(
        "fuzz {target}: {done} executions in {secs:.1} s ({:.0}/s) on {threads} thread(s), {} crashes",
        done as f64 / secs,
        crashes.len()
    );
    assert!(
        crashes.is_empty(),
        "{target} crashed:\n{}",
        crashes.join("\n")
    );
}

#[test]
#[ignore = "long-running: cargo test --release --test fuzz_drive -- --ignored"]
fn fuzz_storyboard_front_end() {
    let dict: &[&[u8]] = &[
        b"panel ",
        b"cast {\n",
        b"  a: humanoid(height: 1.7m)\n",
        b"camera ",
        b"include \"x.ekonte\"\n",
        b"library \"lib\"\n",
        b"sketch \"x.svg#a\"\n",
        b"pose ",
        b"style ",
        b"skeleton ",
        b"retarget ",
        b"fps 240\n",
        b"canvas 800x600\n",
        b"1frames",
        b"99999s",
        b"1e308m",
        b"deg",
        b"%",
        b"px",
        b"  a walks to (1m, 0m)\n",
        b"say a \"",
        b"draws {\n",
        b"arm.l (1,2) (3,4)\n",
        b"\xef\xbc\x91",
    ];
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fuzz-inputs/input.ekonte"
    ));
    drive("storyboard", dict, |_, bytes| {
        let checked = check_bytes(&Disk, path, bytes);
        spans_inside(&checked.sources, checked.diagnostics())
    });
}

#[test]
#[ignore = "long-running: cargo test --release --test fuzz_drive -- --ignored"]
fn fuzz_svg_sketches() {
    let dict: &[&[u8]] = &[
        b"<g id=\"mika\">",
        b"</g>",
        b"<path d=\"M 0 0 L 10 10\"/>",
        b"transform=\"rotate(90)\"",
        b"transform=\"matrix(1e308 0 0 1 0 0)\"",
        b" C ",
        b" A 5 5 0 1 1 ",
        b"<!DOCTYPE x [<!ENTITY e \"e\">]>",
        b"inkscape:label=\"arm.l\"",
        b"viewBox=\"0 0 0 0\"",
        b"width=\"100mm\"",
        b"<circle r=\"5\"/>",
        b"<polyline points=\"1,2 3,4\"/>",
        b"<line x1=\"0\" y1=\"0\" x2=\"1e308\" y2=\"0\"/>",
    ];
    let skeleton = ekonte::stdlib::humanoid();
    drive("svg", dict, |_, bytes| {
        let text = String::from_utf8_lossy(bytes).into_owned();
        let mut sources = SourceMap::new();
        let file = sources.add("fuzz.svg", text);
        for group in [None, Some("mika")] {
            let req = ekonte::sketch::Request {
                file,
                text: &sources.get(file).text,
                group,
                character: "mika",
                skeleton,
                reference: Span::new(file, 0, 0),
            };
            match ekonte::sketch::read_figure(&req) {
                Ok(w) => spans_inside(&sources, &w.warnings)?,
                Err(d) => spans_inside(&sources, &d)?,
            }
        }
        Ok(())
    });
}

#[test]
#[ignore = "long-running: cargo test --release --test fuzz_drive -- --ignored"]
fn fuzz_bvh_clips() {
    let dict: &[&[u8]] = &[
        b"JOINT j\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n}\n",
        b"End Site\n{\nOFFSET 0 0 0\n}\n",
        b"CHANNELS 6 ",
        b"Xposition ",
        b"Zrotation ",
        b"Frames: 1000000\n",
        b"Frame Time: 10\n",
        b"Frame Time: 0.00001\n",
        b"MOTION\n",
        b"ROOT ",
        b"OFFSET ",
        b"1e9 ",
        b"-1e9 ",
        b"180 ",
    ];
    drive("bvh", dict, |_, bytes| {
        let text = String::from_utf8_lossy(bytes).into_owned();
        let mut sources = SourceMap::new();
        let file = sources.add("fuzz.bvh", text);
        match ekonte::mocap::parse_bvh(&sources.get(file).text, file) {
            Err(d) => spans_inside(&sources, &d),
            Ok(mut clip) => {
                ekonte::mocap::apply_quirks(&mut clip);
                let options = ekonte::mocap::NormaliseOptions {
                    fps: Some(30.0),
                    ..Default::default()
                };
                if let Ok((clip, _)) = ekonte::mocap::normalise(&clip, &options) {
                    if clip.frames() > 0 {
                        let _ = clip.global_pose(clip.frames() - 1);
                    }
                }
                Ok(())
            }
        }
    });
}

/// The data the cache corpus was fitted on.
fn cache_data() -> ndarray::Array2<f64> {
    ndarray::Array2::from_shape_fn((60, 4), |(t, j)| {
        let x = t as f64 * 0.37 + j as f64 * 1.3;
        x.sin().powi(3) + 0.3 * (x * 2.1).cos() + j as f64 * 0.1
    })
}

/// Writes the one cache-entry seed when the corpus folder has none (run
/// once; the seed is committed).
fn cache_seed() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_corpus/cache");
    if std::fs::read_dir(&dir).is_ok_and(|mut d| d.next().is_some()) {
        return;
    }
    let data = cache_data();
    let settings = IcaSettings::default();
    let key = CacheKey::new(data.view(), &settings);
    let space = FeatureSpace::fit(data.view(), &settings).unwrap().value;
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-cache-seed");
    Cache::new(&tmp).store(&key, &space).unwrap();
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(tmp.join(format!("{}.json", key.0)), dir.join("entry.json")).unwrap();
}

#[test]
#[ignore = "long-running: cargo test --release --test fuzz_drive -- --ignored"]
fn fuzz_cache_entries() {
    cache_seed();
    let dict: &[&[u8]] = &[
        b"1e308",
        b"-1e308",
        b"null",
        b"[]",
        b"{}",
        b"\"dim\":[1000000,1000000]",
        b"\"v\":1",
        b"\"data\":[",
        b",0.5",
        b"true",
        b"\"frames\":",
        b"\"version\":2",
    ];
    let data = cache_data();
    let settings = IcaSettings::default();
    let key = CacheKey::new(data.view(), &settings);
    // Rewriting one file on ext4 flushes it to disk at every close (its
    // `auto_da_alloc` rule for truncated files), which held this target to
    // ~220 executions/s; a memory file system keeps the product path (the
    // entry is still read from a file) at memory speed.
    let scratch = std::env::var_os("EKONTE_FUZZ_TMP")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            let shm = Path::new("/dev/shm");
            if shm.is_dir() {
                shm.to_path_buf()
            } else {
                PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            }
        });
    let dir = scratch.join(format!("ekonte-fuzz-cache-{}", std::process::id()));
    let threads = env_number("EKONTE_FUZZ_THREADS", 1).clamp(1, 64) as usize;
    // One cache folder per thread, so that threads never read each other's entry.
    let caches: Vec<(Cache, PathBuf)> = (0..threads)
        .map(|i| {
            let sub = dir.join(i.to_string());
            std::fs::create_dir_all(&sub).unwrap();
            let entry = sub.join(format!("{}.json", key.0));
            (Cache::new(sub), entry)
        })
        .collect();
    drive("cache", dict, |thread, bytes| {
        let (cache, entry) = &caches[thread];
        // The key in the seed is the real one, so mutations reach the space.
        std::fs::write(entry, bytes).map_err(|e| e.to_string())?;
        if let Ok(Some(space)) = cache.load(&key) {
            if space.fits(data.view()) {
                let y = space.project_all(data.view());
                if y.iter().any(|v| !v.is_finite()) {
                    return Err("a space that fits projects to non-finite values".into());
                }
            }
        }
        Ok(())
    });
    let _ = std::fs::remove_dir_all(&dir);
}
