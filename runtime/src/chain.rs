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
//! A revolute joint variable adds to `θ`, a prismatic one to `d`; a fixed row has no variable.
//! The body a row carries ([`Row::link`]) is rigidly attached to frame `i` and its centre of
//! mass and inertia are expressed in frame `i`.

/// Which DH convention the rows follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// Distal: `Rz(θ) Tz(d) Tx(a) Rx(α)`.
    Standard,
    /// Proximal: `Rx(α) Tx(a) Rz(θ) Tz(d)`.
    Modified,
}

/// What moves in a row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// The joint variable (rad) adds to θ.
    Revolute,
    /// The joint variable (m) adds to d.
    Prismatic,
    /// No joint variable: a constant transform (base offset, tool, payload).
    Fixed,
}

/// The four DH parameters of a row (m and rad).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dh {
    pub a: f64,
    pub alpha: f64,
    pub d: f64,
    pub theta: f64,
}

/// Mass properties of the body a row carries, in that row's frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inertial {
    /// kg
    pub mass: f64,
    /// Centre of mass, m, in the row's frame.
    pub com: [f64; 3],
    /// `[ixx, iyy, izz, ixy, ixz, iyz]`, kg·m², about the centre of mass, axes of the row's frame.
    /// The tensor is `[[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]`.
    pub inertia: [f64; 6],
}

impl Inertial {
    /// The 3×3 inertia tensor about the centre of mass, row-major.
    pub fn tensor(&self) -> [[f64; 3]; 3] {
        let [ixx, iyy, izz, ixy, ixz, iyz] = self.inertia;
        [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]
    }
}

/// Joint friction: `τ_f = viscous · q̇ + coulomb · sign(q̇)`, with `sign(0) = 0`.
///
/// Units N·m·s/rad and N·m for revolute joints, N·s/m and N for prismatic ones.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Friction {
    pub viscous: f64,
    pub coulomb: f64,
}

impl Friction {
    /// The friction torque (force) at joint velocity `qd`.
    pub fn torque(&self, qd: f64) -> f64 {
        let sign = if qd > 0.0 {
            1.0
        } else if qd < 0.0 {
            -1.0
        } else {
            qd * 0.0
        };
        self.viscous * qd + self.coulomb * sign
    }
}

/// One DH row.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub kind: JointKind,
    pub dh: Dh,
    /// Optional joint-variable range `[lower, upper]` (rad or m).
    pub limits: Option<[f64; 2]>,
    pub friction: Friction,
    /// Reflected rotor inertia, kg·m² (kg for prismatic); adds to the mass matrix diagonal.
    pub armature: f64,
    /// The body this row carries; `None` for a massless row.
    pub link: Option<Inertial>,
}

impl Row {
    /// A row with no joint limits, friction, armature or body.
    pub fn new(kind: JointKind, dh: Dh) -> Row {
        Row { kind, dh, limits: None, friction: Friction::default(), armature: 0.0, link: None }
    }
}

/// A serial chain: rows from the base to the tool.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    pub name: String,
    pub convention: Convention,
    /// Gravitational acceleration, m/s², in the base frame (e.g. `[0, -9.81, 0]`).
    pub gravity: [f64; 3],
    pub rows: Vec<Row>,
}

impl Chain {
    /// The number of joint variables (revolute and prismatic rows).
    pub fn dof(&self) -> usize {
        self.rows.iter().filter(|row| row.kind != JointKind::Fixed).count()
    }

    /// For each row, the index of its joint variable in `q`, or `None` for a fixed row.
    pub fn joint_indices(&self) -> Vec<Option<usize>> {
        let mut next = 0;
        self.rows
            .iter()
            .map(|row| {
                (row.kind != JointKind::Fixed).then(|| {
                    next += 1;
                    next - 1
                })
            })
            .collect()
    }
}
