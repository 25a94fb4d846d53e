//! Generated functions never allocate: every function of every bundled robot, and its batch
//! forms, run under a global allocator that counts the allocations of the thread running them.
//! (Counting every thread's made the test flaky: the test harness's own thread allocates now and
//! then while the test runs, seen as 4 allocations in about one run of three from a fresh build.)

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;

use eomgen_codegen::internal::Generated;

#[macro_use]
mod common;

struct Counting;

std::thread_local! {
    /// This thread's allocations (const-initialised and without a destructor, so reading it
    /// from the allocator allocates nothing).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// How many allocations this thread has made.
fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // A thread being torn down has no counter left; its allocations are not the test's.
        let _ = ALLOCATIONS.try_with(|count| count.set(count.get() + 1));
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
    let before = allocations();
    exercise!(
        out,
        lab_2dof,
        paper_2dof,
        planar_3r,
        polar_rp,
        gantry_prr,
        cart_pole,
        chain_6r,
        paper_3dof_planar,
        paper_3dof_spatial,
        scara,
        scara_screw,
        panda,
        puma560,
        puma560_modified,
        stanford,
        panda_urdf,
        ur5,
        acrobot,
        pusher
    );
    let after = allocations();
    assert_eq!(after - before, 0, "generated code allocated {} times", after - before);
    // The counter works: a Vec allocates.
    black_box(vec![1u8; 16]);
    assert!(allocations() > after, "the counting allocator saw nothing");
}
