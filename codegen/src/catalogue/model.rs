//! What the catalogue lowers for one chain: its model (the joint frames, from any front-end) and
//! interface, and, where the closed forms stay small, its equations derived in canonical form by
//! the algorithms run on the canonical ring.

use std::sync::OnceLock;

use eomgen_runtime::chain::{Api, Chain};

use super::Generated;
use super::identifiable::{self, BaseParameters};

use crate::algebra::canonical::{Phase, PolyRing, Symbols};
use crate::algebra::poly::TrigPoly;
use crate::algebra::vector::Pose;
use crate::algorithms::kinematics;
use crate::model::frames::JointFrames;

/// Everything the catalogue lowers for one chain.
#[derive(Clone, Debug)]
pub struct Model {
    /// The interface its module has.
    pub api: Api,
    /// The chain as joint frames: all the algorithms read.
    pub frames: JointFrames,
    /// The kinematics and the equations of motion in canonical form, for the planar API: for a
    /// spatial chain the closed forms swell (a 7-joint arm's `C` would take minutes and
    /// millions of terms), and the recursions over the graph are far cheaper.
    pub canonical: Option<Canonical>,
    /// The regressor's columns at the analysis's states, evaluated the first time they are
    /// asked for ([`Model::stacked_regressor`]), for the base parameters and the regrouping.
    stacked: OnceLock<Vec<Vec<f64>>>,
    /// The base parameters, analysed the first time they are asked for ([`Model::base`]).
    base: OnceLock<BaseParameters>,
    /// The regrouped bodies' parameters, found the first time they are asked for
    /// ([`Model::regrouped`]).
    regrouped: OnceLock<Option<Vec<f64>>>,
}

/// A frame in the base frame in canonical form: rotation (row-major) and origin, m.
#[derive(Clone, Debug)]
pub struct Frame {
    pub rotation: [[TrigPoly; 3]; 3],
    pub origin: [TrigPoly; 3],
    /// The in-plane angle of the frame's x axis, when it is a linear function of the angles.
    pub phase: Option<Phase>,
}

/// The closed forms of a planar chain, each derived the first time it is asked for: the
/// kinematics that several entries read, and every other closed form by the entry it belongs
/// to (its file's `closed_form`, which runs the algorithms of [`crate::algorithms`] on the
/// polynomials of [`crate::algebra::canonical`]). A module without `coriolis_matrix`, say,
/// never derives `C`.
#[derive(Clone, Debug)]
pub struct Canonical {
    /// The meaning of the polynomials' variables.
    pub symbols: Symbols,
    kinematics: OnceLock<Kinematics>,
    /// Per entry, in the order of [`Generated::ALL`], its closed form once derived.
    forms: [OnceLock<ClosedForm>; Generated::ALL.len()],
}

/// The kinematics of a planar chain in canonical form.
#[derive(Clone, Debug)]
pub struct Kinematics {
    /// The frame after each row, in the base frame.
    pub frames: Vec<Frame>,
    /// Tool-frame planar Jacobian: rows `vx`, `vy`, `ωz`, one column per joint.
    pub jacobian: [Vec<TrigPoly>; 3],
}

/// An entry's closed form, shaped as its output.
#[derive(Clone, Debug)]
pub enum ClosedForm {
    Scalar(TrigPoly),
    Vector(Vec<TrigPoly>),
    Matrix(Vec<Vec<TrigPoly>>),
}

impl ClosedForm {
    /// The scalar; the entry's derivation gave one.
    pub fn scalar(&self) -> &TrigPoly {
        match self {
            ClosedForm::Scalar(poly) => poly,
            _ => unreachable!("the entry's closed form is a scalar"),
        }
    }

    /// The vector; the entry's derivation gave one.
    pub fn vector(&self) -> &[TrigPoly] {
        match self {
            ClosedForm::Vector(polys) => polys,
            _ => unreachable!("the entry's closed form is a vector"),
        }
    }

    /// The matrix, row by row; the entry's derivation gave one.
    pub fn matrix(&self) -> &[Vec<TrigPoly>] {
        match self {
            ClosedForm::Matrix(rows) => rows,
            _ => unreachable!("the entry's closed form is a matrix"),
        }
    }
}

impl Canonical {
    fn new(frames: &JointFrames) -> Canonical {
        Canonical {
            symbols: Symbols { variables: frames.joints.iter().map(|f| f.joint.variable()).collect() },
            kinematics: OnceLock::new(),
            forms: std::array::from_fn(|_| OnceLock::new()),
        }
    }

    /// An empty ring of the chain's polynomials.
    pub fn ring(&self) -> PolyRing {
        PolyRing::new(self.symbols.clone())
    }
}

impl Kinematics {
    /// The tool frame (the frame after the last row).
    pub fn tool(&self) -> &Frame {
        self.frames.last().expect("a valid chain has at least one row")
    }

    /// The frames after the rows and the tool's planar Jacobian, composed joint by joint.
    fn derive(frames: &JointFrames, r: &mut PolyRing) -> Kinematics {
        let joints = kinematics::joint_poses(r, frames);
        let rows = kinematics::row_poses(r, frames, &joints);
        let tool = *rows.last().expect("a valid chain has at least one row");
        let linear = kinematics::linear_jacobian(r, tool.origin, frames.dof());
        let angular = kinematics::jacobian(r, frames, &joints, tool.origin);
        let planar_rows: [Vec<_>; 3] = [
            linear.iter().map(|column| column[0]).collect(),
            linear.iter().map(|column| column[1]).collect(),
            angular.iter().map(|column| column[5]).collect(),
        ];
        let get = |p| r.get(p).clone();
        let frame = |pose: &Pose<_>| {
            let rotation = pose.rotation.map(|row| row.map(get));
            Frame { phase: Phase::of(&rotation[0][0], &rotation[1][0]), rotation, origin: pose.origin.map(get) }
        };
        Kinematics {
            frames: rows.iter().map(frame).collect(),
            jacobian: planar_rows.map(|row| row.iter().map(|&p| get(p)).collect()),
        }
    }
}

impl Model {
    /// The model of a DH chain, which must be valid (see [`crate::description`]): its joint
    /// frames by the rows front-end ([`JointFrames::from_rows`]).
    pub fn derive(chain: &Chain) -> Model {
        Model::new(JointFrames::from_rows(chain), chain.api)
    }

    /// The model of joint frames from any front-end, with the interface `api`; for the planar
    /// API the canonical forms are derived as entries ask for them.
    pub fn new(frames: JointFrames, api: Api) -> Model {
        let canonical = (api == Api::Planar).then(|| Canonical::new(&frames));
        Model { api, frames, canonical, stacked: OnceLock::new(), base: OnceLock::new(), regrouped: OnceLock::new() }
    }

    /// The canonical forms, which a planar-API model has.
    fn planar(&self) -> &Canonical {
        self.canonical.as_ref().expect("the planar API has the canonical forms")
    }

    /// The kinematics in canonical form (derived once); the model must be planar.
    pub fn kinematics(&self) -> &Kinematics {
        let canonical = self.planar();
        canonical.kinematics.get_or_init(|| Kinematics::derive(&self.frames, &mut canonical.ring()))
    }

    /// `entry`'s closed form, derived by `derive` (the entry's own, run in an empty ring of
    /// the chain's polynomials) the first time it is asked for; the model must be planar.
    pub(crate) fn closed_form(
        &self,
        entry: Generated,
        derive: impl FnOnce(&Model, &mut PolyRing) -> ClosedForm,
    ) -> &ClosedForm {
        let canonical = self.planar();
        let at = Generated::ALL.iter().position(|&e| e == entry).expect("every entry is in ALL");
        canonical.forms[at].get_or_init(|| derive(self, &mut canonical.ring()))
    }

    /// The regressor's columns stacked at [`identifiable::STATES`] states
    /// ([`identifiable::stacked`], once): what both the base parameters and the regrouped
    /// bodies are found from.
    pub(crate) fn stacked_regressor(&self) -> &[Vec<f64>] {
        self.stacked.get_or_init(|| identifiable::stacked(self, &Generated::Regressor.lower(self)))
    }

    /// The base parameters ([`BaseParameters::analyse`], once).
    pub fn base(&self) -> &BaseParameters {
        self.base.get_or_init(|| BaseParameters::analyse(self))
    }

    /// The standard parameters with the bodies' regrouped ([`identifiable::regrouped`], once):
    /// the bodies the dynamics move, where the grouping checks.
    pub fn regrouped(&self) -> Option<&[f64]> {
        self.regrouped.get_or_init(|| identifiable::regrouped(self)).as_deref()
    }

    /// The number of joint variables.
    pub fn dof(&self) -> usize {
        self.frames.dof()
    }
}

#[cfg(test)]
mod tests {
    use eomgen_runtime::chain::{Convention, Friction, Variable};
    use eomgen_runtime::geometry::MassProperties;

    use super::*;
    use crate::catalogue::entries::{coriolis_matrix, gravity, mass_matrix};
    use crate::model::frames::{Attached, JointFrame, Names, Rigid};
    use crate::model::joint::JointModel;

    /// The two-link arm written as joint frames directly (joint 2 a link length along x from
    /// joint 1, each body in its joint's frame), no rows at all: the model, and so everything
    /// the catalogue lowers, is what the rows front-end makes of the DH table.
    #[test]
    fn a_front_end_gives_joint_frames_and_nothing_else() {
        let (l1, l2, m1, m2) = (0.13, 0.132, 0.018, 0.017);
        let body = |mass: f64, x: f64| MassProperties {
            mass,
            com: [x, 0.0, 0.0],
            inertia: [0.0, 2.5e-5, 2.5e-5, 0.0, 0.0, 0.0],
        };
        let along_x = |x: f64| Rigid { translation: [x, 0.0, 0.0], ..Rigid::IDENTITY };
        let joint = |index: usize, placement: Rigid, body: MassProperties| JointFrame {
            index,
            joint: JointModel::new(Variable::Angle),
            offset: 0.0,
            placement,
            body: Some(body),
            friction: Friction::default(),
            armature: 0.0,
            root: None,
            report: Rigid::IDENTITY,
        };
        let frames = JointFrames {
            joints: vec![joint(0, Rigid::IDENTITY, body(m1, 0.061)), joint(1, along_x(l1), body(m2, 0.07))],
            rows: vec![
                Attached { on: Some(0), placement: along_x(l1) },
                Attached { on: Some(1), placement: along_x(l2) },
            ],
            base_body: None,
            gravity: [0.0, -9.81, 0.0],
            names: Names::default(),
        };
        let by_hand = Model::new(frames, Api::Planar);
        // The same arm in modified DH: frame i at joint i, the centres of mass along its x.
        let rows = |a: f64, mass: f64, x: f64| eomgen_runtime::chain::Row {
            link: Some(body(mass, x)),
            ..eomgen_runtime::chain::Row::new(
                eomgen_runtime::chain::JointKind::Revolute,
                eomgen_runtime::chain::Dh { a, ..Default::default() },
            )
        };
        let chain = Chain {
            name: "two_link".into(),
            convention: Convention::Modified,
            gravity: [0.0, -9.81, 0.0],
            rows: vec![rows(0.0, m1, 0.061), rows(l1, m2, 0.07)],
            api: Api::Planar,
        };
        let by_dh = Model::derive(&chain);
        assert_eq!(mass_matrix::closed_form(&by_hand), mass_matrix::closed_form(&by_dh));
        assert_eq!(gravity::closed_form(&by_hand), gravity::closed_form(&by_dh));
        assert_eq!(coriolis_matrix::closed_form(&by_hand), coriolis_matrix::closed_form(&by_dh));
    }
}
