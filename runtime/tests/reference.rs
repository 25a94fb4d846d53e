//! The reference algorithms against hand-derived formulas and published numbers.

use std::f64::consts::{FRAC_PI_2, PI};

use approx::relative_eq;
use eomgen_runtime::chain::{Api, Chain, Convention, Dh, Friction, JointKind, Placement, Row};
use eomgen_runtime::geometry::MassProperties;
use eomgen_runtime::reference::{
    self, NotPlanar, check_planar, coriolis, forward_dynamics, gravity, inverse_dynamics, jacobian, kinetic_energy,
    mass_matrix, potential_energy, row_transforms, tool_pose, tool_transform,
};

/// Tolerance (relative and absolute) for values that should agree to rounding.
const EXACT: f64 = 1e-12;

/// The worst error per quantity seen in one test, printed when the test ends.
#[derive(Default)]
struct Worst(Vec<(&'static str, f64, f64)>);

impl Worst {
    /// Asserts that `actual` and `expected` agree element by element to `tolerance`, relative
    /// or absolute (`approx::relative_eq` with `epsilon = max_relative = tolerance`), and
    /// records the worst error, scaled as `|a − e| / max(1, |a|, |e|)`.
    fn check(&mut self, what: &'static str, actual: &[f64], expected: &[f64], tolerance: f64) {
        assert_eq!(actual.len(), expected.len(), "{what}: lengths differ");
        for (i, (a, e)) in actual.iter().zip(expected).enumerate() {
            assert!(
                relative_eq!(*a, *e, epsilon = tolerance, max_relative = tolerance),
                "{what}[{i}]: {a} vs expected {e}\n  actual   {actual:?}\n  expected {expected:?}"
            );
        }
        let error = actual
            .iter()
            .zip(expected)
            .map(|(a, e)| (a - e).abs() / 1f64.max(a.abs()).max(e.abs()))
            .fold(0.0, f64::max);
        match self.0.iter_mut().find(|(name, ..)| *name == what) {
            Some((_, worst, _)) => *worst = worst.max(error),
            None => self.0.push((what, error, tolerance)),
        }
    }
}

impl Drop for Worst {
    fn drop(&mut self) {
        for (what, worst, tolerance) in &self.0 {
            println!("{what}: worst error {worst:.2e} (tolerance {tolerance:.0e})");
        }
    }
}

const G: f64 = 9.81;

fn revolute(a: f64, alpha: f64, link: Option<MassProperties>) -> Row {
    Row { link, ..Row::new(JointKind::Revolute, Dh { a, alpha, d: 0.0, theta: 0.0 }) }
}

/// A body with centre of mass `com` (m), inertia `izz` about it (kg·m²) and some out-of-plane
/// inertia, which must not matter for a planar arm.
fn body(mass: f64, com: [f64; 3], izz: f64) -> MassProperties {
    MassProperties { mass, com, inertia: [0.9 * izz, 0.4 * izz, izz, 0.01 * izz, -0.02 * izz, 0.03 * izz] }
}

/// The textbook two-link arm (Spong, Hutchinson & Vidyasagar, §7.4): link lengths `l`, centre
/// of mass at `lc` from the joint, inertias `inertia` about the centre of mass.
struct TwoLink {
    m: [f64; 2],
    l: [f64; 2],
    lc: [f64; 2],
    inertia: [f64; 2],
}

const ARM: TwoLink = TwoLink { m: [1.3, 0.8], l: [0.7, 0.45], lc: [0.3, 0.25], inertia: [0.05, 0.03] };

impl TwoLink {
    /// Standard DH: body frame i sits at the distal end of link i.
    fn standard(&self) -> Chain {
        let rows = (0..2)
            .map(|i| {
                let com = [self.lc[i] - self.l[i], 0.0, 0.0];
                revolute(self.l[i], 0.0, Some(body(self.m[i], com, self.inertia[i])))
            })
            .collect();
        Chain {
            name: "two_link".into(),
            convention: Convention::Standard,
            gravity: [0.0, -G, 0.0],
            rows,
            api: Api::Planar,
        }
    }

    /// Modified DH: body frame i sits at joint i; a fixed row carries the tool to the tip.
    fn modified(&self) -> Chain {
        let mut rows: Vec<Row> = (0..2)
            .map(|i| {
                let a = if i == 0 { 0.0 } else { self.l[0] };
                revolute(a, 0.0, Some(body(self.m[i], [self.lc[i], 0.0, 0.0], self.inertia[i])))
            })
            .collect();
        rows.push(Row::new(JointKind::Fixed, Dh { a: self.l[1], ..Dh::default() }));
        Chain {
            name: "two_link".into(),
            convention: Convention::Modified,
            gravity: [0.0, -G, 0.0],
            rows,
            api: Api::Planar,
        }
    }

    fn mass_matrix(&self, q: &[f64]) -> [f64; 4] {
        let (TwoLink { m, l, lc, inertia }, c2) = (self, q[1].cos());
        let m11 = inertia[0]
            + inertia[1]
            + m[0] * lc[0].powi(2)
            + m[1] * (l[0].powi(2) + lc[1].powi(2) + 2.0 * l[0] * lc[1] * c2);
        let m12 = inertia[1] + m[1] * (lc[1].powi(2) + l[0] * lc[1] * c2);
        let m22 = inertia[1] + m[1] * lc[1].powi(2);
        // Column-major, like nalgebra's storage.
        [m11, m12, m12, m22]
    }

    fn coriolis(&self, q: &[f64], qd: &[f64]) -> [f64; 2] {
        let h = -self.m[1] * self.l[0] * self.lc[1] * q[1].sin();
        [h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]), -h * qd[0] * qd[0]]
    }

    /// With gravity `G` along −y.
    fn gravity(&self, q: &[f64]) -> [f64; 2] {
        let (TwoLink { m, l, lc, .. }, c1, c12) = (self, q[0].cos(), (q[0] + q[1]).cos());
        let g2 = m[1] * lc[1] * G * c12;
        [(m[0] * lc[0] + m[1] * l[0]) * G * c1 + g2, g2]
    }

    fn potential_energy(&self, q: &[f64]) -> f64 {
        let (TwoLink { m, l, lc, .. }, s1, s12) = (self, q[0].sin(), (q[0] + q[1]).sin());
        G * (m[0] * lc[0] * s1 + m[1] * (l[0] * s1 + lc[1] * s12))
    }

    /// Tool pose (x, y, phi) and Jacobian (column-major) at the tip of link 2.
    fn kinematics(&self, q: &[f64]) -> ([f64; 3], [f64; 6]) {
        let l = self.l;
        let (s1, c1, s12, c12) = (q[0].sin(), q[0].cos(), (q[0] + q[1]).sin(), (q[0] + q[1]).cos());
        let pose = [l[0] * c1 + l[1] * c12, l[0] * s1 + l[1] * s12, q[0] + q[1]];
        let jacobian = [-l[0] * s1 - l[1] * s12, l[0] * c1 + l[1] * c12, 1.0, -l[1] * s12, l[1] * c12, 1.0];
        (pose, jacobian)
    }
}

/// (q, q̇, q̈) for the two-joint tests: rest, and motions in all four quadrants of q₂.
const STATES: [([f64; 2], [f64; 2], [f64; 2]); 5] = [
    ([0.0, 0.0], [0.0, 0.0], [0.0, 0.0]),
    ([0.3, 1.1], [0.7, -1.3], [2.0, 0.5]),
    ([-2.4, 2.9], [-1.5, 0.4], [-0.3, 1.7]),
    ([1.9, -0.8], [2.2, 1.8], [0.9, -2.5]),
    ([-0.6, -2.2], [-0.2, -2.6], [-1.1, -0.4]),
];

fn pose_vector(chain: &Chain, q: &[f64]) -> [f64; 3] {
    let pose = tool_pose(chain, q);
    [pose.x, pose.y, pose.phi]
}

#[test]
fn two_link_standard_matches_the_textbook() {
    let mut worst = Worst::default();
    let chain = ARM.standard();
    for (q, qd, qdd) in STATES {
        let m = ARM.mass_matrix(&q);
        let (c, g) = (ARM.coriolis(&q, &qd), ARM.gravity(&q));
        worst.check("M", mass_matrix(&chain, &q).as_slice(), &m, EXACT);
        worst.check("C q̇", coriolis(&chain, &q, &qd).as_slice(), &c, EXACT);
        worst.check("g", gravity(&chain, &q).as_slice(), &g, EXACT);
        let tau: Vec<f64> = (0..2).map(|i| m[i] * qdd[0] + m[2 + i] * qdd[1] + c[i] + g[i]).collect();
        worst.check("τ", inverse_dynamics(&chain, &q, &qd, &qdd).as_slice(), &tau, EXACT);
        let kinetic = 0.5 * (m[0] * qd[0] * qd[0] + 2.0 * m[1] * qd[0] * qd[1] + m[3] * qd[1] * qd[1]);
        worst.check("T", &[kinetic_energy(&chain, &q, &qd)], &[kinetic], EXACT);
        worst.check("V", &[potential_energy(&chain, &q)], &[ARM.potential_energy(&q)], EXACT);
        let (pose, jac) = ARM.kinematics(&q);
        worst.check("tool pose", &pose_vector(&chain, &q), &pose, EXACT);
        worst.check("J", jacobian(&chain, &q).as_slice(), &jac, EXACT);
    }
}

#[test]
fn two_link_modified_has_the_same_kinematics_and_dynamics() {
    let mut worst = Worst::default();
    let (standard, modified) = (ARM.standard(), ARM.modified());
    for (q, qd, qdd) in STATES {
        let mut same = |what, of: &dyn Fn(&Chain) -> Vec<f64>| worst.check(what, &of(&modified), &of(&standard), EXACT);
        same("M", &|chain| mass_matrix(chain, &q).as_slice().to_vec());
        same("C q̇", &|chain| coriolis(chain, &q, &qd).as_slice().to_vec());
        same("g", &|chain| gravity(chain, &q).as_slice().to_vec());
        same("τ", &|chain| inverse_dynamics(chain, &q, &qd, &qdd).as_slice().to_vec());
        same("T, V", &|chain| vec![kinetic_energy(chain, &q, &qd), potential_energy(chain, &q)]);
        same("tool pose", &|chain| pose_vector(chain, &q).to_vec());
        same("J", &|chain| jacobian(chain, &q).as_slice().to_vec());
    }
}

#[test]
fn payload_on_a_fixed_tool_row_adds_to_link_two() {
    let mut worst = Worst::default();
    // A point-like payload 6 cm beyond the tip of link 2, on a fixed tool row.
    let (payload_mass, payload_izz, reach) = (0.4, 0.002, 0.06);
    let mut chain = ARM.standard();
    chain.rows.push(Row {
        link: Some(body(payload_mass, [0.0; 3], payload_izz)),
        ..Row::new(JointKind::Fixed, Dh { a: reach, ..Dh::default() })
    });
    // Hand: link 2 and the payload as one body (centre of mass, parallel axis theorem).
    let (m2, lc2, l2) = (ARM.m[1], ARM.lc[1], ARM.l[1]);
    let mass = m2 + payload_mass;
    let lc = (m2 * lc2 + payload_mass * (l2 + reach)) / mass;
    let izz = ARM.inertia[1] + m2 * (lc2 - lc).powi(2) + payload_izz + payload_mass * (l2 + reach - lc).powi(2);
    let combined = TwoLink { m: [ARM.m[0], mass], lc: [ARM.lc[0], lc], inertia: [ARM.inertia[0], izz], ..ARM };
    let tool_arm = TwoLink { l: [ARM.l[0], l2 + reach], ..ARM };
    for (q, qd, _) in STATES {
        worst.check("M", mass_matrix(&chain, &q).as_slice(), &combined.mass_matrix(&q), EXACT);
        worst.check("C q̇", coriolis(&chain, &q, &qd).as_slice(), &combined.coriolis(&q, &qd), EXACT);
        worst.check("g", gravity(&chain, &q).as_slice(), &combined.gravity(&q), EXACT);
        worst.check("V", &[potential_energy(&chain, &q)], &[combined.potential_energy(&q)], EXACT);
        let (pose, jac) = tool_arm.kinematics(&q);
        worst.check("tool pose", &pose_vector(&chain, &q), &pose, EXACT);
        worst.check("J", jacobian(&chain, &q).as_slice(), &jac, EXACT);
    }
}

/// A slider along base +y carrying `mass`, with armature and friction, in both conventions.
fn sliders(mass: f64) -> [Chain; 2] {
    let slider = |a, alpha| Row {
        friction: Friction { viscous: 0.7, coulomb: 1.5 },
        armature: 0.25,
        link: Some(body(mass, [0.0; 3], 0.01)),
        ..Row::new(JointKind::Prismatic, Dh { a, alpha, d: 0.1, theta: 0.0 })
    };
    let chain =
        |convention, rows| Chain { name: "slider".into(), convention, gravity: [0.0, -G, 0.0], rows, api: Api::Planar };
    // Rx(−π/2) turns z into base +y: in the modified convention inside the row, in the
    // standard one in a fixed row before it.
    let turn = Row::new(JointKind::Fixed, Dh { a: 0.2, alpha: -FRAC_PI_2, ..Dh::default() });
    [
        chain(Convention::Modified, vec![slider(0.2, -FRAC_PI_2)]),
        chain(Convention::Standard, vec![turn, slider(0.0, 0.0)]),
    ]
}

#[test]
fn prismatic_slider_lifts_its_mass() {
    let mut worst = Worst::default();
    let mass = 1.7;
    for chain in sliders(mass) {
        check_planar(&chain).expect("the slider moves along base y");
        let states: [(f64, f64, f64); 3] = [(0.0, 0.0, 0.0), (0.35, 0.8, -1.2), (-0.2, -1.4, 2.1)];
        for (q, qd, qdd) in states {
            let coulomb = if qd == 0.0 { 0.0 } else { 1.5 * qd.signum() };
            let friction = 0.7 * qd + coulomb;
            let tau = (mass + 0.25) * qdd + mass * G + friction;
            worst.check("τ", inverse_dynamics(&chain, &[q], &[qd], &[qdd]).as_slice(), &[tau], EXACT);
            worst.check("M", mass_matrix(&chain, &[q]).as_slice(), &[mass + 0.25], EXACT);
            worst.check("g", gravity(&chain, &[q]).as_slice(), &[mass * G], EXACT);
            worst.check("C q̇", coriolis(&chain, &[q], &[qd]).as_slice(), &[0.0], EXACT);
            worst.check("V", &[potential_energy(&chain, &[q])], &[mass * G * (0.1 + q)], EXACT);
            let kinetic = 0.5 * (mass + 0.25) * qd * qd;
            worst.check("T", &[kinetic_energy(&chain, &[q], &[qd])], &[kinetic], EXACT);
            worst.check("tool pose", &pose_vector(&chain, &[q]), &[0.2, 0.1 + q, 0.0], EXACT);
            worst.check("J", jacobian(&chain, &[q]).as_slice(), &[0.0, 1.0, 0.0], EXACT);
        }
    }
}

/// The lab report's arm (its numbers are in `tests/data/lab_2dof_fk.json` at the repository
/// root): standard DH, a₁ = 0.4 m, a₂ = 0.2 m.
fn lab_arm() -> Chain {
    Chain {
        name: "lab_arm".into(),
        convention: Convention::Standard,
        gravity: [0.0, -G, 0.0],
        rows: vec![revolute(0.4, 0.0, None), revolute(0.2, 0.0, None)],
        api: Api::Planar,
    }
}

#[test]
fn lab_arm_forward_kinematics_matches_the_report() {
    let mut worst = Worst::default();
    // (θ₁°, θ₂°, x m, y m, φ°) from the reference file.
    let points = [
        (0.0, 0.0, 0.6000000000000001, 0.0, 0.0),
        (30.0, 45.0, 0.3981739705342797, 0.39318516525781366, 75.0),
        (90.0, 0.0, 3.67394039744206e-17, 0.6000000000000001, 90.0),
        (45.0, 90.0, 0.14142135623730956, 0.42426406871192857, 135.0),
        (120.0, 60.0, -0.3999999999999999, 0.3464101615137755, 180.0),
        (180.0, 180.0, -0.2, 0.0, 360.0),
        (10.0, 170.0, 0.1939231012048832, 0.06945927106677216, 180.0),
        (60.0, 120.0, 5.551115123125783e-17, 0.34641016151377546, 180.0),
    ];
    let chain = lab_arm();
    for (t1, t2, x, y, phi_deg) in points {
        let q = [f64::to_radians(t1), f64::to_radians(t2)];
        let pose = tool_pose(&chain, &q);
        // φ is reported unwrapped; atan2 gives it in (−π, π].
        let phi_error = (pose.phi - f64::to_radians(phi_deg) + PI).rem_euclid(2.0 * PI) - PI;
        worst.check("x, y, φ", &[pose.x, pose.y, phi_error], &[x, y, 0.0], EXACT);

        let (s1, c1) = q[0].sin_cos();
        let transforms = row_transforms(&chain, &q);
        let t01 = [c1, s1, 0.0, 0.0, -s1, c1, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.4 * c1, 0.4 * s1, 0.0, 1.0];
        worst.check("0T1", transforms[0].as_slice(), &t01, EXACT);
        worst.check(
            "0T_tool",
            tool_transform(&chain, &q).as_slice(),
            (transforms[0] * transforms[1]).as_slice(),
            EXACT,
        );
        let frame = reference::link_frames(&chain, &q)[1];
        let expected = tool_transform(&chain, &q);
        // nalgebra stores column-major, so its transpose's slice is row-major.
        worst.check("link_frames", &frame.transform().concat(), expected.transpose().as_slice(), EXACT);
        let tool = reference::pose2(&frame);
        worst.check("pose2", &[tool.x, tool.y, tool.phi], &[pose.x, pose.y, pose.phi], 0.0);
    }
}

#[test]
fn paper_two_link_torques_match_independent_engines() {
    let mut worst = Worst::default();
    // The seed paper (`tests/data/paper_2dof_torques.json` at the repository root): uniform thin
    // rods, gravity along −y, torques computed by Pinocchio, CasADi and SymPy (agreeing to 6e-17).
    let (l, m) = ([0.13, 0.132], [0.01808, 0.01693]);
    let rod = |i: usize| {
        let inertia = m[i] * l[i] * l[i] / 12.0;
        MassProperties { mass: m[i], com: [-l[i] / 2.0, 0.0, 0.0], inertia: [0.0, inertia, inertia, 0.0, 0.0, 0.0] }
    };
    let chain = Chain {
        name: "paper_arm".into(),
        convention: Convention::Standard,
        gravity: [0.0, -9.81, 0.0],
        rows: vec![revolute(l[0], 0.0, Some(rod(0))), revolute(l[1], 0.0, Some(rod(1)))],
        api: Api::Planar,
    };
    let theta1 = [9.36, 31.68, 58.32, 80.64, 90.0];
    let omega1 = [17.28, 25.9151, 25.9265, 17.3284, 0.107];
    let alpha1 = [12.95999999967, 4.33954069600863, -4.29372185015424, -12.8952639685857, -21.5136000001924];
    let tau1 =
        [0.04375811019487343, 0.03916918471885295, 0.02829493822630976, 0.01624222136562336, 0.01081582197028376];
    let tau2 =
        [0.01099176839281649, 0.01095525369919325, 0.01093046967247887, 0.01094307097562824, 0.01096149729339843];
    for k in 0..5 {
        // θ₂ = −θ₁ along the whole trajectory.
        let [q, qd, qdd] = [theta1[k], omega1[k], alpha1[k]].map(|v: f64| [v.to_radians(), -v.to_radians()]);
        let tau = inverse_dynamics(&chain, &q, &qd, &qdd);
        // Torques of ~0.01 N·m: compare relative to their size, not to 1.
        let relative: Vec<f64> = tau.iter().zip([tau1[k], tau2[k]]).map(|(t, e)| t / e).collect();
        worst.check("τ / τ_published", &relative, &[1.0, 1.0], EXACT);
    }
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    let mut worst = Worst::default();
    let chain = ARM.standard();
    for (q, qd, qdd) in STATES {
        let tau = inverse_dynamics(&chain, &q, &qd, &qdd);
        let solved = forward_dynamics(&chain, &q, &qd, tau.as_slice()).expect("M is positive definite");
        worst.check("q̈", solved.as_slice(), &qdd, EXACT);
    }
}

#[test]
fn forward_dynamics_needs_a_positive_definite_mass_matrix() {
    // A massless slider without armature: M = 0.
    let mut chain = sliders(1.0)[0].clone();
    chain.rows[0].link = None;
    chain.rows[0].armature = 0.0;
    assert_eq!(forward_dynamics(&chain, &[0.1], &[0.2], &[1.0]), None);
}

/// Checks that `chain` fails the planarity check at `row` (of `kind`) with a message naming it.
fn check_not_planar(chain: &Chain, row: usize, kind: JointKind, message_start: &str) {
    let error: NotPlanar = check_planar(chain).expect_err("the chain leaves the plane");
    let message = error.to_string();
    println!("{message}");
    assert_eq!((error.row, error.kind), (row, kind), "{message}");
    assert!(message.starts_with(message_start), "{message}");
}

/// Sets a DH row's twist.
fn set_alpha(row: &mut Row, alpha: f64) {
    let Placement::Dh(dh) = &mut row.placement else { panic!("a DH row") };
    dh.alpha = alpha;
}

#[test]
fn planarity_accepts_planar_chains() {
    let mut tilted_and_back = ARM.standard();
    // A ±π/2 twist, a prismatic joint in the plane, a twist back and a revolute joint about z.
    set_alpha(&mut tilted_and_back.rows[1], FRAC_PI_2);
    tilted_and_back.rows.push(Row::new(JointKind::Prismatic, Dh { a: 0.1, alpha: -FRAC_PI_2, d: 0.2, theta: PI }));
    tilted_and_back.rows.push(Row::new(JointKind::Revolute, Dh { a: 0.3, alpha: PI, d: -0.1, theta: 0.4 }));
    for chain in [ARM.standard(), ARM.modified(), lab_arm(), tilted_and_back] {
        assert_eq!(check_planar(&chain), Ok(()), "{}", chain.name);
    }
    for chain in sliders(1.0) {
        assert_eq!(check_planar(&chain), Ok(()), "{:?}", chain.convention);
    }
}

#[test]
fn planarity_reports_the_first_row_out_of_the_plane() {
    // A twist of π/2 after row 0 tips the axis of revolute row 1 into the plane.
    let mut tipped = ARM.standard();
    set_alpha(&mut tipped.rows[0], FRAC_PI_2);
    tipped.rows.push(revolute(0.1, 0.0, None));
    check_not_planar(
        &tipped,
        1,
        JointKind::Revolute,
        "row 2 (revolute) makes the chain spatial: its axis tilts out of the base z direction",
    );

    // In the modified convention a row's own twist moves its axis.
    let mut own_twist = ARM.modified();
    set_alpha(&mut own_twist.rows[1], 0.3);
    check_not_planar(&own_twist, 1, JointKind::Revolute, "row 2 (revolute) makes the chain spatial");

    // A standard prismatic first row slides along base z.
    let mut vertical = ARM.standard();
    vertical.rows.insert(0, Row::new(JointKind::Prismatic, Dh { a: 0.1, ..Dh::default() }));
    check_not_planar(
        &vertical,
        0,
        JointKind::Prismatic,
        "row 1 (prismatic) makes the chain spatial: its axis leaves the base x–y plane",
    );

    // A fixed row (not reported itself) turned by θ = π/4 about a horizontal z, then twisted:
    // the following axis points neither along z nor into the plane.
    let skew = Row::new(JointKind::Fixed, Dh { a: 0.0, alpha: FRAC_PI_2, d: 0.0, theta: PI / 4.0 });
    let mut skewed = sliders(1.0)[1].clone();
    skewed.rows.insert(1, skew);
    check_not_planar(&skewed, 2, JointKind::Prismatic, "row 3 (prismatic) makes the chain spatial");
}
