//! Builds one function's graph: the canonical forms lowered (polynomial variables mapped to
//! argument inputs), or the algorithms run on the graph itself, with what several entries share
//! (friction, the torques, the poses, the mass matrix).

use eomgen_runtime::chain::Api;

use super::entries::{coriolis, gravity, mass_matrix};
use super::model::{Frame, Model};
use super::{Form, Function, Generated};
use crate::algebra::GraphRing;
use crate::algebra::canonical::Quantity;
use crate::algebra::graph::{Arg, Graph, Id, indexed};
use crate::algebra::poly::{TrigPoly, Var};
use crate::algebra::vector::Pose;
use crate::algorithms::newton_euler::Wrench;
use crate::algorithms::{self, crba, kinematics, lagrange, ldlt, newton_euler};
use crate::model::frames::Rigid;
use crate::model::parameters::{self, Bodies, Inertial};

/// The doc's note on a function whose recursions move the regrouped bodies.
const REGROUPED: &str = "The bodies are regrouped (Khalil and Dombre 2002, §9.4): where the joint torques cannot tell a body's parameter from a combination of others, it is moved into them (a revolute joint's body gives its mass, its first moment along the axis and its `YY` to the bodies before it), and the recursions skip its products. The torques and `M` are the described bodies', to rounding.";

/// The outward pass of Newton–Euler as a function's doc says it, for every function built on it.
const NEWTON_EULER_OUTWARDS: &str = "Newton–Euler outwards: each joint frame's angular velocity and acceleration and its origin's acceleration, gravity (where the function has it) as an upward acceleration of the base (`w3x`, `dw3x`, `a3x`: joint frame 3's, in its axes), through its placement and its joint's motion, with `U = [ω̇]× + [ω]×²` (`u3_12`).";

/// Builds the graph of one function.
pub(crate) struct Builder<'m> {
    pub(super) model: &'m Model,
    pub(super) graph: Graph,
    /// The steps the function takes, in order, for its doc comment ([`Builder::steps`]).
    steps: Vec<&'static str>,
    /// Doc lines of what only the model knows (the base parameters' formulas), after the
    /// entry's own.
    notes: Vec<String>,
}

impl<'m> Builder<'m> {
    pub(super) fn new(model: &'m Model) -> Builder<'m> {
        Builder { model, graph: Graph::new(), steps: Vec::new(), notes: Vec::new() }
    }

    /// A doc line of what the model knows, after the entry's own lines.
    pub(super) fn note(&mut self, line: String) {
        self.notes.push(line);
    }

    /// Says the steps the function takes, in order, naming the intermediates a reader meets in
    /// its body; the doc comment lists them.
    pub(super) fn steps(&mut self, steps: &[&'static str]) {
        for step in steps {
            if !self.steps.contains(step) {
                self.steps.push(step);
            }
        }
    }

    /// `poly`, a planar model's closed form, as a node of the graph.
    pub(super) fn poly(&mut self, poly: &TrigPoly) -> Id {
        let symbols = &self.model.canonical.as_ref().expect("a closed form is of a planar model").symbols;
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

    /// Names an output or an entry's own step (`m11`, `tau1`), over a name an algorithm gave it.
    pub(super) fn named(&mut self, id: Id, name: String) -> Id {
        self.graph.rename(id, name)
    }

    pub(super) fn matrix(&mut self, prefix: &str, m: &[Vec<TrigPoly>]) -> Vec<Vec<Id>> {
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

    pub(super) fn vector(&mut self, prefix: &str, v: &[TrigPoly]) -> Vec<Id> {
        v.iter()
            .enumerate()
            .map(|(i, entry)| {
                let id = self.poly(entry);
                self.named(id, indexed(prefix, &[i]))
            })
            .collect()
    }

    /// `φ` of a frame: the linear phase when there is one, else `atan2(r10, r00)`.
    pub(super) fn phi(&mut self, frame: &Frame) -> Id {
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

    /// The one actuation step: each joint's rigid-body torque `rigid[i]` with its armature's,
    /// viscous and Coulomb friction's added, `IA q̈ + FV q̇ + FC sign(q̇)`, the coefficients
    /// `[IA, FV, FC]` of joint `i` given by `coefficients` (the description's constants, or
    /// the standard parameters' inputs).
    fn actuated(&mut self, rigid: &[Id], qdd: &[Id], coefficients: impl Fn(&mut Self, usize) -> [Id; 3]) -> Vec<Id> {
        let qd = self.inputs(Arg::Qd);
        (0..rigid.len())
            .map(|i| {
                let [armature, viscous, coulomb] = coefficients(self, i);
                let reflected = self.graph.mul(&[armature, qdd[i]]);
                let viscous = self.graph.mul(&[viscous, qd[i]]);
                let coulomb = if self.graph.as_constant(coulomb) == Some(0.0) {
                    coulomb
                } else {
                    let sign = self.graph.sign(qd[i]);
                    self.graph.mul(&[coulomb, sign])
                };
                self.graph.add(&[rigid[i], reflected, viscous, coulomb])
            })
            .collect()
    }

    /// `torques` named `tau1`, ….
    fn named_torques(&mut self, torques: Vec<Id>) -> Vec<Id> {
        torques.into_iter().enumerate().map(|(i, tau)| self.named(tau, indexed("tau", &[i]))).collect()
    }

    /// Joint `i`'s `[IA, FV, FC]` as the description gives them; with `armature` false, `IA`
    /// is 0 (for torques whose `M` has the armature already).
    fn described_actuation(&mut self, i: usize, armature: bool) -> [Id; 3] {
        let frame = &self.model.frames.joints[i];
        let (ia, fv, fc) =
            (if armature { frame.armature } else { 0.0 }, frame.friction.viscous, frame.friction.coulomb);
        [ia, fv, fc].map(|value| self.graph.constant(value))
    }

    /// `M q̈ + C q̇ + g + friction` per joint at the accelerations `qdd` (the inputs, or nodes
    /// of the graph), or with `qdd` `None` only the bias `C q̇ + g + friction`, computed in
    /// `form`; with `loaded`, less `Jᵀ f` for the wrench `tool_wrench` on the robot at its tool.
    pub(super) fn torques(&mut self, form: Form, qdd: Option<&[Id]>, loaded: bool) -> Vec<Id> {
        let model = self.model;
        let n = model.dof();
        let with_acceleration = qdd.is_some();
        let qdd: Vec<Id> = qdd.map_or_else(|| vec![self.graph.constant(0.0); n], <[Id]>::to_vec);
        match form {
            Form::Lagrange => {
                let coriolis = self.vector("cqd", coriolis::closed_form(model));
                let gravity = self.vector("g", gravity::closed_form(model));
                let m = if with_acceleration { self.matrix("m", mass_matrix::closed_form(model)) } else { Vec::new() };
                let resisted = if loaded { self.planar_tool_torques() } else { Vec::new() };
                let rigid: Vec<Id> = (0..n)
                    .map(|i| {
                        let mut terms = vec![coriolis[i], gravity[i]];
                        for (j, &qdd_j) in qdd.iter().enumerate().filter(|_| with_acceleration) {
                            terms.push(self.graph.mul(&[m[i][j], qdd_j]));
                        }
                        if let Some(&jtf) = resisted.get(i) {
                            terms.push(self.graph.neg(jtf));
                        }
                        self.graph.add(&terms)
                    })
                    .collect();
                // The closed form's `M` has the armature on its diagonal already.
                self.actuated(&rigid, &qdd, |b, i| b.described_actuation(i, false))
            }
            Form::NewtonEuler | Form::Recursive | Form::Loops => {
                let qd = self.inputs(Arg::Qd);
                let load = if loaded { self.tool_load() } else { None };
                let rigid = self.newton_euler(&qd, &qdd, model.frames.gravity, load);
                self.steps(&["Per joint, the friction and the armature's `k q̈` added (`tau1`, …)."]);
                let torques = self.actuated(&rigid, &qdd, |b, i| b.described_actuation(i, true));
                self.named_torques(torques)
            }
        }
    }

    /// `Jᵀ f` per joint for the planar Jacobian's closed form (rows `vx`, `vy`, `ωz`) and the
    /// tool wrench's in-plane components `fx`, `fy`, `mz` (the others turn no joint of a planar
    /// chain), named `jtf1`, ….
    fn planar_tool_torques(&mut self) -> Vec<Id> {
        let jacobian = self.matrix("j", &self.model.kinematics().jacobian);
        let wrench = [0, 1, 5].map(|k| self.graph.input(Arg::ToolWrench, k));
        (0..self.model.dof())
            .map(|i| {
                let terms: Vec<Id> = (0..3).map(|row| self.graph.mul(&[jacobian[row][i], wrench[row]])).collect();
                let jtf = self.graph.add(&terms);
                self.named(jtf, indexed("jtf", &[i]))
            })
            .collect()
    }

    /// The wrench `tool_wrench` on the robot at its tool as a load on the joint frame the tool
    /// rides on, in its axes about its origin ([`newton_euler::tool_load`]).
    pub(super) fn tool_load(&mut self) -> Option<(usize, Wrench<Id>)> {
        let joints = self.joint_poses();
        self.steps(&[
            "The tool wrench `tool_wrench` in the axes of the joint frame the tool rides on, about its origin (`ft3x`, `nt3x`: in joint frame 3's).",
        ]);
        let wrench = std::array::from_fn(|k| self.graph.input(Arg::ToolWrench, k));
        let frames = &self.model.frames;
        newton_euler::tool_load(&mut self.ring(), frames, &joints, wrench)
    }

    /// The rigid-body torques by the unrolled recursion, its frame quantities named; `load` on
    /// the robot as for [`newton_euler::joint_wrenches`].
    pub(super) fn newton_euler(
        &mut self,
        qd: &[Id],
        qdd: &[Id],
        gravity: [f64; 3],
        load: Option<(usize, Wrench<Id>)>,
    ) -> Vec<Id> {
        let regrouped = self.regrouped_bodies();
        self.steps(&[
            NEWTON_EULER_OUTWARDS,
            if regrouped.is_some() {
                "Newton–Euler inwards with the bodies regrouped, about their joint frames' origins, `f = m a + U (m c)` and `n = I ω̇ + ω × I ω + (m c) × a` (`iw3x`, `idw3x`), the force and moment on everything beyond each joint (`f3x`, `n3x`), projected on the joint's axis."
            } else {
                "Newton–Euler inwards: each body's centre-of-mass acceleration and its `I ω`, `I ω̇` (`ac3x`, `iw3x`, `idw3x`), the force and moment on everything beyond each joint (`f3x`, `n3x`), projected on the joint's axis."
            },
        ]);
        let bodies = regrouped.as_deref().map_or(Bodies::Described, Bodies::Given);
        let frames = &self.model.frames;
        newton_euler::inverse_dynamics(&mut self.ring(), frames, (qd, qdd), gravity, load, bodies)
    }

    /// The bodies the torques' and `M`'s recursions move, where the standard parameters regroup
    /// ([`Model::regrouped`]): what they give the joints is the described bodies', with
    /// fewer products. A note in the function's doc says so. The planar API keeps the described
    /// bodies, so that its closed forms, in their parameters, stay the forms a person reads.
    fn regrouped_bodies(&mut self) -> Option<Vec<Inertial<Id>>> {
        if self.model.api == Api::Planar {
            return None;
        }
        let regrouped = self.model.regrouped()?;
        if !self.notes.iter().any(|note| note == REGROUPED) {
            self.notes.extend([String::new(), REGROUPED.to_owned()]);
        }
        let constants: Vec<Id> = regrouped.iter().map(|&x| self.graph.constant(x)).collect();
        let frames = &self.model.frames;
        Some(parameters::bodies(&mut self.ring(), frames, &constants))
    }

    /// The standard parameters `π` as inputs of the graph (`Arg::Parameters`), and the bodies
    /// they give, one per joint frame.
    fn parameter_inputs(&mut self) -> (Vec<Id>, Vec<Inertial<Id>>) {
        let n = self.model.dof();
        let pi: Vec<Id> = (0..Arg::Parameters.len(n)).map(|p| self.graph.input(Arg::Parameters, p)).collect();
        let frames = &self.model.frames;
        let bodies = parameters::bodies(&mut self.ring(), frames, &pi);
        (pi, bodies)
    }

    /// `τ(q, q̇, q̈; π)` (with `qdd` `None`, the bias `C q̇ + g + friction`) with the standard
    /// parameters `π` inputs of the graph: Newton–Euler's inward pass on the bodies they give,
    /// each joint's `IA q̈ + FV q̇ + FC sign(q̇)` added.
    pub(super) fn parametric_torques(&mut self, qdd: Option<&[Id]>) -> Vec<Id> {
        self.steps(&[
            NEWTON_EULER_OUTWARDS,
            "Newton–Euler inwards with the bodies' parameters about their joint frames' origins, `f = m a + U (m c)` and `n = I ω̇ + ω × I ω + (m c) × a` (`iw3x`, `idw3x`), the force and moment on everything beyond each joint (`f3x`, `n3x`), projected on the joint's axis; each joint's `IA q̈ + FV q̇ + FC sign(q̇)` added (`tau1`, …).",
        ]);
        let n = self.model.dof();
        let (pi, bodies) = self.parameter_inputs();
        let qd = self.inputs(Arg::Qd);
        let qdd: Vec<Id> = qdd.map_or_else(|| vec![self.graph.constant(0.0); n], <[Id]>::to_vec);
        let frames = &self.model.frames;
        let gravity = frames.gravity;
        let rigid = newton_euler::inverse_dynamics(
            &mut self.ring(),
            frames,
            (&qd, &qdd),
            gravity,
            None,
            Bodies::Given(&bodies),
        );
        let joint = |i: usize, at: usize| pi[i * parameters::PER_JOINT + at];
        let at = [parameters::at::ARMATURE, parameters::at::VISCOUS, parameters::at::COULOMB];
        let torques = self.actuated(&rigid, &qdd, |_, i| at.map(|at| joint(i, at)));
        self.named_torques(torques)
    }

    /// `M(q; π)` by the composite-rigid-body algorithm on the bodies the parameters `π` (inputs of
    /// the graph) give, each joint's `IA` on the diagonal.
    pub(super) fn parametric_mass_matrix(&mut self) -> Vec<Vec<Id>> {
        let (pi, bodies) = self.parameter_inputs();
        let armature: Vec<Id> =
            (0..self.model.dof()).map(|k| pi[k * parameters::PER_JOINT + parameters::at::ARMATURE]).collect();
        self.crba_mass_matrix(Bodies::Given(&bodies), &armature)
    }

    /// The regressor's columns `∂τ/∂πₚ`, each `DOF` long, in the order of `π`: the derivatives of
    /// [`Builder::parametric_torques`], which `π` has left (`τ` is linear in it).
    pub(super) fn regressor_columns(&mut self) -> Vec<Vec<Id>> {
        let qdd = self.inputs(Arg::Qdd);
        let tau = self.parametric_torques(Some(&qdd));
        self.steps(&[
            "Each of those differentiated by each parameter, which it is linear in: `df3x_dmx2` is how much of `f3x` a unit of joint 2's `MX` gives, and column `p` of row `i` is `dtau{i}` by parameter `p`.",
        ]);
        (0..Arg::Parameters.len(self.model.dof()))
            .map(|p| {
                let by = parameters::name(p).to_lowercase();
                self.graph.derivative_named(&tau, (Arg::Parameters, p), &by)
            })
            .collect()
    }

    /// Says that the function runs Newton–Euler's outward pass.
    pub(super) fn newton_euler_outwards(&mut self) {
        self.steps(&[NEWTON_EULER_OUTWARDS]);
    }

    /// Each joint's wrench by the unrolled recursion (its inward pass without the projection), its
    /// frame quantities named; `load` as for [`Builder::newton_euler`].
    pub(super) fn joint_wrenches(
        &mut self,
        qd: &[Id],
        qdd: &[Id],
        gravity: [f64; 3],
        load: Option<(usize, Wrench<Id>)>,
    ) -> Vec<Wrench<Id>> {
        self.steps(&[
            NEWTON_EULER_OUTWARDS,
            "Newton–Euler inwards: each body's centre-of-mass acceleration and its `I ω`, `I ω̇` (`ac3x`, `iw3x`, `idw3x`), then the force and moment on everything beyond each joint (`f3x`, `n3x`), carried joint by joint to the base.",
        ]);
        if self.model.frames.joints.iter().any(|frame| frame.report != Rigid::IDENTITY) {
            self.steps(&[
                "Each wrench then about the origin of the frame of the body after its joint and in its axes, where the description puts that frame: Craig's frame `i` (`dᵢ` along the axis from where the recursion runs), a URDF joint's child link frame (its axis turned back from z).",
            ]);
        }
        let frames = &self.model.frames;
        let mut r = self.ring();
        let wrenches = newton_euler::joint_wrenches(&mut r, frames, (qd, qdd), gravity, load, Bodies::Described);
        // Each in the frame of the body after its joint, at the joint.
        wrenches
            .into_iter()
            .zip(&frames.joints)
            .map(|(w, frame)| newton_euler::reported(&mut r, &frame.report, w))
            .collect()
    }

    /// `M(q)` in the form the module's `mass_matrix` keeps (lowering that function once to
    /// learn which), for the solves of forward dynamics.
    pub(super) fn kept_mass_matrix(&mut self) -> Vec<Vec<Id>> {
        let kept = Generated::MassMatrix.lower(self.model).form;
        self.mass_matrix(kept)
    }

    /// `q̈` from `M q̈ = τ − bias` by `M = L D Lᵀ` ([`ldlt::solve`]), the bias terms `C q̇ + g +
    /// friction` computed in `form`, `m` from [`Builder::kept_mass_matrix`].
    pub(super) fn forward_dynamics(&mut self, form: Form, m: &[Vec<Id>]) -> Vec<Id> {
        let bias = self.torques(form, None, false);
        self.solved_for(&bias, m)
    }

    /// `q̈` from `M q̈ = τ − bias` by `M = L D Lᵀ` ([`ldlt::solve`]).
    pub(super) fn solved_for(&mut self, bias: &[Id], m: &[Vec<Id>]) -> Vec<Id> {
        let rhs: Vec<Vec<Id>> = bias
            .iter()
            .enumerate()
            .map(|(i, &bias)| {
                let tau = self.graph.input(Arg::Tau, i);
                vec![tau, self.graph.neg(bias)]
            })
            .collect();
        self.steps(&[
            "`M = L D Lᵀ`: the pivots `d1`, … (and `inv_d1`), the factor `l21`, …; `L z = τ − bias` (`z1`, …); `q̈ = L⁻ᵀ D⁻¹ z` (`qdd1`, …).",
        ]);
        self.solve(m, &rhs)
    }

    /// `x` with `m x = b` by `m = L D Lᵀ` ([`ldlt::solve`]), each `bᵢ` as the terms of its sum.
    /// The graph shares one factorisation between the solves of one function.
    pub(super) fn solve(&mut self, m: &[Vec<Id>], b: &[Vec<Id>]) -> Vec<Id> {
        ldlt::solve(&mut self.graph, m, b)
    }

    /// The partial derivatives of `outputs` (named `{prefix}1`, … in the doc's words) with
    /// respect to each joint's entry of each of `args`: per argument the matrix of
    /// `∂outputᵢ/∂argⱼ`, flattened row-major, one matrix after the other. Each entry is named
    /// `d{prefix}1_dq2`.
    pub(super) fn partials(&mut self, outputs: &[Id], prefix: &str, args: &[Arg]) -> Vec<Id> {
        let n = self.model.dof();
        let mut flat = Vec::with_capacity(args.len() * outputs.len() * n);
        for &arg in args {
            let columns: Vec<Vec<Id>> = (0..n).map(|j| self.graph.derivative(outputs, (arg, j))).collect();
            for i in 0..outputs.len() {
                for (j, column) in columns.iter().enumerate() {
                    flat.push(self.named(column[i], format!("d{prefix}{}_d{}{}", i + 1, arg.name(), j + 1)));
                }
            }
        }
        flat
    }

    /// `∂τ/∂q` and `∂τ/∂q̇` of the torques `tau`, flattened as [`Builder::partials`] gives
    /// them. Without `christoffel_of`, both by differentiating the torques' graph; with the mass
    /// matrix `m` of those torques, `∂τ/∂q̇` as `2C + diag(FV)` instead: twice the Coriolis
    /// matrix of `m`'s Christoffel symbols ([`lagrange::coriolis_by_velocity`]), and the viscous
    /// friction of [`Builder::described_actuation`], the only other term of `τ` that depends on
    /// `q̇` away from `q̇ = 0`. `along` takes `∂τ/∂q` along the joints' directions
    /// ([`Builder::partials_along`]).
    pub(super) fn state_partials(&mut self, tau: &[Id], christoffel_of: Option<&[Vec<Id>]>, along: bool) -> Vec<Id> {
        let Some(m) = christoffel_of else {
            return self.partials(tau, "tau", &[Arg::Q, Arg::Qd]);
        };
        let mut flat =
            if along { self.partials_along(tau, "tau", Arg::Q) } else { self.partials(tau, "tau", &[Arg::Q]) };
        let by_velocity = lagrange::coriolis_by_velocity(&mut self.ring(), m);
        for (i, row) in by_velocity.into_iter().enumerate() {
            for (j, mut entry) in row.into_iter().enumerate() {
                if i == j {
                    let [_, viscous, _] = self.described_actuation(i, true);
                    entry = self.graph.add(&[entry, viscous]);
                }
                flat.push(self.named(entry, format!("dtau{}_dqd{}", i + 1, j + 1)));
            }
        }
        flat
    }

    /// [`Builder::partials`] by `arg` as loops over the directions: entry `(i, j)` is the
    /// derivative of `outputs[i]` along the `j`th unit direction ([`Graph::directional`]), the
    /// `j`th entry ([`Graph::at`]) of one node named `d{prefix}1_dq`, which emission writes as
    /// loops over the directions (`emit::function`).
    pub(super) fn partials_along(&mut self, outputs: &[Id], prefix: &str, arg: Arg) -> Vec<Id> {
        let n = self.model.dof();
        let column = self.graph.directional(outputs, arg);
        let mut flat = Vec::with_capacity(outputs.len() * n);
        for (i, entry) in column.into_iter().enumerate() {
            let entry = self.named(entry, format!("d{prefix}{}_d{}", i + 1, arg.name()));
            flat.extend((0..n).map(|j| self.graph.at(entry, j)));
        }
        flat
    }

    /// Argument `arg` of every joint: `arg[0]`, `arg[1]`, ….
    pub(super) fn inputs(&mut self, arg: Arg) -> Vec<Id> {
        (0..self.model.dof()).map(|j| self.graph.input(arg, j)).collect()
    }

    pub(super) fn finish(self, generated: Generated, outputs: Vec<Id>, form: Form) -> Function {
        let api = self.model.api;
        let mut doc: Vec<String> = generated.spec(api).doc.iter().map(|line| line.to_string()).collect();
        doc.extend(self.notes);
        if !self.steps.is_empty() {
            doc.extend([String::new(), "Steps:".to_owned()]);
            doc.extend(self.steps.iter().enumerate().map(|(k, step)| format!("{}. {step}", k + 1)));
        }
        Function::new(generated, api, doc, self.graph, outputs, form)
    }

    /// The graph as a ring, for the algorithms.
    pub(super) fn ring(&mut self) -> GraphRing<'_> {
        GraphRing { g: &mut self.graph, dof: self.model.dof() }
    }

    /// Each joint frame's pose in the base frame, by composition.
    pub(super) fn joint_poses(&mut self) -> Vec<Pose<Id>> {
        self.steps(&[
            "Each joint frame's pose, composed from the base out, its placement then its joint's motion (`rot3_12`, `o3x`: joint frame 3's rotation and origin).",
        ]);
        let frames = &self.model.frames;
        kinematics::joint_poses(&mut self.ring(), frames)
    }

    /// Each row's frame in the base frame, from the joint frames' poses; the last is the tool
    /// frame.
    pub(super) fn row_poses(&mut self, joints: &[Pose<Id>]) -> Vec<Pose<Id>> {
        self.steps(&["Each row's frame, on the joint frame it rides on."]);
        let frames = &self.model.frames;
        kinematics::row_poses(&mut self.ring(), frames, joints)
    }

    /// The tool frame (the frame after the last row) in the base frame.
    pub(super) fn tool_frame(&mut self, joints: &[Pose<Id>]) -> Pose<Id> {
        self.steps(&["The tool frame, on the last joint frame."]);
        let tool = self.model.frames.tool();
        kinematics::attached_pose(&mut self.ring(), joints, tool)
    }

    /// `M(q)`, armature included: the closed form (planar API) or the composite-rigid-body
    /// algorithm; entries named `m11`, ….
    pub(super) fn mass_matrix(&mut self, form: Form) -> Vec<Vec<Id>> {
        if form == Form::Lagrange {
            return self.matrix("m", mass_matrix::closed_form(self.model));
        }
        let model = self.model;
        let armature: Vec<Id> = model.frames.joints.iter().map(|frame| self.graph.constant(frame.armature)).collect();
        let regrouped = self.regrouped_bodies();
        self.crba_mass_matrix(regrouped.as_deref().map_or(Bodies::Described, Bodies::Given), &armature)
    }

    /// `M` of `bodies` by the composite-rigid-body algorithm, `armature` on its diagonal, its
    /// entries named `m11`, ….
    fn crba_mass_matrix(&mut self, bodies: Bodies<'_, Id>, armature: &[Id]) -> Vec<Vec<Id>> {
        self.steps(&[
            "Each joint frame in the one before it: its placement, then its joint's motion.",
            "The composite bodies from the tip in: mass, first moment and inertia about the joint frame's origin (`mc3`, `hc3x`, `ic3_12`), a child's turned into its parent's axes first (`hr4x`, `ir4_12`).",
            "Column k of `M`: the force and moment that accelerate composite body k at unit `q̈ₖ`, carried inwards (`f4at2x`, `n4at2x`: column 4's at joint frame 2) and projected on each joint's axis; the armature on the diagonal (`m11`, …).",
        ]);
        let frames = &self.model.frames;
        let mut r = self.ring();
        let mut m = crba::mass_matrix(&mut r, frames, bodies);
        algorithms::add_armature(&mut r, &mut m, armature);
        // The upper triangle names the entries both triangles share (`m12`, not `m21`).
        for (i, row) in m.iter().enumerate() {
            for (j, &entry) in row.iter().enumerate().skip(i) {
                self.named(entry, indexed("m", &[i, j]));
            }
        }
        m
    }
}
