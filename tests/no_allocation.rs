//! Generated functions never allocate: every function of every bundled robot runs under a
//! global allocator that counts.

use std::alloc::{GlobalAlloc, Layout, System};
use std::hint::black_box;
use std::sync::atomic::{AtomicUsize, Ordering};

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

macro_rules! exercise {
    ($($robot:ident),*) => {{
        $(
            {
                use eomgen::robots::$robot as r;
                let q = black_box([0.3; r::DOF]);
                let qd = black_box([-0.2; r::DOF]);
                let qdd = black_box([0.1; r::DOF]);
                black_box(r::tool_pose(&q));
                black_box(r::link_poses(&q));
                black_box(r::tool_transform(&q));
                black_box(r::jacobian(&q));
                black_box(r::mass_matrix(&q));
                black_box(r::coriolis_matrix(&q, &qd));
                black_box(r::coriolis(&q, &qd));
                black_box(r::gravity(&q));
                let tau = black_box(r::inverse_dynamics(&q, &qd, &qdd));
                black_box(r::forward_dynamics(&q, &qd, &tau));
                black_box(r::kinetic_energy(&q, &qd));
                black_box(r::potential_energy(&q));
            }
        )*
    }};
}

#[test]
fn generated_functions_do_not_allocate() {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    exercise!(lab_2dof, paper_2dof, planar_3r, polar_rp, gantry_prr, chain_6r);
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "generated code allocated {} times", after - before);
    // The counter works: a Vec allocates.
    black_box(vec![1u8; 16]);
    assert!(ALLOCATIONS.load(Ordering::SeqCst) > after, "the counting allocator saw nothing");
}
