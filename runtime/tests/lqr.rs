//! The discrete-time LQR against the scalar Riccati equation's closed form, against the Riccati
//! recursion iterated to its fixed point (an independent algorithm, on nalgebra) on random
//! systems, with the closed loop's spectral radius below 1; and its errors.

#[allow(dead_code, reason = "the doc examples' robot carries a `main` checking its own trait implementation")]
mod doc {
    include!("../doc/pendulum.rs");
}

use doc::Pendulum;
use eomgen_runtime::lqr::{Lqr, RiccatiError, dare, hold};
use nalgebra::{DMatrix, SMatrix};
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};

/// The closed loop `A − B K`'s largest eigenvalue modulus (below 1: stable).
fn spectral_radius<const S: usize, const M: usize>(a: &[[f64; S]; S], b: &[[f64; M]; S], lqr: &Lqr<S, M>) -> f64 {
    let a = SMatrix::<f64, S, S>::from_fn(|i, j| a[i][j]);
    let b = SMatrix::<f64, S, M>::from_fn(|i, j| b[i][j]);
    let k = SMatrix::<f64, M, S>::from_fn(|i, j| lqr.gain[i][j]);
    let closed = DMatrix::from_column_slice(S, S, (a - b * k).as_slice());
    closed.complex_eigenvalues().iter().map(|e| e.norm()).fold(0.0, f64::max)
}

/// `x[k+1] = a x + b u`, weights `q`, `r`: `P` is the positive root of
/// `b² P² + ((1 − a²) r − b² q) P − q r = 0`, and `K = a b P / (r + b² P)`.
#[test]
fn a_scalar_system_has_the_closed_form_solution() {
    for (a, b, q, r) in [(1.2, 0.5, 2.0, 0.3), (0.9, 1.0, 1.0, 1.0), (-3.0, 0.1, 0.5, 2.0), (1.0, 1.0, 1.0, 1e-3_f64)] {
        let linear = (1.0 - a * a) * r - b * b * q;
        let p = (-linear + (linear * linear + 4.0 * b * b * q * r).sqrt()) / (2.0 * b * b);
        let k = a * b * p / (r + b * b * p);
        let lqr = dare(&[[a]], &[[b]], &[[q]], &[[r]]).unwrap_or_else(|e| panic!("{e}"));
        approx::assert_relative_eq!(lqr.cost[0][0], p, max_relative = 1e-13);
        approx::assert_relative_eq!(lqr.gain[0][0], k, max_relative = 1e-13);
        assert!(lqr.residual < 1e-14, "residual {:e}", lqr.residual);
        assert!((a - b * k).abs() < 1.0, "closed loop {a} - {b} {k} unstable");
        println!(
            "scalar a = {a}: P {:.15e} against {p:.15e}, {} doublings, residual {:.1e}",
            lqr.cost[0][0], lqr.doublings, lqr.residual
        );
    }
}

/// `P` by the Riccati recursion `P ← Q + Aᵀ P A − Aᵀ P B (R + Bᵀ P B)⁻¹ Bᵀ P A` from `P = Q`,
/// run until it stops moving: linear convergence, where the doubling is quadratic.
fn riccati_by_recursion(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>) -> DMatrix<f64> {
    let mut p = q.clone();
    for _ in 0..100_000 {
        let inner = (r + b.transpose() * &p * b).try_inverse().expect("R + Bᵀ P B is invertible");
        let next = q + a.transpose() * &p * a - a.transpose() * &p * b * inner * b.transpose() * &p * a;
        let change = (&next - &p).amax() / next.amax();
        p = next;
        if change < 1e-16 {
            break;
        }
    }
    p
}

#[test]
fn random_systems_agree_with_the_riccati_recursion_and_are_stabilised() {
    const S: usize = 4;
    const M: usize = 2;
    let mut rng = SmallRng::seed_from_u64(0x5eed_0a11);
    let mut worst: f64 = 0.0;
    for _ in 0..40 {
        let a: [[f64; S]; S] = core::array::from_fn(|_| core::array::from_fn(|_| rng.gen_range(-1.5..1.5)));
        let b: [[f64; M]; S] = core::array::from_fn(|_| core::array::from_fn(|_| rng.gen_range(-1.0..1.0)));
        // Q = Cᵀ C + 0.01 I, R = Dᵀ D + 0.1 I: symmetric, positive definite.
        let c = DMatrix::from_fn(S, S, |_, _| rng.gen_range(-1.0..1.0));
        let d = DMatrix::from_fn(M, M, |_, _| rng.gen_range(-1.0..1.0));
        let q_matrix = c.transpose() * &c + DMatrix::identity(S, S) * 0.01;
        let r_matrix = d.transpose() * &d + DMatrix::identity(M, M) * 0.1;
        let q: [[f64; S]; S] = core::array::from_fn(|i| core::array::from_fn(|j| q_matrix[(i, j)]));
        let r: [[f64; M]; M] = core::array::from_fn(|i| core::array::from_fn(|j| r_matrix[(i, j)]));
        let lqr = dare(&a, &b, &q, &r).unwrap_or_else(|e| panic!("{e}"));
        let expected = riccati_by_recursion(
            &DMatrix::from_fn(S, S, |i, j| a[i][j]),
            &DMatrix::from_fn(S, M, |i, j| b[i][j]),
            &q_matrix,
            &r_matrix,
        );
        for i in 0..S {
            for j in 0..S {
                approx::assert_relative_eq!(
                    lqr.cost[i][j],
                    expected[(i, j)],
                    epsilon = 1e-9 * expected.amax(),
                    max_relative = 1e-9
                );
                worst = worst.max((lqr.cost[i][j] - expected[(i, j)]).abs() / expected.amax());
            }
        }
        assert!(lqr.residual < 1e-12, "residual {:e}", lqr.residual);
        let radius = spectral_radius(&a, &b, &lqr);
        assert!(radius < 1.0, "closed loop unstable: spectral radius {radius}");
    }
    println!("40 random 4-state, 2-input systems: worst |P − recursion| / |P| {worst:.1e}, every closed loop stable");
}

#[test]
fn an_unreachable_unstable_mode_and_a_singular_input_weight_are_errors() {
    // The first state grows by 2 per step and no input reaches it.
    let (a, b) = ([[2.0, 0.0], [0.0, 0.5]], [[0.0], [1.0]]);
    let identity = [[1.0, 0.0], [0.0, 1.0]];
    let error = dare(&a, &b, &identity, &[[1.0]]).expect_err("not stabilisable");
    assert!(matches!(error, RiccatiError::NoConvergence { .. }), "{error:?}");
    assert!(error.to_string().contains("stabilisable"), "{error}");
    let error = dare(&[[0.5]], &[[1.0]], &[[1.0]], &[[0.0]]).expect_err("R = 0");
    assert_eq!(error, RiccatiError::Singular);
    assert!(error.to_string().contains("R positive definite"), "{error}");
}

/// The pendulum of the doc examples held upright (q = π/2, where it falls without control) at
/// 1 kHz: the closed loop is stable, and `hold` is `dare` on the sampled linearisation.
#[test]
fn hold_stabilises_the_upright_pendulum() {
    let upright = [core::f64::consts::FRAC_PI_2];
    let lqr = hold(Pendulum, &upright, &[100.0, 1.0], &[0.01], 1e-3).unwrap_or_else(|e| panic!("{e}"));
    let continuous: eomgen_runtime::linearise::Linear<1, 2> = eomgen_runtime::linearise::linearise(
        Pendulum,
        &eomgen_runtime::integrate::State::at_rest(upright),
        &<Pendulum as eomgen_runtime::Dynamics<1>>::gravity(&upright),
    );
    let sampled = continuous.discretise(1e-3);
    let by_hand = dare(&sampled.a, &sampled.b, &[[100.0, 0.0], [0.0, 1.0]], &[[0.01]]).unwrap();
    assert_eq!(lqr, by_hand);
    let radius = spectral_radius(&sampled.a, &sampled.b, &lqr);
    assert!(radius < 1.0, "upright pendulum not stabilised: {radius}");
    // Falling forward (q above π/2) is met by a torque pushing it back.
    assert!(lqr.gain[0][0] > 0.0 && lqr.gain[0][1] > 0.0, "{:?}", lqr.gain);
    println!("upright pendulum at 1 kHz: K = {:?}, closed-loop spectral radius {radius:.6}", lqr.gain[0]);
}
