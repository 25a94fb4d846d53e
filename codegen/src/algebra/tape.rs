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
        let ranges: Vec<Option<(usize, usize)>> = order.iter().map(|&id| graph.direction_range(id)).collect();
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
        self.run(values, |step, read, direction| self.value(step, |k| read.get(k), direction, &input))
    }

    /// The outputs at exact inputs, each with a first-order bound on the error of the same
    /// operations done in a floating-point type of unit roundoff `u` (`f32::EPSILON / 2`): a
    /// running error analysis (Higham, *Accuracy and Stability of Numerical Algorithms*, 2002,
    /// §3.3), carried step by step beside the values. Constants are rounded once (`u |c|`), a sum
    /// of `k` terms rounds `k − 1` times with partial sums below `Σ|tᵢ|`, a product of `k` factors
    /// `k − 1` times, a quotient once after its operands' errors; `cos` and `sin` add two units in
    /// the last place of their result, `4u |v|` (the runtime's kernels are within one of libm's,
    /// which are within one), `atan2` two units (`2u |v|`, libm's); a sign is taken as exact (it
    /// flips only within its operand's error of zero). The direction of a loop is the unit
    /// vector of each of its directions in turn, as for [`Tape::eval`].
    pub fn eval_with_error_bound(&self, input: impl Fn(Arg, usize) -> f64, u: f64) -> (Vec<f64>, Vec<f64>) {
        let bounded = self.run(&mut Vec::new(), |step, read: &Operands<(f64, f64)>, direction| {
            let (v, e) = (|k: u32| read.get(k).0, |k: u32| read.get(k).1);
            let result = self.value(step, v, direction, &input);
            let pair;
            let operands: &[u32] = match step {
                Step::Add2(a, b) | Step::Mul2(a, b) => {
                    pair = [a, b];
                    &pair
                }
                Step::Add(start, end) | Step::Mul(start, end) => &self.operands[start as usize..end as usize],
                _ => &[],
            };
            let error = match step {
                Step::Const(_) => u * result.abs(),
                Step::Input(..) => 0.0,
                Step::Cos(_) | Step::Sin(_) => 4.0 * u * result.abs().max(f64::MIN_POSITIVE),
                Step::Add2(..) | Step::Add(..) => {
                    let magnitude: f64 = operands.iter().map(|&k| v(k).abs()).sum();
                    operands.iter().map(|&k| e(k)).sum::<f64>() + (operands.len() - 1) as f64 * u * magnitude
                }
                Step::Mul2(..) | Step::Mul(..) => {
                    // |Π(xᵢ + δᵢ) − Π xᵢ| to first order: Σ δᵢ Π_{j≠i} |xⱼ|.
                    let others = |i: usize| {
                        operands.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, &k)| v(k).abs()).product::<f64>()
                    };
                    let propagated: f64 = operands.iter().enumerate().map(|(i, &k)| e(k) * others(i)).sum();
                    propagated + (operands.len() - 1) as f64 * u * result.abs()
                }
                Step::Neg(a) | Step::At(a, _) => e(a),
                Step::Div(a, b) => (e(a) + result.abs() * e(b)) / v(b).abs() + u * result.abs(),
                Step::Sign(_) => 0.0,
                Step::Atan2(y, x) => {
                    // |∂atan2/∂y| = |x| / r², |∂atan2/∂x| = |y| / r².
                    let (y, x, (ey, ex)) = (v(y), v(x), (e(y), e(x)));
                    (x.abs() * ey + y.abs() * ex) / (x * x + y * y) + 2.0 * u * result.abs()
                }
            };
            (result, error)
        });
        bounded.into_iter().unzip()
    }

    /// One pass over the steps, each valued by `value` from its operands' values (read by
    /// position) and the direction it is valued along: once (`None`) for a step that reads no
    /// direction, else once for each direction of its range, its operands read along the same
    /// direction where they have one value for each (zero outside their own range, as the loops
    /// leave them); an entry [`Step::At`] is valued once, its operand read along its entry's
    /// direction. `values` holds the steps' values; the outputs' are returned.
    fn run<T: Copy + Default>(
        &self,
        values: &mut Vec<T>,
        mut value: impl FnMut(Step, &Operands<'_, T>, Option<usize>) -> T,
    ) -> Vec<T> {
        values.clear();
        values.resize(self.len, T::default());
        for (k, &step) in self.steps.iter().enumerate() {
            let slot = self.slots[k] as usize;
            let (lo, end) = self.ranges[k].map_or((0, 1), |(lo, hi)| (lo, hi + 1));
            for entry in lo..end {
                let direction = self.ranges[k].map(|_| entry);
                let along = if let Step::At(_, entry) = step { Some(entry) } else { direction };
                let result = value(step, &Operands { tape: self, values, along }, direction);
                values[slot + entry] = result;
            }
        }
        self.outputs.iter().map(|&k| values[self.slots[k as usize] as usize]).collect()
    }

    /// One step's value along `direction` (`None` for a step that reads none) from its
    /// operands' values `v`: the one place a direction's input is its unit vector.
    fn value(
        &self,
        step: Step,
        v: impl Fn(u32) -> f64,
        direction: Option<usize>,
        input: impl Fn(Arg, usize) -> f64,
    ) -> f64 {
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
            Step::At(a, _) => v(a),
            Step::Div(a, b) => v(a) / v(b),
            Step::Sign(a) => eomgen_runtime::Real::signum0(v(a)),
            Step::Atan2(y, x) => v(y).atan2(v(x)),
        }
    }
}

/// The values a step reads: its operands' by position, along the direction it is valued
/// along where they have one value for each.
struct Operands<'a, T> {
    tape: &'a Tape,
    values: &'a [T],
    along: Option<usize>,
}

impl<T: Copy> Operands<'_, T> {
    fn get(&self, operand: u32) -> T {
        let k = operand as usize;
        let entry = if self.tape.ranges[k].is_some() { self.along.unwrap_or(0) } else { 0 };
        self.values[self.tape.slots[k] as usize + entry]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tape_computes_what_the_graph_says_node_by_node() {
        // Every kind of node, sums and products of two and of three operands, against the same
        // arithmetic written out.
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
        let (sum, product) = (0.7_f64.cos() + 2.5 - 0.4, 0.3 * 0.7_f64.sin() * (-0.6_f64).cos());
        let minus_value = sum / product - (-0.6_f64).sin();
        let expected = [sum, product, minus_value, minus_value.signum(), minus_value.atan2(product), 0.3];
        let tape = Tape::new(&g, &outputs);
        let mut values = Vec::new();
        let got = tape.eval(input, &mut values);
        for (got, expected) in got.iter().zip(expected) {
            approx::assert_relative_eq!(*got, expected, epsilon = 1e-15, max_relative = 1e-14);
        }
        // The buffer is reused, not appended to.
        assert_eq!(tape.eval(input, &mut values), got);
        assert_eq!(values.len(), tape.steps.len());
        // The error analysis values the same steps.
        assert_eq!(tape.eval_with_error_bound(input, f64::EPSILON / 2.0).0, got);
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
        let tape = Tape::new(&g, &outputs);
        let (values, errors) = tape.eval_with_error_bound(input, f64::EPSILON / 2.0);
        assert_eq!(values, expected);
        // The entries are products and sums of exact inputs: each within a few roundings.
        for (value, error) in values.iter().zip(&errors) {
            assert!(
                *error > 0.0 && *error < 8.0 * f64::EPSILON * (1.0 + value.abs()),
                "error bound {error} of {value}"
            );
        }
    }
}
