//! The bundled robots of `robots/`, generated at build time by `eomgen-codegen` (see `build.rs`);
//! `generated/` holds the same files for reading.
//!
//! ```
//! use eomgen::robots::paper_2dof;
//! let tau = paper_2dof::inverse_dynamics(&[0.1, -0.1], &[0.3, -0.3], &[0.2, -0.2]);
//! assert!(tau.iter().all(|t| t.is_finite()));
//! ```

/// One module per description in `robots/`, named after its `name` field.
// Users who enable `clippy::pedantic` see no warnings from generated code: checked here (the
// test script denies warnings), and for `f32` code in `tests/build_script.rs`.
#[warn(clippy::pedantic)]
pub mod robots {
    /// Two-link arm of the lab report (forward kinematics seed).
    pub mod lab_2dof {
        eomgen_runtime::include_robot!("lab_2dof");
    }
    /// Two-link arm of the paper (joint torque seed).
    pub mod paper_2dof {
        eomgen_runtime::include_robot!("paper_2dof");
    }
    /// Three-link planar revolute arm.
    pub mod planar_3r {
        eomgen_runtime::include_robot!("planar_3r");
    }
    /// Revolute–prismatic polar arm.
    pub mod polar_rp {
        eomgen_runtime::include_robot!("polar_rp");
    }
    /// Prismatic gantry carrying a two-link arm.
    pub mod gantry_prr {
        eomgen_runtime::include_robot!("gantry_prr");
    }
    /// The textbook cart-pole: a cart on a rail carrying a pendulum (the `balance` example's).
    pub mod cart_pole {
        eomgen_runtime::include_robot!("cart_pole");
    }
    /// Six-link chain with offsets and a fixed tool row.
    pub mod chain_6r {
        eomgen_runtime::include_robot!("chain_6r");
    }
    /// The seed paper's 3-DOF planar arm: three hollow-box links in the x–y plane.
    pub mod paper_3dof_planar {
        eomgen_runtime::include_robot!("paper_3dof_planar");
    }
    /// The seed paper's 3-DOF spatial arm: base yaw, shoulder and elbow pitch.
    pub mod paper_3dof_spatial {
        eomgen_runtime::include_robot!("paper_3dof_spatial");
    }
    /// A SCARA (R R P R, vertical prismatic axis).
    pub mod scara {
        eomgen_runtime::include_robot!("scara");
    }
    /// A SCARA whose quill is a screw (R R H): its helical joint turns and lowers the quill.
    pub mod scara_screw {
        eomgen_runtime::include_robot!("scara_screw");
    }
    /// The PUMA 560 in Corke's standard DH frames, Armstrong, Khatib and Burdick's 1986 inertias.
    pub mod puma560 {
        eomgen_runtime::include_robot!("puma560");
    }
    /// The same PUMA 560 in Craig's modified DH frames.
    pub mod puma560_modified {
        eomgen_runtime::include_robot!("puma560_modified");
    }
    /// The Stanford arm (R R P R R R), Corke's model.
    pub mod stanford {
        eomgen_runtime::include_robot!("stanford");
    }
    /// The Franka Emika Panda: 7 joints, modified DH.
    pub mod panda {
        eomgen_runtime::include_robot!("panda");
    }
    /// The Panda read from Franka's URDF: rows placed as URDF joints, its own inertias.
    pub mod panda_urdf {
        eomgen_runtime::include_robot!("panda_urdf");
    }
    /// The Universal Robots UR5 read from its URDF: rows placed as URDF joints, axes along y.
    pub mod ur5 {
        eomgen_runtime::include_robot!("ur5");
    }
    /// The acrobot of the `dm_control` suite read from its MJCF: two hinges about y.
    pub mod acrobot {
        eomgen_runtime::include_robot!("acrobot");
    }
    /// The seven-hinge arm of Gymnasium's `Pusher` read from its MJCF: inertias from its geoms.
    pub mod pusher {
        eomgen_runtime::include_robot!("pusher");
    }
}
