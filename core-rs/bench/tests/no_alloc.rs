//! Steady-state playback must not allocate: after a warm-up, frames of the production
//! scenario (crossfade restarts through `Mixer::set`, a masked layer, advance + update)
//! make no heap allocation at all.
//!
//! A counting global allocator counts `alloc`/`realloc` calls made on the thread that
//! switched counting on (the test harness's own threads are not counted). Run with
//! `GELENK_ALLOC_BACKTRACE=1` to print a backtrace of the first allocations counted.

use gelenk_anim::{PlayOptions, Source};
use gelenk_bench::{production_document, Scenario, SWITCH_FRAMES};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
static BACKTRACES: AtomicBool = AtomicBool::new(false);
/// How many backtraces to print at most.
const MAX_BACKTRACES: usize = 5;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    /// Set while the allocator itself captures a backtrace (which allocates).
    static IN_HOOK: Cell<bool> = const { Cell::new(false) };
}

impl Counting {
    fn record(&self) {
        let counting = COUNTING.try_with(Cell::get).unwrap_or(false);
        let in_hook = IN_HOOK.try_with(Cell::get).unwrap_or(true);
        if !counting || in_hook {
            return;
        }
        let n = ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        if BACKTRACES.load(Ordering::Relaxed) && n < MAX_BACKTRACES {
            IN_HOOK.with(|h| h.set(true));
            eprintln!("allocation #{}:\n{}", n + 1, std::backtrace::Backtrace::force_capture());
            IN_HOOK.with(|h| h.set(false));
        }
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        self.record();
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        self.record();
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        self.record();
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by `f` on this thread.
fn allocations_in(f: impl FnOnce()) -> usize {
    BACKTRACES.store(std::env::var_os("GELENK_ALLOC_BACKTRACE").is_some(), Ordering::Relaxed);
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    ALLOCATIONS.load(Ordering::Relaxed) - before
}

#[test]
fn the_allocator_counts() {
    let n = allocations_in(|| {
        std::hint::black_box(vec![1u8; 32]);
    });
    assert_eq!(n, 1);
}

#[test]
fn steady_state_frames_do_not_allocate() {
    let doc = production_document();
    let mut scenario = Scenario::new(&doc, 10).expect("the rig has the scenario's animations");
    // 10 s of playback: every wave loop completes, layer 0 switches 40 times.
    scenario.run(600);
    let frames = 600;
    assert!(frames > 10 * SWITCH_FRAMES as usize, "the measured frames include crossfade restarts");
    let n = allocations_in(|| scenario.run(frames));
    assert_eq!(
        n, 0,
        "{n} allocations in {frames} steady-state frames of 10 instances \
         (rerun with GELENK_ALLOC_BACKTRACE=1 to see where)"
    );
}

#[test]
fn mixer_set_does_not_allocate_once_the_layer_exists() {
    let doc = production_document();
    let walk = Source::Animation(doc.animation_index("walk").expect("walk"));
    let run = Source::Animation(doc.animation_index("run").expect("run"));
    let mut instance = gelenk_pose::Instance::new(&doc);
    let mixer = instance.mixer_mut();
    mixer.set(&doc, 0, walk, PlayOptions::default());
    let n = allocations_in(|| {
        for i in 0..100 {
            let source = if i % 2 == 0 { run } else { walk };
            mixer.set(&doc, 0, source, PlayOptions { mix: 0.3, ..PlayOptions::default() });
            mixer.advance(&doc, 1.0 / 60.0);
        }
    });
    assert_eq!(n, 0, "Mixer::set allocated {n} times");
}
