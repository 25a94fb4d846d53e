//! The chain's standard dynamic parameters: what the dynamics are linear in. Per joint frame,
//! in Khalil and Dombre's order (*Modeling, Identification and Control of Robots*, 2002, §9.3),
//! thirteen numbers: the lumped body's inertia tensor about the origin of the frame of the body
//! after the joint ([`JointFrame::report`](super::frames::JointFrame::report)), in its axes
//! (`XX XY XZ YY YZ ZZ`, kg·m²), its first moments `m c` (`MX MY MZ`, kg·m), its mass `M` (kg),
//! and the joint's armature `IA`, viscous `FV` and Coulomb `FC` friction. The body on the base
//! never moves and has none.
//!
//! `τ = Y(q, q̇, q̈) π` exactly: the Newton–Euler equations of a body about its frame's origin,
//! `f = m a + U (m c)` and `n = I_O ω̇ + ω × I_O ω + (m c) × a`, are linear in `(I_O, m c, m)`.

use eomgen_runtime::geometry::MassProperties;

use super::frames::{JointFrames, Rigid};
use crate::algebra::Ring;
use crate::algebra::vector::{Linear, Matrix, Vector};

/// The standard parameters of one joint frame.
pub const PER_JOINT: usize = crate::algebra::graph::PARAMETERS_PER_JOINT;

/// The symbols of one joint frame's parameters, in order (joint `k`'s followed by its number).
pub const SYMBOLS: [&str; PER_JOINT] = ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M", "IA", "FV", "FC"];

/// Where the parameters of one joint frame sit in `π`.
pub mod at {
    /// The inertia tensor's six entries, `XX` first.
    pub const INERTIA: usize = 0;
    /// `MX`, `MY`, `MZ`.
    pub const FIRST_MOMENT: usize = 6;
    /// `M`.
    pub const MASS: usize = 9;
    /// `IA`.
    pub const ARMATURE: usize = 10;
    /// `FV`.
    pub const VISCOUS: usize = 11;
    /// `FC`.
    pub const COULOMB: usize = 12;
}

/// A rigid body's spatial inertia about a frame's origin, in its axes, as ring elements: mass,
/// first moment `h = m c` and rotational inertia `Ī = I_c + m (|c|² 1 − c cᵀ)`. Constants for a
/// described body ([`Inertial::of`]), or inputs of a graph, the standard parameters
/// ([`bodies`]), for the regressor and the functions of parameters given at run time.
#[derive(Clone, Copy, Debug)]
pub struct Inertial<E> {
    /// kg.
    pub mass: E,
    /// `m c`, kg·m.
    pub h: Vector<E>,
    /// About the frame's origin, kg·m².
    pub ibar: Matrix<E>,
}

/// The bodies an algorithm moves: the joint frames' own (their numbers fold into the products),
/// or one [`Inertial`] per joint frame, whose elements may be parameters.
#[derive(Clone, Copy)]
pub enum Bodies<'a, E> {
    Described,
    Given(&'a [Inertial<E>]),
}

impl<E: Copy> Bodies<'_, E> {
    /// Joint frame `k`'s body in `frames`, as constants of `r` where it is described; `None` for a
    /// described frame that carries none.
    pub fn of<R: Ring<E = E>>(&self, r: &mut R, frames: &JointFrames, k: usize) -> Option<Inertial<E>> {
        match self {
            Bodies::Described => frames.joints[k].body.as_ref().map(|body| Inertial::of(r, body)),
            Bodies::Given(given) => Some(given[k]),
        }
    }
}

impl<E: Copy> Inertial<E> {
    /// A described body as constants.
    pub fn of<R: Ring<E = E>>(r: &mut R, body: &MassProperties) -> Inertial<E> {
        let [xx, xy, xz, yy, yz, zz, mx, my, mz, m] = inertial(body);
        Inertial {
            mass: r.constant(m),
            h: r.vector([mx, my, mz]),
            ibar: r.matrix([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]),
        }
    }

    /// The body given about the origin of the frame `to` places (in the frame it is wanted in)
    /// and in its axes, about this frame's origin and in its axes: `m' = m`, `h' = R h + m p`,
    /// `Ī' = R Ī Rᵀ − [p]×[R h]× − [R h]×[p]× − m [p]×²`, linear in the body's numbers.
    pub fn carried<R: Ring<E = E>>(self, r: &mut R, to: &Rigid) -> Inertial<E> {
        if *to == Rigid::IDENTITY {
            return self;
        }
        let rotation = r.matrix(to.rotation);
        let p = r.vector(to.translation);
        let h = r.apply(&rotation, self.h);
        let mp = r.scale(self.mass, p);
        // R Ī Rᵀ, then `δᵢⱼ (2 p·g + m |p|²) − (gᵢ pⱼ + pᵢ gⱼ) − m pᵢ pⱼ` with `g = R h`.
        let turned = r.product(&rotation, &self.ibar);
        let turned: Matrix<E> = std::array::from_fn(|i| std::array::from_fn(|j| r.dot(turned[i], rotation[j])));
        let pg = r.dot(p, h);
        let two = r.constant(2.0);
        let twice_pg = r.mul(&[two, pg]);
        let p2 = r.constant(to.translation.iter().map(|x| x * x).sum());
        let mp2 = r.mul(&[self.mass, p2]);
        let diagonal = r.add(&[twice_pg, mp2]);
        let ibar = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let gp = r.mul(&[h[i], p[j]]);
                let pg = r.mul(&[p[i], h[j]]);
                let mpp = r.mul(&[mp[i], p[j]]);
                let off = r.add(&[gp, pg, mpp]);
                let on = if i == j { r.add(&[turned[i][j], diagonal]) } else { turned[i][j] };
                r.sub(on, off)
            })
        });
        Inertial { mass: self.mass, h: r.vadd(h, mp), ibar }
    }

    /// The body of joint frame `joint` from its parameters in `pi` (the whole vector), about the
    /// origin of the frame they are given in and in its axes.
    fn of_joint(pi: &[E], joint: usize) -> Inertial<E> {
        let p = &pi[joint * PER_JOINT..(joint + 1) * PER_JOINT];
        let [xx, xy, xz, yy, yz, zz] = std::array::from_fn(|i| p[at::INERTIA + i]);
        Inertial {
            mass: p[at::MASS],
            h: std::array::from_fn(|i| p[at::FIRST_MOMENT + i]),
            ibar: [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]],
        }
    }
}

/// The bodies the standard parameters `pi` (the whole vector, elements of `r`: inputs of a graph,
/// or constants) give, one per joint frame, about its origin and in its axes, where the
/// algorithms move them: each given in the frame of the body after its joint
/// ([`JointFrame::report`](super::frames::JointFrame::report)) and carried from there.
pub fn bodies<R: Ring>(r: &mut R, frames: &JointFrames, pi: &[R::E]) -> Vec<Inertial<R::E>> {
    frames.joints.iter().enumerate().map(|(k, frame)| Inertial::of_joint(pi, k).carried(r, &frame.report)).collect()
}

/// The name of standard parameter `p`: `ZZ2` for joint 2's `ZZ`.
pub fn name(p: usize) -> String {
    format!("{}{}", SYMBOLS[p % PER_JOINT], p / PER_JOINT + 1)
}

/// A body's thirteen numbers but the joint's: inertia about the origin (`Ī = I_c + m (|c|² 1 −
/// c cᵀ)`), first moments, mass.
pub fn inertial(body: &MassProperties) -> [f64; 10] {
    let (c, m) = (body.com, body.mass);
    let c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    let tensor = body.tensor();
    let ibar = |i: usize, j: usize| tensor[i][j] + m * (if i == j { c2 } else { 0.0 } - c[i] * c[j]);
    [ibar(0, 0), ibar(0, 1), ibar(0, 2), ibar(1, 1), ibar(1, 2), ibar(2, 2), m * c[0], m * c[1], m * c[2], m]
}

/// The chain's standard parameters `π`, joint frame after joint frame, as described: each body
/// in the frame of the body after its joint ([`JointFrame::report`](super::frames::JointFrame::report)).
pub fn standard(frames: &JointFrames) -> Vec<f64> {
    let mut pi = Vec::with_capacity(frames.dof() * PER_JOINT);
    for frame in &frames.joints {
        let body = frame.body.as_ref().map(|body| frame.report.inverse().carry(body));
        pi.extend(body.as_ref().map_or([0.0; 10], inertial));
        pi.extend([frame.armature, frame.friction.viscous, frame.friction.coulomb]);
    }
    pi
}
