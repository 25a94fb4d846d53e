//! Lowering: the derived [`Model`] becomes the generated functions, each one expression
//! [`Graph`] with its outputs. Emission ([`crate::emit`]) renders these graphs as Rust and the
//! symbolic evaluator ([`Function::eval`]) interprets the very same graphs, so the numbers the
//! cross-checks see are the numbers the emitted code computes.

use eomgen_runtime::chain::Api;

use crate::algebra::GraphRing;
use crate::algebra::canonical::Quantity;
use crate::algebra::graph::{Arg, Graph, Id, OpCount};
use crate::algebra::poly::{TrigPoly, Var};
use crate::algebra::vector::Pose;
use crate::algorithms::{crba, energy, gravity, kinematics, lagrange, ldlt, newton_euler};
use crate::model::{Canonical, Frame, Model};

/// A dimension of a returned array: the number of joints, the number of DH rows, or fixed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dim {
    /// `DOF`, the number of joint variables.
    Dof,
    /// `ROWS`, the number of DH rows (fixed rows included).
    Rows,
    Fixed(usize),
}

impl Dim {
    /// The dimension's size for a chain of `dof` joint variables and `rows` DH rows.
    pub fn size(self, dof: usize, rows: usize) -> usize {
        match self {
            Dim::Dof => dof,
            Dim::Rows => rows,
            Dim::Fixed(n) => n,
        }
    }
}

/// What a generated function returns, and how its flat list of outputs maps onto it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    Scalar,
    /// `[T; n]`.
    Vector(Dim),
    /// `[[T; cols]; rows]`, flattened row-major.
    Matrix(Dim, Dim),
    /// `Pose2 { x, y, phi }`, flattened `x, y, phi`.
    Pose2,
    /// `[Pose2; n]`, flattened pose after pose.
    Poses2(Dim),
    /// `Pose3 { position, rotation }`, flattened `px, py, pz` then the rotation row-major.
    Pose3,
    /// `[Pose3; n]`, flattened pose after pose.
    Poses3(Dim),
}

/// How a function that needs joint torques computes them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// The closed form `M(q) q̈ + C(q, q̇) q̇ + g(q)`: cheapest for very short chains.
    Lagrange,
    /// The recursive Newton–Euler algorithm unrolled into the graph: O(N) operations.
    NewtonEuler,
    /// The other recursive algorithms of `recursive.rs` unrolled into the graph (the
    /// spatial API): frames composed joint by joint, `M` by the composite-rigid-body algorithm,
    /// `C` by differentiating `M`'s graph.
    Recursive,
}

impl Form {
    /// How `eomgen ops` names the form.
    pub fn name(self) -> &'static str {
        match self {
            Form::Lagrange => "Lagrange closed form",
            Form::NewtonEuler => "unrolled Newton–Euler",
            Form::Recursive => "unrolled recursion",
        }
    }
}

/// Declares [`Generated`] and its [`Generated::ALL`] from one list, so no entry can be left out
/// of the iteration.
macro_rules! catalogue {
    ($($(#[$doc:meta])* $entry:ident,)*) => {
        /// The catalogue of generated functions: every module eomgen writes has one function per
        /// entry, in this order. [`Generated::spec`] says what each one is and how it is built;
        /// lowering, emission, the symbolic evaluator, `eomgen ops`, the tests and the benches
        /// iterate over [`Generated::ALL`] or match on the entry.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub enum Generated {
            $($(#[$doc])* $entry,)*
        }

        impl Generated {
            /// Every entry, in emission order.
            pub const ALL: [Generated; [$(Generated::$entry),*].len()] = [$(Generated::$entry),*];
        }
    };
}

catalogue! {
    /// `tool_pose(q) -> Pose2` (planar API) or `Pose3` (spatial API).
    ToolPose,
    /// `link_poses(q) -> [Pose2; ROWS]` or `[Pose3; ROWS]`.
    LinkPoses,
    /// `tool_transform(q) -> [[T; 4]; 4]`.
    ToolTransform,
    /// `jacobian(q) -> [[T; DOF]; 3]` (planar API) or `[[T; DOF]; 6]` (spatial API).
    Jacobian,
    /// `mass_matrix(q) -> [[T; DOF]; DOF]`.
    MassMatrix,
    /// `coriolis_matrix(q, qd) -> [[T; DOF]; DOF]`.
    CoriolisMatrix,
    /// `coriolis(q, qd) -> [T; DOF]`.
    Coriolis,
    /// `gravity(q) -> [T; DOF]`.
    Gravity,
    /// `inverse_dynamics(q, qd, qdd) -> [T; DOF]`.
    InverseDynamics,
    /// `forward_dynamics(q, qd, tau) -> [T; DOF]`.
    ForwardDynamics,
    /// `kinetic_energy(q, qd) -> T`.
    KineticEnergy,
    /// `potential_energy(q) -> T`.
    PotentialEnergy,
}

/// How an entry's graph is built.
#[derive(Clone, Copy)]
enum Build {
    /// One formulation: the builder returns the outputs, flattened in the order of [`Output`].
    Once(fn(&mut Builder) -> Vec<Id>),
    /// Two formulations; the one with the lower [`OpCount::cost`] is kept (see [`cheaper`]).
    Cheaper(fn(&mut Builder, Form) -> Vec<Id>),
}

/// The runtime traits a module's unit struct implements.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Trait {
    /// `eomgen_runtime::Kinematics`: the tool's pose, transform and Jacobian.
    Kinematics,
    /// `eomgen_runtime::Dynamics`: the equations of motion and the energies.
    Dynamics,
}

/// What the catalogue says about one generated function.
#[derive(Clone, Copy)]
pub struct Spec {
    /// The Rust name of the function (and of the trait method).
    pub name: &'static str,
    /// Its parameters, each `&[T; DOF]`, in order.
    pub args: &'static [Arg],
    pub output: Output,
    /// Doc comment lines: what it computes, units and conventions.
    pub doc: &'static [&'static str],
    /// The runtime trait that has it as a method, if one does (the module's unit struct
    /// implements it by calling the function).
    pub in_trait: Option<Trait>,
    /// For an entry with a batch form (`<name>_batch`, many states per call), the name of its
    /// output slice.
    pub batch: Option<&'static str>,
    build: Build,
}

impl Generated {
    /// The entry's name, arguments, output, docs, trait membership and builder, for a module of
    /// `api` (the kinematic entries differ between the planar and the spatial API).
    pub fn spec(self, api: Api) -> Spec {
        match (self, api) {
            (Generated::ToolPose, Api::Planar) => TOOL_POSE,
            (Generated::ToolPose, Api::Spatial) => TOOL_POSE_3,
            (Generated::LinkPoses, Api::Planar) => LINK_POSES,
            (Generated::LinkPoses, Api::Spatial) => LINK_POSES_3,
            (Generated::Jacobian, Api::Planar) => JACOBIAN,
            (Generated::Jacobian, Api::Spatial) => JACOBIAN_6,
            (other, _) => other.dynamics_spec(),
        }
    }

    /// The spec of an entry that is the same in both APIs.
    fn dynamics_spec(self) -> Spec {
        match self {
            Generated::ToolPose => TOOL_POSE,
            Generated::LinkPoses => LINK_POSES,
            Generated::Jacobian => JACOBIAN,
            Generated::ToolTransform => TOOL_TRANSFORM,
            Generated::MassMatrix => MASS_MATRIX,
            Generated::CoriolisMatrix => CORIOLIS_MATRIX,
            Generated::Coriolis => CORIOLIS,
            Generated::Gravity => GRAVITY,
            Generated::InverseDynamics => INVERSE_DYNAMICS,
            Generated::ForwardDynamics => FORWARD_DYNAMICS,
            Generated::KineticEnergy => KINETIC_ENERGY,
            Generated::PotentialEnergy => POTENTIAL_ENERGY,
        }
    }

    /// The Rust name of the function (the same in both APIs).
    pub fn name(self) -> &'static str {
        self.dynamics_spec().name
    }

    /// The entry called `name`, if there is one.
    pub fn from_name(name: &str) -> Option<Generated> {
        Generated::ALL.into_iter().find(|entry| entry.name() == name)
    }

    /// The function lowered for `model`; with two formulations, the cheaper one, its doc
    /// comment saying which and what the other costs.
    pub fn lower(self, model: &Model) -> Function {
        match self.spec(model.chain.api).build {
            Build::Once(build) => {
                let mut b = Builder::new(model);
                let outputs = build(&mut b);
                b.finish(self, outputs)
            }
            // Without the canonical forms (the spatial API) there is no closed form to weigh.
            Build::Cheaper(build) => match model.canonical {
                Some(_) => cheaper([Form::Lagrange, Form::NewtonEuler].map(|form| self.built_in(model, build, form))),
                None => {
                    let mut only = self.built_in(model, build, Form::NewtonEuler);
                    only.doc.push(String::new());
                    only.doc.push(format!("Computed in the {} ({}).", Form::NewtonEuler.name(), only.op_count()));
                    only
                }
            },
        }
    }

    /// The function lowered for `model` in `form`, or `None` if it has one formulation only or
    /// `form` needs the canonical forms the model does not have.
    pub fn lower_in(self, model: &Model, form: Form) -> Option<Function> {
        match (self.spec(model.chain.api).build, form, &model.canonical) {
            (Build::Once(_), _, _) | (_, Form::Recursive, _) | (_, Form::Lagrange, None) => None,
            (Build::Cheaper(build), Form::Lagrange | Form::NewtonEuler, _) => Some(self.built_in(model, build, form)),
        }
    }

    fn built_in(self, model: &Model, build: fn(&mut Builder, Form) -> Vec<Id>, form: Form) -> Function {
        let mut b = Builder::new(model);
        let outputs = build(&mut b, form);
        Function { form: Some(form), ..b.finish(self, outputs) }
    }
}

/// The entry's Rust name.
impl std::fmt::Display for Generated {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One generated function, lowered: its catalogue entry and its graph.
pub struct Function {
    pub generated: Generated,
    /// The interface of the module it is generated for.
    pub api: Api,
    /// Doc comment lines: the entry's, and for a choice of formulation which one was kept.
    pub doc: Vec<String>,
    pub graph: Graph,
    /// Flattened in the order of [`Output`]; the graph names the intermediates worth naming.
    pub outputs: Vec<Id>,
    /// For functions with a choice of formulation, the one taken (the cheaper by [`OpCount::cost`]).
    pub form: Option<Form>,
}

impl Function {
    /// The Rust name of the function.
    pub fn name(&self) -> &'static str {
        self.generated.name()
    }

    /// Its parameters, in order.
    pub fn args(&self) -> &'static [Arg] {
        self.generated.spec(self.api).args
    }

    /// What it returns.
    pub fn output(&self) -> Output {
        self.generated.spec(self.api).output
    }

    pub fn op_count(&self) -> OpCount {
        self.graph.op_count(&self.outputs)
    }

    /// Evaluates the function's outputs at a state (slices of length DOF; unused ones ignored).
    pub fn eval(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &[f64]) -> Vec<f64> {
        self.graph.eval(&self.outputs, input(q, qd, qdd, tau))
    }

    /// [`Function::eval`] with a first-order bound on each output's error in a floating-point
    /// type of unit roundoff `u` ([`Graph::eval_with_error_bound`]).
    pub fn eval_with_error_bound(&self, state: [&[f64]; 4], u: f64) -> (Vec<f64>, Vec<f64>) {
        let [q, qd, qdd, tau] = state;
        self.graph.eval_with_error_bound(&self.outputs, input(q, qd, qdd, tau), u)
    }
}

/// The graph input of each argument, from slices of length DOF.
fn input<'s>(q: &'s [f64], qd: &'s [f64], qdd: &'s [f64], tau: &'s [f64]) -> impl Fn(Arg, usize) -> f64 + 's {
    move |arg, i| match arg {
        Arg::Q => q[i],
        Arg::Qd => qd[i],
        Arg::Qdd => qdd[i],
        Arg::Tau => tau[i],
    }
}

/// 1-based indices joined into a name: `m` + (1, 2) → `m12`; `_`-separated past 9.
pub fn indexed(prefix: &str, indices: &[usize]) -> String {
    let separator = if indices.iter().any(|&i| i >= 9) { "_" } else { "" };
    let parts: Vec<String> = indices.iter().map(|i| (i + 1).to_string()).collect();
    format!("{prefix}{}", parts.join(separator))
}

/// Builds graphs for one function: maps polynomial variables to argument inputs.
struct Builder<'m> {
    model: &'m Model,
    graph: Graph,
    /// Set by a builder that used the recursive algorithms.
    form: Option<Form>,
}

impl<'m> Builder<'m> {
    fn new(model: &'m Model) -> Builder<'m> {
        Builder { model, graph: Graph::new(), form: None }
    }

    /// The canonical forms, which every planar-API builder has.
    fn canonical(&self) -> &'m Canonical {
        self.model.canonical.as_ref().expect("the planar API derives the canonical forms")
    }

    fn poly(&mut self, poly: &TrigPoly) -> Id {
        let symbols = &self.canonical().symbols;
        let var = |g: &mut Graph, v: Var| {
            let (quantity, joint) = symbols.quantity_of(v);
            let arg = match quantity {
                Quantity::Position => Arg::Q,
                Quantity::Velocity => Arg::Qd,
                Quantity::Acceleration => Arg::Qdd,
            };
            g.input(arg, joint)
        };
        self.graph.poly(poly, &var)
    }

    fn named(&mut self, id: Id, name: String) -> Id {
        self.graph.name(id, || name)
    }

    fn matrix(&mut self, prefix: &str, m: &[Vec<TrigPoly>]) -> Vec<Vec<Id>> {
        m.iter()
            .enumerate()
            .map(|(i, row)| {
                row.iter()
                    .enumerate()
                    .map(|(j, entry)| {
                        let id = self.poly(entry);
                        self.named(id, indexed(prefix, &[i, j]))
                    })
                    .collect()
            })
            .collect()
    }

    fn vector(&mut self, prefix: &str, v: &[TrigPoly]) -> Vec<Id> {
        v.iter()
            .enumerate()
            .map(|(i, entry)| {
                let id = self.poly(entry);
                self.named(id, indexed(prefix, &[i]))
            })
            .collect()
    }

    /// `φ` of a frame: the linear phase when there is one, else `atan2(r10, r00)`.
    fn phi(&mut self, frame: &Frame) -> Id {
        match &frame.phase {
            Some(phase) => {
                let mut terms: Vec<Id> = Vec::new();
                for (j, &k) in phase.freq.iter().enumerate() {
                    if k != 0 {
                        let q = self.graph.input(Arg::Q, j);
                        let k = self.graph.constant(f64::from(k));
                        terms.push(self.graph.mul(&[k, q]));
                    }
                }
                terms.push(self.graph.constant(phase.offset));
                self.graph.add(&terms)
            }
            None => {
                let r10 = self.poly(&frame.rotation[1][0]);
                let r00 = self.poly(&frame.rotation[0][0]);
                self.graph.atan2(r10, r00)
            }
        }
    }

    /// `friction_i = viscous q̇_i + coulomb sign(q̇_i)`.
    fn friction(&mut self) -> Vec<Id> {
        let friction = self.model.friction.clone();
        friction
            .iter()
            .enumerate()
            .map(|(i, f)| {
                let qd = self.graph.input(Arg::Qd, i);
                let viscous = self.graph.constant(f.viscous);
                let viscous = self.graph.mul(&[viscous, qd]);
                let sign = self.graph.sign(qd);
                let coulomb = self.graph.constant(f.coulomb);
                let coulomb = if f.coulomb == 0.0 { coulomb } else { self.graph.mul(&[coulomb, sign]) };
                self.graph.add(&[viscous, coulomb])
            })
            .collect()
    }

    /// `M q̈ + C q̇ + g + friction` per joint, or with `with_acceleration` false only the bias
    /// `C q̇ + g + friction`, computed in `form`.
    fn torques(&mut self, form: Form, with_acceleration: bool) -> Vec<Id> {
        let model = self.model;
        let n = model.dof();
        let friction = self.friction();
        let qdd: Vec<Id> = (0..n)
            .map(|j| if with_acceleration { self.graph.input(Arg::Qdd, j) } else { self.graph.constant(0.0) })
            .collect();
        match form {
            Form::Lagrange => {
                let canonical = self.canonical();
                let coriolis = self.vector("cqd", &canonical.coriolis);
                let gravity = self.vector("g", &canonical.gravity);
                let m = if with_acceleration { self.matrix("m", &canonical.mass_matrix) } else { Vec::new() };
                (0..n)
                    .map(|i| {
                        let mut terms = vec![coriolis[i], gravity[i], friction[i]];
                        for (j, &qdd_j) in qdd.iter().enumerate().filter(|_| with_acceleration) {
                            terms.push(self.graph.mul(&[m[i][j], qdd_j]));
                        }
                        self.graph.add(&terms)
                    })
                    .collect()
            }
            Form::NewtonEuler | Form::Recursive => {
                let qd: Vec<Id> = (0..n).map(|j| self.graph.input(Arg::Qd, j)).collect();
                let rigid = self.newton_euler(&qd, &qdd, model.chain.gravity);
                (0..n)
                    .map(|i| {
                        let k = self.graph.constant(model.armature[i]);
                        let reflected = self.graph.mul(&[k, qdd[i]]);
                        let tau = self.graph.add(&[rigid[i], reflected, friction[i]]);
                        self.named(tau, indexed("tau", &[i]))
                    })
                    .collect()
            }
        }
    }

    /// The rigid-body torques by the unrolled recursion, its frame quantities named.
    fn newton_euler(&mut self, qd: &[Id], qdd: &[Id], gravity: [f64; 3]) -> Vec<Id> {
        let frames = &self.model.frames;
        let mut ring = GraphRing { g: &mut self.graph, dof: frames.dof() };
        newton_euler::inverse_dynamics(&mut ring, frames, (qd, qdd), gravity)
    }

    fn finish(self, generated: Generated, outputs: Vec<Id>) -> Function {
        let api = self.model.chain.api;
        let mut doc: Vec<String> = generated.spec(api).doc.iter().map(|line| line.to_string()).collect();
        if self.form == Some(Form::Recursive) {
            let count = self.graph.op_count(&outputs);
            doc.push(String::new());
            doc.push(format!("Computed by an {} ({count}).", Form::Recursive.name()));
        }
        Function { generated, api, doc, graph: self.graph, outputs, form: self.form }
    }

    /// The graph as a ring, for the recursive algorithms.
    fn ring(&mut self) -> GraphRing<'_> {
        self.form = Some(Form::Recursive);
        GraphRing { g: &mut self.graph, dof: self.model.dof() }
    }

    /// Each joint frame's pose in the base frame, by composition.
    fn joint_poses(&mut self) -> Vec<Pose<Id>> {
        let frames = &self.model.frames;
        kinematics::joint_poses(&mut self.ring(), frames)
    }

    /// Each row's frame in the base frame, from the joint frames' poses; the last is the tool
    /// frame.
    fn row_poses(&mut self, joints: &[Pose<Id>]) -> Vec<Pose<Id>> {
        let frames = &self.model.frames;
        kinematics::row_poses(&mut self.ring(), frames, joints)
    }

    /// The tool frame (the frame after the last row) in the base frame.
    fn tool_frame(&mut self, joints: &[Pose<Id>]) -> Pose<Id> {
        let tool = self.model.frames.tool();
        kinematics::attached_pose(&mut self.ring(), joints, tool)
    }

    /// `M(q)`, armature included: the closed form (planar API) or the composite-rigid-body
    /// algorithm; entries named `m11`, ….
    fn mass_matrix(&mut self) -> Vec<Vec<Id>> {
        if let Some(canonical) = &self.model.canonical {
            return self.matrix("m", &canonical.mass_matrix);
        }
        let model = self.model;
        let mut ring = self.ring();
        let mut m = crba::mass_matrix(&mut ring, &model.frames);
        model.add_armature(&mut ring, &mut m);
        for (i, row) in m.iter_mut().enumerate() {
            for (j, entry) in row.iter_mut().enumerate() {
                *entry = self.named(*entry, indexed("m", &[i, j]));
            }
        }
        m
    }
}

/// Every generated function of `model`, in the order they are emitted.
pub fn functions(model: &Model) -> Vec<Function> {
    Generated::ALL.into_iter().map(|entry| entry.lower(model)).collect()
}

/// Of two formulations, the one with the lower [`OpCount::cost`] (the first, the closed form, on
/// a tie, as it reads better); its doc comment says which it is and what the other costs.
fn cheaper(mut candidates: [Function; 2]) -> Function {
    candidates.sort_by_key(|f| f.op_count().cost());
    let [mut best, other] = candidates;
    best.doc.push(String::new());
    best.doc.push(format!(
        "Computed in the {} ({}; the {} would take {}).",
        best.form.map_or("", Form::name),
        best.op_count(),
        other.form.map_or("", Form::name),
        other.op_count()
    ));
    best
}

const TOOL_POSE: Spec = Spec {
    name: "tool_pose",
    args: &[Arg::Q],
    output: Output::Pose2,
    doc: &[
        "The tool frame's planar pose in the base frame: `x`, `y` in m, `phi` in rad.",
        "",
        "`phi` is the angle of the tool's x axis from the base x axis, the plain sum of the joint angles and",
        "offsets (not wrapped to (−π, π]).",
    ],
    in_trait: Some(Trait::Kinematics),
    batch: None,
    build: Build::Once(tool_pose),
};

fn tool_pose(b: &mut Builder) -> Vec<Id> {
    let tool = b.canonical().tool();
    let (x, y) = (b.poly(&tool.origin[0]), b.poly(&tool.origin[1]));
    let phi = b.phi(tool);
    vec![x, y, phi]
}

const LINK_POSES: Spec = Spec {
    name: "link_poses",
    args: &[Arg::Q],
    output: Output::Poses2(Dim::Rows),
    doc: &[
        "The planar pose of the frame after each DH row (fixed rows included), base frame: m and rad.",
        "",
        "Entry `k` is frame `k + 1`; the last one is the tool frame.",
    ],
    in_trait: None,
    batch: None,
    build: Build::Once(link_poses),
};

fn link_poses(b: &mut Builder) -> Vec<Id> {
    let mut outputs = Vec::new();
    for (k, frame) in b.canonical().frames.iter().enumerate() {
        let x = b.poly(&frame.origin[0]);
        let x = b.named(x, indexed("x", &[k]));
        let y = b.poly(&frame.origin[1]);
        let y = b.named(y, indexed("y", &[k]));
        let phi = b.phi(frame);
        let phi = b.named(phi, indexed("phi", &[k]));
        outputs.extend([x, y, phi]);
    }
    outputs
}

const TOOL_TRANSFORM: Spec = Spec {
    name: "tool_transform",
    args: &[Arg::Q],
    output: Output::Matrix(Dim::Fixed(4), Dim::Fixed(4)),
    doc: &["The homogeneous transform from the base frame to the tool frame, `0T_tool`, row-major; translation in m."],
    in_trait: Some(Trait::Kinematics),
    batch: None,
    build: Build::Once(tool_transform),
};

fn tool_transform(b: &mut Builder) -> Vec<Id> {
    let (rotation, origin): (Vec<Vec<Id>>, Vec<Id>) = match b.model.canonical.as_ref() {
        Some(canonical) => {
            let tool = canonical.tool();
            let rotation = tool.rotation.iter().map(|row| row.iter().map(|r| b.poly(r)).collect()).collect();
            (rotation, tool.origin.iter().map(|p| b.poly(p)).collect())
        }
        None => {
            let joints = b.joint_poses();
            let tool = b.tool_frame(&joints);
            (tool.rotation.iter().map(|row| row.to_vec()).collect(), tool.origin.to_vec())
        }
    };
    let mut outputs = Vec::new();
    for (i, (row, &p)) in rotation.iter().zip(&origin).enumerate() {
        for (j, &r) in row.iter().enumerate() {
            outputs.push(b.named(r, indexed("h", &[i, j])));
        }
        outputs.push(b.named(p, indexed("h", &[i, 3])));
    }
    let (zero, one) = (b.graph.constant(0.0), b.graph.constant(1.0));
    outputs.extend([zero, zero, zero, one]);
    outputs
}

const JACOBIAN: Spec = Spec {
    name: "jacobian",
    args: &[Arg::Q],
    output: Output::Matrix(Dim::Fixed(3), Dim::Dof),
    doc: &[
        "The tool frame's planar geometric Jacobian in the base frame: rows `vx`, `vy` (m/s) and `ωz` (rad/s),",
        "one column per joint, so that `[vx, vy, ωz] = J(q) q̇`.",
    ],
    in_trait: Some(Trait::Kinematics),
    batch: None,
    build: Build::Once(jacobian),
};

fn jacobian(b: &mut Builder) -> Vec<Id> {
    let jacobian = &b.canonical().jacobian;
    b.matrix("j", jacobian).concat()
}

const TOOL_POSE_3: Spec = Spec {
    name: "tool_pose",
    args: &[Arg::Q],
    output: Output::Pose3,
    doc: &[
        "The tool frame's pose in the base frame: `position` in m, `rotation` row-major (its columns are the",
        "tool frame's axes in the base frame).",
    ],
    in_trait: Some(Trait::Kinematics),
    batch: None,
    build: Build::Once(tool_pose_3),
};

/// A pose's nodes in the order of [`Output::Pose3`], named `{x,y,z}{k}` and `r{k}_{ij}`.
fn pose_3(b: &mut Builder, pose: &Pose<Id>, k: Option<usize>) -> Vec<Id> {
    let mut outputs = Vec::with_capacity(12);
    for (axis, &p) in ["x", "y", "z"].iter().zip(&pose.origin) {
        outputs.push(match k {
            Some(k) => b.named(p, indexed(axis, &[k])),
            None => p,
        });
    }
    for i in 0..3 {
        for j in 0..3 {
            let r = pose.rotation[i][j];
            outputs.push(match k {
                Some(k) => b.named(r, format!("{}_{}{}", indexed("r", &[k]), i + 1, j + 1)),
                None => r,
            });
        }
    }
    outputs
}

fn tool_pose_3(b: &mut Builder) -> Vec<Id> {
    let joints = b.joint_poses();
    let tool = b.tool_frame(&joints);
    pose_3(b, &tool, None)
}

const LINK_POSES_3: Spec = Spec {
    name: "link_poses",
    args: &[Arg::Q],
    output: Output::Poses3(Dim::Rows),
    doc: &[
        "The pose of the frame after each DH row (fixed rows included) in the base frame: position in m,",
        "rotation row-major.",
        "",
        "Entry `k` is frame `k + 1`; the last one is the tool frame.",
    ],
    in_trait: None,
    batch: None,
    build: Build::Once(link_poses_3),
};

fn link_poses_3(b: &mut Builder) -> Vec<Id> {
    let joints = b.joint_poses();
    let poses = b.row_poses(&joints);
    poses.iter().enumerate().flat_map(|(k, pose)| pose_3(b, pose, Some(k))).collect()
}

const JACOBIAN_6: Spec = Spec {
    name: "jacobian",
    args: &[Arg::Q],
    output: Output::Matrix(Dim::Fixed(6), Dim::Dof),
    doc: &[
        "The geometric Jacobian of the tool frame's origin in the base frame: rows `vx`, `vy`, `vz` (m/s) and",
        "`ωx`, `ωy`, `ωz` (rad/s), one column per joint, so that `[v, ω] = J(q) q̇`.",
    ],
    in_trait: Some(Trait::Kinematics),
    batch: None,
    build: Build::Once(jacobian_6),
};

fn jacobian_6(b: &mut Builder) -> Vec<Id> {
    let frames = &b.model.frames;
    let joints = b.joint_poses();
    let tool = b.tool_frame(&joints);
    let columns = kinematics::jacobian(&mut b.ring(), frames, &joints, tool.origin);
    let mut outputs = Vec::with_capacity(6 * columns.len());
    for row in 0..6 {
        for (j, column) in columns.iter().enumerate() {
            outputs.push(b.named(column[row], indexed("j", &[row, j])));
        }
    }
    outputs
}

const MASS_MATRIX: Spec = Spec {
    name: "mass_matrix",
    args: &[Arg::Q],
    output: Output::Matrix(Dim::Dof, Dim::Dof),
    doc: &[
        "The joint-space mass matrix `M(q)`, symmetric positive definite, armature included: kg·m², kg for prismatic rows and columns.",
    ],
    in_trait: Some(Trait::Dynamics),
    batch: Some("m"),
    build: Build::Once(mass_matrix),
};

fn mass_matrix(b: &mut Builder) -> Vec<Id> {
    b.mass_matrix().concat()
}

const CORIOLIS_MATRIX: Spec = Spec {
    name: "coriolis_matrix",
    args: &[Arg::Q, Arg::Qd],
    output: Output::Matrix(Dim::Dof, Dim::Dof),
    doc: &["The Coriolis matrix `C(q, q̇)` from the Christoffel symbols of `M`, so that `Ṁ − 2C` is skew-symmetric."],
    in_trait: Some(Trait::Dynamics),
    batch: None,
    build: Build::Once(coriolis_matrix),
};

fn coriolis_matrix(b: &mut Builder) -> Vec<Id> {
    if let Some(canonical) = &b.model.canonical {
        return b.matrix("cm", &canonical.coriolis_matrix).concat();
    }
    let m = b.mass_matrix();
    let c = lagrange::coriolis_matrix(&mut b.ring(), &m);
    let dof = c.len();
    (0..dof * dof).map(|k| b.named(c[k / dof][k % dof], indexed("cm", &[k / dof, k % dof]))).collect()
}

const GRAVITY: Spec = Spec {
    name: "gravity",
    args: &[Arg::Q],
    output: Output::Vector(Dim::Dof),
    doc: &["The gravity torques `g(q) = ∂V/∂q`: N·m (N for prismatic joints)."],
    in_trait: Some(Trait::Dynamics),
    batch: None,
    build: Build::Once(gravity),
};

fn gravity(b: &mut Builder) -> Vec<Id> {
    if let Some(canonical) = &b.model.canonical {
        return b.vector("g", &canonical.gravity);
    }
    // The field outwards, the composite bodies' first moments inwards.
    let model = b.model;
    let torques = gravity::by_composites(&mut b.ring(), &model.frames, model.chain.gravity);
    torques.into_iter().enumerate().map(|(i, t)| b.named(t, indexed("g", &[i]))).collect()
}

const KINETIC_ENERGY: Spec = Spec {
    name: "kinetic_energy",
    args: &[Arg::Q, Arg::Qd],
    output: Output::Scalar,
    doc: &["Kinetic energy `½ q̇ᵀ M(q) q̇`, J, armature included."],
    in_trait: Some(Trait::Dynamics),
    batch: None,
    build: Build::Once(kinetic_energy),
};

fn kinetic_energy(b: &mut Builder) -> Vec<Id> {
    if let Some(canonical) = &b.model.canonical {
        return vec![b.poly(&canonical.kinetic_energy)];
    }
    let m = b.mass_matrix();
    vec![energy::kinetic(&mut b.ring(), &m)]
}

const POTENTIAL_ENERGY: Spec = Spec {
    name: "potential_energy",
    args: &[Arg::Q],
    output: Output::Scalar,
    doc: &[
        "Potential energy in the gravity field `V = −Σ mᵢ gᵀ pᵢ`, J: zero with every centre of mass at the base origin.",
    ],
    in_trait: Some(Trait::Dynamics),
    batch: None,
    build: Build::Once(potential_energy),
};

fn potential_energy(b: &mut Builder) -> Vec<Id> {
    if let Some(canonical) = &b.model.canonical {
        return vec![b.poly(&canonical.potential_energy)];
    }
    let model = b.model;
    let joints = b.joint_poses();
    vec![energy::potential(&mut b.ring(), &model.frames, &joints, model.chain.gravity)]
}

const CORIOLIS: Spec = Spec {
    name: "coriolis",
    args: &[Arg::Q, Arg::Qd],
    output: Output::Vector(Dim::Dof),
    doc: &["The Coriolis and centrifugal torques `C(q, q̇) q̇`: N·m (N for prismatic joints)."],
    in_trait: Some(Trait::Dynamics),
    batch: None,
    build: Build::Cheaper(coriolis),
};

/// `C(q, q̇) q̇` in `form`: the closed form, or the recursion with no acceleration and no
/// gravity.
fn coriolis(b: &mut Builder, form: Form) -> Vec<Id> {
    let model = b.model;
    match form {
        Form::Lagrange => b.vector("cqd", &b.canonical().coriolis),
        Form::NewtonEuler | Form::Recursive => {
            let zero = b.graph.constant(0.0);
            let qd: Vec<Id> = (0..model.dof()).map(|j| b.graph.input(Arg::Qd, j)).collect();
            let torques = b.newton_euler(&qd, &vec![zero; model.dof()], [0.0; 3]);
            torques.into_iter().enumerate().map(|(i, t)| b.named(t, indexed("cqd", &[i]))).collect()
        }
    }
}

const INVERSE_DYNAMICS: Spec = Spec {
    name: "inverse_dynamics",
    args: &[Arg::Q, Arg::Qd, Arg::Qdd],
    output: Output::Vector(Dim::Dof),
    doc: &[
        "Joint torques for a motion: `τ = M(q) q̈ + C(q, q̇) q̇ + g(q) + friction(q̇)`, N·m (N for prismatic joints).",
        "",
        "Friction is `viscous · q̇ + coulomb · sign(q̇)` per joint, with `sign(0) = 0`.",
    ],
    in_trait: Some(Trait::Dynamics),
    batch: Some("tau"),
    build: Build::Cheaper(inverse_dynamics),
};

fn inverse_dynamics(b: &mut Builder, form: Form) -> Vec<Id> {
    b.torques(form, true)
}

const FORWARD_DYNAMICS: Spec = Spec {
    name: "forward_dynamics",
    args: &[Arg::Q, Arg::Qd, Arg::Tau],
    output: Output::Vector(Dim::Dof),
    doc: &[
        "Joint accelerations under torques: solves `M(q) q̈ = τ − C(q, q̇) q̇ − g(q) − friction(q̇)` by an unrolled",
        "`LDLᵀ` factorisation of `M`. `M` is positive definite for every valid description (each joint moves a body",
        "with mass or inertia, or has armature), so the pivots `d` are positive and the divisions safe.",
    ],
    in_trait: Some(Trait::Dynamics),
    batch: Some("qdd"),
    build: Build::Cheaper(forward_dynamics),
};

/// `M q̈ = τ − bias` by `M = L D Lᵀ` ([`ldlt::solve`]), the bias terms `C q̇ + g + friction`
/// computed in `form`.
fn forward_dynamics(b: &mut Builder, form: Form) -> Vec<Id> {
    let m = b.mass_matrix();
    let bias = b.torques(form, false);
    let rhs: Vec<Vec<Id>> = bias
        .iter()
        .enumerate()
        .map(|(i, &bias)| {
            let tau = b.graph.input(Arg::Tau, i);
            vec![tau, b.graph.neg(bias)]
        })
        .collect();
    ldlt::solve(&mut b.graph, &m, &rhs)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `(name, parameters)` of each method of the hand-written `Dynamics` trait, in order.
    fn trait_methods() -> Vec<(String, Vec<String>)> {
        let source = include_str!("../../../runtime/src/traits.rs");
        source
            .lines()
            .filter_map(|line| line.trim().strip_prefix("fn "))
            .map(|signature| {
                let (name, rest) = signature.split_once('(').expect("a method has parameters");
                let (params, _) = rest.split_once(')').expect("its parameter list closes on the line");
                let params = params.split(", ").map(|param| param.split(':').next().unwrap_or("").to_owned());
                (name.to_owned(), params.collect())
            })
            .collect()
    }

    #[test]
    fn trait_entries_are_the_methods_of_the_kinematics_and_dynamics_traits_in_order() {
        let methods = trait_methods();
        assert!(methods.len() >= 11, "the traits' methods were not found: {methods:?}");
        for api in [Api::Planar, Api::Spatial] {
            let entries: Vec<(String, Vec<String>)> = Generated::ALL
                .into_iter()
                .filter(|entry| entry.spec(api).in_trait.is_some())
                .map(|entry| {
                    let args = entry.spec(api).args.iter().map(|arg| arg.name().to_owned()).collect();
                    (entry.name().to_owned(), args)
                })
                .collect();
            assert_eq!(entries, methods, "{api:?}");
        }
    }

    #[test]
    fn the_readme_names_every_entry() {
        let readme = include_str!("../../../README.md");
        for entry in Generated::ALL {
            assert!(readme.contains(&format!("`{entry}`")), "README.md does not mention `{entry}`");
        }
    }

    #[test]
    fn every_entry_is_found_by_its_name_and_names_are_distinct() {
        for entry in Generated::ALL {
            assert_eq!(Generated::from_name(entry.name()), Some(entry));
        }
        assert_eq!(Generated::from_name("mass"), None);
    }
}
