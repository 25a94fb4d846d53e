//! What the benchmarks compare: shared by the build script, which generates each case's module
//! with these functions alone (so the bench crate compiles none it does not call), and the
//! library, which calls them.

use eomgen_codegen::Selection;
use eomgen_codegen::internal::Generated;

/// The functions compared on every case, in table order.
pub const FUNCTIONS: [Generated; 7] = [
    Generated::ToolPose,
    Generated::Jacobian,
    Generated::MassMatrix,
    Generated::Coriolis,
    Generated::Gravity,
    Generated::InverseDynamics,
    Generated::ForwardDynamics,
];

/// The derivatives compared, in table order, on the derivative cases only.
pub const DERIVATIVES: [Generated; 2] = [Generated::InverseDynamicsDerivatives, Generated::ForwardDynamicsDerivatives];

/// The functions of parameters given at run time, `eomgen_with` beside `eomgen`, and the
/// description's parameters they are called with.
pub const WITH: [Generated; 4] = [
    Generated::StandardParameters,
    Generated::InverseDynamicsWith,
    Generated::MassMatrixWith,
    Generated::ForwardDynamicsWith,
];

/// The functions a case's module needs: [`FUNCTIONS`], [`WITH`], and [`DERIVATIVES`] where its
/// derivatives are compared.
pub fn selection(derivatives: bool) -> Selection {
    let derivatives = if derivatives { &DERIVATIVES[..] } else { &[] };
    Selection::of(FUNCTIONS.into_iter().chain(WITH).chain(derivatives.iter().copied()))
}
