//! The numeric model of a serial chain: what a robot description becomes once it is parsed and
//! validated (by `eomgen-codegen`; this crate never reads files).
//!
//! # Conventions
//! Row `i` carries the transform from frame `i−1` to frame `i`; frame 0 is the base, the frame
//! after the last row is the tool frame.
//! - [`Convention::Standard`] (distal; Spong, Corke):
//!   `T = Rz(θ) · Tz(d) · Tx(a) · Rx(α)`. The joint moves along/about the z axis of frame `i−1`.
//! - [`Convention::Modified`] (proximal; Craig):
//!   `T = Rx(α) · Tx(a) · Rz(θ) · Tz(d)`. The joint moves along/about the z axis of frame `i`.
//!
//! A revolute joint variable adds to `θ`, a prismatic one to `d`, a helical one to `θ` and,
//! times its pitch, to `d` (a screw about z); a fixed row has no variable.
//! A row may instead give its placement as a URDF joint does ([`Origin`]): `Trans(xyz) ·
//! Rz(yaw) Ry(pitch) Rx(roll)`, then the joint about or along its `axis`; the convention does not
//! apply to such a row, and the two kinds mix freely in one chain.
//! The body a row carries ([`Row::link`]) is rigidly attached to frame `i` and its centre of
//! mass and inertia are expressed in frame `i`.
//!
//! ```
//! use eomgen_runtime::chain::{Api, Chain, Convention, Dh, Factor, JointKind, Row, Variable};
//! use eomgen_runtime::geometry::Shape;
//!
//! // A 0.4 m box link of 0.36 kg on a revolute joint, then a fixed tool row 0.04 m further out.
//! let link = Shape::Box { length: 0.4, width: 0.03, height: 0.03 }.body(0.36, [-0.2, 0.0, 0.0]);
//! let arm = Row { link: Some(link), ..Row::new(JointKind::Revolute, Dh { a: 0.4, ..Dh::default() }) };
//! let tool = Row::new(JointKind::Fixed, Dh { a: 0.04, ..Dh::default() });
//! let (gravity, rows) = ([0.0, -9.81, 0.0], vec![arm, tool]);
//! let chain = Chain { name: "arm".into(), convention: Convention::Standard, gravity, rows, api: Api::Planar };
//!
//! assert_eq!(chain.dof(), 1);
//! let joint = chain.joints().next().unwrap();
//! assert_eq!((joint.index, joint.row_index, joint.variable), (0, 0, Variable::Angle));
//! assert_eq!(chain.joint_indices(), [Some(0), None]);
//! // A standard row is Rz(θ) Tz(d) Tx(a) Rx(α); a revolute joint's variable adds to θ, the first.
//! let (factors, moving) = chain.rows[0].factors(chain.convention);
//! assert_eq!(chain.convention.formula(), "Rz(theta) Tz(d) Tx(a) Rx(alpha)");
//! assert_eq!((factors[0], factors[2], moving), (Factor::RotZ(0.0), Factor::TransX(0.4), Some(0)));
//! ```

use crate::geometry::{MassProperties, Placed};

/// Which DH convention the rows follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// Distal: `Rz(θ) Tz(d) Tx(a) Rx(α)`.
    Standard,
    /// Proximal: `Rx(α) Tx(a) Rz(θ) Tz(d)`.
    Modified,
}

impl Convention {
    /// `"standard (distal)"` or `"modified (proximal)"`.
    pub fn name(self) -> &'static str {
        match self {
            Convention::Standard => "standard (distal)",
            Convention::Modified => "modified (proximal)",
        }
    }

    /// A row's transform in ASCII, `"Rz(theta) Tz(d) Tx(a) Rx(alpha)"`: the order of
    /// [`Row::factors`].
    pub fn formula(self) -> &'static str {
        match self {
            Convention::Standard => "Rz(theta) Tz(d) Tx(a) Rx(alpha)",
            Convention::Modified => "Rx(alpha) Tx(a) Rz(theta) Tz(d)",
        }
    }
}

/// One of the four factors whose product is a row's transform: a DH row's elementary motions,
/// or an origin row's translation, rotations and joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Factor {
    /// Rotation about x by `α`, rad.
    RotX(f64),
    /// Translation along x by `a`, m.
    TransX(f64),
    /// Rotation about z by `θ`, rad (a revolute or helical joint's variable adds to it).
    RotZ(f64),
    /// Translation along z by `d`, m (a prismatic joint's variable adds to it).
    TransZ(f64),
    /// A constant rotation (row-major; its columns are the new axes in the old frame).
    Rotation([[f64; 3]; 3]),
    /// A constant translation, m.
    Translation([f64; 3]),
}

impl Factor {
    /// The rigid motion of the factor.
    pub fn isometry(self) -> nalgebra::Isometry3<f64> {
        use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
        let rotation = |axis, angle| {
            Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&axis, angle))
        };
        match self {
            Factor::RotX(alpha) => rotation(Vector3::x_axis(), alpha),
            Factor::TransX(a) => Isometry3::translation(a, 0.0, 0.0),
            Factor::RotZ(theta) => rotation(Vector3::z_axis(), theta),
            Factor::TransZ(d) => Isometry3::translation(0.0, 0.0, d),
            Factor::Rotation(r) => {
                let matrix = nalgebra::Matrix3::from_fn(|i, j| r[i][j]);
                let rotation = nalgebra::Rotation3::from_matrix_unchecked(matrix);
                Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_rotation_matrix(&rotation))
            }
            Factor::Translation([x, y, z]) => Isometry3::translation(x, y, z),
        }
    }
}

/// What moves in a row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// The joint variable (rad) adds to θ.
    Revolute,
    /// The joint variable (m) adds to d.
    Prismatic,
    /// A screw: the joint variable (rad) adds to θ and `pitch` times it (m) to d, as a lead
    /// screw or a ball-screw spline moves its nut (Pinocchio's `JointModelHelical`).
    Helical {
        /// The advance along the axis per unit turn, m/rad (non-zero; a right-handed screw's is
        /// positive).
        pitch: f64,
    },
    /// No joint variable: a constant transform (base offset, tool, payload).
    Fixed,
}

impl JointKind {
    /// The word of the description format: `"revolute"`, `"prismatic"`, `"helical"` or
    /// `"fixed"`.
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
            JointKind::Helical { .. } => "helical",
            JointKind::Fixed => "fixed",
        }
    }

    /// One letter for summaries: `'R'`, `'P'`, `'H'` or `'F'`.
    pub fn letter(self) -> char {
        match self {
            JointKind::Revolute => 'R',
            JointKind::Prismatic => 'P',
            JointKind::Helical { .. } => 'H',
            JointKind::Fixed => 'F',
        }
    }

    /// What the row's joint variable is, or `None` for a fixed row.
    pub fn variable(self) -> Option<Variable> {
        match self {
            JointKind::Revolute => Some(Variable::Angle),
            JointKind::Prismatic => Some(Variable::Displacement),
            JointKind::Helical { pitch } => Some(Variable::Screw { pitch }),
            JointKind::Fixed => None,
        }
    }
}

/// What a joint variable is: match on it where revolute, prismatic and helical joints differ,
/// so that every kind of joint is handled by name.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Variable {
    /// A revolute joint's angle, rad, added to `θ`.
    Angle,
    /// A prismatic joint's displacement, m, added to `d`.
    Displacement,
    /// A helical joint's angle, rad, added to `θ`; `pitch` times it, m, is added to `d`.
    Screw {
        /// m/rad.
        pitch: f64,
    },
}

impl Variable {
    /// Whether the variable is an angle (rad; its rate in rad/s, its effort a torque in N·m),
    /// not a length (m, m/s, N): true for revolute and helical joints.
    pub fn is_angle(self) -> bool {
        match self {
            Variable::Angle | Variable::Screw { .. } => true,
            Variable::Displacement => false,
        }
    }

    /// The unit of the variable: `"rad"` or `"m"`.
    pub fn unit(self) -> &'static str {
        if self.is_angle() { "rad" } else { "m" }
    }
}

/// A row that carries a joint variable, as [`Chain::joints`] lists them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint<'c> {
    /// The variable's index in `q` (0-based, fixed rows skipped).
    pub index: usize,
    /// The row's index in [`Chain::rows`].
    pub row_index: usize,
    /// What the variable is.
    pub variable: Variable,
    /// The row itself.
    pub row: &'c Row,
}

/// An angle this close (rad) to a multiple of π/2 is taken to be that multiple, by every reader
/// of a description and here: so that a 90° twist leaves true zeros behind (not 6e-17), that
/// `alpha = 90` in degrees and `alpha = 1.5707963267948966` mean the same, and that the right
/// angles files write rounded (`1.57079632679`, 4.9e-12 short of π/2, ROS's habit) fold as
/// exact zeros in the generated code instead of cosines of 5e-12.
pub const SNAP_TOLERANCE: f64 = 1e-9;

/// `(cos x, sin x)` of a constant angle, exact at multiples of π/2 (within [`SNAP_TOLERANCE`]).
pub fn cos_sin_snapped(x: f64) -> (f64, f64) {
    let quarter_turns = x / core::f64::consts::FRAC_PI_2;
    let nearest = quarter_turns.round();
    if (x - nearest * core::f64::consts::FRAC_PI_2).abs() <= SNAP_TOLERANCE {
        match nearest.rem_euclid(4.0) as u8 {
            0 => (1.0, 0.0),
            1 => (0.0, 1.0),
            2 => (-1.0, 0.0),
            _ => (0.0, -1.0),
        }
    } else {
        (x.cos(), x.sin())
    }
}

/// The four DH parameters of a row (m and rad).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dh {
    /// Link length, m: the translation along x.
    pub a: f64,
    /// Link twist, rad: the rotation about x.
    pub alpha: f64,
    /// Link offset, m: the translation along z (a prismatic joint's variable adds to it, and a
    /// helical one's times its pitch).
    pub d: f64,
    /// Joint angle, rad: the rotation about z (a revolute or helical joint's variable adds to it).
    pub theta: f64,
}

/// Joint friction: `τ_f = viscous · q̇ + coulomb · sign(q̇)`, with `sign(0) = 0`.
///
/// Units N·m·s/rad and N·m for revolute and helical joints, N·s/m and N for prismatic ones.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Friction {
    /// The viscous coefficient, N·m·s/rad (N·s/m).
    pub viscous: f64,
    /// The Coulomb friction torque (force) while the joint moves, N·m (N).
    pub coulomb: f64,
}

impl Friction {
    /// The friction torque (force) at joint velocity `qd`.
    pub fn torque(&self, qd: f64) -> f64 {
        self.viscous * qd + self.coulomb * crate::Real::signum0(qd)
    }
}

/// A URDF joint's placement: the row's transform is `Trans(xyz) · Rz(yaw) Ry(pitch) Rx(roll)`
/// (URDF's fixed-axis roll, pitch, yaw), then the joint's rotation about (or translation along)
/// `axis`, a unit vector in the frame after the origin. No convention applies to it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Origin {
    /// The translation, m.
    pub xyz: [f64; 3],
    /// Roll, pitch and yaw, rad.
    pub rpy: [f64; 3],
    /// The joint axis, a unit vector (`[0, 0, 1]` for a fixed row, where it means nothing).
    pub axis: [f64; 3],
}

impl Default for Origin {
    fn default() -> Origin {
        Origin { xyz: [0.0; 3], rpy: [0.0; 3], axis: [0.0, 0.0, 1.0] }
    }
}

impl Origin {
    /// `Rz(yaw) Ry(pitch) Rx(roll)`, row-major, exact at multiples of π/2 ([`cos_sin_snapped`]).
    pub fn rotation(&self) -> [[f64; 3]; 3] {
        let [(cr, sr), (cp, sp), (cy, sy)] = self.rpy.map(cos_sin_snapped);
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    }

    /// A rotation whose z axis is `axis` (its third column), exact for the coordinate axes:
    /// the identity for `+z`, a quarter turn for `±x` and `±y`, a half turn about x for `−z`.
    /// A joint about `axis` is this rotation, a joint about z, and its inverse.
    pub fn alignment(&self) -> [[f64; 3]; 3] {
        // The rotation about z × a turning z onto a unit a, in closed form (Rodrigues), is
        // exact for the coordinate axes; near −z it loses digits, so there it turns z onto −a
        // and then a half turn about x finishes the job: A(a) = A(−a) · Rx(π).
        let turn = |[x, y, z]: [f64; 3]| {
            let k = 1.0 / (1.0 + z);
            [[1.0 - x * x * k, -x * y * k, x], [-x * y * k, 1.0 - y * y * k, y], [-x, -y, z]]
        };
        let axis = self.axis;
        if axis[2] >= 0.0 {
            turn(axis)
        } else {
            let flipped = turn(axis.map(|x| -x));
            flipped.map(|[a, b, c]| [a, -b, -c])
        }
    }
}

/// Where a row puts its frame: DH parameters in the chain's convention, or a URDF joint's origin
/// and axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Placement {
    /// The four DH parameters, the joint variable not included.
    Dh(Dh),
    /// A URDF joint's origin and axis.
    Origin(Origin),
}

impl From<Dh> for Placement {
    fn from(dh: Dh) -> Placement {
        Placement::Dh(dh)
    }
}

impl From<Origin> for Placement {
    fn from(origin: Origin) -> Placement {
        Placement::Origin(origin)
    }
}

/// One row of the chain: a joint (or none) and the link after it.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// What moves in the row.
    pub kind: JointKind,
    /// Where the row puts its frame.
    pub placement: Placement,
    /// Optional joint-variable range `[lower, upper]` (rad or m).
    pub limits: Option<[f64; 2]>,
    /// The joint's friction (none for a fixed row).
    pub friction: Friction,
    /// Reflected rotor inertia, kg·m² (kg for prismatic); adds to the mass matrix diagonal.
    pub armature: f64,
    /// The joint's largest speed, rad/s (m/s for prismatic): a URDF `<limit velocity>`, a
    /// description's `max_velocity`; `None` for none given.
    pub max_velocity: Option<f64>,
    /// The joint's largest torque, N·m (force, N, for prismatic): a URDF `<limit effort>`, a
    /// description's `max_effort`; `None` for none given.
    pub max_effort: Option<f64>,
    /// The body this row carries, in the row's frame (frame `i`); `None` for a massless row.
    pub link: Option<MassProperties>,
    /// The solid the link is described by (`shape = …`), in the row's frame, massless or not;
    /// `None` for a link given by its mass properties, or none.
    pub shape: Option<Placed>,
    /// The joint's name (`panda_joint4`); `None` for the default, `joint` and the number of its
    /// variable (`joint4` for `q[3]`). See [`Chain::joint_name`].
    pub name: Option<String>,
    /// The name of the link after the joint (`panda_link4`); `None` for the default, `link` and
    /// the row's number. See [`Chain::link_name`].
    pub link_name: Option<String>,
}

impl Row {
    /// A row with no joint limits, friction, armature or body.
    pub fn new(kind: JointKind, placement: impl Into<Placement>) -> Row {
        let placement = placement.into();
        Row {
            kind,
            placement,
            limits: None,
            friction: Friction::default(),
            armature: 0.0,
            max_velocity: None,
            max_effort: None,
            link: None,
            shape: None,
            name: None,
            link_name: None,
        }
    }

    /// The row's DH parameters, `None` for an origin row.
    pub fn dh(&self) -> Option<Dh> {
        match self.placement {
            Placement::Dh(dh) => Some(dh),
            Placement::Origin(_) => None,
        }
    }

    /// The row's transform as four [`Factor`]s from the parent frame out, with the joint
    /// variable not yet added, and the position of the factor it adds to (`None` for a fixed
    /// row), always a `RotZ` (revolute and helical: a helical joint's advance along z is a
    /// translation right after it, which commutes with it) or a `TransZ` (prismatic): `Rz(θ) Tz(d) Tx(a) Rx(α)` (standard) or
    /// `Rx(α) Tx(a) Rz(θ) Tz(d)` (modified); for an origin row `Trans(xyz)`, `Rpy · A`, the
    /// joint about or along z, `Aᵀ`, where `A` turns z onto the axis ([`Origin::alignment`]).
    pub fn factors(&self, convention: Convention) -> ([Factor; 4], Option<usize>) {
        let dh = match self.placement {
            Placement::Dh(dh) => dh,
            Placement::Origin(origin) => return self.origin_factors(&origin),
        };
        let Dh { a, alpha, d, theta } = dh;
        let (factors, rot_z, trans_z) = match convention {
            Convention::Standard => {
                ([Factor::RotZ(theta), Factor::TransZ(d), Factor::TransX(a), Factor::RotX(alpha)], 0, 1)
            }
            Convention::Modified => {
                ([Factor::RotX(alpha), Factor::TransX(a), Factor::RotZ(theta), Factor::TransZ(d)], 2, 3)
            }
        };
        let moving = self.kind.variable().map(|variable| if variable.is_angle() { rot_z } else { trans_z });
        (factors, moving)
    }

    /// Whether the row's own frame sits on its joint's axis, so that the joint's frame, where
    /// the body after the joint is described and its wrench is reported, is the row's frame:
    /// Craig's frame `i` for a modified DH row, the URDF child link's frame for an origin row.
    /// There the factors after the moving one ([`Row::factors`]) commute with the joint's motion
    /// or only turn its axis, so the row's frame moves as the joint's own does. Otherwise (a
    /// standard DH row, whose frame is at the far end of its link) the joint's frame is the one
    /// just after the factor the joint moves: frame `i − 1` turned by `θᵢ` (and slid by `dᵢ` for
    /// a prismatic joint, by `pitch · qᵢ` for a helical one).
    pub fn frame_at_joint(&self, convention: Convention) -> bool {
        match self.placement {
            Placement::Dh(_) => convention == Convention::Modified,
            Placement::Origin(_) => true,
        }
    }

    /// An origin row's factors (see [`Row::factors`]).
    fn origin_factors(&self, origin: &Origin) -> ([Factor; 4], Option<usize>) {
        let (rotation, alignment) = (origin.rotation(), origin.alignment());
        let aligned =
            core::array::from_fn(|i| core::array::from_fn(|j| (0..3).map(|k| rotation[i][k] * alignment[k][j]).sum()));
        let back = core::array::from_fn(|i| core::array::from_fn(|j| alignment[j][i]));
        let joint = match self.kind.variable() {
            Some(Variable::Displacement) => Factor::TransZ(0.0),
            Some(Variable::Angle | Variable::Screw { .. }) | None => Factor::RotZ(0.0),
        };
        let factors = [Factor::Translation(origin.xyz), Factor::Rotation(aligned), joint, Factor::Rotation(back)];
        (factors, self.kind.variable().map(|_| 2))
    }
}

/// Which interface a chain's generated module has.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Api {
    /// For a chain that moves in the base x–y plane: planar poses (`Pose2`: x, y, φ) and the
    /// 3-row Jacobian (vx, vy, ωz).
    #[default]
    Planar,
    /// For any chain: spatial poses (`Pose3`: position and rotation matrix) and the 6-row
    /// Jacobian (vx, vy, vz, ωx, ωy, ωz).
    Spatial,
}

impl Api {
    /// The word of the description format: `"planar"` or `"spatial"`.
    pub fn name(self) -> &'static str {
        match self {
            Api::Planar => "planar",
            Api::Spatial => "spatial",
        }
    }
}

/// A serial chain: rows from the base to the tool.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// The robot's name, the generated module's name (`lab_2dof`).
    pub name: String,
    /// The DH convention of every row.
    pub convention: Convention,
    /// Gravitational acceleration, m/s², in the base frame (e.g. `[0, -9.81, 0]`).
    pub gravity: [f64; 3],
    /// The rows, base to tool.
    pub rows: Vec<Row>,
    /// The generated module's interface (the reference algorithms do not depend on it): planar
    /// for a chain that moves in the base x–y plane unless its description asks for the
    /// spatial one, spatial otherwise.
    pub api: Api,
}

impl Chain {
    /// The number of joint variables (revolute, prismatic and helical rows).
    pub fn dof(&self) -> usize {
        self.joints().count()
    }

    /// Every row, base to tool, with its joint: `None` for a fixed row. Joint variables are
    /// numbered in row order, fixed rows skipped.
    pub fn rows_with_joints(&self) -> impl Iterator<Item = (&Row, Option<Joint<'_>>)> {
        let mut next_index = 0;
        self.rows.iter().enumerate().map(move |(row_index, row)| {
            let joint = row.kind.variable().map(|variable| {
                let index = next_index;
                next_index += 1;
                Joint { index, row_index, variable, row }
            });
            (row, joint)
        })
    }

    /// The rows that carry a joint variable, in `q` order.
    pub fn joints(&self) -> impl Iterator<Item = Joint<'_>> {
        self.rows_with_joints().filter_map(|(_, joint)| joint)
    }

    /// Whether a row is placed by DH parameters (so that the convention means something).
    pub fn has_dh_rows(&self) -> bool {
        self.rows.iter().any(|row| row.dh().is_some())
    }

    /// For each row, the index of its joint variable in `q`, or `None` for a fixed row.
    pub fn joint_indices(&self) -> Vec<Option<usize>> {
        self.rows_with_joints().map(|(_, joint)| joint.map(|joint| joint.index)).collect()
    }

    /// The name of row `row`'s joint (0-based): the one it was given, or by default `joint` and
    /// the number of its variable (`joint2` for `q[1]`, as `τ₂` and `q2` count) and, for a fixed
    /// row, `fixed` and the row's number.
    pub fn joint_name(&self, row: usize) -> String {
        if let Some(name) = self.rows.get(row).and_then(|r| r.name.clone()) {
            return name;
        }
        match self.joint_indices().get(row).copied().flatten() {
            Some(index) => format!("joint{}", index + 1),
            None => format!("fixed{}", row + 1),
        }
    }

    /// The name of the link after row `row`'s joint (0-based): the one it was given, or `link`
    /// and the row's number (`link4` for `row = 3`).
    pub fn link_name(&self, row: usize) -> String {
        self.rows.get(row).and_then(|r| r.link_name.clone()).unwrap_or_else(|| format!("link{}", row + 1))
    }

    /// The names of the joints that carry a variable, in `q` order ([`Chain::joint_name`]).
    pub fn joint_names(&self) -> Vec<String> {
        self.joints().map(|joint| self.joint_name(joint.row_index)).collect()
    }
}
