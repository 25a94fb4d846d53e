//! The algebras the algorithms run on. Every algorithm of [`crate::algorithms`] is written once,
//! generic over a [`Ring`]: its elements are `Copy` handles, so the same code builds
//!
//! - the **expression graph** ([`graph::Graph`], through [`GraphRing`]): hash-consed nodes, constants
//!   folded, what emission renders and the symbolic evaluator interprets; and
//! - the **canonical form** ([`poly::TrigPoly`], through [`canonical::PolyRing`]): trigonometric
//!   polynomials whose every expression has one spelling, so a planar chain's mass matrix comes
//!   out in the closed form a textbook prints; lowered into the graph afterwards.
//!
//! [`vector`] adds the 3-vector and 3×3-matrix operations the algorithms are written in, for
//! every ring.

pub mod canonical;
mod derivative;
pub mod graph;
pub mod poly;
mod splice;
pub mod tape;
pub mod vector;

use eomgen_runtime::chain::cos_sin_snapped;

use crate::algebra::canonical::Quantity;
use crate::algebra::graph::{Arg, Graph, Id};

/// A commutative ring of expressions in the joint variables, with the joint functions the
/// algorithms need. Elements are handles into the ring (`Copy`), so formulas read as on paper.
pub trait Ring {
    /// An element: a handle the ring resolves.
    type E: Copy + std::fmt::Debug;

    /// The constant `value`.
    fn constant(&mut self, value: f64) -> Self::E;
    /// The value of `e` if it is a constant.
    fn as_constant(&self, e: Self::E) -> Option<f64>;
    /// `Σ terms` (zero when empty).
    fn add(&mut self, terms: &[Self::E]) -> Self::E;
    /// `Π factors` (one when empty).
    fn mul(&mut self, factors: &[Self::E]) -> Self::E;
    /// `−a`.
    fn neg(&mut self, a: Self::E) -> Self::E;
    /// `a − b`.
    fn sub(&mut self, a: Self::E, b: Self::E) -> Self::E {
        let minus_b = self.neg(b);
        self.add(&[a, minus_b])
    }
    /// Joint `joint`'s position (a prismatic joint's displacement), velocity or acceleration.
    fn input(&mut self, quantity: Quantity, joint: usize) -> Self::E;
    /// `(cos, sin)` of joint `joint`'s angle plus the constant `offset`.
    fn joint_cos_sin(&mut self, joint: usize, offset: f64) -> (Self::E, Self::E);
    /// `∂y/∂q_joint` for each `y` of `outputs`, through the joint's angle or displacement.
    fn d_position(&mut self, outputs: &[Self::E], joint: usize) -> Vec<Self::E>;
    /// Gives `e` a name a reader of the emitted code sees (the graph keeps the first name a node
    /// is given; the canonical form has no use for names).
    fn name(&mut self, e: Self::E, name: impl FnOnce() -> String) -> Self::E;
}

/// The expression graph as a [`Ring`].
pub struct GraphRing<'g> {
    /// The graph the nodes live in.
    pub g: &'g mut Graph,
    /// The number of joint variables (the length of a harmonic's frequency vector).
    pub dof: usize,
}

impl Ring for GraphRing<'_> {
    type E = Id;

    fn constant(&mut self, value: f64) -> Id {
        self.g.constant(value)
    }

    fn as_constant(&self, e: Id) -> Option<f64> {
        self.g.as_constant(e)
    }

    fn add(&mut self, terms: &[Id]) -> Id {
        self.g.add(terms)
    }

    fn mul(&mut self, factors: &[Id]) -> Id {
        self.g.mul(factors)
    }

    fn neg(&mut self, a: Id) -> Id {
        self.g.neg(a)
    }

    fn sub(&mut self, a: Id, b: Id) -> Id {
        self.g.sub(a, b)
    }

    fn input(&mut self, quantity: Quantity, joint: usize) -> Id {
        let arg = match quantity {
            Quantity::Position => Arg::Q,
            Quantity::Velocity => Arg::Qd,
            Quantity::Acceleration => Arg::Qdd,
        };
        self.g.input(arg, joint)
    }

    /// By the addition formulas when there is an offset (snapped to exact values at multiples
    /// of π/2, where the products fold away).
    fn joint_cos_sin(&mut self, joint: usize, offset: f64) -> (Id, Id) {
        let g = &mut *self.g;
        let mut freq = vec![0; self.dof];
        freq[joint] = 1;
        let (c, s) = g.harmonic(&freq);
        let (co, so) = cos_sin_snapped(offset);
        if (co, so) == (1.0, 0.0) {
            return (c, s);
        }
        let (kc, ks) = (g.constant(co), g.constant(so));
        let (c_co, s_so, s_co, c_so) = (g.mul(&[c, kc]), g.mul(&[s, ks]), g.mul(&[s, kc]), g.mul(&[c, ks]));
        (g.sub(c_co, s_so), g.add(&[s_co, c_so]))
    }

    fn d_position(&mut self, outputs: &[Id], joint: usize) -> Vec<Id> {
        self.g.derivative(outputs, (Arg::Q, joint))
    }

    fn name(&mut self, e: Id, name: impl FnOnce() -> String) -> Id {
        self.g.name(e, name)
    }
}
