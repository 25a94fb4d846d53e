//! The reference algorithms checked against each other on random planar chains: RNEA against
//! CRBA, the Jacobian and gravity against finite differences, energy against power, forward
//! against inverse dynamics.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

use common::{
    Case, EXACT, FINITE_DIFFERENCE, JOINT_STEP, TIME_STEP, check_cases, derivative, moved, power_and_energy_rate,
    random_cases, random_chain, to_toml,
};
use eomgen_runtime::chain::{Chain, Convention, JointKind};
use eomgen_runtime::reference::{
    coriolis, forward_dynamics, friction, gravity, inverse_dynamics, jacobian, kinetic_energy, mass_matrix,
    potential_energy, tool_pose,
};

const SEED: u64 = 0x5eed_cafe;
const CHAINS: usize = 150;
const STATES_PER_CHAIN: usize = 4;

/// `CHAINS` random chains with `STATES_PER_CHAIN` random states each, the same every run.
fn cases() -> Vec<Case> {
    random_cases(SEED, CHAINS, STATES_PER_CHAIN, random_chain)
}

/// The chains of [`cases`], each once.
fn chains() -> Vec<Chain> {
    cases().into_iter().step_by(STATES_PER_CHAIN).map(|case| case.chain).collect()
}

/// Checks on every case that the two sides `sides` returns agree to `tolerance`, and prints
/// the worst error.
fn check(what: &'static str, tolerance: f64, sides: impl Fn(&Case) -> (Vec<f64>, Vec<f64>)) {
    check_cases(&cases(), what, tolerance, sides);
}

/// `C q̇ + g + friction`: what the joints must supply at zero acceleration.
fn bias(chain: &Chain, q: &[f64], qd: &[f64]) -> Vec<f64> {
    (coriolis(chain, q, qd) + gravity(chain, q) + friction(chain, qd)).as_slice().to_vec()
}

/// `M(q) v`.
fn mass_matrix_times(chain: &Chain, q: &[f64], v: &[f64]) -> Vec<f64> {
    let mass_matrix = mass_matrix(chain, q);
    (0..v.len()).map(|i| (0..v.len()).map(|j| mass_matrix[(i, j)] * v[j]).sum()).collect()
}

#[test]
fn rnea_with_unit_accelerations_gives_the_crba_mass_matrix() {
    check("RNEA(q, q̇, e_i) = M e_i + C q̇ + g + friction", EXACT, |case| {
        let Case { chain, q, qd, .. } = case;
        let (n, mass_matrix, bias) = (chain.dof(), mass_matrix(chain, q), bias(chain, q, qd));
        let unit = |i| moved(&vec![0.0; n], i, 1.0);
        // Column by column, as the mass matrix is stored.
        let torques = (0..n).flat_map(|i| inverse_dynamics(chain, q, qd, &unit(i)).as_slice().to_vec());
        let expected = (0..n * n).map(|k| mass_matrix[k] + bias[k % n]);
        (torques.collect(), expected.collect())
    });
}

#[test]
fn rnea_equals_mass_matrix_times_acceleration_plus_bias() {
    check("RNEA(q, q̇, q̈) = M q̈ + C q̇ + g + friction", EXACT, |case| {
        let Case { chain, q, qd, qdd } = case;
        let inertial = mass_matrix_times(chain, q, qdd);
        let expected = inertial.iter().zip(bias(chain, q, qd)).map(|(m, b)| m + b).collect();
        (inverse_dynamics(chain, q, qd, qdd).as_slice().to_vec(), expected)
    });
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    check("M − Mᵀ", 1e-12, |case| {
        let mass_matrix = mass_matrix(&case.chain, &case.q);
        let transpose = mass_matrix.transpose();
        (mass_matrix.as_slice().to_vec(), transpose.as_slice().to_vec())
    });
    for case in cases() {
        let mass_matrix = mass_matrix(&case.chain, &case.q);
        assert!(mass_matrix.cholesky().is_some(), "M is not positive definite for\n{}", case.describe());
    }
}

#[test]
fn kinetic_energy_of_the_bodies_is_half_qd_m_qd() {
    check("T = ½ q̇ᵀ M q̇", EXACT, |case| {
        let Case { chain, q, qd, .. } = case;
        let m_qd = mass_matrix_times(chain, q, qd);
        let quadratic_form: f64 = 0.5 * qd.iter().zip(m_qd).map(|(v, mv)| v * mv).sum::<f64>();
        (vec![kinetic_energy(chain, q, qd)], vec![quadratic_form])
    });
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    check("FD(q, q̇, ID(q, q̇, q̈)) = q̈", EXACT, |case| {
        let Case { chain, q, qd, qdd } = case;
        let tau = inverse_dynamics(chain, q, qd, qdd);
        let solved = forward_dynamics(chain, q, qd, tau.as_slice())
            .unwrap_or_else(|| panic!("M is not positive definite for\n{}", case.describe()));
        (solved.as_slice().to_vec(), qdd.clone())
    });
}

#[test]
fn jacobian_matches_finite_differences_of_the_tool_pose() {
    check("J = ∂(x, y, φ)/∂q (finite differences)", FINITE_DIFFERENCE, |case| {
        let Case { chain, q, .. } = case;
        let at_q = tool_pose(chain, q);
        // x, y and φ relative to its value at q, unwrapped across ±π, moving joint i by t.
        let pose_change = |i, t| {
            let pose = tool_pose(chain, &moved(q, i, t));
            let dphi = (pose.phi - at_q.phi + PI).rem_euclid(2.0 * PI) - PI;
            vec![pose.x, pose.y, dphi]
        };
        let differences = (0..chain.dof()).flat_map(|i| derivative(|t| pose_change(i, t), JOINT_STEP));
        (jacobian(chain, q).as_slice().to_vec(), differences.collect())
    });
}

#[test]
fn gravity_torques_are_the_gradient_of_the_potential_energy() {
    check("g = ∂V/∂q (finite differences)", FINITE_DIFFERENCE, |case| {
        let Case { chain, q, .. } = case;
        let gradient =
            (0..chain.dof()).flat_map(|i| derivative(|t| vec![potential_energy(chain, &moved(q, i, t))], JOINT_STEP));
        (gravity(chain, q).as_slice().to_vec(), gradient.collect())
    });
}

#[test]
fn power_balances_the_rate_of_change_of_energy() {
    // Along q(t) = q + t q̇ + ½ t² q̈, driven by τ = ID(q, q̇, q̈):
    // d(T + V)/dt = q̇ᵀ (τ − friction) at t = 0.
    check("d(T + V)/dt = q̇ᵀ (τ − friction) (finite differences)", FINITE_DIFFERENCE, |case| {
        power_and_energy_rate(case, TIME_STEP)
    });
}

#[test]
fn random_chains_cover_the_model() {
    let chains = chains();
    let rows = || chains.iter().flat_map(|chain| &chain.rows);
    let count = |what: &str, n: usize| {
        println!("{what}: {n}");
        assert!(n > 0, "no random chain has {what}");
    };
    count("standard chains", chains.iter().filter(|c| c.convention == Convention::Standard).count());
    count("modified chains", chains.iter().filter(|c| c.convention == Convention::Modified).count());
    count("one-row chains", chains.iter().filter(|c| c.rows.len() == 1).count());
    count("eight-row chains", chains.iter().filter(|c| c.rows.len() == 8).count());
    for kind in [JointKind::Revolute, JointKind::Prismatic, JointKind::Fixed] {
        count(&format!("{kind:?} rows"), rows().filter(|row| row.kind == kind).count());
    }
    count("massless rows", rows().filter(|row| row.link.is_none()).count());
    count("massless joint rows", rows().filter(|row| row.link.is_none() && row.kind != JointKind::Fixed).count());
    count("rows with ±π/2 alpha", rows().filter(|row| row.dh().unwrap().alpha.abs() == FRAC_PI_2).count());
    count("rows with π alpha", rows().filter(|row| row.dh().unwrap().alpha == PI).count());
    count("rows with limits", rows().filter(|row| row.limits.is_some()).count());
    count("rows with armature", rows().filter(|row| row.armature > 0.0).count());
    let zero_offsets = rows()
        .filter(|row| row.dh().unwrap().a == 0.0 || row.dh().unwrap().d == 0.0 || row.dh().unwrap().theta == 0.0)
        .count();
    assert_eq!(zero_offsets, 0, "rows with a zero a, d or θ");
    assert!(chains.iter().all(|chain| chain.dof() >= 1), "a chain without joint variables");
}

#[test]
fn random_chains_round_trip_through_their_description() {
    for chain in chains() {
        let text = to_toml(&chain);
        let parsed =
            eomgen_codegen::parse(&text, Path::new("random.toml")).unwrap_or_else(|error| panic!("{error}\n{text}"));
        assert_eq!(parsed, chain, "the description does not read back as the chain:\n{text}");
    }
}
