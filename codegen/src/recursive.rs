//! Recursive algorithms unrolled into an expression [`Graph`], for chains whose closed forms
//! swell (spatial arms): forward kinematics by composing frames, the geometric Jacobian, the
//! mass matrix by the composite-rigid-body algorithm, and derivatives by forward
//! differentiation of the graph itself.
//!
//! The chain is first reduced to its joint frames ([`JointFrames`]): one frame per joint
//! variable, just after the joint's motion, whose z axis is the joint axis. Between two joint
//! frames sits one constant rigid transform (fixed rows and the constant DH factors fold into
//! it), and every body is lumped into the joint frame it rides on, numerically. The graph then
//! only ever multiplies by constants (folded when 0 or ±1) and by the joints' sines and cosines.

use eomgen_runtime::chain::{Chain, Factor, Variable, cos_sin_snapped};
use eomgen_runtime::geometry::MassProperties;

use crate::expr::{Arg, Graph, Id, Node};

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

    /// One factor of a DH row as a transform.
    pub(crate) fn of_factor(factor: Factor) -> Rigid {
        let rotation = |axis_x: bool, angle: f64| {
            let (c, s) = cos_sin_snapped(angle);
            if axis_x {
                [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
            } else {
                [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
            }
        };
        match factor {
            Factor::RotX(angle) => Rigid { rotation: rotation(true, angle), ..Rigid::IDENTITY },
            Factor::RotZ(angle) => Rigid { rotation: rotation(false, angle), ..Rigid::IDENTITY },
            Factor::TransX(a) => Rigid { translation: [a, 0.0, 0.0], ..Rigid::IDENTITY },
            Factor::TransZ(d) => Rigid { translation: [0.0, 0.0, d], ..Rigid::IDENTITY },
        }
    }

    /// `self · other`.
    pub(crate) fn then(&self, other: &Rigid) -> Rigid {
        let (ra, rb) = (&self.rotation, &other.rotation);
        let rotation = std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| ra[i][k] * rb[k][j]).sum()));
        Rigid { rotation, translation: self.apply(other.translation) }
    }

    /// A point of the child frame in the parent frame.
    fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|i| self.translation[i] + (0..3).map(|k| self.rotation[i][k] * p[k]).sum::<f64>())
    }

    /// A body given in the child frame, in the parent frame's coordinates.
    fn carry(&self, body: &MassProperties) -> MassProperties {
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
}

/// One joint variable's frame, just after the joint's motion.
#[derive(Clone, Debug, PartialEq)]
pub struct JointFrame {
    /// The variable's index in `q`.
    pub joint: usize,
    /// Rotation about, or translation along, this frame's z axis.
    pub variable: Variable,
    /// The constant part of the moving factor (`θ` or `d`) the variable adds to.
    pub offset: f64,
    /// From the previous joint frame (or the base) to this frame before its motion.
    pub before: Rigid,
    /// Every body riding on this frame (up to the next joint), lumped, in its coordinates.
    pub body: Option<MassProperties>,
}

/// The chain as its joint frames, with each DH row's frame located on one of them.
#[derive(Clone, Debug, PartialEq)]
pub struct JointFrames {
    /// In `q` order.
    pub joints: Vec<JointFrame>,
    /// For each row, the joint frame its frame rides on (`None`: the base) and where it sits.
    pub rows: Vec<(Option<usize>, Rigid)>,
    /// The bodies on rows before the first joint, in the base frame (they never move).
    pub base_body: Option<MassProperties>,
}

impl JointFrames {
    /// Reduces a valid chain.
    pub fn new(chain: &Chain) -> JointFrames {
        let mut joints: Vec<JointFrame> = Vec::new();
        let mut rows = Vec::with_capacity(chain.rows.len());
        let mut base_body = None;
        let mut since_joint = Rigid::IDENTITY;
        let indices = chain.joint_indices();
        for (row, joint) in chain.rows.iter().zip(indices) {
            let (factors, moving) = row.factors(chain.convention);
            for (k, &factor) in factors.iter().enumerate() {
                if Some(k) == moving
                    && let (Some(joint), Some(variable)) = (joint, row.kind.variable())
                {
                    let offset = match variable {
                        Variable::Angle => row.dh.theta,
                        Variable::Displacement => row.dh.d,
                    };
                    joints.push(JointFrame { joint, variable, offset, before: since_joint, body: None });
                    since_joint = Rigid::IDENTITY;
                } else {
                    since_joint = since_joint.then(&Rigid::of_factor(factor));
                }
            }
            let on = joints.len().checked_sub(1);
            rows.push((on, since_joint));
            if let Some(link) = &row.link {
                let body = since_joint.carry(link);
                let slot = match on {
                    Some(j) => &mut joints[j].body,
                    None => &mut base_body,
                };
                *slot = Some(slot.as_ref().map_or(body, |other| other.combine(&body)));
            }
        }
        JointFrames { joints, rows, base_body }
    }
}

/// A 3-vector of nodes.
pub type Vector = [Id; 3];
/// A row-major 3×3 matrix of nodes.
pub type Matrix = [[Id; 3]; 3];

/// A frame's pose in the base frame, as nodes.
#[derive(Clone, Copy, Debug)]
pub struct Pose {
    /// Row-major rotation: the frame's axes are its columns.
    pub rotation: Matrix,
    /// The frame's origin, m.
    pub origin: Vector,
}

/// Small linear algebra on graph nodes.
pub struct Algebra<'g> {
    /// The graph the nodes live in.
    pub g: &'g mut Graph,
}

impl Algebra<'_> {
    fn k(&mut self, x: f64) -> Id {
        self.g.constant(x)
    }

    pub(crate) fn vector(&mut self, v: [f64; 3]) -> Vector {
        v.map(|x| self.g.constant(x))
    }

    fn matrix(&mut self, m: [[f64; 3]; 3]) -> Matrix {
        m.map(|row| self.vector(row))
    }

    pub(crate) fn add(&mut self, a: Vector, b: Vector) -> Vector {
        std::array::from_fn(|i| self.g.add(&[a[i], b[i]]))
    }

    fn sub(&mut self, a: Vector, b: Vector) -> Vector {
        std::array::from_fn(|i| self.g.sub(a[i], b[i]))
    }

    pub(crate) fn scale(&mut self, k: Id, v: Vector) -> Vector {
        v.map(|x| self.g.mul(&[k, x]))
    }

    fn dot(&mut self, a: Vector, b: Vector) -> Id {
        let terms: Vec<Id> = (0..3).map(|i| self.g.mul(&[a[i], b[i]])).collect();
        self.g.add(&terms)
    }

    pub(crate) fn cross(&mut self, a: Vector, b: Vector) -> Vector {
        std::array::from_fn(|i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let (p, m) = (self.g.mul(&[a[j], b[k]]), self.g.mul(&[a[k], b[j]]));
            self.g.sub(p, m)
        })
    }

    /// `m v`.
    fn apply(&mut self, m: &Matrix, v: Vector) -> Vector {
        std::array::from_fn(|i| self.dot(m[i], v))
    }

    /// `a b`.
    fn product(&mut self, a: &Matrix, b: &Matrix) -> Matrix {
        std::array::from_fn(|i| std::array::from_fn(|j| self.dot(a[i], [b[0][j], b[1][j], b[2][j]])))
    }

    fn transpose(m: &Matrix) -> Matrix {
        std::array::from_fn(|i| std::array::from_fn(|j| m[j][i]))
    }

    /// `Rz(c, s)` as a matrix.
    fn rot_z(&mut self, (c, s): (Id, Id)) -> Matrix {
        let (zero, one) = (self.k(0.0), self.k(1.0));
        let minus_s = self.g.neg(s);
        [[c, minus_s, zero], [s, c, zero], [zero, zero, one]]
    }
}

/// `(cos, sin)` of `q[joint] + offset` as nodes, by the addition formulas when there is an
/// offset.
pub fn joint_angle(g: &mut Graph, joint: usize, offset: f64, dof: usize) -> (Id, Id) {
    let mut freq = vec![0; dof];
    freq[joint] = 1;
    let (c, s) = g.harmonic(&freq);
    let (co, so) = cos_sin_snapped(offset);
    if (co, so) == (1.0, 0.0) {
        return (c, s);
    }
    let (kc, ks) = (g.constant(co), g.constant(so));
    let (c_co, s_so, s_co, c_so) = (g.mul(&[c, kc]), g.mul(&[s, ks]), g.mul(&[s, kc]), g.mul(&[c, ks]));
    (g.sub(c_co, s_so), g.add(&[s_co, c_so]))
}

/// A joint's motion as a transform of nodes: `Rz(q + θ₀)` or `Tz(q + d₀)`.
fn motion(v: &mut Algebra, frame: &JointFrame, dof: usize) -> (Matrix, Vector) {
    match frame.variable {
        Variable::Angle => {
            let cs = joint_angle(v.g, frame.joint, frame.offset, dof);
            (v.rot_z(cs), v.vector([0.0; 3]))
        }
        Variable::Displacement => {
            let q = v.g.input(Arg::Q, frame.joint);
            let d0 = v.k(frame.offset);
            let d = v.g.add(&[q, d0]);
            let zero = v.k(0.0);
            (v.matrix(Rigid::IDENTITY.rotation), [zero, zero, d])
        }
    }
}

/// `pose · (rotation, translation)`.
fn compose(v: &mut Algebra, pose: &Pose, (rotation, translation): (&Matrix, Vector)) -> Pose {
    let moved = v.apply(&pose.rotation, translation);
    Pose { rotation: v.product(&pose.rotation, rotation), origin: v.add(pose.origin, moved) }
}

fn constant(v: &mut Algebra, rigid: &Rigid) -> (Matrix, Vector) {
    (v.matrix(rigid.rotation), v.vector(rigid.translation))
}

/// Each joint frame's pose in the base frame, after its motion.
pub fn joint_poses(v: &mut Algebra, frames: &JointFrames) -> Vec<Pose> {
    let dof = frames.joints.len();
    let identity = constant(v, &Rigid::IDENTITY);
    let mut pose = Pose { rotation: identity.0, origin: identity.1 };
    let mut poses = Vec::with_capacity(dof);
    for frame in &frames.joints {
        let (r, p) = constant(v, &frame.before);
        pose = compose(v, &pose, (&r, p));
        let (r, p) = motion(v, frame, dof);
        pose = compose(v, &pose, (&r, p));
        poses.push(pose);
    }
    poses
}

/// Each DH row's frame in the base frame (the last one is the tool frame).
pub fn row_poses(v: &mut Algebra, frames: &JointFrames, joints: &[Pose]) -> Vec<Pose> {
    let identity = constant(v, &Rigid::IDENTITY);
    let base = Pose { rotation: identity.0, origin: identity.1 };
    frames
        .rows
        .iter()
        .map(|(on, rigid)| {
            let carrier = on.map_or(base, |j| joints[j]);
            let (r, p) = constant(v, rigid);
            compose(v, &carrier, (&r, p))
        })
        .collect()
}

/// The geometric Jacobian of `point` (base frame) on the body of the last joint: one column
/// per joint, `[vx, vy, vz, ωx, ωy, ωz]`.
pub fn jacobian(v: &mut Algebra, frames: &JointFrames, joints: &[Pose], point: Vector) -> Vec<[Id; 6]> {
    frames
        .joints
        .iter()
        .zip(joints)
        .map(|(frame, pose)| {
            let z = [pose.rotation[0][2], pose.rotation[1][2], pose.rotation[2][2]];
            let zero = v.k(0.0);
            match frame.variable {
                Variable::Angle => {
                    let arm = v.sub(point, pose.origin);
                    let [x, y, w] = v.cross(z, arm);
                    [x, y, w, z[0], z[1], z[2]]
                }
                Variable::Displacement => [z[0], z[1], z[2], zero, zero, zero],
            }
        })
        .collect()
}

/// A rigid body's spatial inertia about a frame's origin, in its axes: mass, first moment
/// `h = m c` and rotational inertia `Ī = I_c + m (|c|² 1 − c cᵀ)`.
#[derive(Clone, Copy)]
struct SpatialInertia {
    mass: Id,
    h: Vector,
    ibar: Matrix,
}

impl SpatialInertia {
    fn of(v: &mut Algebra, body: &MassProperties) -> SpatialInertia {
        let c = body.com;
        let m = body.mass;
        let c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        let tensor = body.tensor();
        let ibar = std::array::from_fn(|i| {
            std::array::from_fn(|j| tensor[i][j] + m * (if i == j { c2 } else { 0.0 } - c[i] * c[j]))
        });
        SpatialInertia { mass: v.k(m), h: v.vector(c.map(|x| m * x)), ibar: v.matrix(ibar) }
    }

    fn add(&self, v: &mut Algebra, other: &SpatialInertia) -> SpatialInertia {
        let mass = v.g.add(&[self.mass, other.mass]);
        let h = v.add(self.h, other.h);
        let ibar = std::array::from_fn(|i| std::array::from_fn(|j| v.g.add(&[self.ibar[i][j], other.ibar[i][j]])));
        SpatialInertia { mass, h, ibar }
    }

    /// The inertia of a child frame's body about its parent's origin, in the parent's axes;
    /// the child's axes are `rotation` and its origin `p` in the parent.
    fn seen_from_parent(&self, v: &mut Algebra, rotation: &Matrix, p: Vector) -> SpatialInertia {
        let hr = v.apply(rotation, self.h);
        let mp = v.scale(self.mass, p);
        let h = v.add(hr, mp);
        // Ī' = R Ī Rᵀ + m (|p|² 1 − p pᵀ) + 2 (pᵀ h_r) 1 − h_r pᵀ − p h_rᵀ
        let rotated = {
            let ri = v.product(rotation, &self.ibar);
            v.product(&ri, &Algebra::transpose(rotation))
        };
        let p2 = v.dot(p, p);
        let ph = v.dot(p, hr);
        let two = v.k(2.0);
        let diagonal = {
            let m_p2 = v.g.mul(&[self.mass, p2]);
            let two_ph = v.g.mul(&[two, ph]);
            v.g.add(&[m_p2, two_ph])
        };
        let ibar = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let m_pp = v.g.mul(&[self.mass, p[i], p[j]]);
                let (hp, ph) = (v.g.mul(&[hr[i], p[j]]), v.g.mul(&[p[i], hr[j]]));
                let mut terms = vec![rotated[i][j], v.g.neg(m_pp), v.g.neg(hp), v.g.neg(ph)];
                if i == j {
                    terms.push(diagonal);
                }
                v.g.add(&terms)
            })
        });
        SpatialInertia { mass: self.mass, h, ibar }
    }
}

/// Where joint frame `k` sits in joint frame `k − 1` (or the base): its axes and origin.
fn relative(v: &mut Algebra, frame: &JointFrame, dof: usize) -> (Matrix, Vector) {
    let (rb, pb) = constant(v, &frame.before);
    let (rm, pm) = motion(v, frame, dof);
    let moved = v.apply(&rb, pm);
    (v.product(&rb, &rm), v.add(pb, moved))
}

/// Each joint frame relative to the one before ([`relative`]), and the composite body of each
/// joint (its own body and everything beyond it) about its frame's origin, in its axes, from
/// the tip in.
fn composites(v: &mut Algebra, frames: &JointFrames) -> (Vec<(Matrix, Vector)>, Vec<SpatialInertia>) {
    let dof = frames.joints.len();
    let zero_body = {
        let zero = v.k(0.0);
        SpatialInertia { mass: zero, h: [zero; 3], ibar: [[zero; 3]; 3] }
    };
    let relatives: Vec<(Matrix, Vector)> = frames.joints.iter().map(|frame| relative(v, frame, dof)).collect();
    let mut composite = vec![zero_body; dof];
    for k in (0..dof).rev() {
        let own = frames.joints[k].body.as_ref().map_or(zero_body, |body| SpatialInertia::of(v, body));
        composite[k] = match k + 1 < dof {
            true => {
                let (r, p) = relatives[k + 1];
                let child = composite[k + 1].seen_from_parent(v, &r, p);
                own.add(v, &child)
            }
            false => own,
        };
    }
    (relatives, composite)
}

/// The gravity torques by composite first moments (friction and armature do not enter): joint
/// `k` holds the weight of everything beyond it, which acts at that composite body's centre of
/// mass, so `τₖ = (gₖ × hₖ)_z` for a revolute joint and `−Mₖ (gₖ)_z` for a prismatic one, with
/// `Mₖ`, `hₖ` the composite body's mass and first moment about joint frame `k`'s origin and
/// `gₖ` the field in its axes. Only the field goes outwards and only first moments come in, so
/// the last joint's angle drops out where the last body's centre of mass is on its axis.
pub fn gravity(v: &mut Algebra, frames: &JointFrames, field: [f64; 3]) -> Vec<Id> {
    let (relatives, composite) = composites(v, frames);
    let mut g = v.vector(field);
    frames
        .joints
        .iter()
        .zip(relatives.iter().zip(&composite))
        .map(|(frame, ((rotation, _), body))| {
            g = v.apply(&Algebra::transpose(rotation), g);
            match frame.variable {
                Variable::Angle => v.cross(g, body.h)[2],
                Variable::Displacement => {
                    let weight = v.g.mul(&[body.mass, g[2]]);
                    v.g.neg(weight)
                }
            }
        })
        .collect()
}

/// The joint-space mass matrix by the composite-rigid-body algorithm (armature not included),
/// row-major, both triangles.
pub fn mass_matrix(v: &mut Algebra, frames: &JointFrames) -> Vec<Vec<Id>> {
    let dof = frames.joints.len();
    let (relatives, composite) = composites(v, frames);
    let zero = v.k(0.0);
    let mut m = vec![vec![zero; dof]; dof];
    for k in 0..dof {
        let ic = composite[k];
        // The wrench (moment n, force f) that accelerates the composite body of k at unit q̈ₖ.
        let z = [v.k(0.0), v.k(0.0), v.k(1.0)];
        let (mut n, mut f) = match frames.joints[k].variable {
            Variable::Angle => ([ic.ibar[0][2], ic.ibar[1][2], ic.ibar[2][2]], v.cross(z, ic.h)),
            Variable::Displacement => (v.cross(ic.h, z), v.scale(ic.mass, z)),
        };
        let project = |frame: &JointFrame, n: Vector, f: Vector| match frame.variable {
            Variable::Angle => n[2],
            Variable::Displacement => f[2],
        };
        m[k][k] = project(&frames.joints[k], n, f);
        for j in (0..k).rev() {
            // From frame j + 1 to frame j: f' = R f, n' = R n + p × f'.
            let (r, p) = relatives[j + 1];
            f = v.apply(&r, f);
            let rn = v.apply(&r, n);
            let pf = v.cross(p, f);
            n = v.add(rn, pf);
            m[j][k] = project(&frames.joints[j], n, f);
            m[k][j] = m[j][k];
        }
    }
    m
}

/// `∂y/∂x` for each output `y`, by forward differentiation over the graph; `x` is an input
/// (`Arg::Q` differentiates through the joints' sines and cosines too).
pub fn derivative(g: &mut Graph, outputs: &[Id], (arg, index): (Arg, usize), dof: usize) -> Vec<Id> {
    let mut unit = vec![0; dof];
    if index < dof {
        unit[index] = 1;
    }
    let reachable = g.reachable(outputs);
    let mut d: std::collections::HashMap<Id, Id> = std::collections::HashMap::with_capacity(reachable.len());
    let zero = g.constant(0.0);
    for id in reachable {
        let dx = |d: &std::collections::HashMap<Id, Id>, x: Id| d.get(&x).copied().unwrap_or(zero);
        let derivative = match g.node(id).clone() {
            Node::Const(_) | Node::Sign(_) => zero,
            Node::Input(a, i) => g.constant(if (a, i) == (arg, index) { 1.0 } else { 0.0 }),
            Node::Cos(j) if arg == Arg::Q && j == index => {
                let sin = g.harmonic(&unit).1;
                g.neg(sin)
            }
            Node::Sin(j) if arg == Arg::Q && j == index => g.harmonic(&unit).0,
            Node::Cos(_) | Node::Sin(_) => zero,
            Node::Add(ops) => {
                let terms: Vec<Id> = ops.iter().map(|&x| dx(&d, x)).collect();
                g.add(&terms)
            }
            Node::Mul(ops) => {
                let mut terms = Vec::new();
                for (i, &x) in ops.iter().enumerate() {
                    let dxi = dx(&d, x);
                    if g.as_constant(dxi) == Some(0.0) {
                        continue;
                    }
                    let mut factors: Vec<Id> =
                        ops.iter().enumerate().filter(|&(l, _)| l != i).map(|(_, &y)| y).collect();
                    factors.push(dxi);
                    terms.push(g.mul(&factors));
                }
                g.add(&terms)
            }
            Node::Neg(a) => {
                let da = dx(&d, a);
                g.neg(da)
            }
            Node::Div(a, b) => {
                // (a/b)' = a'/b − (a/b) b'/b
                let (da, db) = (dx(&d, a), dx(&d, b));
                let first = g.div(da, b);
                let ratio_db = g.mul(&[id, db]);
                let second = g.div(ratio_db, b);
                g.sub(first, second)
            }
            Node::Atan2(y, x) => {
                // (x y' − y x') / (x² + y²)
                let (dy, dxx) = (dx(&d, y), dx(&d, x));
                let (xdy, ydx) = (g.mul(&[x, dy]), g.mul(&[y, dxx]));
                let numerator = g.sub(xdy, ydx);
                let (xx, yy) = (g.mul(&[x, x]), g.mul(&[y, y]));
                let r2 = g.add(&[xx, yy]);
                g.div(numerator, r2)
            }
        };
        d.insert(id, derivative);
    }
    outputs.iter().map(|o| d.get(o).copied().unwrap_or(zero)).collect()
}

/// The Coriolis matrix from the Christoffel symbols of `m` (so that `Ṁ − 2C` is skew):
/// `C_ij = Σ_k ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k`, row-major.
pub fn coriolis_matrix(g: &mut Graph, m: &[Vec<Id>]) -> Vec<Vec<Id>> {
    let dof = m.len();
    let flat: Vec<Id> = m.concat();
    let dm: Vec<Vec<Id>> = (0..dof).map(|k| derivative(g, &flat, (Arg::Q, k), dof)).collect();
    let half = g.constant(0.5);
    (0..dof)
        .map(|i| {
            (0..dof)
                .map(|j| {
                    let terms: Vec<Id> = (0..dof)
                        .map(|k| {
                            let sum = g.add(&[dm[k][i * dof + j], dm[j][i * dof + k]]);
                            let christoffel = g.sub(sum, dm[i][j * dof + k]);
                            let qd = g.input(Arg::Qd, k);
                            g.mul(&[half, christoffel, qd])
                        })
                        .collect();
                    g.add(&terms)
                })
                .collect()
        })
        .collect()
}

/// `½ q̇ᵀ M q̇`, each off-diagonal pair once.
pub fn kinetic_energy(g: &mut Graph, m: &[Vec<Id>]) -> Id {
    let half = g.constant(0.5);
    let mut terms = Vec::new();
    for (i, row) in m.iter().enumerate() {
        let qd_i = g.input(Arg::Qd, i);
        terms.push(g.mul(&[half, row[i], qd_i, qd_i]));
        for (j, &m_ij) in row.iter().enumerate().skip(i + 1) {
            let qd_j = g.input(Arg::Qd, j);
            terms.push(g.mul(&[m_ij, qd_i, qd_j]));
        }
    }
    g.add(&terms)
}

/// `V = −Σ_b m_b gᵀ p_b` over every body, J: each joint frame's lumped body at its centre of
/// mass `p + R c`, and the base's bodies, which never move.
pub fn potential_energy(v: &mut Algebra, frames: &JointFrames, joints: &[Pose], gravity: [f64; 3]) -> Id {
    let mut terms = Vec::new();
    if let Some(base) = &frames.base_body {
        let height: f64 = (0..3).map(|k| gravity[k] * base.com[k]).sum();
        terms.push(v.k(-base.mass * height));
    }
    let g = v.vector(gravity);
    for (frame, pose) in frames.joints.iter().zip(joints) {
        let Some(body) = &frame.body else { continue };
        let c = v.vector(body.com);
        let offset = v.apply(&pose.rotation, c);
        let com = v.add(pose.origin, offset);
        let height = v.dot(g, com);
        let minus_m = v.k(-body.mass);
        terms.push(v.g.mul(&[minus_m, height]));
    }
    v.g.add(&terms)
}
