//! The dynamics as `τ = Y π`: the derived regressor times the standard parameters, and the base
//! regressor times the base parameters, against the derived `inverse_dynamics` (graph against
//! graph, to 1e-12) on random planar and spatial chains and the bundled robots; the number of
//! base parameters against the rank of the stacked regressor by an SVD (another algorithm than
//! the generator's Gram–Schmidt, at other states), and against the counts the literature gives.

mod common;

use common::{Worst, bundled_robots, random_chain, random_spatial_chain, random_state};
use eomgen_codegen::internal::{Arg, Function, Generated, Inputs, Model};
use eomgen_runtime::chain::Chain;
use rand::SeedableRng;
use rand::rngs::SmallRng;

const CHAINS: usize = 40;
const STATES: usize = 6;
/// States the rank is measured at (the generator stacks 34, drawn otherwise).
const RANK_STATES: usize = 40;
/// A singular value below this fraction of the largest is zero.
const RANK_TOLERANCE: f64 = 1e-9;

fn y_times(y: &[f64], x: &[f64]) -> Vec<f64> {
    y.chunks(x.len()).map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum()).collect()
}

struct Lowered {
    tau: Function,
    regressor: Function,
    standard: Vec<f64>,
    base_regressor: Function,
    base: Vec<f64>,
}

impl Lowered {
    fn of(model: &Model) -> Lowered {
        let lower = |entry: Generated| entry.lower(model);
        Lowered {
            tau: lower(Generated::InverseDynamics),
            regressor: lower(Generated::Regressor),
            standard: lower(Generated::StandardParameters).eval(Inputs(&[])),
            base_regressor: lower(Generated::BaseRegressor),
            base: lower(Generated::BaseParameters).eval(Inputs(&[])),
        }
    }
}

/// `Y π` and `Y_b β` against `τ` for `chains`, and the base count against the rank.
fn check(chains: &[Chain], seed: u64, worst: &mut [Worst; 3]) {
    let mut rng = SmallRng::seed_from_u64(seed);
    for chain in chains {
        let model = Model::derive(chain);
        let f = Lowered::of(&model);
        for _ in 0..STATES {
            let (q, qd, qdd) = random_state(&mut rng, chain.dof());
            let inputs = Inputs(&[(Arg::Q, &q), (Arg::Qd, &qd), (Arg::Qdd, &qdd)]);
            let tau = f.tau.eval(inputs);
            let case = || format!("{}: q = {q:?}, qd = {qd:?}, qdd = {qdd:?}", chain.name);
            worst[0].record(&y_times(&f.regressor.eval(inputs), &f.standard), &tau, case);
            worst[1].record(&y_times(&f.base_regressor.eval(inputs), &f.base), &tau, case);
        }
        let rank = stacked_rank(&f.regressor, chain.dof(), &mut rng, Arg::Parameters.len(chain.dof()));
        let base_rank = stacked_rank(&f.base_regressor, chain.dof(), &mut rng, f.base.len());
        let counts = [rank as f64, base_rank as f64];
        worst[2].record(&counts, &[f.base.len() as f64; 2], || {
            format!("{}: rank {rank}, base rank {base_rank}, {} base parameters", chain.name, f.base.len())
        });
    }
}

/// The numerical rank of `regressor` (of `columns` columns) stacked at [`RANK_STATES`] states.
fn stacked_rank(regressor: &Function, dof: usize, rng: &mut SmallRng, columns: usize) -> usize {
    let mut rows = Vec::new();
    for _ in 0..RANK_STATES {
        let (q, qd, qdd) = random_state(rng, dof);
        rows.extend(regressor.eval(Inputs(&[(Arg::Q, &q), (Arg::Qd, &qd), (Arg::Qdd, &qdd)])));
    }
    let stacked = nalgebra::DMatrix::from_row_slice(RANK_STATES * dof, columns, &rows);
    let singular = stacked.singular_values();
    let largest = singular.max();
    singular.iter().filter(|&&s| s > RANK_TOLERANCE * largest).count()
}

/// `chain` with other bodies, friction and armature: each link's mass and inertia scaled, its
/// centre of mass moved, a link where there was none.
fn changed(chain: &Chain, rng: &mut SmallRng) -> Chain {
    use rand::Rng;
    let mut changed = chain.clone();
    for row in &mut changed.rows {
        let scale = rng.gen_range(0.5..2.0);
        let mut body = row.link.unwrap_or(eomgen_runtime::geometry::MassProperties {
            mass: 0.3,
            com: [0.0; 3],
            inertia: [1e-3, 1e-3, 1e-3, 0.0, 0.0, 0.0],
        });
        body.mass *= scale;
        body.inertia = body.inertia.map(|i| i * scale);
        body.com = body.com.map(|c| c + rng.gen_range(-0.05..0.05));
        row.link = Some(body);
        if row.kind.variable().is_some() {
            row.armature += rng.gen_range(0.0..0.1);
            row.friction.viscous += rng.gen_range(0.0..0.5);
            row.friction.coulomb += rng.gen_range(0.0..0.5);
        }
    }
    changed
}

/// The functions of parameters given at run time, called with another chain's standard
/// parameters, against the reference on that chain.
#[test]
fn the_functions_of_parameters_are_the_dynamics_of_other_parameters() {
    let mut rng = SmallRng::seed_from_u64(0x5eed_0023);
    let mut chains: Vec<Chain> = (0..CHAINS).map(|_| random_chain(&mut rng)).collect();
    chains.extend((0..CHAINS).map(|_| random_spatial_chain(&mut rng)));
    chains.extend(bundled_robots().iter().map(|path| eomgen_codegen::load(path).unwrap_or_else(|e| panic!("{e}"))));
    let mut worst = [
        Worst::new("inverse_dynamics_with against the reference", 1e-10),
        Worst::new("mass_matrix_with against the reference", 1e-10),
        Worst::new("forward_dynamics_with against the reference", 1e-8),
    ];
    for chain in &chains {
        let model = Model::derive(chain);
        let other = changed(chain, &mut rng);
        let pi = Generated::StandardParameters.lower(&Model::derive(&other)).eval(Inputs(&[]));
        let [inverse, mass, forward] =
            [Generated::InverseDynamicsWith, Generated::MassMatrixWith, Generated::ForwardDynamicsWith]
                .map(|e| e.lower(&model));
        for _ in 0..STATES {
            let (q, qd, qdd) = random_state(&mut rng, chain.dof());
            let tau = eomgen_runtime::reference::inverse_dynamics(&other, &q, &qd, &qdd);
            let inputs = Inputs(&[
                (Arg::Q, &q),
                (Arg::Qd, &qd),
                (Arg::Qdd, &qdd),
                (Arg::Tau, tau.as_slice()),
                (Arg::Parameters, &pi),
            ]);
            let case = || format!("{}: q = {q:?}, qd = {qd:?}, qdd = {qdd:?}", chain.name);
            worst[0].record(&inverse.eval(inputs), tau.as_slice(), case);
            worst[1].record(
                &mass.eval(inputs),
                &common::row_major(&eomgen_runtime::reference::mass_matrix(&other, &q)),
                case,
            );
            worst[2].record(&forward.eval(inputs), &qdd, case);
        }
    }
    for w in worst {
        w.finish();
    }
}

#[test]
fn the_regressor_times_the_parameters_is_the_inverse_dynamics() {
    let mut rng = SmallRng::seed_from_u64(0x5eed_0020);
    let mut chains: Vec<Chain> = (0..CHAINS).map(|_| random_chain(&mut rng)).collect();
    chains.extend((0..CHAINS).map(|_| random_spatial_chain(&mut rng)));
    chains.extend(bundled_robots().iter().map(|path| eomgen_codegen::load(path).unwrap_or_else(|e| panic!("{e}"))));
    let mut worst = [
        Worst::new("regressor · standard_parameters against inverse_dynamics", 1e-12),
        Worst::new("base_regressor · base_parameters against inverse_dynamics", 1e-10),
        Worst::new("rank of the stacked regressors against the number of base parameters", 0.0),
    ];
    check(&chains, 0x5eed_0021, &mut worst);
    for w in worst {
        w.finish();
    }
}

/// The lab arm (a planar 2R arm in a vertical plane, `a₁ = 0.40 m`): its torques are
/// `τ₁ = (ZZ1 + IA1 + l₁² M2) q̈₁ + (MX1 + l₁ M2) g cos q₁ + …` and the rest of the textbook
/// form, so of each link's ten inertial parameters `ZZ`, `MX`, `MY` remain, the first joint's
/// armature joins `ZZ1`, the second's stays, each joint's two friction terms stay: 11.
#[test]
fn the_two_link_arm_has_the_textbook_base_parameters() {
    let chain = eomgen_codegen::load(std::path::Path::new("robots/lab_2dof.toml")).unwrap_or_else(|e| panic!("{e}"));
    let model = Model::derive(&chain);
    let base = model.base();
    let formulas: Vec<String> = (0..base.count()).map(|b| base.formula(b)).collect();
    let expected =
        ["ZZ1 + IA1 + 0.16 M2", "MX1 + 0.4 M2", "MY1", "FV1", "FC1", "ZZ2", "MX2", "MY2", "IA2", "FV2", "FC2"];
    assert_eq!(formulas, expected);
}

/// The rank of the regressor's columns of the inertial parameters alone (the first ten of each
/// joint's thirteen).
fn inertial_rank(model: &Model, dof: usize) -> usize {
    let mut rng = SmallRng::seed_from_u64(0x5eed_0022);
    let regressor = Generated::Regressor.lower(model);
    let mut rows = Vec::new();
    for _ in 0..RANK_STATES {
        let (q, qd, qdd) = random_state(&mut rng, dof);
        let y = regressor.eval(Inputs(&[(Arg::Q, &q), (Arg::Qd, &qd), (Arg::Qdd, &qdd)]));
        rows.extend(y.iter().enumerate().filter(|(p, _)| p % 13 < 10).map(|(_, &v)| v));
    }
    let stacked = nalgebra::DMatrix::from_row_slice(RANK_STATES * dof, 10 * dof, &rows);
    let singular = stacked.singular_values();
    let largest = singular.max();
    singular.iter().filter(|&&s| s > RANK_TOLERANCE * largest).count()
}

/// The Franka Emika Panda of `robots/panda.toml` (Franka's modified DH): 43 base inertial
/// parameters, the count Gaz, Cognetti, Oliva, Robuffo Giordano and De Luca identify ("Dynamic
/// identification of the Franka Emika Panda robot with retrieval of feasible parameters using
/// penalty-based optimization", IEEE RA-L 4(4), 2019; the 43 inertial entries of
/// `P_li_full_subs` in their `get_Panda_coefficients_expanded.m`, github.com/marcocognetti/
/// FrankaEmikaPandaDynModel). With each joint's viscous and Coulomb friction (14) and the
/// armatures but the first two (the first joins `ZZ1`, the second `ZZ2`, axis 2 being
/// perpendicular to axis 1): 62.
#[test]
fn the_panda_has_the_published_number_of_base_parameters() {
    let chain = eomgen_codegen::load(std::path::Path::new("robots/panda.toml")).unwrap_or_else(|e| panic!("{e}"));
    let model = Model::derive(&chain);
    assert_eq!(inertial_rank(&model, 7), 43);
    assert_eq!(model.base().count(), 43 + 14 + 5);
}

/// SymPyBotics's README robot (github.com/cdsousa/SymPyBotics, its only example): standard DH
/// rows `(α, a, d, θ) = (−π/2, 0, 0, q₁ + π/2)`, `(π/2, 0, 0, q₂ − π/2)`, gravity `−9.81 z`,
/// viscous and Coulomb friction; `calc_base_parms()` prints 12 base parameters, 8 inertial
/// (`L_1yy + L_2zz`, `L_2xx − L_2zz`, `L_2xy`, `L_2xz`, `L_2yy`, `L_2yz`, `l_2x`, `l_2z`) and the
/// four friction terms. Its model has no armature; here the first joins `ZZ1`, the second (axis
/// perpendicular to the first) `ZZ2`: 12 again.
#[test]
fn sympybotics_two_link_example_has_its_twelve_base_parameters() {
    let description = r#"
name = "sympybotics_2r"
convention = "standard"
gravity = [0.0, 0.0, -9.81]

[[joints]]
type = "revolute"
alpha = -1.5707963267948966
theta = 1.5707963267948966
link = { mass = 1.0, com = [0.1, 0.2, 0.3], inertia = [0.3, 0.4, 0.5, 0.01, 0.02, 0.03] }

[[joints]]
type = "revolute"
alpha = 1.5707963267948966
theta = -1.5707963267948966
link = { mass = 1.0, com = [0.1, 0.2, 0.3], inertia = [0.3, 0.4, 0.5, 0.01, 0.02, 0.03] }
"#;
    let chain = eomgen_codegen::parse(description, std::path::Path::new("sympybotics_2r.toml"))
        .unwrap_or_else(|e| panic!("{e}"));
    let model = Model::derive(&chain);
    assert_eq!(inertial_rank(&model, 2), 8);
    assert_eq!(
        model.base().count(),
        12,
        "{:?}",
        (0..model.base().count()).map(|b| model.base().formula(b)).collect::<Vec<_>>()
    );
}

/// The Panda's bodies regrouped as Khalil and Dombre's rules (2002, §9.4) regroup a chain of
/// revolute joints: every body after the first gives its mass `M`, its first moment along its
/// joint's axis `MZ` and its `YY` to the bodies before it, and what is left is no more numbers
/// than the 43 inertial base parameters. The torques of those bodies are the described ones'
/// (`the_regressor_times_the_parameters_is_the_inverse_dynamics` checks every bundled robot's
/// `inverse_dynamics`, which moves them, against `Y π` of the described parameters); here, that
/// the regrouping is the textbook's and not merely some other set of numbers.
#[test]
fn the_panda_regrouped_keeps_no_mass_and_no_axial_moment_beyond_its_first_body() {
    let chain = eomgen_codegen::load(std::path::Path::new("robots/panda.toml")).unwrap_or_else(|e| panic!("{e}"));
    let model = Model::derive(&chain);
    let regrouped = model.regrouped().expect("the Panda's parameters regroup");
    let per = Arg::Parameters.len(1); // XX XY XZ YY YZ ZZ MX MY MZ M IA FV FC
    for joint in 1..7 {
        for (symbol, at) in [("M", 9), ("MZ", 8), ("YY", 3)] {
            let value = regrouped[joint * per + at];
            assert!(value == 0.0, "{symbol}{} regrouped is {value}, not 0", joint + 1);
        }
    }
    let bodies = (0..7 * per).filter(|j| j % per < 10 && regrouped[*j] != 0.0).count();
    println!("the Panda's regrouped bodies: {bodies} nonzero numbers of 70");
    assert!(bodies <= 43, "{bodies} nonzero body parameters, more than the 43 base parameters");
}
