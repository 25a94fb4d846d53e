//! The recursive Newton–Euler algorithm: inverse dynamics in O(N) operations, where the closed
//! form `M q̈ + C q̇ + g` grows as N³ (Craig's formulation, every vector in the frame it belongs
//! to; Khalil's `U` for the point accelerations).
//!
//! The outward pass carries each joint frame's velocities and accelerations through its
//! constant placement and its joint's motion; the inward pass carries the wrench each body and
//! those beyond it take back to the base, and projects it on each joint's motion subspace. Over
//! the graph every multiplication by a constant 0 or ±1 folds, so the planar structure (ω along
//! z, accelerations in the plane) costs nothing: what remains is what a person would write by
//! hand for this chain.

use crate::algebra::Ring;
use crate::algebra::vector::{Linear, Matrix, Pose, Vector};
use crate::model::frames::{JointFrames, Rigid};
use crate::model::parameters::{Bodies, Inertial};

/// A force and a moment about a frame's origin, in its axes.
pub type Wrench<E> = (Vector<E>, Vector<E>);

/// Velocities and accelerations of a frame, in its own axes.
#[derive(Clone, Copy)]
struct Motion<E> {
    w: Vector<E>,
    dw: Vector<E>,
    /// Linear acceleration of the frame's origin, gravity included as a base acceleration.
    a: Vector<E>,
    /// The joint frame it is the motion of, for names (`None`: the base, or a frame between a
    /// placement and a joint's motion).
    joint: Option<usize>,
}

/// `a + ω̇ × r + ω × (ω × r)`: the acceleration of the point `r` of a frame moving with `motion`
/// (axes of that frame), as `a + U r` with `U = [ω̇]× + [ω]×²` (Khalil's form: `U` is built once
/// per motion, shared between the points of one frame); `a` itself when `r` is zero.
fn point_acceleration<R: Ring>(r: &mut R, motion: &Motion<R::E>, p: Vector<R::E>) -> Vector<R::E> {
    if p.iter().all(|&x| r.as_constant(x) == Some(0.0)) {
        return motion.a;
    }
    let u = tangential(r, motion);
    if let Some(k) = motion.joint {
        for (i, row) in u.iter().enumerate() {
            for (j, &entry) in row.iter().enumerate() {
                r.name(entry, || format!("u{}_{}{}", k + 1, i + 1, j + 1));
            }
        }
    }
    std::array::from_fn(|i| {
        let mut terms: Vec<R::E> = (0..3).map(|j| r.mul(&[u[i][j], p[j]])).collect();
        terms.insert(0, motion.a[i]);
        r.add(&terms)
    })
}

/// `U = [ω̇]× + [ω]×²`, where `[ω]×² = ω ωᵀ − |ω|² I`.
fn tangential<R: Ring>(r: &mut R, motion: &Motion<R::E>) -> Matrix<R::E> {
    let (w, dw) = (motion.w, motion.dw);
    let squares: [R::E; 3] = std::array::from_fn(|i| r.mul(&[w[i], w[i]]));
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            if i == j {
                let (k, l) = ((i + 1) % 3, (i + 2) % 3);
                let sum = r.add(&[squares[k], squares[l]]);
                r.neg(sum)
            } else {
                // ([ω̇]×)ᵢⱼ = ±ω̇ₖ for the third index k: + when (i, j, k) is cyclic.
                let k = 3 - i - j;
                let product = r.mul(&[w[i], w[j]]);
                if (i + 1) % 3 == j { r.sub(product, dw[k]) } else { r.add(&[product, dw[k]]) }
            }
        })
    })
}

/// The motion of a frame at `child` in a frame moving with `motion`, the child fixed in it:
/// every vector in the child's axes.
fn carried<R: Ring>(r: &mut R, motion: &Motion<R::E>, child: &Pose<R::E>) -> Motion<R::E> {
    let a = point_acceleration(r, motion, child.origin);
    Motion {
        w: r.apply_transpose(&child.rotation, motion.w),
        dw: r.apply_transpose(&child.rotation, motion.dw),
        a: r.apply_transpose(&child.rotation, a),
        joint: None,
    }
}

/// Names the non-constant components of a joint frame's vector: `w3z` for joint 3's ω_z.
fn name_vector<R: Ring>(r: &mut R, symbol: &str, joint: usize, vector: Vector<R::E>) {
    for (axis, &id) in ["x", "y", "z"].iter().zip(&vector) {
        r.name(id, || format!("{symbol}{}{axis}", joint + 1));
    }
}

/// Joint torques (forces) `τ = M q̈ + C q̇ + g` without friction or armature, by one outward and
/// one inward pass ([`joint_wrenches`]), each joint's wrench projected on its motion subspace.
/// `qd` and `qdd` supply the velocities and accelerations (inputs, or zeros for the bias or the
/// gravity terms alone); `gravity` is the field to include (the chain's, or zero for the
/// Coriolis terms alone); `load` as for [`joint_wrenches`].
pub fn inverse_dynamics<R: Ring>(
    r: &mut R,
    frames: &JointFrames,
    motion: (&[R::E], &[R::E]),
    gravity: [f64; 3],
    load: Option<(usize, Wrench<R::E>)>,
    bodies: Bodies<'_, R::E>,
) -> Vec<R::E> {
    let wrenches = joint_wrenches(r, frames, motion, gravity, load, bodies);
    let mut tau = vec![r.constant(0.0); frames.dof()];
    for (frame, (f, n)) in frames.joints.iter().zip(wrenches) {
        let subspace = frame.joint.subspace();
        let (angular, linear) = (r.vector(subspace.angular), r.vector(subspace.linear));
        let (about, along) = (r.dot(angular, n), r.dot(linear, f));
        tau[frame.index] = r.add(&[about, along]);
    }
    tau
}

/// The wrench each joint carries, by one outward and one inward pass: for joint frame `k`, the
/// force `f` and the moment `n` about its origin, in its axes, that the body before the joint
/// exerts on the body after it (and so on everything beyond), friction and armature not
/// included; its component along the joint's motion subspace is the joint's rigid-body torque.
/// `qd`, `qdd` and `gravity` as for [`inverse_dynamics`]; `load`, a wrench on the robot at a
/// joint frame (its index, and the wrench in its axes about its origin, [`tool_load`]), is what
/// the joints need not supply.
///
/// Each joint frame `k`'s quantities are named in emitted code: `w3z` (ω), `dw3z` (ω̇), `a3x`
/// (origin acceleration), `f3x`, `n3z` (the wrench), each in joint frame `k`'s axes.
/// [`reported`] turns a wrench into the frame a user reads it in.
pub fn joint_wrenches<R: Ring>(
    r: &mut R,
    frames: &JointFrames,
    motion: (&[R::E], &[R::E]),
    gravity: [f64; 3],
    load: Option<(usize, Wrench<R::E>)>,
    bodies: Bodies<'_, R::E>,
) -> Vec<Wrench<R::E>> {
    let passed = outwards(r, frames, motion, gravity);
    // Inwards: each frame's wrench (force f, moment n about its origin), carried to the parent
    // through the motion and the placement.
    let mut wrenches = vec![(r.zero_vector(), r.zero_vector()); frames.dof()];
    let (mut f, mut n) = (r.zero_vector(), r.zero_vector());
    for (k, frame) in frames.joints.iter().enumerate().rev() {
        let taken = match bodies {
            Bodies::Described => frame
                .body
                .as_ref()
                .map(|body| body_wrench(r, &passed[k].motion, k, body.mass, body.com, &body.tensor())),
            Bodies::Given(given) => Some(inertial_wrench(r, &passed[k].motion, k, &given[k])),
        };
        if let Some((force, moment)) = taken {
            f = r.vadd(f, force);
            n = r.vadd(n, moment);
        }
        if let Some((on, (load_f, load_n))) = load
            && on == k
        {
            f = r.vsub(f, load_f);
            n = r.vsub(n, load_n);
        }
        name_vector(r, "f", k, f);
        name_vector(r, "n", k, n);
        wrenches[k] = (f, n);
        (f, n) = to_parent(r, &passed[k].movement, (f, n));
        if frame.placement != crate::model::frames::Rigid::IDENTITY {
            (f, n) = to_parent(r, &passed[k].placement, (f, n));
        }
    }
    wrenches
}

/// A joint frame as the outward pass leaves it: its motion, and the placement in the frame
/// before it and the joint's motion that lead to it, which carry a wrench back inwards.
struct Outward<E> {
    motion: Motion<E>,
    placement: Pose<E>,
    movement: Pose<E>,
}

/// The outward pass: each joint frame's motion (in its axes, named `w3z`, `dw3z`, `a3x`).
fn outwards<R: Ring>(
    r: &mut R,
    frames: &JointFrames,
    (qd, qdd): (&[R::E], &[R::E]),
    gravity: [f64; 3],
) -> Vec<Outward<R::E>> {
    // Gravity enters as an upward acceleration of the base.
    let mut motion = Motion { w: r.zero_vector(), dw: r.zero_vector(), a: r.vector(gravity.map(|x| -x)), joint: None };
    let mut passed = Vec::with_capacity(frames.dof());
    for (k, frame) in frames.joints.iter().enumerate() {
        let placement = frame.placement.pose(r);
        if frame.placement != crate::model::frames::Rigid::IDENTITY {
            motion = carried(r, &motion, &placement);
        }
        let movement = frame.joint.motion(r, frame.index, frame.offset);
        let subspace = frame.joint.subspace();
        let (angular, linear) = (r.vector(subspace.angular), r.vector(subspace.linear));
        let (rate, acceleration) = (qd[frame.index], qdd[frame.index]);
        // ω = Rᵀω⁻ + s_ω q̇;  ω̇ = Rᵀω̇⁻ + (Rᵀω⁻) × s_ω q̇ + s_ω q̈;
        // a = Rᵀ(a⁻ + U p) + 2 ω × s_v q̇ + s_v q̈.
        let mut next = carried(r, &motion, &movement);
        if subspace.turns() {
            let spin = r.scale(rate, angular);
            let swept = r.cross(next.w, spin);
            let spun_up = r.scale(acceleration, angular);
            next.w = r.vadd(next.w, spin);
            next.dw = r.vadd(next.dw, swept);
            next.dw = r.vadd(next.dw, spun_up);
        }
        if subspace.slides() {
            let two_rate = {
                let two = r.constant(2.0);
                r.mul(&[two, rate])
            };
            let twice = r.scale(two_rate, linear);
            let coriolis = r.cross(next.w, twice);
            let pushed = r.scale(acceleration, linear);
            next.a = r.vadd(next.a, coriolis);
            next.a = r.vadd(next.a, pushed);
        }
        motion = Motion { joint: Some(k), ..next };
        for (symbol, vector) in [("w", motion.w), ("dw", motion.dw), ("a", motion.a)] {
            name_vector(r, symbol, k, vector);
        }
        passed.push(Outward { motion, placement, movement });
    }
    passed
}

/// `J̇ q̇ + J q̈`: the tool frame origin's acceleration and the tool frame's angular
/// acceleration, in the base frame's axes, for joint velocities and accelerations `qd`, `qdd`
/// and no gravity, as `[ax, ay, az, αx, αy, αz]` (with `qdd` zero, `J̇ q̇`). The outward pass
/// gives the motion of the joint frame the tool rides on; `a + U p` moves its acceleration to the
/// tool's constant place `p` in it, and that frame's rotation `R` (`joints`, base frame) turns
/// both into base axes. Zero when the tool sits on the base.
pub fn tool_acceleration<R: Ring>(
    r: &mut R,
    frames: &JointFrames,
    joints: &[Pose<R::E>],
    motion: (&[R::E], &[R::E]),
) -> [R::E; 6] {
    let tool = frames.tool();
    let Some(on) = tool.on else { return std::array::from_fn(|_| r.constant(0.0)) };
    let carrier = outwards(r, frames, motion, [0.0; 3]).swap_remove(on).motion;
    let place = r.vector(tool.placement.translation);
    let linear = point_acceleration(r, &carrier, place);
    let rotation = &joints[on].rotation;
    let (linear, angular) = (r.apply(rotation, linear), r.apply(rotation, carrier.dw));
    [linear[0], linear[1], linear[2], angular[0], angular[1], angular[2]]
}

/// A wrench on the robot at its tool, `[fx, fy, fz, mx, my, mz]` in the base frame's axes about
/// the tool frame's origin, as a load for [`joint_wrenches`]: the joint frame the tool rides on
/// and the wrench in its axes about its origin, `f = Rᵀ f₀`, `n = Rᵀ m₀ + p × f` with `R` that
/// frame's rotation (`joints`, base frame) and `p` the tool's constant place in it; named `ft3x`,
/// `nt3x` for joint frame 3. `None` when the tool sits on the base, which the joints do not carry.
pub fn tool_load<R: Ring>(
    r: &mut R,
    frames: &JointFrames,
    joints: &[Pose<R::E>],
    wrench: [R::E; 6],
) -> Option<(usize, Wrench<R::E>)> {
    let tool = frames.tool();
    let on = tool.on?;
    let rotation = &joints[on].rotation;
    let force = r.apply_transpose(rotation, [wrench[0], wrench[1], wrench[2]]);
    let moment = r.apply_transpose(rotation, [wrench[3], wrench[4], wrench[5]]);
    let place = r.vector(tool.placement.translation);
    let lever = r.cross(place, force);
    let moment = r.vadd(moment, lever);
    name_vector(r, "ft", on, force);
    name_vector(r, "nt", on, moment);
    Some((on, (force, moment)))
}

/// A wrench in a child frame at `child` in its parent, in the parent's axes about its origin:
/// `f' = R f`, `n' = R n + p × f'`.
fn to_parent<R: Ring>(
    r: &mut R,
    child: &Pose<R::E>,
    (f, n): (Vector<R::E>, Vector<R::E>),
) -> (Vector<R::E>, Vector<R::E>) {
    let f_parent = r.apply(&child.rotation, f);
    let n_rotated = r.apply(&child.rotation, n);
    if child.origin.iter().all(|&x| r.as_constant(x) == Some(0.0)) {
        return (f_parent, n_rotated);
    }
    let p_f = r.cross(child.origin, f_parent);
    (f_parent, r.vadd(n_rotated, p_f))
}

/// The force and moment (about the frame's origin) a body of `mass` with centre of mass `com`
/// and inertia `tensor` (about the centre of mass) takes to move with `motion`, all in the
/// frame's axes: `m a_c` and `I ω̇ + ω × I ω + c × m a_c`; `a_c`, `I ω` and `I ω̇` are named
/// `ac{k}x`, `iw{k}x` and `idw{k}x` for joint frame `k`.
fn body_wrench<R: Ring>(
    r: &mut R,
    motion: &Motion<R::E>,
    k: usize,
    mass: f64,
    com: [f64; 3],
    tensor: &[[f64; 3]; 3],
) -> (Vector<R::E>, Vector<R::E>) {
    let c = r.vector(com);
    let a_com = point_acceleration(r, motion, c);
    let mass = r.constant(mass);
    let force = r.scale(mass, a_com);
    let inertia = r.matrix(*tensor);
    let i_dw = r.apply(&inertia, motion.dw);
    let i_w = r.apply(&inertia, motion.w);
    for (symbol, vector) in [("ac", a_com), ("iw", i_w), ("idw", i_dw)] {
        name_vector(r, symbol, k, vector);
    }
    let gyroscopic = r.cross(motion.w, i_w);
    let moment = r.vadd(i_dw, gyroscopic);
    let c_f = r.cross(c, force);
    (force, r.vadd(moment, c_f))
}

/// A wrench `(f, n)` about a joint frame's origin, in its axes, about the origin of the frame
/// `report` (placed in the joint frame: [`JointFrame::report`](crate::model::frames::JointFrame::report))
/// and in its axes: `f' = Rᵀ f`, `n' = Rᵀ (n − p × f)`. Nothing to do for the identity.
pub fn reported<R: Ring>(r: &mut R, report: &Rigid, (f, n): Wrench<R::E>) -> Wrench<R::E> {
    if *report == Rigid::IDENTITY {
        return (f, n);
    }
    let Pose { rotation, origin } = report.pose(r);
    let moment = r.cross(origin, f);
    let about = r.vsub(n, moment);
    (r.apply_transpose(&rotation, f), r.apply_transpose(&rotation, about))
}

/// [`body_wrench`] for a body given by its parameters about the frame's origin, the form linear
/// in them: `m a + U (m c)` and `I_O ω̇ + ω × I_O ω + (m c) × a`, with `U` as for
/// [`point_acceleration`]; `I_O ω` and `I_O ω̇` are named `iw{k}x` and `idw{k}x`.
fn inertial_wrench<R: Ring>(
    r: &mut R,
    motion: &Motion<R::E>,
    k: usize,
    body: &Inertial<R::E>,
) -> (Vector<R::E>, Vector<R::E>) {
    let u = tangential(r, motion);
    let swept = r.apply(&u, body.h);
    let carried = r.scale(body.mass, motion.a);
    let force = r.vadd(carried, swept);
    let i_dw = r.apply(&body.ibar, motion.dw);
    let i_w = r.apply(&body.ibar, motion.w);
    for (symbol, vector) in [("iw", i_w), ("idw", i_dw)] {
        name_vector(r, symbol, k, vector);
    }
    let gyroscopic = r.cross(motion.w, i_w);
    let moment = r.vadd(i_dw, gyroscopic);
    let lever = r.cross(body.h, motion.a);
    (force, r.vadd(moment, lever))
}

#[cfg(test)]
mod tests {
    use eomgen_runtime::chain::Convention;

    use super::*;
    use crate::algebra::canonical::Quantity;
    use crate::algorithms::fixtures::{assert_same, ring, spatial_rpr, two_link};
    use crate::algorithms::{energy, gravity, kinematics, lagrange};

    /// Newton–Euler against `M q̈ + C q̇ + g` of the Lagrange derivation, as polynomials.
    fn check(chain: &eomgen_runtime::chain::Chain) {
        let frames = JointFrames::from_rows(chain);
        let n = frames.dof();
        let mut r = ring(&frames);
        let qd: Vec<_> = (0..n).map(|j| r.input(Quantity::Velocity, j)).collect();
        let qdd: Vec<_> = (0..n).map(|j| r.input(Quantity::Acceleration, j)).collect();
        let tau = inverse_dynamics(&mut r, &frames, (&qd, &qdd), chain.gravity, None, Bodies::Described);
        let joints = kinematics::joint_poses(&mut r, &frames);
        let m = lagrange::mass_matrix(&mut r, &frames, &joints);
        let c = lagrange::coriolis_matrix(&mut r, &m);
        let cqd = lagrange::coriolis(&mut r, &c);
        let v = energy::potential(&mut r, &frames, &joints, chain.gravity);
        let g = gravity::from_potential(&mut r, v, n);
        let lagrange: Vec<_> = (0..n)
            .map(|i| {
                let mut terms = vec![cqd[i], g[i]];
                terms.extend((0..n).map(|j| r.mul(&[m[i][j], qdd[j]])));
                r.add(&terms)
            })
            .collect();
        assert_same(&r, &tau, &lagrange, 1e-12, &format!("{}: Newton–Euler vs Lagrange", chain.name));
    }

    #[test]
    fn newton_euler_is_the_lagrange_equations_of_the_two_link_arm() {
        for convention in [Convention::Standard, Convention::Modified] {
            check(&two_link(convention).0);
        }
    }

    #[test]
    fn newton_euler_is_the_lagrange_equations_of_a_spatial_chain_with_a_slider() {
        for convention in [Convention::Standard, Convention::Modified] {
            check(&spatial_rpr(convention));
        }
    }
}
