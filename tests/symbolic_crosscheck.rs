//! The derivation itself against the reference, on random chains: every function eomgen emits,
//! evaluated from the very expression graphs it is rendered from (`eval --method symbolic`'s
//! library path), against the generic FK / RNEA / CRBA of the runtime.

mod common;

use common::{ReferenceCheck, Worst, random_chain, random_spatial_chain, random_state, to_toml, tool_wrench};
use eomgen_codegen::internal::Symbolic;
use eomgen_runtime::chain::Chain;
use eomgen_runtime::reference;
use rand::SeedableRng;
use rand::rngs::SmallRng;

const CHAINS: usize = 250;
const SPATIAL_CHAINS: usize = 200;
const STATES: usize = 8;
const TOLERANCE: f64 = 1e-10;

/// Every function of `chains`, derived and evaluated at random states, against the reference.
fn check_derivation(mut chains: impl FnMut(&mut SmallRng) -> Chain, seed: u64, count: usize) {
    let mut rng = SmallRng::seed_from_u64(seed);
    let mut against_reference = ReferenceCheck::default();
    for _ in 0..count {
        let chain = chains(&mut rng);
        let symbolic = Symbolic::new(&chain);
        for _ in 0..STATES {
            let (q, qd, qdd) = random_state(&mut rng, chain.dof());
            let case = || format!("{}\nq = {q:?}\nqd = {qd:?}\nqdd = {qdd:?}", to_toml(&chain));
            against_reference.record_all(
                &chain,
                (&q, &qd, &qdd),
                &|entry, q, qd, third| symbolic.call_loaded(entry, q, qd, third, &tool_wrench()),
                case,
            );
        }
    }
    against_reference.finish();
}

#[test]
fn derived_equations_match_the_reference_on_random_chains() {
    check_derivation(random_chain, 0x5eed_0003, CHAINS);
}

/// The spatial API's recursive algorithms (frames composed, `M` by composite rigid bodies, `C`
/// by differentiating `M`'s graph, the Newton–Euler torques) on random spatial chains of 1 to 7
/// rows: every row kind, both conventions, payloads on fixed rows, full inertia tensors.
#[test]
fn derived_equations_match_the_reference_on_random_spatial_chains() {
    check_derivation(random_spatial_chain, 0x5eed_0007, SPATIAL_CHAINS);
}

#[test]
fn both_torque_formulations_match_the_reference_on_random_chains() {
    use eomgen_codegen::internal::Model;
    use eomgen_codegen::internal::{Arg, Form, Generated, Inputs};
    let mut rng = SmallRng::seed_from_u64(0x5eed_0006);
    let mut worst = [
        Worst::new("inverse_dynamics, Lagrange closed form", TOLERANCE),
        Worst::new("inverse_dynamics, unrolled Newton–Euler", TOLERANCE),
        Worst::new("forward_dynamics, Lagrange bias", 1e-8),
        Worst::new("forward_dynamics, Newton–Euler bias", 1e-8),
        Worst::new("coriolis, Lagrange closed form", TOLERANCE),
        Worst::new("coriolis, unrolled Newton–Euler", TOLERANCE),
        Worst::new("inverse_dynamics_loaded, Lagrange closed form", TOLERANCE),
        Worst::new("inverse_dynamics_loaded, unrolled Newton–Euler", TOLERANCE),
    ];
    for _ in 0..CHAINS {
        let chain = random_chain(&mut rng);
        let model = Model::derive(&chain);
        let forms = [Form::Lagrange, Form::NewtonEuler];
        let [inverse, forward, coriolis, loaded] = [
            Generated::InverseDynamics,
            Generated::ForwardDynamics,
            Generated::Coriolis,
            Generated::InverseDynamicsLoaded,
        ]
        .map(|entry| forms.map(|form| entry.lower_in(&model, form).expect("two formulations")));
        let wrench = tool_wrench();
        for _ in 0..STATES {
            let (q, qd, qdd) = random_state(&mut rng, chain.dof());
            let case = || format!("{}\nq = {q:?}\nqd = {qd:?}\nqdd = {qdd:?}", to_toml(&chain));
            let tau = reference::inverse_dynamics(&chain, &q, &qd, &qdd);
            for k in 0..2 {
                let (motion, pushed) =
                    ([(Arg::Q, &q[..]), (Arg::Qd, &qd), (Arg::Qdd, &qdd)], [(Arg::Tau, tau.as_slice())]);
                worst[k].record(&inverse[k].eval(Inputs(&motion)), tau.as_slice(), case);
                let state = [motion[0], motion[1], pushed[0]];
                worst[2 + k].record(&forward[k].eval(Inputs(&state)), &qdd, case);
                let expected = reference::coriolis(&chain, &q, &qd);
                worst[4 + k].record(&coriolis[k].eval(Inputs(&motion[..2])), expected.as_slice(), case);
                let against = [motion[0], motion[1], motion[2], (Arg::ToolWrench, &wrench[..])];
                let expected = reference::inverse_dynamics_loaded(&chain, &q, &qd, &qdd, &wrench);
                worst[6 + k].record(&loaded[k].eval(Inputs(&against)), expected.as_slice(), case);
            }
        }
    }
    for w in worst {
        w.finish();
    }
}

/// Every formulation of the two derivative entries, not only the one a module keeps, against
/// the reference's derivatives (its RNEA on dual numbers): the graph differentiated by `q` and
/// `q̇` (Lagrange closed form, unrolled Newton–Euler) and `∂τ/∂q̇ = 2C + diag(viscous)` from
/// `M`'s Christoffel symbols (unrolled recursion), and that with `∂τ/∂q` along each joint's
/// direction in loops (evaluated one direction at a time, as the loops run), on random planar
/// and spatial chains with friction and armature.
#[test]
fn every_derivative_formulation_matches_the_reference() {
    use eomgen_codegen::internal::Model;
    use eomgen_codegen::internal::{Arg, Form, Generated, Inputs};
    let mut rng = SmallRng::seed_from_u64(0xc4_215f);
    let mut worst = [
        "inverse_dynamics_derivatives, Lagrange closed form",
        "inverse_dynamics_derivatives, unrolled Newton–Euler",
        "inverse_dynamics_derivatives, unrolled recursion (2C)",
        "inverse_dynamics_derivatives, recursion in loops over the directions",
        "forward_dynamics_derivatives, Lagrange closed form",
        "forward_dynamics_derivatives, unrolled Newton–Euler",
        "forward_dynamics_derivatives, unrolled recursion (2C)",
        "forward_dynamics_derivatives, recursion in loops over the directions",
    ]
    .map(|check| Worst::new(check, if check.starts_with("inverse") { TOLERANCE } else { 1e-9 }));
    let chains = (0..40).map(|k| if k % 2 == 0 { random_chain(&mut rng) } else { random_spatial_chain(&mut rng) });
    for chain in chains.collect::<Vec<_>>() {
        let model = Model::derive(&chain);
        for _ in 0..4 {
            let (q, qd, qdd) = random_state(&mut rng, chain.dof());
            let case = || format!("{}\nq = {q:?}\nqd = {qd:?}\nqdd = {qdd:?}", to_toml(&chain));
            let (by_q, by_qd) = reference::inverse_dynamics_derivatives(&chain, &q, &qd, &qdd);
            let inverse: Vec<f64> = by_q.transpose().iter().chain(by_qd.transpose().iter()).copied().collect();
            let tau = reference::inverse_dynamics(&chain, &q, &qd, &qdd);
            let (dq, dqd, m_inv) =
                reference::forward_dynamics_derivatives(&chain, &q, &qd, tau.as_slice()).expect("M is definite");
            let forward: Vec<f64> = [dq, dqd, m_inv]
                .iter()
                .flat_map(|matrix| matrix.transpose().iter().copied().collect::<Vec<_>>())
                .collect();
            let forms = [Form::Lagrange, Form::NewtonEuler, Form::Recursive, Form::Loops];
            for (k, form) in forms.into_iter().enumerate() {
                let motion = [(Arg::Q, &q[..]), (Arg::Qd, &qd), (Arg::Qdd, &qdd)];
                if let Some(function) = Generated::InverseDynamicsDerivatives.lower_in(&model, form) {
                    worst[k].record(&function.eval(Inputs(&motion)), &inverse, case);
                }
                let pushed = [(Arg::Q, &q[..]), (Arg::Qd, &qd), (Arg::Tau, tau.as_slice())];
                if let Some(function) = Generated::ForwardDynamicsDerivatives.lower_in(&model, form) {
                    worst[forms.len() + k].record(&function.eval(Inputs(&pushed)), &forward, case);
                }
            }
        }
    }
    for w in worst {
        w.finish();
    }
}
