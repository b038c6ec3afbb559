//! The step loop allocates nothing: a run's allocations (its result vectors) do not depend on
//! how many steps it takes. Counted per thread by a global allocator (the test harness allocates
//! on its own threads meanwhile).

mod common;

use common::{Kepler, Linear};
use sleigh_analysis::integrate::{Crossing, Integrator, Options};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    // A const-initialised Cell: accessing it never allocates.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator, only counting calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|a| a.set(a.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|a| a.set(a.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn runs_allocate_only_their_results() {
    let kepler = Kepler::new(1.0);
    let linear = Linear::general4();
    let x0 = Kepler::pericentre(0.5);
    let opts = Options::with_tol(1e-10, 1e-12);
    let mut integ = Integrator::for_model(&kepler);
    // One workspace per model: switching models of other sizes resizes the workspace (once).
    let mut integ_linear = Integrator::for_model(&linear);
    let mut steps = [0usize; 2];
    let times_short: Vec<f64> = (1..=50).map(|i| i as f64 / 50.0).collect();
    let times_long: Vec<f64> = times_short.iter().map(|t| 200.0 * t).collect();
    let mut count = |t1: f64, run: usize| -> [usize; 5] {
        let mut n = [0; 5];
        n[0] = allocations(|| {
            let flow = integ.flow(&kepler, 0.0, &x0, t1, &opts).expect("kepler");
            steps[run] = flow.stats.accepted_steps;
        });
        n[1] = allocations(|| {
            integ
                .flow_with_variations(&kepler, 0.0, &x0, t1, &opts, Some(0))
                .expect("kepler");
        });
        n[2] = allocations(|| {
            integ_linear
                .flow_with_variations(&linear, 0.0, &x0, t1, &opts, None)
                .expect("linear");
        });
        n[3] = allocations(|| {
            let times = if run == 0 { &times_short } else { &times_long };
            integ
                .sample(&kepler, 0.0, &x0, times, &opts, |_, _| {})
                .expect("kepler");
        });
        n[4] = allocations(|| {
            integ
                .flow_until_event(&kepler, 0.0, &x0, t1, &opts, Crossing::Rising, |t, _| t - 0.9 * t1)
                .expect("kepler");
        });
        n
    };
    let short = count(1.0, 0);
    let long = count(200.0, 1);
    assert!(steps[1] > 50 * steps[0], "steps {steps:?}");
    assert_eq!(short, long, "allocations per run: short {short:?}, long {long:?}");
    // Result vectors only: one for a plain flow, three with variations (x, phi, dxdp), two for
    // sampling (the interpolation buffer, made before the loop, and x), one for an event (its
    // state buffer, made before the loop, becomes the result).
    assert_eq!(short, [1, 3, 2, 2, 1]);
}
