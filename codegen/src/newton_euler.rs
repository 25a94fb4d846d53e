//! The recursive Newton–Euler algorithm, unrolled symbolically into an expression [`Graph`]:
//! inverse dynamics in O(N) operations, where the closed-form `M q̈ + C q̇ + g` grows as N³.
//!
//! Each row is split into elementary steps — a constant rigid transform, a rotation about z by
//! the joint angle, or a translation along z by the joint position — and velocities and
//! accelerations are carried outwards through them, forces and moments inwards (Craig's
//! formulation, every vector in the frame it belongs to). The graph folds every multiplication
//! by a constant 0 or ±1, so the planar structure (ω along z, accelerations in the plane) costs
//! nothing: what remains is what a person would write by hand for this chain.

use eomgen_runtime::chain::{Chain, Convention, Factor, Row, Variable};

use crate::expr::{Arg, Graph, Id};
use crate::recursive::{Algebra, Rigid, Vector, joint_angle};

type Rotation = [[f64; 3]; 3];

/// One elementary step of a row.
enum Step {
    /// A constant rigid transform: the child frame's axes `rotation` and origin `translation`
    /// in the parent frame.
    Fixed { rotation: Rotation, translation: [f64; 3] },
    /// A rotation about z by `q[joint] + offset`.
    Revolute { joint: usize, offset: f64 },
    /// A translation along z by `q[joint] + offset`.
    Prismatic { joint: usize, offset: f64 },
}

fn fixed(factors: &[Factor]) -> Option<Step> {
    let Rigid { rotation, translation } =
        factors.iter().fold(Rigid::IDENTITY, |t, &factor| t.then(&Rigid::of_factor(factor)));
    (Rigid { rotation, translation } != Rigid::IDENTITY).then_some(Step::Fixed { rotation, translation })
}

/// The steps of one row, in order from its parent frame to its own: the moving factor of
/// [`Row::factors`] as a joint step, the constant factors on either side of it each composed
/// into one fixed step.
fn steps(row: &Row, convention: Convention, joint: Option<usize>) -> Vec<Step> {
    let (factors, moving) = row.factors(convention);
    let joint_step = joint.zip(row.kind.variable()).map(|(joint, variable)| match variable {
        Variable::Angle => Step::Revolute { joint, offset: row.dh.theta },
        Variable::Displacement => Step::Prismatic { joint, offset: row.dh.d },
    });
    match moving {
        Some(k) => fixed(&factors[..k]).into_iter().chain(joint_step).chain(fixed(&factors[k + 1..])).collect(),
        None => fixed(&factors).into_iter().collect(),
    }
}

/// The recursion's steps on the vector algebra of [`crate::recursive`].
impl Algebra<'_> {
    fn zero(&mut self) -> Vector {
        self.vector([0.0; 3])
    }

    /// `R v` for a constant rotation.
    fn rotate(&mut self, r: &Rotation, v: Vector) -> Vector {
        std::array::from_fn(|i| {
            let terms: Vec<Id> = (0..3)
                .map(|k| {
                    let c = self.g.constant(r[i][k]);
                    self.g.mul(&[c, v[k]])
                })
                .collect();
            self.g.add(&terms)
        })
    }

    /// `Rᵀ v` for a constant rotation.
    fn rotate_back(&mut self, r: &Rotation, v: Vector) -> Vector {
        let transpose = std::array::from_fn(|i| std::array::from_fn(|j| r[j][i]));
        self.rotate(&transpose, v)
    }

    /// `Rz(θ) v` (`sign = 1`) or `Rz(θ)ᵀ v` (`sign = −1`) with `c = cos θ`, `s = sin θ` nodes.
    fn rotate_z(&mut self, (c, s): (Id, Id), sign: f64, v: Vector) -> Vector {
        let s = if sign < 0.0 { self.g.neg(s) } else { s };
        let (cx, sy, sx, cy) =
            (self.g.mul(&[c, v[0]]), self.g.mul(&[s, v[1]]), self.g.mul(&[s, v[0]]), self.g.mul(&[c, v[1]]));
        [self.g.sub(cx, sy), self.g.add(&[sx, cy]), v[2]]
    }

    /// `m · v` for a constant 3×3 matrix (an inertia tensor).
    fn inertia(&mut self, m: &[[f64; 3]; 3], v: Vector) -> Vector {
        self.rotate(m, v)
    }

    /// `a + ω̇ × r + ω × (ω × r)`: the acceleration of the point `r` of a frame moving with
    /// `motion` (axes of that frame), as `a + U r` with `U = [ω̇]× + [ω]×²` (Khalil's form:
    /// `U` is built once per motion, the graph sharing it between the points of one frame).
    fn point_acceleration(&mut self, motion: &Motion, r: Vector) -> Vector {
        let u = self.tangential(motion);
        std::array::from_fn(|i| {
            let mut terms: Vec<Id> = (0..3).map(|j| self.g.mul(&[u[i][j], r[j]])).collect();
            terms.insert(0, motion.a[i]);
            self.g.add(&terms)
        })
    }

    /// `U = [ω̇]× + [ω]×²`, where `[ω]×² = ω ωᵀ − |ω|² I`.
    fn tangential(&mut self, motion: &Motion) -> [[Id; 3]; 3] {
        let (w, dw) = (motion.w, motion.dw);
        let square = |v: &mut Self, i: usize| v.g.mul(&[w[i], w[i]]);
        let squares: [Id; 3] = std::array::from_fn(|i| square(self, i));
        std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                if i == j {
                    let (k, l) = ((i + 1) % 3, (i + 2) % 3);
                    let sum = self.g.add(&[squares[k], squares[l]]);
                    self.g.neg(sum)
                } else {
                    // ([ω̇]×)ᵢⱼ = ±ω̇ₖ for the third index k: + when (i, j, k) is cyclic.
                    let k = 3 - i - j;
                    let product = self.g.mul(&[w[i], w[j]]);
                    if (i + 1) % 3 == j { self.g.sub(product, dw[k]) } else { self.g.add(&[product, dw[k]]) }
                }
            })
        })
    }
}

/// Velocities and accelerations of a frame, in its own axes.
#[derive(Clone, Copy)]
struct Motion {
    w: Vector,
    dw: Vector,
    /// Linear acceleration of the frame's origin, gravity included as a base acceleration.
    a: Vector,
}

/// Names the non-constant components of a frame's vector: `w3z` for row 3's ω_z.
fn name_vector(g: &Graph, name: &mut impl FnMut(Id, String), symbol: &str, row: usize, vector: Vector) {
    for (axis, &id) in ["x", "y", "z"].iter().zip(&vector) {
        if g.as_constant(id).is_none() {
            name(id, format!("{symbol}{}{axis}", row + 1));
        }
    }
}

/// Joint torques (forces) `τ = M q̈ + C q̇ + g` without friction or armature, as graph nodes,
/// by one outward and one inward pass. `qd` and `qdd` supply the velocity and acceleration
/// nodes (inputs, or zeros for the bias or the gravity terms alone).
///
/// `name` is told the quantities of each row's frame `k` (1-based) worth a name in emitted code:
/// `w3z` (ω), `dw3z` (ω̇), `a3x` (origin acceleration), `f3x`, `n3z` (force and moment the
/// frame's body and those beyond it take), each in frame `k`'s axes.
/// `gravity` is the field to include (the chain's, or zero for the Coriolis terms alone).
pub fn inverse_dynamics(
    g: &mut Graph,
    chain: &Chain,
    qd: &[Id],
    qdd: &[Id],
    gravity: [f64; 3],
    name: &mut impl FnMut(Id, String),
) -> Vec<Id> {
    let rows: Vec<Vec<Step>> =
        chain.rows.iter().zip(chain.joint_indices()).map(|(row, joint)| steps(row, chain.convention, joint)).collect();
    let mut v = Algebra { g };
    let outward = outward(&mut v, chain.dof(), &rows, (qd, qdd), gravity, name);
    inward(&mut v, chain, &rows, &outward, name)
}

/// What the outward pass leaves for the inward one: each row's frame's motion, and the
/// `(cos, sin)` nodes of each revolute row's joint angle.
struct Outward {
    motions: Vec<Motion>,
    angles: Vec<Option<(Id, Id)>>,
}

/// The outward pass: the motion of each row's frame, gravity entering as an upward
/// acceleration of the base.
fn outward(
    v: &mut Algebra,
    dof: usize,
    rows: &[Vec<Step>],
    (qd, qdd): (&[Id], &[Id]),
    gravity: [f64; 3],
    name: &mut impl FnMut(Id, String),
) -> Outward {
    let mut motions: Vec<Motion> = Vec::with_capacity(rows.len());
    let mut angles: Vec<Option<(Id, Id)>> = vec![None; rows.len()];
    let mut motion = Motion { w: v.zero(), dw: v.zero(), a: v.vector(gravity.map(|x| -x)) };
    for (i, row_steps) in rows.iter().enumerate() {
        for step in row_steps {
            motion = match *step {
                Step::Fixed { ref rotation, translation } => {
                    let r = v.vector(translation);
                    let a = v.point_acceleration(&motion, r);
                    Motion {
                        w: v.rotate_back(rotation, motion.w),
                        dw: v.rotate_back(rotation, motion.dw),
                        a: v.rotate_back(rotation, a),
                    }
                }
                Step::Revolute { joint, offset } => {
                    let cs = joint_angle(v.g, joint, offset, dof);
                    angles[i] = Some(cs);
                    let qd = qd[joint];
                    let u = v.rotate_z(cs, -1.0, motion.w);
                    let dw_in = v.rotate_z(cs, -1.0, motion.dw);
                    // ω = Rᵀω⁻ + q̇ z;  ω̇ = Rᵀω̇⁻ + (Rᵀω⁻) × q̇ z + q̈ z.
                    let w = [u[0], u[1], v.g.add(&[u[2], qd])];
                    let (u1_qd, u0_qd) = (v.g.mul(&[u[1], qd]), v.g.mul(&[u[0], qd]));
                    let minus_u0_qd = v.g.neg(u0_qd);
                    let dw = [
                        v.g.add(&[dw_in[0], u1_qd]),
                        v.g.add(&[dw_in[1], minus_u0_qd]),
                        v.g.add(&[dw_in[2], qdd[joint]]),
                    ];
                    Motion { w, dw, a: v.rotate_z(cs, -1.0, motion.a) }
                }
                Step::Prismatic { joint, offset } => {
                    let r = joint_displacement(v, joint, offset);
                    let a = v.point_acceleration(&motion, r);
                    // + 2 ω × q̇ z + q̈ z
                    let qd = qd[joint];
                    let two_qd = {
                        let two = v.g.constant(2.0);
                        v.g.mul(&[two, qd])
                    };
                    let zero = v.g.constant(0.0);
                    let coriolis = v.cross(motion.w, [zero, zero, two_qd]);
                    let mut a = v.add(a, coriolis);
                    a[2] = v.g.add(&[a[2], qdd[joint]]);
                    Motion { w: motion.w, dw: motion.dw, a }
                }
            };
        }
        for (symbol, vector) in [("w", motion.w), ("dw", motion.dw), ("a", motion.a)] {
            name_vector(v.g, name, symbol, i, vector);
        }
        motions.push(motion);
    }
    Outward { motions, angles }
}

/// `[0, 0, q[joint] + offset]`: a prismatic step's translation.
fn joint_displacement(v: &mut Algebra, joint: usize, offset: f64) -> Vector {
    let q = v.g.input(Arg::Q, joint);
    let k = v.g.constant(offset);
    let d = v.g.add(&[q, k]);
    let zero = v.g.constant(0.0);
    [zero, zero, d]
}

/// The inward pass: the wrench each row's frame transmits to its parent, and from it the joint
/// torques.
fn inward(
    v: &mut Algebra,
    chain: &Chain,
    rows: &[Vec<Step>],
    outward: &Outward,
    name: &mut impl FnMut(Id, String),
) -> Vec<Id> {
    let zero_wrench = (v.zero(), v.zero());
    let mut carried = zero_wrench;
    let mut tau = vec![v.g.constant(0.0); chain.dof()];
    for (i, (row, row_steps)) in chain.rows.iter().zip(rows).enumerate().rev() {
        let (mut f, mut n) = carried;
        if let Some(link) = &row.link {
            let (force, moment) = body_wrench(v, &outward.motions[i], link.mass, link.com, &link.tensor());
            f = v.add(f, force);
            n = v.add(n, moment);
        }
        name_vector(v.g, name, "f", i, f);
        name_vector(v.g, name, "n", i, n);
        for step in row_steps.iter().rev() {
            (f, n) = match *step {
                Step::Fixed { ref rotation, translation } => {
                    let f_parent = v.rotate(rotation, f);
                    let r = v.vector(translation);
                    let n_rot = v.rotate(rotation, n);
                    let r_f = v.cross(r, f_parent);
                    (f_parent, v.add(n_rot, r_f))
                }
                Step::Revolute { joint, .. } => {
                    tau[joint] = n[2];
                    let cs = outward.angles[i].expect("set on the way out");
                    (v.rotate_z(cs, 1.0, f), v.rotate_z(cs, 1.0, n))
                }
                Step::Prismatic { joint, offset } => {
                    tau[joint] = f[2];
                    let r = joint_displacement(v, joint, offset);
                    let r_f = v.cross(r, f);
                    (f, v.add(n, r_f))
                }
            };
        }
        carried = (f, n);
    }
    tau
}

/// The force and moment (about the frame's origin) a body of `mass` with centre of mass `com`
/// and inertia `tensor` (about the centre of mass) takes to move with `motion`, all in the
/// frame's axes: `m a_c` and `I ω̇ + ω × I ω + c × m a_c`.
fn body_wrench(v: &mut Algebra, motion: &Motion, mass: f64, com: [f64; 3], tensor: &[[f64; 3]; 3]) -> (Vector, Vector) {
    let c = v.vector(com);
    let a_com = v.point_acceleration(motion, c);
    let mass = v.g.constant(mass);
    let force = v.scale(mass, a_com);
    let i_dw = v.inertia(tensor, motion.dw);
    let i_w = v.inertia(tensor, motion.w);
    let gyroscopic = v.cross(motion.w, i_w);
    let moment = v.add(i_dw, gyroscopic);
    let c_f = v.cross(c, force);
    (force, v.add(moment, c_f))
}
