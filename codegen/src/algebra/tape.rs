//! A function's graph flattened for evaluation at many states (`eomgen eval --method symbolic`,
//! the cross-checks): the nodes its outputs need, in evaluation order, each reading its operands
//! by position, so that a state is one pass writing values, with no lookup by node. A step that
//! reads the direction of a loop (`Arg::Direction`) has a value for each unit direction of its
//! range, computed as the loop would.

use super::graph::{Arg, Graph, Id, Node};

/// One node of a [`Tape`]; operands are the positions of earlier steps, a sum's or a product's
/// in `Tape::operands[start..end]`.
#[derive(Clone, Copy, Debug)]
enum Step {
    Const(f64),
    Input(Arg, usize),
    Cos(usize),
    Sin(usize),
    Add2(u32, u32),
    Mul2(u32, u32),
    Add(u32, u32),
    Mul(u32, u32),
    Neg(u32),
    Div(u32, u32),
    Sign(u32),
    Atan2(u32, u32),
    /// Entry `k` of a step's values along the directions.
    At(u32, usize),
}

impl Graph {
    /// Evaluates every node the outputs need; `input` gives the arguments' values.
    pub fn eval(&self, outputs: &[Id], input: impl Fn(Arg, usize) -> f64) -> Vec<f64> {
        Tape::new(self, outputs).eval(input, &mut Vec::new())
    }
}

/// The outputs of a graph as a list of steps.
pub struct Tape {
    steps: Vec<Step>,
    operands: Vec<u32>,
    outputs: Vec<u32>,
    /// Where each step's values start in an evaluation's buffer.
    slots: Vec<u32>,
    /// Each step's directions, first and last, if it reads the direction of a loop; its
    /// values are then one per direction of every loop, `slot + k`, zero outside the range
    /// (an operand's range may be narrower than its user's).
    ranges: Vec<Option<(usize, usize)>>,
    /// The length of the buffer.
    len: usize,
}

impl Tape {
    /// The steps that compute `outputs` of `graph`, in its evaluation order.
    pub fn new(graph: &Graph, outputs: &[Id]) -> Tape {
        let order = graph.reachable(outputs);
        let ranges = graph.direction_ranges(&order);
        let mut position = vec![u32::MAX; order.last().map_or(0, |id| id.index() + 1)];
        let (mut steps, mut operands) = (Vec::with_capacity(order.len()), Vec::new());
        for (k, &id) in order.iter().enumerate() {
            let at = |x: &Id| position[x.index()];
            // A longer sum's or product's operands, appended: their range.
            let mut span = |ops: &[Id]| {
                let start = operands.len() as u32;
                operands.extend(ops.iter().map(at));
                (start, operands.len() as u32)
            };
            let step = match graph.node(id) {
                Node::Const(bits) => Step::Const(f64::from_bits(*bits)),
                Node::Input(arg, i) => Step::Input(*arg, *i),
                Node::Cos(j) => Step::Cos(*j),
                Node::Sin(j) => Step::Sin(*j),
                Node::Add(ops) if ops.len() == 2 => Step::Add2(at(&ops[0]), at(&ops[1])),
                Node::Mul(ops) if ops.len() == 2 => Step::Mul2(at(&ops[0]), at(&ops[1])),
                Node::Add(ops) => {
                    let (start, end) = span(ops);
                    Step::Add(start, end)
                }
                Node::Mul(ops) => {
                    let (start, end) = span(ops);
                    Step::Mul(start, end)
                }
                Node::Neg(a) => Step::Neg(at(a)),
                Node::Div(a, b) => Step::Div(at(a), at(b)),
                Node::Sign(a) => Step::Sign(at(a)),
                Node::Atan2(y, x) => Step::Atan2(at(y), at(x)),
                Node::At(x, entry) => Step::At(at(x), *entry),
            };
            steps.push(step);
            position[id.index()] = k as u32;
        }
        let outputs: Vec<u32> = outputs.iter().map(|out| position[out.index()]).collect();
        let ranges: Vec<Option<(usize, usize)>> = order.iter().map(|id| ranges.get(id).copied()).collect();
        assert!(
            outputs.iter().all(|&k| ranges[k as usize].is_none()),
            "an output along the directions of a loop is read by its entries (`Graph::at`)"
        );
        let directions = ranges.iter().flatten().map(|&(_, hi)| hi + 1).max().unwrap_or(0);
        let mut slots = Vec::with_capacity(order.len());
        let mut len = 0;
        for range in &ranges {
            slots.push(len as u32);
            len += if range.is_some() { directions } else { 1 };
        }
        Tape { steps, operands, outputs, slots, ranges, len }
    }

    /// Whether a step reads argument `arg`.
    pub fn reads(&self, arg: Arg) -> bool {
        self.steps.iter().any(|step| matches!(step, Step::Input(a, _) if *a == arg))
    }

    /// The outputs at the arguments' values `input`: the graph's operations in its order;
    /// `values` holds the steps' values (an evaluator of many states allocates it once).
    pub fn eval(&self, input: impl Fn(Arg, usize) -> f64, values: &mut Vec<f64>) -> Vec<f64> {
        values.clear();
        values.resize(self.len, 0.0);
        for (k, &step) in self.steps.iter().enumerate() {
            let slot = self.slots[k] as usize;
            match self.ranges[k] {
                None => values[slot] = self.value(step, None, values, &input),
                Some((lo, hi)) => {
                    for direction in lo..=hi {
                        values[slot + direction] = self.value(step, Some(direction), values, &input);
                    }
                }
            }
        }
        self.outputs.iter().map(|&k| values[self.slots[k as usize] as usize]).collect()
    }

    /// One step's value along `direction` (`None` for a step that reads none): its operands
    /// read along the same direction where they have one value for each.
    fn value(&self, step: Step, direction: Option<usize>, values: &[f64], input: impl Fn(Arg, usize) -> f64) -> f64 {
        let along = direction.unwrap_or(0);
        let at = |k: u32, entry: usize| values[self.slots[k as usize] as usize + entry];
        let v = |k: u32| at(k, if self.ranges[k as usize].is_some() { along } else { 0 });
        let terms = |start: u32, end: u32| self.operands[start as usize..end as usize].iter().map(|&k| v(k));
        match step {
            Step::Const(c) => c,
            Step::Input(Arg::Direction, i) => f64::from(u8::from(direction == Some(i))),
            Step::Input(arg, i) => input(arg, i),
            Step::Cos(j) => input(Arg::Q, j).cos(),
            Step::Sin(j) => input(Arg::Q, j).sin(),
            Step::Add2(a, b) => v(a) + v(b),
            Step::Mul2(a, b) => v(a) * v(b),
            Step::Add(start, end) => terms(start, end).sum(),
            Step::Mul(start, end) => terms(start, end).product(),
            Step::Neg(a) => -v(a),
            Step::Div(a, b) => v(a) / v(b),
            Step::Sign(a) => eomgen_runtime::Real::signum0(v(a)),
            Step::Atan2(y, x) => v(y).atan2(v(x)),
            Step::At(x, entry) => at(x, entry),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tape_computes_what_the_graph_says_node_by_node() {
        // Every kind of node, sums and products of two and of three operands; the node-by-node
        // evaluation of the error analysis is the other reading of the same graph.
        let mut g = Graph::new();
        let (c1, s1) = g.harmonic(&[1, 0]);
        let (c12, s12) = g.harmonic(&[1, 1]);
        let (qd, tau) = (g.input(Arg::Qd, 1), g.input(Arg::Tau, 0));
        let k = g.constant(0.3);
        let sum3 = g.add(&[c1, qd, tau]);
        let product3 = g.mul(&[k, s1, c12]);
        let quotient = g.div(sum3, product3);
        let minus = g.sub(quotient, s12);
        let sign = g.sign(minus);
        let angle = g.atan2(minus, product3);
        let outputs = [sum3, product3, minus, sign, angle, k];
        let input = |arg: Arg, i: usize| match arg {
            Arg::Q => [0.7, -1.3][i],
            Arg::Qd => [0.0, 2.5][i],
            Arg::Qdd | Arg::ToolWrench | Arg::Parameters | Arg::Direction => 0.0,
            Arg::Tau => -0.4,
        };
        let tape = Tape::new(&g, &outputs);
        let (expected, _) = g.eval_with_error_bound(&outputs, input, f64::EPSILON / 2.0);
        let mut values = Vec::new();
        assert_eq!(tape.eval(input, &mut values), expected);
        // The buffer is reused, not appended to.
        assert_eq!(tape.eval(input, &mut values), expected);
        assert_eq!(values.len(), tape.steps.len());
    }

    #[test]
    fn a_loop_over_the_directions_is_evaluated_along_each_and_read_by_its_entries() {
        // y = q₀ q₁ + q₀² differentiated along a direction: (q₁ + 2 q₀, q₀) by entries, read
        // after the loop, the derivative of q₀² (along direction 0 only) an operand of one
        // along both; a value of the entries, their sum, along no direction.
        let mut g = Graph::new();
        let (q0, q1) = (g.input(Arg::Q, 0), g.input(Arg::Q, 1));
        let (q0q1, q0q0) = (g.mul(&[q0, q1]), g.mul(&[q0, q0]));
        let y = g.add(&[q0q0, q0q1]);
        let dy = g.directional(&[y], Arg::Q)[0];
        let (first, second) = (g.at(dy, 0), g.at(dy, 1));
        let sum = g.add(&[first, second]);
        let outputs = [first, second, sum];
        let input = |_: Arg, i: usize| [0.5, -3.0][i];
        let expected = [-2.0, 0.5, -1.5];
        let mut values = Vec::new();
        assert_eq!(Tape::new(&g, &outputs).eval(input, &mut values), expected);
        assert_eq!(g.eval_with_error_bound(&outputs, input, f64::EPSILON / 2.0).0, expected);
    }
}
