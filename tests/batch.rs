//! The batch forms (`inverse_dynamics_batch`, `forward_dynamics_batch`, `mass_matrix_batch`) of
//! every bundled robot in `f64`, and of three in `f32`, against their single-state functions:
//! the same results to the last bit, at a count of states that leaves the last group of lanes
//! part-filled, and a clear error, with nothing written, when the slices' lengths differ.

mod common;

use common::random_state;
use eomgen_runtime::lanes::LengthMismatch;
use rand::SeedableRng;
use rand::rngs::SmallRng;

/// Not a multiple of any `LANES`.
const STATES: usize = 11;

macro_rules! batch_test {
    ($robot:ident, $float:ident, $module:path) => {
        #[test]
        fn $robot() {
            use $module as robot;
            const N: usize = robot::DOF;
            let mut rng = SmallRng::seed_from_u64(0xba7c_0000 + N as u64);
            let (mut q, mut qd, mut third) = (Vec::new(), Vec::new(), Vec::new());
            for _ in 0..STATES {
                let (a, b, c) = random_state(&mut rng, N);
                let array = |v: Vec<f64>| -> [$float; N] { std::array::from_fn(|i| v[i] as $float) };
                q.push(array(a));
                qd.push(array(b));
                third.push(array(c));
            }
            let bits = |v: &[$float]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();

            let mut tau = vec![[0.0; N]; STATES];
            robot::inverse_dynamics_batch(&q, &qd, &third, &mut tau).expect("lengths agree");
            let mut qdd = vec![[0.0; N]; STATES];
            robot::forward_dynamics_batch(&q, &qd, &third, &mut qdd).expect("lengths agree");
            let mut m = vec![[[0.0; N]; N]; STATES];
            robot::mass_matrix_batch(&q, &mut m).expect("lengths agree");
            for k in 0..STATES {
                let single = robot::inverse_dynamics(&q[k], &qd[k], &third[k]);
                assert_eq!(bits(&tau[k]), bits(&single), "inverse_dynamics, state {k}");
                let single = robot::forward_dynamics(&q[k], &qd[k], &third[k]);
                assert_eq!(bits(&qdd[k]), bits(&single), "forward_dynamics, state {k}");
                let single = robot::mass_matrix(&q[k]);
                assert_eq!(bits(m[k].as_flattened()), bits(single.as_flattened()), "mass_matrix, state {k}");
            }

            // A short slice is an error naming it, and nothing is written.
            let mut untouched = vec![[7.0; N]; STATES];
            let error = robot::inverse_dynamics_batch(&q, &qd[1..], &third, &mut untouched).unwrap_err();
            assert_eq!(error, LengthMismatch { argument: "qd", expected: STATES, found: STATES - 1 });
            assert!(untouched.iter().all(|state| state.iter().all(|&x| x == 7.0)));
            let error = robot::mass_matrix_batch(&q, &mut m[2..]).unwrap_err();
            assert_eq!(error.argument, "m");
            // No states, nothing to do.
            robot::forward_dynamics_batch(&[], &[], &[], &mut []).expect("empty slices agree");
        }
    };
}

mod f64_robots {
    use super::*;
    batch_test!(lab_2dof, f64, eomgen::robots::lab_2dof);
    batch_test!(paper_2dof, f64, eomgen::robots::paper_2dof);
    batch_test!(planar_3r, f64, eomgen::robots::planar_3r);
    batch_test!(polar_rp, f64, eomgen::robots::polar_rp);
    batch_test!(gantry_prr, f64, eomgen::robots::gantry_prr);
    batch_test!(cart_pole, f64, eomgen::robots::cart_pole);
    batch_test!(chain_6r, f64, eomgen::robots::chain_6r);
    batch_test!(paper_3dof_planar, f64, eomgen::robots::paper_3dof_planar);
    batch_test!(paper_3dof_spatial, f64, eomgen::robots::paper_3dof_spatial);
    batch_test!(scara, f64, eomgen::robots::scara);
    batch_test!(scara_screw, f64, eomgen::robots::scara_screw);
    batch_test!(puma560, f64, eomgen::robots::puma560);
    batch_test!(puma560_modified, f64, eomgen::robots::puma560_modified);
    batch_test!(stanford, f64, eomgen::robots::stanford);
    batch_test!(panda, f64, eomgen::robots::panda);
    batch_test!(panda_urdf, f64, eomgen::robots::panda_urdf);
    batch_test!(ur5, f64, eomgen::robots::ur5);
    batch_test!(acrobot, f64, eomgen::robots::acrobot);
    batch_test!(pusher, f64, eomgen::robots::pusher);
}

/// The `f32` modules `build.rs` writes for `tests/f32_accuracy.rs`.
mod f32_robots {
    use super::*;
    macro_rules! f32_module {
        ($($robot:ident),*) => {$(
            #[allow(dead_code, reason = "the test calls the batch forms and their single-state twins only")]
            pub mod $robot {
                include!(concat!(env!("OUT_DIR"), "/f32/", stringify!($robot), ".rs"));
            }
        )*};
    }
    // A planar chain and two spatial ones (standard DH; modified DH with a screw): the batch
    // forms are the same loop around the single-state functions for every robot, and the six-
    // and seven-joint modules (0.4–0.8 MB each) would make this test's build longer than the rest.
    f32_module!(paper_2dof, paper_3dof_spatial, scara_screw);
    batch_test!(paper_2dof_f32, f32, self::paper_2dof);
    batch_test!(paper_3dof_spatial_f32, f32, self::paper_3dof_spatial);
    batch_test!(scara_screw_f32, f32, self::scara_screw);
}
