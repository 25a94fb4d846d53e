//! Joint kinds as models: what a joint's variable means, how it moves the frame after it, and
//! the direction it moves it in (its motion subspace). This is the one place that tells a
//! revolute joint from a prismatic or a helical one; the algorithms ask the joint.

use eomgen_runtime::chain::Variable;

use crate::algebra::Ring;
use crate::algebra::canonical::Quantity;
use crate::algebra::vector::{Linear, Pose};

/// The motion subspace of a one-degree-of-freedom joint about or along its frame's z axis: the
/// frame's angular and linear velocity, in its own axes, per unit of joint velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Subspace {
    /// rad/s per unit rate.
    pub angular: [f64; 3],
    /// m/s per unit rate.
    pub linear: [f64; 3],
}

impl Subspace {
    /// Whether the joint turns the frame (its angular part is not zero).
    pub fn turns(&self) -> bool {
        self.angular != [0.0; 3]
    }

    /// Whether the joint slides the frame (its linear part is not zero).
    pub fn slides(&self) -> bool {
        self.linear != [0.0; 3]
    }
}

/// A joint's model: its variable and how that variable moves the frame after it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointModel {
    variable: Variable,
}

impl JointModel {
    /// The model of a joint whose variable is `variable`.
    pub fn new(variable: Variable) -> JointModel {
        JointModel { variable }
    }

    /// What the joint's variable is (an angle in rad, a displacement in m).
    pub fn variable(self) -> Variable {
        self.variable
    }

    /// The motion `q[joint] + offset` makes: `Rz(q + θ₀)`, `Tz(q + d₀)` or, helical,
    /// `Rz(q + θ₀) Tz(pitch · q)`.
    pub fn motion<R: Ring>(self, r: &mut R, joint: usize, offset: f64) -> Pose<R::E> {
        let identity = r.identity();
        match self.variable {
            Variable::Angle => {
                let cs = r.joint_cos_sin(joint, offset);
                Pose { rotation: r.rot_z(cs), origin: identity.origin }
            }
            Variable::Screw { pitch } => {
                let cs = r.joint_cos_sin(joint, offset);
                let q = r.input(Quantity::Position, joint);
                let lead = r.constant(pitch);
                let advance = r.mul(&[lead, q]);
                let zero = r.constant(0.0);
                Pose { rotation: r.rot_z(cs), origin: [zero, zero, advance] }
            }
            Variable::Displacement => {
                let q = r.input(Quantity::Position, joint);
                let d0 = r.constant(offset);
                let d = r.add(&[q, d0]);
                let zero = r.constant(0.0);
                Pose { rotation: identity.rotation, origin: [zero, zero, d] }
            }
        }
    }

    /// The joint's motion subspace, in the axes of the frame after it.
    pub fn subspace(self) -> Subspace {
        const Z: [f64; 3] = [0.0, 0.0, 1.0];
        match self.variable {
            Variable::Angle => Subspace { angular: Z, linear: [0.0; 3] },
            Variable::Displacement => Subspace { angular: [0.0; 3], linear: Z },
            Variable::Screw { pitch } => Subspace { angular: Z, linear: Z.map(|z| z * pitch) },
        }
    }
}
