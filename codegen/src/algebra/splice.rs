//! Sums and products spliced into the sums and products that use them, once a function's outputs
//! are known.
//!
//! An algorithm adds in steps: a composite body's first moment is its child's moved inwards plus
//! its own, `(h + m p) + m c`, and two constants of one sum sit in two nodes. While the graph is
//! being built it cannot know that the inner sum has no other use; once the outputs are fixed it
//! can. A sum used once, unnamed, is spliced into the sum that uses it where that combines
//! something: their constants fold, or like terms meet (`−t₃ − t₄ + t₃ + t₄` is 0); a product
//! into a product where two constants meet (`0.5 q̇ (2 n)`). Where nothing
//! combines the nested sum stays as it is, so the order its formula added in is kept.
//!
//! The result is a fresh graph, built in the evaluation order of the old one: emission writes
//! nodes in creation order, so every value is still computed where its formula put it.

use std::collections::HashMap;

use super::graph::{Graph, Id, Node};

/// The old graph, its nodes' uses, and the new graph being built.
struct Splice<'g> {
    old: &'g Graph,
    uses: HashMap<Id, usize>,
    new: Graph,
    /// Each old node's rebuilt node.
    rebuilt: HashMap<Id, Id>,
}

impl Graph {
    /// The graph of `outputs` alone, with every single-use, unnamed sum spliced into the sum
    /// using it where that folds constants or combines like terms; names and harmonics carry
    /// over. Never more operations than before; values move by at most the rounding of the
    /// reassociated sums.
    pub fn spliced(&self, outputs: &[Id]) -> (Graph, Vec<Id>) {
        let order = self.reachable(outputs);
        let mut uses: HashMap<Id, usize> = HashMap::with_capacity(order.len());
        for op in order.iter().flat_map(|&id| self.operands(id)).chain(outputs.iter().copied()) {
            *uses.entry(op).or_default() += 1;
        }
        let mut splice = Splice { old: self, uses, new: Graph::new(), rebuilt: HashMap::with_capacity(order.len()) };
        for id in order {
            let new = splice.node(id);
            splice.new.adopt(self, id, new);
            splice.rebuilt.insert(id, new);
        }
        let outputs = outputs.iter().map(|out| splice.rebuilt[out]).collect();
        (splice.new, outputs)
    }
}

impl Splice<'_> {
    /// Old node `id` in the new graph, over its operands' rebuilt nodes.
    fn node(&mut self, id: Id) -> Id {
        let operands: Vec<Id> = self.old.operands(id).iter().map(|op| self.rebuilt[op]).collect();
        let g = &mut self.new;
        match self.old.node(id).clone() {
            Node::Const(bits) => g.constant(f64::from_bits(bits)),
            Node::Input(arg, index) => g.input(arg, index),
            Node::Cos(j) => g.cos_of(j),
            Node::Sin(j) => g.sin_of(j),
            Node::Add(_) if self.old.harmonic_name(id).is_some() => g.add(&operands),
            Node::Add(ops) => self.sum(&ops, &operands),
            Node::Mul(ops) => self.product(&ops, &operands),
            Node::Neg(_) => g.neg(operands[0]),
            Node::Div(..) => g.div(operands[0], operands[1]),
            Node::Sign(_) => g.sign(operands[0]),
            Node::Atan2(..) => g.atan2(operands[0], operands[1]),
            Node::At(_, k) => g.at(operands[0], k),
        }
    }

    /// The sum of old terms `ops`, rebuilt as `operands`, with the single-use unnamed sums among
    /// them spliced in if that combines terms.
    fn sum(&mut self, ops: &[Id], operands: &[Id]) -> Id {
        let terms = self.inlined(ops, operands, |node| match node {
            Node::Add(inner) => Some(inner),
            _ => None,
        });
        if terms.len() > operands.len() {
            let spliced = self.new.add(&terms);
            if term_count(&self.new, spliced) < terms.len() {
                return spliced;
            }
        }
        self.new.add(operands)
    }

    /// The product of old factors `ops`, rebuilt as `operands`, with the single-use unnamed
    /// products among them spliced in if that folds constants: `0.5 q̇ (2 n)` is `q̇ n`.
    fn product(&mut self, ops: &[Id], operands: &[Id]) -> Id {
        let factors = self.inlined(ops, operands, |node| match node {
            Node::Mul(inner) => Some(inner),
            _ => None,
        });
        let constants = factors.iter().filter(|&&f| self.new.as_constant(f).is_some()).count();
        self.new.mul(if constants > 1 { &factors } else { operands })
    }

    /// `operands` (old `ops` rebuilt) with each one whose old node is used once and unnamed, and
    /// whose rebuilt node is of the kind `own` opens (a sum in a sum, a product in a product),
    /// replaced by its own operands.
    fn inlined(&self, ops: &[Id], operands: &[Id], own: impl Fn(&Node) -> Option<&Vec<Id>>) -> Vec<Id> {
        let mut flat = Vec::with_capacity(operands.len());
        for (op, &rebuilt) in ops.iter().zip(operands) {
            match own(self.new.node(rebuilt)) {
                Some(inner) if self.uses[op] == 1 && self.old.name_of(*op).is_none() => flat.extend(inner),
                _ => flat.push(rebuilt),
            }
        }
        flat
    }
}

/// The number of terms of `id` as a sum, 1 for any other node.
fn term_count(g: &Graph, id: Id) -> usize {
    match g.node(id) {
        Node::Add(terms) => terms.len(),
        _ => 1,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algebra::graph::Arg;

    #[test]
    fn a_single_use_sum_gives_its_constant_to_the_sum_using_it() {
        // (x + 0.25) + 0.5 is x + 0.75, one addition; x + 0.25 used twice stays.
        let mut g = Graph::new();
        let x = g.input(Arg::Q, 0);
        let (quarter, half) = (g.constant(0.25), g.constant(0.5));
        let inner = g.add(&[x, quarter]);
        let outer = g.add(&[inner, half]);
        let (spliced, out) = g.spliced(&[outer]);
        assert_eq!(spliced.op_count(&out).add, 1);
        assert_eq!(spliced.eval(&out, |_, _| 2.0), vec![2.75]);
        let (shared, out) = g.spliced(&[outer, inner]);
        assert_eq!(shared.op_count(&out).add, 2);
    }

    #[test]
    fn opposite_sums_used_once_cancel() {
        // (−a − b + c) + (a + b) built apart: c once spliced.
        let mut g = Graph::new();
        let (a, b, c) = (g.input(Arg::Q, 0), g.input(Arg::Qd, 0), g.input(Arg::Qdd, 0));
        let (minus_a, minus_b) = (g.neg(a), g.neg(b));
        let minus = g.add(&[minus_a, minus_b, c]);
        let plus = g.add(&[a, b]);
        let sum = g.add(&[minus, plus]);
        let (spliced, out) = g.spliced(&[sum]);
        assert_eq!(spliced.node(out[0]), &Node::Input(Arg::Qdd, 0));
    }

    #[test]
    fn where_nothing_combines_the_sums_and_the_names_stay() {
        let mut g = Graph::new();
        let (a, b, c) = (g.input(Arg::Q, 0), g.input(Arg::Q, 1), g.input(Arg::Q, 2));
        let inner = g.add(&[a, b]);
        let inner = g.name(inner, || "p".into());
        let outer = g.add(&[inner, c]);
        let (c12, _) = g.harmonic(&[1, 1, 0]);
        let product = g.mul(&[outer, c12]);
        let (spliced, out) = g.spliced(&[product]);
        assert_eq!(spliced.op_count(&out), g.op_count(&[product]));
        let Node::Mul(factors) = spliced.node(out[0]) else { panic!("a product stays a product") };
        assert_eq!(spliced.harmonic_name(factors[0]).as_deref(), Some("c12"));
        let Node::Add(terms) = spliced.node(factors[1]) else { panic!("the sum stays a sum") };
        assert!(terms.iter().any(|&t| spliced.name_of(t) == Some("p")), "the named sum is a term");
    }
}
