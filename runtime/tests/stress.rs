//! The root-section stresses against hand numbers of beam theory: a cantilevered tube and a
//! solid box under a tip load (`σ = F L c / I`), a tube and a cylinder twisted (`τ = T / (2 A_m
//! t)`, `2 T / (π r³)`), a square bar twisted (`T / (0.208 s³)`, Timoshenko's table), the two
//! combined (von Mises), an axial pull, and a section away from the joint frame's origin.

use approx::assert_relative_eq;
use eomgen_runtime::geometry::{Placed, Shape};
use eomgen_runtime::stress::{Profile, RootSection};

const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// The seed paper's link-1 tube, 15 × 15 × 1 mm, at the joint frame's origin along x.
fn tube() -> RootSection {
    RootSection {
        profile: Profile::Tube { width: 0.015, height: 0.015, wall: 0.001 },
        origin: [0.0; 3],
        axes: IDENTITY,
    }
}

#[test]
fn a_cantilevered_tube_under_a_tip_load_has_the_textbook_bending_stress() {
    // 1 N down (−y) at the tip, 0.13 m out: the joint holds 1 N up and 0.13 N·m about z.
    let stress = tube().stress(&[0.0, 1.0, 0.0, 0.0, 0.0, 0.13]);
    // I = (15⁴ − 13⁴) / 12 mm⁴ = 1838.667 mm⁴, c = 7.5 mm: σ = 0.13 · 0.0075 / I = 530 276 Pa.
    let second_moment = (50_625.0 - 28_561.0) / 12.0 * 1e-12;
    let expected = 0.13 * 0.0075 / second_moment;
    assert_relative_eq!(stress.bending, expected, max_relative = 1e-12);
    assert_relative_eq!(stress.normal, 530_275.6, max_relative = 1e-6);
    assert_eq!((stress.axial, stress.torsion), (0.0, 0.0));
    assert_relative_eq!(stress.von_mises, stress.normal, max_relative = 1e-15);
}

#[test]
fn a_cantilevered_solid_box_under_a_tip_load_has_the_textbook_bending_stress() {
    // 20 mm wide (y), 10 mm high (z), 2 N along +z at 0.25 m: the joint holds −2 N along z and
    // a moment about y of 0.5 N·m (r × f of the load is −0.5 ŷ, so the joint's is +0.5 ŷ).
    let section =
        RootSection { profile: Profile::Rectangle { width: 0.02, height: 0.01 }, origin: [0.0; 3], axes: IDENTITY };
    let stress = section.stress(&[0.0, 0.0, -2.0, 0.0, 0.5, 0.0]);
    // I_y = w h³ / 12 = 0.02 · 0.01³ / 12 = 1.6667e-9 m⁴, c = 5 mm: σ = 0.5 · 0.005 / I_y = 1.5 MPa.
    assert_relative_eq!(stress.bending, 1.5e6, max_relative = 1e-12);
    assert_relative_eq!(stress.normal, 1.5e6, max_relative = 1e-12);
}

#[test]
fn a_twisted_tube_has_bredts_shear_and_a_twisted_cylinder_the_textbook_one() {
    // τ = T / (2 A_m t), A_m = (15 − 1)² mm² = 196 mm², t = 1 mm: 1 N·m gives 2.551 MPa.
    let stress = tube().stress(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
    assert_relative_eq!(stress.torsion, 1.0 / (2.0 * 196e-6 * 1e-3), max_relative = 1e-12);
    assert_relative_eq!(stress.torsion, 2_551_020.4, max_relative = 1e-7);
    assert_eq!(stress.normal, 0.0);
    let rod = RootSection { profile: Profile::Circle { radius: 0.005 }, origin: [0.0; 3], axes: IDENTITY };
    let stress = rod.stress(&[0.0, 0.0, 0.0, -0.5, 0.0, 0.0]);
    assert_relative_eq!(stress.torsion, 2.0 * 0.5 / (std::f64::consts::PI * 0.005_f64.powi(3)), max_relative = 1e-12);
}

#[test]
fn a_twisted_square_bar_has_the_shear_of_timoshenkos_table() {
    let bar =
        RootSection { profile: Profile::Rectangle { width: 0.01, height: 0.01 }, origin: [0.0; 3], axes: IDENTITY };
    let stress = bar.stress(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
    // τ_max = T / (α s³), α = 0.208 for a square (to the table's three digits).
    assert_relative_eq!(stress.torsion, 1.0 / (0.208 * 1e-6), max_relative = 1e-3);
    // A 2:1 rectangle: α = 0.246 (T / (α b c²), b the long side, c the short one); Roark's fit
    // is within 0.5 % of the table.
    let flat = RootSection { profile: Profile::Rectangle { width: 0.02, height: 0.01 }, ..bar };
    let stress = flat.stress(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
    assert_relative_eq!(stress.torsion, 1.0 / (0.246 * 0.02 * 1e-4), max_relative = 5e-3);
}

#[test]
fn bending_and_torsion_together_have_the_hand_von_mises_stress() {
    let stress = tube().stress(&[0.0, 1.0, 0.0, 1.0, 0.0, 0.13]);
    // σ = 530 275.6 Pa, τ = 2 551 020.4 Pa: √(σ² + 3 τ²) = 4 450 203 Pa.
    let (sigma, tau): (f64, f64) =
        (0.13 * 0.0075 / ((50_625.0 - 28_561.0) / 12.0 * 1e-12), 1.0 / (2.0 * 196e-6 * 1e-3));
    assert_relative_eq!(stress.von_mises, (sigma * sigma + 3.0 * tau * tau).sqrt(), max_relative = 1e-12);
    assert_relative_eq!(stress.von_mises, 4_450_203.1, max_relative = 1e-7);
}

#[test]
fn a_pull_is_tension_and_adds_to_bending_at_the_worst_corner() {
    // The joint pulls the link back towards itself (−x) with 10 N: tension, N / A.
    let area = (225.0 - 169.0) * 1e-6;
    let stress = tube().stress(&[-10.0, 1.0, 0.0, 0.0, 0.0, 0.13]);
    assert_relative_eq!(stress.axial, 10.0 / area, max_relative = 1e-12);
    assert_relative_eq!(stress.normal, 10.0 / area + stress.bending, max_relative = 1e-12);
    // Pushed, it is compression, and the corner where bending compresses is the worst.
    let pushed = tube().stress(&[10.0, 1.0, 0.0, 0.0, 0.0, 0.13]);
    assert_relative_eq!(pushed.axial, -10.0 / area, max_relative = 1e-12);
    assert_relative_eq!(pushed.normal, stress.normal, max_relative = 1e-12);
}

#[test]
fn a_section_away_from_the_joint_frame_carries_the_moment_moved_there() {
    // A link whose shape starts 0.1 m out along x (its centroid at 0.25 m, 0.3 m long), and a
    // joint frame turned a quarter about z from the link's axes.
    let placed = Placed {
        shape: Shape::Tube { length: 0.3, width: 0.015, height: 0.015, wall: 0.001 },
        centroid: [0.25, 0.0, 0.0],
    };
    let quarter = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]];
    let section = RootSection::of(&placed, [0.0; 3], quarter).expect("a tube has a section");
    assert_eq!(section.origin, [0.0, 0.1, 0.0]);
    // 1 N along the joint frame's −x at its origin is 1 N along the link's −y, 0.1 m in: at the
    // section, the moment less r × f, r = (0, 0.1, 0), f = (−1, 0, 0): −0.1 about z.
    let wrench = section.wrench(&[-1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    for (got, expected) in wrench.iter().zip([0.0, 1.0, 0.0, 0.0, 0.0, -0.1]) {
        assert_relative_eq!(*got, expected, epsilon = 1e-15);
    }
    assert!(
        RootSection::of(&Placed { shape: Shape::Rod { length: 0.3 }, centroid: [0.0; 3] }, [0.0; 3], quarter).is_none()
    );
}
