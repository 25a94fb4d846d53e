//! Derivation: a validated [`Chain`] in, every kinematic and dynamic quantity out, each in the
//! canonical form of [`crate::poly`]. Nothing here is numeric beyond the chain's constants.
//!
//! Joint variable `j` (0-based, row order, fixed rows skipped) appears as the angle `θⱼ` when
//! its row is revolute and as the polynomial variable `qⱼ` when prismatic; `q̇ⱼ` and `q̈ⱼ` are
//! polynomial variables too (see [`Symbols`]).

mod kinematics;
mod lagrange;

use eomgen_runtime::chain::{Chain, Friction, JointKind};

use crate::poly::{TrigPoly, Var};

pub use kinematics::{Frame, Phase, constant_cos_sin};

/// Where each joint's position, velocity and acceleration live in a [`TrigPoly`].
///
/// Angles are indexed by joint (an angle of a prismatic joint never occurs); variables are
/// `q` (prismatic positions) at `j`, `q̇` at `dof + j`, `q̈` at `2 dof + j`.
#[derive(Clone, Debug, PartialEq)]
pub struct Symbols {
    pub kinds: Vec<JointKind>,
}

/// The three kinds of joint quantity a polynomial variable stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    Position,
    Velocity,
    Acceleration,
}

impl Symbols {
    pub fn new(chain: &Chain) -> Symbols {
        let kinds = chain.rows.iter().map(|row| row.kind).filter(|&k| k != JointKind::Fixed);
        Symbols { kinds: kinds.collect() }
    }

    pub fn dof(&self) -> usize {
        self.kinds.len()
    }

    /// The variable of joint `joint`'s `quantity`.
    pub fn var(&self, quantity: Quantity, joint: usize) -> Var {
        let block = match quantity {
            Quantity::Position => 0,
            Quantity::Velocity => 1,
            Quantity::Acceleration => 2,
        };
        Var::try_from(block * self.dof() + joint).expect("chains are bounded far below 2¹⁶ / 3 joints")
    }

    /// What a variable stands for: `(quantity, joint)`.
    pub fn quantity_of(&self, var: Var) -> (Quantity, usize) {
        let (block, joint) = (usize::from(var) / self.dof(), usize::from(var) % self.dof());
        let quantity = match block {
            0 => Quantity::Position,
            1 => Quantity::Velocity,
            _ => Quantity::Acceleration,
        };
        (quantity, joint)
    }

    /// Joint `joint`'s position as a polynomial: `θⱼ` is not one (it enters through cos and
    /// sin), so this is only for prismatic joints.
    pub fn prismatic_position(&self, joint: usize) -> TrigPoly {
        TrigPoly::var(self.dof(), self.var(Quantity::Position, joint))
    }

    /// `q̇ⱼ` or `q̈ⱼ`.
    pub fn rate(&self, quantity: Quantity, joint: usize) -> TrigPoly {
        TrigPoly::var(self.dof(), self.var(quantity, joint))
    }

    /// `∂f/∂qⱼ`, through the angle or the variable as the joint's kind says.
    pub fn d_position(&self, f: &TrigPoly, joint: usize) -> TrigPoly {
        match self.kinds[joint] {
            JointKind::Revolute => f.d_angle(joint),
            _ => f.d_var(self.var(Quantity::Position, joint)),
        }
    }
}

/// Everything derived for one chain, in canonical form.
#[derive(Clone, Debug)]
pub struct Model {
    pub chain: Chain,
    pub symbols: Symbols,
    /// The frame after each row, in the base frame.
    pub frames: Vec<Frame>,
    /// Tool-frame planar Jacobian: rows `vx`, `vy`, `ωz`, one column per joint.
    pub jacobian: [Vec<TrigPoly>; 3],
    /// `M(q)`, armature included; symmetric.
    pub mass_matrix: Vec<Vec<TrigPoly>>,
    /// `C(q, q̇)` from Christoffel symbols of the first kind.
    pub coriolis_matrix: Vec<Vec<TrigPoly>>,
    /// `C(q, q̇) q̇`.
    pub coriolis: Vec<TrigPoly>,
    /// `g(q) = ∂V/∂q`.
    pub gravity: Vec<TrigPoly>,
    pub kinetic_energy: TrigPoly,
    pub potential_energy: TrigPoly,
    /// Per joint; Coulomb friction (a sign function) stays outside the polynomial form.
    pub friction: Vec<Friction>,
}

impl Model {
    /// Derives every quantity of `chain`, which must be valid (see [`crate::description`]).
    pub fn derive(chain: &Chain) -> Model {
        let symbols = Symbols::new(chain);
        let frames = kinematics::frames(chain, &symbols);
        let jacobian = kinematics::tool_jacobian(chain, &symbols, &frames);
        let dynamics = lagrange::Dynamics::derive(chain, &symbols, &frames);
        let friction = chain.rows.iter().filter(|row| row.kind != JointKind::Fixed);
        Model {
            frames,
            jacobian,
            mass_matrix: dynamics.mass_matrix,
            coriolis_matrix: dynamics.coriolis_matrix,
            coriolis: dynamics.coriolis,
            gravity: dynamics.gravity,
            kinetic_energy: dynamics.kinetic_energy,
            potential_energy: dynamics.potential_energy,
            friction: friction.map(|row| row.friction).collect(),
            symbols,
            chain: chain.clone(),
        }
    }

    pub fn dof(&self) -> usize {
        self.symbols.dof()
    }

    /// The tool frame (the frame after the last row).
    pub fn tool(&self) -> &Frame {
        self.frames.last().expect("a valid chain has at least one row")
    }
}
