//! The model every algorithm reads: the chain as joint frames, the shape every rigid-body
//! library gives a serial chain. Joint frame `k` sits just after joint `k`'s motion, its z axis
//! the joint axis; between two joint frames there is one constant placement (fixed rows and the
//! constant parts of the rows fold into it), and every body is lumped, numerically, into the
//! joint frame it rides on. Where a user reads a joint's wrench or its body's parameters is the
//! frame of the body after the joint at the joint, which may differ from it by a constant
//! transform ([`JointFrame::report`]). [`super::rows`] builds it from a chain's rows (DH rows and origin
//! rows alike); nothing after it reads the rows.

use eomgen_runtime::chain::Friction;
use eomgen_runtime::geometry::MassProperties;
use eomgen_runtime::stress::RootSection;

use super::joint::JointModel;
use crate::algebra::Ring;
use crate::algebra::vector::{Linear, Pose};

/// A constant rigid transform: the child frame's axes (columns of `rotation`, row-major) and
/// origin in the parent frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rigid {
    /// Row-major rotation.
    pub rotation: [[f64; 3]; 3],
    /// Translation, m.
    pub translation: [f64; 3],
}

impl Rigid {
    /// No rotation, no translation.
    pub const IDENTITY: Rigid =
        Rigid { rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], translation: [0.0; 3] };

    /// `self · other`.
    pub fn then(&self, other: &Rigid) -> Rigid {
        let (ra, rb) = (&self.rotation, &other.rotation);
        let rotation = std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| ra[i][k] * rb[k][j]).sum()));
        Rigid { rotation, translation: self.apply(other.translation) }
    }

    /// The inverse transform: the parent frame in the child frame (`Rᵀ`, `−Rᵀ t`).
    pub fn inverse(&self) -> Rigid {
        let rotation: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| self.rotation[j][i]));
        let translation = std::array::from_fn(|i| -(0..3).map(|k| rotation[i][k] * self.translation[k]).sum::<f64>());
        Rigid { rotation, translation }
    }

    /// A point of the child frame in the parent frame.
    fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|i| self.translation[i] + (0..3).map(|k| self.rotation[i][k] * p[k]).sum::<f64>())
    }

    /// A body given in the child frame, in the parent frame's coordinates.
    pub fn carry(&self, body: &MassProperties) -> MassProperties {
        let r = &self.rotation;
        let tensor = body.tensor();
        let rotated: [[f64; 3]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..3).map(|k| (0..3).map(|l| r[i][k] * tensor[k][l] * r[j][l]).sum::<f64>()).sum())
        });
        MassProperties {
            mass: body.mass,
            com: self.apply(body.com),
            inertia: [rotated[0][0], rotated[1][1], rotated[2][2], rotated[0][1], rotated[0][2], rotated[1][2]],
        }
    }

    /// The transform as a constant pose of ring elements.
    pub fn pose<R: Ring>(&self, r: &mut R) -> Pose<R::E> {
        Pose { rotation: r.matrix(self.rotation), origin: r.vector(self.translation) }
    }
}

/// One joint variable's frame, just after the joint's motion (z its axis).
#[derive(Clone, Debug, PartialEq)]
pub struct JointFrame {
    /// The variable's index in `q`.
    pub index: usize,
    /// How the variable moves this frame.
    pub joint: JointModel,
    /// The constant the variable adds to (`θ` or `d` of its DH row, 0 for an origin row).
    pub offset: f64,
    /// From the previous joint frame (or the base) to this frame before its motion.
    pub placement: Rigid,
    /// Every body riding on this frame (up to the next joint), lumped, in its coordinates.
    pub body: Option<MassProperties>,
    /// The joint's friction; Coulomb friction (a sign function) stays outside the polynomials.
    pub friction: Friction,
    /// The rotor inertia reflected through the gearbox, on `M`'s diagonal: kg·m², kg when it slides.
    pub armature: f64,
    /// The root section of the link the joint's row describes by a shape, in the coordinates of
    /// [`JointFrame::report`]: where the joint's wrench goes into the link
    /// ([`eomgen_runtime::stress`]).
    pub root: Option<RootSection>,
    /// The frame of the body after the joint, at the joint, in this frame: where the joint's
    /// wrench is reported and its body's standard parameters are given, the frame a user of the
    /// description knows. The identity for a standard DH row (frame `i − 1` turned by `θᵢ`, this
    /// frame); for a row whose own frame is on its joint
    /// ([`Row::frame_at_joint`](eomgen_runtime::chain::Row::frame_at_joint)) that frame: `Tz(dᵢ)`
    /// for a modified DH revolute row (Craig's frame `i`), the turn back from z to the axis for a
    /// URDF joint (its child link's frame). The algorithms run in this frame, whose z is the
    /// joint's axis, and turn their results into that one where a user reads them.
    pub report: Rigid,
}

impl JointFrame {
    /// This frame in the previous joint frame (or the base): placement, then motion.
    pub fn relative<R: Ring>(&self, r: &mut R) -> Pose<R::E> {
        let placement = self.placement.pose(r);
        let motion = self.joint.motion(r, self.index, self.offset);
        r.compose(&placement, &motion)
    }
}

/// Where a frame of the description (a DH row's, the tool's) sits: on a joint frame, or on the
/// base, at a constant placement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attached {
    /// The joint frame it rides on (`None`: the base).
    pub on: Option<usize>,
    /// Its placement there.
    pub placement: Rigid,
}

/// The chain as its joint frames, with each described frame located on one of them.
#[derive(Clone, Debug, PartialEq)]
pub struct JointFrames {
    /// In `q` order.
    pub joints: Vec<JointFrame>,
    /// Each DH row's frame, in row order; the last one is the tool frame.
    pub rows: Vec<Attached>,
    /// The bodies on rows before the first joint, in the base frame (they never move).
    pub base_body: Option<MassProperties>,
    /// The gravity field in the base frame, m/s².
    pub gravity: [f64; 3],
    /// What the description calls the joints and the links.
    pub names: Names,
}

/// The names of a chain's joints and links, as the description gives them (`panda_joint4`,
/// `panda_link4`) or by default (`joint4` for `q4`, `link4` after row 4; see
/// [`Chain::joint_name`](eomgen_runtime::chain::Chain::joint_name)).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Names {
    /// Each joint frame's joint, in `q` order.
    pub joints: Vec<String>,
    /// The link after each row, in row order (fixed rows included), as `rows` has their frames.
    pub links: Vec<String>,
}

impl JointFrames {
    /// The number of joint variables.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The tool frame (the frame after the last row).
    pub fn tool(&self) -> Attached {
        *self.rows.last().expect("a valid chain has at least one row")
    }
}
