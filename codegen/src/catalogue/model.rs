//! What the catalogue lowers for one chain: its model (the joint frames, from any front-end) and
//! interface, and, where the closed forms stay small, its equations derived in canonical form by
//! the algorithms run on the canonical ring.

use std::sync::OnceLock;

use eomgen_runtime::chain::{Api, Chain};

use super::identifiable::BaseParameters;

use crate::algebra::Ring;
use crate::algebra::canonical::{Phase, PolyRing, Quantity, Symbols};
use crate::algebra::poly::TrigPoly;
use crate::algebra::vector::Pose;
use crate::algorithms::{self, energy, gravity, kinematics, lagrange};
use crate::model::frames::JointFrames;

/// Everything the catalogue lowers for one chain.
#[derive(Clone, Debug)]
pub struct Model {
    /// The interface its module has.
    pub api: Api,
    /// The chain as joint frames: all the algorithms read.
    pub frames: JointFrames,
    /// The kinematics and the equations of motion in canonical form, derived for the planar
    /// API: for a spatial chain the closed forms swell (a 7-joint arm's `C` would take minutes
    /// and millions of terms), and the recursions over the graph are far cheaper.
    pub canonical: Option<Canonical>,
    /// The base parameters, analysed the first time they are asked for ([`Model::base`]).
    base: OnceLock<BaseParameters>,
}

/// A frame in the base frame in canonical form: rotation (row-major) and origin, m.
#[derive(Clone, Debug)]
pub struct Frame {
    pub rotation: [[TrigPoly; 3]; 3],
    pub origin: [TrigPoly; 3],
    /// The in-plane angle of the frame's x axis, when it is a linear function of the angles.
    pub phase: Option<Phase>,
}

/// The canonical forms of a planar chain: the algorithms of [`crate::algorithms`] run on the
/// polynomials of [`crate::algebra::canonical`].
#[derive(Clone, Debug)]
pub struct Canonical {
    /// The meaning of the polynomials' variables.
    pub symbols: Symbols,
    /// The frame after each row, in the base frame.
    pub frames: Vec<Frame>,
    /// Tool-frame planar Jacobian: rows `vx`, `vy`, `ωz`, one column per joint.
    pub jacobian: [Vec<TrigPoly>; 3],
    /// `J̇ q̇` of that Jacobian: the tool's `ax`, `ay`, `αz` when `q̈ = 0`.
    pub jacobian_dot_qd: [TrigPoly; 3],
    /// `M(q)` by the Lagrange derivation, armature included; symmetric.
    pub mass_matrix: Vec<Vec<TrigPoly>>,
    /// `C(q, q̇)` from the Christoffel symbols of `M`.
    pub coriolis_matrix: Vec<Vec<TrigPoly>>,
    /// `C(q, q̇) q̇`.
    pub coriolis: Vec<TrigPoly>,
    /// `g(q) = ∂V/∂q`.
    pub gravity: Vec<TrigPoly>,
    /// `T = ½ q̇ᵀ M q̇`, armature included.
    pub kinetic_energy: TrigPoly,
    /// `V = −Σ_b m_b gᵀ p_b`.
    pub potential_energy: TrigPoly,
}

impl Canonical {
    /// The tool frame (the frame after the last row).
    pub fn tool(&self) -> &Frame {
        self.frames.last().expect("a valid chain has at least one row")
    }

    /// Runs the Lagrange derivation on the canonical form.
    fn derive(model: &Model) -> Canonical {
        let frames = &model.frames;
        let dof = frames.dof();
        let mut r = PolyRing::new(Symbols { variables: frames.joints.iter().map(|f| f.joint.variable()).collect() });
        let joints = kinematics::joint_poses(&mut r, frames);
        let rows = kinematics::row_poses(&mut r, frames, &joints);
        let tool = *rows.last().expect("a valid chain has at least one row");
        let linear = kinematics::linear_jacobian(&mut r, tool.origin, dof);
        let angular = kinematics::jacobian(&mut r, frames, &joints, tool.origin);
        let planar_rows = [
            linear.iter().map(|column| column[0]).collect(),
            linear.iter().map(|column| column[1]).collect(),
            angular.iter().map(|column| column[5]).collect(),
        ];
        let qd: Vec<_> = (0..dof).map(|j| r.input(Quantity::Velocity, j)).collect();
        let jacobian_dot_qd = kinematics::jacobian_dot_qd(&mut r, &planar_rows, &qd);
        let mut m = lagrange::mass_matrix(&mut r, frames, &joints);
        let armature: Vec<_> = frames.joints.iter().map(|frame| r.constant(frame.armature)).collect();
        algorithms::add_armature(&mut r, &mut m, &armature);
        let c = lagrange::coriolis_matrix(&mut r, &m);
        let coriolis = lagrange::coriolis(&mut r, &c);
        let potential = energy::potential(&mut r, frames, &joints, model.frames.gravity);
        let gravity = gravity::from_potential(&mut r, potential, dof);
        let kinetic = energy::kinetic(&mut r, &m);
        let get = |p| r.get(p).clone();
        let matrix = |m: &[Vec<_>]| m.iter().map(|row| row.iter().map(|&p| get(p)).collect()).collect();
        let frame = |pose: &Pose<_>| {
            let rotation = pose.rotation.map(|row| row.map(get));
            Frame { phase: Phase::of(&rotation[0][0], &rotation[1][0]), rotation, origin: pose.origin.map(get) }
        };
        Canonical {
            frames: rows.iter().map(frame).collect(),
            jacobian: planar_rows.map(|row: Vec<_>| row.iter().map(|&p| get(p)).collect()),
            jacobian_dot_qd: std::array::from_fn(|i| get(jacobian_dot_qd[i])),
            mass_matrix: matrix(&m),
            coriolis_matrix: matrix(&c),
            coriolis: coriolis.iter().map(|&p| get(p)).collect(),
            gravity: gravity.iter().map(|&p| get(p)).collect(),
            kinetic_energy: get(kinetic),
            potential_energy: get(potential),
            symbols: r.symbols.clone(),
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
    /// API the canonical forms are derived.
    pub fn new(frames: JointFrames, api: Api) -> Model {
        let mut model = Model { api, frames, canonical: None, base: OnceLock::new() };
        if api == Api::Planar {
            model.canonical = Some(Canonical::derive(&model));
        }
        model
    }

    /// The base parameters ([`BaseParameters::analyse`], once).
    pub fn base(&self) -> &BaseParameters {
        self.base.get_or_init(|| BaseParameters::analyse(self))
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
        let by_hand = Model::new(frames, Api::Planar).canonical.expect("planar");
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
        let by_dh = Model::derive(&chain).canonical.expect("planar");
        assert_eq!(by_hand.mass_matrix, by_dh.mass_matrix);
        assert_eq!(by_hand.gravity, by_dh.gravity);
        assert_eq!(by_hand.coriolis_matrix, by_dh.coriolis_matrix);
    }
}
