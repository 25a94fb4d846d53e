//! Numbers at a state, by either engine: the generic reference (`eomgen_runtime::reference`)
//! or the derived equations (the same expression graphs the emitted code is rendered from).
//! `eomgen eval` prints a [`Record`] per state as one line of JSON; the cross-checks compare the
//! engines through [`Symbolic`].

use std::f64::consts::PI;

use eomgen_runtime::Pose2;
use eomgen_runtime::chain::{Api, Chain};
use eomgen_runtime::reference;
use nalgebra::{Dim, Matrix, RawStorage};

use crate::algebra::graph::Arg;
use crate::catalogue::model::Model;
use crate::catalogue::{Function, Generated, Inputs, functions};

/// Which engine computes an [`Evaluation`]; in JSON `"reference"` or `"symbolic"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// The runtime's generic FK, RNEA and CRBA on nalgebra.
    Reference,
    /// The closed-form equations eomgen derives and emits.
    Symbolic,
}

/// A state `(q, q̇, q̈)`: rad, rad/s, rad/s² for revolute joints, m, m/s, m/s² for prismatic
/// ones. In JSON `{"q": [..], "qd": [..], "qdd": [..]}`, `qd` and `qdd` optional (empty).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct State {
    /// Joint positions.
    pub q: Vec<f64>,
    /// Joint velocities.
    #[serde(default)]
    pub qd: Vec<f64>,
    /// Joint accelerations.
    #[serde(default)]
    pub qdd: Vec<f64>,
}

/// Kinematics and dynamics at one state; `eomgen eval --help` and the README say what each
/// key of the JSON is.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Evaluation {
    /// The tool frame's planar pose (planar API only); `phi` wrapped to (−π, π] by both
    /// methods.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tool_pose: Option<PoseJson>,
    /// `0T_tool`, 4×4, row-major rows; translation in m.
    pub tool_transform: Vec<Vec<f64>>,
    /// Rows vx, vy (m/s), ωz (rad/s) for the planar API; vx, vy, vz (m/s), ωx, ωy, ωz (rad/s)
    /// for the spatial one; one column per joint.
    pub jacobian: Vec<Vec<f64>>,
    /// `M(q)`, armature on the diagonal.
    pub mass_matrix: Vec<Vec<f64>>,
    /// `C(q, q̇) q̇`.
    pub coriolis: Vec<f64>,
    /// `g(q)`.
    pub gravity: Vec<f64>,
    /// `M q̈ + C q̇ + g + friction`, armature included in `M`.
    pub tau: Vec<f64>,
}

/// [`Pose2`] as JSON `{x, y, phi}`, `phi` wrapped to (−π, π].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PoseJson {
    /// m
    pub x: f64,
    /// m
    pub y: f64,
    /// rad, in (−π, π].
    pub phi: f64,
}

impl From<Pose2> for PoseJson {
    fn from(p: Pose2) -> PoseJson {
        PoseJson { x: p.x, y: p.y, phi: wrapped(p.phi) }
    }
}

/// `phi` as the same direction in (−π, π]: the reference's `atan2` range, with −π taken as π.
/// An angle already in range is returned unchanged (to the bit).
fn wrapped(phi: f64) -> f64 {
    if -PI < phi && phi <= PI {
        return phi;
    }
    let turned = phi.sin().atan2(phi.cos());
    if turned <= -PI { PI } else { turned }
}

/// One line of `eomgen eval`'s output: what was evaluated and how, then the numbers.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Record<'c> {
    /// The description's `name`.
    pub robot: &'c str,
    /// The engine.
    pub method: Method,
    /// Whether the chain has the planar API (`tool_pose` and a 3-row `jacobian`) rather than
    /// the spatial one (no `tool_pose`, a 6-row `jacobian`).
    pub planar: bool,
    /// The number of joint variables.
    pub dof: usize,
    /// The state evaluated, zeros filled in.
    #[serde(flatten)]
    pub state: State,
    /// The numbers.
    #[serde(flatten)]
    pub evaluation: Evaluation,
}

/// One chain ready to evaluate many states with one method: the symbolic engine derives the
/// equations once, here.
pub struct Evaluator<'c> {
    chain: &'c Chain,
    engine: Engine,
}

/// The engine of an [`Evaluator`], with what it prepared.
enum Engine {
    Reference,
    Symbolic(Symbolic),
}

impl<'c> Evaluator<'c> {
    /// Prepares `chain` for `method` (the symbolic engine derives its equations).
    pub fn new(chain: &'c Chain, method: Method) -> Evaluator<'c> {
        let engine = match method {
            Method::Reference => Engine::Reference,
            Method::Symbolic => Engine::Symbolic(Symbolic::new(chain)),
        };
        Evaluator { chain, engine }
    }

    /// The state (each slice of length DOF) and its numbers, as `eomgen eval` prints them.
    pub fn record(&self, state: State) -> Record<'c> {
        let evaluation = self.evaluate(&state.q, &state.qd, &state.qdd);
        let method = match self.engine {
            Engine::Reference => Method::Reference,
            Engine::Symbolic(_) => Method::Symbolic,
        };
        let planar = self.chain.api == Api::Planar;
        Record { robot: &self.chain.name, method, planar, dof: self.chain.dof(), state, evaluation }
    }

    /// Evaluates the chain at `(q, q̇, q̈)` (each of length DOF).
    pub fn evaluate(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Evaluation {
        match &self.engine {
            Engine::Symbolic(symbolic) => symbolic.evaluate(q, qd, qdd),
            Engine::Reference => reference_evaluation(self.chain, q, qd, qdd),
        }
    }
}

/// A matrix as its rows.
fn rows<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(matrix: &Matrix<f64, R, C, S>) -> Vec<Vec<f64>> {
    matrix.row_iter().map(|row| row.iter().copied().collect()).collect()
}

/// [`Evaluation`] by the runtime's reference algorithms.
fn reference_evaluation(chain: &Chain, q: &[f64], qd: &[f64], qdd: &[f64]) -> Evaluation {
    let vector = |v: nalgebra::DVector<f64>| v.iter().copied().collect();
    let (tool_pose, jacobian) = match chain.api {
        Api::Planar => (Some(reference::tool_pose(chain, q).into()), reference::jacobian(chain, q)),
        Api::Spatial => (None, reference::spatial_jacobian(chain, q)),
    };
    Evaluation {
        tool_pose,
        tool_transform: rows(&reference::tool_transform(chain, q)),
        jacobian: rows(&jacobian),
        mass_matrix: rows(&reference::mass_matrix(chain, q)),
        coriolis: vector(reference::coriolis(chain, q, qd)),
        gravity: vector(reference::gravity(chain, q)),
        tau: vector(reference::inverse_dynamics(chain, q, qd, qdd)),
    }
}

/// The derived functions of one chain, ready to evaluate many states.
pub struct Symbolic {
    dof: usize,
    api: Api,
    functions: Vec<Function>,
}

impl Symbolic {
    /// Derives the equations of `chain` and lowers them to the generated functions' graphs.
    pub fn new(chain: &Chain) -> Symbolic {
        let model = Model::derive(chain);
        Symbolic { dof: model.dof(), api: chain.api, functions: functions(&model) }
    }

    /// Evaluates the generated function `generated`, outputs flattened row-major; the third
    /// slice is `q̈`, or `τ` for `forward_dynamics`.
    pub fn call(&self, generated: Generated, q: &[f64], qd: &[f64], qdd_or_tau: &[f64]) -> Vec<f64> {
        let function = self.functions.iter().find(|f| f.generated == generated).expect("every entry is lowered");
        function.eval(Inputs(&[(Arg::Q, q), (Arg::Qd, qd), (Arg::Qdd, qdd_or_tau), (Arg::Tau, qdd_or_tau)]))
    }

    /// [`Symbolic::call`] with, per output, a first-order bound on the error of the generated
    /// code in a floating-point type of unit roundoff `u` (`f32::EPSILON / 2` for `f32` code)
    /// at these exact inputs.
    pub fn call_with_error_bound(
        &self,
        generated: Generated,
        q: &[f64],
        qd: &[f64],
        qdd_or_tau: &[f64],
        u: f64,
    ) -> (Vec<f64>, Vec<f64>) {
        let function = self.functions.iter().find(|f| f.generated == generated).expect("every entry is lowered");
        let inputs = Inputs(&[(Arg::Q, q), (Arg::Qd, qd), (Arg::Qdd, qdd_or_tau), (Arg::Tau, qdd_or_tau)]);
        function.eval_with_error_bound(inputs, u)
    }

    /// Evaluates the chain at `(q, q̇, q̈)` (each of length DOF).
    pub fn evaluate(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Evaluation {
        let n = self.dof;
        let tool_pose = (self.api == Api::Planar).then(|| {
            let pose = self.call(Generated::ToolPose, q, qd, qdd);
            Pose2 { x: pose[0], y: pose[1], phi: pose[2] }.into()
        });
        let rows = |flat: Vec<f64>| flat.chunks(n).map(<[f64]>::to_vec).collect();
        Evaluation {
            tool_pose,
            tool_transform: self.call(Generated::ToolTransform, q, qd, qdd).chunks(4).map(<[f64]>::to_vec).collect(),
            jacobian: rows(self.call(Generated::Jacobian, q, qd, qdd)),
            mass_matrix: rows(self.call(Generated::MassMatrix, q, qd, qdd)),
            coriolis: self.call(Generated::Coriolis, q, qd, qdd),
            gravity: self.call(Generated::Gravity, q, qd, qdd),
            tau: self.call(Generated::InverseDynamics, q, qd, qdd),
        }
    }
}
