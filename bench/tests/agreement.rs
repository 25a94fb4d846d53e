//! The compared implementations agree before anyone times them: CasADi's C against the
//! reference on every case (its derivatives, which the reference has not, against the generated
//! ones, themselves checked against CasADi's AD, Pinocchio and finite differences in the
//! workspace's tests), the textbook formula against the generated `chain_n2`.

use eomgen_bench::for_each_derivative_case;
use eomgen_bench::{DERIVATIVES, Driver, FUNCTIONS, State, casadi, cases, chain, compared, states, textbook, visit};
use eomgen_codegen::internal::Generated;
use eomgen_runtime::reference;
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};

/// `|a − e| / max(1, |a|, |e|)`, the measure of the workspace's cross-checks.
fn error(actual: f64, expected: f64) -> f64 {
    (actual - expected).abs() / 1f64.max(actual.abs()).max(expected.abs())
}

fn assert_close(what: &str, actual: &[f64], expected: &[f64]) {
    assert_eq!(actual.len(), expected.len(), "{what}: lengths differ");
    let worst = actual.iter().zip(expected).map(|(&a, &e)| error(a, e)).fold(0.0, f64::max);
    assert!(worst < 1e-9, "{what}: worst error {worst:e}\n  actual   {actual:?}\n  expected {expected:?}");
}

#[test]
fn casadi_agrees_with_the_reference() {
    let mut checked = 0;
    for exported in casadi::FUNCTIONS {
        let chain = chain(exported.case).expect("every exported case has a description");
        let n = chain.dof();
        let mut evaluator = casadi::Evaluator::new(exported, n);
        let mut rng = SmallRng::seed_from_u64(7);
        for _ in 0..5 {
            let mut vector = || -> Vec<f64> { (0..n).map(|_| rng.gen_range(-2.0..=2.0)).collect() };
            let (q, qd, qdd, tau) = (vector(), vector(), vector(), vector());
            let (inputs, expected): (Vec<&[f64]>, Vec<f64>) = match exported.function {
                "tool_pose" => {
                    let pose = reference::tool_pose(&chain, &q);
                    (vec![&q], vec![pose.x, pose.y, pose.phi])
                }
                "jacobian" => (vec![&q], reference::jacobian(&chain, &q).as_slice().to_vec()),
                "mass_matrix" => (vec![&q], reference::mass_matrix(&chain, &q).as_slice().to_vec()),
                "coriolis" => (vec![&q, &qd], reference::coriolis(&chain, &q, &qd).as_slice().to_vec()),
                "gravity" => (vec![&q], reference::gravity(&chain, &q).as_slice().to_vec()),
                "inverse_dynamics" => {
                    (vec![&q, &qd, &qdd], reference::inverse_dynamics(&chain, &q, &qd, &qdd).as_slice().to_vec())
                }
                "forward_dynamics" => {
                    let qdd = reference::forward_dynamics(&chain, &q, &qd, &tau).expect("M is positive definite");
                    (vec![&q, &qd, &tau], qdd.as_slice().to_vec())
                }
                "inverse_dynamics_derivatives" => {
                    (vec![&q, &qd, &qdd], generated_derivatives(exported.case, exported.function, &q, &qd, &qdd))
                }
                "forward_dynamics_derivatives" => {
                    (vec![&q, &qd, &tau], generated_derivatives(exported.case, exported.function, &q, &qd, &tau))
                }
                other => panic!("unknown exported function {other}"),
            };
            let mut actual = evaluator.call(&inputs).to_vec();
            if exported.function == "tool_pose" {
                // φ: CasADi's atan2 is wrapped, the reference's too, but compare the angle.
                let wrapped = (actual[2] - expected[2] + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI;
                actual[2] = expected[2] + wrapped;
            }
            let what = format!("{}_{}_{} vs reference", exported.case, exported.function, exported.form);
            assert_close(&what, &actual, &expected);
        }
        checked += 1;
    }
    assert!(checked >= cases().len() * 7, "only {checked} CasADi functions checked");
}

/// The generated `function` (`inverse_dynamics_derivatives` at `(q, q̇, q̈)` or
/// `forward_dynamics_derivatives` at `(q, q̇, τ)`) of `case`, laid out as CasADi's dense
/// `jacobian` of the same function by `[q; q̇]` or `[q; q̇; τ]`: the matrices side by side
/// (`N × 2N`, `N × 3N`), column-major.
fn generated_derivatives(case: &str, function: &str, q: &[f64], qd: &[f64], third: &[f64]) -> Vec<f64> {
    fn column_major<const N: usize>(blocks: &[[[f64; N]; N]]) -> Vec<f64> {
        blocks.iter().flat_map(|m| (0..N).flat_map(move |j| (0..N).map(move |i| m[i][j]))).collect()
    }
    macro_rules! derivatives_of {
        ($module:ident, $name:literal, $description:literal, $case:expr) => {
            if $case == $name {
                use cases::$module as m;
                let joints = |v: &[f64]| -> [f64; m::DOF] { v.try_into().expect("one value per joint") };
                let (q, qd, third) = (joints(q), joints(qd), joints(third));
                return match function {
                    "inverse_dynamics_derivatives" => {
                        let (by_q, by_qd) = m::inverse_dynamics_derivatives(&q, &qd, &third);
                        column_major(&[by_q, by_qd])
                    }
                    "forward_dynamics_derivatives" => {
                        let (by_q, by_qd, by_tau) = m::forward_dynamics_derivatives(&q, &qd, &third);
                        column_major(&[by_q, by_qd, by_tau])
                    }
                    other => panic!("{other} is not a derivative"),
                };
            }
        };
    }
    for_each_derivative_case!(derivatives_of, case);
    panic!("no case {case}")
}

#[test]
fn textbook_agrees_with_the_generated_two_link_arm() {
    use cases::chain_n2 as m;
    for s in states::<2>() {
        assert_close("mass_matrix", m::mass_matrix(&s.q).as_flattened(), textbook::mass_matrix(&s.q).as_flattened());
        assert_close("coriolis", &m::coriolis(&s.q, &s.qd), &textbook::coriolis(&s.q, &s.qd));
        assert_close("gravity", &m::gravity(&s.q), &textbook::gravity(&s.q));
        let (generated, by_hand) =
            (m::inverse_dynamics(&s.q, &s.qd, &s.qdd), textbook::inverse_dynamics(&s.q, &s.qd, &s.qdd));
        assert_close("inverse_dynamics", &generated, &by_hand);
    }
}

/// Records which implementations a visit offers.
struct Names(Vec<&'static str>);

impl Driver for Names {
    fn run<const N: usize, R>(
        &mut self,
        implementation: &'static str,
        states: &[State<N>],
        mut f: impl FnMut(&State<N>) -> R,
    ) {
        f(&states[0]);
        self.0.push(implementation);
    }
}

#[test]
fn every_cell_has_eomgen_casadi_and_the_reference() {
    for case in cases() {
        for function in FUNCTIONS {
            let mut names = Names(Vec::new());
            assert!(visit(case, function, &mut names), "{case} not visited");
            let has = |wanted: &str| names.0.iter().any(|name| name.starts_with(wanted));
            for wanted in ["eomgen", "casadi_", "reference"] {
                assert!(has(wanted), "{function} of {case}: no {wanted} in {:?}", names.0);
            }
        }
        let mut names = Names(Vec::new());
        visit(case, Generated::InverseDynamics, &mut names);
        assert!(names.0.contains(&"casadi_ad") && names.0.contains(&"casadi_ne"), "{case}: {:?}", names.0);
    }
}

#[test]
fn every_derivative_cell_has_eomgen_casadi_and_pinocchio() {
    for case in cases::DERIVATIVE_CASES {
        for function in DERIVATIVES {
            let mut names = Names(Vec::new());
            assert!(visit(case, function, &mut names), "{function} of {case} not visited");
            assert_eq!(names.0, ["eomgen", "casadi_ne", "pinocchio"], "{function} of {case}");
        }
    }
    let mut names = Names(Vec::new());
    assert!(!visit("chain_n3", DERIVATIVES[0], &mut names) && names.0.is_empty(), "{:?}", names.0);
    let listed = compared().iter().filter(|(function, _)| DERIVATIVES.contains(function)).count();
    assert_eq!(listed, DERIVATIVES.len() * cases::DERIVATIVE_CASES.len());
}
