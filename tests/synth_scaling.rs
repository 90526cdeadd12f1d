//! Issue 15, defect 17: 99,999 one-frame panels with one character took
//! 103 s and 750 MB, because work per panel grew with the number of panels.
//! Synthesis must stay linear in the panels. Not a timed test: the work is
//! counted — heap allocations and bytes allocated, by a counting allocator
//! around the system one — for N and 4N panels of the same storyboard, and
//! must grow about 4-fold (a quadratic part makes it 16-fold); and so must
//! synthesis' own counter of the panels it examines to find the panel of a
//! key (`synth::storyboard::PANELS_EXAMINED`), which was the quadratic part
//! (a linear search per key) and does not allocate.

use ekonte::synth::storyboard::PANELS_EXAMINED;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);
static BYTES: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        BYTES.fetch_add(layout.size() as u64, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        BYTES.fetch_add(new_size as u64, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// A storyboard of `n` one-frame panels with one character, who walks in
/// every tenth one.
fn storyboard(n: usize) -> String {
    let mut s = String::from("fps 30\ncast {\n  a: humanoid(height: 1.7m)\n}\n");
    for i in 0..n {
        s.push_str("panel 1frames {\n");
        if i == 0 {
            s.push_str("  a at (0m, 0m) facing right\n");
        }
        if i % 10 == 5 {
            s.push_str(&format!("  a walks to ({}m, 0m)\n", (i % 20) as f64 / 10.0));
        }
        s.push_str("}\n");
    }
    s
}

/// Allocations, bytes allocated and panels examined to check and animate `n` panels.
fn work(n: usize) -> (u64, u64, u64) {
    let text = storyboard(n);
    let path = std::path::Path::new("scaling.ekonte");
    let examined = || PANELS_EXAMINED.load(Ordering::Relaxed);
    let (a0, b0, e0) = (
        ALLOCATIONS.load(Ordering::Relaxed),
        BYTES.load(Ordering::Relaxed),
        examined(),
    );
    let board = ekonte::check::check_text(path, &text)
        .result
        .expect("checks")
        .value;
    assert_eq!(board.panels.len(), n);
    let animation = ekonte::pipeline::animate(&board).expect("animates");
    assert!(!animation.tracks.is_empty());
    (
        ALLOCATIONS.load(Ordering::Relaxed) - a0,
        BYTES.load(Ordering::Relaxed) - b0,
        examined() - e0,
    )
}

#[test]
fn synthesis_work_grows_linearly_with_the_panels() {
    // The motion library is loaded once before counting (its fit does not
    // depend on the storyboard).
    work(8);
    let n = 300;
    let (a1, b1, e1) = work(n);
    let (a4, b4, e4) = work(4 * n);
    let ratio = |x: u64, y: u64| x as f64 / y.max(1) as f64;
    let (ra, rb, re) = (ratio(a4, a1), ratio(b4, b1), ratio(e4, e1));
    eprintln!(
        "{n} panels: {a1} allocations, {b1} bytes, {e1} panels examined; {}: {a4}, {b4}, {e4}; ratios {ra:.2}, {rb:.2}, {re:.2}",
        4 * n
    );
    assert!(e1 > 0, "keys are looked up");
    assert!(
        re < 6.0,
        "panels examined grew {re:.2}-fold for 4 times the panels"
    );
    assert!(
        ra < 6.0,
        "allocations grew {ra:.2}-fold for 4 times the panels"
    );
    assert!(
        rb < 6.0,
        "bytes allocated grew {rb:.2}-fold for 4 times the panels"
    );
}
