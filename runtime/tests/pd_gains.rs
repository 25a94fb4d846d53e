//! `PdGravity::critically_damped`: gains from the mass matrix's diagonal that make each joint's
//! decoupled closed loop critically damped. On a pendulum and on a gantry of two perpendicular
//! slides (whose mass matrix is diagonal) a step is the textbook `(1 + ω t) e^(−ω t)`, without
//! overshoot; on a two-link arm, whose joints are coupled, it overshoots a little.

use eomgen_runtime::Dynamics;
use eomgen_runtime::control::PdGravity;
use eomgen_runtime::integrate::{State, rk4_with};
use eomgen_runtime::trajectory::Setpoint;

const G: f64 = 9.81;

/// A point mass of 2 kg on a massless rod of 0.5 m, turning about base z in a vertical plane:
/// `M = m l² = 0.5 kg·m²`, `g(q) = m g l cos q`; no friction.
#[derive(Clone, Copy)]
struct Pendulum;

const MASS: f64 = 2.0;
const LENGTH: f64 = 0.5;
const INERTIA: f64 = MASS * LENGTH * LENGTH;

impl Dynamics<1> for Pendulum {
    fn mass_matrix(_: &[f64; 1]) -> [[f64; 1]; 1] {
        [[INERTIA]]
    }
    fn coriolis_matrix(_: &[f64; 1], _: &[f64; 1]) -> [[f64; 1]; 1] {
        [[0.0]]
    }
    fn coriolis(_: &[f64; 1], _: &[f64; 1]) -> [f64; 1] {
        [0.0]
    }
    fn gravity(q: &[f64; 1]) -> [f64; 1] {
        [MASS * G * LENGTH * q[0].cos()]
    }
    fn inverse_dynamics(q: &[f64; 1], _: &[f64; 1], qdd: &[f64; 1]) -> [f64; 1] {
        [INERTIA * qdd[0] + MASS * G * LENGTH * q[0].cos()]
    }
    fn forward_dynamics(q: &[f64; 1], _: &[f64; 1], tau: &[f64; 1]) -> [f64; 1] {
        [(tau[0] - MASS * G * LENGTH * q[0].cos()) / INERTIA]
    }
    fn kinetic_energy(_: &[f64; 1], qd: &[f64; 1]) -> f64 {
        0.5 * INERTIA * qd[0] * qd[0]
    }
    fn potential_energy(q: &[f64; 1]) -> f64 {
        MASS * G * LENGTH * q[0].sin()
    }
}

/// Two prismatic joints, along base x and then along base y (gravity −y): the first slide
/// carries both bodies (3 kg), the second its own (1 kg). `M = diag(3, 1)`, `g = [0, 1 · 9.81]`.
#[derive(Clone, Copy)]
struct Gantry;

const CARRIAGE: f64 = 2.0;
const SLIDE: f64 = 1.0;

impl Dynamics<2> for Gantry {
    fn mass_matrix(_: &[f64; 2]) -> [[f64; 2]; 2] {
        [[CARRIAGE + SLIDE, 0.0], [0.0, SLIDE]]
    }
    fn coriolis_matrix(_: &[f64; 2], _: &[f64; 2]) -> [[f64; 2]; 2] {
        [[0.0; 2]; 2]
    }
    fn coriolis(_: &[f64; 2], _: &[f64; 2]) -> [f64; 2] {
        [0.0; 2]
    }
    fn gravity(_: &[f64; 2]) -> [f64; 2] {
        [0.0, SLIDE * G]
    }
    fn inverse_dynamics(_: &[f64; 2], _: &[f64; 2], qdd: &[f64; 2]) -> [f64; 2] {
        [(CARRIAGE + SLIDE) * qdd[0], SLIDE * qdd[1] + SLIDE * G]
    }
    fn forward_dynamics(_: &[f64; 2], _: &[f64; 2], tau: &[f64; 2]) -> [f64; 2] {
        [tau[0] / (CARRIAGE + SLIDE), (tau[1] - SLIDE * G) / SLIDE]
    }
    fn kinetic_energy(_: &[f64; 2], qd: &[f64; 2]) -> f64 {
        0.5 * ((CARRIAGE + SLIDE) * qd[0] * qd[0] + SLIDE * qd[1] * qd[1])
    }
    fn potential_energy(q: &[f64; 2]) -> f64 {
        SLIDE * G * q[1]
    }
}

/// The textbook two-link arm in a vertical plane: uniform links of 1 kg and 1 m (centres of mass
/// at mid-length, `I = m l² / 12` about them), gravity −y, q = 0 stretched out along x.
#[derive(Clone, Copy)]
struct TwoLink;

const LINK_MASS: f64 = 1.0;
const LINK_LENGTH: f64 = 1.0;
const HALF: f64 = LINK_LENGTH / 2.0;
const LINK_INERTIA: f64 = LINK_MASS * LINK_LENGTH * LINK_LENGTH / 12.0;

impl TwoLink {
    /// `h = m₂ l₁ lc₂ sin q₂`, the factor of every Coriolis term.
    fn h(q: &[f64; 2]) -> f64 {
        LINK_MASS * LINK_LENGTH * HALF * q[1].sin()
    }
}

impl Dynamics<2> for TwoLink {
    fn mass_matrix(q: &[f64; 2]) -> [[f64; 2]; 2] {
        let coupling = LINK_MASS * LINK_LENGTH * HALF * q[1].cos();
        let m22 = LINK_INERTIA + LINK_MASS * HALF * HALF;
        let m12 = m22 + coupling;
        let m11 = LINK_INERTIA + LINK_MASS * HALF * HALF + LINK_MASS * LINK_LENGTH * LINK_LENGTH + m22 + 2.0 * coupling;
        [[m11, m12], [m12, m22]]
    }
    fn coriolis_matrix(q: &[f64; 2], qd: &[f64; 2]) -> [[f64; 2]; 2] {
        let h = TwoLink::h(q);
        [[-h * qd[1], -h * (qd[0] + qd[1])], [h * qd[0], 0.0]]
    }
    fn coriolis(q: &[f64; 2], qd: &[f64; 2]) -> [f64; 2] {
        let h = TwoLink::h(q);
        [-h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]), h * qd[0] * qd[0]]
    }
    fn gravity(q: &[f64; 2]) -> [f64; 2] {
        let (c1, c12) = (q[0].cos(), (q[0] + q[1]).cos());
        let g2 = LINK_MASS * G * HALF * c12;
        [(LINK_MASS * HALF + LINK_MASS * LINK_LENGTH) * G * c1 + g2, g2]
    }
    fn inverse_dynamics(q: &[f64; 2], qd: &[f64; 2], qdd: &[f64; 2]) -> [f64; 2] {
        let (m, c, g) = (TwoLink::mass_matrix(q), TwoLink::coriolis(q, qd), TwoLink::gravity(q));
        core::array::from_fn(|i| m[i][0] * qdd[0] + m[i][1] * qdd[1] + c[i] + g[i])
    }
    fn forward_dynamics(q: &[f64; 2], qd: &[f64; 2], tau: &[f64; 2]) -> [f64; 2] {
        let (m, c, g) = (TwoLink::mass_matrix(q), TwoLink::coriolis(q, qd), TwoLink::gravity(q));
        let rhs: [f64; 2] = core::array::from_fn(|i| tau[i] - c[i] - g[i]);
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        [(m[1][1] * rhs[0] - m[0][1] * rhs[1]) / det, (m[0][0] * rhs[1] - m[1][0] * rhs[0]) / det]
    }
    fn kinetic_energy(q: &[f64; 2], qd: &[f64; 2]) -> f64 {
        let m = TwoLink::mass_matrix(q);
        0.5 * (m[0][0] * qd[0] * qd[0] + 2.0 * m[0][1] * qd[0] * qd[1] + m[1][1] * qd[1] * qd[1])
    }
    fn potential_energy(q: &[f64; 2]) -> f64 {
        let (s1, s12) = (q[0].sin(), (q[0] + q[1]).sin());
        LINK_MASS * G * HALF * s1 + LINK_MASS * G * (LINK_LENGTH * s1 + HALF * s12)
    }
}

/// The natural frequency of every test, rad/s.
const OMEGA: f64 = 10.0;

/// The step, s, and the duration of every simulation, s (20 time constants 1/ω).
const STEP: f64 = 1e-3;
const DURATION: f64 = 2.0;

/// Simulates `robot` under `pd` from rest at `start` towards `target`, the law evaluated
/// continuously (`rk4_with`); calls `each(t, state)` after every step.
fn step_response<R: Dynamics<N> + Copy, const N: usize>(
    robot: R,
    pd: &PdGravity<N>,
    start: [f64; N],
    target: [f64; N],
    mut each: impl FnMut(f64, &State<N>),
) -> State<N> {
    let setpoint = Setpoint::hold(target);
    let mut state = State::at_rest(start);
    let steps = (DURATION / STEP).round() as usize;
    for k in 1..=steps {
        state = rk4_with(robot, &state, STEP, |_, x| pd.torque(robot, x, &setpoint));
        each(k as f64 * STEP, &state);
    }
    state
}

/// The error of a critically damped step of size `size` at time `t`: `size (1 + ω t) e^(−ω t)`.
fn critical_error(size: f64, t: f64) -> f64 {
    size * (1.0 + OMEGA * t) * (-OMEGA * t).exp()
}

#[test]
fn the_gains_come_from_the_mass_matrix_diagonal() {
    let pd = PdGravity::critically_damped(Pendulum, &[0.3], OMEGA);
    assert_eq!((pd.kp, pd.kd), ([INERTIA * OMEGA * OMEGA], [2.0 * INERTIA * OMEGA]));
    let pd = PdGravity::critically_damped(Gantry, &[0.0, 0.0], OMEGA);
    assert_eq!((pd.kp, pd.kd), ([300.0, 100.0], [60.0, 20.0]));
    // The arm's diagonal depends on q₂ (the elbow), and only M's diagonal is used.
    let q = [0.2, 0.9];
    let m = TwoLink::mass_matrix(&q);
    let pd = PdGravity::critically_damped(TwoLink, &q, OMEGA);
    assert_eq!(pd.kp, [m[0][0] * OMEGA * OMEGA, m[1][1] * OMEGA * OMEGA]);
    assert_eq!(pd.kd, [m[0][0] * 2.0 * OMEGA, m[1][1] * 2.0 * OMEGA]);
}

#[test]
fn a_step_of_the_pendulum_is_critically_damped_without_overshoot() {
    let (start, target) = (-0.4, 0.6);
    let pd = PdGravity::critically_damped(Pendulum, &[target], OMEGA);
    let mut worst: f64 = 0.0;
    let end = step_response(Pendulum, &pd, [start], [target], |t, state| {
        // It approaches the target from below and never passes it, nor turns back.
        assert!(state.q[0] <= target && state.qd[0] >= 0.0, "t = {t}: {state:?}");
        worst = worst.max((target - state.q[0] - critical_error(target - start, t)).abs());
    });
    println!("pendulum: worst distance from (1 + ω t) e^(−ω t), {worst:.1e} rad");
    assert!(worst < 1e-9, "{worst}");
    assert!((end.q[0] - target).abs() < 1e-6, "{end:?}");
}

#[test]
fn less_damping_than_critical_overshoots() {
    // The check above would see it: half the damping (ζ = 0.5) overshoots by e^(−π ζ/√(1−ζ²)),
    // 16 % of the step.
    let (start, target) = (-0.4, 0.6);
    let mut pd = PdGravity::critically_damped(Pendulum, &[target], OMEGA);
    pd.kd[0] /= 2.0;
    let mut highest = f64::MIN;
    step_response(Pendulum, &pd, [start], [target], |_, state| highest = highest.max(state.q[0]));
    let overshoot = (highest - target) / (target - start);
    assert!((overshoot - 0.163).abs() < 1e-3, "{overshoot}");
}

#[test]
fn each_slide_of_a_gantry_steps_critically_damped_at_its_own_inertia() {
    // The slides carry 3 kg and 1 kg: equal gains would give them different dynamics.
    let (start, target) = ([0.0, 0.0], [0.5, -0.2]);
    let pd = PdGravity::critically_damped(Gantry, &start, OMEGA);
    let mut worst: f64 = 0.0;
    step_response(Gantry, &pd, start, target, |t, state| {
        for j in 0..2 {
            let size = target[j] - start[j];
            let error = target[j] - state.q[j];
            // The error keeps the sign of the step: no overshoot.
            assert!(error * size >= 0.0, "joint {j}, t = {t}: {state:?}");
            worst = worst.max((error - critical_error(size, t)).abs());
        }
    });
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn on_a_coupled_arm_a_step_overshoots_a_little() {
    // Both joints at once, the gains at the target. The coupling through M's off-diagonal makes
    // one of the arm's motions less than critically damped (the decoupled design's limit, which
    // the documentation states): on this arm the elbow overshoots by 8.5 % of its step and the
    // shoulder by 1.4 %, and both settle.
    let (start, target) = ([-0.3, 0.2], [0.3, 0.8]);
    let pd = PdGravity::critically_damped(TwoLink, &target, OMEGA);
    let mut overshoot = [0.0f64; 2];
    let end = step_response(TwoLink, &pd, start, target, |_, state| {
        for j in 0..2 {
            overshoot[j] = overshoot[j].max((state.q[j] - target[j]) / (target[j] - start[j]));
        }
    });
    println!("two-link arm: overshoot {overshoot:?} of the step");
    assert!((0.01..0.02).contains(&overshoot[0]) && (0.08..0.09).contains(&overshoot[1]), "{overshoot:?}");
    assert!(end.q.iter().zip(target).all(|(q, target)| (q - target).abs() < 1e-4), "{end:?}");
}
