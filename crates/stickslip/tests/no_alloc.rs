//! The time loop allocates nothing: a counting global allocator watches
//! `Simulator::step` and `advance_sample` over many steps.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use stickslip::{Case, Simulator, samples};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards every call unchanged to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same layout contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: ptr came from System.alloc with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn time_loop_does_not_allocate() {
    for scheme in [
        stickslip::spec::SchemeSpec::Upwind,
        stickslip::spec::SchemeSpec::Characteristic,
    ] {
        let mut spec = samples::well_b_reference();
        spec.simulation.scheme = scheme;
        spec.simulation.cells = 200;
        let case = Case::new(&spec).unwrap();
        let mut sim = Simulator::new(&case.model, &case.numerics);
        sim.advance_sample().unwrap();
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        for _ in 0..1000 {
            sim.advance_sample().unwrap();
        }
        sim.check_finite().unwrap();
        let during = ALLOCATIONS.load(Ordering::Relaxed) - before;
        assert_eq!(
            during, 0,
            "{scheme:?}: {during} allocations in 1000 samples"
        );
    }
}
