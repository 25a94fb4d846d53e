//! Generated functions never allocate: every function of every bundled robot, and its batch
//! forms, run under a global allocator that counts.

use std::alloc::{GlobalAlloc, Layout, System};
use std::hint::black_box;
use std::sync::atomic::{AtomicUsize, Ordering};

use eomgen_codegen::internal::Generated;

#[macro_use]
mod common;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Calls every catalogue entry of each robot; `out` has room for every output, so filling it
/// allocates nothing.
macro_rules! exercise {
    ($out:ident, $($robot:ident),*) => {{
        $(
            {
                const N: usize = eomgen::robots::$robot::DOF;
                let call = call_generated!($robot);
                let (q, qd, qdd) = (black_box([0.3; N]), black_box([-0.2; N]), black_box([0.1; N]));
                for entry in Generated::ALL {
                    call(entry, &q, &qd, &qdd, &mut $out);
                    black_box(&$out);
                }
                // The batch forms, on five states (a part-filled last group of lanes).
                use eomgen::robots::$robot as robot;
                let (qs, qds, qdds) = ([q; 5], [qd; 5], [qdd; 5]);
                let (mut vectors, mut matrices) = ([[0.0; N]; 5], [[[0.0; N]; N]; 5]);
                black_box(robot::inverse_dynamics_batch(&qs, &qds, &qdds, &mut vectors)).expect("lengths agree");
                black_box(robot::forward_dynamics_batch(&qs, &qds, &qdds, &mut vectors)).expect("lengths agree");
                black_box(robot::mass_matrix_batch(&qs, &mut matrices)).expect("lengths agree");
                black_box((&vectors, &matrices));
            }
        )*
    }};
}

#[test]
fn generated_functions_do_not_allocate() {
    let mut out = Vec::with_capacity(4096);
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    exercise!(
        out,
        lab_2dof,
        paper_2dof,
        planar_3r,
        polar_rp,
        gantry_prr,
        chain_6r,
        paper_3dof_spatial,
        scara,
        panda,
        puma560,
        puma560_modified,
        stanford
    );
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "generated code allocated {} times", after - before);
    // The counter works: a Vec allocates.
    black_box(vec![1u8; 16]);
    assert!(ALLOCATIONS.load(Ordering::SeqCst) > after, "the counting allocator saw nothing");
}
