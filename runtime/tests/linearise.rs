//! The linearisation and its zero-order-hold discretisation against systems whose exponential
//! is known in closed form.

use approx::assert_relative_eq;
use eomgen_runtime::integrate::State;
use eomgen_runtime::linearise::{Linear, linearise};
use eomgen_runtime::{Derivatives, JointMatrix};

/// `q̈ = −k q − c q̇ + τ / m` for one joint: a mass on a spring and damper.
struct Oscillator;

const STIFFNESS: f64 = 400.0;
const DAMPING: f64 = 4.0;
const MASS: f64 = 2.0;

impl Derivatives<1> for Oscillator {
    fn inverse_dynamics_derivatives(
        _: &[f64; 1],
        _: &[f64; 1],
        _: &[f64; 1],
    ) -> (JointMatrix<f64, 1>, JointMatrix<f64, 1>) {
        ([[MASS * STIFFNESS]], [[MASS * DAMPING]])
    }
    fn forward_dynamics_derivatives(
        _: &[f64; 1],
        _: &[f64; 1],
        _: &[f64; 1],
    ) -> (JointMatrix<f64, 1>, JointMatrix<f64, 1>, JointMatrix<f64, 1>) {
        ([[-STIFFNESS]], [[-DAMPING]], [[1.0 / MASS]])
    }
}

/// Two free masses (`q̈ = τ / m`): the double integrator, whose `A` is nilpotent.
struct Free;

impl Derivatives<2> for Free {
    fn inverse_dynamics_derivatives(
        _: &[f64; 2],
        _: &[f64; 2],
        _: &[f64; 2],
    ) -> (JointMatrix<f64, 2>, JointMatrix<f64, 2>) {
        ([[0.0; 2]; 2], [[0.0; 2]; 2])
    }
    fn forward_dynamics_derivatives(
        _: &[f64; 2],
        _: &[f64; 2],
        _: &[f64; 2],
    ) -> (JointMatrix<f64, 2>, JointMatrix<f64, 2>, JointMatrix<f64, 2>) {
        ([[0.0; 2]; 2], [[0.0; 2]; 2], [[1.0, 0.0], [0.0, 0.5]])
    }
}

#[test]
fn the_state_matrix_stacks_velocities_over_the_forward_dynamics_derivatives() {
    let linear: Linear<1, 2> = linearise(Oscillator, &State::at_rest([0.1]), &[0.0]);
    assert_eq!(linear.a, [[0.0, 1.0], [-STIFFNESS, -DAMPING]]);
    assert_eq!(linear.b, [[0.0], [1.0 / MASS]]);
    let free: Linear<2, 4> = linearise(Free, &State::at_rest([0.0; 2]), &[0.0; 2]);
    assert_eq!(free.a[0], [0.0, 0.0, 1.0, 0.0]);
    assert_eq!(free.a[1], [0.0, 0.0, 0.0, 1.0]);
    assert_eq!(free.b, [[0.0, 0.0], [0.0, 0.0], [1.0, 0.0], [0.0, 0.5]]);
}

/// The double integrator sampled: `A_d = [[I, h I], [0, I]]`, `B_d = [[h²/2 M⁻¹], [h M⁻¹]]`, at
/// periods from a fast loop's to ones that need many doublings.
#[test]
fn the_double_integrator_samples_exactly() {
    let free: Linear<2, 4> = linearise(Free, &State::at_rest([0.0; 2]), &[0.0; 2]);
    for h in [1e-4, 1e-3, 0.02, 1.0, 50.0] {
        let sampled = free.discretise(h);
        let expected_a = [[1.0, 0.0, h, 0.0], [0.0, 1.0, 0.0, h], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
        let expected_b = [[h * h / 2.0, 0.0], [0.0, h * h / 4.0], [h, 0.0], [0.0, h / 2.0]];
        for (got, expected) in sampled.a.iter().flatten().zip(expected_a.iter().flatten()) {
            assert_relative_eq!(got, expected, max_relative = 1e-14, epsilon = 1e-15 * h.max(1.0));
        }
        for (got, expected) in sampled.b.iter().flatten().zip(expected_b.iter().flatten()) {
            assert_relative_eq!(got, expected, max_relative = 1e-14, epsilon = 1e-15 * (h * h).max(1.0));
        }
    }
}

/// The damped oscillator sampled, against its closed form: with `ω_d = √(k − (c/2)²)`,
/// `e^{A t} = e^{−c t / 2} [[cos + (c/2) sin/ω_d, sin/ω_d], [−k sin/ω_d, cos − (c/2) sin/ω_d]]`
/// (`cos`, `sin` of `ω_d t`), and `B_d = A⁻¹ (A_d − I) B` as `A` is invertible.
#[test]
fn the_damped_oscillator_samples_as_its_closed_form() {
    let linear: Linear<1, 2> = linearise(Oscillator, &State::at_rest([0.0]), &[0.0]);
    let omega = (STIFFNESS - DAMPING * DAMPING / 4.0).sqrt();
    let mut worst = 0f64;
    for h in [1e-3, 1e-2, 0.1, 0.5, 3.0] {
        let (s, c, decay) = ((omega * h).sin(), (omega * h).cos(), (-DAMPING * h / 2.0).exp());
        let half = DAMPING / 2.0;
        let expected_a = [
            [decay * (c + half * s / omega), decay * s / omega],
            [-decay * STIFFNESS * s / omega, decay * (c - half * s / omega)],
        ];
        // A⁻¹ = [[−c/k, −1/k], [1, 0]]; (A_d − I) B is its second column over m.
        let column = [expected_a[0][1] / MASS, (expected_a[1][1] - 1.0) / MASS];
        let expected_b = [-DAMPING / STIFFNESS * column[0] - column[1] / STIFFNESS, column[0]];
        let sampled = linear.discretise(h);
        for (got, expected) in sampled.a.iter().flatten().zip(expected_a.iter().flatten()) {
            worst = worst.max((got - expected).abs());
            assert_relative_eq!(got, expected, max_relative = 1e-12, epsilon = 1e-13);
        }
        for (got, expected) in sampled.b.iter().map(|row| row[0]).zip(expected_b) {
            worst = worst.max((got - expected).abs());
            assert_relative_eq!(got, expected, max_relative = 1e-12, epsilon = 1e-15);
        }
    }
    println!("damped oscillator, zero-order hold against its closed form: worst error {worst:.2e}");
}

/// A system that is not finite gives numbers that are not finite, and returns.
#[test]
fn a_non_finite_system_gives_non_finite_matrices() {
    let linear = Linear::<1, 2> { a: [[0.0, 1.0], [f64::INFINITY, 0.0]], b: [[0.0], [1.0]] };
    let sampled = linear.discretise(1e-3);
    assert!(sampled.a.iter().flatten().any(|x| !x.is_finite()));
}
