//! Differentiation in the graph: `∂y/∂x` of any outputs with respect to one input, by forward
//! accumulation over the nodes the outputs need, in evaluation order. Hash-consing shares what
//! the derivatives have in common with each other and with the outputs, and names carry over: the
//! derivative of a node named `m12` with respect to `q[2]` is named `dm12_dq3`.

use std::collections::HashMap;

use super::graph::{Arg, Graph, Id, Node};

impl Graph {
    /// `∂y/∂x` for each `y` of `outputs`, where `x` is the input `(arg, index)`; for `Arg::Q` it
    /// goes through the joint's sine and cosine too.
    pub fn derivative(&mut self, outputs: &[Id], (arg, index): (Arg, usize)) -> Vec<Id> {
        self.derivative_named(outputs, (arg, index), &format!("{}{}", arg.name(), index + 1))
    }

    /// The derivative of each of `outputs` by `arg` along the direction `Input(Arg::Direction,
    /// i)`: `Σᵢ ∂y/∂argᵢ directionᵢ`, one column of the derivatives for a unit direction, so
    /// that a loop over the directions computes them all from one body. Named nodes' derivatives
    /// are named `d{name}_d{arg}` (`dw3y_dq`). The outputs read no direction already: a
    /// second derivative along the same direction would be a Hessian's diagonal, not its rows.
    pub fn directional(&mut self, outputs: &[Id], arg: Arg) -> Vec<Id> {
        assert!(
            self.reachable(outputs).iter().all(|&id| self.direction_range(id).is_none()),
            "a derivative along the directions is not differentiated along them again"
        );
        self.forward(outputs, arg, &|g, i| g.input(Arg::Direction, i), arg.name())
    }

    /// [`Graph::derivative`], the derivatives of named nodes named `d{name}_d{by}` (`by` the
    /// input's name: `dm12_dq3`, `df3x_dzz2`).
    pub fn derivative_named(&mut self, outputs: &[Id], (arg, index): (Arg, usize), by: &str) -> Vec<Id> {
        self.forward(outputs, arg, &|g, i| g.constant(if i == index { 1.0 } else { 0.0 }), by)
    }

    /// The entry of `arg` that node `id` reads itself (a joint's sine or cosine reads `q`).
    fn joint_read(&self, id: Id, arg: Arg) -> Option<usize> {
        match self.node(id) {
            Node::Input(a, i) if *a == arg => Some(*i),
            Node::Cos(j) | Node::Sin(j) if arg == Arg::Q => Some(*j),
            _ => None,
        }
    }

    /// Forward accumulation over the nodes `outputs` need, in evaluation order: the derivative of
    /// `arg[i]` is `seed(i)`, that of joint `j`'s sine and cosine for `Arg::Q` `seed(j)` times
    /// its cosine and minus its sine, every other node's by [`Graph::tangent`]; the derivative of
    /// a node named `x` is named `d{x}_d{by}`.
    fn forward(&mut self, outputs: &[Id], arg: Arg, seed: &dyn Fn(&mut Graph, usize) -> Id, by: &str) -> Vec<Id> {
        let reachable = self.reachable(outputs);
        let mut d: HashMap<Id, Id> = HashMap::with_capacity(reachable.len());
        let zero = self.constant(0.0);
        for id in reachable {
            let along = self.joint_read(id, arg).map(|j| seed(self, j)).filter(|&s| s != zero);
            let derivative = match (self.node(id).clone(), along) {
                (Node::Input(..), Some(s)) => s,
                // A joint's cosine exists only beside its sine (both come from `harmonic`).
                (Node::Cos(j), Some(s)) => {
                    let sin = self.sin_of(j);
                    let product = self.mul(&[sin, s]);
                    self.neg(product)
                }
                (Node::Sin(j), Some(s)) => {
                    let cos = self.cos_of(j);
                    self.mul(&[cos, s])
                }
                _ => self.tangent(id, &d, zero),
            };
            if let Some(name) = self.name_of(id) {
                let name = format!("d{name}_d{by}");
                self.name(derivative, || name);
            }
            d.insert(id, derivative);
        }
        outputs.iter().map(|o| d.get(o).copied().unwrap_or(zero)).collect()
    }

    /// The derivative of `id` from its operands' derivatives `d` (absent: `zero`), by the rules
    /// of calculus; an input's or a joint's sine and cosine are the caller's (zero here).
    fn tangent(&mut self, id: Id, d: &HashMap<Id, Id>, zero: Id) -> Id {
        let dx = |x: Id| d.get(&x).copied().unwrap_or(zero);
        match self.node(id).clone() {
            Node::Const(_) | Node::Sign(_) | Node::Input(..) | Node::Cos(_) | Node::Sin(_) => zero,
            Node::Add(ops) => {
                let terms: Vec<Id> = ops.iter().map(|&x| dx(x)).collect();
                self.add(&terms)
            }
            Node::Mul(ops) => {
                let mut terms = Vec::new();
                for (i, &x) in ops.iter().enumerate() {
                    let dxi = dx(x);
                    if self.as_constant(dxi) == Some(0.0) {
                        continue;
                    }
                    let mut factors: Vec<Id> =
                        ops.iter().enumerate().filter(|&(l, _)| l != i).map(|(_, &y)| y).collect();
                    factors.push(dxi);
                    terms.push(self.mul(&factors));
                }
                self.add(&terms)
            }
            Node::Neg(a) => {
                let da = dx(a);
                self.neg(da)
            }
            // The direction is no function of the inputs: an entry's derivative by an input is
            // the entry of the derivative (`directional` takes no graph that has entries).
            Node::At(a, k) => {
                let da = dx(a);
                self.at(da, k)
            }
            Node::Div(a, b) => {
                // (a/b)' = a'/b − (a/b) b'/b
                let (da, db) = (dx(a), dx(b));
                let first = self.div(da, b);
                let ratio_db = self.mul(&[id, db]);
                let second = self.div(ratio_db, b);
                self.sub(first, second)
            }
            Node::Atan2(y, x) => {
                // (x y' − y x') / (x² + y²)
                let (dy, dxx) = (dx(y), dx(x));
                let (xdy, ydx) = (self.mul(&[x, dy]), self.mul(&[y, dxx]));
                let numerator = self.sub(xdy, ydx);
                let (xx, yy) = (self.mul(&[x, x]), self.mul(&[y, y]));
                let r2 = self.add(&[xx, yy]);
                self.div(numerator, r2)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_derivative_of_a_product_of_sines_is_the_product_rule() {
        // y = q̇₁ sin q₁ cos q₂: ∂y/∂q₁ = q̇₁ cos q₁ cos q₂, ∂y/∂q̇₁ = sin q₁ cos q₂.
        let mut g = Graph::new();
        let (c1, s1) = g.harmonic(&[1, 0]);
        let (c2, _) = g.harmonic(&[0, 1]);
        let qd1 = g.input(Arg::Qd, 0);
        let y = g.mul(&[qd1, s1, c2]);
        let y = g.name(y, || "y".into());
        let [dq, dqd] = [(Arg::Q, 0), (Arg::Qd, 0)].map(|x| g.derivative(&[y], x)[0]);
        let (q, qd) = ([0.4, -1.1], [0.7]);
        let got = g.eval(&[dq, dqd], |arg, i| if arg == Arg::Q { q[i] } else { qd[i] });
        approx::assert_relative_eq!(got[0], qd[0] * q[0].cos() * q[1].cos(), max_relative = 1e-15);
        approx::assert_relative_eq!(got[1], q[0].sin() * q[1].cos(), max_relative = 1e-15);
        assert_eq!(g.name_of(dq), Some("dy_dq1"));
        assert_eq!(g.name_of(dqd), Some("dy_dqd1"));
        let _ = (c1, s1);
    }

    #[test]
    fn a_quotient_and_an_angle_differentiate_as_in_calculus() {
        // y = atan2(q₂, q₁) / q₁: checked against central differences.
        let mut g = Graph::new();
        let (a, b) = (g.input(Arg::Q, 0), g.input(Arg::Q, 1));
        let angle = g.atan2(b, a);
        let y = g.div(angle, a);
        let value = |g: &Graph, out: Id, q: [f64; 2]| g.eval(&[out], |_, i| q[i])[0];
        for j in 0..2 {
            let dy = g.derivative(&[y], (Arg::Q, j))[0];
            let q = [0.8, 0.3];
            let h = 1e-6;
            let (mut plus, mut minus) = (q, q);
            plus[j] += h;
            minus[j] -= h;
            let numeric = (value(&g, y, plus) - value(&g, y, minus)) / (2.0 * h);
            approx::assert_relative_eq!(value(&g, dy, q), numeric, max_relative = 1e-8);
        }
    }
}
