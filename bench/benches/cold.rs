//! Criterion benchmarks of single calls with the caches emptied first, as a control loop makes
//! them: between two ticks of a kilohertz loop other code and data pass through the caches, and
//! the first instruction of the dynamics comes from memory or the last-level cache, not from a
//! level-one cache warm from the call before (`dynamics.rs` measures that warm case).
//!
//! Before each call the benchmark reads [`EVICTION_BYTES`], a buffer larger than this machine's
//! caches, one cache line at a time; only the call is timed (`Instant` around it, whose own cost
//! the `nothing` row of each group shows: an empty call timed the same way).
//!
//! ```text
//! export EOMGEN_PYTHON=$(bash scripts/casadi-env.sh | tail -n1)
//! cargo bench -p eomgen-bench --bench cold -- '^(inverse_dynamics_derivatives|forward_dynamics_derivatives)/panda/'
//! ```

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main, measurement::WallTime};
use eomgen_bench::{Driver, State, compared, visit};

/// What is read before each call: larger than the last-level cache of the machines this runs on
/// (2 MiB of level two and 32 MiB of level three on the largest seen), so that neither the
/// function's code nor its constants are left in any cache.
const EVICTION_BYTES: usize = 64 << 20;

/// The cache line, the step of the eviction's reads.
const LINE: usize = 64;

/// Benchmarks each implementation it is handed, one call at a time, after an eviction.
struct Cold<'a, 'c> {
    group: &'a mut BenchmarkGroup<'c, WallTime>,
    eviction: &'a [u8],
}

impl Cold<'_, '_> {
    /// Reads one byte of each cache line of the eviction buffer.
    fn evict(eviction: &[u8]) {
        let mut sum = 0u8;
        for line in eviction.chunks_exact(LINE) {
            sum = sum.wrapping_add(line[0]);
        }
        black_box(sum);
    }
}

impl Driver for Cold<'_, '_> {
    fn run<const N: usize, R>(
        &mut self,
        implementation: &'static str,
        states: &[State<N>],
        mut f: impl FnMut(&State<N>) -> R,
    ) {
        let eviction = self.eviction;
        let mask = states.len() - 1; // a power of two
        let mut next = 0;
        self.group.bench_function(implementation, |b| {
            b.iter_custom(|iterations| {
                let mut timed = Duration::ZERO;
                for _ in 0..iterations {
                    Self::evict(eviction);
                    next = (next + 1) & mask;
                    let state = black_box(&states[next]);
                    let start = Instant::now();
                    black_box(f(state));
                    timed += start.elapsed();
                }
                timed
            });
        });
    }
}

fn cold(c: &mut Criterion) {
    // Pages of its own, written once, so that reading it is reading memory.
    let eviction: Vec<u8> = (0..EVICTION_BYTES).map(|i| (i / LINE) as u8).collect();
    let nothing = [State { q: [0.0], qd: [0.0], qdd: [0.0], tau: [0.0] }];
    for (function, case) in compared() {
        let mut group = c.benchmark_group(format!("{function}/{case}"));
        group.sample_size(20);
        let mut driver = Cold { group: &mut group, eviction: &eviction };
        if visit(case, function, &mut driver) {
            driver.run("nothing", &nothing, |_| ());
        }
        group.finish();
    }
}

criterion_group!(benches, cold);
criterion_main!(benches);
