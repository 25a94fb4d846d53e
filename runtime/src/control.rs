//! Joint-space control laws on a robot's generated dynamics, and the joint torques of a force
//! at the tool.
//!
//! - [`PdGravity`]: `τ = g(q) + Kp (q_ref − q) + Kd (q̇_ref − q̇)`, a PD law with gravity
//!   compensation. Simple and robust; it tracks a moving setpoint with a lag that shrinks as the
//!   gains grow. [`PdGravity::critically_damped`] sizes its gains from `M(q)`'s diagonal.
//! - [`ComputedTorque`]: `τ = M(q) (q̈_ref + Kp e + Kd ė) + C(q, q̇) q̇ + g(q) + friction(q̇)`
//!   with `e = q_ref − q`, through the generated `inverse_dynamics`. On an exact model the error
//!   obeys `ë + Kd ė + Kp e = 0` for every joint, whatever the configuration.
//! - [`tool_force_torques`]: `Jᵀ f`, the joint torques that a wrench `f` at the tool frame is
//!   equivalent to (the seed paper's 1 N load): `[fx, fy, mz]` for a planar robot,
//!   `[fx, fy, fz, mx, my, mz]` for a spatial one.
//!
//! The control laws need only the [`Dynamics`], so they serve planar and spatial robots alike.
//!
//! Gains are per joint: `Kp` in s⁻², `Kd` in s⁻¹ for [`ComputedTorque`] (they shape the error
//! dynamics), N·m/rad and N·m·s/rad (N/m, N·s/m for prismatic joints) for [`PdGravity`]. The
//! robot is passed as a value of its unit struct, which only selects the equations. Nothing
//! allocates or panics.
//!
//! ```
//! # mod doc { include!("../doc/pendulum.rs"); }
//! # use doc::Pendulum; // the 1-DOF pendulum of the `Dynamics` example: 1 kg, 1 m, q = 0 horizontal
//! use eomgen_runtime::control::{ComputedTorque, PdGravity, tool_force_torques};
//! use eomgen_runtime::integrate::{self, State};
//! use eomgen_runtime::trajectory::Setpoint;
//!
//! // Raise the pendulum from rest at 0 to 0.5 rad by computed torque, ω = 10 rad/s, for 2 s.
//! let control = ComputedTorque::critically_damped(10.0);
//! let target = Setpoint::hold([0.5]);
//! let mut state = State::at_rest([0.0]);
//! for _ in 0..2000 {
//!     let tau = control.torque(Pendulum, &state, &target);
//!     state = integrate::rk4(Pendulum, &state, &tau, 1e-3);
//! }
//! // The error decays as (1 + ω t) e^(−ω t): 21 e^(−20) · 0.5 rad ≈ 2e-8 rad after 2 s.
//! assert!((state.q[0] - 0.5).abs() < 1e-7);
//!
//! // Held at its setpoint, PD with gravity compensation gives gravity's torque alone.
//! let pd = PdGravity::critically_damped(Pendulum, &[0.5], 10.0); // Kp = M ω² = 100, Kd = 2 M ω = 20
//! assert_eq!((pd.kp, pd.kd), ([100.0], [20.0]));
//! let held = pd.torque(Pendulum, &State::at_rest([0.5]), &target);
//! assert!((held[0] - 9.81 * 0.5f64.cos()).abs() < 1e-15);
//!
//! // A 1 N weight at the tool, 1 m out: Jᵀ f = −cos q.
//! let from_load = tool_force_torques(Pendulum, &[0.5], &[0.0, -1.0, 0.0]);
//! assert!((from_load[0] + 0.5f64.cos()).abs() < 1e-15);
//! ```

use crate::integrate::{Scalar, State};
use crate::trajectory::Setpoint;
use crate::{Dynamics, Kinematics};

/// Joint PD control with gravity compensation: `τ = g(q) + Kp (q_ref − q) + Kd (q̇_ref − q̇)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PdGravity<const N: usize, T = f64> {
    /// Stiffness per joint, N·m/rad (N/m for prismatic joints).
    pub kp: [T; N],
    /// Damping per joint, N·m·s/rad (N·s/m for prismatic joints).
    pub kd: [T; N],
}

impl<const N: usize, T: Scalar> PdGravity<N, T> {
    /// Gains that make each joint's closed loop critically damped with natural frequency `omega`
    /// (rad/s) about the configuration `q`: `Kp_i = M_ii(q) ω²`, `Kd_i = 2 M_ii(q) ω`, from the
    /// diagonal of `robot`'s mass matrix (armature included).
    ///
    /// The assumption is that each joint moves alone: with gravity compensated, joint `i` then
    /// obeys `M_ii ë + Kd_i ė + Kp_i e = 0`, that is `ë + 2ω ė + ω² e = 0` (`e = q_ref − q`),
    /// and a step's error decays as `(1 + ω t) e^(−ω t)`, without overshoot. That is exact for
    /// a single joint whose inertia does not change with `q`; on an arm, the joints' coupling (the
    /// off-diagonal of `M`, and `C(q, q̇) q̇`) and the change of `M` away from `q` make it an
    /// approximation, good while `M` is near diagonal and near `M(q)` along the motion. Coupling
    /// lowers the damping of some motions below critical, so a step of several joints at once may
    /// overshoot: on the textbook two-link arm (uniform links of 1 kg and 1 m, gains at the
    /// target), a step of 0.6 rad at both joints overshoots by 1.4 % at the shoulder and 8.5 % at
    /// the elbow. Friction adds damping. For error dynamics that are critically damped whatever
    /// the coupling and the configuration, use [`ComputedTorque::critically_damped`].
    ///
    /// ```
    /// # mod doc { include!("../doc/pendulum.rs"); }
    /// # use doc::Pendulum; // the 1-DOF pendulum of the `Dynamics` example: M = 1 kg·m², q = 0 horizontal
    /// use eomgen_runtime::control::PdGravity;
    /// use eomgen_runtime::integrate::{self, State};
    /// use eomgen_runtime::trajectory::Setpoint;
    ///
    /// // A step from rest at 0 to 0.5 rad, ω = 10 rad/s: Kp = M ω² = 100, Kd = 2 M ω = 20.
    /// let pd = PdGravity::critically_damped(Pendulum, &[0.5], 10.0);
    /// assert_eq!((pd.kp, pd.kd), ([100.0], [20.0]));
    /// let target = Setpoint::hold([0.5]);
    /// let mut state = State::at_rest([0.0]);
    /// for _ in 0..2000 {
    ///     let tau = pd.torque(Pendulum, &state, &target);
    ///     state = integrate::rk4(Pendulum, &state, &tau, 1e-3);
    ///     assert!(state.q[0] <= 0.5); // no overshoot
    /// }
    /// // The error decays as (1 + ω t) e^(−ω t): 21 e^(−20) · 0.5 rad ≈ 2e-8 rad after 2 s.
    /// assert!((state.q[0] - 0.5).abs() < 1e-7);
    /// ```
    pub fn critically_damped<R: Dynamics<N, T>>(_robot: R, q: &[T; N], omega: T) -> PdGravity<N, T> {
        let m = R::mass_matrix(q);
        let two_omega = T::from_f64(2.0) * omega;
        PdGravity {
            kp: core::array::from_fn(|j| m[j][j] * omega * omega),
            kd: core::array::from_fn(|j| m[j][j] * two_omega),
        }
    }

    /// The torques that drive `robot` from `state` towards `setpoint` (its acceleration is not
    /// used).
    pub fn torque<R: Dynamics<N, T>>(&self, _robot: R, state: &State<N, T>, setpoint: &Setpoint<N, T>) -> [T; N] {
        let gravity = R::gravity(&state.q);
        core::array::from_fn(|j| {
            gravity[j] + self.kp[j] * (setpoint.q[j] - state.q[j]) + self.kd[j] * (setpoint.qd[j] - state.qd[j])
        })
    }
}

/// Computed-torque control (feedback linearisation): `τ = ID(q, q̇, q̈_ref + Kp e + Kd ė)` with
/// `e = q_ref − q`, `ID` the generated inverse dynamics (friction included).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComputedTorque<const N: usize, T = f64> {
    /// Per joint, s⁻²: the square of the error dynamics' natural frequency.
    pub kp: [T; N],
    /// Per joint, s⁻¹: twice the damping ratio times the natural frequency.
    pub kd: [T; N],
}

impl<const N: usize, T: Scalar> ComputedTorque<N, T> {
    /// Critically damped error dynamics with natural frequency `omega` (rad/s) at every joint:
    /// `Kp = ω²`, `Kd = 2ω`. An error decays as `(1 + ω t) e^(−ω t)`.
    pub fn critically_damped(omega: T) -> ComputedTorque<N, T> {
        ComputedTorque { kp: [omega * omega; N], kd: [T::from_f64(2.0) * omega; N] }
    }

    /// The torques that make `robot`, in `state`, follow `setpoint`.
    pub fn torque<R: Dynamics<N, T>>(&self, _robot: R, state: &State<N, T>, setpoint: &Setpoint<N, T>) -> [T; N] {
        let qdd: [T; N] = core::array::from_fn(|j| {
            setpoint.qdd[j] + self.kp[j] * (setpoint.q[j] - state.q[j]) + self.kd[j] * (setpoint.qd[j] - state.qd[j])
        });
        R::inverse_dynamics(&state.q, &state.qd, &qdd)
    }
}

/// The joint torques `Jᵀ f` equivalent to the wrench `f` (N and N·m, in the base frame) acting at
/// the tool frame's origin, through the generated Jacobian: `f = [fx, fy, mz]` for a planar
/// robot (`M = 3`), `[fx, fy, fz, mx, my, mz]` for a spatial one (`M = 6`), in the order of the
/// Jacobian's rows ([`Kinematics`]).
///
/// Under an external wrench `f` the equations of motion become
/// `M q̈ + C q̇ + g + friction = τ + Jᵀ f`: to simulate it, pass `τ + Jᵀ f` to
/// `forward_dynamics`; to move along a trajectory while carrying it, the motors must supply
/// `inverse_dynamics(q, q̇, q̈) − Jᵀ f`. A 1 N weight hanging at the tool is `f = [0, −1, 0]`
/// for a planar robot with gravity along −y, `[0, 0, −1, 0, 0, 0]` for a spatial one with
/// gravity along −z.
///
/// ```
/// use eomgen_runtime::control::tool_force_torques;
/// use eomgen_runtime::{Kinematics, Pose3};
///
/// // A spatial arm of one joint: a 0.5 m link turning about base y (the tool at
/// // 0.5 (cos q, 0, −sin q)), written as a generated spatial module implements the trait.
/// struct Pitch;
/// const L: f64 = 0.5;
/// impl Kinematics<1, f64, 6> for Pitch {
///     type Pose = Pose3;
///     fn tool_pose(q: &[f64; 1]) -> Pose3 {
///         Pose3::from_transform(&Pitch::tool_transform(q))
///     }
///     fn tool_transform(q: &[f64; 1]) -> [[f64; 4]; 4] {
///         let (s, c) = q[0].sin_cos();
///         [[c, 0.0, s, L * c], [0.0, 1.0, 0.0, 0.0], [-s, 0.0, c, -L * s], [0.0, 0.0, 0.0, 1.0]]
///     }
///     fn jacobian(q: &[f64; 1]) -> [[f64; 1]; 6] {
///         // vx, vy, vz = ω × p with ω = ŷ, then ωx, ωy, ωz.
///         let (s, c) = q[0].sin_cos();
///         [[-L * s], [0.0], [-L * c], [0.0], [1.0], [0.0]]
///     }
///     fn jacobian_dot_qd(q: &[f64; 1], qd: &[f64; 1]) -> [f64; 6] {
///         // The tip's centripetal acceleration, −L q̇² (cos q, 0, −sin q).
///         let (s, c, w2) = (q[0].sin(), q[0].cos(), qd[0] * qd[0]);
///         [-L * c * w2, 0.0, L * s * w2, 0.0, 0.0, 0.0]
///     }
/// }
///
/// // Horizontal (q = 0) with a 1 N weight at the tip, gravity −z: the weight's moment about
/// // +y is 0.5 N·m.
/// let from_load = tool_force_torques(Pitch, &[0.0], &[0.0, 0.0, -1.0, 0.0, 0.0, 0.0]);
/// assert!((from_load[0] - 0.5).abs() < 1e-15);
/// // A moment about the joint axis acts on the joint directly; one about base x does nothing.
/// assert_eq!(tool_force_torques(Pitch, &[0.3], &[0.0, 0.0, 0.0, 0.0, 2.0, 0.0]), [2.0]);
/// assert_eq!(tool_force_torques(Pitch, &[0.3], &[0.0, 0.0, 0.0, 2.0, 0.0, 0.0]), [0.0]);
/// let tip = Pitch::tool_pose(&[0.3]).position;
/// assert!((tip[0] - L * 0.3f64.cos()).abs() < 1e-16 && (tip[2] + L * 0.3f64.sin()).abs() < 1e-16);
/// ```
pub fn tool_force_torques<R: Kinematics<N, T, M>, const N: usize, T: Scalar, const M: usize>(
    _robot: R,
    q: &[T; N],
    f: &[T; M],
) -> [T; N] {
    let jacobian = R::jacobian(q);
    core::array::from_fn(|j| (0..M).fold(T::from_f64(0.0), |sum, k| sum + jacobian[k][j] * f[k]))
}
