//! Lowering: the derived [`Model`] becomes the generated functions, each one expression
//! [`Graph`] with its outputs. Emission ([`crate::emit`]) renders these graphs as Rust and the
//! symbolic evaluator ([`Function::eval`]) interprets the very same graphs, so the numbers the
//! cross-checks see are the numbers the emitted code computes.

//!
//! Each entry is one file of `entries/`: its [`Spec`] (name, arguments, output, docs, trait,
//! formulations) and its builder. The catalogue here lists them ([`Generated`]) and picks each
//! function's formulation by cost, in one place ([`cheaper`]).

pub(crate) mod builder;
pub mod identifiable;
pub mod model;
pub mod selection;

use eomgen_runtime::chain::Api;

use crate::algebra::graph::{Arg, Graph, Id, OpCount};
use crate::algebra::tape::Tape;
use builder::Builder;
use model::Model;
use selection::Selection;

/// A dimension of a returned array: the number of joints, the number of DH rows, of standard
/// or base parameters, or fixed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dim {
    /// `DOF`, the number of joint variables.
    Dof,
    /// `ROWS`, the number of DH rows (fixed rows included).
    Rows,
    /// `PARAMETERS`, the standard dynamic parameters (thirteen per joint).
    Parameters,
    /// `BASE_PARAMETERS`, the base parameters: found by the model's analysis
    /// ([`model::Model::base`]).
    BaseParameters,
    Fixed(usize),
}

impl Dim {
    /// The dimension's size for a chain of `dof` joint variables and `rows` DH rows; the base
    /// parameters' number is the model's to say ([`model::Model::base`]), and `None` here. A
    /// matrix is cut into its rows by the first dimension, which is never that one.
    pub fn size(self, dof: usize, rows: usize) -> Option<usize> {
        match self {
            Dim::Dof => Some(dof),
            Dim::Rows => Some(rows),
            Dim::Parameters => Some(Arg::Parameters.len(dof)),
            Dim::BaseParameters => None,
            Dim::Fixed(n) => Some(n),
        }
    }

    /// The size of a matrix's first dimension (never the base parameters).
    pub fn rows(self, dof: usize, rows: usize) -> usize {
        self.size(dof, rows).expect("a matrix's rows are joints, DH rows, parameters or fixed")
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
    /// A tuple of `count` matrices `[[T; cols]; rows]`, flattened one after the other, each
    /// row-major.
    Matrices(usize, Dim, Dim),
    /// `Pose2 { x, y, phi }`, flattened `x, y, phi`.
    Pose2,
    /// `[Pose2; n]`, flattened pose after pose.
    Poses2(Dim),
    /// `Pose3 { position, rotation }`, flattened `px, py, pz` then the rotation row-major.
    Pose3,
    /// `[Pose3; n]`, flattened pose after pose.
    Poses3(Dim),
}

/// How a function's graph is derived: the algebra and the algorithm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// The canonical forms of the Lagrange derivation lowered into the graph (the closed form
    /// `M(q) q̈ + C(q, q̇) q̇ + g(q)` for the torques): what a planar module reads as a textbook,
    /// and cheapest for short chains.
    Lagrange,
    /// The recursive Newton–Euler algorithm unrolled into the graph: O(N) operations.
    NewtonEuler,
    /// The other algorithms run on the graph itself: frames composed joint by joint, `M` by the
    /// composite-rigid-body algorithm, `C` by differentiating `M`'s graph, gravity by composite
    /// first moments; for the derivatives, `∂τ/∂q` of the Newton–Euler graph and `∂τ/∂q̇` as
    /// `2C + diag(viscous)` from that `C`.
    Recursive,
    /// For the derivatives, [`Form::Recursive`] with `∂τ/∂q` taken along each joint's direction
    /// by one loop body for all of them (`Graph::directional`): a loop for each range of joints
    /// whose motion a value depends on, so that a joint's derivative still skips the links
    /// before it, in a fraction of the code. What reads the columns one by one (the solves of
    /// `forward_dynamics_derivatives`) reads their entries after the loops (`Graph::at`).
    Loops,
}

impl Form {
    /// Whether `model` allows the form: the closed form needs the canonical forms.
    pub fn available(self, model: &Model) -> bool {
        match self {
            Form::Lagrange => model.canonical.is_some(),
            Form::NewtonEuler | Form::Recursive | Form::Loops => true,
        }
    }

    /// How `eomgen ops` names the form.
    pub fn name(self) -> &'static str {
        match self {
            Form::Lagrange => "Lagrange closed form",
            Form::NewtonEuler => "unrolled Newton–Euler",
            Form::Recursive => "unrolled recursion",
            Form::Loops => "recursion in loops over the joints' directions",
        }
    }
}

/// Declares [`Generated`], its [`Generated::ALL`], [`Generated::spec`] and the entries' files
/// from one list of `Entry => file`, so no entry can be left out of the iteration: an entry is
/// its line here and its file `entries/<file>.rs`, whose `spec(api)` says what it is.
macro_rules! catalogue {
    ($($(#[$doc:meta])* $entry:ident => $file:ident,)*) => {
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

            /// The entry's name, arguments, output, docs, trait membership, formulations and
            /// builder, for a module of `api` (the kinematic entries' interface differs between the
            /// planar and the spatial API).
            pub fn spec(self, api: Api) -> Spec {
                match self {
                    $(Generated::$entry => entries::$file::spec(api),)*
                }
            }
        }

        /// The catalogue's entries, one file each: the entry's [`Spec`] and its builder, for every
        /// formulation it lists, and a planar model's closed form where it has one (its
        /// `closed_form`, which the emitter's `equations` reads too).
        pub(crate) mod entries {
            $(pub(crate) mod $file;)*
        }
    };
}

catalogue! {
    /// `tool_pose(q) -> Pose2` (planar API) or `Pose3` (spatial API).
    ToolPose => tool_pose,
    /// `link_poses(q) -> [Pose2; ROWS]` or `[Pose3; ROWS]`.
    LinkPoses => link_poses,
    /// `tool_transform(q) -> [[T; 4]; 4]`.
    ToolTransform => tool_transform,
    /// `jacobian(q) -> [[T; DOF]; 3]` (planar API) or `[[T; DOF]; 6]` (spatial API).
    Jacobian => jacobian,
    /// `jacobian_dot_qd(q, qd) -> [T; 3]` (planar API) or `[T; 6]` (spatial API).
    JacobianDotQd => jacobian_dot_qd,
    /// `mass_matrix(q) -> [[T; DOF]; DOF]`.
    MassMatrix => mass_matrix,
    /// `coriolis_matrix(q, qd) -> [[T; DOF]; DOF]`.
    CoriolisMatrix => coriolis_matrix,
    /// `coriolis(q, qd) -> [T; DOF]`.
    Coriolis => coriolis,
    /// `gravity(q) -> [T; DOF]`.
    Gravity => gravity,
    /// `inverse_dynamics(q, qd, qdd) -> [T; DOF]`.
    InverseDynamics => inverse_dynamics,
    /// `inverse_dynamics_loaded(q, qd, qdd, tool_wrench) -> [T; DOF]`.
    InverseDynamicsLoaded => inverse_dynamics_loaded,
    /// `inverse_dynamics_derivatives(q, qd, qdd) -> ([[T; DOF]; DOF], [[T; DOF]; DOF])`.
    InverseDynamicsDerivatives => inverse_dynamics_derivatives,
    /// `forward_dynamics(q, qd, tau) -> [T; DOF]`.
    ForwardDynamics => forward_dynamics,
    /// `forward_dynamics_derivatives(q, qd, tau) -> ([[T; DOF]; DOF], [[T; DOF]; DOF], [[T; DOF]; DOF])`.
    ForwardDynamicsDerivatives => forward_dynamics_derivatives,
    /// `joint_wrenches(q, qd, qdd) -> [[T; 6]; DOF]`.
    JointWrenches => joint_wrenches,
    /// `joint_wrenches_loaded(q, qd, qdd, tool_wrench) -> [[T; 6]; DOF]`.
    JointWrenchesLoaded => joint_wrenches_loaded,
    /// `kinetic_energy(q, qd) -> T`.
    KineticEnergy => kinetic_energy,
    /// `potential_energy(q) -> T`.
    PotentialEnergy => potential_energy,
    /// `standard_parameters() -> [T; PARAMETERS]`.
    StandardParameters => standard_parameters,
    /// `regressor(q, qd, qdd) -> [[T; PARAMETERS]; DOF]`.
    Regressor => regressor,
    /// `base_parameters() -> [T; BASE_PARAMETERS]`.
    BaseParameters => base_parameters,
    /// `base_regressor(q, qd, qdd) -> [[T; BASE_PARAMETERS]; DOF]`.
    BaseRegressor => base_regressor,
    /// `inverse_dynamics_with(q, qd, qdd, parameters) -> [T; DOF]`.
    InverseDynamicsWith => inverse_dynamics_with,
    /// `mass_matrix_with(q, parameters) -> [[T; DOF]; DOF]`.
    MassMatrixWith => mass_matrix_with,
    /// `forward_dynamics_with(q, qd, tau, parameters) -> [T; DOF]`.
    ForwardDynamicsWith => forward_dynamics_with,
}

/// The runtime traits a module's unit struct implements.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Trait {
    /// `eomgen_runtime::Kinematics`: the tool's pose, transform and Jacobian.
    Kinematics,
    /// `eomgen_runtime::Dynamics`: the equations of motion and the energies.
    Dynamics,
    /// `eomgen_runtime::Derivatives`: the dynamics' derivatives.
    Derivatives,
}

/// What the catalogue says about one generated function.
#[derive(Clone, Copy)]
pub struct Spec {
    /// The Rust name of the function (and of the trait method).
    pub name: &'static str,
    /// Its parameters in order, each `&[T; DOF]` (`&[T; 6]` for the tool wrench).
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
    /// The key `eomgen eval` prints the function's value under, if it prints it (the reference
    /// engine of [`crate::evaluate`] computes it too); its help lists the keys from here.
    pub eval: Option<&'static str>,
    /// The formulations it can be built in, the preferred first: of those the model allows
    /// ([`Form::available`]), the one with the lowest [`Function::cost`] is kept, the first on a
    /// tie ([`cheaper`]).
    pub forms: &'static [Form],
    /// Builds the graph in a formulation: the outputs, flattened in the order of [`Output`].
    pub(crate) build: fn(&mut Builder, Form) -> Vec<Id>,
}

impl Generated {
    /// The Rust name of the function (the same in both APIs).
    pub fn name(self) -> &'static str {
        self.spec(Api::Planar).name
    }

    /// The function's parameters, in order (the same in both APIs).
    pub fn args(self) -> &'static [Arg] {
        self.spec(Api::Planar).args
    }

    /// The entry called `name`, if there is one.
    pub fn from_name(name: &str) -> Option<Generated> {
        Generated::ALL.into_iter().find(|entry| entry.name() == name)
    }

    /// The function lowered for `model`: of its formulations the model allows, the cheapest
    /// ([`cheaper`]), its doc comment saying which and what the others cost.
    pub fn lower(self, model: &Model) -> Function {
        let spec = self.spec(model.api);
        let candidates = spec.forms.iter().filter(|form| form.available(model)).map(|&form| self.built_in(model, form));
        cheaper(candidates.collect())
    }

    /// The function lowered for `model` in `form`, or `None` if the entry has no such
    /// formulation or the model does not allow it.
    pub fn lower_in(self, model: &Model, form: Form) -> Option<Function> {
        let listed = self.spec(model.api).forms.contains(&form);
        (listed && form.available(model)).then(|| self.built_in(model, form))
    }

    fn built_in(self, model: &Model, form: Form) -> Function {
        let mut b = Builder::new(model);
        let outputs = (self.spec(model.api).build)(&mut b, form);
        b.finish(self, outputs, form)
    }
}

/// The entry's Rust name.
impl std::fmt::Display for Generated {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The operations (as [`OpCount::cost`] counts them) whose code a 32 kB level-one instruction
/// cache holds: about 8 bytes of machine code each, measured on the bundled arms' straight-line
/// functions (`nm -S` of a release build, BENCHMARKS.md §16).
pub(crate) const CACHED_OPERATIONS: usize = 4096;

/// One generated function, lowered: its catalogue entry and its graph.
pub struct Function {
    /// Its catalogue entry.
    pub generated: Generated,
    /// The interface of the module it is generated for.
    pub api: Api,
    /// Doc comment lines: the entry's, and for a choice of formulation which one was kept.
    pub doc: Vec<String>,
    /// The expression graph its outputs are nodes of.
    pub graph: Graph,
    /// Flattened in the order of the entry's `Output`; the graph names the intermediates worth naming.
    pub outputs: Vec<Id>,
    /// The formulation it was built in.
    pub form: Form,
    /// The outputs' graph flattened for [`Function::eval`].
    tape: Tape,
    /// Whether it has loops over the joints' directions (`Arg::Direction`).
    loops: bool,
}

impl Function {
    fn new(generated: Generated, api: Api, doc: Vec<String>, graph: Graph, outputs: Vec<Id>, form: Form) -> Function {
        // The canonical forms have one spelling per expression already.
        let (graph, outputs) = if form == Form::Lagrange { (graph, outputs) } else { graph.spliced(&outputs) };
        let tape = Tape::new(&graph, &outputs);
        let loops = tape.reads(Arg::Direction);
        Function { generated, api, doc, graph, outputs, form, tape, loops }
    }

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

    /// The operations it takes, as emitted.
    pub fn op_count(&self) -> OpCount {
        self.graph.op_count(&self.outputs)
    }

    /// What `cheaper` compares formulations by: the [`OpCount::cost`] of the operations run,
    /// plus that of the operations written beyond `CACHED_OPERATIONS`. Code past what a
    /// level-one instruction cache holds comes from further out on every call, at about the
    /// cost of running it again (BENCHMARKS.md §16); so straight-line code that outgrows the
    /// cache can cost more than loops that run more operations in less code.
    pub fn cost(&self) -> usize {
        let written = self.graph.op_count_along(&self.outputs, false).cost();
        self.op_count().cost() + written.saturating_sub(CACHED_OPERATIONS)
    }

    /// Evaluates the function's outputs at `inputs`, which give every argument it reads.
    pub fn eval(&self, inputs: Inputs) -> Vec<f64> {
        self.eval_in(inputs, &mut Vec::new())
    }

    /// [`Function::eval`] with the nodes' values kept in `values`, which an evaluator of many
    /// states allocates once ([`Tape::eval`]).
    pub fn eval_in(&self, inputs: Inputs, values: &mut Vec<f64>) -> Vec<f64> {
        self.tape.eval(|arg, i| inputs.value(arg, i), values)
    }

    /// Whether it has loops over the joints' directions ([`Form::Loops`]).
    pub(crate) fn loops_over_directions(&self) -> bool {
        self.loops
    }

    /// [`Function::eval`] with a first-order bound on each output's error in a floating-point
    /// type of unit roundoff `u` ([`Tape::eval_with_error_bound`]).
    pub fn eval_with_error_bound(&self, inputs: Inputs, u: f64) -> (Vec<f64>, Vec<f64>) {
        self.tape.eval_with_error_bound(|arg, i| inputs.value(arg, i), u)
    }
}

/// The values of a function's arguments, each kind with its slice (`DOF` long for the joint
/// arrays); arguments the function does not read may be left out. A new kind of argument is a
/// new [`Arg`], and the evaluators' signatures stay as they are.
#[derive(Clone, Copy)]
pub struct Inputs<'a>(pub &'a [(Arg, &'a [f64])]);

impl Inputs<'_> {
    /// Entry `i` of argument `arg`. A function read at inputs that lack one of its arguments
    /// is a mistake of the caller (the cross-checks), reported by name.
    fn value(&self, arg: Arg, i: usize) -> f64 {
        let (_, values) = self.0.iter().find(|(a, _)| *a == arg).unwrap_or_else(|| panic!("no `{}` given", arg.name()));
        values[i]
    }
}

/// The generated functions of `model` that `selection` has, in the order they are emitted. A doc
/// comment's link to a function left out is written as its name alone, so that the module's
/// documentation has no broken link.
pub fn functions(model: &Model, selection: Selection) -> Vec<Function> {
    let omitted: Vec<String> = Generated::ALL
        .into_iter()
        .filter(|&entry| !selection.contains(entry))
        .map(|entry| format!("[`{entry}`]"))
        .collect();
    let unlink =
        |line: &str| omitted.iter().fold(line.to_owned(), |line, link| line.replace(link, &link[1..link.len() - 1]));
    selection
        .entries()
        .map(|entry| {
            let mut function = entry.lower(model);
            function.doc = function.doc.iter().map(|line| unlink(line)).collect();
            function
        })
        .collect()
}

/// Of an entry's formulations, the one with the lowest [`Function::cost`] (the first listed, the
/// closed form where there is one, on a tie, as it reads better). Its doc comment says which
/// it is, what it costs and what the others would; an entry with one formulation, the closed
/// form, needs no such line.
fn cheaper(mut candidates: Vec<Function>) -> Function {
    candidates.sort_by_key(Function::cost);
    let mut candidates = candidates.into_iter();
    let mut best = candidates.next().expect("every entry has a formulation every model allows");
    let others: Vec<String> =
        candidates.map(|other| format!("the {} would take {}", other.form.name(), other.op_count())).collect();
    // A function of constants (the parameters) computes nothing to choose between.
    let computes = best.op_count() != OpCount::default();
    if computes && (!others.is_empty() || best.form != Form::Lagrange) {
        let mut line = format!("Computed in the {} ({}", best.form.name(), best.op_count());
        for other in others {
            line.push_str(&format!("; {other}"));
        }
        best.doc.push(String::new());
        best.doc.push(line + ").");
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A trait's methods: `(name, parameters)` each.
    type Methods = Vec<(String, Vec<String>)>;

    /// Each hand-written trait of `runtime/src/traits.rs` by name, with `(name, parameters)` of
    /// each of its methods, in order (a signature may run over several lines).
    fn trait_methods() -> Vec<(String, Methods)> {
        let source = include_str!("../../../runtime/src/traits.rs");
        let mut traits: Vec<(String, Methods)> = Vec::new();
        let mut lines = source.lines().map(str::trim);
        while let Some(line) = lines.next() {
            if let Some(declared) = line.strip_prefix("pub trait ") {
                let name = declared.split(['<', ' ', '{']).next().unwrap_or("");
                traits.push((name.to_owned(), Vec::new()));
            } else if let Some(start) = line.strip_prefix("fn ") {
                let mut signature = start.to_owned();
                while !signature.contains(')') {
                    signature.push_str(lines.next().expect("the parameter list closes"));
                    signature.push(' ');
                }
                let (name, rest) = signature.split_once('(').expect("a method has parameters");
                let (params, _) = rest.split_once(')').expect("its parameter list closes");
                let params = params.split(',').map(|param| param.split(':').next().unwrap_or("").trim().to_owned());
                let params = params.filter(|param| !param.is_empty()).collect();
                traits.last_mut().expect("methods are in a trait").1.push((name.to_owned(), params));
            }
        }
        traits
    }

    #[test]
    fn trait_entries_are_the_methods_of_their_traits_in_order() {
        let traits = trait_methods();
        let names: Vec<&str> = traits.iter().map(|(name, _)| name.as_str()).collect();
        assert_eq!(names, ["Kinematics", "Dynamics", "Derivatives"], "the traits were not found");
        for api in [Api::Planar, Api::Spatial] {
            for (name, methods) in &traits {
                let entries: Vec<(String, Vec<String>)> = Generated::ALL
                    .into_iter()
                    .filter(|entry| entry.spec(api).in_trait.is_some_and(|of| format!("{of:?}") == *name))
                    .map(|entry| {
                        let args = entry.spec(api).args.iter().map(|arg| arg.name().to_owned()).collect();
                        (entry.name().to_owned(), args)
                    })
                    .collect();
                assert_eq!(&entries, methods, "{name}, {api:?}");
            }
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
