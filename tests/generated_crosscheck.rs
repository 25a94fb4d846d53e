//! The emitted code of every bundled robot (compiled by this crate's `build.rs`) against the
//! runtime's reference FK / RNEA / CRBA, on 1000 random states each, every function; and the
//! properties the equations of motion must have.

#[macro_use]
mod common;

use std::path::Path;

use common::{CallGenerated, ReferenceCheck, Worst, random_state};
use eomgen_codegen::internal::Generated;
use eomgen_runtime::chain::Chain;
use eomgen_runtime::reference;
use rand::SeedableRng;
use rand::rngs::SmallRng;

const STATES: usize = 1000;

fn load(name: &str) -> Chain {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots").join(format!("{name}.toml"));
    eomgen_codegen::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// Every generated function of a bundled robot against the reference (see
/// [`common::against_reference`]), and `M` exactly symmetric.
fn check<const N: usize>(name: &str, call: CallGenerated<N>) {
    let chain = load(name);
    assert_eq!(chain.dof(), N, "{name}: DOF");
    let arr = |v: &[f64]| -> [f64; N] { std::array::from_fn(|i| v[i]) };
    let call = |entry, q: &[f64], qd: &[f64], third: &[f64]| {
        let mut out = Vec::new();
        call(entry, &arr(q), &arr(qd), &arr(third), &mut out);
        out
    };
    let mut rng = SmallRng::seed_from_u64(0x5eed_0004);
    let mut against_reference = ReferenceCheck::default();
    let mut symmetric = Worst::new("M symmetric", 0.0);
    for _ in 0..STATES {
        let (q, qd, qdd) = random_state(&mut rng, N);
        let case = || format!("{name}: q = {q:?}, qd = {qd:?}, qdd = {qdd:?}");
        against_reference.record_all(&chain, (&q, &qd, &qdd), &call, case);
        let m = call(Generated::MassMatrix, &q, &qd, &qdd);
        let transpose: Vec<f64> = (0..N * N).map(|k| m[(k % N) * N + k / N]).collect();
        symmetric.record(&m, &transpose, case);
    }
    println!("{name}:");
    against_reference.finish();
    symmetric.finish();
    // Positive definite: the LDLᵀ pivots of forward dynamics are positive, so a unit torque
    // gives finite accelerations — checked through the reference's Cholesky on M.
    let q0 = [0.0; N];
    assert!(reference::forward_dynamics(&chain, &q0, &q0, &q0).is_some(), "{name}: M(0) is not positive definite");
}

macro_rules! robot_test {
    ($name:ident) => {
        #[test]
        fn $name() {
            check(stringify!($name), call_generated!($name));
        }
    };
}

robot_test!(lab_2dof);
robot_test!(paper_2dof);
robot_test!(planar_3r);
robot_test!(polar_rp);
robot_test!(gantry_prr);
robot_test!(cart_pole);
robot_test!(chain_6r);
robot_test!(paper_3dof_planar);
robot_test!(paper_3dof_spatial);
robot_test!(scara);
robot_test!(scara_screw);
robot_test!(panda);
robot_test!(panda_urdf);
robot_test!(ur5);
robot_test!(acrobot);
robot_test!(pusher);
robot_test!(puma560);
robot_test!(puma560_modified);
robot_test!(stanford);
