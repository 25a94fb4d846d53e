//! The module: the functions with the items they need (constants, types, the runtime traits'
//! implementations), under the header.

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use eomgen_runtime::chain::Api;
use eomgen_runtime::stress::Profile;

use super::function::{batch, function, return_type};
use super::literal::Scalar;
use super::{DOF_DOC, format};
use crate::algebra::graph::Arg;
use crate::catalogue::model::Model;
use crate::catalogue::selection::Selection;
use crate::catalogue::{Dim, Function, Generated, Output, Trait};
use crate::model::parameters;

/// `PARAMETERS` and the parameters' names, in the order of `standard_parameters`.
pub(super) fn parameter_items(model: &Model) -> String {
    let count = Arg::Parameters.len(model.dof());
    let count_literal = Literal::usize_unsuffixed(count);
    let names = (0..count).map(parameters::name);
    format(quote! {
        /// The number of standard dynamic parameters, thirteen per joint.
        pub const PARAMETERS: usize = #count_literal;
        /// The standard parameters' names, in their order: `ZZ2` is joint 2's `ZZ`.
        pub const PARAMETER_NAMES: [&str; PARAMETERS] = [#(#names),*];
    })
}

/// `BASE_PARAMETERS` and the base parameters' names, in the order of `base_parameters`: the
/// model's analysis of the base parameters, which only these need.
pub(super) fn base_parameter_items(model: &Model) -> String {
    let base = model.base();
    let base_literal = Literal::usize_unsuffixed(base.count());
    let base_names = base.kept().map(parameters::name);
    format(quote! {
        /// The number of base parameters.
        pub const BASE_PARAMETERS: usize = #base_literal;
        /// Each base parameter's name: the standard parameter it keeps (the others grouped into it
        /// are in `base_parameters`' doc comment).
        pub const BASE_PARAMETER_NAMES: [&str; BASE_PARAMETERS] = [#(#base_names),*];
    })
}

/// `paper_2dof` → `Paper2dof`.
pub(super) fn type_name(name: &str) -> String {
    name.split('_')
        .filter(|part| !part.is_empty())
        .map(|part| {
            let mut chars = part.chars();
            chars.next().map(|c| c.to_ascii_uppercase().to_string() + chars.as_str()).unwrap_or_default()
        })
        .collect()
}

/// What a module's functions use of the items around them, so that a module of some functions
/// has only what those need.
pub(super) struct Needs {
    /// `PARAMETERS` and `PARAMETER_NAMES`: a function takes or returns the standard parameters.
    pub(super) parameters: bool,
    /// `BASE_PARAMETERS` and `BASE_PARAMETER_NAMES` (and the base parameters' analysis).
    pub(super) base_parameters: bool,
    /// The `JointMatrix` type of the derivatives.
    pub(super) joint_matrix: bool,
    /// `SECTIONS`, beside the joint wrenches it turns into stresses.
    pub(super) sections: bool,
    /// `LANES`, `Lanes` and `LengthMismatch`: a function has a batch form.
    pub(super) batch: bool,
    /// The pose type: a function returns poses, or the module implements `Kinematics`.
    pub(super) pose: bool,
    /// `DIRECTIONS`: a function computes a derivative one column at a time.
    pub(super) directions: bool,
    /// The runtime traits the module's unit struct implements: those whose every method it has.
    pub(super) traits: Vec<Trait>,
}

impl Needs {
    pub(super) fn of(functions: &[Function]) -> Needs {
        let dims = |output: Output| match output {
            Output::Vector(d) => vec![d],
            Output::Matrix(r, c) | Output::Matrices(_, r, c) => vec![r, c],
            Output::Scalar | Output::Pose2 | Output::Poses2(_) | Output::Pose3 | Output::Poses3(_) => Vec::new(),
        };
        let any_dim = |dim: Dim| functions.iter().any(|f| dims(f.output()).contains(&dim));
        let selection = Selection::of(functions.iter().map(|f| f.generated));
        let traits: Vec<Trait> = [Trait::Kinematics, Trait::Dynamics, Trait::Derivatives]
            .into_iter()
            .filter(|&of| selection.implements(of))
            .collect();
        let poses = functions
            .iter()
            .any(|f| matches!(f.output(), Output::Pose2 | Output::Poses2(_) | Output::Pose3 | Output::Poses3(_)));
        Needs {
            parameters: any_dim(Dim::Parameters) || functions.iter().any(|f| f.args().contains(&Arg::Parameters)),
            base_parameters: any_dim(Dim::BaseParameters),
            joint_matrix: functions.iter().any(|f| matches!(f.output(), Output::Matrices(..))),
            sections: selection.contains(Generated::JointWrenches)
                || selection.contains(Generated::JointWrenchesLoaded),
            batch: functions.iter().any(|f| f.generated.spec(f.api).batch.is_some()),
            pose: poses || traits.contains(&Trait::Kinematics),
            directions: functions.iter().any(Function::loops_over_directions),
            traits,
        }
    }
}

/// The whole generated module for a model, formatted; `source` names the description file in
/// the header. It has the functions given, and of the items around them (constants, types, the
/// traits' implementations) those the functions need ([`Needs`]).
pub fn module(
    functions: &[Function],
    model: &Model,
    name: &str,
    scalar: Scalar,
    source: &str,
    summary: &str,
) -> String {
    let (dof, rows) = (model.dof(), model.frames.rows.len());
    let needs = Needs::of(functions);
    let mut uses_real = false;
    let mut items: Vec<String> = Vec::new();
    for f in functions {
        let (text, trig) = function(f, scalar, dof, rows, false);
        uses_real |= trig;
        items.push(text);
        if let Some(output) = f.generated.spec(f.api).batch {
            let (text, trig) = function(f, scalar, dof, rows, true);
            uses_real |= trig;
            items.push(text);
            items.push(batch(f, scalar, output));
        }
    }
    let ty = scalar.ty();
    let type_ident = format_ident!("{}", type_name(name));
    let dof_literal = Literal::usize_unsuffixed(dof);
    let rows_literal = Literal::usize_unsuffixed(rows);
    let names = &model.frames.names;
    let (joint_names, link_names) = (&names.joints, &names.links);
    let joints_doc = format!(
        " The joints, in `q` order ([`JOINT_NAMES`]): {}.",
        joint_names.iter().map(|name| format!("`{name}`")).collect::<Vec<_>>().join(", ")
    );
    let api = model.api;
    let methods = |of: Trait| {
        let in_trait = functions.iter().filter(move |f| f.generated.spec(f.api).in_trait == Some(of));
        in_trait.map(|f| {
            let name = format_ident!("{}", f.name());
            let args: Vec<_> = f.args().iter().map(|arg| format_ident!("{}", arg.name())).collect();
            let ret = return_type(f.output(), &ty);
            quote! {
                fn #name(#(#args: &[#ty; DOF]),*) -> #ret {
                    #name(#(#args),*)
                }
            }
        })
    };
    // The planar Jacobian's 3 rows are the trait's default task-space dimension.
    let (pose, kinematics_args) = match api {
        Api::Planar => (quote!(Pose2), quote!(DOF, #ty)),
        Api::Spatial => (quote!(Pose3), quote!(DOF, #ty, 6)),
    };
    let implementations: Vec<String> = needs
        .traits
        .iter()
        .map(|&of| {
            let methods = methods(of);
            format(match of {
                Trait::Kinematics => quote! {
                    impl Kinematics<#kinematics_args> for #type_ident {
                        type Pose = #pose<#ty>;

                        #(#methods)*
                    }
                },
                Trait::Dynamics => quote! {
                    impl Dynamics<DOF, #ty> for #type_ident {
                        #(#methods)*
                    }
                },
                Trait::Derivatives => quote! {
                    impl Derivatives<DOF, #ty> for #type_ident {
                        #(#methods)*
                    }
                },
            })
        })
        .collect();
    let trait_names: Vec<String> = needs.traits.iter().map(|of| format!("{of:?}")).collect();
    let mut runtime_names = trait_names.clone();
    runtime_names.sort();
    runtime_names.extend(needs.pose.then(|| pose.to_string()));
    let runtime_idents: Vec<_> = runtime_names.iter().map(|name| format_ident!("{name}")).collect();
    let runtime_use = match runtime_idents.as_slice() {
        [] => quote!(),
        [one] => quote!(use eomgen_runtime::#one;),
        many => quote!(use eomgen_runtime::{#(#many),*};),
    };
    let lanes_use = if needs.batch {
        quote!(
            use eomgen_runtime::lanes::{self, LengthMismatch};
        )
    } else {
        quote!()
    };
    let real = if uses_real {
        quote!(
            use eomgen_runtime::Real;
        )
    } else {
        quote!()
    };
    let struct_doc = match trait_names.as_slice() {
        [] => format!(" The `{name}` robot, as a type (this module implements none of the runtime's traits)."),
        names => {
            let links: Vec<String> = names.iter().map(|name| format!("[`{name}`]")).collect();
            let listed = match links.as_slice() {
                [one] => one.clone(),
                [init @ .., last] => format!("{} and {last}", init.join(", ")),
                [] => unreachable!("the list has a trait"),
            };
            let plural = if links.len() == 1 { "implementation" } else { "implementations" };
            format!(" The `{name}` robot as {listed} {plural}; every method calls this module's function.")
        }
    };
    let (stress_uses, sections_item) = root_sections(model);
    let stress_uses = if needs.sections { stress_uses } else { quote!() };
    let mut sections = vec![
        format(quote! {
            #lanes_use
            #runtime_use
            #stress_uses
            #real
        }),
        format(quote! {
            #[doc = #DOF_DOC]
            #[doc = ""]
            #[doc = #joints_doc]
            pub const DOF: usize = #dof_literal;
        }),
        format(quote! {
            /// Number of rows of the description, fixed rows included.
            pub const ROWS: usize = #rows_literal;
        }),
        format(quote! {
            /// The joints' names as the description gives them (or `joint` and the number of
            /// their variable), in `q` order: entry `i` is the joint of `q[i]`.
            pub const JOINT_NAMES: [&str; DOF] = [#(#joint_names),*];
            /// The links' names as the description gives them (or `link` and the row's number):
            /// entry `k` is the link after row `k + 1`, whose frame is entry `k` of `link_poses`.
            pub const LINK_NAMES: [&str; ROWS] = [#(#link_names),*];
        }),
    ];
    if needs.joint_matrix {
        sections.push(format(quote! {
            /// A matrix over the joints, row `i` and column `j` for joints `i` and `j`, as the
            /// derivative functions return them.
            pub type JointMatrix<T> = [[T; DOF]; DOF];
        }));
    }
    if needs.traits.contains(&Trait::Derivatives) {
        sections.push(format(quote! {
            /// The number of states of the linearisation, `x = [q; q̇]`: `2 DOF`.
            pub const STATES: usize = 2 * DOF;
            /// This robot's linearisation, as `eomgen_runtime::linearise::linearise` gives it from
            /// the module's unit struct: `A` of [`STATES`] × [`STATES`], `B` of [`STATES`] × [`DOF`].
            pub type Linear = eomgen_runtime::linearise::Linear<DOF, STATES, #ty>;
        }));
    }
    if needs.directions {
        let rows = (0..dof).map(|i| {
            let entries = (0..dof).map(|j| scalar.literal(if i == j { 1.0 } else { 0.0 }));
            quote!([#(#entries),*])
        });
        sections.push(format(quote! {
            /// The unit vectors of the joints' space: the directions the derivatives are taken along,
            /// one column in each pass of a loop.
            const DIRECTIONS: [[#ty; DOF]; DOF] = [#(#rows),*];
        }));
    }
    if needs.sections {
        sections.push(sections_item);
    }
    if needs.parameters {
        sections.push(parameter_items(model));
    }
    if needs.base_parameters {
        sections.push(base_parameter_items(model));
    }
    if needs.batch {
        let lanes = Literal::usize_unsuffixed(scalar.lanes());
        sections.push(format(quote! {
            /// States per step of the batch functions (`*_batch`): the lanes of
            /// [`Lanes`](lanes::Lanes), as many as a 256-bit vector register holds.
            pub const LANES: usize = #lanes;
        }));
        sections.push(format(quote! {
            /// [`LANES`] values side by side, what the batch functions compute in.
            type Lanes = lanes::Lanes<#ty, LANES>;
        }));
    }
    sections.extend(items);
    sections.push(format(quote! {
        #[doc = #struct_doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct #type_ident;
    }));
    sections.extend(implementations);
    let mut header =
        format!("// @generated by eomgen from {source}. Do not edit: change the description and regenerate.\n");
    let legend = naming_legend(dof);
    for line in summary.lines().chain([""]).chain(legend.lines()) {
        header.push_str(&format!("// {line}\n").replace("// \n", "//\n"));
    }
    header.push('\n');
    header + &sections.join("\n")
}

/// `SECTIONS`: each joint's link's root section, from the model, in `f64` whatever the scalar
/// (the stress code is `f64`); and the `use` it needs.
pub(super) fn root_sections(model: &Model) -> (TokenStream, String) {
    let number = |x: f64| Scalar::F64.literal(x);
    let vector = |v: [f64; 3]| {
        let v = v.map(number);
        quote!([#(#v),*])
    };
    let sections = model.frames.joints.iter().map(|joint| {
        let Some(root) = &joint.root else { return quote!(None) };
        let profile = match root.profile {
            Profile::Rectangle { width, height } => {
                let (width, height) = (number(width), number(height));
                quote!(Profile::Rectangle { width: #width, height: #height })
            }
            Profile::Tube { width, height, wall } => {
                let (width, height, wall) = (number(width), number(height), number(wall));
                quote!(Profile::Tube { width: #width, height: #height, wall: #wall })
            }
            Profile::Circle { radius } => {
                let radius = number(radius);
                quote!(Profile::Circle { radius: #radius })
            }
        };
        let origin = vector(root.origin);
        let axes = root.axes.map(vector);
        quote!(Some(RootSection { profile: #profile, origin: #origin, axes: [#(#axes),*] }))
    });
    let any = model.frames.joints.iter().any(|joint| joint.root.is_some());
    let uses = if any {
        quote!(
            use eomgen_runtime::stress::{Profile, RootSection};
        )
    } else {
        quote!()
    };
    let ty = if any { quote!(RootSection) } else { quote!(eomgen_runtime::stress::RootSection) };
    let item = format(quote! {
        /// The root section of each joint's link, where the joint's wrench (its row of
        /// `joint_wrenches`) enters the link: the link's cross-section and its centroid and axes
        /// in the joint's frame (the one `joint_wrenches` reports in), for [`RootSection::stress`](eomgen_runtime::stress::RootSection::stress)
        /// (Pa). `None` where the description gives the link by its mass properties rather
        /// than a `shape`.
        pub const SECTIONS: [Option<#ty>; DOF] = [#(#sections),*];
    });
    (uses, item)
}

/// The header's key to the names, in lines, with examples spelled the way this robot's are.
pub(super) fn naming_legend(dof: usize) -> String {
    let (sum, mixed) = if dof < 10 { ("c12", "c12m3p4") } else { ("c1p2", "c1p2m3p4") };
    format!(
        "Names: `s1`, `c1` are sin q1, cos q1; `{sum}` is cos(q1 + q2), `s2m3` sin(q2 − q3), `c2x1` cos(2 q1),\n\
         `{mixed}` cos(q1 + q2 − q3 + q4) (`m` minus, `p` plus); `t1`, `t2`, … are subexpressions used twice or more."
    )
}
