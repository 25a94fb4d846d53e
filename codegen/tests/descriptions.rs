//! Good descriptions become the expected [`Chain`]: defaults, units, spellings.

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

use eomgen_runtime::chain::{Api, Chain, Convention, Dh, Friction, JointKind, Placement, Row};
use eomgen_runtime::geometry::MassProperties;

fn parse(source: &str) -> Chain {
    eomgen_codegen::parse(source, Path::new("test.toml")).unwrap_or_else(|error| panic!("{error}"))
}

#[test]
fn a_full_description_becomes_its_chain() {
    let chain = parse(
        r#"
        name = "arm"
        convention = "modified"
        gravity = [0.0, 0.0, -9.81]

        [[joints]]
        type = "prismatic"
        name = "lift"
        link_name = "carriage"
        a = 0.1
        alpha = 1.5707963267948966
        d = 0.2
        theta = 0.3
        limits = [-0.5, 0.5]
        friction = { viscous = 1.5, coulomb = 0.5 }
        armature = 0.25
        max_velocity = 0.8
        max_effort = 400
        [joints.link]
        mass = 2
        com = [0.1, 0, 0]
        inertia = [1, 2, 2, 0, 0, 0]

        [[joints]]
        type = "fixed"
        "#,
    );
    let prismatic = Row {
        kind: JointKind::Prismatic,
        placement: Placement::Dh(Dh { a: 0.1, alpha: FRAC_PI_2, d: 0.2, theta: 0.3 }),
        limits: Some([-0.5, 0.5]),
        friction: Friction { viscous: 1.5, coulomb: 0.5 },
        armature: 0.25,
        max_velocity: Some(0.8),
        max_effort: Some(400.0),
        link: Some(MassProperties { mass: 2.0, com: [0.1, 0.0, 0.0], inertia: [1.0, 2.0, 2.0, 0.0, 0.0, 0.0] }),
        shape: None,
        name: Some("lift".to_owned()),
        link_name: Some("carriage".to_owned()),
    };
    let expected = Chain {
        name: "arm".to_owned(),
        convention: Convention::Modified,
        gravity: [0.0, 0.0, -9.81],
        rows: vec![prismatic, Row::new(JointKind::Fixed, Dh::default())],
        api: Api::Planar,
    };
    // Modified DH: Rx(π/2) comes first, so the prismatic axis is base −y, in the plane.
    assert_eq!(chain, expected);
}

const HEADER: &str = "name = \"arm\"\nconvention = \"standard\"\n";

/// A fixed row carrying a body off every axis, so that each joint before it moves inertia
/// (a valid description's mass matrix is positive definite) while the rows under test stay bare.
const LOAD: &str = "[[joints]]\ntype = \"fixed\"\na = 0.1\n\
                    [joints.link]\nmass = 1\ncom = [0.1, 0.1, 0]\ninertia = [0.01, 0.01, 0.01, 0, 0, 0]\n";

/// `parse` of `source` with [`LOAD`] appended.
fn parse_loaded(source: &str) -> Chain {
    parse(&format!("{source}{LOAD}"))
}

#[test]
fn optional_fields_take_their_defaults() {
    let chain = parse_loaded(&format!("{HEADER}[[joints]]\ntype = \"revolute\"\n"));
    assert_eq!(chain.gravity, [0.0, -9.81, 0.0]);
    assert_eq!(chain.convention, Convention::Standard);
    assert_eq!(chain.rows[0], Row::new(JointKind::Revolute, Dh::default()));
}

#[test]
fn degrees_convert_exactly_and_right_angles_snap() {
    let chain = parse_loaded(&format!(
        "{HEADER}angles = \"degrees\"\n\
         [[joints]]\ntype = \"fixed\"\nalpha = 90\ntheta = 90\n\
         [[joints]]\ntype = \"prismatic\"\nalpha = -90\nlimits = [-0.5, 0.5]\n\
         [[joints]]\ntype = \"revolute\"\ntheta = 30\nlimits = [-180, 135]\n"
    ));
    let [base, slide, turn, _] = &chain.rows[..] else { panic!("{chain:?}") };
    assert_eq!(base.dh().unwrap().alpha.to_bits(), FRAC_PI_2.to_bits());
    assert_eq!(base.dh().unwrap().theta.to_bits(), FRAC_PI_2.to_bits());
    assert_eq!(slide.dh().unwrap().alpha.to_bits(), (-FRAC_PI_2).to_bits());
    // A prismatic joint's limits are lengths: not converted.
    assert_eq!(slide.limits, Some([-0.5, 0.5]));
    assert_eq!(turn.dh().unwrap().theta.to_bits(), (30.0 * (PI / 180.0)).to_bits());
    assert_eq!(turn.limits, Some([-PI, 135.0 * (PI / 180.0)]));
}

#[test]
fn radians_near_a_right_angle_snap_too() {
    let chain = parse_loaded(&format!(
        "{HEADER}[[joints]]\ntype = \"revolute\"\na = 0.2\nalpha = 3.141592653589793\ntheta = 1.5707963267949\n\
         [[joints]]\ntype = \"revolute\"\ntheta = 0.3\nalpha = 1e-13\n"
    ));
    assert_eq!(chain.rows[0].dh().unwrap().alpha.to_bits(), PI.to_bits());
    assert_eq!(chain.rows[0].dh().unwrap().theta.to_bits(), FRAC_PI_2.to_bits());
    assert_eq!(chain.rows[1].dh().unwrap().theta, 0.3);
    assert_eq!(chain.rows[1].dh().unwrap().alpha.to_bits(), 0.0f64.to_bits());
}

/// A URDF's rounded right angle (`1.57079632679`, 4.9e-12 short of π/2) is one in a TOML file
/// too: every reader rounds right angles within the same tolerance.
#[test]
fn a_rounded_right_angle_snaps_as_in_a_urdf() {
    let chain = parse_loaded(&format!("{HEADER}[[joints]]\ntype = \"revolute\"\na = 0.2\nalpha = 1.57079632679\n"));
    assert_eq!(chain.rows[0].dh().unwrap().alpha.to_bits(), FRAC_PI_2.to_bits());
}

/// `limits = [0, 0]` is no limits, as a URDF's `lower="0" upper="0"` (its default) is; `[1, 1]`
/// stays an error in both (`tests/bad/limits_equal.toml`, `tests/bad_urdf/limits_empty.urdf`).
#[test]
fn zero_limits_are_no_limits_as_in_a_urdf() {
    let chain = parse_loaded(&format!("{HEADER}[[joints]]\ntype = \"revolute\"\na = 0.2\nlimits = [0, 0]\n"));
    assert_eq!(chain.rows[0].limits, None);
}

#[test]
fn tables_may_be_written_inline_dotted_or_with_headers() {
    let headers = parse(&format!(
        "{HEADER}[[joints]]\ntype = \"revolute\"\na = 0.5\nfriction = {{ viscous = 0.1 }}\n\
         [joints.link]\nmass = 1.0\ncom = [-0.25, 0, 0]\ninertia = [0, 0.02, 0.02, 0, 0, 0]\n"
    ));
    let dotted = parse(&format!(
        "{HEADER}[[joints]]\ntype = \"revolute\"\na = 0.5\nfriction.viscous = 0.1\n\
         link.mass = 1.0\nlink.com = [-0.25, 0, 0]\nlink.inertia = [0, 0.02, 0.02, 0, 0, 0]\n"
    ));
    let inline = parse(&format!(
        "{HEADER}joints = [\n  {{ type = \"revolute\", a = 0.5, friction = {{ viscous = 0.1 }}, \
         link = {{ mass = 1.0, com = [-0.25, 0, 0], inertia = [0, 0.02, 0.02, 0, 0, 0] }} }},\n]\n"
    ));
    assert_eq!(headers, dotted);
    assert_eq!(headers, inline);
    assert_eq!(headers.rows[0].friction, Friction { viscous: 0.1, coulomb: 0.0 });
}

#[test]
fn a_body_without_mass_or_inertia_is_no_body() {
    let chain = parse_loaded(&format!(
        "{HEADER}[[joints]]\ntype = \"revolute\"\n\
         [joints.link]\nmass = 0\ncom = [0.1, 0, 0]\ninertia = [0, 0, 0, 0, 0, 0]\n"
    ));
    assert_eq!(chain.rows[0].link, None);
}

#[test]
fn a_point_mass_and_the_largest_accepted_values_are_fine() {
    let chain = parse_loaded(&format!(
        "{HEADER}[[joints]]\ntype = \"revolute\"\na = 1e6\n\
         [joints.link]\nmass = 1e9\ncom = [-1e6, 0, 0]\ninertia = [0, 0, 0, 0, 0, 0]\n"
    ));
    assert_eq!(chain.rows[0].link.unwrap().mass, 1e9);
}

#[test]
fn shaped_links_keep_their_shape_and_read_back_from_to_toml() {
    let chain = parse(
        r#"
        name = "shaped"
        convention = "standard"
        gravity = [0.0, -9.81, 0.0]
        [[joints]]
        type = "revolute"
        a = 0.13
        link = { shape = { tube = [0.13, 0.015, 0.015, 0.001] }, density = 2571.0 }
        [[joints]]
        type = "revolute"
        a = 0.2
        link = { shape = { cylinder = [0.2, 0.01] }, mass = 0.0 }
        [[joints]]
        type = "fixed"
        a = 0.1
        link = { shape = { rod = 0.1 }, mass = 0.05 }
        "#,
    );
    let placed = |row: usize| chain.rows[row].shape.expect("a shaped link keeps its shape");
    assert_eq!(placed(0).centroid, [-0.065, 0.0, 0.0]);
    assert_eq!(placed(1).shape, eomgen_runtime::geometry::Shape::Cylinder { length: 0.2, radius: 0.01 });
    assert_eq!(chain.rows[1].link, None, "a massless shaped link has no body, but its shape");
    assert_eq!(parse(&eomgen_codegen::to_toml(&chain)), chain);
}
