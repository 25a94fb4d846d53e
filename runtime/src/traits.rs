/// The kinematics of one robot with `N` joint variables, as every generated module provides
/// them (its unit struct implements this trait by calling the module's functions).
///
/// A planar chain's module implements `Kinematics<N>` (`M = 3`, `Pose = Pose2`), a spatial
/// one's `Kinematics<N, T, 6>` (`Pose = Pose3`). The Jacobian's `M` rows are the tool frame
/// origin's velocity and the tool frame's angular velocity in the base frame, per unit joint
/// velocity (m/s and rad/s per rad/s or m/s):
///
/// | `M` | rows                          | robot   |
/// |-----|-------------------------------|---------|
/// | 3   | `vx, vy, ωz`                  | planar  |
/// | 6   | `vx, vy, vz, ωx, ωy, ωz`      | spatial |
///
/// Joint positions in rad (revolute, helical) or m (prismatic); lengths in m.
///
/// # Example
/// The 1-DOF pendulum of the [`Dynamics`] example is planar; see
/// [`tool_force_torques`](crate::control::tool_force_torques) for a spatial arm.
pub trait Kinematics<const N: usize, T = f64, const M: usize = 3> {
    /// The tool frame's pose in the base frame: [`Pose2`](crate::Pose2) for a planar robot,
    /// [`Pose3`](crate::Pose3) for a spatial one.
    type Pose;
    /// The tool frame's pose in the base frame.
    fn tool_pose(q: &[T; N]) -> Self::Pose;
    /// The homogeneous transform `0T_tool`, row-major, translation in m.
    fn tool_transform(q: &[T; N]) -> [[T; 4]; 4];
    /// The geometric Jacobian of the tool frame's origin in the base frame: rows `vx, vy, ωz`
    /// (`M = 3`, planar) or `vx, vy, vz, ωx, ωy, ωz` (`M = 6`, spatial), one column per joint.
    fn jacobian(q: &[T; N]) -> [[T; N]; M];
    /// `J̇(q, q̇) q̇`: the tool's acceleration in the base frame when `q̈ = 0`, in the
    /// Jacobian's rows (m/s², rad/s²), so that the tool accelerates at `J q̈ + J̇ q̇`.
    fn jacobian_dot_qd(q: &[T; N], qd: &[T; N]) -> [T; M];
}

/// The dynamics of one robot with `N` joint variables, planar or spatial, as every generated
/// module provides them (its unit struct implements this trait by calling the module's
/// functions). The integrators and controllers need only this trait.
///
/// Units: joint positions in rad (revolute, helical) or m (prismatic), velocities per second,
/// accelerations per second squared; torques in N·m (forces in N for prismatic joints).
/// Equations of motion: `M(q) q̈ + C(q, q̇) q̇ + g(q) + friction(q̇) = τ`.
///
/// # Example
/// A 1-DOF pendulum written by hand, the way a generated module implements the traits for its
/// unit struct (the other doc examples simulate and control it; it is `runtime/doc/pendulum.rs`):
#[doc = concat!("```\n", include_str!("../doc/pendulum.rs"), "```")]
pub trait Dynamics<const N: usize, T = f64> {
    /// The joint-space mass matrix `M(q)`, armature included.
    fn mass_matrix(q: &[T; N]) -> [[T; N]; N];
    /// The Coriolis matrix `C(q, q̇)` from Christoffel symbols (so `Ṁ − 2C` is skew).
    fn coriolis_matrix(q: &[T; N], qd: &[T; N]) -> [[T; N]; N];
    /// The Coriolis and centrifugal torques `C(q, q̇) q̇`.
    fn coriolis(q: &[T; N], qd: &[T; N]) -> [T; N];
    /// The gravity torques `g(q) = ∂V/∂q`.
    fn gravity(q: &[T; N]) -> [T; N];
    /// Joint torques for a motion: `M q̈ + C q̇ + g + friction`.
    fn inverse_dynamics(q: &[T; N], qd: &[T; N], qdd: &[T; N]) -> [T; N];
    /// Joint accelerations under torques: `q̈ = M⁻¹ (τ − C q̇ − g − friction)`.
    fn forward_dynamics(q: &[T; N], qd: &[T; N], tau: &[T; N]) -> [T; N];
    /// Kinetic energy `½ q̇ᵀ M q̇`, J (armature included).
    fn kinetic_energy(q: &[T; N], qd: &[T; N]) -> T;
    /// Potential energy in the gravity field, J, zero with every body at the base origin.
    fn potential_energy(q: &[T; N]) -> T;
}

/// A matrix over the joints, `[[T; N]; N]`: row `i`, column `j` for joints `i` and `j`.
pub type JointMatrix<T, const N: usize> = [[T; N]; N];

/// The derivatives of a robot's dynamics with `N` joint variables, as every generated module
/// provides them (its unit struct implements this trait by calling the module's functions):
/// what a linearisation ([`linearise`](crate::linearise)), LQR, MPC or iLQR needs.
///
/// Matrices are row `i`, column `j` = the derivative of output `i` by input `j`, in the units of
/// the [`Dynamics`]: N·m/rad and N·m·s/rad for `∂τ/∂q` and `∂τ/∂q̇` (N/m, N·s/m for prismatic
/// joints), s⁻² and s⁻¹ for `∂q̈/∂q` and `∂q̈/∂q̇`, `M⁻¹` in 1/(kg·m²) (1/kg). Coulomb friction,
/// constant away from `q̇ = 0`, adds nothing to them, at `q̇ = 0` too.
pub trait Derivatives<const N: usize, T = f64> {
    /// `(∂τ/∂q, ∂τ/∂q̇)` of `inverse_dynamics` at a motion; `∂τ/∂q̈` is `M(q)`.
    fn inverse_dynamics_derivatives(q: &[T; N], qd: &[T; N], qdd: &[T; N]) -> (JointMatrix<T, N>, JointMatrix<T, N>);
    /// `(∂q̈/∂q, ∂q̈/∂q̇, M⁻¹)` of `forward_dynamics` under torques `tau` (`∂q̈/∂τ = M⁻¹`).
    fn forward_dynamics_derivatives(
        q: &[T; N],
        qd: &[T; N],
        tau: &[T; N],
    ) -> (JointMatrix<T, N>, JointMatrix<T, N>, JointMatrix<T, N>);
}
