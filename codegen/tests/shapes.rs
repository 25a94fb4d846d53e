//! Links written as a shape (`shape = { box = [...] }` with a `density` or a `mass`) become the
//! same bodies as their mass properties written out: the bundled seed robots rebuilt from their
//! geometry, the default centre of mass in both conventions, every TOML spelling.

use std::path::Path;

use eomgen_runtime::chain::Chain;
use eomgen_runtime::geometry::{MassProperties, Shape};

fn parse(source: &str) -> Chain {
    eomgen_codegen::parse(source, Path::new("test.toml")).unwrap_or_else(|error| panic!("{error}"))
}

fn bundled(name: &str) -> Chain {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots").join(format!("{name}.toml"));
    eomgen_codegen::load(&path).unwrap_or_else(|error| panic!("{error}"))
}

/// The bodies of `actual` and `expected` agree to `tolerance`, relative per quantity; everything
/// else about the chains is equal. Returns the worst relative difference.
fn same_chain(actual: &Chain, expected: &Chain, tolerance: f64) -> f64 {
    assert_eq!(actual.rows.len(), expected.rows.len());
    let mut worst: f64 = 0.0;
    for (i, (a, e)) in actual.rows.iter().zip(&expected.rows).enumerate() {
        assert_eq!(
            (a.kind, a.placement, a.limits, a.friction, a.armature),
            (e.kind, e.placement, e.limits, e.friction, e.armature)
        );
        let (Some(a), Some(e)) = (a.link, e.link) else {
            assert_eq!(a.link, e.link, "row {}", i + 1);
            continue;
        };
        let relative = |x: &[f64], y: &[f64]| {
            let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            x.iter().zip(y).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale.max(f64::MIN_POSITIVE)
        };
        for (what, error) in [
            ("mass", relative(&[a.mass], &[e.mass])),
            ("com", relative(&a.com, &e.com)),
            ("inertia", relative(&a.inertia, &e.inertia)),
        ] {
            assert!(error <= tolerance, "row {}: {what} differs by {error:.1e}: {a:?} vs {e:?}", i + 1);
            worst = worst.max(error);
        }
    }
    worst
}

#[test]
fn the_lab_arm_is_its_three_boxes_at_1000_kg_per_cubic_metre() {
    let from_shapes = parse(
        r#"
        name = "lab_2dof"
        convention = "standard"
        gravity = [0.0, -9.81, 0.0]
        angles = "degrees"

        [[joints]]
        type = "revolute"
        a = 0.40
        limits = [0, 180]
        link = { shape = { box = [0.40, 0.03, 0.03] }, density = 1000.0 }

        [[joints]]
        type = "revolute"
        a = 0.20
        limits = [0, 180]
        link = { shape = { box = [0.20, 0.03, 0.03] }, density = 1000.0 }

        # The end-effector block hangs beyond the tool frame: its centre is stated.
        [[joints]]
        type = "fixed"
        link = { shape = { box = [0.04, 0.03, 0.03] }, density = 1000.0, com = [0.02, 0.0, 0.0] }
        "#,
    );
    let worst = same_chain(&from_shapes, &bundled("lab_2dof"), 1e-12);
    println!("lab_2dof from its boxes vs robots/lab_2dof.toml: worst relative difference {worst:.1e}");
}

#[test]
fn the_paper_arm_is_two_thin_rods_of_its_masses() {
    let from_shapes = parse(
        r#"
        name = "paper_2dof"
        convention = "standard"
        gravity = [0.0, -9.81, 0.0]

        [[joints]]
        type = "revolute"
        a = 0.13
        link = { shape = { rod = 0.13 }, mass = 0.01808 }

        [[joints]]
        type = "revolute"
        a = 0.132
        link = { shape = { rod = 0.132 }, mass = 0.01693 }
        "#,
    );
    same_chain(&from_shapes, &bundled("paper_2dof"), 1e-15);
}

/// The body of the only row of a one-joint arm whose link is `link` (TOML inline-table fields).
fn body(convention: &str, link: &str) -> Option<MassProperties> {
    let source = format!(
        "name = \"arm\"\nconvention = \"{convention}\"\n[[joints]]\ntype = \"revolute\"\na = 0.3\nlink = {{ {link} }}\n"
    );
    parse(&source).rows[0].link
}

#[test]
fn the_centre_of_mass_defaults_to_the_middle_of_the_link_in_either_convention() {
    let standard = body("standard", "shape = { cylinder = [0.3, 0.02] }, mass = 1.5").unwrap();
    assert_eq!(standard.com, [-0.15, 0.0, 0.0]);
    let modified = body("modified", "shape = { cylinder = [0.3, 0.02] }, mass = 1.5").unwrap();
    assert_eq!(modified.com, [0.15, 0.0, 0.0]);
    assert_eq!(standard.inertia, modified.inertia);
    assert_eq!(standard.inertia, Shape::Cylinder { length: 0.3, radius: 0.02 }.inertia(1.5));
    let placed = body("standard", "shape = { cylinder = [0.3, 0.02] }, mass = 1.5, com = [0.1, 0.0, 0.05]").unwrap();
    assert_eq!((placed.com, placed.inertia), ([0.1, 0.0, 0.05], standard.inertia));
}

#[test]
fn a_shape_takes_a_density_or_a_mass() {
    let tube = Shape::Tube { length: 0.13, width: 0.015, height: 0.015, wall: 0.001 };
    let by_density = body("standard", "shape = { tube = [0.13, 0.015, 0.015, 0.001] }, density = 2700").unwrap();
    assert_eq!(by_density.mass, tube.mass_for_density(2700.0));
    assert_eq!(by_density.inertia, tube.inertia(by_density.mass));
    let by_mass = body("standard", "shape = { tube = [0.13, 0.015, 0.015, 0.001] }, mass = 0.01808").unwrap();
    assert_eq!((by_mass.mass, by_mass.inertia), (0.01808, tube.inertia(0.01808)));
    let solid = body("standard", "shape = { box = [0.3, 0.05, 0.02] }, density = 7850.0").unwrap();
    assert_eq!(solid.mass, 7850.0 * 0.3 * 0.05 * 0.02);
    let rod = body("standard", "shape = { rod = 0.3 }, mass = 2").unwrap();
    assert_eq!(rod.inertia, [0.0, 2.0 * 0.09 / 12.0, 2.0 * 0.09 / 12.0, 0.0, 0.0, 0.0]);
}

#[test]
fn a_massless_shape_is_no_body() {
    let source = "name = \"arm\"\nconvention = \"standard\"\n\
                  [[joints]]\ntype = \"revolute\"\na = 0.3\nlink = { shape = { rod = 0.3 }, mass = 0 }\n\
                  [[joints]]\ntype = \"fixed\"\nlink = { shape = { box = [0.1, 0.1, 0.1] }, mass = 1 }\n";
    assert_eq!(parse(source).rows[0].link, None);
}

#[test]
fn shapes_may_be_written_inline_dotted_or_with_headers() {
    let header = "name = \"arm\"\nconvention = \"standard\"\n[[joints]]\ntype = \"revolute\"\na = 0.4\n";
    let spellings = [
        "[joints.link]\nshape = { box = [0.4, 0.03, 0.03] }\ndensity = 1000.0\n",
        "[joints.link]\nshape.box = [0.4, 0.03, 0.03]\ndensity = 1000.0\n",
        "[joints.link]\ndensity = 1000.0\n[joints.link.shape]\nbox = [0.4, 0.03, 0.03]\n",
        "link.shape.box = [0.4, 0.03, 0.03]\nlink.density = 1000.0\n",
        "link = { shape = { box = [0.4, 0.03, 0.03] }, density = 1000.0 }\n",
    ];
    let chains: Vec<Chain> = spellings.iter().map(|link| parse(&format!("{header}{link}"))).collect();
    for (chain, spelling) in chains.iter().zip(spellings) {
        assert_eq!(chain, &chains[0], "{spelling}");
    }
    let link = chains[0].rows[0].link.unwrap();
    assert_eq!(link.com, [-0.2, 0.0, 0.0]);
    assert!((link.mass - 0.36).abs() < 1e-15);
}
