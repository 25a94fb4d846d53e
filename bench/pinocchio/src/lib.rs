//! Pinocchio's C++ RNEA, CRBA and ABA, and its analytical derivatives of RNEA and ABA
//! (`computeRNEADerivatives`, `computeABADerivatives`), on an eomgen [`Chain`], for the
//! benchmarks (a peer) and for the cross-check in `tests/` (a fourth engine, beside the generated
//! code, the reference and CasADi).
//!
//! [`Model::new`] turns the chain into Pinocchio's model: each joint variable is a joint
//! (`JointModelRZ` for a revolute row, `JointModelPZ` for a prismatic one, `JointModelHZ`, of the
//! row's pitch, for a helical one; about another axis, `RX`, `RY` or an unaligned joint) at the
//! frame of the body after it ([`Row::frame_at_joint`](eomgen_runtime::chain::Row::frame_at_joint):
//! the row's own for modified DH and origin rows, just after the joint's factor for standard
//! DH), placed in its parent joint's moving frame, and each row's body is appended to the last joint before it, placed
//! where the reference puts it. With the reference's split of a row, `pre · joint(q) · post`, a
//! joint's placement is the product of everything constant since the previous joint (that
//! joint's `post` where its frame is not its row's, the fixed rows between, then this row's
//! `pre` and the constant θ or d of its joint factor, and its `post` where its frame is its
//! row's), and a body's placement is the product since its joint. Bodies before the first
//! joint do not move and are left out. The tool frame is an operational frame on the last joint,
//! placed by the product after it ([`Model::tool`]).
//!
//! Pinocchio's algorithms know no friction: [`Model::rnea`] and [`Model::aba`] and their
//! derivatives are the rigid-body dynamics with armature, and the cross-check adds the
//! reference's friction.

use std::ffi::c_void;

use eomgen_runtime::chain::{Chain, Variable};
use nalgebra::Isometry3;

/// A joint as `harness.cpp` reads it.
#[repr(C)]
struct Joint {
    /// 0 revolute, 1 prismatic, 2 helical.
    kind: i32,
    /// A helical joint's, m/rad.
    pitch: f64,
    /// The unit axis, in the joint's frame.
    axis: [f64; 3],
    rotation: [f64; 9],
    translation: [f64; 3],
    armature: f64,
}

/// A body as `harness.cpp` reads it.
#[repr(C)]
struct Body {
    /// Pinocchio's joint index: 1 for the first joint.
    joint: usize,
    rotation: [f64; 9],
    translation: [f64; 3],
    mass: f64,
    com: [f64; 3],
    inertia: [f64; 6],
}

unsafe extern "C" {
    fn eomgen_pin_new(
        n_joints: usize,
        joints: *const Joint,
        n_bodies: usize,
        bodies: *const Body,
        gravity: *const f64,
        tool_rotation: *const f64,
        tool_translation: *const f64,
    ) -> *mut c_void;
    fn eomgen_pin_tool(
        chain: *mut c_void,
        q: *const f64,
        rotation: *mut f64,
        translation: *mut f64,
        jacobian: *mut f64,
    );
    fn eomgen_pin_joint_wrenches(chain: *mut c_void, q: *const f64, v: *const f64, a: *const f64, wrenches: *mut f64);
    fn eomgen_pin_free(chain: *mut c_void);
    fn eomgen_pin_rnea(chain: *mut c_void, q: *const f64, v: *const f64, a: *const f64, tau: *mut f64);
    fn eomgen_pin_crba(chain: *mut c_void, q: *const f64, m: *mut f64);
    fn eomgen_pin_aba(chain: *mut c_void, q: *const f64, v: *const f64, tau: *const f64, a: *mut f64);
    fn eomgen_pin_rnea_derivatives(
        chain: *mut c_void,
        q: *const f64,
        v: *const f64,
        a: *const f64,
        dtau_dq: *mut f64,
        dtau_dv: *mut f64,
    );
    fn eomgen_pin_aba_derivatives(
        chain: *mut c_void,
        q: *const f64,
        v: *const f64,
        tau: *const f64,
        da_dq: *mut f64,
        da_dv: *mut f64,
        minv: *mut f64,
    );
}

/// Pinocchio's model and data of one chain.
pub struct Model {
    raw: *mut c_void,
    dof: usize,
}

/// The rotation (row-major) and translation of `pose`.
fn parts(pose: &Isometry3<f64>) -> ([f64; 9], [f64; 3]) {
    let r = pose.rotation.to_rotation_matrix();
    let m = r.matrix();
    let rotation = [m[(0, 0)], m[(0, 1)], m[(0, 2)], m[(1, 0)], m[(1, 1)], m[(1, 2)], m[(2, 0)], m[(2, 1)], m[(2, 2)]];
    (rotation, pose.translation.vector.into())
}

impl Model {
    /// Pinocchio's model of `chain` (see the module's documentation).
    ///
    /// # Panics
    /// If Pinocchio rejects the model (it throws for an inconsistent inertia).
    pub fn new(chain: &Chain) -> Model {
        let mut joints = Vec::new();
        let mut bodies = Vec::new();
        // Everything constant since the last joint's motion (since the base before the first).
        let mut since = Isometry3::identity();
        for row in &chain.rows {
            let (factors, moving) = row.factors(chain.convention);
            match moving {
                Some(k) => {
                    let pre = factors[..=k].iter().fold(since, |pose, &f| pose * f.isometry());
                    let after = factors[k + 1..].iter().fold(Isometry3::identity(), |pose, &f| pose * f.isometry());
                    // Where the row's frame is on its joint, it is the joint's frame, the axis
                    // turned by what follows the joint's factor (`pre · J · after = pre · after ·
                    // afterᵀ J after`); otherwise the joint's frame is just after its factor.
                    let (placement, axis, rest) = if row.frame_at_joint(chain.convention) {
                        let axis = after.rotation.inverse() * nalgebra::Vector3::z();
                        (pre * after, axis.into(), Isometry3::identity())
                    } else {
                        (pre, [0.0, 0.0, 1.0], after)
                    };
                    let (rotation, translation) = parts(&placement);
                    let (kind, pitch) = match row.kind.variable() {
                        Some(Variable::Displacement) => (1, 0.0),
                        Some(Variable::Screw { pitch }) => (2, pitch),
                        Some(Variable::Angle) | None => (0, 0.0),
                    };
                    joints.push(Joint { kind, pitch, axis, rotation, translation, armature: row.armature });
                    since = rest;
                }
                None => since = factors.iter().fold(since, |pose, &f| pose * f.isometry()),
            }
            if let (Some(link), false) = (&row.link, joints.is_empty()) {
                let (rotation, translation) = parts(&since);
                bodies.push(Body {
                    joint: joints.len(),
                    rotation,
                    translation,
                    mass: link.mass,
                    com: link.com,
                    inertia: link.inertia,
                });
            }
        }
        let (tool_rotation, tool_translation) = parts(&since);
        // SAFETY: the pointers are valid for the given counts of `repr(C)` records laid out as
        // `harness.cpp` declares them, for three gravity components, and for the tool's nine
        // rotation and three translation entries; the harness copies them.
        let raw = unsafe {
            eomgen_pin_new(
                joints.len(),
                joints.as_ptr(),
                bodies.len(),
                bodies.as_ptr(),
                chain.gravity.as_ptr(),
                tool_rotation.as_ptr(),
                tool_translation.as_ptr(),
            )
        };
        assert!(!raw.is_null(), "{}: Pinocchio rejects the model", chain.name);
        Model { raw, dof: joints.len() }
    }

    /// Joint torques `τ = M q̈ + C q̇ + g` (N·m or N), without friction.
    ///
    /// # Panics
    /// If a slice's length is not the chain's DOF.
    #[inline]
    pub fn rnea(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        self.check(&[q, qd, qdd, &*tau]);
        // SAFETY: every slice has `dof` entries (checked), as the harness reads and writes.
        unsafe { eomgen_pin_rnea(self.raw, q.as_ptr(), qd.as_ptr(), qdd.as_ptr(), tau.as_mut_ptr()) }
    }

    /// The mass matrix, row-major (`dof × dof` entries).
    ///
    /// # Panics
    /// If `q` has not `dof` entries or `m` not `dof²`.
    #[inline]
    pub fn crba(&mut self, q: &[f64], m: &mut [f64]) {
        self.check(&[q]);
        assert_eq!(m.len(), self.dof * self.dof);
        // SAFETY: `q` has `dof` entries and `m` `dof²` (checked), as the harness reads and writes.
        unsafe { eomgen_pin_crba(self.raw, q.as_ptr(), m.as_mut_ptr()) }
    }

    /// Joint accelerations for torques `tau`, without friction.
    ///
    /// # Panics
    /// If a slice's length is not the chain's DOF.
    #[inline]
    pub fn aba(&mut self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        self.check(&[q, qd, tau, &*qdd]);
        // SAFETY: every slice has `dof` entries (checked), as the harness reads and writes.
        unsafe { eomgen_pin_aba(self.raw, q.as_ptr(), qd.as_ptr(), tau.as_ptr(), qdd.as_mut_ptr()) }
    }

    /// `(∂τ/∂q, ∂τ/∂q̇)` of [`Model::rnea`] at `(q, qd, qdd)`, without friction, each row-major
    /// (`dof × dof`; row i, column j = ∂τᵢ/∂qⱼ), by Pinocchio's `computeRNEADerivatives`.
    ///
    /// # Panics
    /// If a vector has not `dof` entries or a matrix not `dof²`.
    #[inline]
    pub fn rnea_derivatives(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], dtau_dq: &mut [f64], dtau_dqd: &mut [f64]) {
        self.check(&[q, qd, qdd]);
        self.check_square(&[&*dtau_dq, &*dtau_dqd]);
        // SAFETY: the vectors have `dof` entries and the matrices `dof²` (checked), as the
        // harness reads and writes.
        unsafe {
            eomgen_pin_rnea_derivatives(
                self.raw,
                q.as_ptr(),
                qd.as_ptr(),
                qdd.as_ptr(),
                dtau_dq.as_mut_ptr(),
                dtau_dqd.as_mut_ptr(),
            )
        }
    }

    /// `(∂q̈/∂q, ∂q̈/∂q̇, M⁻¹)` of [`Model::aba`] at `(q, qd, tau)`, without friction, each
    /// row-major as [`Model::rnea_derivatives`], by Pinocchio's `computeABADerivatives`; `M⁻¹`
    /// (= ∂q̈/∂τ) both triangles.
    ///
    /// # Panics
    /// If a vector has not `dof` entries or a matrix not `dof²`.
    #[inline]
    pub fn aba_derivatives(
        &mut self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        dqdd_dq: &mut [f64],
        dqdd_dqd: &mut [f64],
        minv: &mut [f64],
    ) {
        self.check(&[q, qd, tau]);
        self.check_square(&[&*dqdd_dq, &*dqdd_dqd, &*minv]);
        // SAFETY: the vectors have `dof` entries and the matrices `dof²` (checked), as the
        // harness reads and writes.
        unsafe {
            eomgen_pin_aba_derivatives(
                self.raw,
                q.as_ptr(),
                qd.as_ptr(),
                tau.as_ptr(),
                dqdd_dq.as_mut_ptr(),
                dqdd_dqd.as_mut_ptr(),
                minv.as_mut_ptr(),
            )
        }
    }

    /// The tool frame at `q`: its rotation in the base frame (row-major), its origin (m), and its
    /// geometric Jacobian, `6 × dof` row-major, rows vx, vy, vz (m/s) of its origin then ωx, ωy,
    /// ωz (rad/s), in the base frame's axes (Pinocchio's `computeFrameJacobian`,
    /// `LOCAL_WORLD_ALIGNED`).
    ///
    /// # Panics
    /// If `q` has not `dof` entries or `jacobian` not `6 dof`.
    pub fn tool(&mut self, q: &[f64], jacobian: &mut [f64]) -> ([f64; 9], [f64; 3]) {
        self.check(&[q]);
        assert_eq!(jacobian.len(), 6 * self.dof);
        let (mut rotation, mut translation) = ([0.0; 9], [0.0; 3]);
        // SAFETY: `q` has `dof` entries and `jacobian` `6 dof` (checked), the rotation 9 and the
        // translation 3, as the harness reads and writes.
        unsafe {
            eomgen_pin_tool(
                self.raw,
                q.as_ptr(),
                rotation.as_mut_ptr(),
                translation.as_mut_ptr(),
                jacobian.as_mut_ptr(),
            );
        }
        (rotation, translation)
    }

    /// Each joint's wrench after [`Model::rnea`] at `(q, qd, qdd)`, `6 × dof` row-major: the
    /// force (N) and the moment (N·m) that the body before the joint exerts on the body after
    /// it, about the origin of the joint's frame and in its axes (Pinocchio's `data.f`), armature
    /// and friction not included. The joint's frame is the one the module's documentation says.
    ///
    /// # Panics
    /// If a vector has not `dof` entries or `wrenches` not `6 dof`.
    pub fn joint_wrenches(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], wrenches: &mut [f64]) {
        self.check(&[q, qd, qdd]);
        assert_eq!(wrenches.len(), 6 * self.dof);
        // SAFETY: the vectors have `dof` entries and `wrenches` `6 dof` (checked), as the
        // harness reads and writes.
        unsafe { eomgen_pin_joint_wrenches(self.raw, q.as_ptr(), qd.as_ptr(), qdd.as_ptr(), wrenches.as_mut_ptr()) }
    }

    /// The number of joint variables.
    pub fn dof(&self) -> usize {
        self.dof
    }

    #[inline]
    fn check(&self, slices: &[&[f64]]) {
        assert!(slices.iter().all(|s| s.len() == self.dof), "every slice needs {} entries", self.dof);
    }

    #[inline]
    fn check_square(&self, matrices: &[&[f64]]) {
        let entries = self.dof * self.dof;
        assert!(matrices.iter().all(|m| m.len() == entries), "every matrix needs {entries} entries");
    }
}

impl Drop for Model {
    fn drop(&mut self) {
        // SAFETY: `raw` came from `eomgen_pin_new` and is freed once.
        unsafe { eomgen_pin_free(self.raw) }
    }
}
