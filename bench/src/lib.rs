//! Benchmarks of eomgen's generated code against the runtime's generic reference (RNEA, CRBA,
//! FK), CasADi's generated C (two forms), Pinocchio's C++ RNEA, CRBA and ABA (`bench/pinocchio`)
//! and, for the two-link arm, the textbook formula.
//!
//! Every comparison is one *cell*: a function (`inverse_dynamics`, …), a case (a chain: the
//! planar chains `chain_n1` … `chain_n12` and the generic `spatial_n7` of [`chains`], then the
//! bundled robots) and an
//! implementation. [`visit`] hands each implementation of one function of one case to a
//! [`Driver`] as a monomorphic closure over the case's precomputed random [`State`]s; the
//! criterion bench (`benches/dynamics.rs`) and the instruction counter (`src/bin/instructions.rs`)
//! are two drivers. See `BENCHMARKS.md` at the repository root.
//!
//! The derivatives ([`DERIVATIVES`]) are compared on a few cases only,
//! [`cases::DERIVATIVE_CASES`], against CasADi's automatic differentiation of its Newton–Euler
//! form and Pinocchio's analytical derivatives; [`compared`] lists every (function, case).

pub mod casadi;
pub mod chains;
pub mod compared;
pub mod textbook;

pub use compared::{DERIVATIVES, FUNCTIONS};

use std::path::Path;

use eomgen_codegen::internal::Generated;
use eomgen_runtime::chain::Chain;
use eomgen_runtime::reference;
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};

/// The generated module of every case (`cases::chain_n3`, `cases::paper_2dof`, …) and the
/// `for_each_case!` macro, written by `build.rs`.
pub mod cases {
    include!(concat!(env!("OUT_DIR"), "/cases.rs"));
}

/// Every (function, case) compared, in table order: [`FUNCTIONS`] on every case, then
/// [`DERIVATIVES`] on [`cases::DERIVATIVE_CASES`].
pub fn compared() -> Vec<(Generated, &'static str)> {
    let mut cells: Vec<(Generated, &'static str)> =
        FUNCTIONS.iter().flat_map(|&function| cases().into_iter().map(move |case| (function, case))).collect();
    cells.extend(DERIVATIVES.iter().flat_map(|&function| cases::DERIVATIVE_CASES.map(|case| (function, case))));
    cells
}

/// The catalogue entries no implementation but eomgen's has (so they are not compared).
macro_rules! not_compared {
    () => {
        Generated::LinkPoses
            | Generated::ToolTransform
            | Generated::JacobianDotQd
            | Generated::CoriolisMatrix
            | Generated::KineticEnergy
            | Generated::PotentialEnergy
            | Generated::JointWrenches
            | Generated::InverseDynamicsLoaded
            | Generated::JointWrenchesLoaded
            | Generated::StandardParameters
            | Generated::Regressor
            | Generated::BaseParameters
            | Generated::BaseRegressor
            | Generated::InverseDynamicsWith
            | Generated::MassMatrixWith
            | Generated::ForwardDynamicsWith
    };
}

/// [`DERIVATIVES`] as a pattern.
macro_rules! derivatives {
    () => {
        Generated::InverseDynamicsDerivatives | Generated::ForwardDynamicsDerivatives
    };
}

/// The implementations, in table order.
pub const IMPLEMENTATIONS: [&str; 8] =
    ["eomgen", "eomgen_with", "eomgen_batch", "textbook", "casadi_ne", "casadi_ad", "pinocchio", "reference"];

/// The states one call of `eomgen_batch` computes (the generated modules' `LANES`, `f64`): its
/// counts and times are per call, so per state they are this many times smaller.
pub const BATCH_LANES: usize = 4;

/// How many states each benchmark cycles through (a power of two).
pub const STATES: usize = 64;

/// One input of every function: joint positions (rad), velocities, accelerations and torques.
#[derive(Clone, Copy, Debug)]
pub struct State<const N: usize> {
    pub q: [f64; N],
    pub qd: [f64; N],
    pub qdd: [f64; N],
    pub tau: [f64; N],
}

/// [`STATES`] random states, the same on every run: `q` in [−π, π], `qd` in [−2, 2] rad/s,
/// `qdd` in [−5, 5] rad/s², `tau` in [−5, 5] N·m.
pub fn states<const N: usize>() -> Vec<State<N>> {
    let mut rng = SmallRng::seed_from_u64(0x5eed_0000 + N as u64);
    let mut vector = |range: f64| -> [f64; N] { std::array::from_fn(|_| rng.gen_range(-range..=range)) };
    (0..STATES)
        .map(|_| State { q: vector(std::f64::consts::PI), qd: vector(2.0), qdd: vector(5.0), tau: vector(5.0) })
        .collect()
}

/// Runs implementations. `f` computes one function at one state; a driver calls it on
/// `states` in turn (the inputs vary between calls) and keeps its result from the optimiser.
pub trait Driver {
    fn run<const N: usize, R>(
        &mut self,
        implementation: &'static str,
        states: &[State<N>],
        f: impl FnMut(&State<N>) -> R,
    );
}

/// The cases' names, planar chains first.
pub fn cases() -> Vec<&'static str> {
    let mut names = Vec::new();
    macro_rules! push_name {
        ($module:ident, $name:literal, $description:literal, $names:expr) => {
            $names.push($name)
        };
    }
    for_each_case!(push_name, names);
    names
}

/// The description file of a case, the one all three engines read.
pub fn description(case: &str) -> Option<&'static str> {
    macro_rules! find_description {
        ($module:ident, $name:literal, $description:literal, $case:expr) => {
            if $case == $name {
                return Some($description);
            }
        };
    }
    for_each_case!(find_description, case);
    None
}

/// The numeric chain of a case, for the reference algorithms.
pub fn chain(case: &str) -> Option<Chain> {
    let description = description(case)?;
    match eomgen_codegen::load(Path::new(description)) {
        Ok(chain) => Some(chain),
        Err(error) => panic!("{error}"),
    }
}

/// The batch forms of module `$m` for `function`, if it has one: each call computes the next
/// [`BATCH_LANES`] states of `states` (a multiple of it) in one `*_batch` call.
macro_rules! run_batch {
    ($m:ident, $driver:expr, $function:expr, $states:expr) => {{
        let states = $states;
        let column = |pick: fn(&State<{ $m::DOF }>) -> [f64; $m::DOF]| states.iter().map(pick).collect::<Vec<_>>();
        let (q, qd, qdd, tau) = (column(|s| s.q), column(|s| s.qd), column(|s| s.qdd), column(|s| s.tau));
        let mut next = 0;
        let mut step = move || {
            let start = next;
            next = (next + BATCH_LANES) % states.len();
            start..start + BATCH_LANES
        };
        match $function {
            Generated::InverseDynamics => {
                let mut out = [[0.0; $m::DOF]; BATCH_LANES];
                $driver.run("eomgen_batch", states, |_| {
                    let k = step();
                    $m::inverse_dynamics_batch(&q[k.clone()], &qd[k.clone()], &qdd[k], &mut out).map(|()| out[0])
                })
            }
            Generated::ForwardDynamics => {
                let mut out = [[0.0; $m::DOF]; BATCH_LANES];
                $driver.run("eomgen_batch", states, |_| {
                    let k = step();
                    $m::forward_dynamics_batch(&q[k.clone()], &qd[k.clone()], &tau[k], &mut out).map(|()| out[0])
                })
            }
            Generated::MassMatrix => {
                let mut out = [[[0.0; $m::DOF]; $m::DOF]; BATCH_LANES];
                $driver.run("eomgen_batch", states, |_| {
                    let k = step();
                    $m::mass_matrix_batch(&q[k], &mut out).map(|()| out[0])
                })
            }
            Generated::ToolPose
            | Generated::Jacobian
            | Generated::Coriolis
            | Generated::Gravity
            | derivatives!()
            | not_compared!() => {}
        }
    }};
}

/// Hands every implementation of `function` for `case` to `driver`; `false` if there is no
/// such case, or `function` is a derivative and `case` not one of [`cases::DERIVATIVE_CASES`].
pub fn visit<D: Driver>(case: &str, function: Generated, driver: &mut D) -> bool {
    if DERIVATIVES.contains(&function) {
        return visit_derivatives(case, function, driver);
    }
    macro_rules! visit_case {
        ($module:ident, $name:literal, $description:literal, $case:expr, $function:expr, $driver:expr) => {
            if $case == $name {
                use cases::$module as m;
                let driver = $driver;
                let function: Generated = $function;
                let chain = chain($name).unwrap_or_else(|| unreachable!());
                let states = states::<{ m::DOF }>();
                let chain = &chain;
                match function {
                    Generated::ToolPose => driver.run("eomgen", &states, |s| m::tool_pose(&s.q)),
                    Generated::Jacobian => driver.run("eomgen", &states, |s| m::jacobian(&s.q)),
                    Generated::MassMatrix => {
                        driver.run("eomgen", &states, |s| m::mass_matrix(&s.q));
                        let parameters = m::standard_parameters();
                        driver.run("eomgen_with", &states, |s| m::mass_matrix_with(&s.q, &parameters));
                    }
                    Generated::Coriolis => driver.run("eomgen", &states, |s| m::coriolis(&s.q, &s.qd)),
                    Generated::Gravity => driver.run("eomgen", &states, |s| m::gravity(&s.q)),
                    Generated::InverseDynamics => {
                        driver.run("eomgen", &states, |s| m::inverse_dynamics(&s.q, &s.qd, &s.qdd));
                        let parameters = m::standard_parameters();
                        driver.run("eomgen_with", &states, |s| {
                            m::inverse_dynamics_with(&s.q, &s.qd, &s.qdd, &parameters)
                        });
                    }
                    Generated::ForwardDynamics => {
                        driver.run("eomgen", &states, |s| m::forward_dynamics(&s.q, &s.qd, &s.tau));
                        let parameters = m::standard_parameters();
                        driver.run("eomgen_with", &states, |s| {
                            m::forward_dynamics_with(&s.q, &s.qd, &s.tau, &parameters)
                        });
                    }
                    derivatives!() | not_compared!() => {}
                }
                const { assert!(m::LANES == BATCH_LANES) };
                run_batch!(m, driver, function, &states);
                if $name == "chain_n2" {
                    visit_textbook(function, driver);
                }
                match function {
                    Generated::ToolPose | Generated::Jacobian | Generated::MassMatrix | Generated::Gravity => {
                        run_casadi(driver, $name, function, &states, |s| [&s.q[..]])
                    }
                    Generated::Coriolis => run_casadi(driver, $name, function, &states, |s| [&s.q[..], &s.qd[..]]),
                    Generated::InverseDynamics => {
                        run_casadi(driver, $name, function, &states, |s| [&s.q[..], &s.qd[..], &s.qdd[..]])
                    }
                    Generated::ForwardDynamics => {
                        run_casadi(driver, $name, function, &states, |s| [&s.q[..], &s.qd[..], &s.tau[..]])
                    }
                    derivatives!() | not_compared!() => {}
                }
                run_pinocchio(driver, chain, function, &states);
                match function {
                    Generated::ToolPose => driver.run("reference", &states, |s| reference::tool_pose(chain, &s.q)),
                    Generated::Jacobian => driver.run("reference", &states, |s| reference::jacobian(chain, &s.q)),
                    Generated::MassMatrix => driver.run("reference", &states, |s| reference::mass_matrix(chain, &s.q)),
                    Generated::Coriolis => {
                        driver.run("reference", &states, |s| reference::coriolis(chain, &s.q, &s.qd))
                    }
                    Generated::Gravity => driver.run("reference", &states, |s| reference::gravity(chain, &s.q)),
                    Generated::InverseDynamics => {
                        driver.run("reference", &states, |s| reference::inverse_dynamics(chain, &s.q, &s.qd, &s.qdd))
                    }
                    Generated::ForwardDynamics => {
                        driver.run("reference", &states, |s| reference::forward_dynamics(chain, &s.q, &s.qd, &s.tau))
                    }
                    // The reference has no derivatives.
                    derivatives!() | not_compared!() => {}
                }
                return true;
            }
        };
    }
    for_each_case!(visit_case, case, function, driver);
    false
}

/// [`visit`] for one of [`DERIVATIVES`]: only the modules of [`cases::DERIVATIVE_CASES`] have them.
fn visit_derivatives<D: Driver>(case: &str, function: Generated, driver: &mut D) -> bool {
    macro_rules! visit_case {
        ($module:ident, $name:literal, $description:literal, $case:expr, $function:expr, $driver:expr) => {
            if $case == $name {
                use cases::$module as m;
                let driver = $driver;
                let function: Generated = $function;
                let chain = chain($name).unwrap_or_else(|| unreachable!());
                let states = states::<{ m::DOF }>();
                match function {
                    Generated::InverseDynamicsDerivatives => {
                        driver.run("eomgen", &states, |s| m::inverse_dynamics_derivatives(&s.q, &s.qd, &s.qdd));
                        run_casadi(driver, $name, function, &states, |s| [&s.q[..], &s.qd[..], &s.qdd[..]]);
                    }
                    Generated::ForwardDynamicsDerivatives => {
                        driver.run("eomgen", &states, |s| m::forward_dynamics_derivatives(&s.q, &s.qd, &s.tau));
                        run_casadi(driver, $name, function, &states, |s| [&s.q[..], &s.qd[..], &s.tau[..]]);
                    }
                    Generated::ToolPose
                    | Generated::Jacobian
                    | Generated::MassMatrix
                    | Generated::Coriolis
                    | Generated::Gravity
                    | Generated::InverseDynamics
                    | Generated::ForwardDynamics
                    | not_compared!() => return false,
                }
                run_pinocchio(driver, &chain, function, &states);
                return true;
            }
        };
    }
    for_each_derivative_case!(visit_case, case, function, driver);
    false
}

/// The textbook two-link formula, for the functions it has.
fn visit_textbook<D: Driver>(function: Generated, driver: &mut D) {
    let states = states::<2>();
    match function {
        Generated::MassMatrix => driver.run("textbook", &states, |s| textbook::mass_matrix(&s.q)),
        Generated::Coriolis => driver.run("textbook", &states, |s| textbook::coriolis(&s.q, &s.qd)),
        Generated::Gravity => driver.run("textbook", &states, |s| textbook::gravity(&s.q)),
        Generated::InverseDynamics => {
            driver.run("textbook", &states, |s| textbook::inverse_dynamics(&s.q, &s.qd, &s.qdd))
        }
        Generated::ToolPose | Generated::Jacobian | Generated::ForwardDynamics | derivatives!() | not_compared!() => {}
    }
}

/// Both CasADi forms of `function`, if exported: the Newton–Euler one first.
fn run_casadi<D: Driver, const N: usize, const K: usize>(
    driver: &mut D,
    case: &str,
    function: Generated,
    states: &[State<N>],
    inputs: fn(&State<N>) -> [&[f64]; K],
) {
    for (form, implementation) in [("ne", "casadi_ne"), ("ad", "casadi_ad")] {
        if let Some(exported) = casadi::find(case, function.name(), form) {
            let mut evaluator = casadi::Evaluator::new(exported, N);
            driver.run(implementation, states, |s| {
                std::hint::black_box(evaluator.call(&inputs(s)));
            });
        }
    }
}

/// Pinocchio's algorithm for `function`, if it has one: RNEA, CRBA, ABA or the derivatives of
/// RNEA and ABA (without friction, which Pinocchio does not model).
fn run_pinocchio<D: Driver, const N: usize>(driver: &mut D, chain: &Chain, function: Generated, states: &[State<N>]) {
    let mut output = [0.0; N];
    let [mut by_q, mut by_qd, mut by_tau] = [(); 3].map(|()| vec![0.0; N * N]);
    match function {
        Generated::InverseDynamicsDerivatives => {
            let mut model = eomgen_pinocchio::Model::new(chain);
            driver.run("pinocchio", states, |s| {
                model.rnea_derivatives(&s.q, &s.qd, &s.qdd, &mut by_q, &mut by_qd);
                std::hint::black_box((&by_q, &by_qd));
            });
        }
        Generated::ForwardDynamicsDerivatives => {
            let mut model = eomgen_pinocchio::Model::new(chain);
            driver.run("pinocchio", states, |s| {
                model.aba_derivatives(&s.q, &s.qd, &s.tau, &mut by_q, &mut by_qd, &mut by_tau);
                std::hint::black_box((&by_q, &by_qd, &by_tau));
            });
        }
        Generated::InverseDynamics => {
            let mut model = eomgen_pinocchio::Model::new(chain);
            driver.run("pinocchio", states, |s| {
                model.rnea(&s.q, &s.qd, &s.qdd, &mut output);
                output
            });
        }
        Generated::MassMatrix => {
            let mut model = eomgen_pinocchio::Model::new(chain);
            let mut m = vec![0.0; N * N];
            driver.run("pinocchio", states, |s| {
                model.crba(&s.q, &mut m);
                std::hint::black_box(&m);
            });
        }
        Generated::ForwardDynamics => {
            let mut model = eomgen_pinocchio::Model::new(chain);
            driver.run("pinocchio", states, |s| {
                model.aba(&s.q, &s.qd, &s.tau, &mut output);
                output
            });
        }
        Generated::ToolPose | Generated::Jacobian | Generated::Coriolis | Generated::Gravity | not_compared!() => {}
    }
}
