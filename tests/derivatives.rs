//! The derivatives of the dynamics (`inverse_dynamics_derivatives`, `forward_dynamics_derivatives`)
//! against central differences of the derived `inverse_dynamics` and `forward_dynamics` at
//! shrinking steps: the differences' error must fall as h², which says the derivatives are the
//! functions' own and not merely close to them. On random planar and spatial chains and the
//! bundled robots. And the reference's own derivatives (its RNEA on dual numbers), which the
//! cross-checks compare the generated ones with, against central differences of the reference's
//! torques. The comparisons with CasADi's automatic differentiation are in its cross-check.

mod common;

use common::{central_differences_by, random_and_bundled_chains, random_state};
use eomgen_codegen::internal::{Generated, Symbolic};
use eomgen_runtime::chain::Chain;
use rand::SeedableRng;
use rand::rngs::SmallRng;

const SEED: u64 = 0xde21_0a7e;
const CHAINS: usize = 20;
/// The two steps compared: the error at the larger must be about 4 times that at the smaller.
const STEPS: [f64; 2] = [2e-2, 1e-2];

/// The chains checked: random planar and spatial ones, then the bundled robots.
fn chains() -> Vec<Chain> {
    random_and_bundled_chains(SEED, CHAINS)
}

/// The central differences of `f` at `x` with step `h`, `∂fᵢ/∂xⱼ` row-major.
fn differences(x: &[f64], h: f64, f: impl Fn(&[f64]) -> Vec<f64>) -> Vec<f64> {
    central_differences_by(x, |_| h, f)
}

/// The largest error of `approximate` against `exact`, relative to the largest of `exact` (or 1).
fn error(approximate: &[f64], exact: &[f64]) -> f64 {
    let scale = exact.iter().fold(1f64, |m, x| m.max(x.abs()));
    approximate.iter().zip(exact).map(|(a, e)| (a - e).abs()).fold(0.0, f64::max) / scale
}

/// Per chain, the differences' errors at the two [`STEPS`] for each derivative.
fn errors(chain: &Chain, rng: &mut SmallRng) -> Vec<(&'static str, [f64; 2])> {
    let entries = [
        Generated::InverseDynamics,
        Generated::InverseDynamicsDerivatives,
        Generated::ForwardDynamics,
        Generated::ForwardDynamicsDerivatives,
    ];
    let symbolic = Symbolic::of(chain, entries);
    let n = chain.dof();
    let (q, mut qd, qdd) = random_state(rng, n);
    // Away from q̇ = 0, where Coulomb friction jumps and no difference converges.
    for v in &mut qd {
        *v = v.signum() * v.abs().max(0.2);
    }
    let tau = symbolic.call(Generated::InverseDynamics, &q, &qd, &qdd);
    let id = symbolic.call(Generated::InverseDynamicsDerivatives, &q, &qd, &qdd);
    let fd = symbolic.call(Generated::ForwardDynamicsDerivatives, &q, &qd, &tau);
    let block = |all: &[f64], k: usize| all[k * n * n..(k + 1) * n * n].to_vec();
    let torques = |q: &[f64], qd: &[f64]| symbolic.call(Generated::InverseDynamics, q, qd, &qdd);
    let accelerations = |q: &[f64], qd: &[f64], tau: &[f64]| symbolic.call(Generated::ForwardDynamics, q, qd, tau);
    let at = |h: f64| {
        [
            error(&differences(&q, h, |x| torques(x, &qd)), &block(&id, 0)),
            error(&differences(&qd, h, |x| torques(&q, x)), &block(&id, 1)),
            error(&differences(&q, h, |x| accelerations(x, &qd, &tau)), &block(&fd, 0)),
            error(&differences(&qd, h, |x| accelerations(&q, x, &tau)), &block(&fd, 1)),
            error(&differences(&tau, h, |x| accelerations(&q, &qd, x)), &block(&fd, 2)),
        ]
    };
    let (large, small) = (at(STEPS[0]), at(STEPS[1]));
    ["∂τ/∂q", "∂τ/∂q̇", "∂q̈/∂q", "∂q̈/∂q̇", "∂q̈/∂τ"]
        .into_iter()
        .zip(large.into_iter().zip(small))
        .map(|(name, (l, s))| (name, [l, s]))
        .collect()
}

#[test]
fn central_differences_converge_to_the_derivatives_as_the_step_squared() {
    let mut rng = SmallRng::seed_from_u64(SEED ^ 1);
    let (mut orders, mut exact) = (Vec::new(), 0usize);
    for chain in chains() {
        for (name, [large, small]) in errors(&chain, &mut rng) {
            // Central differences are exact for a quadratic: τ and q̈ are quadratic in q̇ and q̈
            // linear in τ, so only ∂τ/∂q and ∂q̈/∂q have an error to converge; the others must
            // match to rounding at both steps.
            if large < 1e-9 {
                assert!(small < 1e-9, "{}: {name}: {small:e} at the smaller step, {large:e} at the larger", chain.name);
                exact += 1;
                continue;
            }
            let order = (large / small).log2();
            assert!(
                order > 1.7 && order < 2.3,
                "{}: {name}: error {large:e} then {small:e}, order {order:.2}",
                chain.name
            );
            orders.push(order);
        }
    }
    orders.sort_by(f64::total_cmp);
    let (lowest, highest, median) = (orders[0], orders[orders.len() - 1], orders[orders.len() / 2]);
    println!(
        "central differences: observed order {median:.3} (median of {}, from {lowest:.3} to {highest:.3}); {exact} derivatives differenced exactly",
        orders.len()
    );
    // ∂τ/∂q and ∂q̈/∂q of (almost) every chain.
    assert!(orders.len() > 80, "too few derivatives with a measurable truncation error: {}", orders.len());
}

/// The reference's derivatives by dual numbers are its own torques' derivatives: central
/// differences of `reference::inverse_dynamics` (step `1e-6 max(1, |x|)`, error `h²/6 τ‴` and
/// `ε τ / h`, both below 1e-8 of the torques' size) agree with them, and the forward dynamics'
/// with `−M⁻¹ ∂τ/∂x` by the same differences.
#[test]
fn the_reference_derivatives_are_its_torques_derivatives() {
    use eomgen_runtime::reference;
    let mut rng = SmallRng::seed_from_u64(SEED ^ 2);
    let mut worst: f64 = 0.0;
    for chain in chains() {
        let n = chain.dof();
        let (q, mut qd, qdd) = random_state(&mut rng, n);
        for v in &mut qd {
            *v = v.signum() * v.abs().max(0.2);
        }
        let torques = |q: &[f64], qd: &[f64]| reference::inverse_dynamics(&chain, q, qd, &qdd).as_slice().to_vec();
        let step = |x: f64| 1e-6 * x.abs().max(1.0);
        let row_major = |m: &nalgebra::DMatrix<f64>| m.transpose().as_slice().to_vec();
        let (by_q, by_qd) = reference::inverse_dynamics_derivatives(&chain, &q, &qd, &qdd);
        let by_q_error = error(&central_differences_by(&q, step, |x| torques(x, &qd)), &row_major(&by_q));
        let by_qd_error = error(&central_differences_by(&qd, step, |x| torques(&q, x)), &row_major(&by_qd));
        assert!(by_q_error < 1e-7 && by_qd_error < 1e-7, "{}: ∂τ/∂q {by_q_error:e}, ∂τ/∂q̇ {by_qd_error:e}", chain.name);
        let tau = reference::inverse_dynamics(&chain, &q, &qd, &qdd);
        let (fd_by_q, _, inverse_mass) =
            reference::forward_dynamics_derivatives(&chain, &q, &qd, tau.as_slice()).expect("M is positive definite");
        let accelerations =
            |x: &[f64]| reference::forward_dynamics(&chain, x, &qd, tau.as_slice()).unwrap().as_slice().to_vec();
        let fd_error = error(&central_differences_by(&q, step, accelerations), &row_major(&fd_by_q));
        let identity = row_major(&(&inverse_mass * reference::mass_matrix(&chain, &q)));
        let identity_error = error(&identity, &row_major(&nalgebra::DMatrix::identity(n, n)));
        assert!(
            fd_error < 1e-6 && identity_error < 1e-10,
            "{}: ∂q̈/∂q {fd_error:e}, M⁻¹ M − I {identity_error:e}",
            chain.name
        );
        worst = worst.max(by_q_error).max(by_qd_error).max(fd_error);
    }
    println!("reference derivatives by dual numbers against its central differences: worst {worst:.1e}");
}
