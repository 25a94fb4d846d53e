//! The expression graph a generated function is built from: hash-consed (an expression that
//! occurs twice is one node), constant-folded, in creation order (a node's operands always come
//! before it, so index order is an evaluation order).
//!
//! [`Graph::poly`] turns a canonical [`TrigPoly`] into nodes: every harmonic `cos(k·θ)`,
//! `sin(k·θ)` is built once from the joint sines and cosines by the angle-addition formulas,
//! and sums of terms are factored greedily (the atom shared by most terms first, Horner-like).
//! Common subexpressions across all outputs of one function are shared by construction.
//!
//! The factors of a product are kept in reading order ([`Graph::reading_order`]), which depends
//! on what they are, not on which function or step created them first: `c12` is
//! `c1 * c2 - s1 * s2` in every function that needs it. The terms of a sum stay in creation
//! order, the order their formula added them in: a sum of three terms or more is evaluated left
//! to right, and reordering it would move its value by a rounding (emission reorders only the
//! first two, which commute exactly).
//!
//! A derivative along the directions of a loop ([`Graph::directional`]) starts from seeds, a
//! joint's `cos qⱼ · dⱼ` with `dⱼ` the loop's direction, zero but in one pass. A product of a
//! seed and values outside the loops is built as the product of those values times `dⱼ`
//! ([`Graph::seeded_product`]), so the product is computed once before the loops; a sum's terms
//! along one direction are one such product ([`Graph::add`]), taking a seeded term out of a sum
//! of two to meet the others ([`Graph::seeds_lifted`]). The loop then multiplies by `dⱼ` once
//! per sum (`+ direction[6] * w7y`), where it multiplied each term by a seed kept in an array.

use std::cmp::Ordering;
use std::collections::{BTreeMap, HashMap};

use crate::algebra::poly::{Harmonic, TrigPoly, Var, Wave};

/// A node's index in its [`Graph`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Id(u32);

impl Id {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// The argument arrays of generated functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Arg {
    /// Joint positions `q`: rad, m for prismatic joints.
    Q,
    /// Joint velocities `q̇`.
    Qd,
    /// Joint accelerations `q̈`.
    Qdd,
    /// Joint torques `τ`: N·m, N for prismatic joints.
    Tau,
    /// A wrench on the robot at its tool, `[fx, fy, fz, mx, my, mz]`: N and N·m, in the base
    /// frame's axes, about the tool frame's origin. Six entries, not one per joint.
    ToolWrench,
    /// The standard dynamic parameters `π`, thirteen per joint (`model::parameters`).
    Parameters,
    /// The direction a derivative is taken along, one per joint: not an argument of any
    /// function, but the unit vector of the loop over a derivative's columns
    /// (`Graph::directional`).
    Direction,
}

/// The standard dynamic parameters of one joint: ten of its body, its armature and two of
/// friction (`model::parameters` names them).
pub const PARAMETERS_PER_JOINT: usize = 13;

impl Arg {
    /// The parameter's name in generated code.
    pub fn name(self) -> &'static str {
        match self {
            Arg::Q => "q",
            Arg::Qd => "qd",
            Arg::Qdd => "qdd",
            Arg::Tau => "tau",
            Arg::ToolWrench => "tool_wrench",
            Arg::Parameters => "parameters",
            Arg::Direction => "direction",
        }
    }

    /// Whether it has one entry per joint (`DOF`); the tool wrench has six, the parameters
    /// thirteen per joint.
    pub fn per_joint(self) -> bool {
        !matches!(self, Arg::ToolWrench | Arg::Parameters)
    }

    /// Its number of entries for a chain of `dof` joint variables.
    pub fn len(self, dof: usize) -> usize {
        match self {
            Arg::Q | Arg::Qd | Arg::Qdd | Arg::Tau | Arg::Direction => dof,
            Arg::ToolWrench => 6,
            Arg::Parameters => PARAMETERS_PER_JOINT * dof,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// The bits of an `f64`.
    Const(u64),
    /// `arg[index]`.
    Input(Arg, usize),
    /// `cos q[j]` / `sin q[j]`.
    Cos(usize),
    Sin(usize),
    /// Operands sorted, at most one constant (not 0).
    Add(Vec<Id>),
    /// Operands sorted, at most one constant (not ±1, not 0).
    Mul(Vec<Id>),
    Neg(Id),
    Div(Id, Id),
    /// −1, 0 or 1 by the sign of the operand (Coulomb friction).
    Sign(Id),
    /// `atan2(y, x)`.
    Atan2(Id, Id),
    /// Entry `k` of a value that depends on the direction of a loop (`Input(Arg::Direction,
    /// _)`): its value along the `k`th unit direction, read after the loop (`dtau1_dq[k]`);
    /// itself along no direction.
    At(Id, usize),
}

/// Operation counts of a set of outputs, as a generated function computes them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCount {
    pub mul: usize,
    pub add: usize,
    pub div: usize,
    /// `sin_cos`, `sin`, `cos` and `atan2` calls.
    pub trig: usize,
}

impl OpCount {
    /// One number to compare formulations by: a division counts as 4 operations and a trig call
    /// as 20, roughly their cost relative to a multiplication or an addition.
    pub fn cost(&self) -> usize {
        self.mul + self.add + 4 * self.div + 20 * self.trig
    }
}

impl std::fmt::Display for OpCount {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} mul, {} add, {} div, {} trig", self.mul, self.add, self.div, self.trig)
    }
}

#[derive(Default)]
pub struct Graph {
    nodes: Vec<Node>,
    /// Each node's range of directions ([`Graph::direction_range`]), set when it is made.
    ranges: Vec<Option<(usize, usize)>>,
    index: HashMap<Node, Id>,
    /// `(cos, sin)` of each harmonic frequency built so far.
    harmonics: BTreeMap<Vec<i32>, (Id, Id)>,
    /// The harmonic each of those nodes is, the joints' sines and cosines included, unless the
    /// node existed before it was built as one.
    harmonic_of: HashMap<Id, Harmonic>,
    /// Names of intermediates worth naming in emitted code (`m11`, `w3z`), besides the
    /// harmonics the graph names itself; the first name given to a node stays, and no two
    /// nodes share one.
    names: BTreeMap<Id, String>,
    /// The names given so far.
    taken: std::collections::HashSet<String>,
}

/// Names a frequency vector by its joints, 1-based and in joint order: each joint after the
/// first is preceded by `p` when added or `m` when subtracted, and a multiple `k` other than 1 is
/// written `{k}x` before its joint. With fewer than 10 joints the leading run of joints added once
/// is written without `p`, as textbooks write c₁₂₃: `(1, 1, 0)` → `12`, `(0, 1, -1)` → `2m3`,
/// `(1, 1, 1, -1, -1, 1)` → `123m4m5p6`, `(2, 0)` → `2x1`, `(1, -1, 2)` → `1m2p2x3`. With 10
/// or more, where `12` could be joint 12, every joint after the first has its sign:
/// `(1, 1, 0, …)` → `1p2`, `(0, …, 1, -1, 0)` → `10m11`.
fn frequency_name(freq: &[i32]) -> String {
    let mut name = String::new();
    let mut leading_run = freq.len() < 10;
    for (j, &k) in freq.iter().enumerate().filter(|&(_, &k)| k != 0) {
        leading_run &= k == 1;
        if !name.is_empty() && !leading_run {
            name.push(if k < 0 { 'm' } else { 'p' });
        }
        if k.abs() != 1 {
            name.push_str(&format!("{}x", k.abs()));
        }
        name.push_str(&(j + 1).to_string());
    }
    name
}

/// 1-based indices joined into a name: `m` + (1, 2) → `m12`; `_`-separated past 9.
pub fn indexed(prefix: &str, indices: &[usize]) -> String {
    let separator = if indices.iter().any(|&i| i >= 9) { "_" } else { "" };
    let parts: Vec<String> = indices.iter().map(|i| (i + 1).to_string()).collect();
    format!("{prefix}{}", parts.join(separator))
}

impl Graph {
    pub fn new() -> Graph {
        Graph::default()
    }

    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.index()]
    }

    /// Names `id` and returns it; nothing changes if it is a constant, an input or a harmonic
    /// (which have their own spelling), if it has a name already, or if another node has this
    /// one (so a name always means one value).
    pub fn name(&mut self, id: Id, name: impl FnOnce() -> String) -> Id {
        if !self.spelled(id) && !self.names.contains_key(&id) {
            let name = name();
            if self.taken.insert(name.clone()) {
                self.names.insert(id, name);
            }
        }
        id
    }

    /// Names `id` as [`Graph::name`] does, but over the name it has: what a function returns
    /// (`m36`) reads better than the step of an algorithm that computed it (`n6at3z`). Nothing
    /// changes if another node has the name.
    pub fn rename(&mut self, id: Id, name: String) -> Id {
        if !self.spelled(id)
            && self.taken.insert(name.clone())
            && let Some(old) = self.names.insert(id, name)
        {
            self.taken.remove(&old);
        }
        id
    }

    /// Takes over what `from` knows of its node `old`, rebuilt here as `new`: that it is a
    /// harmonic, and its name (unless `new` is spelled or named already, or the name taken).
    pub(super) fn adopt(&mut self, from: &Graph, old: Id, new: Id) {
        if let Some(harmonic) = from.harmonic_of.get(&old) {
            let pair = self.harmonics.entry(harmonic.freq.clone()).or_insert((new, new));
            match harmonic.wave {
                Wave::Cos => pair.0 = new,
                Wave::Sin => pair.1 = new,
            }
            self.harmonic_of.insert(new, harmonic.clone());
        }
        if let Some(name) = from.names.get(&old)
            && !self.spelled(new)
            && !self.names.contains_key(&new)
            && self.taken.insert(name.clone())
        {
            self.names.insert(new, name.clone());
        }
    }

    /// Whether `id` has its own spelling in emitted code (a constant, an input, an array's
    /// entry, a harmonic) and so takes no name.
    fn spelled(&self, id: Id) -> bool {
        matches!(self.node(id), Node::Const(_) | Node::Input(..) | Node::At(..)) || self.harmonic_of.contains_key(&id)
    }

    /// The name given to `id` with [`Graph::name`], if any.
    pub fn name_of(&self, id: Id) -> Option<&str> {
        self.names.get(&id).map(String::as_str)
    }

    /// The display name of a harmonic node built from the joint angles (`c12`, `s2m3`; see
    /// [`frequency_name`]), if `id` is one; a joint's own sine or cosine is `s1`, `c1`.
    pub fn harmonic_name(&self, id: Id) -> Option<String> {
        self.harmonic_of.get(&id).map(|h| {
            let wave = match h.wave {
                Wave::Cos => 'c',
                Wave::Sin => 's',
            };
            format!("{wave}{}", frequency_name(&h.freq))
        })
    }

    /// The order factors are kept and written in: constants, then harmonics (by the last joint
    /// they involve, then by how many, then by frequency, a cosine before its sine), then the
    /// arguments (`q`, `qd`, `qdd`, `tau`, each by joint), then every other node in creation
    /// order, which is the order of the formula that built it. A negated node sorts with the
    /// node it negates (`q[1] - q[2]` before `q[1] - t1`). It depends on what the leaves are,
    /// not on which function or step created them first.
    pub fn reading_order(&self, a: Id, b: Id) -> Ordering {
        let unsigned = |id: Id| match self.node(id) {
            Node::Neg(inner) => *inner,
            _ => id,
        };
        let (base_a, base_b) = (unsigned(a), unsigned(b));
        self.reading_rank(base_a)
            .cmp(&self.reading_rank(base_b))
            .then_with(|| self.harmonic_order(base_a, base_b))
            .then(base_a.cmp(&base_b))
            .then(a.cmp(&b))
    }

    /// The class of a node in [`Graph::reading_order`], with the argument's slot for inputs: the
    /// joints' sines and cosines and the harmonics built from them are one class.
    fn reading_rank(&self, id: Id) -> (u8, Option<(Arg, usize)>) {
        match self.node(id) {
            Node::Const(_) => (0, None),
            Node::Input(arg, i) => (2, Some((*arg, *i))),
            Node::Cos(_)
            | Node::Sin(_)
            | Node::Add(_)
            | Node::Mul(_)
            | Node::Neg(_)
            | Node::Div(..)
            | Node::Sign(_)
            | Node::Atan2(..)
            | Node::At(..) => (if self.harmonic_of.contains_key(&id) { 1 } else { 3 }, None),
        }
    }

    /// Two harmonics by the last joint they involve, how many joints, frequency and wave; other
    /// nodes are equal here.
    fn harmonic_order(&self, a: Id, b: Id) -> Ordering {
        let key = |h: &Harmonic| {
            let joints = h.freq.iter().filter(|&&k| k != 0).count();
            (h.freq.iter().rposition(|&k| k != 0), joints)
        };
        match (self.harmonic_of.get(&a), self.harmonic_of.get(&b)) {
            (Some(ha), Some(hb)) => {
                let by_frequency =
                    ha.freq.iter().map(|k| (k.abs(), *k < 0)).cmp(hb.freq.iter().map(|k| (k.abs(), *k < 0)));
                key(ha).cmp(&key(hb)).then(by_frequency).then(ha.wave.cmp(&hb.wave))
            }
            _ => Ordering::Equal,
        }
    }

    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let id = Id(u32::try_from(self.nodes.len()).expect("expression size is bounded by validation"));
        let range = match node {
            Node::Input(Arg::Direction, j) => Some((j, j)),
            Node::At(..) => None,
            _ => Self::operands_of(&node)
                .iter()
                .filter_map(|op| self.ranges[op.index()])
                .reduce(|(l, h), (lo, hi)| (l.min(lo), h.max(hi))),
        };
        self.nodes.push(node.clone());
        self.ranges.push(range);
        self.index.insert(node, id);
        id
    }

    pub fn constant(&mut self, value: f64) -> Id {
        // One zero: −0 and +0 are the same node.
        let value = if value == 0.0 { 0.0 } else { value };
        self.intern(Node::Const(value.to_bits()))
    }

    pub fn as_constant(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(bits) => Some(f64::from_bits(*bits)),
            _ => None,
        }
    }

    pub fn input(&mut self, arg: Arg, index: usize) -> Id {
        self.intern(Node::Input(arg, index))
    }

    /// `x` as `(c, base)` with `x = c · base`: `c · y` and `−(c · y)` are scaled `y`s.
    fn scaled(&self, x: Id) -> (f64, Id) {
        match self.node(x) {
            Node::Mul(ops) if ops.len() == 2 => match self.as_constant(ops[0]) {
                Some(c) => (c, ops[1]),
                None => (1.0, x),
            },
            Node::Neg(inner) => {
                let (c, base) = self.scaled(*inner);
                (-c, base)
            }
            _ => (1.0, x),
        }
    }

    pub fn add(&mut self, terms: &[Id]) -> Id {
        let terms = self.seeds_lifted(terms);
        // Like terms combine: `0.3 t + 0.03 t` is `0.33 t`.
        let mut like: BTreeMap<Id, (f64, f64)> = BTreeMap::new(); // base → (sum, largest part)
        let mut constant = 0.0;
        for &t in &terms {
            match self.as_constant(t) {
                Some(c) => constant += c,
                None => {
                    let (c, base) = self.scaled(t);
                    let entry = like.entry(base).or_insert((0.0, 0.0));
                    *entry = (entry.0 + c, entry.1.max(c.abs()));
                }
            }
        }
        let mut operands = Vec::new();
        // Terms along one direction of a loop, `pᵢ · d` with every `pᵢ` outside the loops, are
        // one term `(Σ pᵢ) · d` ([`Graph::seeded_product`]).
        // Each: its coefficient, its base and the base's factors but the direction.
        let mut along: BTreeMap<Id, Vec<(f64, Id, Vec<Id>)>> = BTreeMap::new();
        for (base, (c, largest)) in like {
            // A sum that cancels to within rounding of its parts is zero.
            if c.abs() <= 8.0 * f64::EPSILON * largest {
                continue;
            }
            match self.seed(base) {
                Some((rest, direction)) if !rest.is_empty() => {
                    along.entry(direction).or_default().push((c, base, rest))
                }
                _ => {
                    let k = self.constant(c);
                    operands.push(self.mul(&[k, base]));
                }
            }
        }
        for (direction, terms) in along {
            if let [(c, base, _)] = terms[..] {
                let k = self.constant(c);
                operands.push(self.mul(&[k, base]));
                continue;
            }
            let parts: Vec<Id> = terms
                .into_iter()
                .map(|(c, _, mut factors)| {
                    factors.push(self.constant(c));
                    self.mul(&factors)
                })
                .collect();
            let p = self.add(&parts);
            operands.push(self.mul(&[p, direction]));
        }
        if constant != 0.0 {
            operands.push(self.constant(constant));
        }
        operands.sort();
        match operands.len() {
            0 => self.constant(0.0),
            1 => operands[0],
            _ => self.intern(Node::Add(operands)),
        }
    }

    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        let minus_b = self.neg(b);
        self.add(&[a, minus_b])
    }

    pub fn neg(&mut self, a: Id) -> Id {
        match self.node(a).clone() {
            Node::Const(bits) => self.constant(-f64::from_bits(bits)),
            Node::Neg(inner) => inner,
            Node::Mul(factors) if self.as_constant(factors[0]).is_some() => {
                let c = self.as_constant(factors[0]).unwrap_or(1.0);
                let minus_c = self.constant(-c);
                let mut rest = factors[1..].to_vec();
                rest.push(minus_c);
                self.mul(&rest)
            }
            _ => self.intern(Node::Neg(a)),
        }
    }

    pub fn mul(&mut self, factors: &[Id]) -> Id {
        let mut operands = Vec::new();
        let mut constant = 1.0;
        for &f in factors {
            match self.node(f).clone() {
                Node::Const(bits) => constant *= f64::from_bits(bits),
                Node::Neg(inner) => {
                    constant = -constant;
                    operands.push(inner);
                }
                _ => operands.push(f),
            }
        }
        if constant == 0.0 {
            return self.constant(0.0);
        }
        if let Some(product) = self.seeded_product(&operands, constant) {
            return product;
        }
        operands.sort_by(|&a, &b| self.reading_order(a, b));
        // A constant times a scaled node folds the constants: `c · (k · x)` is `(c k) · x`.
        if let [single] = operands[..]
            && let Node::Mul(inner) = self.node(single)
            && inner.len() == 2
            && let Some(k) = self.as_constant(inner[0])
        {
            let x = inner[1];
            let k = self.constant(constant * k);
            return self.mul(&[k, x]);
        }
        let product = match operands.len() {
            0 => return self.constant(constant),
            1 => operands[0],
            _ => {
                if constant.abs() != 1.0 {
                    let c = self.constant(constant.abs());
                    operands.insert(0, c);
                }
                let product = self.intern(Node::Mul(operands));
                return if constant < 0.0 { self.intern(Node::Neg(product)) } else { product };
            }
        };
        match constant {
            1.0 => product,
            -1.0 => self.intern(Node::Neg(product)),
            c => {
                let c = self.constant(c.abs());
                let scaled = self.intern(Node::Mul(vec![c, product]));
                if constant < 0.0 { self.intern(Node::Neg(scaled)) } else { scaled }
            }
        }
    }

    /// `x` as `(p, d)` with `x = p · d`, `d` a loop's direction (`Input(Arg::Direction, j)`)
    /// and `p` the rest of the product, which depends on no direction: a seed of a
    /// derivative along the directions (`c2 · d₁`, the derivative of `s2`) and what a product
    /// of it with values outside the loops is.
    fn seed(&self, x: Id) -> Option<(Vec<Id>, Id)> {
        let is_direction = |id: Id| matches!(self.node(id), Node::Input(Arg::Direction, _));
        match self.node(x) {
            Node::Input(Arg::Direction, _) => Some((Vec::new(), x)),
            Node::Mul(ops) => {
                let mut directions = ops.iter().copied().filter(|&op| is_direction(op));
                let direction = directions.next()?;
                let rest: Vec<Id> = ops.iter().copied().filter(|&op| op != direction).collect();
                (directions.next().is_none() && rest.iter().all(|&op| self.direction_range(op).is_none()))
                    .then_some((rest, direction))
            }
            _ => None,
        }
    }

    /// `terms` with a sum among them of two terms, one seeded ([`Graph::seed`]), taken apart
    /// where the seeded one meets another term of `terms` along its direction, so that the two
    /// share one product by it: the derivative of `c7 · f7x − s7 · f7y` is
    /// `c7 · df7x − s7 · df7y − (c7 · f7y + s7 · f7x) · d₆`, not
    /// `c7 · df7x − (s7 · f7x) · d₆ − (s7 · df7y + (c7 · f7y) · d₆)`. A longer sum stays whole:
    /// taking it apart would compute the rest of it a second time where it is also used whole.
    fn seeds_lifted(&mut self, terms: &[Id]) -> Vec<Id> {
        if terms.iter().all(|&t| self.direction_range(t).is_none()) {
            return terms.to_vec();
        }
        let direction_of = |g: &Graph, x: Id| {
            g.seed(g.scaled(x).1).filter(|(rest, _)| !rest.is_empty()).map(|(_, direction)| direction)
        };
        let pair = |g: &Graph, t: Id| match g.node(g.scaled(t).1) {
            Node::Add(inner) if inner.len() == 2 => {
                let seeded: Vec<usize> = (0..2).filter(|&i| direction_of(g, inner[i]).is_some()).collect();
                let [i] = seeded[..] else { return None };
                Some((inner[i], inner[1 - i]))
            }
            _ => None,
        };
        // Each term's pair, if it is one, and the direction of its seeded term or its own.
        let pairs: Vec<Option<(Id, Id)>> = terms.iter().map(|&t| pair(self, t)).collect();
        let directions: Vec<Option<Id>> = terms
            .iter()
            .zip(&pairs)
            .map(|(&t, pair)| direction_of(self, pair.map_or(t, |(seeded, _)| seeded)))
            .collect();
        let mut along: BTreeMap<Id, usize> = BTreeMap::new();
        for &direction in directions.iter().flatten() {
            *along.entry(direction).or_default() += 1;
        }
        let mut lifted = Vec::with_capacity(terms.len());
        for ((&t, pair), direction) in terms.iter().zip(pairs).zip(directions) {
            match (pair, direction) {
                (Some((seeded, rest)), Some(d)) if along[&d] > 1 => {
                    let k = self.constant(self.scaled(t).0);
                    lifted.push(self.mul(&[k, rest]));
                    lifted.push(self.mul(&[k, seeded]));
                }
                _ => lifted.push(t),
            }
        }
        lifted
    }

    /// A product of values outside the loops and one seed ([`Graph::seed`]), as the product of
    /// the values outside the loops times the direction: `w6x · (s7 · d₆)` is `(w6x · s7) · d₆`,
    /// so that the loop over the directions multiplies once by the direction, and a sum of such
    /// products along one direction ([`Graph::add`]) once in all. `None` where the product is
    /// not of that kind, or is already `p · d` with `p` one factor.
    fn seeded_product(&mut self, operands: &[Id], constant: f64) -> Option<Id> {
        let (ranged, outside): (Vec<Id>, Vec<Id>) =
            operands.iter().partition(|&&op| self.direction_range(op).is_some());
        let [seed] = ranged[..] else { return None };
        let (mut rest, direction) = self.seed(seed)?;
        rest.extend(outside);
        if rest.len() + usize::from(constant.abs() != 1.0) < 2 {
            return None;
        }
        let k = self.constant(constant.abs());
        rest.push(k);
        let p = self.mul(&rest);
        let product = self.mul(&[p, direction]);
        Some(if constant < 0.0 { self.neg(product) } else { product })
    }

    pub fn div(&mut self, a: Id, b: Id) -> Id {
        match (self.as_constant(a), self.as_constant(b)) {
            (Some(x), Some(y)) => self.constant(x / y),
            (Some(0.0), None) => a,
            (_, Some(1.0)) => a,
            _ => self.intern(Node::Div(a, b)),
        }
    }

    pub fn sign(&mut self, a: Id) -> Id {
        self.intern(Node::Sign(a))
    }

    pub fn atan2(&mut self, y: Id, x: Id) -> Id {
        self.intern(Node::Atan2(y, x))
    }

    /// `x` along the `k`th unit direction ([`Node::At`]): `x` itself where it reads no
    /// direction, zero where its range of directions leaves `k` out
    /// ([`Graph::direction_ranges`]).
    pub fn at(&mut self, x: Id, k: usize) -> Id {
        match self.direction_range(x) {
            None => x,
            Some((lo, hi)) if k < lo || k > hi => self.constant(0.0),
            Some(_) => self.intern(Node::At(x, k)),
        }
    }

    /// `cos q[j]` and `sin q[j]`: the nodes [`Graph::harmonic`] builds for joint `j`.
    pub(super) fn cos_of(&mut self, j: usize) -> Id {
        self.intern(Node::Cos(j))
    }

    pub(super) fn sin_of(&mut self, j: usize) -> Id {
        self.intern(Node::Sin(j))
    }

    /// `(cos(k·q), sin(k·q))` for a normalised frequency vector, built from shorter ones.
    pub fn harmonic(&mut self, freq: &[i32]) -> (Id, Id) {
        if let Some(&pair) = self.harmonics.get(freq) {
            return pair;
        }
        let (pair, existing) = match freq.iter().rposition(|&k| k != 0) {
            None => return (self.constant(1.0), self.constant(0.0)),
            Some(j) if freq.iter().filter(|&&k| k != 0).count() == 1 && freq[j] == 1 => {
                let existing = self.nodes.len();
                ((self.intern(Node::Cos(j)), self.intern(Node::Sin(j))), existing)
            }
            Some(j) => {
                // k = k' ± e_j:  cos(a ± b) = ca cb ∓ sa sb,  sin(a ± b) = sa cb ± ca sb.
                let step = freq[j].signum();
                let mut rest = freq.to_vec();
                rest[j] -= step;
                let (ca, sa) = self.harmonic(&rest);
                let mut unit = vec![0; freq.len()];
                unit[j] = 1;
                let (cb, sb) = self.harmonic(&unit);
                let (cacb, sasb, sacb, casb) =
                    (self.mul(&[ca, cb]), self.mul(&[sa, sb]), self.mul(&[sa, cb]), self.mul(&[ca, sb]));
                let existing = self.nodes.len();
                let pair = if step > 0 {
                    (self.sub(cacb, sasb), self.add(&[sacb, casb]))
                } else {
                    (self.add(&[cacb, sasb]), self.sub(sacb, casb))
                };
                (pair, existing)
            }
        };
        // A node that already existed keeps its place in the reading order (operands sorted by
        // it stay sorted, so hash-consing still finds them).
        for (id, wave) in [(pair.0, Wave::Cos), (pair.1, Wave::Sin)] {
            if id.index() >= existing {
                self.harmonic_of.insert(id, Harmonic { wave, freq: freq.to_vec() });
            }
        }
        self.harmonics.insert(freq.to_vec(), pair);
        pair
    }

    /// The nodes of a canonical polynomial; `var` maps each polynomial variable to its node.
    pub fn poly(&mut self, poly: &TrigPoly, var: &impl Fn(&mut Graph, Var) -> Id) -> Id {
        let atoms_of = |basis: &crate::algebra::poly::Basis| {
            let harmonic = (!basis.harmonic.is_one()).then(|| Atom::Harmonic(basis.harmonic.clone()));
            let powers = basis.monomial.factors().iter().flat_map(|&(v, exp)| (0..exp).map(move |_| Atom::Var(v)));
            harmonic.into_iter().chain(powers).collect::<Vec<Atom>>()
        };
        // Atoms by index, in their order (so ties break the same way every time).
        let table: Vec<Atom> = poly
            .terms()
            .flat_map(|(basis, _)| atoms_of(basis))
            .collect::<std::collections::BTreeSet<Atom>>()
            .into_iter()
            .collect();
        let index = |atom: &Atom| table.binary_search(atom).expect("every atom is in the table") as u32;
        let terms: Vec<(f64, Vec<u32>)> =
            poly.terms().map(|(basis, c)| (c, atoms_of(basis).iter().map(index).collect())).collect();
        let mut counts = vec![0; table.len()];
        self.factor(terms, &table, &mut counts, var)
    }

    /// Greedy factoring: `Σ c t = a · (Σ over terms with a) + (Σ over the rest)` for the atom
    /// `a` shared by the most terms (the first in `table` on a tie), recursively; a plain sum of
    /// products once none is shared. Terms hold indices into `table`, equal ones adjacent.
    fn factor(
        &mut self,
        terms: Vec<(f64, Vec<u32>)>,
        table: &[Atom],
        counts: &mut [usize],
        var: &impl Fn(&mut Graph, Var) -> Id,
    ) -> Id {
        counts.iter_mut().for_each(|c| *c = 0);
        for (_, atoms) in &terms {
            for (k, &atom) in atoms.iter().enumerate() {
                if k == 0 || atoms[k - 1] != atom {
                    counts[atom as usize] += 1;
                }
            }
        }
        let mut best: Option<(u32, usize)> = None;
        for (atom, &count) in counts.iter().enumerate() {
            if count >= 2 && best.is_none_or(|(_, most)| count > most) {
                best = Some((atom as u32, count));
            }
        }
        if let Some((atom, _)) = best {
            let (mut with, mut without) = (Vec::new(), Vec::new());
            for (c, mut atoms) in terms {
                match atoms.iter().position(|&a| a == atom) {
                    Some(at) => {
                        atoms.remove(at);
                        with.push((c, atoms));
                    }
                    None => without.push((c, atoms)),
                }
            }
            let factor = self.atom(&table[atom as usize], var);
            let inner = self.factor(with, table, counts, var);
            let product = self.mul(&[factor, inner]);
            let rest = self.factor(without, table, counts, var);
            return self.add(&[product, rest]);
        }
        let products: Vec<Id> = terms
            .iter()
            .map(|(c, atoms)| {
                let mut factors: Vec<Id> = atoms.iter().map(|&a| self.atom(&table[a as usize], var)).collect();
                factors.push(self.constant(*c));
                self.mul(&factors)
            })
            .collect();
        self.add(&products)
    }

    fn atom(&mut self, atom: &Atom, var: &impl Fn(&mut Graph, Var) -> Id) -> Id {
        match atom {
            Atom::Harmonic(Harmonic { wave, freq }) => {
                let (cos, sin) = self.harmonic(freq);
                if *wave == Wave::Cos { cos } else { sin }
            }
            Atom::Var(v) => var(self, *v),
        }
    }

    /// Every node the outputs need, in evaluation order.
    pub fn reachable(&self, outputs: &[Id]) -> Vec<Id> {
        let mut needed = vec![false; self.nodes.len()];
        let mut stack: Vec<Id> = outputs.to_vec();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut needed[id.index()], true) {
                continue;
            }
            stack.extend(self.operands(id));
        }
        (0..self.nodes.len()).filter(|&i| needed[i]).map(|i| Id(i as u32)).collect()
    }

    /// The first and last entry of the direction of a loop that node `id` can depend on, if it
    /// reads one, `Input(Arg::Direction, _)`, directly or through its operands (but not through
    /// an entry of one, [`Node::At`]): a derivative along a unit direction outside that range is
    /// zero. Known from the node's operands when it is made.
    pub fn direction_range(&self, id: Id) -> Option<(usize, usize)> {
        self.ranges[id.index()]
    }

    /// The nodes of `reachable` that read the direction of a loop, with their
    /// [`Graph::direction_range`].
    pub fn direction_ranges(&self, reachable: &[Id]) -> BTreeMap<Id, (usize, usize)> {
        reachable.iter().filter_map(|&id| Some((id, self.direction_range(id)?))).collect()
    }

    /// `outputs` with each input `arg[i]` replaced by `values[i]`: the nodes that depend on those
    /// inputs rebuilt (the graph's rules applied again), each taking over its old node's name.
    pub fn substitute(&mut self, outputs: &[Id], arg: Arg, values: &[Id]) -> Vec<Id> {
        let mut rebuilt: HashMap<Id, Id> = HashMap::new();
        for id in self.reachable(outputs) {
            let new = {
                let of = |x: &Id| rebuilt.get(x).copied().unwrap_or(*x);
                match self.node(id).clone() {
                    Node::Input(a, i) if a == arg => values[i],
                    Node::Const(_) | Node::Input(..) | Node::Cos(_) | Node::Sin(_) => id,
                    Node::Add(ops) => self.add(&ops.iter().map(of).collect::<Vec<Id>>()),
                    Node::Mul(ops) => self.mul(&ops.iter().map(of).collect::<Vec<Id>>()),
                    Node::Neg(a) => self.neg(of(&a)),
                    Node::Div(a, b) => self.div(of(&a), of(&b)),
                    Node::Sign(a) => self.sign(of(&a)),
                    Node::Atan2(y, x) => self.atan2(of(&y), of(&x)),
                    Node::At(x, k) => self.at(of(&x), k),
                }
            };
            if new != id {
                if let Some(name) = self.names.remove(&id) {
                    self.taken.remove(&name);
                    self.name(new, || name);
                }
                rebuilt.insert(id, new);
            }
        }
        outputs.iter().map(|x| rebuilt.get(x).copied().unwrap_or(*x)).collect()
    }

    pub fn operands(&self, id: Id) -> Vec<Id> {
        Self::operands_of(self.node(id))
    }

    fn operands_of(node: &Node) -> Vec<Id> {
        match node {
            Node::Const(_) | Node::Input(..) | Node::Cos(_) | Node::Sin(_) => Vec::new(),
            Node::Add(ops) | Node::Mul(ops) => ops.clone(),
            Node::Neg(a) | Node::Sign(a) | Node::At(a, _) => vec![*a],
            Node::Div(a, b) | Node::Atan2(a, b) => vec![*a, *b],
        }
    }

    /// What computing `outputs` costs: `a + b + c` is two additions, `−a` and `a − b` count as
    /// one addition only where they subtract, a joint's `sin_cos` is one trig call.
    pub fn op_count(&self, outputs: &[Id]) -> OpCount {
        self.op_count_along(outputs, true)
    }

    /// The operations of `outputs`, each node that reads a loop's direction counted once for
    /// each direction of its range ([`Graph::direction_range`]) where `run` (as the loops run
    /// it), once where not (as it is written).
    pub fn op_count_along(&self, outputs: &[Id], run: bool) -> OpCount {
        let mut count = OpCount::default();
        let reachable = self.reachable(outputs);
        let mut joints = std::collections::BTreeSet::new();
        for &id in &reachable {
            let times = self.direction_range(id).filter(|_| run).map_or(1, |(lo, hi)| hi - lo + 1);
            match self.node(id) {
                Node::Add(ops) => count.add += times * (ops.len() - 1),
                Node::Mul(ops) => count.mul += times * (ops.len() - 1),
                Node::Div(..) => count.div += times,
                Node::Atan2(..) => count.trig += times,
                Node::Cos(j) | Node::Sin(j) => {
                    joints.insert(*j);
                }
                Node::Const(_) | Node::Input(..) | Node::Neg(_) | Node::Sign(_) | Node::At(..) => {}
            }
        }
        count.trig += joints.len();
        count
    }
}

/// A factor of a term: a harmonic, or one power of a polynomial variable.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Atom {
    Harmonic(Harmonic),
    Var(Var),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_subexpressions_are_one_node() {
        let mut g = Graph::new();
        let (x, y) = (g.input(Arg::Q, 0), g.input(Arg::Qd, 1));
        let a = g.mul(&[x, y]);
        let b = g.mul(&[y, x]);
        assert_eq!(a, b);
        let two = g.constant(2.0);
        let s1 = g.add(&[a, two]);
        let s2 = g.add(&[two, b]);
        assert_eq!(s1, s2);
    }

    #[test]
    fn constants_fold() {
        let mut g = Graph::new();
        let x = g.input(Arg::Q, 0);
        let (zero, one, three) = (g.constant(0.0), g.constant(1.0), g.constant(3.0));
        assert_eq!(g.mul(&[x, one]), x);
        assert_eq!(g.mul(&[x, zero]), zero);
        assert_eq!(g.add(&[x, zero]), x);
        let minus_x = g.neg(x);
        assert_eq!(g.neg(minus_x), x);
        let two = g.constant(2.0);
        let six = g.mul(&[three, two]);
        assert_eq!(g.as_constant(six), Some(6.0));
    }

    #[test]
    fn harmonics_come_from_the_addition_formulas() {
        let mut g = Graph::new();
        let (c, s) = g.harmonic(&[1, -1, 2]);
        let q = [0.3, -0.7, 1.9];
        let got = g.eval(&[c, s], |_, i| q[i]);
        let phase = q[0] - q[1] + 2.0 * q[2];
        approx::assert_relative_eq!(got[0], phase.cos(), max_relative = 1e-14);
        approx::assert_relative_eq!(got[1], phase.sin(), max_relative = 1e-14);
        assert_eq!(g.harmonic_name(c).as_deref(), Some("c1m2p2x3"));
        // sin_cos of three joints, then 6 products and 2 sums per step, three steps.
        assert_eq!(g.op_count(&[c, s]).trig, 3);
    }

    #[test]
    fn harmonic_names_read_one_way_only() {
        let cases: [(&[i32], &str); 8] = [
            (&[1, 1, 0], "12"),
            (&[0, 1, -1], "2m3"),
            (&[1, 1, 1, -1, -1, 1], "123m4m5p6"),
            (&[0, 0, 1, -1, -1, 1], "3m4m5p6"),
            (&[2, 0], "2x1"),
            (&[1, -1, 2], "1m2p2x3"),
            (&[1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0], "1p2"),
            (&[0, 0, 0, 0, 0, 0, 0, 0, 0, 1, -1, 1], "10m11p12"),
        ];
        for (freq, name) in cases {
            assert_eq!(frequency_name(freq), name, "{freq:?}");
        }
    }

    #[test]
    fn operand_order_does_not_depend_on_creation_order() {
        // c2 before c1 here, c1 before c2 there: c12 reads c1 c2 − s1 s2 in both.
        let mut late = Graph::new();
        let _ = late.harmonic(&[0, 1]);
        let (c12, _) = late.harmonic(&[1, 1]);
        let mut early = Graph::new();
        let _ = early.harmonic(&[1, 0]);
        let (c12_early, _) = early.harmonic(&[1, 1]);
        let names = |g: &Graph, id: Id| -> Vec<String> {
            let Node::Add(terms) = g.node(id) else { panic!("c12 is a sum") };
            terms
                .iter()
                .map(|&t| {
                    let (_, base) = g.scaled(t);
                    let Node::Mul(ops) = g.node(base) else { panic!("a product") };
                    ops.iter().map(|&o| format!("{:?}", g.node(o))).collect::<Vec<_>>().join(" ")
                })
                .collect()
        };
        assert_eq!(names(&late, c12), names(&early, c12_early));
        assert_eq!(names(&early, c12_early), ["Cos(0) Cos(1)", "Sin(0) Sin(1)"]);
    }

    #[test]
    fn a_sum_along_one_direction_multiplies_by_it_once() {
        // y = x₀ cos q₁ − x₁ sin q₁ (a rotation's row), along a direction: x₀ and x₁ do not
        // move, so ∂y = −(x₀ sin q₁ + x₁ cos q₁) d₁, the sum outside the loops (no direction
        // in its range) and one product by the direction in it.
        let mut g = Graph::new();
        let (c1, s1) = g.harmonic(&[0, 1]);
        let (x0, x1) = (g.input(Arg::Qd, 0), g.input(Arg::Qd, 1));
        let (x0c1, x1s1) = (g.mul(&[x0, c1]), g.mul(&[x1, s1]));
        let y = g.sub(x0c1, x1s1);
        let dy = g.directional(&[y], Arg::Q)[0];
        let d1 = g.input(Arg::Direction, 1);
        let (_, product) = g.scaled(dy);
        let Node::Mul(factors) = g.node(product).clone() else { panic!("∂y is a product") };
        assert!(factors.contains(&d1) && factors.len() == 2, "{:?}", g.node(product));
        let outside = factors.iter().copied().find(|&f| f != d1).expect("two factors");
        assert_eq!(g.direction_range(outside), None);
        assert_eq!(g.direction_range(dy), Some((1, 1)));
        // The sum, then one product by the direction: not the seeds `c1 d₁`, `s1 d₁` and each
        // product with one of them (four multiplications).
        let along = g.op_count_along(&[dy], true);
        assert_eq!((along.mul, along.add), (3, 1), "{along}");
        let (q, x) = ([0.2, 0.9], [1.5, -0.4]);
        let got: Vec<f64> = (0..2)
            .map(|k| {
                let entry = g.at(dy, k);
                g.eval(&[entry], |arg, i| if arg == Arg::Q { q[i] } else { x[i] })[0]
            })
            .collect();
        let expected = -(x[0] * q[1].sin() + x[1] * q[1].cos());
        assert_eq!(got[0], 0.0);
        approx::assert_relative_eq!(got[1], expected, max_relative = 1e-15);
    }

    #[test]
    fn a_seeded_term_leaves_its_pair_to_meet_the_others_along_its_direction() {
        // y = f cos q₁ − h sin q₁ with f = q₀ q₂ and h = q₀ + q₂, a rotation's row of values
        // that move along other directions: each product's derivative is a sum of two terms,
        // one along d₁ (`−f sin q₁ d₁`, `h cos q₁ d₁`), and the two meet in one product by d₁.
        let mut g = Graph::new();
        let (c1, s1) = g.harmonic(&[0, 1, 0]);
        let (q0, q2) = (g.input(Arg::Q, 0), g.input(Arg::Q, 2));
        let (f, h) = (g.mul(&[q0, q2]), g.add(&[q0, q2]));
        let (first, second) = (g.mul(&[f, c1]), g.mul(&[h, s1]));
        let y = g.sub(first, second);
        let dy = g.directional(&[y], Arg::Q)[0];
        let d1 = g.input(Arg::Direction, 1);
        let by_d1 = g.reachable(&[dy]).into_iter().filter(|&id| matches!(g.node(id), Node::Mul(f) if f.contains(&d1)));
        assert_eq!(by_d1.count(), 1);
        let q: [f64; 3] = [0.7, -0.3, 1.2];
        let (c, s) = (q[1].cos(), q[1].sin());
        let expected = [q[2] * c - s, -(q[0] * q[2] * s + (q[0] + q[2]) * c), q[0] * c - s];
        for (k, expected) in expected.into_iter().enumerate() {
            let entry = g.at(dy, k);
            approx::assert_relative_eq!(g.eval(&[entry], |_, i| q[i])[0], expected, max_relative = 1e-15);
        }
    }

    #[test]
    fn factoring_shares_the_common_atom() {
        // x·s + y·s + x  →  s·(x + y) + x: one multiplication, two additions.
        let mut p = TrigPoly::var(1, 0).mul(&TrigPoly::angle(1, Wave::Sin, 0));
        p = p.add(&TrigPoly::var(1, 1).mul(&TrigPoly::angle(1, Wave::Sin, 0)));
        p = p.add(&TrigPoly::var(1, 0));
        let mut g = Graph::new();
        let out = g.poly(&p, &|g, v| g.input(Arg::Qd, usize::from(v)));
        let count = g.op_count(&[out]);
        assert_eq!((count.mul, count.add), (1, 2), "{count}");
        let got = g.eval(&[out], |arg, i| match arg {
            Arg::Q => 0.4,
            _ => [2.0, 3.0][i],
        });
        approx::assert_relative_eq!(got[0], 0.4f64.sin() * 5.0 + 2.0, max_relative = 1e-15);
    }
}
