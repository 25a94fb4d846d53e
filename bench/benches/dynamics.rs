//! Criterion benchmarks: one group per function and case (`inverse_dynamics/chain_n6`), one
//! benchmark per implementation in it, so the ratios of one run sit side by side.
//!
//! ```text
//! export EOMGEN_PYTHON=$(bash scripts/casadi-env.sh | tail -n1)
//! cargo bench -p eomgen-bench --bench dynamics -- --warm-up-time 1 --measurement-time 2
//! cargo bench -p eomgen-bench --bench dynamics -- 'inverse_dynamics/chain_n(2|6)/'
//! ```

use std::hint::black_box;

use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main, measurement::WallTime};
use eomgen_bench::{Driver, State, compared, visit};

/// Benchmarks each implementation it is handed in one criterion group.
struct Group<'a, 'c>(&'a mut BenchmarkGroup<'c, WallTime>);

impl Driver for Group<'_, '_> {
    fn run<const N: usize, R>(
        &mut self,
        implementation: &'static str,
        states: &[State<N>],
        mut f: impl FnMut(&State<N>) -> R,
    ) {
        let mask = states.len() - 1; // a power of two
        let mut next = 0;
        self.0.bench_function(implementation, |b| {
            b.iter(|| {
                next = (next + 1) & mask;
                f(black_box(&states[next]))
            })
        });
    }
}

fn dynamics(c: &mut Criterion) {
    for (function, case) in compared() {
        let mut group = c.benchmark_group(format!("{function}/{case}"));
        visit(case, function, &mut Group(&mut group));
        group.finish();
    }
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
