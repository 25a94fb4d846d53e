// The doc examples' robot, written by hand as a generated module's unit struct would be: a point
// mass of 1 kg on a massless rod 1 m long, turning about base z, gravity −y, q = 0 horizontal.
// Then M(q) = 1, C = 0, g(q) = 9.81 cos q and V(q) = 9.81 sin q; upright, q = π/2, it balances.
use eomgen_runtime::{Derivatives, Dynamics, JointMatrix, Kinematics, Pose2};

/// The 1-DOF pendulum.
#[derive(Clone, Copy, Debug)]
pub struct Pendulum;

/// Gravitational acceleration, m/s².
const G: f64 = 9.81;

// Planar: `M = 3` (the default), Jacobian rows vx, vy, ωz.
impl Kinematics<1> for Pendulum {
    type Pose = Pose2;
    fn tool_pose(q: &[f64; 1]) -> Pose2 {
        Pose2 { x: q[0].cos(), y: q[0].sin(), phi: q[0] }
    }
    fn tool_transform(q: &[f64; 1]) -> [[f64; 4]; 4] {
        let (s, c) = q[0].sin_cos();
        [[c, -s, 0.0, c], [s, c, 0.0, s], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
    }
    fn jacobian(q: &[f64; 1]) -> [[f64; 1]; 3] {
        [[-q[0].sin()], [q[0].cos()], [1.0]]
    }
    fn jacobian_dot_qd(q: &[f64; 1], qd: &[f64; 1]) -> [f64; 3] {
        let (s, c) = q[0].sin_cos();
        [-c * qd[0] * qd[0], -s * qd[0] * qd[0], 0.0]
    }
}

impl Dynamics<1> for Pendulum {
    fn mass_matrix(_q: &[f64; 1]) -> [[f64; 1]; 1] {
        [[1.0]]
    }
    fn coriolis_matrix(_q: &[f64; 1], _qd: &[f64; 1]) -> [[f64; 1]; 1] {
        [[0.0]]
    }
    fn coriolis(_q: &[f64; 1], _qd: &[f64; 1]) -> [f64; 1] {
        [0.0]
    }
    fn gravity(q: &[f64; 1]) -> [f64; 1] {
        [G * q[0].cos()]
    }
    fn inverse_dynamics(q: &[f64; 1], _qd: &[f64; 1], qdd: &[f64; 1]) -> [f64; 1] {
        [qdd[0] + G * q[0].cos()]
    }
    fn forward_dynamics(q: &[f64; 1], _qd: &[f64; 1], tau: &[f64; 1]) -> [f64; 1] {
        [tau[0] - G * q[0].cos()]
    }
    fn kinetic_energy(_q: &[f64; 1], qd: &[f64; 1]) -> f64 {
        0.5 * qd[0] * qd[0]
    }
    fn potential_energy(q: &[f64; 1]) -> f64 {
        G * q[0].sin()
    }
}

impl Derivatives<1> for Pendulum {
    fn inverse_dynamics_derivatives(q: &[f64; 1], _qd: &[f64; 1], _qdd: &[f64; 1]) -> (JointMatrix<f64, 1>, JointMatrix<f64, 1>) {
        ([[-G * q[0].sin()]], [[0.0]])
    }
    fn forward_dynamics_derivatives(
        q: &[f64; 1],
        _qd: &[f64; 1],
        _tau: &[f64; 1],
    ) -> (JointMatrix<f64, 1>, JointMatrix<f64, 1>, JointMatrix<f64, 1>) {
        ([[G * q[0].sin()]], [[0.0]], [[1.0]])
    }
}

// What the trait promises, checked on this implementation.
fn main() {
    let (q, qd, qdd) = ([0.3], [1.0], [2.0]);
    let tau = Pendulum::inverse_dynamics(&q, &qd, &qdd);
    assert!((Pendulum::forward_dynamics(&q, &qd, &tau)[0] - qdd[0]).abs() < 1e-15);
    // τ = M q̈ + C q̇ + g.
    let expected = Pendulum::mass_matrix(&q)[0][0] * qdd[0] + Pendulum::coriolis(&q, &qd)[0] + Pendulum::gravity(&q)[0];
    assert_eq!(tau[0], expected);
}
