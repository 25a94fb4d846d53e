//! Emission: each [`Function`]'s graph becomes Rust tokens (proc-macro2 + quote), each item is
//! parsed by `syn` and printed by `prettyplease`. Deterministic: the same model gives the same
//! bytes (graphs are in creation order, maps are ordered). One file a concern: `literal` (the
//! scalar and its numbers), `expression` (a node as tokens, precedence and signs), `bindings`
//! (which nodes are named `let`s, and the blocks of a long body), `function` (an entry as a
//! function, its batch form, its lints), `module` (the functions with the items they need, under
//! the header); here the formatting through `syn` and `prettyplease` they share.
//!
//! # Names
//! A node becomes a named `let` when it is a joint's sine or cosine, a harmonic built from them,
//! a named intermediate of the function (`m11`, `d2`, `w3z`, …) or a subexpression used more
//! than once (`t1`, `t2`, …); everything else is written inline. A named negation `−x` whose `x`
//! has no name binds `x` under the negation's name (`let w3z = -(qd[2] + w2z);`, and `x` is
//! written `-w3z` where it is used), so the name survives at no cost; the negation of a name
//! stays inline (`-s12`).
//!
//! Harmonics, `s`/`c` for sine/cosine of an integer combination of the joint angles, name their
//! joints 1-based in joint order ([`Graph::harmonic_name`]):
//! - `s1`, `c1`: sin q1, cos q1; `c12`: cos(q1 + q2); `c123`: cos(q1 + q2 + q3), as textbooks
//!   write c₁₂₃ — the leading joints added once are run together;
//! - every later joint is marked `m` (minus) or `p` (plus): `s2m3` is sin(q2 − q3), `c123m4m5p6`
//!   is cos(q1 + q2 + q3 − q4 − q5 + q6), never "minus 56";
//! - a multiple other than 1 comes before its joint with an `x`: `c2x1` is cos(2 q1), `s1m2p2x3`
//!   is sin(q1 − q2 + 2 q3);
//! - with 10 joints or more, where `c12` is the cosine of joint 12, nothing is run together:
//!   `c1p2` is cos(q1 + q2), `s9p10m11` is sin(q9 + q10 − q11).
//!
//! # Expressions
//! Operands come in the graph's reading order ([`Graph::reading_order`]), so the same
//! subexpression is written the same way in every function (`c12 = c1 * c2 - s1 * s2`). Sums are
//! written with the association they are evaluated in (left to right); a negative constant or a
//! negated name in a product carries its sign out to where a sum subtracts (`x - 0.2 * t4`, not
//! `x + -0.2 * t4`), which IEEE arithmetic does exactly, while a sum inside a product keeps its
//! own signs (`s2 * (-0.3 * qd[0] - 0.1 * qd[1])`), where they are free. Literals are the shortest decimal that round-trips, digits grouped by three
//! (`0.000_145_259_4`) once a side has more than five.
//!
//! # What a user's module sees
//! The file is `include!`d into the user's module (`eomgen_runtime::include_robot!`), where inner
//! attributes and `//!` docs are rejected; so the argument units, common to every function, are
//! said once on [`DOF`](#) — the constant every signature's array length links to — and each
//! function's doc points there. For the same reason lints are allowed per item, and only where
//! they would fire under `clippy::pedantic`: `similar_names` where two names differ by one
//! character (`c3m4` and `c23m4`, `t11` and `t101`), `too_many_lines` on functions longer than
//! clippy's 100 lines, `trivially_copy_pass_by_ref` where the argument arrays are 8 bytes or
//! less (one `f64`, two `f32`); each says why.

use proc_macro2::TokenStream;

pub mod equations;
pub mod report;

mod bindings;
mod expression;
mod function;
mod literal;
mod module;

pub(crate) use bindings::bindings;
pub(crate) use expression::Binding;
pub use literal::Scalar;
pub use module::module;

/// The doc of `DOF`: the units of every function's arguments, said once.
pub(super) const DOF_DOC: &str = " Number of joint variables, the length of every per-joint argument: joint positions `q` in rad \
(revolute) or m (prismatic), velocities `qd` per s, accelerations `qdd` per s², and torques `tau` in N·m (forces in N \
for prismatic joints). Each function says the units of what it returns.";

pub(super) fn parse<T: syn::parse::Parse>(tokens: TokenStream) -> T {
    syn::parse2(tokens.clone()).unwrap_or_else(|e| panic!("emitted tokens do not parse: {e}: {tokens}"))
}

/// One item, formatted.
pub(super) fn unparse(item: impl Into<syn::Item>) -> String {
    prettyplease::unparse(&syn::File { shebang: None, attrs: Vec::new(), items: vec![item.into()] })
}

/// Items, formatted together (no blank lines between them).
pub(super) fn format(tokens: TokenStream) -> String {
    prettyplease::unparse(&parse::<syn::File>(tokens))
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;

    use super::function::has_similar_names;
    use super::literal::grouped;
    use super::*;
    use crate::catalogue::selection::Selection;

    /// The emitted module of a bundled robot.
    fn bundled(name: &str) -> String {
        bundled_with(name, Selection::ALL)
    }

    /// The emitted module of a bundled robot with the functions of `selection`.
    fn bundled_with(name: &str, selection: Selection) -> String {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots").join(format!("{name}.toml"));
        let chain = crate::load(&path).unwrap_or_else(|e| panic!("{e}"));
        crate::generate(&chain, &path, Scalar::F64, selection)
    }

    #[test]
    fn a_module_of_some_functions_has_only_what_they_need() {
        let everything = bundled("puma560");
        let core = bundled_with("puma560", crate::selection(&["core"]).unwrap());
        for item in ["pub fn regressor(", "pub fn inverse_dynamics_derivatives(", "pub fn joint_wrenches("] {
            assert!(everything.contains(item) && !core.contains(item), "{item}");
        }
        for item in [
            "pub const PARAMETERS",
            "pub const BASE_PARAMETERS",
            "type JointMatrix",
            "pub const SECTIONS",
            "pub type Linear",
        ] {
            assert!(everything.contains(item) && !core.contains(item), "{item}");
        }
        for item in ["impl Kinematics<", "impl Dynamics<", "pub const LANES", "pub fn mass_matrix_batch("] {
            assert!(core.contains(item), "{item}");
        }
        assert!(!core.contains("impl Derivatives<") && !core.contains("Derivatives,"));
        // A doc comment's link to a function left out names it without a link.
        assert!(everything.contains("[`regressor`]") && !core.contains("[`regressor`]"));
        assert!(core.len() * 3 < everything.len(), "core {} bytes of {}", core.len(), everything.len());

        let some = bundled_with("puma560", crate::selection(&["gravity", "regressor"]).unwrap());
        assert!(some.contains("pub const PARAMETERS") && !some.contains("pub const BASE_PARAMETERS"));
        for item in ["impl Kinematics<", "impl Dynamics<", "pub const LANES", "use eomgen_runtime::lanes", "Pose3"] {
            assert!(!some.contains(item), "{item}");
        }
        assert!(some.contains("implements none of the runtime's traits"));
        // The functions kept are the very ones the whole module has.
        let gravity =
            |module: &str| module[module.find("pub fn gravity(").unwrap()..].split("\n}\n").next().unwrap().to_owned();
        assert_eq!(gravity(&some), gravity(&everything));
    }

    /// Every module names its joints and links: the description's names (the UR5's, imported
    /// from its URDF) or the defaults (`joint2` for `q2`, `link1` after row 1, whatever the
    /// functions chosen), and the doc of `DOF` lists the joints.
    #[test]
    fn every_module_names_its_joints_and_links() {
        let ur5 = bundled_with("ur5", crate::selection(&["gravity"]).unwrap());
        assert!(ur5.contains(
            "pub const JOINT_NAMES: [&str; DOF] = [\n    \"shoulder_pan_joint\",\n    \"shoulder_lift_joint\","
        ));
        assert!(
            ur5.contains("pub const LINK_NAMES: [&str; ROWS] = [\n    \"shoulder_link\",\n    \"upper_arm_link\",")
        );
        assert!(
            ur5.contains(
                "/// The joints, in `q` order ([`JOINT_NAMES`]): `shoulder_pan_joint`, `shoulder_lift_joint`,"
            )
        );
        let gantry = bundled("gantry_prr");
        assert!(
            gantry.contains("pub const JOINT_NAMES: [&str; DOF] = [\"joint1\", \"joint2\", \"joint3\"];"),
            "{gantry}"
        );
        assert!(gantry.contains("pub const LINK_NAMES: [&str; ROWS] = [\"link1\", \"link2\", \"link3\", \"link4\"];"));
    }

    #[test]
    fn an_unknown_function_is_an_error_with_the_nearest_name() {
        let error = crate::selection(&["core", "mas_matrix"]).unwrap_err();
        let text = error.to_string();
        assert!(text.contains("no function or group named `mas_matrix`"), "{text}");
        assert!(text.contains("did you mean `mass_matrix`?"), "{text}");
        let error = crate::selection(&["derivative"]).unwrap_err().to_string();
        assert!(error.contains("did you mean `derivatives`?"), "{error}");
        let error = crate::selection(&["", " "]).unwrap_err();
        assert!(matches!(error, crate::Error::NoFunctions), "{error}");
        assert_eq!(crate::selection(&["all"]).unwrap(), Selection::ALL);
    }

    #[test]
    fn literals_group_digits_by_three_and_keep_their_value() {
        let cases = [
            ("0.13", "0.13"),
            ("9.81", "9.81"),
            ("0.00029051880000000003", "0.000_290_518_800_000_000_03"),
            ("123456.5", "123_456.5"),
            ("1234.567891", "1_234.567_891"),
            ("0.0004862971066666667", "0.000_486_297_106_666_666_7"),
        ];
        for (plain, expected) in cases {
            let got = grouped(plain);
            assert_eq!(got, expected);
            assert_eq!(got.replace('_', "").parse::<f64>(), plain.parse::<f64>());
        }
    }

    #[test]
    fn similar_names_are_the_pairs_clippy_flags() {
        // Measured with clippy 1.95 `similar_names`.
        let flagged = [("c23", "cm23"), ("t11", "t101"), ("h12", "h1x2"), ("c3m4", "c3n4"), ("c5m6", "c45m6")];
        let let_by =
            [("w2z", "dw2z"), ("cm2", "cm23"), ("tau", "tau1"), ("m2x", "mbx"), ("m11", "m12"), ("c12", "s12")];
        for (a, b) in flagged {
            assert!(has_similar_names(&[a, b]), "{a} {b}");
        }
        for (a, b) in let_by {
            assert!(!has_similar_names(&[a, b]), "{a} {b}");
        }
    }

    #[test]
    fn a_named_negation_keeps_its_name() {
        // The Panda's joint frame 4 is turned by alpha = π/2 from frame 3, so its origin's
        // acceleration has a4z = −(a3y + …): the sum is bound under the negation's name.
        let code = bundled("panda");
        assert!(code.contains("let a4z = -(a3y + 0.0825 * u3_21 + 0.316 * u3_23);"), "a4z lost its name");
        // Row 3 of chain_6r flips z (alpha = π), which joint frame 4's placement carries: its ω
        // subtracts, it does not add a negative.
        let code = bundled("chain_6r");
        for line in ["let w3z = qd[2] + w2z;", "let w4z = qd[3] - w3z;"] {
            assert!(code.contains(line), "missing `{line}`");
        }
        assert!(!code.contains("+ -"), "a subtraction written as adding a negative");
    }

    #[test]
    fn a_subexpression_reads_the_same_in_every_function() {
        let code = bundled("paper_2dof");
        // The batch forms' lanes functions write it too.
        let c12: BTreeSet<&str> = code
            .lines()
            .filter(|line| line.trim_start().starts_with("let c12 = "))
            .filter_map(|line| line.split_once(" = ").map(|(_, value)| value))
            .collect();
        assert_eq!(c12.into_iter().collect::<Vec<_>>(), ["c1 * c2 - s1 * s2;"]);
    }
}
