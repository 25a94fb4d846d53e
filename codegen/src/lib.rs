//! eomgen's generator: robot description → numeric chain → symbolic equations → Rust module.
//!
//! A build script uses [`Config`]; a program that wants the chain or the code itself uses
//! [`load`] / [`parse`] (a description file or text to a validated chain), [`load_all`],
//! [`generate`] / [`generate_all`] (the Rust module as text) and [`to_toml`] (a chain back to a
//! description). Everything that can go wrong is an [`Error`], whose `Display` renders it the
//! way rustc does.
//!
//! See `ARCHITECTURE.md` at the repository root for the data flow and which module owns which
//! step. The command line (`src/main.rs`) and [`Config`] are thin shells over the functions
//! here.

#![warn(missing_docs)]

mod algebra;
mod algorithms;
mod catalogue;
mod config;
mod description;
mod emit;
mod error;
mod evaluate;
mod excite;
mod identify;
mod model;
mod pipeline;
mod suggest;

pub use catalogue::selection::{Group, Selection};
pub use config::{Config, Written};
pub use description::{Loaded, ReadOptions, Reading, URDF_GRAVITY, load, module_name, parse, read, read_text, to_toml};
pub use emit::Scalar;
pub use error::{
    ChainProblem, EndsProblem, Error, FieldProblem, FileProblem, Location, MAX_PROBLEMS, MjcfProblem, Problem,
    ProblemKind, UrdfProblem, ValueProblem, Warning,
};
pub use pipeline::{Generation, Module, generate, generate_all, load_all, selection};

/// The generator's inside, for the `eomgen` command line, the workspace's tests and its bench
/// crate. **Not a stable API**: anything here may change or go in any release.
#[doc(hidden)]
pub mod internal {
    pub use crate::algebra::graph::Arg;
    pub use crate::catalogue::identifiable::BaseParameters;
    pub use crate::catalogue::model::Model;
    pub use crate::catalogue::{Form, Function, Generated, Inputs, Trait, functions};
    pub use crate::config::write_if_changed;
    pub use crate::description::{DhTable, dh_table};
    pub use crate::emit::equations::{Notation, equations, symbolic_equations};
    pub use crate::emit::report::{joint_letters, short_number, summary, table, urdf_gravity_note, urdf_summary};
    pub use crate::error::write_plain;
    pub use crate::evaluate::{
        Evaluation, Evaluator, Method, State, Symbolic, Value, eval_keys_help, evaluated, reference_value,
    };
    pub use crate::excite::{Excitation, ExciteError, JointLimits, Options as ExciteOptions, Peaks, design as excite};
    pub use crate::identify::{
        Consistent, DataError, DataProblem, Estimate, Fit, Identification, Log, Named, SteadyFor, identify,
        identify_payload, identify_with, margin, pseudo_inertia,
    };
}
