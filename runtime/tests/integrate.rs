//! The integrators against exact solutions: a harmonic oscillator (orders of convergence, energy
//! behaviour), a free mass under a torque that is constant or grows with time (RK4 is exact on
//! polynomials of degree ≤ 4), and a pendulum's energy. The control laws on the same models.
//! And none of the step functions, control laws, trajectories or shapes allocates.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;

use eomgen_runtime::control::{ComputedTorque, PdGravity, tool_force_torques};
use eomgen_runtime::geometry::Shape;
use eomgen_runtime::integrate::{State, rk4, rk4_with, semi_implicit_euler};
use eomgen_runtime::trajectory::{Profile, Segment, Setpoint, Trajectory, ViaPath};
use eomgen_runtime::{Dynamics, Kinematics, Pose2};

/// Counts each thread's allocations (the tests run in parallel threads).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // A const-initialised thread-local without a destructor needs no allocation to reach.
        let _ = ALLOCATIONS.try_with(|count| count.set(count.get() + 1));
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

/// A unit mass on a spring of stiffness ω² = 4 s⁻² (the spring stands in for "gravity"):
/// `q̈ = τ − 4 q`.
struct Oscillator;

const OMEGA: f64 = 2.0;

impl Dynamics<1> for Oscillator {
    fn mass_matrix(_: &[f64; 1]) -> [[f64; 1]; 1] {
        [[1.0]]
    }
    fn coriolis_matrix(_: &[f64; 1], _: &[f64; 1]) -> [[f64; 1]; 1] {
        [[0.0]]
    }
    fn coriolis(_: &[f64; 1], _: &[f64; 1]) -> [f64; 1] {
        [0.0]
    }
    fn gravity(q: &[f64; 1]) -> [f64; 1] {
        [OMEGA * OMEGA * q[0]]
    }
    fn inverse_dynamics(q: &[f64; 1], _: &[f64; 1], qdd: &[f64; 1]) -> [f64; 1] {
        [qdd[0] + OMEGA * OMEGA * q[0]]
    }
    fn forward_dynamics(q: &[f64; 1], _: &[f64; 1], tau: &[f64; 1]) -> [f64; 1] {
        [tau[0] - OMEGA * OMEGA * q[0]]
    }
    fn kinetic_energy(_: &[f64; 1], qd: &[f64; 1]) -> f64 {
        0.5 * qd[0] * qd[0]
    }
    fn potential_energy(q: &[f64; 1]) -> f64 {
        0.5 * OMEGA * OMEGA * q[0] * q[0]
    }
}

/// A point mass of 2 kg on a massless rod of 0.5 m, turning about base z in a vertical plane,
/// with viscous friction 0.1 N·m·s/rad: `M = m l²`, `g(q) = m g l cos q`.
struct Pendulum;

const MASS: f64 = 2.0;
const LENGTH: f64 = 0.5;
const G: f64 = 9.81;
const VISCOUS: f64 = 0.1;

impl Kinematics<1> for Pendulum {
    type Pose = Pose2;
    fn tool_pose(q: &[f64; 1]) -> Pose2 {
        Pose2 { x: LENGTH * q[0].cos(), y: LENGTH * q[0].sin(), phi: q[0] }
    }
    fn tool_transform(q: &[f64; 1]) -> [[f64; 4]; 4] {
        let (s, c) = q[0].sin_cos();
        [[c, -s, 0.0, LENGTH * c], [s, c, 0.0, LENGTH * s], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
    }
    fn jacobian(q: &[f64; 1]) -> [[f64; 1]; 3] {
        [[-LENGTH * q[0].sin()], [LENGTH * q[0].cos()], [1.0]]
    }
    fn jacobian_dot_qd(q: &[f64; 1], qd: &[f64; 1]) -> [f64; 3] {
        let (s, c) = q[0].sin_cos();
        [-LENGTH * c * qd[0] * qd[0], -LENGTH * s * qd[0] * qd[0], 0.0]
    }
}

impl Dynamics<1> for Pendulum {
    fn mass_matrix(_: &[f64; 1]) -> [[f64; 1]; 1] {
        [[MASS * LENGTH * LENGTH]]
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
    fn inverse_dynamics(q: &[f64; 1], qd: &[f64; 1], qdd: &[f64; 1]) -> [f64; 1] {
        [MASS * LENGTH * LENGTH * qdd[0] + MASS * G * LENGTH * q[0].cos() + VISCOUS * qd[0]]
    }
    fn forward_dynamics(q: &[f64; 1], qd: &[f64; 1], tau: &[f64; 1]) -> [f64; 1] {
        [(tau[0] - MASS * G * LENGTH * q[0].cos() - VISCOUS * qd[0]) / (MASS * LENGTH * LENGTH)]
    }
    fn kinetic_energy(_: &[f64; 1], qd: &[f64; 1]) -> f64 {
        0.5 * MASS * LENGTH * LENGTH * qd[0] * qd[0]
    }
    fn potential_energy(q: &[f64; 1]) -> f64 {
        MASS * G * LENGTH * q[0].sin()
    }
}

/// The oscillator's error at t = 2 s from q = 1 at rest (exact: cos 2t), with `steps` steps.
fn oscillator_error(steps: usize, step: fn(&State<1>, f64) -> State<1>) -> f64 {
    let h = 2.0 / steps as f64;
    let mut state = State::at_rest([1.0]);
    for _ in 0..steps {
        state = step(&state, h);
    }
    (state.q[0] - (OMEGA * 2.0).cos()).abs()
}

#[test]
fn rk4_converges_at_fourth_order_and_semi_implicit_euler_at_first() {
    let rk4_step = |state: &State<1>, h| rk4(Oscillator, state, &[0.0], h);
    let euler_step = |state: &State<1>, h| semi_implicit_euler(Oscillator, state, &[0.0], h);
    let (rk4_coarse, rk4_fine) = (oscillator_error(100, rk4_step), oscillator_error(200, rk4_step));
    let (euler_coarse, euler_fine) = (oscillator_error(1000, euler_step), oscillator_error(2000, euler_step));
    let (rk4_order, euler_order) = ((rk4_coarse / rk4_fine).log2(), (euler_coarse / euler_fine).log2());
    println!("RK4: error {rk4_coarse:.2e} → {rk4_fine:.2e}, order {rk4_order:.2}");
    println!("semi-implicit Euler: error {euler_coarse:.2e} → {euler_fine:.2e}, order {euler_order:.2}");
    assert!((rk4_order - 4.0).abs() < 0.1, "RK4 order {rk4_order}");
    assert!((euler_order - 1.0).abs() < 0.1, "semi-implicit Euler order {euler_order}");
    assert!(rk4_fine < 1e-8);
}

#[test]
fn semi_implicit_euler_keeps_the_oscillators_energy_bounded() {
    // 1000 periods at h = 0.01 s: explicit Euler would grow the energy by e^(ω² h t) ≈ e^(126);
    // the symplectic method's error stays within O(ω h) of the start, with no trend.
    let h = 0.01;
    let mut state = State { q: [1.0], qd: [0.0] };
    let start = state.energy(Oscillator);
    let mut worst: f64 = 0.0;
    let steps = (1000.0 * std::f64::consts::PI / h) as usize;
    for _ in 0..steps {
        state = semi_implicit_euler(Oscillator, &state, &[0.0], h);
        worst = worst.max((state.energy(Oscillator) - start).abs() / start);
    }
    println!("semi-implicit Euler over 1000 periods: worst relative energy error {worst:.2e}");
    assert!(worst < OMEGA * h, "{worst}");
}

#[test]
fn rk4_is_exact_for_a_free_mass_under_a_torque_polynomial_in_time() {
    // The oscillator's spring is cancelled by the torque, so q̈ = a + b t on top: q is a cubic.
    let (a, b) = (0.7, -0.3);
    let h = 0.25;
    let mut state = State { q: [0.2], qd: [-0.1] };
    let mut t = 0.0;
    for _ in 0..8 {
        let now = t;
        state = rk4_with(Oscillator, &state, h, |s, x| [OMEGA * OMEGA * x.q[0] + a + b * (now + s)]);
        t += h;
    }
    let expected_q = 0.2 - 0.1 * t + a * t * t / 2.0 + b * t * t * t / 6.0;
    let expected_qd = -0.1 + a * t + b * t * t / 2.0;
    assert!((state.q[0] - expected_q).abs() < 1e-14, "{} vs {expected_q}", state.q[0]);
    assert!((state.qd[0] - expected_qd).abs() < 1e-14);
    // A held torque, through `rk4`: q̈ = 1 − ω² q from rest is q = (1 − cos ωt)/ω², to O(h⁵) per step.
    let pushed = (0..10).fold(State::at_rest([0.0]), |x, _| rk4(Oscillator, &x, &[1.0], 0.05));
    let (c, s) = ((OMEGA * 0.5).cos(), (OMEGA * 0.5).sin());
    assert!((pushed.q[0] - (1.0 - c) / 4.0).abs() < 1e-6 && (pushed.qd[0] - s / 2.0).abs() < 1e-6, "{pushed:?}");
}

#[test]
fn rk4_keeps_a_frictionless_pendulums_energy() {
    // Friction is part of the model: adding it back as a torque makes the net frictionless.
    let h = 1e-3;
    let mut state = State { q: [0.3], qd: [2.0] };
    let start = state.energy(Pendulum);
    let mut worst: f64 = 0.0;
    for _ in 0..10_000 {
        state = rk4_with(Pendulum, &state, h, |_, x| [VISCOUS * x.qd[0]]);
        worst = worst.max((state.energy(Pendulum) - start).abs());
    }
    let scale = MASS * G * LENGTH;
    println!("pendulum, 10 s at 1 ms: worst energy drift {worst:.2e} J ({:.2e} of m g l)", worst / scale);
    assert!(worst / scale < 1e-10);
    // With friction it loses energy.
    let damped = (0..10_000).fold(State { q: [0.3], qd: [2.0] }, |x, _| rk4(Pendulum, &x, &[0.0], h));
    assert!(damped.energy(Pendulum) < start - 0.1);
}

#[test]
fn computed_torque_tracks_exactly_on_an_exact_model() {
    let motion = Segment::quintic([0.2], [1.4], 2.0);
    let controller = ComputedTorque::critically_damped(20.0);
    assert_eq!((controller.kp, controller.kd), ([400.0], [40.0]));
    let h = 1e-3;
    // Evaluated at every RK4 stage (continuous control), the tracking error is RK4's alone.
    let mut state = State::at_rest([0.2]);
    let mut worst: f64 = 0.0;
    for k in 0..2500 {
        let t = k as f64 * h;
        state = rk4_with(Pendulum, &state, h, |s, x| controller.torque(Pendulum, x, &motion.sample(t + s)));
        worst = worst.max((state.q[0] - motion.sample(t + h).q[0]).abs());
    }
    println!("computed torque, continuous: worst tracking error {worst:.2e} rad");
    assert!(worst < 1e-9);
    // An initial error decays as (1 + ω t) e^(−ω t).
    let mut state = State::at_rest([0.3]);
    let hold = Setpoint::hold([0.2]);
    for _ in 0..500 {
        state = rk4_with(Pendulum, &state, h, |_, x| controller.torque(Pendulum, x, &hold));
    }
    let expected = 0.1 * (1.0 + 20.0 * 0.5) * (-20.0f64 * 0.5).exp();
    assert!((state.q[0] - 0.2 - expected).abs() < 1e-9, "{} vs {expected}", state.q[0] - 0.2);
}

#[test]
fn pd_with_gravity_compensation_settles_on_its_setpoint() {
    let controller = PdGravity { kp: [20.0], kd: [3.0] };
    let setpoint = Setpoint::hold([1.0]);
    let mut state = State::at_rest([0.0]);
    for _ in 0..5000 {
        let tau = controller.torque(Pendulum, &state, &setpoint);
        state = rk4(Pendulum, &state, &tau, 1e-3);
    }
    assert!((state.q[0] - 1.0).abs() < 1e-6 && state.qd[0].abs() < 1e-5, "{state:?}");
    // Without gravity compensation a PD law sags by g(q)/kp.
    assert_eq!(controller.torque(Pendulum, &State::at_rest([1.0]), &setpoint), Pendulum::gravity(&[1.0]));
}

#[test]
fn a_tool_force_maps_through_the_jacobian_transpose() {
    // A horizontal pendulum (q = 0) holding a 1 N weight at its tip needs 0.5 N·m more.
    let load = tool_force_torques(Pendulum, &[0.0], &[0.0, -1.0, 0.0]);
    assert!((load[0] + LENGTH).abs() < 1e-15);
    // A pure moment acts on the joint directly; a force along the rod does nothing.
    assert_eq!(tool_force_torques(Pendulum, &[0.4], &[0.0, 0.0, 2.0]), [2.0]);
    let along = tool_force_torques(Pendulum, &[0.4], &[0.4f64.cos(), 0.4f64.sin(), 0.0]);
    assert!(along[0].abs() < 1e-16);
    // Virtual work: τ · q̇ equals f · v at the tool.
    let (q, qd, f) = ([0.7], [1.3], [0.2, -0.9, 0.05]);
    let tau = tool_force_torques(Pendulum, &q, &f);
    let jacobian = Pendulum::jacobian(&q);
    let v = [jacobian[0][0] * qd[0], jacobian[1][0] * qd[0], jacobian[2][0] * qd[0]];
    assert!((tau[0] * qd[0] - (f[0] * v[0] + f[1] * v[1] + f[2] * v[2])).abs() < 1e-15);
}

#[test]
fn the_step_functions_work_in_f32() {
    struct Spring32;
    impl Dynamics<1, f32> for Spring32 {
        fn mass_matrix(_: &[f32; 1]) -> [[f32; 1]; 1] {
            [[1.0]]
        }
        fn coriolis_matrix(_: &[f32; 1], _: &[f32; 1]) -> [[f32; 1]; 1] {
            [[0.0]]
        }
        fn coriolis(_: &[f32; 1], _: &[f32; 1]) -> [f32; 1] {
            [0.0]
        }
        fn gravity(q: &[f32; 1]) -> [f32; 1] {
            [q[0]]
        }
        fn inverse_dynamics(q: &[f32; 1], _: &[f32; 1], qdd: &[f32; 1]) -> [f32; 1] {
            [qdd[0] + q[0]]
        }
        fn forward_dynamics(q: &[f32; 1], _: &[f32; 1], tau: &[f32; 1]) -> [f32; 1] {
            [tau[0] - q[0]]
        }
        fn kinetic_energy(_: &[f32; 1], qd: &[f32; 1]) -> f32 {
            0.5 * qd[0] * qd[0]
        }
        fn potential_energy(q: &[f32; 1]) -> f32 {
            0.5 * q[0] * q[0]
        }
    }
    let mut state: State<1, f32> = State::at_rest([1.0]);
    for _ in 0..1000 {
        state = rk4(Spring32, &state, &[0.0], 1e-3);
    }
    assert!((state.q[0] - 1.0f32.cos()).abs() < 1e-5);
    let next = semi_implicit_euler(Spring32, &state, &[0.0], 1e-3);
    assert!(next.q[0] < state.q[0]);
    let controller: ComputedTorque<1, f32> = ComputedTorque::critically_damped(10.0);
    let tau = controller.torque(Spring32, &state, &Setpoint::hold([0.0]));
    assert!(tau[0].is_finite());
}

#[test]
fn nothing_in_a_control_loop_allocates() {
    let before = allocations();
    let path = black_box(ViaPath::spline([0.0, 0.5, 1.0], [[0.0], [0.7], [0.2]])).unwrap();
    let segment = Segment::quintic([0.0], [1.0], 1.0);
    let pd = PdGravity { kp: [20.0], kd: [3.0] };
    let computed = ComputedTorque::critically_damped(20.0);
    let mut state = State::at_rest([0.1]);
    for (t, setpoint) in path.samples(1e-3) {
        let tau = pd.torque(Pendulum, &state, &setpoint);
        state = rk4(Pendulum, &state, &tau, 1e-3);
        state = rk4_with(Pendulum, &state, 1e-3, |s, x| computed.torque(Pendulum, x, &segment.sample(t + s)));
        let load = tool_force_torques(Pendulum, &state.q, &[0.0, -1.0, 0.0]);
        state = semi_implicit_euler(Pendulum, &state, &load, 1e-3);
        black_box(Profile::quintic_with(0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0).at(t));
    }
    let tube = Shape::Tube { length: 0.13, width: 0.015, height: 0.015, wall: 0.001 };
    black_box(tube.body(tube.mass_for_density(2700.0), [-0.065, 0.0, 0.0]).inertia_about([0.0; 3]));
    black_box(state);
    let after = allocations();
    assert_eq!(after - before, 0, "the control loop allocated {} times", after - before);
    // The counter works: a Vec allocates.
    black_box(vec![1u8; 16]);
    assert!(allocations() > after, "the counting allocator saw nothing");
}
