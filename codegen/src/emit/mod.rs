//! Emission: each [`Function`]'s graph becomes Rust tokens (proc-macro2 + quote), each item is
//! parsed by `syn` and printed by `prettyplease`. Deterministic: the same model gives the same
//! bytes (graphs are in creation order, maps are ordered).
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

use std::cmp::Ordering;
use std::collections::{BTreeMap, BTreeSet};

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use eomgen_runtime::chain::Api;
use eomgen_runtime::stress::Profile;

use crate::algebra::graph::{Arg, Graph, Id, Node};
use crate::catalogue::model::Model;
use crate::catalogue::selection::Selection;
use crate::catalogue::{Dim, Function, Generated, Output, Trait};
use crate::model::parameters;

pub mod equations;
pub mod report;

/// The floating-point type the generated code computes in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Scalar {
    /// `f64`, the default.
    #[default]
    F64,
    /// `f32`.
    F32,
}

impl Scalar {
    /// The size of one value.
    fn bytes(self) -> usize {
        match self {
            Scalar::F64 => 8,
            Scalar::F32 => 4,
        }
    }

    /// The lanes of the batch functions: a 256-bit register's worth.
    fn lanes(self) -> usize {
        32 / self.bytes()
    }

    fn ty(self) -> TokenStream {
        match self {
            Scalar::F64 => quote!(f64),
            Scalar::F32 => quote!(f32),
        }
    }

    fn literal(self, value: f64) -> TokenStream {
        let consts = match self {
            Scalar::F64 => quote!(core::f64::consts),
            Scalar::F32 => quote!(core::f32::consts),
        };
        // Constants a reader (and clippy's `approx_constant`) knows by name.
        use std::f64::consts as c;
        let named = [
            (c::PI, "PI"),
            (c::TAU, "TAU"),
            (c::FRAC_PI_2, "FRAC_PI_2"),
            (c::FRAC_PI_3, "FRAC_PI_3"),
            (c::FRAC_PI_4, "FRAC_PI_4"),
            (c::FRAC_PI_6, "FRAC_PI_6"),
            (c::FRAC_PI_8, "FRAC_PI_8"),
            (c::FRAC_1_PI, "FRAC_1_PI"),
            (c::FRAC_2_PI, "FRAC_2_PI"),
            (c::SQRT_2, "SQRT_2"),
            (c::FRAC_1_SQRT_2, "FRAC_1_SQRT_2"),
            (c::E, "E"),
            (c::LN_2, "LN_2"),
            (c::LN_10, "LN_10"),
            (c::LOG2_E, "LOG2_E"),
            (c::LOG10_E, "LOG10_E"),
        ];
        if let Some((_, name)) = named.iter().find(|(v, _)| *v == value) {
            let name = format_ident!("{}", name);
            return quote!(#consts::#name);
        }
        let literal = match self {
            Scalar::F64 => Literal::f64_unsuffixed(value),
            Scalar::F32 => Literal::f32_unsuffixed(value as f32),
        };
        let literal = syn::LitFloat::new(&grouped(&literal.to_string()), proc_macro2::Span::call_site());
        quote!(#literal)
    }
}

/// A decimal literal with its digits in groups of three from the point (`0.000_290_518_8`,
/// `12_345.678_9`) once either side has more than five, as clippy's `unreadable_literal` asks:
/// the magnitude reads at a glance and the digits, hence the value, are unchanged.
fn grouped(literal: &str) -> String {
    let (integer, fraction) = literal.split_once('.').unwrap_or((literal, ""));
    if integer.len() <= 5 && fraction.len() <= 5 {
        return literal.to_string();
    }
    let join = |groups: Vec<&[u8]>| groups.into_iter().map(String::from_utf8_lossy).collect::<Vec<_>>().join("_");
    let integer = join(integer.as_bytes().rchunks(3).rev().collect());
    if fraction.is_empty() { integer } else { format!("{integer}.{}", join(fraction.as_bytes().chunks(3).collect())) }
}

/// Operator precedence of a rendered expression, to place parentheses.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Precedence {
    Sum,
    Product,
    Unary,
    Atom,
}

/// A node rendered up to its sign: its value is `tokens`, or `-tokens` when `negative`. Signs
/// travel outwards (through products, quotients and negations) to where a sum subtracts or a
/// value starts with `-`; IEEE negation is exact, so this moves no rounding.
struct Signed {
    negative: bool,
    tokens: TokenStream,
    precedence: Precedence,
}

impl Signed {
    fn flip(self) -> Signed {
        Signed { negative: !self.negative, ..self }
    }

    /// The value as an expression: `-a * b`, `-(a + b)`.
    fn written(self) -> TokenStream {
        let tokens = self.tokens;
        match (self.negative, self.precedence) {
            (false, _) => tokens,
            (true, Precedence::Sum) => quote!(-(#tokens)),
            (true, _) => quote!(-#tokens),
        }
    }

    /// The magnitude as an operand that needs at least `at_least`, parenthesised if lower.
    fn operand(&self, at_least: Precedence) -> TokenStream {
        let tokens = &self.tokens;
        if self.precedence < at_least { quote!((#tokens)) } else { tokens.clone() }
    }
}

/// The `let` a node is bound to: `name` holds the node's value, or its negation when `negated`
/// (a named `−x` whose `x` has no name of its own binds `x` under that name).
pub(crate) struct Binding {
    pub(crate) name: String,
    pub(crate) negated: bool,
}

struct Renderer<'f> {
    graph: &'f Graph,
    scalar: Scalar,
    /// Rendering for [`Lanes`](eomgen_runtime::lanes::Lanes): literals splatted, `let`s typed
    /// `Lanes`.
    lanes: bool,
    /// Nodes bound to a `let`.
    bound: &'f BTreeMap<Id, Binding>,
    /// The node whose `let` is being written: rendered by its definition, not its name.
    defining: Option<Id>,
    /// Whether the standard parameters are bound to named locals (`mx2`) rather than read as
    /// `parameters[7]`.
    named_parameters: bool,
}

impl Renderer<'_> {
    /// `id` as an expression.
    fn value(&self, id: Id) -> TokenStream {
        match self.graph.node(id) {
            Node::Add(ops) if !self.is_bound(id) => self.sum(ops, true).0.written(),
            _ => self.signed(id).written(),
        }
    }

    fn is_bound(&self, id: Id) -> bool {
        self.defining != Some(id) && self.bound.contains_key(&id)
    }

    fn signed(&self, id: Id) -> Signed {
        let atom = |negative, tokens| Signed { negative, tokens, precedence: Precedence::Atom };
        if let Some(binding) = self.bound.get(&id).filter(|_| self.defining != Some(id)) {
            let name = format_ident!("{}", binding.name);
            return atom(binding.negated, quote!(#name));
        }
        match self.graph.node(id) {
            Node::Const(bits) => {
                let value = f64::from_bits(*bits);
                let literal = self.scalar.literal(value.abs());
                atom(value < 0.0, if self.lanes { quote!(Lanes::splat(#literal)) } else { literal })
            }
            Node::Input(Arg::Parameters, i) if self.named_parameters => {
                let name = format_ident!("{}", parameter_local(*i));
                atom(false, quote!(#name))
            }
            Node::Input(arg, i) => {
                let arg = format_ident!("{}", arg.name());
                let i = Literal::usize_unsuffixed(*i);
                atom(false, quote!(#arg[#i]))
            }
            Node::Cos(_) | Node::Sin(_) => {
                let name = format_ident!("{}", joint_trig_name(self.graph.node(id)).unwrap_or_default());
                atom(false, quote!(#name))
            }
            Node::Add(ops) => self.sum(ops, false).0,
            Node::Mul(ops) => {
                let mut negative = false;
                let mut tokens = TokenStream::new();
                for (k, &f) in ops.iter().enumerate() {
                    let factor = self.factor(f);
                    negative ^= factor.negative;
                    if k > 0 {
                        tokens.extend(quote!(*));
                    }
                    tokens.extend(factor.operand(Precedence::Product));
                }
                Signed { negative, tokens, precedence: Precedence::Product }
            }
            Node::Neg(a) => self.signed(*a).flip(),
            Node::Div(a, b) => {
                let (a, b) = (self.factor(*a), self.factor(*b));
                let (numerator, denominator) = (a.operand(Precedence::Product), b.operand(Precedence::Unary));
                let tokens = quote!(#numerator / #denominator);
                Signed { negative: a.negative != b.negative, tokens, precedence: Precedence::Product }
            }
            Node::Sign(a) => {
                let a = self.value(*a);
                atom(false, quote!(Real::signum0(#a)))
            }
            Node::Atan2(y, x) => {
                let (y, x) = (self.value(*y), self.value(*x));
                atom(false, quote!(Real::atan2(#y, #x)))
            }
        }
    }

    /// `id` as a factor of a product or quotient: a sum keeps its own signs
    /// (`s2 * (-0.3 * qd[0] - 0.1 * qd[1])`), where they cost nothing, rather than passing a
    /// minus out that would cost a negation where the product is a value of its own.
    fn factor(&self, id: Id) -> Signed {
        match self.graph.node(id) {
            Node::Add(ops) if !self.is_bound(id) => self.sum(ops, true).0,
            _ => self.signed(id),
        }
    }

    /// `a + b − c + 0.5`, evaluated left to right: the graph's terms in its order, constants
    /// last, the first added term moved to the front, and a sum among the terms written out in
    /// place (`a + (b − c)` as `a + b − c`) — the association sums have always been emitted with,
    /// so values do not move by a rounding. The first two terms commute exactly, so they are
    /// put in reading order, an added one first. A sum of subtracted terms only is written
    /// `-a - b` when `leading_minus`, else as the negative of `a + b`; the flag says whether the
    /// tokens start with a minus.
    fn sum(&self, ops: &[Id], leading_minus: bool) -> (Signed, bool) {
        let (constants, variables): (Vec<Id>, Vec<Id>) =
            ops.iter().partition(|&&id| self.graph.as_constant(id).is_some());
        let mut order: Vec<Id> = variables.into_iter().chain(constants).collect();
        let subtracted = |id: Id| match self.graph.node(id) {
            Node::Neg(_) => !self.is_bound(id),
            Node::Const(bits) => f64::from_bits(*bits) < 0.0,
            _ => false,
        };
        if let Some(at) = order.iter().position(|&t| !subtracted(t)) {
            let first = order.remove(at);
            order.insert(0, first);
        }
        let spliced = |id: Id| matches!(self.graph.node(id), Node::Add(_)) && !self.is_bound(id);
        let mut terms: Vec<(Id, Signed)> = order.iter().map(|&t| (t, self.signed(t))).collect();
        let movable = |id: Id| !spliced(id) && self.graph.as_constant(id).is_none();
        if let [(a, first), (b, second), ..] = &terms[..]
            && movable(*a)
            && movable(*b)
            && (first.negative, self.graph.reading_order(*a, *b)) > (second.negative, Ordering::Equal)
        {
            terms.swap(0, 1);
        }
        let mut negative = false;
        if !leading_minus && terms.iter().all(|(t, term)| term.negative && !spliced(*t)) {
            negative = true;
            terms = terms.into_iter().map(|(t, term)| (t, term.flip())).collect();
        }
        let mut tokens = TokenStream::new();
        let mut starts_with_minus = false;
        for (k, (t, term)) in terms.iter().enumerate() {
            let (minus, written) = match (spliced(*t), self.graph.node(*t)) {
                (true, Node::Add(inner)) => {
                    let (inner, minus) = self.sum(inner, true);
                    (minus, inner.tokens)
                }
                _ => (term.negative, term.operand(Precedence::Product)),
            };
            match (k, minus) {
                (0, _) => starts_with_minus = minus,
                (_, false) => tokens.extend(quote!(+)),
                (_, true) => {}
            }
            // A spliced sum that starts with a minus brings its own.
            if minus && !matches!(self.graph.node(*t), Node::Add(_) if spliced(*t)) {
                tokens.extend(quote!(-));
            }
            tokens.extend(written);
        }
        (Signed { negative, tokens, precedence: Precedence::Sum }, starts_with_minus)
    }
}

/// `c3` for `cos q[2]`, `s3` for `sin q[2]`.
fn joint_trig_name(node: &Node) -> Option<String> {
    match node {
        Node::Cos(j) => Some(format!("c{}", j + 1)),
        Node::Sin(j) => Some(format!("s{}", j + 1)),
        _ => None,
    }
}

/// Which nodes get a `let`, and their names: the joints' sines and cosines, harmonics, the
/// function's named intermediates, and nodes used more than once (`t1`, `t2`, …). A named `−x`
/// whose `x` has no name binds `x` under the negation's name (`let w3z = -(qd[2] + w2z);`, and
/// `x` is written `-w3z`), so the name survives and nothing extra is computed.
pub(crate) fn bindings(f: &Function, reachable: &[Id]) -> BTreeMap<Id, Binding> {
    let graph = &f.graph;
    let own_name = |id: Id| graph.harmonic_name(id).or_else(|| graph.name_of(id).map(str::to_owned));
    let mut uses: BTreeMap<Id, usize> = BTreeMap::new();
    for &id in reachable {
        for operand in graph.operands(id) {
            *uses.entry(operand).or_default() += 1;
        }
    }
    for &id in &f.outputs {
        *uses.entry(id).or_default() += 1;
    }
    let negation_names: BTreeMap<Id, String> = reachable
        .iter()
        .filter_map(|&id| match graph.node(id) {
            Node::Neg(x) if !matches!(graph.node(*x), Node::Input(..)) && own_name(*x).is_none() => {
                own_name(id).map(|name| (*x, name))
            }
            _ => None,
        })
        .collect();
    let mut bound = BTreeMap::new();
    let mut temporaries = 0;
    for &id in reachable {
        let binding = match graph.node(id) {
            Node::Cos(_) | Node::Sin(_) => joint_trig_name(graph.node(id)).map(|name| (name, false)),
            Node::Const(_) | Node::Input(..) => None,
            _ if negation_names.contains_key(&id) => Some((negation_names[&id].clone(), true)),
            Node::Neg(x) if negation_names.contains_key(x) => None,
            // Negating a name is free inline (`-s12`, `-t1`, `-qd[0]`), and as readable as a new one.
            Node::Neg(a) if bound.contains_key(a) || matches!(graph.node(*a), Node::Input(..)) => None,
            _ => own_name(id).map(|name| (name, false)).or_else(|| {
                (uses.get(&id).copied().unwrap_or(0) >= 2).then(|| {
                    temporaries += 1;
                    (format!("t{temporaries}"), false)
                })
            }),
        };
        if let Some((name, negated)) = binding {
            bound.insert(id, Binding { name, negated });
        }
    }
    bound
}

/// The `let` statements of a function, in evaluation order.
fn statements(renderer: &Renderer, reachable: &[Id], outputs: &[Id]) -> Vec<TokenStream> {
    let graph = renderer.graph;
    let ty = if renderer.lanes { quote!(Lanes) } else { renderer.scalar.ty() };
    let mut statements: Vec<TokenStream> = joint_sines_and_cosines(graph, reachable).into_iter().collect();
    let mut lets: Vec<(Id, TokenStream)> = Vec::new();
    for &id in reachable {
        let Some(binding) = renderer.bound.get(&id) else { continue };
        if !matches!(graph.node(id), Node::Cos(_) | Node::Sin(_)) {
            let name = format_ident!("{}", binding.name);
            let definition = Renderer { defining: Some(id), ..*renderer };
            let value = if binding.negated { definition.signed(id).flip().written() } else { definition.value(id) };
            lets.push((id, quote!(let #name: #ty = #value;)));
        }
    }
    if lets.len() <= SCOPED_LETS {
        statements.extend(lets.into_iter().map(|(_, statement)| statement));
    } else {
        statements.extend(in_blocks(renderer, lets, outputs));
    }
    statements
}

/// The most `let`s a function body has one after the other; a longer body goes in blocks of
/// [`LETS_PER_BLOCK`] ([`in_blocks`]). Each `let` opens a debug-info scope inside the one
/// before, and LLVM builds them by recursion: a debug build of a function of 14 000 `let`s (the
/// Panda's `forward_dynamics_derivatives`) overflowed rustc's stack.
const SCOPED_LETS: usize = 2048;
const LETS_PER_BLOCK: usize = 1024;

/// `lets` (each node and its statement, in order) in blocks of [`LETS_PER_BLOCK`]: every block
/// but the last is `let (a, b, …) = { …; (a, b, …) };`, handing on the values that later
/// statements or the `outputs` read, so that scopes nest no deeper than the blocks and one
/// block's `let`s.
fn in_blocks(renderer: &Renderer, lets: Vec<(Id, TokenStream)>, outputs: &[Id]) -> Vec<TokenStream> {
    let graph = renderer.graph;
    // The named values an expression reads: the bound nodes it reaches through the inline ones
    // (a joint's sine and cosine are defined before every block).
    let reads = |id: Id| {
        let (mut read, mut stack) = (Vec::new(), graph.operands(id));
        while let Some(operand) = stack.pop() {
            if matches!(graph.node(operand), Node::Cos(_) | Node::Sin(_)) {
                continue;
            }
            if renderer.bound.contains_key(&operand) {
                read.push(operand);
            } else {
                stack.extend(graph.operands(operand));
            }
        }
        read
    };
    // Where each value is read last: a statement's position, or past them all for the outputs.
    let mut last_read: BTreeMap<Id, usize> = BTreeMap::new();
    for (position, &(id, _)) in lets.iter().enumerate() {
        for read in reads(id) {
            last_read.insert(read, position);
        }
    }
    for &output in outputs {
        let read = if renderer.bound.contains_key(&output) { vec![output] } else { reads(output) };
        for id in read {
            last_read.insert(id, usize::MAX);
        }
    }
    let count = lets.len();
    let mut statements = Vec::new();
    for (block, chunk) in lets.chunks(LETS_PER_BLOCK).enumerate() {
        let end = (block + 1) * LETS_PER_BLOCK;
        let body = chunk.iter().map(|(_, statement)| statement);
        if end >= count {
            statements.extend(body.cloned());
            continue;
        }
        let handed: Vec<_> = chunk
            .iter()
            .filter(|(id, _)| last_read.get(id).is_some_and(|&last| last >= end))
            .map(|(id, _)| format_ident!("{}", renderer.bound[id].name))
            .collect();
        statements.push(match handed.as_slice() {
            [one] => quote!(let #one = { #(#body)* #one };),
            _ => quote!(let (#(#handed),*) = { #(#body)* (#(#handed),*) };),
        });
    }
    statements
}

/// The sines and cosines of the joint angles the function needs, first: one `sin_cos` for a
/// single joint, else one `sin_cos_array` for all of them (computed side by side), with `_`
/// where only one of the pair is used.
fn joint_sines_and_cosines(graph: &Graph, reachable: &[Id]) -> Option<TokenStream> {
    let has = |want: Node| reachable.iter().any(|&r| *graph.node(r) == want);
    let joints: Vec<usize> = reachable
        .iter()
        .filter_map(|&id| match graph.node(id) {
            Node::Cos(j) | Node::Sin(j) => Some(*j),
            _ => None,
        })
        .collect::<BTreeSet<usize>>()
        .into_iter()
        .collect();
    let name = |node: Node| {
        let used = has(node.clone());
        let name = joint_trig_name(&node).unwrap_or_default();
        if used { format_ident!("{}", name) } else { format_ident!("_") }
    };
    let sines: Vec<_> = joints.iter().map(|&j| name(Node::Sin(j))).collect();
    let cosines: Vec<_> = joints.iter().map(|&j| name(Node::Cos(j))).collect();
    let angles: Vec<_> = joints.iter().map(|&j| Literal::usize_unsuffixed(j)).collect();
    match joints.len() {
        0 => None,
        1 => {
            let (s, c, i) = (&sines[0], &cosines[0], &angles[0]);
            let (has_sin, has_cos) = (has(Node::Sin(joints[0])), has(Node::Cos(joints[0])));
            Some(match (has_sin, has_cos) {
                (true, true) => quote!(let (#s, #c) = Real::sin_cos(q[#i]);),
                (true, false) => quote!(let #s = Real::sin(q[#i]);),
                _ => quote!(let #c = Real::cos(q[#i]);),
            })
        }
        _ => Some(quote!(let ([#(#sines),*], [#(#cosines),*]) = Real::sin_cos_array([#(q[#angles]),*]);)),
    }
}

/// The arguments a function's outputs actually read.
fn used_args(graph: &Graph, reachable: &[Id]) -> BTreeSet<Arg> {
    reachable
        .iter()
        .filter_map(|&id| match graph.node(id) {
            Node::Input(arg, _) => Some(*arg),
            Node::Cos(_) | Node::Sin(_) => Some(Arg::Q),
            _ => None,
        })
        .collect()
}

/// The doc of `DOF`: the units of every function's arguments, said once.
const DOF_DOC: &str = " Number of joint variables, the length of every per-joint argument: joint positions `q` in rad \
(revolute) or m (prismatic), velocities `qd` per s, accelerations `qdd` per s², and torques `tau` in N·m (forces in N \
for prismatic joints). Each function says the units of what it returns.";

/// The line of each function's doc that points at [`DOF_DOC`]; the second for a function that
/// also takes the tool wrench, which its own doc describes.
/// The local a function binds standard parameter `i` to: `mx2` for joint 2's `MX`.
fn parameter_local(i: usize) -> String {
    parameters::name(i).to_lowercase()
}

/// The doc line on a function's arguments: which are per joint (`None` without arguments).
fn arguments_doc(args: &[Arg]) -> Option<String> {
    let others: Vec<String> =
        args.iter().filter(|arg| !arg.per_joint()).map(|arg| format!("`{}`", arg.name())).collect();
    let but = if others.is_empty() { String::new() } else { format!(" but {}", others.join(" and ")) };
    (!args.is_empty()).then(|| format!(" Arguments{but} are per joint, in the units given at [`DOF`]."))
}

/// The longest function clippy's `too_many_lines` lets by, in lines.
const CLIPPY_MAX_LINES: usize = 100;

/// The function's item, formatted; `true` when it uses [`Real`](eomgen_runtime::Real). With
/// `lanes`, the same formula on [`Lanes`](eomgen_runtime::lanes::Lanes) of states, private,
/// named `<name>_lanes`, for the batch form ([`batch`]).
fn function(f: &Function, scalar: Scalar, dof: usize, rows: usize, lanes: bool) -> (String, bool) {
    let reachable = f.graph.reachable(&f.outputs);
    let bound = bindings(f, &reachable);
    // The parameters a function reads are named locals (`mx2`), unless a name is taken.
    let read: BTreeSet<usize> = reachable
        .iter()
        .filter_map(|&id| match f.graph.node(id) {
            Node::Input(Arg::Parameters, i) => Some(*i),
            _ => None,
        })
        .collect();
    let named_parameters =
        !read.is_empty() && read.iter().all(|&i| bound.values().all(|b| b.name != parameter_local(i)));
    let renderer = Renderer { graph: &f.graph, scalar, lanes, bound: &bound, defining: None, named_parameters };
    let mut statements = statements(&renderer, &reachable, &f.outputs);
    if named_parameters {
        let count = Arg::Parameters.len(dof);
        let pattern = (0..count).map(|i| {
            if read.contains(&i) {
                let name = format_ident!("{}", parameter_local(i));
                quote!(#name)
            } else {
                quote!(_)
            }
        });
        statements.insert(0, quote!(let [#(#pattern),*] = *parameters;));
    }
    let ty = if lanes { quote!(Lanes) } else { scalar.ty() };
    let used = used_args(&f.graph, &reachable);
    let params = f.args().iter().map(|&arg| {
        let name = if used.contains(&arg) { format_ident!("{}", arg.name()) } else { format_ident!("_{}", arg.name()) };
        match arg {
            Arg::ToolWrench => quote!(#name: &[#ty; 6]),
            Arg::Parameters => quote!(#name: &[#ty; PARAMETERS]),
            Arg::Q | Arg::Qd | Arg::Qdd | Arg::Tau => quote!(#name: &[#ty; DOF]),
        }
    });
    let outputs: Vec<TokenStream> = f.outputs.iter().map(|&id| renderer.value(id)).collect();
    let pose = |xs: &[TokenStream]| {
        let (x, y, phi) = (&xs[0], &xs[1], &xs[2]);
        quote!(Pose2 { x: #x, y: #y, phi: #phi })
    };
    let ret = return_type(f.output(), &ty);
    let value = match f.output() {
        Output::Scalar => outputs[0].clone(),
        Output::Vector(_) => quote!([#(#outputs),*]),
        Output::Matrix(r, _) => matrix(&outputs, r.rows(dof, rows)),
        Output::Matrices(count, r, _) => {
            let matrices = outputs.chunks(outputs.len() / count).map(|entries| matrix(entries, r.rows(dof, rows)));
            quote!((#(#matrices),*))
        }
        Output::Pose2 => pose(&outputs),
        Output::Poses2(_) => {
            let poses = outputs.chunks(3).map(pose);
            quote!([#(#poses),*])
        }
        Output::Pose3 => pose_3(&outputs),
        Output::Poses3(_) => {
            let poses = outputs.chunks(12).map(pose_3);
            quote!([#(#poses),*])
        }
    };
    let name = if lanes { format_ident!("{}_lanes", f.name()) } else { format_ident!("{}", f.name()) };
    let lanes_doc = [format!("[`{}`] on [`LANES`] states at once, lane by lane.", f.name())];
    let docs = if lanes { &lanes_doc[..] } else { &f.doc[..] }.iter().map(|line| {
        let line = format!(" {line}");
        quote!(#[doc = #line])
    });
    let uses_trig = reachable
        .iter()
        .any(|&id| matches!(f.graph.node(id), Node::Cos(_) | Node::Sin(_) | Node::Sign(_) | Node::Atan2(..)));
    let locals: Vec<String> =
        if named_parameters { read.iter().map(|&i| parameter_local(i)).collect() } else { Vec::new() };
    let mut names: Vec<&str> = bound.values().map(|b| b.name.as_str()).collect();
    names.extend(locals.iter().map(String::as_str));
    names.extend(f.args().iter().map(|arg| arg.name()));
    let similar = has_similar_names(&names).then(|| {
        quote!(#[allow(clippy::similar_names, reason = "names index joints and entries: `c3m4` and `c23m4`, `t11` and `t101`")])
    });
    // Clippy would pass an array of at most 8 bytes by value; robots keep one signature for all.
    let by_value = (dof * scalar.bytes() <= 8 && !lanes).then(|| {
        quote!(#[allow(clippy::trivially_copy_pass_by_ref, reason = "every robot takes `&[T; DOF]`, as `Dynamics` does")])
    });
    let visibility = if lanes { quote!() } else { quote!(pub) };
    let arguments_doc = arguments_doc(f.args()).map(|line| quote!(#[doc = ""] #[doc = #line]));
    let tokens = quote! {
        #(#docs)*
        #arguments_doc
        #[must_use]
        #similar
        #by_value
        #visibility fn #name(#(#params),*) -> #ret {
            #(#statements)*
            #value
        }
    };
    let mut item: syn::ItemFn = parse(tokens);
    let mut text = unparse(item.clone());
    let lines = text.lines().filter(|line| !line.starts_with("///") && !line.starts_with("#[")).count();
    if lines > CLIPPY_MAX_LINES {
        item.attrs.push(syn::parse_quote!(#[allow(clippy::too_many_lines, reason = "the formula, unrolled")]));
        text = unparse(item);
    }
    (text, uses_trig)
}

/// The batch form of `f`, `<name>_batch`: slices of states in, the lengths checked, `f`'s lanes
/// form ([`function`] with `lanes`) on [`LANES`] states at a time, the results written into the
/// slice `output`.
fn batch(f: &Function, scalar: Scalar, output: &str) -> String {
    let ty = scalar.ty();
    let name = f.name();
    let (batch_name, lanes_name) = (format_ident!("{name}_batch"), format_ident!("{name}_lanes"));
    let args: Vec<_> = f.args().iter().map(|arg| format_ident!("{}", arg.name())).collect();
    let first = &args[0];
    let out = format_ident!("{output}");
    let out_ty = return_type(f.output(), &ty);
    let checks = args[1..].iter().chain([&out]).map(|arg| {
        let label = arg.to_string();
        quote!((#label, #arg.len()))
    });
    let gathered = args.iter().map(|arg| quote!(&lanes::gather(#arg, start)));
    let call = args.iter().map(|arg| format!("&{arg}[k]")).collect::<Vec<_>>().join(", ");
    let summary = format!(
        " [`{name}`] at many states: `{output}[k] = {name}({call})` for every `k`, the same to the last bit, \
         [`LANES`] states at a time."
    );
    let first_label = first.to_string();
    let errors =
        format!(" [`LengthMismatch`] if a slice has not as many states as `{first_label}`; nothing is written then.");
    format(quote! {
        #[doc = #summary]
        #[doc = ""]
        #[doc = " # Errors"]
        #[doc = #errors]
        pub fn #batch_name(#(#args: &[[#ty; DOF]],)* #out: &mut [#out_ty]) -> Result<(), LengthMismatch> {
            LengthMismatch::check(#first.len(), &[#(#checks),*])?;
            for start in (0..#first.len()).step_by(LANES) {
                let values = #lanes_name(#(#gathered),*);
                lanes::scatter(&values, #out, start);
            }
            Ok(())
        }
    })
}

/// Whether clippy's `similar_names` could fire on these names: two of three characters or more
/// where one is the other with a character inserted inside it (`c23`, `cm23`; `t11`, `t101`), or,
/// from four characters, that differ in one place after the first, digits counting as alike
/// (`c3m4`, `c3n4`; `dw2z`, `dw6y`).
fn has_similar_names(names: &[&str]) -> bool {
    let names: BTreeSet<&str> = names.iter().copied().filter(|name| name.len() >= 3).collect();
    let digits_alike = |text: &str| text.replace(|c: char| c.is_ascii_digit(), "#");
    let mut masked: BTreeMap<String, char> = BTreeMap::new();
    for name in &names {
        for (at, c) in name.char_indices().skip(1) {
            let (before, after) = (&name[..at], &name[at + c.len_utf8()..]);
            if !after.is_empty() && names.contains(format!("{before}{after}").as_str()) {
                return true;
            }
            let key = format!("{}*{}", digits_alike(before), digits_alike(after));
            if name.len() >= 4
                && let Some(other) = masked.insert(key, c)
                && other != c
                && !(other.is_ascii_digit() && c.is_ascii_digit())
            {
                return true;
            }
        }
    }
    false
}

fn parse<T: syn::parse::Parse>(tokens: TokenStream) -> T {
    syn::parse2(tokens.clone()).unwrap_or_else(|e| panic!("emitted tokens do not parse: {e}: {tokens}"))
}

/// One item, formatted.
fn unparse(item: impl Into<syn::Item>) -> String {
    prettyplease::unparse(&syn::File { shebang: None, attrs: Vec::new(), items: vec![item.into()] })
}

/// Items, formatted together (no blank lines between them).
fn format(tokens: TokenStream) -> String {
    prettyplease::unparse(&parse::<syn::File>(tokens))
}

/// `PARAMETERS` and the parameters' names, in the order of `standard_parameters`.
fn parameter_items(model: &Model) -> String {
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
fn base_parameter_items(model: &Model) -> String {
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

/// `Pose3 { position: [x, y, z], rotation: [[…]; 3] }` from its 12 flattened outputs.
fn pose_3(xs: &[TokenStream]) -> TokenStream {
    let position = &xs[..3];
    let rows = xs[3..12].chunks(3).map(|row| quote!([#(#row),*]));
    quote!(Pose3 { position: [#(#position),*], rotation: [#(#rows),*] })
}

/// A matrix's entries, row-major, as a nested array of `rows` rows.
fn matrix(entries: &[TokenStream], rows: usize) -> TokenStream {
    let rows = entries.chunks((entries.len() / rows.max(1)).max(1)).map(|row| quote!([#(#row),*]));
    quote!([#(#rows),*])
}

fn return_type(output: Output, ty: &TokenStream) -> TokenStream {
    let dim = |d: Dim| match d {
        Dim::Dof => quote!(DOF),
        Dim::Rows => quote!(ROWS),
        Dim::Parameters => quote!(PARAMETERS),
        Dim::BaseParameters => quote!(BASE_PARAMETERS),
        Dim::Fixed(n) => {
            let n = Literal::usize_unsuffixed(n);
            quote!(#n)
        }
    };
    match output {
        Output::Scalar => quote!(#ty),
        Output::Vector(n) => {
            let n = dim(n);
            quote!([#ty; #n])
        }
        Output::Matrix(rows, cols) => {
            let (rows, cols) = (dim(rows), dim(cols));
            quote!([[#ty; #cols]; #rows])
        }
        // The module's `JointMatrix<T>` where it fits (clippy's `type_complexity` counts a tuple
        // of three nested arrays as too complex).
        Output::Matrices(count, Dim::Dof, Dim::Dof) => {
            let matrices = (0..count).map(|_| quote!(JointMatrix<#ty>));
            quote!((#(#matrices),*))
        }
        Output::Matrices(count, rows, cols) => {
            let (rows, cols) = (dim(rows), dim(cols));
            let matrices = (0..count).map(|_| quote!([[#ty; #cols]; #rows]));
            quote!((#(#matrices),*))
        }
        Output::Pose2 => quote!(Pose2<#ty>),
        Output::Poses2(n) => {
            let n = dim(n);
            quote!([Pose2<#ty>; #n])
        }
        Output::Pose3 => quote!(Pose3<#ty>),
        Output::Poses3(n) => {
            let n = dim(n);
            quote!([Pose3<#ty>; #n])
        }
    }
}

/// `paper_2dof` → `Paper2dof`.
fn type_name(name: &str) -> String {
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
struct Needs {
    /// `PARAMETERS` and `PARAMETER_NAMES`: a function takes or returns the standard parameters.
    parameters: bool,
    /// `BASE_PARAMETERS` and `BASE_PARAMETER_NAMES` (and the base parameters' analysis).
    base_parameters: bool,
    /// The `JointMatrix` type of the derivatives.
    joint_matrix: bool,
    /// `SECTIONS`, beside the joint wrenches it turns into stresses.
    sections: bool,
    /// `LANES`, `Lanes` and `LengthMismatch`: a function has a batch form.
    batch: bool,
    /// The pose type: a function returns poses, or the module implements `Kinematics`.
    pose: bool,
    /// The runtime traits the module's unit struct implements: those whose every method it has.
    traits: Vec<Trait>,
}

impl Needs {
    fn of(functions: &[Function]) -> Needs {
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
fn root_sections(model: &Model) -> (TokenStream, String) {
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
        /// in the joint's frame, for [`RootSection::stress`](eomgen_runtime::stress::RootSection::stress)
        /// (Pa). `None` where the description gives the link by its mass properties rather
        /// than a `shape`.
        pub const SECTIONS: [Option<#ty>; DOF] = [#(#sections),*];
    });
    (uses, item)
}

/// The header's key to the names, in lines, with examples spelled the way this robot's are.
fn naming_legend(dof: usize) -> String {
    let (sum, mixed) = if dof < 10 { ("c12", "c12m3p4") } else { ("c1p2", "c1p2m3p4") };
    format!(
        "Names: `s1`, `c1` are sin q1, cos q1; `{sum}` is cos(q1 + q2), `s2m3` sin(q2 − q3), `c2x1` cos(2 q1),\n\
         `{mixed}` cos(q1 + q2 − q3 + q4) (`m` minus, `p` plus); `t1`, `t2`, … are subexpressions used twice or more."
    )
}

#[cfg(test)]
mod tests {
    use super::*;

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
        assert!(code.contains("let a4z: f64 = -(a3y + 0.0825 * u3_21 + 0.316 * u3_23);"), "a4z lost its name");
        // Row 3 of chain_6r flips z (alpha = π), which joint frame 4's placement carries: its ω
        // subtracts, it does not add a negative.
        let code = bundled("chain_6r");
        for line in ["let w3z: f64 = qd[2] + w2z;", "let w4z: f64 = qd[3] - w3z;"] {
            assert!(code.contains(line), "missing `{line}`");
        }
        assert!(!code.contains("+ -"), "a subtraction written as adding a negative");
    }

    #[test]
    fn a_subexpression_reads_the_same_in_every_function() {
        let code = bundled("paper_2dof");
        // The batch forms' lanes functions write it too, typed `Lanes`.
        let c12: BTreeSet<&str> = code
            .lines()
            .filter(|line| line.trim_start().starts_with("let c12:"))
            .filter_map(|line| line.split_once(" = ").map(|(_, value)| value))
            .collect();
        assert_eq!(c12.into_iter().collect::<Vec<_>>(), ["c1 * c2 - s1 * s2;"]);
    }
}
