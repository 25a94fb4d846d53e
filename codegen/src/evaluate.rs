//! Numbers at a state, by either engine: the generic reference (`eomgen_runtime::reference`)
//! or the derived equations (the same expression graphs the emitted code is rendered from).
//! `eomgen eval` prints a [`Record`] per state as one line of JSON; the cross-checks compare the
//! engines through [`Symbolic`].

use std::f64::consts::PI;

use eomgen_runtime::Pose2;
use eomgen_runtime::chain::{Api, Chain};
use eomgen_runtime::reference;
use nalgebra::{Dim as Dim2, Matrix, RawStorage};

use crate::algebra::graph::Arg;
use crate::catalogue::model::Model;
use crate::catalogue::{Dim, Function, Generated, Inputs, Output};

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
/// ones, and the load at the tool for the `_loaded` entries. In JSON `{"q": [..], "qd": [..],
/// "qdd": [..], "tool_wrench": [..]}`, all but `q` optional (empty).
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
    /// The wrench on the robot at its tool, `[fx, fy, fz, mx, my, mz]` (N, N·m; base axes, about
    /// the tool frame's origin), six numbers or none (zero).
    #[serde(default)]
    pub tool_wrench: Vec<f64>,
}

/// Kinematics and dynamics at one state: the value of every catalogue entry `eomgen eval` prints
/// (the `eval` key of its `Spec`), under its key, in catalogue order; `eomgen eval --help` lists
/// them from the catalogue.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation(pub Vec<(&'static str, Value)>);

impl Evaluation {
    /// The entries `eval` prints for a chain of `api`, with `dof` joint variables and `rows` DH
    /// rows, each computed by `engine` (its outputs flattened as its `Output` says) and shaped.
    fn of(api: Api, (dof, rows): (usize, usize), mut engine: impl FnMut(Generated) -> Vec<f64>) -> Evaluation {
        let values =
            evaluated(api).map(|(entry, key)| (key, Value::shaped(entry.spec(api).output, engine(entry), dof, rows)));
        Evaluation(values.collect())
    }
}

impl serde::Serialize for Evaluation {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (key, value) in &self.0 {
            map.serialize_entry(key, value)?;
        }
        map.end()
    }
}

/// One entry's value, shaped as its `Output`: a planar pose, a vector, or a matrix as its rows.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum Value {
    /// `{x, y, phi}`.
    Pose(PoseJson),
    /// Numbers in a row (a vector, or a pose's numbers).
    Vector(Vec<f64>),
    /// A matrix, row after row.
    Rows(Vec<Vec<f64>>),
    /// Several matrices, each row after row.
    Matrices(Vec<Vec<Vec<f64>>>),
}

/// A matrix's entries, row-major, as its `rows` rows.
fn matrix_rows(entries: &[f64], rows: usize) -> Vec<Vec<f64>> {
    entries.chunks((entries.len() / rows.max(1)).max(1)).map(<[f64]>::to_vec).collect()
}

impl Value {
    /// The outputs `flat` of a function of `output` shape (flattened as `Output` says) for a
    /// chain of `dof` joint variables and `rows` DH rows.
    fn shaped(output: Output, flat: Vec<f64>, dof: usize, rows: usize) -> Value {
        match output {
            Output::Pose2 => Value::Pose(Pose2 { x: flat[0], y: flat[1], phi: flat[2] }.into()),
            Output::Matrix(r, _) => Value::Rows(matrix_rows(&flat, r.rows(dof, rows))),
            Output::Matrices(count, r, _) => {
                let size = (flat.len() / count).max(1);
                Value::Matrices(flat.chunks(size).map(|entries| matrix_rows(entries, r.rows(dof, rows))).collect())
            }
            Output::Scalar | Output::Vector(_) | Output::Pose3 | Output::Poses2(_) | Output::Poses3(_) => {
                Value::Vector(flat)
            }
        }
    }

    /// How `eomgen eval --help` describes the shape, `n` being the number of joint variables.
    pub fn shape(output: Output) -> String {
        let size = |dim: Dim| match dim {
            Dim::Dof => "n".to_owned(),
            Dim::Rows => "rows".to_owned(),
            Dim::Parameters => "13n".to_owned(),
            Dim::BaseParameters => "b".to_owned(),
            Dim::Fixed(k) => k.to_string(),
        };
        match output {
            Output::Scalar => "a number".to_owned(),
            Output::Vector(dim) => size(dim),
            Output::Matrix(r, c) => format!("{}×{}", size(r), size(c)),
            Output::Matrices(count, r, c) => format!("{count} matrices {}×{}", size(r), size(c)),
            Output::Pose2 => "{x, y, phi}, phi wrapped to (−π, π] by both methods".to_owned(),
            Output::Pose3 => "12 numbers".to_owned(),
            Output::Poses2(dim) | Output::Poses3(dim) => format!("{} poses", size(dim)),
        }
    }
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
            Method::Symbolic => Engine::Symbolic(Symbolic::of(chain, evaluated(chain.api).map(|(entry, _)| entry))),
        };
        Evaluator { chain, engine }
    }

    /// The state (each slice of length DOF) and its numbers, as `eomgen eval` prints them.
    pub fn record(&self, state: State) -> Record<'c> {
        let evaluation = self.evaluate(&state);
        let method = match self.engine {
            Engine::Reference => Method::Reference,
            Engine::Symbolic(_) => Method::Symbolic,
        };
        let planar = self.chain.api == Api::Planar;
        Record { robot: &self.chain.name, method, planar, dof: self.chain.dof(), state, evaluation }
    }

    /// Evaluates the chain at `state` (`q`, `qd`, `qdd` of length DOF, the tool wrench of six).
    pub fn evaluate(&self, state: &State) -> Evaluation {
        let wrench = tool_wrench(state);
        match &self.engine {
            Engine::Symbolic(symbolic) => symbolic.evaluate_loaded(&state.q, &state.qd, &state.qdd, &wrench),
            Engine::Reference => reference_evaluation(self.chain, (&state.q, &state.qd, &state.qdd), &wrench),
        }
    }
}

/// The state's tool wrench, zero when it gives none.
fn tool_wrench(state: &State) -> [f64; 6] {
    state.tool_wrench.as_slice().try_into().unwrap_or([0.0; 6])
}

/// The entries `eomgen eval` prints for a chain of `api`, with their keys, in catalogue order.
pub fn evaluated(api: Api) -> impl Iterator<Item = (Generated, &'static str)> {
    Generated::ALL.into_iter().filter_map(move |entry| Some((entry, entry.spec(api).eval?)))
}

/// A matrix's entries, row after row.
fn flat<R: Dim2, C: Dim2, S: RawStorage<f64, R, C>>(matrix: &Matrix<f64, R, C, S>) -> Vec<f64> {
    matrix.row_iter().flat_map(|row| row.iter().copied().collect::<Vec<f64>>()).collect()
}

/// Entry `generated` by the runtime's reference algorithms at `(q, q̇, q̈)` and the tool wrench,
/// flattened as its `Output` (matrices row after row, poses as `x, y, φ` or position then
/// rotation row-major): the one lookup of the reference, for `eomgen eval` and the workspace's
/// cross-checks. `None` for an entry the reference has no value of (the parameters and what
/// takes them, and `C(q, q̇)`, of which it has only the product `C q̇`), and for forward
/// dynamics, which is checked by undoing it. The forward-dynamics derivatives are taken under
/// the torques that give `q̈` (`eval`'s third argument is `q̈`).
pub fn reference_value(
    generated: Generated,
    chain: &Chain,
    (q, qd, qdd): (&[f64], &[f64], &[f64]),
    tool_wrench: &[f64; 6],
) -> Option<Vec<f64>> {
    let vector = |v: nalgebra::DVector<f64>| v.iter().copied().collect();
    let pose_3 = |frame: &eomgen_runtime::Pose3| {
        frame.position.into_iter().chain(frame.rotation.into_iter().flatten()).collect::<Vec<f64>>()
    };
    let pose_2 = |pose: eomgen_runtime::Pose2| vec![pose.x, pose.y, pose.phi];
    Some(match (generated, chain.api) {
        (Generated::ToolPose, Api::Planar) => pose_2(reference::tool_pose(chain, q)),
        (Generated::ToolPose, Api::Spatial) => pose_3(&reference::tool_frame(chain, q)),
        (Generated::LinkPoses, Api::Planar) => {
            reference::link_frames(chain, q).iter().flat_map(|frame| pose_2(reference::pose2(frame))).collect()
        }
        (Generated::LinkPoses, Api::Spatial) => reference::link_frames(chain, q).iter().flat_map(pose_3).collect(),
        (Generated::ToolTransform, _) => flat(&reference::tool_transform(chain, q)),
        (Generated::Jacobian, Api::Planar) => flat(&reference::jacobian(chain, q)),
        (Generated::Jacobian, Api::Spatial) => flat(&reference::spatial_jacobian(chain, q)),
        (Generated::JacobianDotQd, Api::Planar) => reference::jacobian_dot_qd(chain, q, qd).as_slice().to_vec(),
        (Generated::JacobianDotQd, Api::Spatial) => {
            reference::spatial_jacobian_dot_qd(chain, q, qd).as_slice().to_vec()
        }
        (Generated::MassMatrix, _) => flat(&reference::mass_matrix(chain, q)),
        (Generated::Coriolis, _) => vector(reference::coriolis(chain, q, qd)),
        (Generated::Gravity, _) => vector(reference::gravity(chain, q)),
        (Generated::InverseDynamics, _) => vector(reference::inverse_dynamics(chain, q, qd, qdd)),
        (Generated::InverseDynamicsLoaded, _) => {
            vector(reference::inverse_dynamics_loaded(chain, q, qd, qdd, tool_wrench))
        }
        (Generated::JointWrenches, _) => reference::joint_wrenches(chain, q, qd, qdd).concat(),
        (Generated::JointWrenchesLoaded, _) => {
            reference::joint_wrenches_loaded(chain, q, qd, qdd, tool_wrench).concat()
        }
        (Generated::InverseDynamicsDerivatives, _) => {
            let (by_q, by_qd) = reference::inverse_dynamics_derivatives(chain, q, qd, qdd);
            [flat(&by_q), flat(&by_qd)].concat()
        }
        (Generated::ForwardDynamicsDerivatives, _) => {
            let tau = reference::inverse_dynamics(chain, q, qd, qdd);
            let (by_q, by_qd, inverse_mass) = reference::forward_dynamics_derivatives(chain, q, qd, tau.as_slice())?;
            [flat(&by_q), flat(&by_qd), flat(&inverse_mass)].concat()
        }
        (Generated::KineticEnergy, _) => vec![reference::kinetic_energy(chain, q, qd)],
        (Generated::PotentialEnergy, _) => vec![reference::potential_energy(chain, q)],
        (
            Generated::CoriolisMatrix
            | Generated::ForwardDynamics
            | Generated::StandardParameters
            | Generated::Regressor
            | Generated::BaseParameters
            | Generated::BaseRegressor
            | Generated::InverseDynamicsWith
            | Generated::MassMatrixWith
            | Generated::ForwardDynamicsWith,
            _,
        ) => return None,
    })
}

/// [`Evaluation`] by the runtime's reference algorithms.
fn reference_evaluation(chain: &Chain, motion: (&[f64], &[f64], &[f64]), tool_wrench: &[f64; 6]) -> Evaluation {
    Evaluation::of(chain.api, (chain.dof(), chain.rows.len()), |entry| {
        reference_value(entry, chain, motion, tool_wrench).expect("the reference computes every key eval prints")
    })
}

/// The derived functions of one chain, ready to evaluate many states.
pub struct Symbolic {
    dof: usize,
    /// The number of DH rows.
    rows: usize,
    api: Api,
    functions: Vec<Function>,
    /// The standard parameters the `_with` entries are called with: the description's
    /// ([`Symbolic::set_parameters`] changes them).
    parameters: Vec<f64>,
}

impl Symbolic {
    /// Derives the equations of `chain` and lowers them to the generated functions' graphs.
    pub fn new(chain: &Chain) -> Symbolic {
        Symbolic::of(chain, Generated::ALL)
    }

    /// [`Symbolic::new`] for the `entries` only (those `eomgen eval` prints, say): the others
    /// cannot be called.
    pub fn of(chain: &Chain, entries: impl IntoIterator<Item = Generated>) -> Symbolic {
        let model = Model::derive(chain);
        let functions = entries.into_iter().map(|entry| entry.lower(&model)).collect();
        let parameters = crate::model::parameters::standard(&model.frames);
        Symbolic { dof: model.dof(), rows: chain.rows.len(), api: chain.api, functions, parameters }
    }

    /// Calls the `_with` entries with the standard parameters `parameters` from now on.
    pub fn set_parameters(&mut self, parameters: Vec<f64>) {
        self.parameters = parameters;
    }

    /// The lowered function of `generated`; panics for an entry it was not made with
    /// ([`Symbolic::of`]).
    fn function(&self, generated: Generated) -> &Function {
        self.functions.iter().find(|f| f.generated == generated).expect("the entry was lowered")
    }

    /// Evaluates the generated function `generated`, outputs flattened row-major; the third
    /// slice is `q̈`, or `τ` for `forward_dynamics`; a `_loaded` entry's tool wrench is zero.
    pub fn call(&self, generated: Generated, q: &[f64], qd: &[f64], qdd_or_tau: &[f64]) -> Vec<f64> {
        self.call_loaded(generated, q, qd, qdd_or_tau, &[0.0; 6])
    }

    /// [`Symbolic::call`] with the wrench `tool_wrench` on the robot at its tool, for the
    /// `_loaded` entries (the others do not read it).
    pub fn call_loaded(
        &self,
        generated: Generated,
        q: &[f64],
        qd: &[f64],
        qdd_or_tau: &[f64],
        tool_wrench: &[f64; 6],
    ) -> Vec<f64> {
        self.call_in(generated, (q, qd, qdd_or_tau, tool_wrench), &mut Vec::new())
    }

    /// [`Symbolic::call_loaded`] with the nodes' values kept in `values` ([`Function::eval_in`]).
    fn call_in(
        &self,
        generated: Generated,
        (q, qd, x, wrench): (&[f64], &[f64], &[f64], &[f64]),
        values: &mut Vec<f64>,
    ) -> Vec<f64> {
        let inputs = Inputs(&[
            (Arg::Q, q),
            (Arg::Qd, qd),
            (Arg::Qdd, x),
            (Arg::Tau, x),
            (Arg::ToolWrench, wrench),
            (Arg::Parameters, &self.parameters),
        ]);
        self.function(generated).eval_in(inputs, values)
    }

    /// [`Symbolic::call_loaded`] with, per output, a first-order bound on the error of the
    /// generated code in a floating-point type of unit roundoff `u` (`f32::EPSILON / 2` for
    /// `f32` code) at these exact inputs.
    pub fn call_with_error_bound(
        &self,
        generated: Generated,
        (q, qd, qdd_or_tau): (&[f64], &[f64], &[f64]),
        tool_wrench: &[f64; 6],
        u: f64,
    ) -> (Vec<f64>, Vec<f64>) {
        let function = self.function(generated);
        let inputs = Inputs(&[
            (Arg::Q, q),
            (Arg::Qd, qd),
            (Arg::Qdd, qdd_or_tau),
            (Arg::Tau, qdd_or_tau),
            (Arg::ToolWrench, tool_wrench),
            (Arg::Parameters, &self.parameters),
        ]);
        function.eval_with_error_bound(inputs, u)
    }

    /// Evaluates the chain at `(q, q̇, q̈)` (each of length DOF) with the wrench `tool_wrench`
    /// on the robot at its tool.
    ///
    /// An entry that takes torques (`forward_dynamics_derivatives`) is evaluated under those that
    /// accelerate the robot at `q̈`, `tau`, as the reference engine does.
    pub fn evaluate_loaded(&self, q: &[f64], qd: &[f64], qdd: &[f64], tool_wrench: &[f64; 6]) -> Evaluation {
        let mut values = Vec::new();
        let tau = self.call_in(Generated::InverseDynamics, (q, qd, qdd, &[]), &mut values);
        Evaluation::of(self.api, (self.dof, self.rows), |entry| {
            let third = if entry.args().contains(&Arg::Tau) { &tau[..] } else { qdd };
            self.call_in(entry, (q, qd, third, &tool_wrench[..]), &mut values)
        })
    }
}

/// The key list of `eomgen eval --help`, from the catalogue: each key that [`evaluated`] prints,
/// its shape (`n` the number of joint variables) and the first paragraph of its function's doc,
/// per API where the two differ, wrapped to 100 columns under the key.
pub fn eval_keys_help() -> String {
    const INDENT: usize = 18;
    let mut help = String::new();
    for entry in Generated::ALL {
        let specs: Vec<(Api, crate::catalogue::Spec)> = [Api::Planar, Api::Spatial]
            .into_iter()
            .map(|api| (api, entry.spec(api)))
            .filter(|(_, spec)| spec.eval.is_some())
            .collect();
        let Some(key) = specs.first().and_then(|(_, spec)| spec.eval) else { continue };
        let alike = specs.len() == 2 && specs[0].1.output == specs[1].1.output && specs[0].1.doc == specs[1].1.doc;
        let described: Vec<&(Api, crate::catalogue::Spec)> =
            if alike { specs[..1].iter().collect() } else { specs.iter().collect() };
        for (line, (api, spec)) in described.into_iter().enumerate() {
            let label = match (alike, specs.len(), api) {
                (true, _, _) => "",
                (false, 1, Api::Planar) => "planar API only: ",
                (false, 1, Api::Spatial) => "spatial API only: ",
                (false, _, Api::Planar) => "planar API: ",
                (false, _, Api::Spatial) => "spatial API: ",
            };
            let paragraph: Vec<&str> = spec.doc.iter().take_while(|line| !line.is_empty()).copied().collect();
            let mut text = format!(
                "{label}{}. {}",
                Value::shape(spec.output),
                paragraph.join(" ").replace("[`", "").replace("`]", "").replace('`', "")
            );
            if spec.name != key {
                text.push_str(&format!(" In a generated module: {}.", spec.name));
            }
            // A key too long for its column has the column's text on the lines below it.
            let fits = key.chars().count() < INDENT - 3;
            if line == 0 && !fits {
                help.push_str(&format!("  {key}\n"));
            }
            let first =
                if line == 0 && fits { format!("  {key:<width$}", width = INDENT - 2) } else { " ".repeat(INDENT) };
            help.push_str(&wrapped_under(&first, &text, INDENT, 100));
        }
    }
    help
}

/// `text` after `first`, its words wrapped to `width` columns, continuation lines indented by
/// `indent`; ends with a newline.
fn wrapped_under(first: &str, text: &str, indent: usize, width: usize) -> String {
    let mut out = String::new();
    let mut line = first.to_owned();
    let mut empty = true;
    for word in text.split_whitespace() {
        if !empty && line.chars().count() + 1 + word.chars().count() > width {
            out.push_str(line.trim_end());
            out.push('\n');
            line = " ".repeat(indent);
            empty = true;
        }
        if !empty {
            line.push(' ');
        }
        line.push_str(word);
        empty = false;
    }
    out.push_str(line.trim_end());
    out.push('\n');
    out
}
