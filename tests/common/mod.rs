//! Support for the integration tests: random valid planar chains and states, their description
//! text, and the worst-error bookkeeping every cross-check reports.
// Each test crate that includes this module uses only part of it.
#![allow(dead_code, unused_macros)]

use std::f64::consts::{FRAC_PI_2, PI};

use eomgen_runtime::chain::{Api, Chain, Convention, Dh, Friction, JointKind, Row};
use eomgen_runtime::geometry::MassProperties;
use eomgen_runtime::reference::check_planar;
use rand::{Rng, SeedableRng};

/// Which way the current frame's axes point, which decides what a joint in it may do and
/// stays known through every configuration (joints only turn frames about base z).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Heading {
    /// z along ±base z, x and y in the plane: a revolute joint may turn here.
    Upright,
    /// z and x in the plane, y along ±base z: a prismatic joint may slide here.
    LyingXFlat,
    /// z and y in the plane, x along ±base z: a prismatic joint may slide here.
    LyingXUp,
}

impl Heading {
    /// After `Rz(theta)`; in a lying frame `theta` must be a multiple of π/2.
    fn after_rz(self, theta: f64) -> Heading {
        let quarter_turn = (theta.abs() - FRAC_PI_2).abs() < 1e-12;
        match self {
            Heading::Upright => Heading::Upright,
            Heading::LyingXFlat if quarter_turn => Heading::LyingXUp,
            Heading::LyingXUp if quarter_turn => Heading::LyingXFlat,
            lying => lying,
        }
    }

    /// After `Rx(alpha)`, `alpha` one of 0, ±π/2, π.
    fn after_rx(self, alpha: f64) -> Heading {
        let quarter_turn = (alpha.abs() - FRAC_PI_2).abs() < 1e-12;
        match self {
            Heading::Upright if quarter_turn => Heading::LyingXFlat,
            Heading::LyingXFlat if quarter_turn => Heading::Upright,
            // Rx about a vertical x keeps z in the plane for any alpha.
            heading => heading,
        }
    }
}

/// A nonzero length in ±[0.05, 0.8] m.
fn offset(rng: &mut impl Rng) -> f64 {
    let length = rng.gen_range(0.05..0.8);
    if rng.gen_bool(0.5) { length } else { -length }
}

/// A random row that keeps the chain planar, given the heading of the frame before it
/// (updated to the heading after it).
fn random_row(rng: &mut impl Rng, convention: Convention, heading: &mut Heading) -> Row {
    let alpha = [0.0, FRAC_PI_2, -FRAC_PI_2, PI][rng.gen_range(0..4)];
    // Standard rows turn by θ then α, modified rows by α then θ; the joint acts at θ.
    if convention == Convention::Modified {
        *heading = heading.after_rx(alpha);
    }
    let moving = rng.gen_bool(0.75);
    let (kind, theta) = match *heading {
        Heading::Upright => {
            let kind = if moving { JointKind::Revolute } else { JointKind::Fixed };
            (kind, rng.gen_range(-PI..PI))
        }
        // Lying frames allow only turns that keep x and y along the plane or base z.
        Heading::LyingXFlat | Heading::LyingXUp => {
            let kind = if moving { JointKind::Prismatic } else { JointKind::Fixed };
            (kind, [FRAC_PI_2, -FRAC_PI_2, PI][rng.gen_range(0..3)])
        }
    };
    *heading = heading.after_rz(theta);
    if convention == Convention::Standard {
        *heading = heading.after_rx(alpha);
    }

    let mut row = Row::new(kind, Dh { a: offset(rng), alpha, d: offset(rng), theta });
    if kind != JointKind::Fixed {
        if rng.gen_bool(0.3) {
            row.limits = Some([-rng.gen_range(0.5..3.0), rng.gen_range(0.5..3.0)]);
        }
        row.friction = Friction { viscous: rng.gen_range(0.0..0.5), coulomb: rng.gen_range(0.0..0.3) };
        if rng.gen_bool(0.5) {
            row.armature = rng.gen_range(0.05..0.3);
        }
    }
    // A joint moves either a body of its own or a rotor, so M(q) is positive definite.
    let may_be_massless = kind == JointKind::Fixed || row.armature > 0.0;
    if !may_be_massless || rng.gen_bool(0.7) {
        row.link = Some(random_inertial(rng));
    }
    row
}

/// A physically valid body: mass, centre of mass, and an inertia `R · diag · Rᵀ` whose
/// principal moments come from positive second moments (so they obey the triangle inequality).
fn random_inertial(rng: &mut impl Rng) -> MassProperties {
    let mass = rng.gen_range(0.1..3.0);
    let com = [(); 3].map(|()| rng.gen_range(-0.4..0.4));
    let [sx, sy, sz] = [(); 3].map(|()| mass * rng.gen_range(0.001..0.05));
    let principal = [sy + sz, sx + sz, sx + sy];
    let rotation = random_rotation(rng);
    let tensor = |i: usize, j: usize| (0..3).map(|k| rotation[i][k] * principal[k] * rotation[j][k]).sum();
    MassProperties {
        mass,
        com,
        inertia: [tensor(0, 0), tensor(1, 1), tensor(2, 2), tensor(0, 1), tensor(0, 2), tensor(1, 2)],
    }
}

/// `Rz(yaw) · Ry(pitch) · Rx(roll)` for random angles, row-major.
fn random_rotation(rng: &mut impl Rng) -> [[f64; 3]; 3] {
    let [(sz, cz), (sy, cy), (sx, cx)] = [(); 3].map(|()| rng.gen_range(-PI..PI).sin_cos());
    [
        [cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx],
        [sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx],
        [-sy, cy * sx, cy * cx],
    ]
}

/// A random valid planar chain: 1–8 rows mixing revolute, prismatic and fixed rows in either
/// convention, nonzero a, d and θ in every row, α ∈ {0, ±π/2, π}, random bodies (some rows
/// massless), friction, armature, limits and in-plane gravity, at least one joint variable,
/// and a tool frame whose x axis lies in the plane (so that the tool pose's φ is defined).
///
/// Panics if the chain fails [`check_planar`], which would be a bug here or there.
pub fn random_chain(rng: &mut impl Rng) -> Chain {
    let convention = if rng.gen_bool(0.5) { Convention::Standard } else { Convention::Modified };
    let row_count = rng.gen_range(1..=8);
    let rows = loop {
        let mut heading = Heading::Upright;
        let rows: Vec<Row> = (0..row_count).map(|_| random_row(rng, convention, &mut heading)).collect();
        // With the tool's x axis along base z, φ = atan2(R₁₀, R₀₀) would be atan2(0, 0).
        let tool_phi_defined = heading != Heading::LyingXUp;
        if tool_phi_defined && rows.iter().any(|row| row.kind != JointKind::Fixed) {
            break rows;
        }
    };
    let (sin, cos) = rng.gen_range(-PI..PI).sin_cos();
    let g = rng.gen_range(5.0..12.0);
    let chain = Chain { name: "random".into(), convention, gravity: [g * cos, g * sin, 0.0], rows, api: Api::Planar };
    if let Err(error) = check_planar(&chain) {
        panic!("random chain is not planar: {error}\n{}", to_toml(&chain));
    }
    chain
}

/// A random state for `dof` joints: positions in [−π, π) (rad or m), velocities in [−2, 2)
/// and accelerations in [−3, 3) per second (squared). Limits are not respected.
pub fn random_state(rng: &mut impl Rng, dof: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut uniform = |bound: f64| (0..dof).map(|_| rng.gen_range(-bound..bound)).collect();
    (uniform(PI), uniform(2.0), uniform(3.0))
}

pub use eomgen_codegen::to_toml;

/// The worst disagreement one cross-check sees over many cases.
///
/// Errors are `|a − e| / max(1, |a|, |e|)`: absolute for values below 1, relative above, the
/// measure `approx::relative_eq!` applies with `epsilon = max_relative = tolerance`.
pub struct Worst {
    check: &'static str,
    tolerance: f64,
    error: f64,
    values: usize,
    /// What produced the worst error: the case (chain description, state) and the values.
    worst_case: String,
}

impl Worst {
    pub fn new(check: &'static str, tolerance: f64) -> Worst {
        Worst { check, tolerance, error: 0.0, values: 0, worst_case: String::new() }
    }

    /// Compares `actual` with `expected` element by element; `case` describes the inputs and
    /// is called only when this is the worst error so far.
    pub fn record(&mut self, actual: &[f64], expected: &[f64], case: impl FnOnce() -> String) {
        assert_eq!(actual.len(), expected.len(), "{}: lengths differ", self.check);
        self.values += actual.len();
        let error = actual
            .iter()
            .zip(expected)
            .map(|(a, e)| (a - e).abs() / 1f64.max(a.abs()).max(e.abs()))
            // A NaN anywhere is the worst error there is.
            .map(|error| if error.is_nan() { f64::INFINITY } else { error })
            .fold(0.0, f64::max);
        if error > self.error {
            self.error = error;
            self.worst_case = format!(
                "{}
actual   {actual:?}
expected {expected:?}",
                case()
            );
        }
    }

    /// The worst error so far.
    #[allow(dead_code)]
    pub fn error(&self) -> f64 {
        self.error
    }

    /// Prints the worst error and panics, with its case, if it exceeds the tolerance.
    pub fn finish(self) {
        println!(
            "{}: worst error {:.2e} over {} values (tolerance {:.0e})",
            self.check, self.error, self.values, self.tolerance
        );
        assert!(
            self.error <= self.tolerance,
            "{}: error {:.3e} exceeds {:.0e} for\n{}",
            self.check,
            self.error,
            self.tolerance,
            self.worst_case
        );
    }
}

/// `a − b` wrapped to (−π, π], so angles that differ by whole turns compare equal.
pub fn angle_difference(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI { d - std::f64::consts::TAU } else { d }
}

/// A matrix's entries, row after row.
pub fn row_major(m: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    m.row_iter().flat_map(|row| row.iter().copied().collect::<Vec<_>>()).collect()
}

/// Every bundled description, `robots/*.toml`, sorted.
pub fn bundled_robots() -> Vec<std::path::PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    let mut robots: Vec<std::path::PathBuf> = std::fs::read_dir(dir)
        .expect("robots/ exists")
        .map(|entry| entry.expect("readable entry").path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "toml"))
        .collect();
    robots.sort();
    assert!(!robots.is_empty(), "no descriptions in robots/");
    robots
}

/// A generated function's return value written out flat, in `f64` (an `f32` value exactly):
/// matrices row-major, poses as `x, y, φ` or position then rotation.
pub trait Flatten {
    /// Appends the values to `out` (which allocates nothing if its capacity suffices).
    fn flatten_into(&self, out: &mut Vec<f64>);
}

macro_rules! flatten_scalar {
    ($($float:ident),*) => {$(
        impl Flatten for $float {
            fn flatten_into(&self, out: &mut Vec<f64>) {
                out.push(f64::from(*self));
            }
        }

        impl Flatten for eomgen_runtime::Pose3<$float> {
            fn flatten_into(&self, out: &mut Vec<f64>) {
                out.extend(self.position.map(f64::from));
                out.extend(self.rotation.into_iter().flatten().map(f64::from));
            }
        }

        impl Flatten for eomgen_runtime::Pose2<$float> {
            fn flatten_into(&self, out: &mut Vec<f64>) {
                out.extend([self.x, self.y, self.phi].map(f64::from));
            }
        }
    )*};
}

flatten_scalar!(f64, f32);

impl<A: Flatten, B: Flatten> Flatten for (A, B) {
    fn flatten_into(&self, out: &mut Vec<f64>) {
        self.0.flatten_into(out);
        self.1.flatten_into(out);
    }
}

impl<A: Flatten, B: Flatten, C: Flatten> Flatten for (A, B, C) {
    fn flatten_into(&self, out: &mut Vec<f64>) {
        self.0.flatten_into(out);
        self.1.flatten_into(out);
        self.2.flatten_into(out);
    }
}

impl<T: Flatten, const N: usize> Flatten for [T; N] {
    fn flatten_into(&self, out: &mut Vec<f64>) {
        for item in self {
            item.flatten_into(out);
        }
    }
}

/// The load the cross-checks put on the robot at its tool for the `_loaded` entries, `[fx, fy,
/// fz, mx, my, mz]` (N, N·m, base axes): every component non-zero, each exact in `f32`, so the
/// `f32` modules see the same load.
pub const TOOL_WRENCH: [f32; 6] = [0.75, -1.25, 0.5, 0.25, -0.375, 0.125];

/// [`TOOL_WRENCH`] in `f64`, as the reference and the derived graphs take it.
pub fn tool_wrench() -> [f64; 6] {
    TOOL_WRENCH.map(f64::from)
}

/// One catalogue entry of a bundled robot's module called at `(q, q̇, third)` (`third` is `q̈`,
/// or `τ` for `forward_dynamics`; a `_loaded` entry's load is [`TOOL_WRENCH`]), its outputs
/// flattened into `out` (cleared first).
pub type CallGenerated<const N: usize> =
    fn(eomgen_codegen::internal::Generated, &[f64; N], &[f64; N], &[f64; N], &mut Vec<f64>);

/// The [`CallGenerated`] of bundled robot module `$robot`: a match over the catalogue, which the
/// root build script writes from it (`OUT_DIR/call_entry.rs`). `call_generated!(module
/// path, scalar)` is the same call of any generated module in `f64` or `f32` (its outputs
/// flattened to `f64`), as a function item.
macro_rules! call_generated {
    ($robot:ident) => {{
        use eomgen::robots::$robot as robot;
        call_generated!(robot, f64) as $crate::common::CallGenerated<{ robot::DOF }>
    }};
    ($module:path, $float:ident) => {{
        use eomgen_codegen::internal::Generated;
        use $module as robot;
        /// `call_entry!`: a match over every entry, written from the catalogue by build.rs.
        mod entries {
            include!(concat!(env!("OUT_DIR"), "/call_entry.rs"));
        }
        fn call(
            entry: Generated,
            q: &[$float; robot::DOF],
            qd: &[$float; robot::DOF],
            third: &[$float; robot::DOF],
            out: &mut Vec<f64>,
        ) {
            use $crate::common::Flatten;
            out.clear();
            let wrench = &$crate::common::TOOL_WRENCH.map(<$float>::from);
            entries::call_entry!(entry, robot, q, qd, third, wrench, out);
        }
        call
    }};
}

/// One catalogue entry at one state, by `call` (`(entry, q, q̇, third)` → flattened outputs, the
/// compiled code or the derived graphs), and what the runtime's reference says it should be:
/// `(actual, expected, tolerance)`. The match is exhaustive, so a new entry does not compile
/// until it says how it is checked.
pub fn against_reference(
    entry: eomgen_codegen::internal::Generated,
    chain: &Chain,
    (q, qd, qdd): (&[f64], &[f64], &[f64]),
    call: Call,
) -> (Vec<f64>, Vec<f64>, f64) {
    use eomgen_codegen::internal::{Generated, reference_value};
    const TOLERANCE: f64 = 1e-10;
    let actual = || call(entry, q, qd, qdd);
    // The reference's value of an entry, the one lookup `eomgen eval` uses too.
    let reference = |of: Generated| {
        reference_value(of, chain, (q, qd, qdd), &tool_wrench()).unwrap_or_else(|| panic!("no reference {of:?}"))
    };
    match (entry, chain.api) {
        (Generated::ToolPose, Api::Planar) => {
            let (pose, expected) = (actual(), reference(entry));
            let phi_error = angle_difference(pose[2], expected[2]);
            (vec![pose[0], pose[1], phi_error], vec![expected[0], expected[1], 0.0], TOLERANCE)
        }
        (Generated::LinkPoses, Api::Planar) => {
            let (mut got, mut expected) = (Vec::new(), Vec::new());
            let frames = eomgen_runtime::reference::link_frames(chain, q);
            for ((pose, p), frame) in actual().chunks(3).zip(reference(entry).chunks(3)).zip(frames) {
                // A frame whose x axis leaves the plane has no in-plane angle; compare x, y only.
                let in_plane = frame.rotation[2][0].abs() < 1e-9;
                let phi_error = if in_plane { angle_difference(pose[2], p[2]) } else { 0.0 };
                got.extend([pose[0], pose[1], phi_error]);
                expected.extend([p[0], p[1], 0.0]);
            }
            (got, expected, TOLERANCE)
        }
        (Generated::MassMatrixWith, _) => (actual(), reference(Generated::MassMatrix), TOLERANCE),
        (Generated::InverseDynamicsWith, _) => (actual(), reference(Generated::InverseDynamics), TOLERANCE),
        (Generated::CoriolisMatrix, _) => {
            // N = Ṁ − 2C (Ṁ along q̇ by central differences) is skew, and C q̇ is the reference's
            // Coriolis torques.
            let (n, h, c) = (q.len(), 1e-5, actual());
            let shifted = |s: f64| {
                let q: Vec<f64> = q.iter().zip(qd).map(|(q, qd)| q + s * h * qd).collect();
                call(Generated::MassMatrix, &q, qd, qdd)
            };
            let (plus, minus) = (shifted(1.0), shifted(-1.0));
            let skew_part = |i: usize, j: usize| (plus[i * n + j] - minus[i * n + j]) / (2.0 * h) - 2.0 * c[i * n + j];
            // The differences' error grows with M and q̇: N's symmetric part is compared relative
            // to the size of Ṁ's terms.
            let largest = |v: &[f64]| v.iter().fold(1f64, |m, x| m.max(x.abs()));
            let scale = largest(&plus) * largest(qd);
            let mut got: Vec<f64> =
                (0..n * n).map(|k| (skew_part(k / n, k % n) + skew_part(k % n, k / n)) / scale).collect();
            got.extend((0..n).map(|i| (0..n).map(|j| c[i * n + j] * qd[j]).sum::<f64>()));
            let mut expected = vec![0.0; n * n];
            expected.extend(reference(Generated::Coriolis));
            (got, expected, 1e-7)
        }
        // Forward dynamics undoes the reference's inverse dynamics; the solve loses a few
        // digits on an ill-conditioned M.
        (Generated::ForwardDynamics | Generated::ForwardDynamicsWith, _) => {
            (call(entry, q, qd, &reference(Generated::InverseDynamics)), qdd.to_vec(), 1e-8)
        }
        // The derivatives against the reference's own: its RNEA on dual numbers, and for forward
        // dynamics −M⁻¹ ∂τ/∂x with M⁻¹ from its CRBA by Cholesky, under the torques that give
        // q̈ (the solve loses a few digits on an ill-conditioned M, as forward dynamics does).
        (Generated::ForwardDynamicsDerivatives, _) => {
            (call(entry, q, qd, &reference(Generated::InverseDynamics)), reference(entry), 1e-8)
        }
        // The parameters with their regressors give the reference's torques; the standard ones
        // hold, besides, the rows' moving mass, armature and friction.
        (Generated::StandardParameters, _) => {
            let pi = actual();
            let mut got = vec![pi.chunks(13).map(|joint| joint[9]).sum::<f64>()];
            let first = chain.rows.iter().position(|row| row.kind.variable().is_some()).unwrap_or(chain.rows.len());
            let mut expected = vec![chain.rows[first..].iter().filter_map(|row| row.link.map(|b| b.mass)).sum::<f64>()];
            let moving = chain.rows.iter().filter(|row| row.kind.variable().is_some());
            for (joint, row) in pi.chunks(13).zip(moving) {
                got.extend(&joint[10..]);
                expected.extend([row.armature, row.friction.viscous, row.friction.coulomb]);
            }
            got.extend(product(&call(Generated::Regressor, q, qd, qdd), &pi));
            expected.extend(reference(Generated::InverseDynamics));
            (got, expected, TOLERANCE)
        }
        (Generated::Regressor, _) => {
            let pi = call(Generated::StandardParameters, q, qd, qdd);
            (product(&actual(), &pi), reference(Generated::InverseDynamics), TOLERANCE)
        }
        // The base parameters' groupings are least-squares solutions at generation time, good to
        // the conditioning of the stacked regressor (a few digits fewer on a random chain).
        (Generated::BaseParameters | Generated::BaseRegressor, _) => {
            let beta = call(Generated::BaseParameters, q, qd, qdd);
            let y = call(Generated::BaseRegressor, q, qd, qdd);
            (product(&y, &beta), reference(Generated::InverseDynamics), 1e-8)
        }
        (
            Generated::ToolPose
            | Generated::LinkPoses
            | Generated::ToolTransform
            | Generated::Jacobian
            | Generated::JacobianDotQd
            | Generated::MassMatrix
            | Generated::Coriolis
            | Generated::Gravity
            | Generated::InverseDynamics
            | Generated::InverseDynamicsLoaded
            | Generated::InverseDynamicsDerivatives
            | Generated::KineticEnergy
            | Generated::PotentialEnergy
            | Generated::JointWrenches
            | Generated::JointWrenchesLoaded,
            _,
        ) => (actual(), reference(entry), TOLERANCE),
    }
}

/// `Y x` for a row-major `Y` of `x.len()` columns.
fn product(y: &[f64], x: &[f64]) -> Vec<f64> {
    y.chunks(x.len()).map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum()).collect()
}

/// `count` random planar chains, `count` random spatial ones (from `seed`), then the bundled
/// robots: what the checks of one function over every kind of chain run on.
pub fn random_and_bundled_chains(seed: u64, count: usize) -> Vec<Chain> {
    let mut rng = rand::rngs::SmallRng::seed_from_u64(seed);
    let mut chains: Vec<Chain> = (0..count).map(|_| random_chain(&mut rng)).collect();
    chains.extend((0..count).map(|_| random_spatial_chain(&mut rng)));
    chains.extend(bundled_robots().iter().map(|path| eomgen_codegen::load(path).unwrap_or_else(|e| panic!("{e}"))));
    chains
}

/// The Jacobian of `f` at `x` by central differences, `∂fᵢ/∂xⱼ` row-major, with the step
/// `step(xⱼ)` for each entry.
pub fn central_differences_by(x: &[f64], step: impl Fn(f64) -> f64, f: impl Fn(&[f64]) -> Vec<f64>) -> Vec<f64> {
    let columns: Vec<Vec<f64>> = (0..x.len())
        .map(|j| {
            let h = step(x[j]);
            let shifted = |s: f64| {
                let mut y = x.to_vec();
                y[j] += s * h;
                f(&y)
            };
            let (plus, minus) = (shifted(1.0), shifted(-1.0));
            plus.iter().zip(&minus).map(|(p, m)| (p - m) / (2.0 * h)).collect()
        })
        .collect();
    let rows = columns.first().map_or(0, Vec::len);
    (0..rows).flat_map(|i| columns.iter().map(move |column| column[i])).collect()
}

/// A generated function as a test calls it: `(entry, q, q̇, third)` → outputs, flattened (a
/// `_loaded` entry's load [`TOOL_WRENCH`]).
pub type Call<'a> = &'a dyn Fn(eomgen_codegen::internal::Generated, &[f64], &[f64], &[f64]) -> Vec<f64>;

/// The worst error of every catalogue entry against the reference ([`against_reference`]),
/// reported in catalogue order.
#[derive(Default)]
pub struct ReferenceCheck(std::collections::BTreeMap<eomgen_codegen::internal::Generated, Worst>);

impl ReferenceCheck {
    /// Checks every entry of `chain` at `state` by `call`; `case` describes the inputs.
    pub fn record_all(
        &mut self,
        chain: &Chain,
        state: (&[f64], &[f64], &[f64]),
        call: Call,
        case: impl Fn() -> String,
    ) {
        for entry in eomgen_codegen::internal::Generated::ALL {
            let (actual, expected, tolerance) = against_reference(entry, chain, state, call);
            let worst = self.0.entry(entry).or_insert_with(|| Worst::new(entry.name(), tolerance));
            worst.record(&actual, &expected, &case);
        }
    }

    /// Prints every entry's worst error; panics past a tolerance.
    pub fn finish(self) {
        assert_eq!(self.0.len(), eomgen_codegen::internal::Generated::ALL.len(), "an entry was never checked");
        for worst in self.0.into_values() {
            worst.finish();
        }
    }
}

// Random spatial chains: every row kind, both conventions, any twist, payloads on fixed rows,
// full inertia tensors and gravity in any direction.

/// A random valid spatial chain: 1–7 rows, revolute, helical (pitch ±[0.01, 0.2] m/rad),
/// prismatic or fixed (1/4 each), in either convention; α a multiple of π/2 in half the rows and any angle in the others; θ any
/// angle; a and d in ±[0.05, 0.8] m or zero (1/5 each); a body with a full, rotated inertia
/// tensor on most rows (a payload on 4/5 of the fixed rows); friction, armature and limits as in
/// [`random_chain`]; gravity of 5–12 m/s² in a random direction; at least one joint variable.
///
/// Retried until [`check_planar`] says the chain is spatial, so it is never planar.
pub fn random_spatial_chain(rng: &mut impl Rng) -> Chain {
    let convention = if rng.gen_bool(0.5) { Convention::Standard } else { Convention::Modified };
    let row_count = rng.gen_range(1..=7);
    let direction = random_rotation(rng).map(|row| row[2]);
    let g = rng.gen_range(5.0..12.0);
    loop {
        let rows: Vec<Row> = (0..row_count).map(|_| random_spatial_row(rng)).collect();
        let chain = Chain {
            name: "random_spatial".into(),
            convention,
            gravity: direction.map(|c| g * c),
            rows,
            api: Api::Spatial,
        };
        if chain.dof() > 0 && check_planar(&chain).is_err() {
            return chain;
        }
    }
}

/// `chain` with every other joint row placed as a URDF joint: the row as `pre · joint · post`
/// becomes an origin row `pre · T` whose joint is about (along) the axis `T⁻¹ z`, then a fixed
/// origin row `T⁻¹ · post` carrying the row's body, so that the chain is the same. `T` is a
/// quarter turn about x or y (an axis along ±y or ±x) half the time and any turn otherwise.
pub fn with_origin_rows(chain: &Chain, rng: &mut impl Rng) -> Chain {
    use eomgen_runtime::chain::{Factor, Origin, Placement};
    use nalgebra::{Isometry3, UnitQuaternion, Vector3};
    // URDF's roll, pitch and yaw of a rotation `Rz(yaw) Ry(pitch) Rx(roll)`, well-conditioned
    // at a pitch of ±π/2 (an x axis along z, which quarter turns make), where only roll ∓ yaw is
    // determined: roll 0 there.
    let origin = |pose: &Isometry3<f64>, axis: [f64; 3]| {
        let r = pose.rotation.to_rotation_matrix().into_inner();
        let across = r[(0, 0)].hypot(r[(1, 0)]);
        let pitch = (-r[(2, 0)]).atan2(across);
        let (roll, yaw) = if across < 1e-12 {
            (0.0, (-r[(0, 1)]).atan2(r[(1, 1)]))
        } else {
            (r[(2, 1)].atan2(r[(2, 2)]), r[(1, 0)].atan2(r[(0, 0)]))
        };
        Origin { xyz: pose.translation.vector.into(), rpy: [roll, pitch, yaw], axis }
    };
    let product = |factors: &[Factor]| factors.iter().fold(Isometry3::identity(), |pose, f| pose * f.isometry());
    let mut mixed = Vec::new();
    for (i, row) in chain.rows.iter().enumerate() {
        let (factors, moving) = row.factors(chain.convention);
        let Some(m) = moving.filter(|_| i % 2 == 1) else {
            mixed.push(row.clone());
            continue;
        };
        // The row as `pre · joint · post`, the joint about z at its offset.
        let (pre, post) = (product(&factors[..=m]), product(&factors[m + 1..]));
        let turn = if rng.gen_bool(0.5) {
            let quarter = [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y()][rng.gen_range(0..4)];
            UnitQuaternion::from_scaled_axis(quarter * FRAC_PI_2)
        } else {
            UnitQuaternion::from_scaled_axis(Vector3::new(rng.gen_range(-3.0..3.0), rng.gen_range(-3.0..3.0), 1.0))
        };
        // Exact for a quarter turn: the axis along x or y, not 1e-17 off it.
        let snap = |x: f64| {
            if x.abs() < 1e-15 {
                0.0
            } else if (x.abs() - 1.0).abs() < 1e-15 {
                x.signum()
            } else {
                x
            }
        };
        let axis = (turn.inverse() * Vector3::z()).map(snap);
        let joint = Row {
            placement: Placement::Origin(origin(&(pre * Isometry3::from_parts(Default::default(), turn)), axis.into())),
            link: None,
            shape: None,
            ..row.clone()
        };
        let rest = Isometry3::from_parts(Default::default(), turn.inverse()) * post;
        let fixed = Row { link: row.link, ..Row::new(JointKind::Fixed, origin(&rest, [0.0, 0.0, 1.0])) };
        mixed.extend([joint, fixed]);
    }
    Chain { rows: mixed, ..chain.clone() }
}

/// One row of [`random_spatial_chain`].
fn random_spatial_row(rng: &mut impl Rng) -> Row {
    let pitch = rng.gen_range(0.01..0.2) * if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
    let kinds = [JointKind::Revolute, JointKind::Helical { pitch }, JointKind::Prismatic, JointKind::Fixed];
    let kind = kinds[rng.gen_range(0..4)];
    let alpha =
        if rng.gen_bool(0.5) { [0.0, FRAC_PI_2, -FRAC_PI_2, PI][rng.gen_range(0..4)] } else { rng.gen_range(-PI..PI) };
    let mut length = || if rng.gen_bool(0.2) { 0.0 } else { offset(rng) };
    let (a, d) = (length(), length());
    let mut row = Row::new(kind, Dh { a, alpha, d, theta: rng.gen_range(-PI..PI) });
    let carries_body = match kind {
        JointKind::Revolute | JointKind::Helical { .. } | JointKind::Prismatic => {
            if rng.gen_bool(0.3) {
                row.limits = Some([-rng.gen_range(0.5..3.0), rng.gen_range(0.5..3.0)]);
            }
            row.friction = Friction { viscous: rng.gen_range(0.0..0.5), coulomb: rng.gen_range(0.0..0.3) };
            if rng.gen_bool(0.5) {
                row.armature = rng.gen_range(0.05..0.3);
            }
            // A joint moves a body of its own or a rotor, so M(q) is positive definite.
            row.armature == 0.0 || rng.gen_bool(0.7)
        }
        JointKind::Fixed => rng.gen_bool(0.8),
    };
    if carries_body {
        row.link = Some(random_inertial(rng));
    }
    row
}

// The harness of the reference self-checks, planar (`reference_crosscheck`) and spatial
// (`reference_spatial`): random cases, a check over them, finite differences, the power balance.

/// Identities that hold exactly in exact arithmetic: only rounding separates the two sides.
pub const EXACT: f64 = 1e-9;

/// Steps for the five-point central differences: in joint units (rad or m) for derivatives by
/// `q`, in seconds for the derivative along a motion.
///
/// The stencil's truncation error is `h⁴ |f⁽⁵⁾| / 30` and its rounding error about
/// `1.5 ε |f| / h`. By `q`, with lengths and energies of order 1–100, `h = 1e-3` leaves both
/// near 1e-11. Along a motion, the joint rates add up (eight joints at up to 2 rad/s turn the
/// tool at up to 16 rad/s), so `f⁽⁵⁾` is far larger: at `h = 1e-3` s truncation reached 2e-9,
/// at 2.5e-4 s it is ~1e-11, below the rounding floor of ~1e-10. Both sit well below
/// `FINITE_DIFFERENCE`.
pub const JOINT_STEP: f64 = 1e-3;
pub const TIME_STEP: f64 = 2.5e-4;
pub const FINITE_DIFFERENCE: f64 = 1e-8;

/// A random chain and a random state `(q, q̇, q̈)` on it.
pub struct Case {
    pub chain: Chain,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
}

impl Case {
    /// The description and state, to reproduce a failure.
    pub fn describe(&self) -> String {
        let (q, qd, qdd) = (&self.q, &self.qd, &self.qdd);
        format!("{}\nq = {q:?}\nqd = {qd:?}\nqdd = {qdd:?}", to_toml(&self.chain))
    }
}

/// `chains` chains from `random` with `states_per_chain` random states each, the same every run
/// for one `seed`.
pub fn random_cases(
    seed: u64,
    chains: usize,
    states_per_chain: usize,
    random: fn(&mut rand::rngs::StdRng) -> Chain,
) -> Vec<Case> {
    let mut rng = <rand::rngs::StdRng as rand::SeedableRng>::seed_from_u64(seed);
    let mut cases = Vec::new();
    for _ in 0..chains {
        let chain = random(&mut rng);
        for _ in 0..states_per_chain {
            let (q, qd, qdd) = random_state(&mut rng, chain.dof());
            cases.push(Case { chain: chain.clone(), q, qd, qdd });
        }
    }
    cases
}

/// Checks on every case that the two sides `sides` returns agree to `tolerance` (as [`Worst`]
/// measures), and prints the worst error.
pub fn check_cases(cases: &[Case], what: &'static str, tolerance: f64, sides: impl Fn(&Case) -> (Vec<f64>, Vec<f64>)) {
    let mut worst = Worst::new(what, tolerance);
    for case in cases {
        let (actual, expected) = sides(case);
        worst.record(&actual, &expected, || case.describe());
    }
    worst.finish();
}

/// `df/dt` at 0 by the five-point central stencil with step `h`.
pub fn derivative(f: impl Fn(f64) -> Vec<f64>, h: f64) -> Vec<f64> {
    let [minus_2, minus_1, plus_1, plus_2] = [-2.0, -1.0, 1.0, 2.0].map(|k| f(k * h));
    (0..minus_1.len()).map(|i| (minus_2[i] - 8.0 * minus_1[i] + 8.0 * plus_1[i] - plus_2[i]) / (12.0 * h)).collect()
}

/// `q + t · e_joint`.
pub fn moved(q: &[f64], joint: usize, t: f64) -> Vec<f64> {
    let mut q = q.to_vec();
    q[joint] += t;
    q
}

/// The two sides of the power balance along `q(t) = q + t q̇ + ½ t² q̈` driven by
/// `τ = ID(q, q̇, q̈)`: `q̇ᵀ (τ − friction)` and `d(T + V)/dt` at `t = 0` (five-point differences
/// with step `time_step`, s).
pub fn power_and_energy_rate(case: &Case, time_step: f64) -> (Vec<f64>, Vec<f64>) {
    use eomgen_runtime::reference::{friction, inverse_dynamics, kinetic_energy, potential_energy};
    let Case { chain, q, qd, qdd } = case;
    let energy = |t: f64| {
        let position: Vec<f64> = (0..q.len()).map(|i| q[i] + t * qd[i] + 0.5 * t * t * qdd[i]).collect();
        let velocity: Vec<f64> = (0..q.len()).map(|i| qd[i] + t * qdd[i]).collect();
        vec![kinetic_energy(chain, &position, &velocity) + potential_energy(chain, &position)]
    };
    let driving = inverse_dynamics(chain, q, qd, qdd) - friction(chain, qd);
    let power: f64 = qd.iter().zip(driving.iter()).map(|(v, tau)| v * tau).sum();
    (vec![power], derivative(energy, time_step))
}

/// The Python of `EOMGEN_PYTHON` if it can import `module`; otherwise `None` after one loud line
/// naming `check`, or a failure under `CI=true`.
#[allow(dead_code)]
pub fn python_importing(module: &str, check: &str) -> Option<String> {
    use std::io::Write;
    use std::process::Command;
    let problem = match std::env::var("EOMGEN_PYTHON") {
        Err(_) => "EOMGEN_PYTHON is not set".to_owned(),
        Ok(python) => match Command::new(&python).args(["-c", &format!("import {module}")]).output() {
            Ok(output) if output.status.success() => return Some(python),
            Ok(output) => format!(
                "EOMGEN_PYTHON={python} cannot import {module}: {}",
                String::from_utf8_lossy(&output.stderr).trim().lines().last().unwrap_or("")
            ),
            Err(error) => format!("EOMGEN_PYTHON={python} cannot be run: {error}"),
        },
    };
    let setup = "run `export EOMGEN_PYTHON=$(scripts/casadi-env.sh | tail -n1)` first";
    if std::env::var("CI").as_deref() == Ok("true") {
        panic!("{check} CANNOT RUN under CI=true: {problem}; {setup}");
    }
    // Straight to the process's stderr: the test harness captures `eprintln!` of passing tests.
    let _ = writeln!(std::io::stderr(), "{check} NOT RUN: {problem}; {setup}");
    None
}

/// A JSON number, or an array of them, or of arrays of them (row-major), flattened: what the
/// peers' scripts (CasADi, Pinocchio, MuJoCo) write.
pub fn json_numbers(value: &serde_json::Value) -> Vec<f64> {
    match value {
        serde_json::Value::Array(items) => items.iter().flat_map(json_numbers).collect(),
        serde_json::Value::Number(number) => vec![number.as_f64().expect("a finite number")],
        other => panic!("not a number: {other}"),
    }
}

/// `cargo <args>` in a user's crate at `dir`, building into `target` (the one folder every test's
/// user crate shares, so that one of them compiles the generator for all). The build
/// dependencies are built without debug info, explicitly: by default cargo builds them without
/// it for `cargo check` and `cargo clippy` but with it for `cargo build` when they share a crate
/// with the library (rust-lang/cargo#11252), so a test that runs clippy and then the crate
/// compiled the generator twice, a third of these tests' time.
pub fn users_cargo(dir: &std::path::Path, target: &std::path::Path, args: &[&str]) -> std::process::Command {
    let mut command = std::process::Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    command
        .args(args)
        .current_dir(dir)
        .env("CARGO_TARGET_DIR", target)
        .env("CARGO_PROFILE_DEV_BUILD_OVERRIDE_DEBUG", "false");
    command
}

/// Runs `command` and gives its standard output; a failure panics with the command and both of
/// its outputs.
pub fn run(command: &mut std::process::Command) -> String {
    let output = command.output().unwrap_or_else(|e| panic!("cannot run {command:?}: {e}"));
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(
        output.status.success(),
        "{command:?} failed\nstdout:\n{stdout}\nstderr:\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    stdout
}
