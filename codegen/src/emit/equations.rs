//! The derived equations as a person reads them: plain text (`q1`, `qd1` for q̇₁) or LaTeX.
//! Coefficients are shown to six significant digits; the emitted code keeps every bit.

use std::collections::BTreeMap;
use std::fmt::Write;

use crate::algebra::Ring;
use crate::algebra::canonical::{Phase, PolyRing, Quantity, Symbols};
use crate::algebra::graph::{Arg, Graph, Id, Node, indexed};
use crate::algebra::poly::{Harmonic, TrigPoly, Wave};
use crate::algorithms::{crba, lagrange, newton_euler};
use crate::catalogue::Generated;
use crate::catalogue::entries::{coriolis_matrix, gravity, kinetic_energy, mass_matrix, potential_energy};
use crate::catalogue::identifiable::BaseParameters;
use crate::catalogue::model::Model;
use crate::emit::Binding;
use crate::emit::report::short_number;
use crate::model::frames::JointFrames;
use crate::model::parameters::{self, Bodies, Inertial, at};

/// Plain text or LaTeX.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Notation {
    /// Unicode text, as `eomgen equations` prints by default.
    Text,
    /// LaTeX, for `eomgen equations --latex`.
    Latex,
}

struct Writer<'s> {
    symbols: &'s Symbols,
    notation: Notation,
}

impl Notation {
    /// Joint `joint`'s position, velocity or acceleration: `q1`, `qd1`, `qdd1` in text,
    /// `q_{1}`, `\dot{q}_{1}`, `\ddot{q}_{1}` in LaTeX.
    fn joint(self, quantity: Quantity, joint: usize) -> String {
        let j = joint + 1;
        match (self, quantity) {
            (Notation::Text, Quantity::Position) => format!("q{j}"),
            (Notation::Text, Quantity::Velocity) => format!("qd{j}"),
            (Notation::Text, Quantity::Acceleration) => format!("qdd{j}"),
            (Notation::Latex, Quantity::Position) => format!("q_{{{j}}}"),
            (Notation::Latex, Quantity::Velocity) => format!("\\dot{{q}}_{{{j}}}"),
            (Notation::Latex, Quantity::Acceleration) => format!("\\ddot{{q}}_{{{j}}}"),
        }
    }
}

impl Writer<'_> {
    /// `q1 + q2 - 2 q3`.
    fn phase(&self, freq: &[i32]) -> String {
        let mut text = String::new();
        for (j, &k) in freq.iter().enumerate().filter(|&(_, &k)| k != 0) {
            let name = self.notation.joint(Quantity::Position, j);
            let term = if k.abs() == 1 { name } else { format!("{} {name}", k.abs()) };
            if text.is_empty() {
                text = if k < 0 { format!("-{term}") } else { term };
            } else {
                let _ = write!(text, " {} {term}", if k < 0 { "-" } else { "+" });
            }
        }
        text
    }

    fn harmonic(&self, h: &Harmonic) -> String {
        let phase = self.phase(&h.freq);
        match (self.notation, h.wave) {
            (Notation::Text, Wave::Cos) => format!("cos({phase})"),
            (Notation::Text, Wave::Sin) => format!("sin({phase})"),
            (Notation::Latex, Wave::Cos) => format!("\\cos({phase})"),
            (Notation::Latex, Wave::Sin) => format!("\\sin({phase})"),
        }
    }

    fn poly(&self, p: &TrigPoly) -> String {
        let mut text = String::new();
        for (basis, c) in p.terms() {
            let mut factors = Vec::new();
            for &(var, exp) in basis.monomial.factors() {
                let (quantity, joint) = self.symbols.quantity_of(var);
                let name = self.notation.joint(quantity, joint);
                factors.push(match (exp, self.notation) {
                    (1, _) => name,
                    (_, Notation::Text) => format!("{name}^{exp}"),
                    (_, Notation::Latex) => format!("{name}^{{{exp}}}"),
                });
            }
            if !basis.harmonic.is_one() {
                factors.push(self.harmonic(&basis.harmonic));
            }
            let magnitude = short_number(c.abs());
            let body = match (factors.is_empty(), magnitude.as_str()) {
                (true, _) => magnitude,
                (false, "1") => factors.join(" "),
                (false, _) => format!("{magnitude} {}", factors.join(" ")),
            };
            if text.is_empty() {
                text = if c < 0.0 { format!("-{body}") } else { body };
            } else {
                let _ = write!(text, " {} {body}", if c < 0.0 { "-" } else { "+" });
            }
        }
        if text.is_empty() { "0".into() } else { text }
    }

    fn phi(&self, phase: &Option<Phase>) -> String {
        match phase {
            Some(Phase { freq, offset }) => {
                let linear = self.phase(freq);
                match (linear.is_empty(), *offset == 0.0) {
                    (true, _) => short_number(*offset),
                    (false, true) => linear,
                    (false, false) => {
                        format!("{linear} {} {}", if *offset < 0.0 { "-" } else { "+" }, short_number(offset.abs()))
                    }
                }
            }
            None => "atan2(r21, r11)".into(),
        }
    }

    fn line(&self, out: &mut String, name: &str, value: String) {
        match self.notation {
            Notation::Text => {
                let _ = writeln!(out, "  {name} = {value}");
            }
            Notation::Latex => {
                let _ = writeln!(out, "{name} &= {value} \\\\");
            }
        }
    }
}

/// Forward kinematics of the tool, `M`, `C`, `g` and the energies, one line each: in
/// canonical form for the planar API, as the recursion's named steps for the spatial API.
pub fn equations(model: &Model, notation: Notation) -> String {
    let Some(canonical) = &model.canonical else {
        return recursion(model, notation);
    };
    let w = Writer { symbols: &canonical.symbols, notation };
    let n = model.dof();
    let mut out = String::new();
    let name = |text: &str, latex: &str| if notation == Notation::Text { text.to_string() } else { latex.to_string() };
    let index = |symbol: &str, i: usize, j: Option<usize>| match (notation, j) {
        (Notation::Text, None) => format!("{symbol}{}", i + 1),
        (Notation::Text, Some(j)) => format!("{symbol}{}{}{}", i + 1, if n > 9 { "," } else { "" }, j + 1),
        (Notation::Latex, None) => format!("{symbol}_{{{}}}", i + 1),
        (Notation::Latex, Some(j)) => format!("{symbol}_{{{},{}}}", i + 1, j + 1),
    };
    let section = |out: &mut String, title: &str| {
        let _ = match notation {
            Notation::Text => writeln!(out, "{title}"),
            Notation::Latex => writeln!(out, "% {title}"),
        };
    };
    if notation == Notation::Latex {
        out.push_str("\\begin{align*}\n");
    }
    let tool = model.kinematics().tool();
    let m = mass_matrix::closed_form(model);
    let c = coriolis_matrix::closed_form(model);
    let g = gravity::closed_form(model);
    section(&mut out, "Tool frame (base frame; m, rad):");
    w.line(&mut out, "x", w.poly(&tool.origin[0]));
    w.line(&mut out, "y", w.poly(&tool.origin[1]));
    w.line(&mut out, &name("phi", "\\varphi"), w.phi(&tool.phase));
    section(&mut out, "Mass matrix M(q) (symmetric; upper triangle):");
    for (i, row) in m.iter().enumerate() {
        for (j, entry) in row.iter().enumerate().skip(i) {
            w.line(&mut out, &index("M", i, Some(j)), w.poly(entry));
        }
    }
    section(&mut out, "Coriolis matrix C(q, qd) (Christoffel symbols):");
    for (i, row) in c.iter().enumerate() {
        for (j, entry) in row.iter().enumerate() {
            w.line(&mut out, &index("C", i, Some(j)), w.poly(entry));
        }
    }
    section(&mut out, "Gravity g(q) = dV/dq:");
    for (i, entry) in g.iter().enumerate() {
        w.line(&mut out, &index("g", i, None), w.poly(entry));
    }
    section(&mut out, "Energies (J):");
    w.line(&mut out, "T", w.poly(kinetic_energy::closed_form(model)));
    w.line(&mut out, "V", w.poly(potential_energy::closed_form(model)));
    let friction: Vec<String> = model
        .frames
        .joints
        .iter()
        .map(|frame| (frame.index, frame.friction))
        .filter(|(_, f)| f.viscous != 0.0 || f.coulomb != 0.0)
        .map(|(i, f)| format!("joint {}: {} qd + {} sign(qd)", i + 1, short_number(f.viscous), short_number(f.coulomb)))
        .collect();
    if notation == Notation::Latex {
        out.push_str("\\end{align*}\n");
    }
    if !friction.is_empty() {
        let _ = writeln!(out, "Friction: {}", friction.join("; "));
    }
    out
}

/// Each base parameter's name: the standard parameter it keeps, with Khalil's `R` where others
/// are grouped into it (`ZZ1R`).
fn base_name(base: &BaseParameters, b: usize) -> String {
    let kept = parameters::name(base.groups[b][0].0);
    if base.groups[b].len() > 1 { format!("{kept}R") } else { kept }
}

/// The bodies of `dof` joint frames, all zero but standard parameter `p`, which is 1: the
/// column of the dynamics that parameter multiplies.
fn unit_bodies(r: &mut PolyRing, frames: &JointFrames, p: usize) -> Vec<Inertial<crate::algebra::canonical::Poly>> {
    let mut pi = vec![0.0; frames.dof() * parameters::PER_JOINT];
    pi[p] = 1.0;
    let pi: Vec<_> = pi.into_iter().map(|x| r.constant(x)).collect();
    parameters::bodies(r, frames, &pi)
}

/// `(c₁) β₁ + (c₂) β₂ + …`: a sum of base parameters `terms` with their coefficient polynomials.
fn linear_in(w: &Writer, terms: &[(String, TrigPoly)]) -> String {
    let mut text = String::new();
    for (name, coefficient) in terms.iter().filter(|(_, c)| !c.is_zero()) {
        let poly = w.poly(coefficient);
        let single = coefficient.terms().count() == 1;
        let (negative, body) = match (single, poly.strip_prefix('-')) {
            (true, Some(rest)) => (true, rest.to_owned()),
            _ => (false, poly),
        };
        let term = match (single, body.as_str()) {
            (true, "1") => name.clone(),
            (true, _) => format!("{body} {name}"),
            (false, _) => format!("({body}) {name}"),
        };
        text = match (text.is_empty(), negative) {
            (true, false) => term,
            (true, true) => format!("-{term}"),
            (false, false) => format!("{text} + {term}"),
            (false, true) => format!("{text} - {term}"),
        };
    }
    if text.is_empty() { "0".into() } else { text }
}

/// The planar closed forms as sums over the base parameters: for `M`, `C` and `g`, each entry's
/// terms `(b, coefficient)`, base parameter `b` times the canonical form of its regressor column
/// (the algorithms run on the bodies of [`unit_bodies`]); and the friction terms.
struct InBase {
    mass: Vec<Vec<Vec<(usize, TrigPoly)>>>,
    coriolis: Vec<Vec<Vec<(usize, TrigPoly)>>>,
    gravity: Vec<Vec<(usize, TrigPoly)>>,
    /// Base parameter `b` and the velocity factor it multiplies, `qd1` or `sign(qd1)`.
    friction: Vec<(usize, String)>,
}

impl InBase {
    fn derive(model: &Model, symbols: &Symbols, notation: Notation) -> InBase {
        let (frames, n, base) = (&model.frames, model.dof(), model.base());
        let mut r = PolyRing::new(symbols.clone());
        let zero = r.constant(0.0);
        let at_rest = vec![zero; n];
        let mut forms = InBase {
            mass: vec![vec![Vec::new(); n]; n],
            coriolis: vec![vec![Vec::new(); n]; n],
            gravity: vec![Vec::new(); n],
            friction: Vec::new(),
        };
        for (b, p) in base.kept().enumerate() {
            let joint = p / parameters::PER_JOINT;
            let qd = notation.joint(Quantity::Velocity, joint);
            match p % parameters::PER_JOINT {
                at::ARMATURE => forms.mass[joint][joint].push((b, TrigPoly::constant(n, 1.0))),
                at::VISCOUS => forms.friction.push((b, qd)),
                at::COULOMB => forms.friction.push((b, format!("sign({qd})"))),
                _ => {
                    let unit = unit_bodies(&mut r, frames, p);
                    let m = crba::mass_matrix(&mut r, frames, Bodies::Given(&unit));
                    let c = lagrange::coriolis_matrix(&mut r, &m);
                    let given = Bodies::Given(&unit);
                    let g = newton_euler::inverse_dynamics(
                        &mut r,
                        frames,
                        (&at_rest, &at_rest),
                        frames.gravity,
                        None,
                        given,
                    );
                    for i in 0..n {
                        for j in 0..n {
                            forms.mass[i][j].push((b, r.get(m[i][j]).clone()));
                            forms.coriolis[i][j].push((b, r.get(c[i][j]).clone()));
                        }
                        forms.gravity[i].push((b, r.get(g[i]).clone()));
                    }
                }
            }
        }
        forms
    }
}

/// `eomgen equations --symbolic`: the planar closed forms with the base parameters as symbols,
/// as a textbook writes the two-link arm's `M`: each base parameter's combination of standard
/// parameters and value, then `M`, `C` and `g` as sums of them (`InBase`), then friction.
/// `None` for a spatial chain, whose closed forms eomgen does not derive.
pub fn symbolic_equations(model: &Model, notation: Notation) -> Option<String> {
    let canonical = model.canonical.as_ref()?;
    let (n, base) = (model.dof(), model.base());
    let w = Writer { symbols: &canonical.symbols, notation };
    let forms = InBase::derive(model, &canonical.symbols, notation);
    let names: Vec<String> = (0..base.count()).map(|b| base_name(base, b)).collect();
    let values = base.values(&parameters::standard(&model.frames));
    let named = |terms: &[(usize, TrigPoly)]| -> Vec<(String, TrigPoly)> {
        terms.iter().map(|(b, poly)| (names[*b].clone(), poly.clone())).collect()
    };
    let mut out = String::from("Base parameters (each a combination of standard ones; R marks a group):\n");
    for (b, name) in names.iter().enumerate() {
        let grouped = if base.groups[b].len() > 1 { format!(" = {}", base.formula(b)) } else { String::new() };
        let _ = writeln!(out, "  {name}{grouped} = {}", short_number(values[b]));
    }
    let index = |symbol: &str, i: usize, j: Option<usize>| match (notation, j) {
        (Notation::Text, None) => format!("{symbol}{}", i + 1),
        (Notation::Text, Some(j)) => format!("{symbol}{}{}{}", i + 1, if n > 9 { "," } else { "" }, j + 1),
        (Notation::Latex, None) => format!("{symbol}_{{{}}}", i + 1),
        (Notation::Latex, Some(j)) => format!("{symbol}_{{{},{}}}", i + 1, j + 1),
    };
    if notation == Notation::Latex {
        out.push_str("\\begin{align*}\n");
    }
    out.push_str("Mass matrix M(q) (symmetric; upper triangle):\n");
    for i in 0..n {
        for j in i..n {
            w.line(&mut out, &index("M", i, Some(j)), linear_in(&w, &named(&forms.mass[i][j])));
        }
    }
    out.push_str("Coriolis matrix C(q, qd) (Christoffel symbols):\n");
    for i in 0..n {
        for j in 0..n {
            w.line(&mut out, &index("C", i, Some(j)), linear_in(&w, &named(&forms.coriolis[i][j])));
        }
    }
    out.push_str("Gravity g(q):\n");
    for (i, terms) in forms.gravity.iter().enumerate() {
        w.line(&mut out, &index("g", i, None), linear_in(&w, &named(terms)));
    }
    if notation == Notation::Latex {
        out.push_str("\\end{align*}\n");
    }
    let friction: Vec<String> = forms.friction.iter().map(|(b, factor)| format!("{} {factor}", names[*b])).collect();
    let _ = writeln!(out, "Friction: {}", friction.join(" + "));
    Some(out)
}

/// The labels of an entry's outputs in the equations, and which outputs get a line: `h11` …
/// `h34` (the last row of the tool transform is `0 0 0 1`), `m11` … of `M`'s upper triangle,
/// `cm11` … of `C`, `g1` …, `T`, `V`.
fn output_labels(generated: Generated, dof: usize) -> Vec<(usize, String)> {
    let matrix = |prefix: &str, rows: usize, cols: usize, upper: bool| {
        (0..rows)
            .flat_map(|i| (0..cols).map(move |j| (i, j)))
            .filter(|&(i, j)| !upper || j >= i)
            .map(|(i, j)| (i * cols + j, indexed(prefix, &[i, j])))
            .collect()
    };
    match generated {
        Generated::ToolTransform => matrix("h", 3, 4, false),
        Generated::MassMatrix => matrix("m", dof, dof, true),
        Generated::CoriolisMatrix => matrix("cm", dof, dof, false),
        Generated::Gravity => (0..dof).map(|i| (i, indexed("g", &[i]))).collect(),
        Generated::KineticEnergy => vec![(0, "T".to_owned())],
        Generated::PotentialEnergy => vec![(0, "V".to_owned())],
        Generated::ToolPose
        | Generated::LinkPoses
        | Generated::Jacobian
        | Generated::JacobianDotQd
        | Generated::Coriolis
        | Generated::InverseDynamics
        | Generated::InverseDynamicsLoaded
        | Generated::InverseDynamicsDerivatives
        | Generated::ForwardDynamics
        | Generated::ForwardDynamicsDerivatives
        | Generated::JointWrenches
        | Generated::JointWrenchesLoaded
        | Generated::StandardParameters
        | Generated::Regressor
        | Generated::BaseParameters
        | Generated::BaseRegressor
        | Generated::InverseDynamicsWith
        | Generated::MassMatrixWith
        | Generated::ForwardDynamicsWith => Vec::new(),
    }
}

/// The spatial API's equations: the tool transform, `M`, `C`, `g` and the energies as the
/// generated code computes them, each named intermediate on a line of its own (joint sines and
/// cosines `c1`, `s1`, harmonics `c12`, frame quantities `rot3_12`, `mc3`, subexpressions used
/// twice `t1`, …), then every output that is not itself one of those lines (`m66 = ic6_33`), so
/// that an entry of a 7-joint arm reads as short lines rather than thousands of terms.
fn recursion(model: &Model, notation: Notation) -> String {
    let mut out = String::new();
    if notation == Notation::Latex {
        out.push_str("\\begin{align*}\n");
    }
    for (generated, title) in [
        (Generated::ToolTransform, "Tool transform 0T_tool (row-major, the last row 0 0 0 1; m):"),
        (Generated::MassMatrix, "Mass matrix M(q), armature included (symmetric; upper triangle):"),
        (Generated::CoriolisMatrix, "Coriolis matrix C(q, qd) (Christoffel symbols):"),
        (Generated::Gravity, "Gravity g(q):"),
        (Generated::KineticEnergy, "Kinetic energy T (J):"),
        (Generated::PotentialEnergy, "Potential energy V (J):"),
    ] {
        let function = generated.lower(model);
        let _ = match notation {
            Notation::Text => writeln!(out, "{title}"),
            Notation::Latex => writeln!(out, "% {title}"),
        };
        let reachable = function.graph.reachable(&function.outputs);
        let bound = crate::emit::bindings(&function, &reachable, &std::collections::BTreeSet::new());
        let render = GraphText { graph: &function.graph, bound: &bound, notation };
        let mut line = |name: &str, value: String| {
            let _ = match notation {
                Notation::Text => writeln!(out, "  {name} = {value}"),
                Notation::Latex => writeln!(out, "{} &= {value} \\\\", render.name(name)),
            };
        };
        for &id in &reachable {
            if let Some(binding) = bound.get(&id) {
                // A negated binding holds `−x` for its node `x`.
                let definition = render.definition(id);
                let value = if binding.negated { format!("-({definition})") } else { definition };
                line(&binding.name, value);
            }
        }
        for (k, label) in output_labels(generated, model.dof()) {
            let id = function.outputs[k];
            if bound.get(&id).is_none_or(|binding| binding.name != label || binding.negated) {
                line(&label, render.expr(id).0);
            }
        }
    }
    if notation == Notation::Latex {
        out.push_str("\\end{align*}\n");
    }
    out
}

/// A graph's nodes as text or LaTeX, bound nodes by their names.
struct GraphText<'g> {
    graph: &'g Graph,
    bound: &'g BTreeMap<Id, Binding>,
    notation: Notation,
}

impl GraphText<'_> {
    /// `m11` as `m_{11}` in LaTeX, and a name with underscores (`rot3_12`, `dm12_dq3`) upright,
    /// `\mathrm{rot3\_12}`.
    fn name(&self, name: &str) -> String {
        match (self.notation, name.find(|c: char| c.is_ascii_digit())) {
            (Notation::Latex, _) if name.contains('_') => format!("\\mathrm{{{}}}", name.replace('_', "\\_")),
            (Notation::Latex, Some(at)) => format!("{}_{{{}}}", &name[..at], &name[at..]),
            _ => name.to_owned(),
        }
    }

    fn definition(&self, id: Id) -> String {
        match self.graph.node(id) {
            Node::Cos(j) => self.call("cos", &self.input(Arg::Q, *j)),
            Node::Sin(j) => self.call("sin", &self.input(Arg::Q, *j)),
            _ => self.inline(id).0,
        }
    }

    fn call(&self, function: &str, argument: &str) -> String {
        match self.notation {
            Notation::Text => format!("{function}({argument})"),
            Notation::Latex => format!("\\{function}({argument})"),
        }
    }

    fn input(&self, arg: Arg, index: usize) -> String {
        let quantity = match arg {
            Arg::Q => Quantity::Position,
            Arg::Qd => Quantity::Velocity,
            Arg::Qdd => Quantity::Acceleration,
            Arg::Tau => return format!("tau{}", index + 1),
            Arg::Direction => {
                return match self.notation {
                    Notation::Text => format!("direction{}", index + 1),
                    Notation::Latex => format!("\\delta_{{{}}}", index + 1),
                };
            }
            Arg::Parameters => return crate::model::parameters::name(index),
            Arg::ToolWrench => {
                let (kind, axis) = (["f", "m"][index / 3], ["x", "y", "z"][index % 3]);
                return match self.notation {
                    Notation::Text => format!("{kind}{axis}"),
                    Notation::Latex => format!("{kind}_{{{axis}}}"),
                };
            }
        };
        self.notation.joint(quantity, index)
    }

    /// The expression and whether it is a sum (for parentheses).
    fn expr(&self, id: Id) -> (String, bool) {
        match self.bound.get(&id) {
            Some(Binding { name, negated: false }) => (self.name(name), false),
            Some(Binding { name, negated: true }) => (format!("-{}", self.name(name)), false),
            None => self.inline(id),
        }
    }

    fn inline(&self, id: Id) -> (String, bool) {
        let times = if self.notation == Notation::Text { " * " } else { " \\, " };
        match self.graph.node(id) {
            Node::Const(bits) => (short_number(f64::from_bits(*bits)), false),
            Node::Input(arg, i) => (self.input(*arg, *i), false),
            Node::Cos(_) | Node::Sin(_) => (self.definition(id), false),
            Node::Add(ops) => {
                let mut text = String::new();
                for (k, &op) in ops.iter().enumerate() {
                    let (term, _) = self.expr(op);
                    match term.strip_prefix('-') {
                        Some(rest) => text += &format!("{}{rest}", if k == 0 { "-" } else { " - " }),
                        None if k == 0 => text += &term,
                        None => text += &format!(" + {term}"),
                    }
                }
                (text, true)
            }
            Node::Mul(ops) => {
                // A negated factor's sign goes to the front: `-0.08 * h33`, not `0.08 * -h33`.
                let mut negative = false;
                let factors: Vec<String> = ops
                    .iter()
                    .map(|&op| match self.expr(op) {
                        (text, true) => format!("({text})"),
                        (text, false) => match text.strip_prefix('-') {
                            Some(rest) => {
                                negative = !negative;
                                rest.to_owned()
                            }
                            None => text,
                        },
                    })
                    .collect();
                let sign = if negative { "-" } else { "" };
                (format!("{sign}{}", factors.join(times)), false)
            }
            Node::Neg(a) => match self.expr(*a) {
                (text, true) => (format!("-({text})"), false),
                // `−(−x)` is `x`.
                (text, false) => match text.strip_prefix('-') {
                    Some(rest) => (rest.to_owned(), false),
                    None => (format!("-{text}"), false),
                },
            },
            Node::Div(a, b) => {
                let (a, b) = (self.expr(*a), self.expr(*b));
                let wrap = |(text, sum): (String, bool)| if sum { format!("({text})") } else { text };
                (format!("{} / {}", wrap(a), wrap(b)), false)
            }
            Node::Sign(a) => (self.call("sign", &self.expr(*a).0), false),
            Node::Atan2(y, x) => (format!("atan2({}, {})", self.expr(*y).0, self.expr(*x).0), false),
            // The value along the `k`th unit direction.
            Node::At(x, k) => {
                let (text, sum) = self.expr(*x);
                let text = if sum { format!("({text})") } else { text };
                match self.notation {
                    Notation::Text => (format!("{text}(e{})", k + 1), false),
                    Notation::Latex => (format!("{text}(e_{{{}}})", k + 1), false),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithms::fixtures::two_link;
    use eomgen_runtime::chain::Convention;

    /// Summed with the base parameters' values, the symbolic `M` and `g` are the Lagrange
    /// derivation's (armature included), term for term.
    #[test]
    fn the_symbolic_forms_with_the_base_values_are_the_equations() {
        let fixtures = [two_link(Convention::Standard).0, two_link(Convention::Modified).0].map(|c| Model::derive(&c));
        let planar = bundled().into_iter().map(|(_, model, _)| model).filter(|model| model.canonical.is_some());
        for (name, model) in
            fixtures.into_iter().map(|m| ("two_link".to_owned(), m)).chain(planar.map(|m| ("bundled".to_owned(), m)))
        {
            let canonical = model.canonical.as_ref().expect("planar");
            let forms = InBase::derive(&model, &canonical.symbols, Notation::Text);
            let values = model.base().values(&parameters::standard(&model.frames));
            let summed = |terms: &[(usize, TrigPoly)]| {
                let mut sum = TrigPoly::zero(model.dof());
                for (b, poly) in terms {
                    sum.add_assign_scaled(poly, values[*b]);
                }
                sum
            };
            let (m, g) = (mass_matrix::closed_form(&model), gravity::closed_form(&model));
            let mut worst: f64 = 0.0;
            let mut largest: f64 = 0.0;
            let pairs = forms.mass.iter().flatten().zip(m.iter().flatten());
            for (form, closed) in pairs.chain(forms.gravity.iter().zip(g.iter())) {
                let difference = summed(form).sub(closed);
                worst = difference.terms().fold(worst, |w, (_, c)| w.max(c.abs()));
                largest = closed.terms().fold(largest, |l, (_, c)| l.max(c.abs()));
            }
            println!("{name}: worst coefficient difference {worst:.1e} of {largest:.1e}");
            assert!(worst <= 1e-10 * largest, "{name}: {worst:e} against {largest:e}");
        }
    }

    /// Every bundled robot's equations, in text and in LaTeX.
    fn bundled() -> Vec<(String, Model, [String; 2])> {
        let robots = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots");
        let mut paths: Vec<_> =
            std::fs::read_dir(&robots).expect("robots/").map(|e| e.expect("entry").path()).collect();
        paths.sort();
        paths
            .into_iter()
            .filter(|path| path.extension().is_some_and(|ext| ext == "toml"))
            .map(|path| {
                let chain = crate::load(&path).unwrap_or_else(|e| panic!("{e}"));
                let model = Model::derive(&chain);
                let texts = [Notation::Text, Notation::Latex].map(|notation| equations(&model, notation));
                (chain.name, model, texts)
            })
            .collect()
    }

    #[test]
    fn every_output_of_every_printed_entry_has_a_line_on_every_bundled_robot() {
        for (robot, model, [text, _]) in bundled() {
            let n = model.dof();
            let labels: Vec<String> = match model.canonical {
                Some(_) => {
                    let matrix = |symbol: &'static str, upper: bool| {
                        (0..n)
                            .flat_map(move |i| (0..n).map(move |j| (i, j)))
                            .filter(move |&(i, j)| !upper || j >= i)
                            .map(move |(i, j)| format!("{symbol}{}{}{}", i + 1, if n > 9 { "," } else { "" }, j + 1))
                    };
                    let mut labels: Vec<String> = ["x", "y", "phi", "T", "V"].map(str::to_owned).into();
                    labels.extend(matrix("M", true).chain(matrix("C", false)));
                    labels.extend((1..=n).map(|i| format!("g{i}")));
                    labels
                }
                None => [
                    Generated::ToolTransform,
                    Generated::MassMatrix,
                    Generated::CoriolisMatrix,
                    Generated::Gravity,
                    Generated::KineticEnergy,
                    Generated::PotentialEnergy,
                ]
                .into_iter()
                .flat_map(|entry| output_labels(entry, n).into_iter().map(|(_, label)| label))
                .collect(),
            };
            for label in labels {
                assert!(text.contains(&format!("\n  {label} = ")), "{robot}: no line for `{label}`:\n{text}");
            }
        }
    }

    #[test]
    fn the_equations_have_no_double_signs_and_the_latex_balances() {
        for (robot, _, [text, latex]) in bundled() {
            for glitch in ["--", "+ -", "* -", "\\, -"] {
                assert!(!text.contains(glitch) && !latex.contains(glitch), "{robot}: `{glitch}` in the equations");
            }
            let mut depth = 0i64;
            for c in latex.chars() {
                depth += match c {
                    '{' => 1,
                    '}' => -1,
                    _ => 0,
                };
                assert!(depth >= 0, "{robot}: a `}}` closes nothing");
            }
            assert_eq!(depth, 0, "{robot}: unbalanced braces in the LaTeX");
            assert_eq!(latex.matches("\\begin{align*}").count(), latex.matches("\\end{align*}").count(), "{robot}");
            assert!(!latex.contains("_{1}]") && !latex.contains("[_"), "{robot}: an array index in a subscript");
        }
    }
}
