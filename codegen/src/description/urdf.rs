//! The URDF front-end: a robot as its vendor ships it, read into the same [`Chain`] a TOML
//! description becomes, each joint of the chosen chain an origin row ([`Origin`]).
//!
//! What is read: `<link>`s with their `<inertial>` (`origin` xyz and rpy, the tensor rotated
//! into the link's frame; a link without one is massless) and `<joint>`s with `type`,
//! `<parent>`, `<child>`, `<origin>`, `<axis>` (normalised; URDF's default `1 0 0`),
//! `<limit lower upper>` and `<dynamics damping friction>` (viscous and Coulomb friction).
//! `revolute` and `continuous` joints (the latter without limits) are revolute rows, `prismatic`
//! ones prismatic, `fixed` ones fixed. Everything else of the file (`<visual>`, `<collision>`,
//! meshes and `package://` paths, `<transmission>`, `<gazebo>`, `<material>`) is ignored.
//!
//! The chain runs from a base link to a tip link (the file's root and its one leaf unless
//! [`ReadOptions`] says otherwise). A branch off it is lumped into the chain link it hangs from,
//! as Pinocchio's `buildReducedModel` does with joints locked: links on `fixed` joints (a flange,
//! `tool0`, sensor frames) as they are, moving ones (a gripper's fingers) locked at zero; the
//! [`Reading`] says which joints were locked. What lies above the base is fixed ground and is
//! not read further. Angles within [`SNAP_TOLERANCE`](eomgen_runtime::chain::SNAP_TOLERANCE) of a right angle are taken as one.
//! A URDF has no gravity: `[0, 0, −9.81]`, ROS's z up (REP 103), unless one
//! is given. Numbers are bounded as a TOML file's are (a length within 1e6 m, a mass within
//! 1e9 kg, …), and an angle that reads as degrees is warned about as a TOML file's is, the first
//! of each attribute (`rpy="0 0 90"`, a revolute joint's `lower="-180"`). Links' mass properties
//! are checked as a TOML link's are; [`ReadOptions::inertia_warn`] makes the bodies that
//! `inertia_check = "warn"` takes in a TOML file warnings.
//!
//! Every problem of the file is recorded with the element's place and reading goes on, so one
//! error lists them all. Elements, links and joints are named in it as the file names them.

use std::ops::Range;

use eomgen_runtime::chain::{Api, Chain, Convention, Friction, JointKind, Origin, Placement, Row};
use eomgen_runtime::geometry::MassProperties;
use roxmltree::{Document, Node};

use super::Findings;
use super::format::{Angles, InertiaCheck};
use super::tree::{self, End, Tree, TreeProblem};
use super::validate::{
    MAX_ROWS, Measure, Verdict, coefficient_problem, degrees_in_radians, inertia_problem, label_problem,
    limits_measure, name_problem, range, snap, suggest_name, unit_axis, verdict, whole_chain_problem,
};
use super::xml::{self, NotXml, attribute_of, number_problem, tag_span, value_span, words};
use crate::error::{ChainProblem, ProblemKind, UrdfProblem, ValueProblem};
use crate::model::frames::Rigid;

/// ROS's gravity: z up (REP 103).
pub const URDF_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// How the chain of a tree (a URDF, an MJCF model) is chosen and named. All optional: the
/// defaults suit a file that is one serial chain.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReadOptions {
    /// The chain's fixed end (default: the file's root link; an MJCF model's world).
    pub base: Option<String>,
    /// The chain's moving end, whose frame is the tool frame (default: the one leaf below the
    /// base); in an MJCF model a body or a site.
    pub tip: Option<String>,
    /// The module's name (default: the robot's `name`, an MJCF model's `model`, made a valid module
    /// name).
    pub name: Option<String>,
    /// Gravity in the base link's frame, m/s² (default: a URDF's [`URDF_GRAVITY`], an MJCF model's
    /// `<option gravity>`).
    pub gravity: Option<[f64; 3]>,
    /// Whether an inertial that is inconsistent as published (a zero mass with inertia, principal
    /// moments that violate the triangle inequality) is a warning rather than an error, as
    /// `inertia_check = "warn"` makes it in a TOML link. A negative principal moment stays an error.
    pub inertia_warn: bool,
}

impl ReadOptions {
    /// The options set, by their field names, in the order of the fields.
    pub fn given(&self) -> Vec<&'static str> {
        let set = [
            ("base", self.base.is_some()),
            ("tip", self.tip.is_some()),
            ("name", self.name.is_some()),
            ("gravity", self.gravity.is_some()),
            ("inertia_warn", self.inertia_warn),
        ];
        set.into_iter().filter(|&(_, given)| given).map(|(field, _)| field).collect()
    }
}

/// What the reading of a tree (a URDF, an MJCF model) decided that a person should know: shown by
/// `eomgen check`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Reading {
    /// The format read: `"urdf"` or `"mjcf"`.
    pub format: &'static str,
    /// The chain's base and tip links.
    pub ends: (String, String),
    /// The moving joints off the chain, locked at zero, each with the chain link it rides on.
    pub locked: Vec<(String, String)>,
    /// The links lumped into a chain link (branches on fixed or locked joints), with that link.
    pub lumped: Vec<(String, String)>,
    /// Whether gravity was taken as [`URDF_GRAVITY`] because none was given.
    pub default_gravity: bool,
    /// The file's sections that hold nothing of the rigid-body dynamics and were not read
    /// (an MJCF model's `<actuator>`, `<tendon>`, `<sensor>`, `<equality>`, `<contact>`).
    pub ignored: Vec<String>,
}

/// One `<link>`.
struct Link<'a> {
    name: &'a str,
    node: Node<'a, 'a>,
    body: Option<MassProperties>,
}

/// One `<joint>`, as far as it could be read.
struct Joint<'a> {
    name: &'a str,
    node: Node<'a, 'a>,
    /// `None` for a type eomgen does not take (recorded when on the chain).
    kind: Option<JointKind>,
    /// What the joint is, when eomgen does not model it (`"a floating joint"`, `"a planar joint"`,
    /// a mimic joint), and where the file says so.
    unsupported: Option<(&'static str, Range<usize>)>,
    parent: Option<&'a str>,
    child: Option<&'a str>,
    origin: Origin,
    limits: Option<[f64; 2]>,
    /// `<limit velocity effort>`: the largest speed and torque (`None` for absent or 0).
    rates: [Option<f64>; 2],
    friction: Friction,
}

/// Reads the URDF `source`; every problem goes to `found`. `None` when one was found.
pub(super) fn read(source: &str, options: &ReadOptions, found: &Findings) -> Option<(Chain, Reading)> {
    let parsing = roxmltree::ParsingOptions { allow_dtd: true, ..roxmltree::ParsingOptions::default() };
    let document = match Document::parse_with_options(source, parsing) {
        Ok(document) => document,
        Err(error) => {
            let (span, problem) = not_xml(source, &error);
            found.add(Some(span), None, "", ProblemKind::Urdf(problem));
            return None;
        }
    };
    let robot = document.root_element();
    if let Some(node) = robot.descendants().find(|node| is_xacro(node)) {
        found.add(Some(tag_span(node)), None, "", ProblemKind::Urdf(UrdfProblem::Xacro));
        return None;
    }
    if robot.tag_name().name() != "robot" {
        let problem = UrdfProblem::NotRobot { found: robot.tag_name().name().to_owned() };
        found.add(Some(tag_span(robot)), None, "", ProblemKind::Urdf(problem));
        return None;
    }
    let reader = Reader { found, inertia_warn: options.inertia_warn };
    let links = reader.links(robot);
    let joints = reader.joints(robot);
    let tree_links: Vec<tree::Link> =
        links.iter().map(|link| tree::Link { name: link.name, body: link.body }).collect();
    let tree_joints: Vec<tree::Joint> = joints
        .iter()
        .map(|joint| tree::Joint {
            parent: joint.parent,
            child: joint.child,
            fixed: joint.kind == Some(JointKind::Fixed),
            placement: placement(&joint.origin),
        })
        .collect();
    let ends = Tree::with_ends(&tree_links, &tree_joints, options.base.as_deref(), options.tip.as_deref());
    let (tree, (base, tip)) = match ends {
        Ok(found) => found,
        Err(problems) => {
            problems.into_iter().for_each(|problem| reader.tree_problem(problem, &links, &joints));
            return None;
        }
    };
    let path = tree.path(base, tip);
    let mut reading = Reading {
        format: "urdf",
        ends: (links[base].name.to_owned(), links[tip].name.to_owned()),
        default_gravity: options.gravity.is_none(),
        ..Reading::default()
    };
    if let Some(&j) = path.get(MAX_ROWS) {
        let (problem, joint) = (ChainProblem::TooLong { rows: path.len(), max: MAX_ROWS }, &joints[j]);
        let named = (joint.name.to_owned(), joint.child.unwrap_or_default().to_owned());
        reader.problem(tag_span(joint.node), UrdfProblem::Chain { problem, ends: reading.ends, joint: Some(named) });
        return None;
    }
    let mut rows = Vec::with_capacity(path.len());
    for &j in &path {
        let joint = &joints[j];
        if let Some((kind, span)) = &joint.unsupported {
            reader.problem(span.clone(), UrdfProblem::Unsupported { joint: joint.name.to_owned(), kind });
        }
        let (Some(kind), Some(child)) = (joint.kind, joint.child.and_then(|name| tree.link(name))) else {
            continue;
        };
        reader.label(joint.node, "joint");
        reader.label(links[child].node, "link");
        let lumped = tree.lumped(child, &path, &tree_links, &tree_joints);
        let on = links[child].name;
        reading.locked.extend(lumped.locked.iter().map(|&j| (joints[j].name.to_owned(), on.to_owned())));
        reading.lumped.extend(lumped.links.iter().map(|&l| (links[l].name.to_owned(), on.to_owned())));
        let link = lumped.body;
        let (placement, limits, friction) = (Placement::Origin(joint.origin), joint.limits, joint.friction);
        let [max_velocity, max_effort] = joint.rates;
        let (name, link_name) = (Some(joint.name.to_owned()), joint.child.map(str::to_owned));
        rows.push(Row {
            kind,
            placement,
            limits,
            friction,
            armature: 0.0,
            max_velocity,
            max_effort,
            link,
            shape: None,
            name,
            link_name,
        });
    }
    if !found.is_empty() {
        return None;
    }
    let name = match &options.name {
        Some(name) => reader.asked(xml::asked_name(name))?,
        None => module_name(robot.attribute("name").unwrap_or("robot")),
    };
    let gravity = match options.gravity {
        Some(gravity) => reader.asked(xml::asked_gravity(gravity))?,
        None => URDF_GRAVITY,
    };
    // The convention applies to DH rows only, and an imported chain has none.
    let mut chain = Chain { name, convention: Convention::Modified, gravity, rows, api: Api::Planar };
    if let Some((row, problem)) = whole_chain_problem(&mut chain, None) {
        // The rows are the path's joints, in order; no joint moves when the problem has no row.
        let joint = path.get(row.unwrap_or(0)).map(|&j| &joints[j]);
        let span = joint.map_or_else(|| tag_span(robot), |joint| tag_span(joint.node));
        let joint = joint.map(|joint| (joint.name.to_owned(), joint.child.unwrap_or_default().to_owned()));
        reader.problem(span, UrdfProblem::Chain { problem, ends: reading.ends, joint });
        return None;
    }
    Some((chain, reading))
}

/// Why `source` is not XML, and where, in a URDF's terms: xacro's undeclared namespace is xacro.
fn not_xml(source: &str, error: &roxmltree::Error) -> (Range<usize>, UrdfProblem) {
    let (span, fault) = xml::not_xml(source, error, Some("xacro"));
    let problem = match fault {
        NotXml::Namespace => UrdfProblem::Xacro,
        NotXml::Truncated => UrdfProblem::Truncated,
        NotXml::Message(message) => UrdfProblem::NotXml(message),
    };
    (span, problem)
}

/// A robot's `name` as a module name: as it is when it is one, else in snake case
/// (`UR5e` → `ur5e`, `my-robot` → `my_robot`; `robot_` before a leading digit), else `robot`.
pub fn module_name(name: &str) -> String {
    match name_problem(name) {
        None => name.to_owned(),
        Some(_) => suggest_name(name).unwrap_or_else(|| "robot".to_owned()),
    }
}

/// Whether a node is xacro's: an element or attribute in xacro's namespace, or a `${…}` expression.
fn is_xacro(node: &Node) -> bool {
    let in_xacro = |namespace: Option<&str>| namespace.is_some_and(|uri| uri.contains("xacro"));
    node.is_element()
        && (in_xacro(node.tag_name().namespace())
            || node.attributes().any(|a| in_xacro(a.namespace()) || a.value().contains("${")))
}

/// Where a joint's `<parent>` or `<child>` (`tag`) names its link; the joint's tag when it has
/// no such element.
fn link_span(joint: Node, tag: &str) -> Range<usize> {
    child(joint, tag).map_or_else(|| tag_span(joint), |end| value_span(end, "link"))
}

/// An element in words: "joint `elbow`", "link `forearm`".
fn named(tag: &str, node: Node) -> String {
    match node.attribute("name") {
        Some(name) => format!("{tag} `{name}`"),
        None => format!("a {tag}"),
    }
}

/// A joint's origin as a transform: `Trans(xyz) · Rz(yaw) Ry(pitch) Rx(roll)`.
fn placement(origin: &Origin) -> Rigid {
    Rigid { rotation: origin.rotation(), translation: origin.xyz }
}

/// The reading of one file: where problems go.
struct Reader<'f> {
    found: &'f Findings,
    inertia_warn: bool,
}

impl<'f> Reader<'f> {
    fn problem(&self, span: Range<usize>, problem: UrdfProblem) {
        self.found.add(Some(span), None, "", ProblemKind::Urdf(problem));
    }

    /// A `<joint>`'s or `<link>`'s `name` that becomes a row's, checked as every reader's names are.
    fn label(&self, node: Node, tag: &str) {
        let Some(reason) = node.attribute("name").and_then(label_problem) else { return };
        // The name itself is what is wrong: the element is said without it.
        let (element, problem) = (attribute_of("name", &format!("a {tag}")), ValueProblem::BadLabel { reason });
        self.found.add(
            Some(value_span(node, "name")),
            None,
            "",
            ProblemKind::Urdf(UrdfProblem::Value { element, problem }),
        );
    }

    /// What the options ask for (`--name`, `--gravity`), if it is acceptable; else recorded.
    fn asked<T>(&self, asked: Result<T, (String, ValueProblem)>) -> Option<T> {
        asked
            .map_err(|(element, problem)| {
                self.found.add(None, None, "", ProblemKind::Urdf(UrdfProblem::Value { element, problem }));
            })
            .ok()
    }

    /// Records a value problem of `element` (in words) at `span`.
    fn reject(&self, span: Range<usize>, element: String, problem: ValueProblem) {
        self.problem(span, UrdfProblem::Value { element, problem });
    }

    /// An attribute of `node`, recorded as missing when absent.
    fn required<'a>(&self, node: Node<'a, 'a>, element: &str, attribute: &'static str) -> Option<&'a str> {
        let value = node.attribute(attribute);
        if value.is_none() {
            self.missing(node, element, attribute);
        }
        value
    }

    /// Records that `node` (`element`, in words) lacks the attribute `attribute`.
    fn missing(&self, node: Node, element: &str, attribute: &'static str) {
        self.problem(tag_span(node), UrdfProblem::MissingAttribute { element: element.to_owned(), attribute });
    }

    /// `N` numbers separated by white space in attribute `attribute` of `node`, each finite and
    /// within `measure`'s bound; `default` when the attribute is absent (`None`: required). An
    /// angle in radians that reads as degrees ([`degrees_in_radians`]) is warned about, the
    /// attribute's first.
    fn numbers<const N: usize>(
        &self,
        node: Node,
        element: &str,
        attribute: &'static str,
        measure: Measure,
        default: Option<[f64; N]>,
    ) -> Option<[f64; N]> {
        let Some(attr) = node.attribute_node(attribute) else {
            if default.is_none() {
                self.missing(node, element, attribute);
            }
            return default;
        };
        let described = attribute_of(attribute, element);
        let words = words(attr.value(), node.document().input_text(), attr.range_value());
        let parsed: Option<Vec<(f64, Range<usize>)>> =
            words.into_iter().map(|(span, word)| Some((word.parse().ok()?, span))).collect();
        let Some(numbers) = parsed.filter(|numbers| numbers.len() == N) else {
            let problem = UrdfProblem::NotNumbers { element: described, expected: N, found: attr.value().to_owned() };
            self.problem(attr.range_value(), problem);
            return None;
        };
        let wrong = numbers.iter().find_map(|(value, span)| Some((span.clone(), number_problem(*value, measure)?)));
        if let Some((span, problem)) = wrong {
            self.reject(span, described, problem);
            return None;
        }
        if let Measure::Angle(Angles::Radians) = measure
            && let Some((span, problem)) =
                numbers.iter().find_map(|(value, span)| Some((span.clone(), degrees_in_radians(*value)?)))
        {
            let problem = UrdfProblem::Value { element: described, problem };
            self.found.warn(Some(span), None, "", ProblemKind::Urdf(problem));
        }
        Some(std::array::from_fn(|i| numbers[i].0))
    }

    /// `<origin xyz rpy>` under `node` (zeros when absent), the angles snapped to multiples of π/2
    /// ([`SNAP_TOLERANCE`](eomgen_runtime::chain::SNAP_TOLERANCE), as every reader's).
    fn origin(&self, node: Node, element: &str) -> Option<([f64; 3], [f64; 3])> {
        let Some(origin) = child(node, "origin") else { return Some(([0.0; 3], [0.0; 3])) };
        let element = format!("{element}'s `<origin>`");
        let xyz = self.numbers::<3>(origin, &element, "xyz", Measure::Length, Some([0.0; 3]));
        let rpy = self.numbers::<3>(origin, &element, "rpy", Measure::Angle(Angles::Radians), Some([0.0; 3]));
        Some((xyz?, rpy?.map(snap)))
    }

    /// The `<link>`s that have a name, the first of each name; a `<robot>` without any is recorded.
    fn links<'a>(&self, robot: Node<'a, 'a>) -> Vec<Link<'a>> {
        let nodes: Vec<Node<'a, 'a>> = robot.children().filter(|node| node.has_tag_name("link")).collect();
        if nodes.is_empty() {
            self.problem(tag_span(robot), UrdfProblem::NoLinks);
        }
        let mut links: Vec<Link<'a>> = Vec::new();
        let mut names = std::collections::BTreeSet::new();
        for node in nodes {
            let Some(name) = self.required(node, "a link", "name") else { continue };
            if !names.insert(name) {
                self.problem(tag_span(node), UrdfProblem::DuplicateName { what: "link", name: name.to_owned() });
                continue;
            }
            let body = child(node, "inertial").and_then(|inertial| self.inertial(inertial, &named("link", node)));
            links.push(Link { name, node, body });
        }
        links
    }

    /// An `<inertial>` as a body in its link's frame: the tensor rotated by the origin's rpy, its
    /// centre at the origin's xyz; `None` for a massless one or one that could not be read. It is
    /// checked as a TOML link's body is.
    fn inertial(&self, inertial: Node, link: &str) -> Option<MassProperties> {
        let element = format!("{link}'s `<inertial>`");
        let (xyz, rpy) = self.origin(inertial, &element)?;
        let mass_node = child(inertial, "mass");
        let inertia_node = child(inertial, "inertia");
        for (present, tag) in [(mass_node.is_some(), "mass"), (inertia_node.is_some(), "inertia")] {
            if !present {
                self.problem(tag_span(inertial), UrdfProblem::MissingElement { element: element.clone(), child: tag });
            }
        }
        let (mass_node, inertia_node) = (mass_node?, inertia_node?);
        let mass_element = format!("{element}'s `<mass>`");
        let mass = self.numbers::<1>(mass_node, &mass_element, "value", Measure::Mass, None);
        let inertia_element = format!("{element}'s `<inertia>`");
        let moments = ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"]
            .map(|attribute| self.numbers::<1>(inertia_node, &inertia_element, attribute, Measure::Inertia, None));
        let [mass] = mass?;
        let mut tensor = [0.0; 6];
        for (entry, moment) in tensor.iter_mut().zip(moments) {
            [*entry] = moment?;
        }
        let (mass_span, mass_value) = (value_span(mass_node, "value"), attribute_of("value", &mass_element));
        if mass < 0.0 {
            self.reject(mass_span, mass_value, ValueProblem::NegativeMass(mass));
            return None;
        }
        if mass == 0.0 {
            if tensor == [0.0; 6] {
                return None;
            }
            self.inconsistent(mass_span, mass_value, ValueProblem::ZeroMassWithInertia)?;
        }
        if let Some(problem) = inertia_problem(&tensor) {
            self.inconsistent(tag_span(inertia_node), inertia_element, problem)?;
        }
        let body = MassProperties { mass, com: [0.0; 3], inertia: tensor };
        let rotated = Rigid { rotation: Origin { rpy, ..Origin::default() }.rotation(), translation: xyz };
        Some(rotated.carry(&body))
    }

    /// A body inconsistent as published, by the policy of every reader ([`verdict`]): a warning
    /// when [`ReadOptions::inertia_warn`] takes it (as `inertia_check = "warn"` would,
    /// [`ValueProblem::is_accepted_by_warn`]), an error otherwise (`None`).
    fn inconsistent(&self, span: Range<usize>, element: String, problem: ValueProblem) -> Option<()> {
        let check = if self.inertia_warn { InertiaCheck::Warn } else { InertiaCheck::Check };
        match verdict(check, &problem) {
            Verdict::Warn => {
                self.found.warn(Some(span), None, "", ProblemKind::Urdf(UrdfProblem::Value { element, problem }));
                Some(())
            }
            Verdict::Reject | Verdict::Accept => {
                self.reject(span, element, problem);
                None
            }
        }
    }

    fn joints<'a>(&self, robot: Node<'a, 'a>) -> Vec<Joint<'a>> {
        let mut joints: Vec<Joint<'a>> = Vec::new();
        let mut names = std::collections::BTreeSet::new();
        for node in robot.children().filter(|node| node.has_tag_name("joint")) {
            // A joint that cannot be read whole still joins its links, so that the tree is checked
            // without an error of its own for the link it would leave without a parent.
            let name = self.required(node, "a joint", "name").unwrap_or_default();
            if !name.is_empty() && !names.insert(name) {
                self.problem(tag_span(node), UrdfProblem::DuplicateName { what: "joint", name: name.to_owned() });
            }
            joints.push(self.joint(node, name));
        }
        joints
    }

    /// A joint as far as it can be read: its problems recorded, what could not be read left at
    /// its default (no chain is built from it then). What a joint's type makes meaningless (a
    /// fixed joint's axis, limits and friction, a continuous one's limits) is not read.
    fn joint<'a>(&self, node: Node<'a, 'a>, name: &'a str) -> Joint<'a> {
        let element = named("joint", node);
        let type_name = self.required(node, &element, "type").unwrap_or_default();
        let type_span = value_span(node, "type");
        let (kind, mut unsupported, continuous) = match type_name {
            "revolute" => (Some(JointKind::Revolute), None, false),
            "continuous" => (Some(JointKind::Revolute), None, true),
            "prismatic" => (Some(JointKind::Prismatic), None, false),
            "fixed" => (Some(JointKind::Fixed), None, false),
            "floating" => (None, Some(("a floating joint", type_span)), false),
            "planar" => (None, Some(("a planar joint", type_span)), false),
            "" => (None, None, false),
            other => {
                let problem = UrdfProblem::UnknownJointType { joint: name.to_owned(), found: other.to_owned() };
                self.problem(type_span, problem);
                (None, None, false)
            }
        };
        if let Some(mimic) = child(node, "mimic") {
            unsupported = Some(("a mimic joint (its variable follows another joint's)", tag_span(mimic)));
        }
        let link_of = |tag: &'static str| match child(node, tag) {
            Some(end) => self.required(end, &format!("{element}'s `<{tag}>`"), "link"),
            None => {
                self.problem(tag_span(node), UrdfProblem::MissingElement { element: element.clone(), child: tag });
                None
            }
        };
        let (parent, child_link) = (link_of("parent"), link_of("child"));
        let (xyz, rpy) = self.origin(node, &element).unwrap_or_default();
        let moves = matches!(kind, Some(JointKind::Revolute | JointKind::Prismatic));
        // A fixed joint's axis means nothing (files write `0 0 0`): the rows' default stands.
        let axis = if moves { self.axis(node, &element) } else { Some(Origin::default().axis) };
        let limit = child(node, "limit").filter(|_| moves);
        let limits = limit.filter(|_| !continuous).and_then(|limit| self.limits(limit, &element, kind));
        let rates = limit.map_or([None; 2], |limit| self.rates(limit, &element));
        let dynamics = child(node, "dynamics").filter(|_| moves);
        let friction = dynamics.map_or_else(Friction::default, |dynamics| self.friction(dynamics, &element));
        let origin = Origin { xyz, rpy, axis: axis.unwrap_or_default() };
        Joint { name, node, kind, unsupported, parent, child: child_link, origin, limits, rates, friction }
    }

    /// A moving joint's `<axis>`, normalised (URDF's default, `1 0 0`, when absent); a zero one is
    /// recorded.
    fn axis(&self, joint: Node, element: &str) -> Option<[f64; 3]> {
        let Some(axis) = child(joint, "axis") else { return Some([1.0, 0.0, 0.0]) };
        let described = format!("{element}'s `<axis>`");
        let xyz = self.numbers::<3>(axis, &described, "xyz", Measure::Coefficient, Some([1.0, 0.0, 0.0]))?;
        let unit = unit_axis(xyz);
        if unit.is_none() {
            self.reject(value_span(axis, "xyz"), described, ValueProblem::ZeroAxis);
        }
        unit
    }

    /// A moving joint's `<limit lower upper>` (a revolute one's snapped to multiples of π/2), by
    /// the rule of every reader ([`range`]): `None` for `[0, 0]` (URDF's default limits are zero:
    /// none was meant), or for a range with no room to move (recorded) or one that could not be
    /// read.
    fn limits(&self, limit: Node, element: &str, kind: Option<JointKind>) -> Option<[f64; 2]> {
        let described = format!("{element}'s `<limit>`");
        let measure = limits_measure(kind, Angles::Radians);
        let lower = self.numbers::<1>(limit, &described, "lower", measure, Some([0.0]));
        let upper = self.numbers::<1>(limit, &described, "upper", measure, Some([0.0]));
        let ([lower], [upper]) = (lower?, upper?);
        let snapped = |limit| match measure {
            Measure::Angle(_) => snap(limit),
            _ => limit,
        };
        match range(lower, upper) {
            Ok(range) => range.map(|limits| limits.map(snapped)),
            Err(problem) => {
                self.reject(tag_span(limit), described, problem);
                None
            }
        }
    }

    /// A moving joint's `<limit velocity effort>` (a continuous joint's too): each `None` when
    /// absent or 0, a negative one recorded.
    fn rates(&self, limit: Node, element: &str) -> [Option<f64>; 2] {
        let described = format!("{element}'s `<limit>`");
        ["velocity", "effort"].map(|attribute| {
            let [value] = self.numbers::<1>(limit, &described, attribute, Measure::Coefficient, Some([0.0]))?;
            if let Some(problem) = coefficient_problem(value) {
                self.reject(value_span(limit, attribute), attribute_of(attribute, &described), problem);
                return None;
            }
            (value > 0.0).then_some(value)
        })
    }

    /// A moving joint's `<dynamics damping friction>`: its viscous and Coulomb friction, neither
    /// negative (a negative one is recorded).
    fn friction(&self, dynamics: Node, element: &str) -> Friction {
        let described = format!("{element}'s `<dynamics>`");
        let coefficient = |attribute| {
            let [value] = self.numbers::<1>(dynamics, &described, attribute, Measure::Coefficient, Some([0.0]))?;
            if let Some(problem) = coefficient_problem(value) {
                self.reject(value_span(dynamics, attribute), attribute_of(attribute, &described), problem);
            }
            Some(value)
        };
        Friction {
            viscous: coefficient("damping").unwrap_or_default(),
            coulomb: coefficient("friction").unwrap_or_default(),
        }
    }

    /// Words a problem of the tree (`links` and `joints` the ones it was built from) at the
    /// element it is about.
    fn tree_problem(&self, problem: TreeProblem, links: &[Link], joints: &[Joint]) {
        let link = |l: usize| links[l].name.to_owned();
        let joint = |j: usize| joints[j].name.to_owned();
        let (span, problem) = match problem {
            TreeProblem::UnknownLink { joint: j, end, name, suggestion } => {
                let tag = match end {
                    End::Parent => "parent",
                    End::Child => "child",
                };
                (
                    Some(link_span(joints[j].node, tag)),
                    UrdfProblem::UnknownLink { joint: joint(j), link: name, suggestion },
                )
            }
            TreeProblem::TwoParents { link: l, first, second } => {
                let problem = UrdfProblem::TwoParents { link: link(l), first: joint(first), second: joint(second) };
                (Some(link_span(joints[second].node, "child")), problem)
            }
            TreeProblem::Cycle { link: l, joints: cycle } => {
                let problem = UrdfProblem::Cycle { link: link(l), joints: cycle.into_iter().map(joint).collect() };
                (Some(tag_span(links[l].node)), problem)
            }
            TreeProblem::Roots { roots } => {
                let span = roots.get(1).map_or(0..0, |&second| tag_span(links[second].node));
                (Some(span), UrdfProblem::Roots { roots: roots.into_iter().map(link).collect() })
            }
            TreeProblem::Ends { problem, at } => (at.map(|l| tag_span(links[l].node)), UrdfProblem::Ends(problem)),
        };
        self.found.add(span, None, "", ProblemKind::Urdf(problem));
    }
}

/// The first child element of `node` with tag `tag`.
fn child<'a>(node: Node<'a, 'a>, tag: &str) -> Option<Node<'a, 'a>> {
    node.children().find(|n| n.has_tag_name(tag))
}
