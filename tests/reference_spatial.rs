//! The reference's spatial algorithms checked against each other on random spatial chains
//! (every row kind, both conventions, any twist, payloads on fixed rows, full inertia tensors,
//! gravity in any direction): RNEA against CRBA, the 6-row Jacobian against finite differences
//! of the tool transform, and the power balance along a motion.

mod common;

use std::f64::consts::FRAC_PI_2;

use common::{
    Case, EXACT, FINITE_DIFFERENCE, JOINT_STEP, TIME_STEP, check_cases, derivative, moved, power_and_energy_rate,
    random_cases, random_spatial_chain,
};
use eomgen_runtime::Pose3;
use eomgen_runtime::chain::{Chain, Convention, JointKind};
use eomgen_runtime::reference::{inverse_dynamics, mass_matrix, spatial_jacobian, tool_frame};

const SEED: u64 = 0x5a7_1a1;
const CHAINS: usize = 150;
const STATES_PER_CHAIN: usize = 4;

/// `CHAINS` random spatial chains with `STATES_PER_CHAIN` random states each, the same every run.
fn cases() -> Vec<Case> {
    random_cases(SEED, CHAINS, STATES_PER_CHAIN, random_spatial_chain)
}

#[test]
fn rnea_equals_the_crba_mass_matrix_times_acceleration_plus_rnea_at_rest() {
    check_cases(&cases(), "RNEA(q, q̇, q̈) = M(q) q̈ + RNEA(q, q̇, 0)", EXACT, |case| {
        let Case { chain, q, qd, qdd } = case;
        let at_zero_acceleration = inverse_dynamics(chain, q, qd, &vec![0.0; q.len()]);
        let expected = mass_matrix(chain, q) * nalgebra::DVector::from_column_slice(qdd) + at_zero_acceleration;
        (inverse_dynamics(chain, q, qd, qdd).as_slice().to_vec(), expected.as_slice().to_vec())
    });
}

/// `ω` of the small rotation `R_b R_aᵀ`: the axial vector of its skew part, `sin θ · axis`.
fn rotation_between(a: &Pose3, b: &Pose3) -> [f64; 3] {
    let (ra, rb) = (&a.rotation, &b.rotation);
    let relative = |i: usize, j: usize| (0..3).map(|k| rb[i][k] * ra[j][k]).sum::<f64>();
    [
        0.5 * (relative(2, 1) - relative(1, 2)),
        0.5 * (relative(0, 2) - relative(2, 0)),
        0.5 * (relative(1, 0) - relative(0, 1)),
    ]
}

#[test]
fn spatial_jacobian_is_the_derivative_of_the_tool_frame() {
    // Column j: d/dt of the tool origin and of the rotation vector of R(q + t e_j) R(q)ᵀ at 0.
    check_cases(&cases(), "J = ∂(p, θ)/∂q, 6 rows (finite differences of 0T_tool)", FINITE_DIFFERENCE, |case| {
        let Case { chain, q, .. } = case;
        let at_q = tool_frame(chain, q);
        let motion = |joint, t| {
            let moved = tool_frame(chain, &moved(q, joint, t));
            [moved.position, rotation_between(&at_q, &moved)].concat()
        };
        let columns = (0..chain.dof()).map(|joint| derivative(|t| motion(joint, t), JOINT_STEP));
        // The columns side by side, row-major like the Jacobian's rows.
        let columns: Vec<Vec<f64>> = columns.collect();
        let differences = (0..6).flat_map(|row| columns.iter().map(move |column| column[row]));
        let jacobian = spatial_jacobian(chain, q);
        let rows = jacobian.row_iter().flat_map(|row| row.iter().copied().collect::<Vec<_>>());
        (rows.collect(), differences.collect())
    });
}

#[test]
fn power_balances_the_rate_of_change_of_energy() {
    // d(T + V)/dt = q̇ᵀ (τ − friction) along a motion driven by τ = ID(q, q̇, q̈).
    check_cases(&cases(), "d(T + V)/dt = q̇ᵀ (τ − friction) (finite differences)", FINITE_DIFFERENCE, |case| {
        power_and_energy_rate(case, TIME_STEP)
    });
}

#[test]
fn random_spatial_chains_cover_the_model() {
    let chains: Vec<Chain> = cases().into_iter().step_by(STATES_PER_CHAIN).map(|case| case.chain).collect();
    let rows = || chains.iter().flat_map(|chain| &chain.rows);
    let count = |what: &str, n: usize| {
        println!("{what}: {n}");
        assert!(n > 0, "no random spatial chain has {what}");
    };
    count("standard chains", chains.iter().filter(|c| c.convention == Convention::Standard).count());
    count("modified chains", chains.iter().filter(|c| c.convention == Convention::Modified).count());
    count("one-row chains", chains.iter().filter(|c| c.rows.len() == 1).count());
    count("seven-row chains", chains.iter().filter(|c| c.rows.len() == 7).count());
    for kind in [JointKind::Revolute, JointKind::Prismatic, JointKind::Fixed] {
        count(&format!("{kind:?} rows"), rows().filter(|row| row.kind == kind).count());
    }
    count("helical rows", rows().filter(|row| matches!(row.kind, JointKind::Helical { .. })).count());
    count("fixed rows with a payload", rows().filter(|row| row.kind == JointKind::Fixed && row.link.is_some()).count());
    count("massless joint rows", rows().filter(|row| row.link.is_none() && row.kind != JointKind::Fixed).count());
    count("rows with ±π/2 alpha", rows().filter(|row| row.dh().unwrap().alpha.abs() == FRAC_PI_2).count());
    count("rows with zero a", rows().filter(|row| row.dh().unwrap().a == 0.0).count());
    let products_of_inertia = |row: &&eomgen_runtime::chain::Row| {
        row.link.is_some_and(|link| link.inertia[3..].iter().all(|&product| product != 0.0))
    };
    count("bodies with all products of inertia nonzero", rows().filter(products_of_inertia).count());
    count("gravity off every axis", chains.iter().filter(|c| c.gravity.iter().all(|&g| g.abs() > 0.5)).count());
}
