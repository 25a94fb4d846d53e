//! Chains and comparisons the algorithms' unit tests share. In the canonical ring two equal
//! expressions have equal terms, so one algorithm is checked against another term by term.

use eomgen_runtime::chain::{Api, Chain, Convention, Dh, JointKind, Row};
use eomgen_runtime::geometry::MassProperties;

use crate::algebra::canonical::{Poly, PolyRing, Symbols};
use crate::algebra::poly::TrigPoly;
use crate::model::frames::JointFrames;

/// The textbook two-link arm: links l1, l2, centres of mass lc1, lc2 from each joint,
/// inertias I1, I2 about the centres of mass; `[l1, l2, lc1, lc2, m1, m2, I1, I2]`.
pub fn two_link(convention: Convention) -> (Chain, [f64; 8]) {
    let (l1, l2, lc1, lc2, m1, m2, i1, i2) = (0.13, 0.132, 0.061, 0.07, 0.018, 0.017, 2.5e-5, 2.4e-5);
    let link = |l: f64, lc: f64, m: f64, i: f64| MassProperties {
        mass: m,
        com: match convention {
            // Standard DH frames sit at the link's far end, modified ones at its joint.
            Convention::Standard => [lc - l, 0.0, 0.0],
            Convention::Modified => [lc, 0.0, 0.0],
        },
        inertia: [0.0, i, i, 0.0, 0.0, 0.0],
    };
    let row = |a: f64, body: MassProperties| Row {
        link: Some(body),
        ..Row::new(JointKind::Revolute, Dh { a, ..Dh::default() })
    };
    let rows = match convention {
        Convention::Standard => vec![row(l1, link(l1, lc1, m1, i1)), row(l2, link(l2, lc2, m2, i2))],
        Convention::Modified => vec![row(0.0, link(l1, lc1, m1, i1)), row(l1, link(l2, lc2, m2, i2))],
    };
    let chain = Chain { name: "two_link".into(), convention, gravity: [0.0, -9.81, 0.0], rows, api: Api::Planar };
    (chain, [l1, l2, lc1, lc2, m1, m2, i1, i2])
}

/// A spatial R-P-R chain with twisted axes, offsets, off-diagonal inertias and a fixed row
/// carrying a payload: every joint model and every kind of constant placement.
pub fn spatial_rpr(convention: Convention) -> Chain {
    let body =
        |mass: f64, com: [f64; 3]| MassProperties { mass, com, inertia: [0.02, 0.03, 0.01, 0.002, -0.001, 0.003] };
    let rows = vec![
        Row {
            link: Some(body(1.5, [0.05, 0.02, -0.1])),
            ..Row::new(JointKind::Revolute, Dh { a: 0.1, alpha: std::f64::consts::FRAC_PI_2, d: 0.3, theta: 0.2 })
        },
        Row {
            link: Some(body(0.8, [0.0, 0.03, 0.12])),
            ..Row::new(JointKind::Prismatic, Dh { a: 0.05, alpha: -0.7, d: 0.1, theta: std::f64::consts::FRAC_PI_2 })
        },
        Row {
            link: Some(body(0.5, [0.02, -0.04, 0.06])),
            ..Row::new(JointKind::Revolute, Dh { a: 0.2, alpha: 1.1, d: -0.05, theta: 0.0 })
        },
        Row { link: Some(body(0.2, [0.0, 0.0, 0.03])), ..Row::new(JointKind::Fixed, Dh { d: 0.08, ..Dh::default() }) },
    ];
    Chain { name: "rpr".into(), convention, gravity: [0.3, -1.2, -9.81], rows, api: Api::Spatial }
}

/// The canonical ring of a chain's joint frames.
pub fn ring(frames: &JointFrames) -> PolyRing {
    PolyRing::new(Symbols { variables: frames.joints.iter().map(|frame| frame.joint.variable()).collect() })
}

/// The largest coefficient of `p`.
fn largest(p: &TrigPoly) -> f64 {
    p.terms().map(|(_, c)| c.abs()).fold(0.0, f64::max)
}

/// Asserts `a` and `b` equal as polynomials, entry by entry, to within `tolerance` of the
/// largest coefficient of any of them, printing the worst difference.
pub fn assert_same(r: &PolyRing, a: &[Poly], b: &[Poly], tolerance: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let scale = a.iter().chain(b).map(|&p| largest(r.get(p))).fold(f64::MIN_POSITIVE, f64::max);
    let worst = a.iter().zip(b).map(|(&x, &y)| largest(&r.get(x).sub(r.get(y)))).fold(0.0, f64::max) / scale;
    println!("{what}: worst coefficient difference {worst:.1e} of the largest coefficient");
    assert!(worst <= tolerance, "{what}: {worst:.1e} > {tolerance:.1e}");
}
