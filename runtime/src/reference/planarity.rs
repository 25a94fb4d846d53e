//! Whether a chain moves in the base frame's x–y plane.

use std::f64::consts::PI;
use std::fmt;

use nalgebra::Vector3;

use super::kinematics::row_poses;
use crate::chain::{Chain, JointKind, Variable};

/// How far (as a component of the unit axis) a joint axis may leave its planar direction.
const TOLERANCE: f64 = 1e-9;

/// The number of generic configurations tried besides `q = 0`.
const GENERIC_CONFIGURATIONS: usize = 8;

/// The first row whose joint moves the chain out of the base x–y plane: why the chain is
/// spatial. Information for a spatial chain (`eomgen check` prints it), an error only where a
/// planar chain is required.
///
/// Its message counts rows from 1, as a reader of the description does:
/// `row 2 (revolute) makes the chain spatial: its axis tilts out of the base z direction, …`.
#[derive(Clone, Debug, PartialEq)]
pub struct NotPlanar {
    /// The row's 0-based index in [`Chain::rows`].
    pub row: usize,
    /// Revolute, prismatic or helical (a fixed row never breaks planarity).
    pub kind: JointKind,
    /// Why the row's joint leaves the plane: a clause that reads on its own.
    pub reason: &'static str,
    /// What to check if the chain was meant to be planar, for where planar was asked for (the
    /// message, [`fmt::Display`], leaves it out: a spatial chain needs no advice).
    pub advice: &'static str,
    /// The offending joint axis, a unit vector in the base frame, at the first test
    /// configuration where it is out of place.
    pub axis: [f64; 3],
}

impl fmt::Display for NotPlanar {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [x, y, z] = self.axis;
        let kind = self.kind.name();
        // `+ 0.0` turns −0 into 0.
        let [x, y, z] = [x + 0.0, y + 0.0, z + 0.0];
        write!(
            f,
            "row {} ({kind}) makes the chain spatial: {} (its axis is [{x:.3}, {y:.3}, {z:.3}] in the base frame)",
            self.row + 1,
            self.reason
        )
    }
}

impl std::error::Error for NotPlanar {}

/// `Ok` if `chain` moves in the base x–y plane: every revolute axis stays parallel to base z
/// and every prismatic axis perpendicular to it, in every configuration (so no helical joint
/// can be on it). Otherwise the first
/// row that breaks this, which makes the chain spatial.
///
/// Checked numerically, to 1e-9, at `q = 0` and at eight fixed generic configurations.
pub fn check_planar(chain: &Chain) -> Result<(), NotPlanar> {
    let poses: Vec<_> = test_configurations(chain.dof()).map(|q| row_poses(chain, &q)).collect();
    for joint in chain.joints() {
        let (reason, advice, out_of_place): (_, _, fn(&Vector3<f64>) -> bool) = match joint.variable {
            Variable::Angle => (
                "its axis tilts out of the base z direction, to which a planar chain's revolute \
                 axes stay parallel",
                "to keep the chain planar, check the alphas up to this row (0 and π keep z, ±π/2 \
                 turn it into the plane)",
                |axis| axis.x.hypot(axis.y) > TOLERANCE,
            ),
            Variable::Displacement => (
                "its axis leaves the base x–y plane, in which a planar chain's prismatic axes stay",
                "to keep the chain planar, check the alphas up to this row (a ±π/2 alpha turns z \
                 into the plane)",
                |axis| axis.z.abs() > TOLERANCE,
            ),
            Variable::Screw { .. } => (
                "it turns about its axis and slides along it, and a planar chain's axes of \
                 turning stay along base z while its axes of sliding stay across it",
                "a helical joint cannot be planar: to keep the chain planar, make it revolute or \
                 prismatic",
                |_| true,
            ),
        };
        let mut axes = poses.iter().map(|at_q| at_q[joint.row_index].joint_frame.rotation * Vector3::z());
        if let Some(axis) = axes.find(out_of_place) {
            return Err(NotPlanar { row: joint.row_index, kind: joint.row.kind, reason, advice, axis: axis.into() });
        }
    }
    Ok(())
}

/// `q = 0`, then generic configurations from a Weyl sequence in (−π, π): deterministic and
/// free of the special angles (0, ±π/2, π) at which a tilted axis could line up by chance.
fn test_configurations(dof: usize) -> impl Iterator<Item = Vec<f64>> {
    const GOLDEN: f64 = 0.618_033_988_749_894_9;
    let zero = std::iter::once(vec![0.0; dof]);
    let generic = (1..=GENERIC_CONFIGURATIONS)
        .map(move |c| (0..dof).map(|k| PI * (2.0 * ((c * dof + k) as f64 * GOLDEN).fract() - 1.0)).collect());
    zero.chain(generic)
}
