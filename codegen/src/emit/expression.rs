//! Expressions: a node of a function's graph written as Rust tokens, with the least
//! parentheses its precedence needs and signs carried out to where a sum subtracts.

use std::cmp::Ordering;
use std::collections::{BTreeMap, BTreeSet};

use proc_macro2::{Literal, TokenStream};
use quote::{ToTokens, format_ident, quote};

use super::literal::Scalar;
use crate::algebra::graph::{Arg, Graph, Id, Node};
use crate::model::parameters;

/// Operator precedence of a rendered expression, to place parentheses.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum Precedence {
    Sum,
    Product,
    Unary,
    Atom,
}

/// A node rendered up to its sign: its value is `tokens`, or `-tokens` when `negative`. Signs
/// travel outwards (through products, quotients and negations) to where a sum subtracts or a
/// value starts with `-`; IEEE negation is exact, so this moves no rounding.
pub(super) struct Signed {
    pub(super) negative: bool,
    pub(super) tokens: TokenStream,
    pub(super) precedence: Precedence,
}

impl Signed {
    pub(super) fn flip(self) -> Signed {
        Signed { negative: !self.negative, ..self }
    }

    /// The value as an expression: `-a * b`, `-(a + b)`.
    pub(super) fn written(self) -> TokenStream {
        let tokens = self.tokens;
        match (self.negative, self.precedence) {
            (false, _) => tokens,
            (true, Precedence::Sum) => quote!(-(#tokens)),
            (true, _) => quote!(-#tokens),
        }
    }

    /// The magnitude as an operand that needs at least `at_least`, parenthesised if lower.
    pub(super) fn operand(&self, at_least: Precedence) -> TokenStream {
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

pub(super) struct Renderer<'f> {
    pub(super) graph: &'f Graph,
    pub(super) scalar: Scalar,
    /// Rendering for [`Lanes`](eomgen_runtime::lanes::Lanes): literals splatted, `let`s typed
    /// `Lanes`.
    pub(super) lanes: bool,
    /// Nodes bound to a `let`.
    pub(super) bound: &'f BTreeMap<Id, Binding>,
    /// The node whose `let` is being written: rendered by its definition, not its name.
    pub(super) defining: Option<Id>,
    /// Whether the standard parameters are bound to named locals (`mx2`) rather than read as
    /// `parameters[7]`.
    pub(super) named_parameters: bool,
    /// Nodes whose `let` is an array over the directions of a derivative's loops, read as
    /// `name[k]` (`emit::function`'s loops over the columns).
    pub(super) by_direction: &'f BTreeSet<Id>,
    /// The direction an entry ([`Node::At`]) is read along after the loops: the arrays read as
    /// `name[3]`, and the direction as the unit vector it is; `None` in the loops, `name[k]`.
    pub(super) entry: Option<usize>,
}

impl Renderer<'_> {
    /// `id` as an expression.
    pub(super) fn value(&self, id: Id) -> TokenStream {
        match self.graph.node(id) {
            Node::Add(ops) if !self.is_bound(id) => self.sum(ops, true).0.written(),
            _ => self.signed(id).written(),
        }
    }

    pub(super) fn is_bound(&self, id: Id) -> bool {
        self.defining != Some(id) && self.bound.contains_key(&id)
    }

    pub(super) fn signed(&self, id: Id) -> Signed {
        let atom = |negative, tokens| Signed { negative, tokens, precedence: Precedence::Atom };
        if let Some(binding) = self.bound.get(&id).filter(|_| self.defining != Some(id)) {
            let name = format_ident!("{}", binding.name);
            if self.by_direction.contains(&id) {
                let k = self.entry.map_or_else(|| quote!(k), |k| Literal::usize_unsuffixed(k).into_token_stream());
                return atom(binding.negated, quote!(#name[#k]));
            }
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
            Node::Input(Arg::Direction, i) if self.entry.is_some() => {
                let unit = self.scalar.literal(f64::from(u8::from(self.entry == Some(*i))));
                atom(false, if self.lanes { quote!(Lanes::splat(#unit)) } else { unit })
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
            // Read after the loops, from the arrays over the directions the loops wrote.
            Node::At(x, k) => Renderer { entry: Some(*k), defining: None, ..*self }.signed(*x),
        }
    }

    /// `id` as a factor of a product or quotient: a sum keeps its own signs
    /// (`s2 * (-0.3 * qd[0] - 0.1 * qd[1])`), where they cost nothing, rather than passing a
    /// minus out that would cost a negation where the product is a value of its own.
    pub(super) fn factor(&self, id: Id) -> Signed {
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
    pub(super) fn sum(&self, ops: &[Id], leading_minus: bool) -> (Signed, bool) {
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
pub(super) fn joint_trig_name(node: &Node) -> Option<String> {
    match node {
        Node::Cos(j) => Some(format!("c{}", j + 1)),
        Node::Sin(j) => Some(format!("s{}", j + 1)),
        _ => None,
    }
}

/// The local a function binds standard parameter `i` to: `mx2` for joint 2's `MX`.
pub(super) fn parameter_local(i: usize) -> String {
    parameters::name(i).to_lowercase()
}
