//! Stresses in a link at its root section, from the wrench its joint carries
//! (`joint_wrenches` of a generated module) and the link's cross-section, by the beam theory of
//! a slender prismatic link. No `std`, no allocation.
//!
//! Assumptions, as a strength-of-materials textbook makes them (Timoshenko and Gere; Roark's
//! *Formulas for Stress and Strain* for the torsion of a solid rectangle):
//! - the link is a straight prismatic beam along its frame's x axis, long against its section,
//!   so plane sections stay plane and the stresses at a section follow from the force and
//!   moment it carries;
//! - the section that matters is the root, where the joint's wrench enters the link and the
//!   bending moment of a cantilevered link is largest; the joint's own parts and the stress
//!   concentration where the link meets them are not modelled;
//! - normal stress from the axial force and the two bending moments, `σ = N/A − M_z y/I_z +
//!   M_y z/I_y`, largest in magnitude at a corner of a rectangular section and on the rim of a
//!   round one; shear from torsion alone (the transverse shear forces, zero at the fibres where
//!   bending peaks, are left out): `τ = T / (2 A_m t)` in a thin-walled closed tube (Bredt), `τ =
//!   2 T / (π r³)` in a solid cylinder, Roark's formula in a solid rectangle;
//! - the von Mises stress `√(σ² + 3τ²)` of the largest normal and the largest torsional shear
//!   stress: exact for the tube and the cylinder, whose torsional shear is the same all round
//!   the wall or rim, and an upper bound for the solid rectangle, whose shear peaks mid-side.
//!
//! Units: m, N, N·m; stresses in Pa. The wrench is the one `joint_wrenches` gives: `[fx, fy,
//! fz, mx, my, mz]`, what the body before the joint exerts on the body after it, at the joint
//! frame's origin and in its axes. A [`RootSection`] says where the section is in that frame.
//!
//! ```
//! use eomgen_runtime::stress::{Profile, RootSection};
//!
//! // A 15 × 15 × 1 mm tube from the joint frame's origin along its x axis, holding 1 N at
//! // 0.13 m: the joint carries the force and its moment, 0.13 N·m about z.
//! let profile = Profile::Tube { width: 0.015, height: 0.015, wall: 0.001 };
//! let identity = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
//! let section = RootSection { profile, origin: [0.0; 3], axes: identity };
//! let stress = section.stress(&[0.0, 1.0, 0.0, 0.0, 0.0, 0.13]);
//! let second_moment = (0.015_f64.powi(4) - 0.013_f64.powi(4)) / 12.0;
//! assert!((stress.normal - 0.13 * 0.0075 / second_moment).abs() < 1e-6 * stress.normal);
//! assert_eq!(stress.torsion, 0.0);
//! ```

use crate::Real;
use crate::geometry::{Placed, Shape, hole};

/// A link's cross-section, in the plane of its y (width) and z (height) axes, centred on the
/// link's axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Profile {
    /// A solid rectangle.
    Rectangle {
        /// Along y, m.
        width: f64,
        /// Along z, m.
        height: f64,
    },
    /// A hollow rectangle, taken as thin-walled for torsion.
    Tube {
        /// The outer width, along y, m.
        width: f64,
        /// The outer height, along z, m.
        height: f64,
        /// The walls' thickness, m.
        wall: f64,
    },
    /// A solid circle.
    Circle {
        /// m.
        radius: f64,
    },
}

impl Profile {
    /// The section of a shape ([`Shape`]): `None` for a rod, which has none.
    pub fn of(shape: &Shape) -> Option<Profile> {
        match *shape {
            Shape::Box { width, height, .. } => Some(Profile::Rectangle { width, height }),
            Shape::Tube { width, height, wall, .. } => Some(Profile::Tube { width, height, wall }),
            Shape::Cylinder { radius, .. } => Some(Profile::Circle { radius }),
            Shape::Rod { .. } => None,
        }
    }

    /// The area, m².
    pub fn area(&self) -> f64 {
        match *self {
            Profile::Rectangle { width, height } => width * height,
            Profile::Tube { width, height, wall } => {
                let (inner_width, inner_height) = hole(width, height, wall);
                width * height - inner_width * inner_height
            }
            Profile::Circle { radius } => core::f64::consts::PI * radius * radius,
        }
    }

    /// The second moments of area about the section's y and z axes, `[I_y, I_z]`, m⁴.
    pub fn second_moments(&self) -> [f64; 2] {
        let rectangle = |w: f64, h: f64| [w * h * h * h / 12.0, h * w * w * w / 12.0];
        match *self {
            Profile::Rectangle { width, height } => rectangle(width, height),
            Profile::Tube { width, height, wall } => {
                let (inner_width, inner_height) = hole(width, height, wall);
                let (outer, hole) = (rectangle(width, height), rectangle(inner_width, inner_height));
                [outer[0] - hole[0], outer[1] - hole[1]]
            }
            Profile::Circle { radius } => {
                let i = core::f64::consts::PI * radius * radius * radius * radius / 4.0;
                [i, i]
            }
        }
    }

    /// The stresses of the section when the part of the link before it exerts `[fx, fy, fz,
    /// mx, my, mz]` on the part beyond it, about its centroid, in its axes ([`RootSection::wrench`]).
    /// The part beyond faces the joint (its outward normal is −x), so a pull, tension, is
    /// `fx < 0`: the axial force is `N = −fx`, the torque `mx`, the bending moments `my`, `mz`.
    pub fn stress(&self, [fx, _, _, torque, bending_y, bending_z]: [f64; 6]) -> Stress {
        let axial = -fx / self.area();
        let [i_y, i_z] = self.second_moments();
        let bending = match *self {
            Profile::Rectangle { width, height } | Profile::Tube { width, height, .. } => {
                bending_y.abs() * (height / 2.0) / i_y + bending_z.abs() * (width / 2.0) / i_z
            }
            Profile::Circle { radius } => hypot(bending_y, bending_z) * radius / i_y,
        };
        let torsion = match *self {
            Profile::Rectangle { width, height } => rectangle_torsion(torque.abs(), width, height),
            Profile::Tube { width, height, wall } => torque.abs() / (2.0 * (width - wall) * (height - wall) * wall),
            Profile::Circle { radius } => 2.0 * torque.abs() / (core::f64::consts::PI * radius * radius * radius),
        };
        let normal = axial.abs() + bending;
        Stress { axial, bending, normal, torsion, von_mises: Real::sqrt(normal * normal + 3.0 * torsion * torsion) }
    }
}

/// The largest shear stress of a solid `width` × `height` rectangle twisted by `torque`, at the
/// middle of its longer sides: Roark (7th ed., Table 10.7, case 4), for half-sides `a ≥ b`,
/// `τ = 3T / (8 a b²) · (1 + 0.6095 b/a + 0.8865 (b/a)² − 1.8023 (b/a)³ + 0.9100 (b/a)⁴)`
/// (a square's is `T / (0.208 s³)`).
fn rectangle_torsion(torque: f64, width: f64, height: f64) -> f64 {
    let (a, b) = (width.max(height) / 2.0, width.min(height) / 2.0);
    let r = b / a;
    let shape = 1.0 + r * (0.6095 + r * (0.8865 + r * (-1.8023 + r * 0.9100)));
    3.0 * torque / (8.0 * a * b * b) * shape
}

/// `√(a² + b²)`.
fn hypot(a: f64, b: f64) -> f64 {
    Real::sqrt(a * a + b * b)
}

/// The stresses at a section, Pa.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stress {
    /// The axial force over the area, `N / A`, positive in tension.
    pub axial: f64,
    /// The largest bending stress, `|M_y| c_z / I_y + |M_z| c_y / I_z` at the corner where both
    /// add (`|M| r / I` on a circle's rim).
    pub bending: f64,
    /// The largest normal stress in magnitude, `|N / A| + bending`.
    pub normal: f64,
    /// The largest shear stress from torsion.
    pub torsion: f64,
    /// The von Mises equivalent stress `√(normal² + 3 torsion²)`, to compare with the
    /// material's yield stress.
    pub von_mises: f64,
}

/// A link's root section: its profile, and where it is in its joint's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RootSection {
    /// The link's cross-section.
    pub profile: Profile,
    /// The section's centroid in the joint frame, m.
    pub origin: [f64; 3],
    /// The section's axes in the joint frame, as the columns of a row-major rotation: x along
    /// the link, y across its width, z across its height.
    pub axes: [[f64; 3]; 3],
}

impl RootSection {
    /// The root section of a link given by `placed` in its row's frame, that frame at `origin`
    /// with `axes` (columns, row-major) in the joint frame: the shape's end at `length / 2`
    /// back along x from its centroid, where a link that reaches from its joint along x starts
    /// (in the standard DH convention the row's frame is at the link's far end, in the modified
    /// one on the joint; either way the link runs along +x from its root). `None` for a rod.
    pub fn of(placed: &Placed, origin: [f64; 3], axes: [[f64; 3]; 3]) -> Option<RootSection> {
        let profile = Profile::of(&placed.shape)?;
        let [cx, cy, cz] = placed.centroid;
        let root = [cx - placed.shape.length() / 2.0, cy, cz];
        let origin = core::array::from_fn(|i| origin[i] + (0..3).map(|k| axes[i][k] * root[k]).sum::<f64>());
        Some(RootSection { profile, origin, axes })
    }

    /// The wrench at the section, `[fx, fy, fz, mx, my, mz]`: the force and moment that the
    /// part of the link before the section exerts on the part beyond it, about the section's
    /// centroid, in its axes; the joint's wrench moved there, nothing between the joint frame's
    /// origin and the section taking a share.
    pub fn wrench(&self, joint_wrench: &[f64; 6]) -> [f64; 6] {
        let [fx, fy, fz, mx, my, mz] = *joint_wrench;
        let (force, moment) = ([fx, fy, fz], [mx, my, mz]);
        // The moment about the centroid `p`: n − p × f; then both in the section's axes, Rᵀ v.
        let p = self.origin;
        let about = [
            moment[0] - (p[1] * force[2] - p[2] * force[1]),
            moment[1] - (p[2] * force[0] - p[0] * force[2]),
            moment[2] - (p[0] * force[1] - p[1] * force[0]),
        ];
        let local =
            |v: [f64; 3]| -> [f64; 3] { core::array::from_fn(|j| (0..3).map(|i| self.axes[i][j] * v[i]).sum()) };
        let (f, m) = (local(force), local(about));
        [f[0], f[1], f[2], m[0], m[1], m[2]]
    }

    /// The stresses at the section when its joint carries `joint_wrench` (`joint_wrenches`' row
    /// for the joint).
    pub fn stress(&self, joint_wrench: &[f64; 6]) -> Stress {
        self.profile.stress(self.wrench(joint_wrench))
    }
}
