//! The time loop allocates nothing: a counting global allocator watches
//! `Simulator::step` and `advance_sample` over many steps, with each controller and the
//! bit on or off bottom.
//!
//! The count is per thread: the test harness's own thread allocates while the test
//! runs (its bookkeeping after spawning the test thread), and on a loaded machine that
//! lands inside the measured window. Only the measuring thread's allocations count.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use stickslip::{Case, Simulator, samples};

struct Counting;

thread_local! {
    // A const-initialised `Cell` needs no allocation and no destructor, so the
    // allocator may touch it.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

// SAFETY: forwards every call unchanged to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // `try_with`: a thread being torn down has no slot left; it is not measured.
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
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
        let before = allocations();
        for _ in 0..1000 {
            sim.advance_sample().unwrap();
        }
        sim.check_finite().unwrap();
        let during = allocations() - before;
        assert_eq!(
            during, 0,
            "{scheme:?}: {during} allocations in 1000 samples"
        );
    }
    with_any_controller_and_the_bit_on_bottom();
    the_observed_loop();
}

/// The one time loop with the observers that keep no rows (progress, the energy
/// ledger, an early stop) allocates nothing either.
fn the_observed_loop() {
    use stickslip::observe::{EnergyWatch, Progress, StopWhen};
    let mut spec = samples::well_b_reference();
    spec.simulation.cells = 200;
    let case = Case::new(&spec).unwrap();
    let mut sim = Simulator::new(&case.model, &case.numerics);
    let mut reports = 0usize;
    let mut observers = (
        Progress::new(|_| reports += 1),
        EnergyWatch::new(),
        StopWhen(|s: &Simulator, _| !s.top_drive_speed().is_finite()),
    );
    let before = allocations();
    let end = sim.run(1000, &mut observers).unwrap();
    let during = allocations() - before;
    assert_eq!(end, stickslip::End::Completed);
    assert_eq!(
        during, 0,
        "observed loop: {during} allocations in 1000 samples"
    );
    assert!(observers.1.residual_j().is_some());
    assert!(reports > 100, "{reports} progress reports");
}

/// The other controllers, with the torque limit, the bit on bottom and the energy
/// ledger.
fn with_any_controller_and_the_bit_on_bottom() {
    use stickslip::spec::{BitSpec, BitStateSpec, ControllerSpec};
    for controller in [ControllerSpec::SoftSpeed, ControllerSpec::ZTorque] {
        let mut spec = samples::well_b_reference();
        spec.top_drive.controller = controller;
        spec.top_drive.max_torque_nm = Some(30e3);
        spec.bit = BitSpec {
            state: BitStateSpec::OnBottom,
            weight_on_bit_n: Some(100e3),
            radius_m: Some(0.108),
            static_coefficient: Some(0.6),
            dynamic_coefficient: Some(0.4),
            decay_speed_rad_s: Some(2.0),
        };
        spec.simulation.cells = 200;
        let case = Case::new(&spec).unwrap();
        let mut sim = Simulator::new(&case.model, &case.numerics);
        sim.track_energy();
        sim.advance_sample().unwrap();
        let before = allocations();
        for _ in 0..1000 {
            sim.advance_sample().unwrap();
        }
        let during = allocations() - before;
        assert_eq!(
            during, 0,
            "{controller:?}: {during} allocations in 1000 samples"
        );
    }
}
