//! Mass properties: [`MassProperties`], the mass, centre of mass and inertia of a rigid body
//! (the body a chain row carries is one); the solids that make them, a box, a hollow rectangular
//! tube, a cylinder and a thin rod, each lying along the x axis (as a link lies along its DH
//! frame's x axis), from a mass or a density; and the parallel-axis theorem to move and combine
//! them. No `std` needed.
//!
//! Lengths in m, masses in kg, densities in kg/m³, inertias in kg·m² as
//! `[ixx, iyy, izz, ixy, ixz, iyz]` (the tensor `[[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz,
//! izz]]`), the layout of a description's `inertia` and of [`MassProperties::inertia`]. A shape's
//! own inertia is about its centroid, along its axes: x along the length, y across the width, z
//! across the height.
//!
//! ```
//! use eomgen_runtime::geometry::{MassProperties, Shape};
//!
//! // The lab's first link: a 0.40 × 0.03 × 0.03 m box of density 1000 kg/m³.
//! let link = Shape::Box { length: 0.40, width: 0.03, height: 0.03 };
//! let mass = link.mass_for_density(1000.0);
//! assert!((mass - 0.36).abs() < 1e-15);
//! let [_, iyy, ..] = link.inertia(mass);
//! assert!((iyy - mass * (0.40 * 0.40 + 0.03 * 0.03) / 12.0).abs() < 1e-18);
//!
//! // Placed in its DH frame (at its far end), with a 0.1 kg point load at that end: one body.
//! let load = MassProperties { mass: 0.1, ..MassProperties::default() };
//! let body = link.body(mass, [-0.2, 0.0, 0.0]).combine(&load);
//! assert!((body.mass - 0.46).abs() < 1e-15);
//! assert!((body.com[0] - 0.36 * -0.2 / 0.46).abs() < 1e-15);
//! // About the frame's origin the inertia is the same either way.
//! let about_end = |body: &MassProperties| body.inertia_about([0.0; 3])[2];
//! let apart = about_end(&link.body(mass, [-0.2, 0.0, 0.0])) + about_end(&load);
//! assert!((about_end(&body) - apart).abs() < 1e-15);
//! ```

/// A solid lying along the x axis, centred on the origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A solid rectangular block.
    Box {
        /// Along x, m.
        length: f64,
        /// Along y, m.
        width: f64,
        /// Along z, m.
        height: f64,
    },
    /// A hollow rectangular tube along x, open at both ends. A wall of half the smaller side or
    /// more leaves no hole: the tube is then a [`Shape::Box`].
    Tube {
        /// Along x, m.
        length: f64,
        /// The outer width, along y, m.
        width: f64,
        /// The outer height, along z, m.
        height: f64,
        /// The walls' thickness, m: the hole is `(width − 2 wall) × (height − 2 wall)`.
        wall: f64,
    },
    /// A solid circular cylinder, its axis along x.
    Cylinder {
        /// Along x, m.
        length: f64,
        /// m.
        radius: f64,
    },
    /// A thin rod along x: no cross-section, so no volume and no inertia about its own axis.
    Rod {
        /// Along x, m.
        length: f64,
    },
}

impl Shape {
    /// Its extent along x, m.
    pub fn length(&self) -> f64 {
        match *self {
            Shape::Box { length, .. }
            | Shape::Tube { length, .. }
            | Shape::Cylinder { length, .. }
            | Shape::Rod { length } => length,
        }
    }

    /// Its volume, m³; zero for a [`Shape::Rod`].
    pub fn volume(&self) -> f64 {
        match *self {
            Shape::Box { length, width, height } => length * width * height,
            Shape::Tube { length, width, height, wall } => {
                let (inner_width, inner_height) = hole(width, height, wall);
                length * (width * height - inner_width * inner_height)
            }
            Shape::Cylinder { length, radius } => core::f64::consts::PI * radius * radius * length,
            Shape::Rod { .. } => 0.0,
        }
    }

    /// Its mass when made of a material of `density`, kg/m³: `density · volume`.
    pub fn mass_for_density(&self, density: f64) -> f64 {
        density * self.volume()
    }

    /// Its inertia about its centroid when its `mass` (kg) is spread uniformly through it,
    /// `[ixx, iyy, izz, 0, 0, 0]` kg·m²:
    ///
    /// | shape    | ixx                       | iyy                            | izz          |
    /// |----------|---------------------------|--------------------------------|--------------|
    /// | box      | m (w² + h²)/12            | m (l² + h²)/12                 | m (l² + w²)/12 |
    /// | tube     | outer box − the hole, each at the tube's density | as for ixx        | as for ixx   |
    /// | cylinder | m r²/2                    | m (3 r² + l²)/12               | = iyy        |
    /// | rod      | 0                         | m l²/12                        | = iyy        |
    pub fn inertia(&self, mass: f64) -> [f64; 6] {
        let box_moments = |m: f64, l: f64, w: f64, h: f64| {
            [m * (w * w + h * h) / 12.0, m * (l * l + h * h) / 12.0, m * (l * l + w * w) / 12.0]
        };
        let [ixx, iyy, izz] = match *self {
            Shape::Box { length, width, height } => box_moments(mass, length, width, height),
            Shape::Tube { length, width, height, wall } => {
                // Mass per unit of cross-section area: the outer box's mass and the hole's.
                let (inner_width, inner_height) = hole(width, height, wall);
                let (outer_area, inner_area) = (width * height, inner_width * inner_height);
                let per_area = mass / (outer_area - inner_area);
                let outer = box_moments(per_area * outer_area, length, width, height);
                let inner = box_moments(per_area * inner_area, length, inner_width, inner_height);
                [outer[0] - inner[0], outer[1] - inner[1], outer[2] - inner[2]]
            }
            Shape::Cylinder { length, radius } => {
                let across = mass * (3.0 * radius * radius + length * length) / 12.0;
                [mass * radius * radius / 2.0, across, across]
            }
            Shape::Rod { length } => {
                let across = mass * length * length / 12.0;
                [0.0, across, across]
            }
        };
        [ixx, iyy, izz, 0.0, 0.0, 0.0]
    }

    /// The body this shape makes with `mass` (kg) and its centroid at `com` (m): the axes stay
    /// those of the frame it is placed in.
    pub fn body(&self, mass: f64, com: [f64; 3]) -> MassProperties {
        MassProperties { mass, com, inertia: self.inertia(mass) }
    }
}

/// A [`Shape`] placed in a frame: its centroid there, its axes along the frame's. A chain row
/// keeps the shape its link is described by ([`Row::shape`](crate::chain::Row::shape)), so that
/// a generated module can say where its link's root section is ([`crate::stress`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placed {
    /// The solid, along the frame's x axis.
    pub shape: Shape,
    /// The shape's centroid, m.
    pub centroid: [f64; 3],
}

/// The inner width and height of a tube's hole, zero when the walls meet.
pub(crate) fn hole(width: f64, height: f64, wall: f64) -> (f64, f64) {
    let inner = |side: f64| (side - 2.0 * wall).max(0.0);
    let (inner_width, inner_height) = (inner(width), inner(height));
    if inner_width == 0.0 || inner_height == 0.0 { (0.0, 0.0) } else { (inner_width, inner_height) }
}

/// The mass properties of a rigid body in some frame: its mass, its centre of mass and its
/// inertia about the centre of mass, in that frame's axes. A chain row's body
/// ([`Row::link`](crate::chain::Row::link)) is one, in the row's frame; a [`Shape`] makes one
/// ([`Shape::body`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MassProperties {
    /// kg
    pub mass: f64,
    /// The centre of mass, m.
    pub com: [f64; 3],
    /// `[ixx, iyy, izz, ixy, ixz, iyz]` about the centre of mass, kg·m², in the frame's axes: the
    /// tensor is `[[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]` ([`MassProperties::tensor`]).
    pub inertia: [f64; 6],
}

impl MassProperties {
    /// The 3×3 inertia tensor about the centre of mass, row-major.
    pub fn tensor(&self) -> [[f64; 3]; 3] {
        let [ixx, iyy, izz, ixy, ixz, iyz] = self.inertia;
        [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]
    }

    /// The inertia about `point` (m, same frame and axes), by the parallel-axis theorem:
    /// `I_p = I_c + m (|d|² 1 − d dᵀ)` with `d = com − point`.
    pub fn inertia_about(&self, point: [f64; 3]) -> [f64; 6] {
        let d = [self.com[0] - point[0], self.com[1] - point[1], self.com[2] - point[2]];
        let m = self.mass;
        let [ixx, iyy, izz, ixy, ixz, iyz] = self.inertia;
        [
            ixx + m * (d[1] * d[1] + d[2] * d[2]),
            iyy + m * (d[0] * d[0] + d[2] * d[2]),
            izz + m * (d[0] * d[0] + d[1] * d[1]),
            ixy - m * d[0] * d[1],
            ixz - m * d[0] * d[2],
            iyz - m * d[1] * d[2],
        ]
    }

    /// The single body that `self` and `other` (in the same frame) make when joined: masses
    /// added, the centre of mass their weighted mean, the inertia about it by the parallel-axis
    /// theorem. Two massless bodies (a rotor's inertia lumped as a body) make a massless one whose
    /// inertia is the sum of theirs, which no shift of the reference point changes.
    pub fn combine(&self, other: &MassProperties) -> MassProperties {
        let mass = self.mass + other.mass;
        if mass == 0.0 {
            return MassProperties {
                mass,
                com: self.com,
                inertia: core::array::from_fn(|i| self.inertia[i] + other.inertia[i]),
            };
        }
        let com: [f64; 3] = core::array::from_fn(|i| (self.mass * self.com[i] + other.mass * other.com[i]) / mass);
        let (a, b) = (self.inertia_about(com), other.inertia_about(com));
        MassProperties { mass, com, inertia: core::array::from_fn(|i| a[i] + b[i]) }
    }
}
