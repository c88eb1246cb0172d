//! The integrator's inner loop allocates nothing: a counting global allocator watches 20,000
//! steps of the default coupled system.

use motordyn::integrator::{initial_state, integrate, SolverStats};
use motordyn::{Config, Model};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn newmark_steps_do_not_allocate() {
    let model = Model::prepare(&Config::default()).unwrap();
    let state = initial_state(&model.system, model.equilibrium.position, [0.0, 0.0], 0.0);
    let mut stats = SolverStats::default();
    let mut sum = 0.0;
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    integrate(
        &model.system,
        state,
        0,
        20_000,
        &model.settings,
        &mut stats,
        |_, _, s, _| sum += s.q[1],
    )
    .unwrap();
    let during = ALLOCATIONS.load(Ordering::SeqCst) - before;
    assert_eq!(during, 0, "{during} allocations in 20,000 steps");
    assert!(sum.is_finite() && stats.steps == 20_000);
}
