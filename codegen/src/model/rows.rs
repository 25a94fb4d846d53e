//! The rows front-end: a validated [`Chain`] (DH rows in its convention, origin rows as a URDF
//! joint places its frame) reduced to its [`JointFrames`]. The only place in the generator that
//! reads a chain's rows; it reads them as their factors ([`Row::factors`]), so it never asks
//! which kind of row it has.
//!
//! [`Row::factors`]: eomgen_runtime::chain::Row::factors

use eomgen_runtime::chain::{Chain, Factor, cos_sin_snapped};
use eomgen_runtime::stress::RootSection;

use super::frames::{Attached, JointFrame, JointFrames, Names, Rigid};
use super::joint::JointModel;

impl From<Factor> for Rigid {
    /// One factor of a row, at its constant, as a transform.
    fn from(factor: Factor) -> Rigid {
        let rotation = |axis_x: bool, angle: f64| {
            let (c, s) = cos_sin_snapped(angle);
            if axis_x {
                [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
            } else {
                [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
            }
        };
        match factor {
            Factor::RotX(angle) => Rigid { rotation: rotation(true, angle), ..Rigid::IDENTITY },
            Factor::RotZ(angle) => Rigid { rotation: rotation(false, angle), ..Rigid::IDENTITY },
            Factor::TransX(a) => Rigid { translation: [a, 0.0, 0.0], ..Rigid::IDENTITY },
            Factor::TransZ(d) => Rigid { translation: [0.0, 0.0, d], ..Rigid::IDENTITY },
            Factor::Rotation(rotation) => Rigid { rotation, ..Rigid::IDENTITY },
            Factor::Translation(translation) => Rigid { translation, ..Rigid::IDENTITY },
        }
    }
}

impl JointFrames {
    /// Reduces a valid chain: each row's factors ([`eomgen_runtime::chain::Row::factors`]) in
    /// order, the moving one starting a joint frame, the constant ones composed into the
    /// placements; each row's body carried into the joint frame it rides on.
    pub fn from_rows(chain: &Chain) -> JointFrames {
        let mut joints: Vec<JointFrame> = Vec::new();
        let mut rows = Vec::with_capacity(chain.rows.len());
        let mut base_body = None;
        let mut since_joint = Rigid::IDENTITY;
        for (row, index) in chain.rows.iter().zip(chain.joint_indices()) {
            let (factors, moving) = row.factors(chain.convention);
            for (k, &f) in factors.iter().enumerate() {
                if Some(k) == moving
                    && let (Some(index), Some(variable)) = (index, row.kind.variable())
                {
                    // The constant the variable adds to: θ or d of a DH row, 0 for an origin row.
                    let offset = match f {
                        Factor::RotZ(offset) | Factor::TransZ(offset) => offset,
                        _ => unreachable!("Row::factors moves a RotZ or a TransZ, not {f:?}"),
                    };
                    let joint = JointModel::new(variable);
                    // The row's own frame, where it is on the joint: the factors after this one.
                    let report = if row.frame_at_joint(chain.convention) {
                        factors[k + 1..].iter().fold(Rigid::IDENTITY, |at, &f| at.then(&Rigid::from(f)))
                    } else {
                        Rigid::IDENTITY
                    };
                    joints.push(JointFrame {
                        index,
                        joint,
                        offset,
                        placement: since_joint,
                        body: None,
                        friction: row.friction,
                        armature: row.armature,
                        root: None,
                        report,
                    });
                    since_joint = Rigid::IDENTITY;
                } else {
                    since_joint = since_joint.then(&Rigid::from(f));
                }
            }
            let on = joints.len().checked_sub(1);
            rows.push(Attached { on, placement: since_joint });
            // A joint's own row's link starts at the joint: its shape's root is the section the
            // joint's wrench enters.
            if let (Some(_), Some(j), Some(placed)) = (index, on, &row.shape) {
                let in_report = joints[j].report.inverse().then(&since_joint);
                joints[j].root = RootSection::of(placed, in_report.translation, in_report.rotation);
            }
            if let Some(link) = &row.link {
                let body = since_joint.carry(link);
                let slot = match on {
                    Some(j) => &mut joints[j].body,
                    None => &mut base_body,
                };
                *slot = Some(slot.as_ref().map_or(body, |other| other.combine(&body)));
            }
        }
        let names = Names {
            joints: chain.joint_names(),
            links: (0..chain.rows.len()).map(|row| chain.link_name(row)).collect(),
        };
        JointFrames { joints, rows, base_body, gravity: chain.gravity, names }
    }
}
