//! A step allocates nothing: every buffer lives in the `ClothState`. A counting global
//! allocator counts allocations made on the thread that switched counting on.

mod common;

use common::*;
use gelenk_cloth::{step, ClothState};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

impl Counting {
    fn record(&self) {
        if COUNTING.try_with(Cell::get).unwrap_or(false) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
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

#[test]
fn stepping_teleporting_and_resetting_do_not_allocate() {
    let def = default_sheet();
    let mut state = ClothState::new(&def);
    let frames: Vec<Vec<[f32; 2]>> = (0..120)
        .map(|f| top_pins(&def, [30.0 * (f as f32 * 0.1).sin() + if f == 60 { 5000.0 } else { 0.0 }, 0.0], 1.0))
        .collect();
    let full: Vec<[f32; 2]> = def.rest().to_vec();
    let mut shown = vec![[0.0f32; 2]; def.len()];

    COUNTING.with(|c| c.set(true));
    for (f, pins) in frames.iter().enumerate() {
        let dt = [1.0 / 30.0, 1.0 / 144.0, 0.5][f % 3];
        step(&def, &mut state, pins, dt, 1.0, 1.0).unwrap();
        state.write_display(&def, &mut shown).unwrap();
    }
    state.reset(&def, &frames[0], 1.0).unwrap();
    state.reset(&def, &full, 1.0).unwrap();
    step(&def, &mut state, &full, 1.0 / 60.0, 1.0, 1.0).unwrap();
    COUNTING.with(|c| c.set(false));

    assert_eq!(ALLOCATIONS.load(Ordering::Relaxed), 0, "allocations during stepping");
}
