//! What the catalogue lowers for one chain: the chain's model (its joint frames, friction and
//! armature) and, where the closed forms stay small, its equations derived in canonical form
//! by the algorithms run on the canonical ring.

use eomgen_runtime::chain::{Api, Chain, Friction};

use crate::algebra::Ring;
use crate::algebra::canonical::{Phase, PolyRing, Symbols};
use crate::algebra::poly::TrigPoly;
use crate::algebra::vector::Pose;
use crate::algorithms::{energy, gravity, kinematics, lagrange};
use crate::model::frames::JointFrames;

/// Everything the catalogue lowers for one chain.
#[derive(Clone, Debug)]
pub struct Model {
    /// The chain it was built from (its name, gravity and API; the algorithms read `frames`).
    pub chain: Chain,
    /// The chain as joint frames.
    pub frames: JointFrames,
    /// Per joint; Coulomb friction (a sign function) stays outside the polynomial form.
    pub friction: Vec<Friction>,
    /// Per joint: the rotor inertia reflected through the gearbox, on `M`'s diagonal.
    pub armature: Vec<f64>,
    /// The kinematics and the equations of motion in canonical form, derived for the planar
    /// API: for a spatial chain the closed forms swell (a 7-joint arm's `C` would take minutes
    /// and millions of terms), and the recursions over the graph are far cheaper.
    pub canonical: Option<Canonical>,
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
        let mut m = lagrange::mass_matrix(&mut r, frames, &joints);
        model.add_armature(&mut r, &mut m);
        let c = lagrange::coriolis_matrix(&mut r, &m);
        let coriolis = lagrange::coriolis(&mut r, &c);
        let potential = energy::potential(&mut r, frames, &joints, model.chain.gravity);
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
            jacobian: [
                linear.iter().map(|column| get(column[0])).collect(),
                linear.iter().map(|column| get(column[1])).collect(),
                angular.iter().map(|column| get(column[5])).collect(),
            ],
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
    /// Builds the model of `chain`, which must be valid (see [`crate::description`]), and for the
    /// planar API derives the canonical forms.
    pub fn derive(chain: &Chain) -> Model {
        let mut model = Model {
            frames: JointFrames::from_dh(chain),
            friction: chain.joints().map(|joint| joint.row.friction).collect(),
            armature: chain.joints().map(|joint| joint.row.armature).collect(),
            canonical: None,
            chain: chain.clone(),
        };
        if chain.api == Api::Planar {
            model.canonical = Some(Canonical::derive(&model));
        }
        model
    }

    /// The number of joint variables.
    pub fn dof(&self) -> usize {
        self.frames.dof()
    }

    /// `M += diag(armature)`.
    pub fn add_armature<R: Ring>(&self, r: &mut R, m: &mut [Vec<R::E>]) {
        for (k, &armature) in self.armature.iter().enumerate() {
            let armature = r.constant(armature);
            m[k][k] = r.add(&[m[k][k], armature]);
        }
    }
}
