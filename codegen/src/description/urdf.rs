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
//! [`UrdfOptions`] says otherwise). A branch off it is lumped into the chain link it hangs from,
//! as Pinocchio's `buildReducedModel` does with joints locked: links on `fixed` joints (a flange,
//! `tool0`, sensor frames) as they are, moving ones (a gripper's fingers) locked at zero; the
//! [`Reading`] says which joints were locked. What lies above the base is fixed ground and is
//! not read further. Angles within [`URDF_SNAP_TOLERANCE`] of a right angle are taken as one.
//! A URDF has no gravity: `[0, 0, −9.81]`, ROS's z up (REP 103), unless one
//! is given. Links' mass properties are checked as a TOML link's are;
//! [`UrdfOptions::inertia_warn`] makes an impossible body a warning, as `inertia_check = "warn"`
//! does in a TOML file.
//!
//! Every problem of the file is recorded with the element's place and reading goes on, so one
//! error lists them all.

use std::collections::BTreeMap;
use std::ops::Range;

use eomgen_runtime::chain::{Api, Chain, Convention, Friction, JointKind, Origin, Placement, Row};
use eomgen_runtime::geometry::MassProperties;
use roxmltree::{Document, Node};

use super::Findings;
use super::validate::{inertia_problem, name_problem, snap_within, suggest_name, unit_axis, whole_chain_problem};
use crate::error::{ProblemKind, UrdfProblem, ValueProblem};
use crate::model::frames::Rigid;
use crate::suggest::closest;

/// An angle of a URDF (an `rpy`, a revolute joint's limit) this close (rad) to a multiple of π/2
/// is taken to be that multiple. URDF files write right angles rounded, `1.57079632679` (4.9e-12
/// short of π/2) being ROS's habit; taken as written, their placements would carry cosines of
/// 5e-12 into the generated code, where exact zeros fold.
pub const URDF_SNAP_TOLERANCE: f64 = 1e-9;

/// ROS's gravity: z up (REP 103).
pub const URDF_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// How a URDF's chain is chosen and named. All optional: the defaults suit a file that is one
/// serial chain.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UrdfOptions {
    /// The chain's fixed end (default: the file's root link).
    pub base: Option<String>,
    /// The chain's moving end, whose frame is the tool frame (default: the one leaf below the base).
    pub tip: Option<String>,
    /// The module's name (default: the robot's `name`, made a valid module name).
    pub name: Option<String>,
    /// Gravity in the base link's frame, m/s² (default: [`URDF_GRAVITY`]).
    pub gravity: Option<[f64; 3]>,
    /// Whether an inertial that no rigid body can have is a warning rather than an error.
    pub inertia_warn: bool,
}

/// What the reading of a URDF decided that a person should know: shown by `eomgen check`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Reading {
    /// The chain's base and tip links.
    pub ends: (String, String),
    /// The moving joints off the chain, locked at zero, each with the chain link it rides on.
    pub locked: Vec<(String, String)>,
    /// The links lumped into a chain link (branches on fixed or locked joints), with that link.
    pub lumped: Vec<(String, String)>,
    /// Whether gravity was taken as [`URDF_GRAVITY`] because none was given.
    pub default_gravity: bool,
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
    /// What the type is, when eomgen does not model it: `"floating"`, `"planar"`, `"a mimic joint"`.
    unsupported: Option<&'static str>,
    continuous: bool,
    parent: Option<&'a str>,
    child: Option<&'a str>,
    origin: Origin,
    limits: Option<[f64; 2]>,
    friction: Friction,
}

/// Reads the URDF `source`; every problem goes to `found`. `None` when one was found.
pub(super) fn read(source: &str, options: &UrdfOptions, found: &Findings) -> Option<(Chain, Reading)> {
    let parsing = roxmltree::ParsingOptions { allow_dtd: true, ..roxmltree::ParsingOptions::default() };
    let document = match Document::parse_with_options(source, parsing) {
        Ok(document) => document,
        Err(error) => {
            let xacro = matches!(&error, roxmltree::Error::UnknownNamespace(prefix, _) if prefix == "xacro");
            let position = error.pos();
            let offset = offset_of(source, position.row as usize, position.col as usize);
            // The message without the position, which the rendering shows.
            let message = error.to_string();
            let message = message.rsplit_once(" at ").map_or(message.as_str(), |(message, _)| message).to_owned();
            let problem = if xacro { UrdfProblem::Xacro } else { UrdfProblem::NotXml(message) };
            found.add(Some(offset..offset + 1), None, "", ProblemKind::Urdf(problem));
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
    let tree = reader.tree(&links, &joints)?;
    let (base, tip) = reader.ends(&links, &tree, options)?;
    let path = tree.path(base, tip);
    let mut reading = Reading {
        ends: (links[base].name.to_owned(), links[tip].name.to_owned()),
        default_gravity: options.gravity.is_none(),
        ..Reading::default()
    };
    let mut rows = Vec::with_capacity(path.len());
    for &j in &path {
        let joint = &joints[j];
        if let Some(kind) = joint.unsupported {
            let problem = UrdfProblem::Unsupported { joint: joint.name.to_owned(), kind };
            found.add(Some(tag_span(joint.node)), None, "", ProblemKind::Urdf(problem));
        }
        let (Some(kind), Some(child)) = (joint.kind, joint.child.and_then(|name| tree.index.get(name))) else {
            continue;
        };
        let link = tree.lumped(*child, &path, &links, &joints, &mut reading);
        let limits = if kind == JointKind::Fixed || joint.continuous { None } else { joint.limits };
        let friction = if kind == JointKind::Fixed { Friction::default() } else { joint.friction };
        let placement = Placement::Origin(joint.origin);
        rows.push(Row { kind, placement, limits, friction, armature: 0.0, link, shape: None });
    }
    if !found.is_empty() {
        return None;
    }
    let name = options.name.clone().unwrap_or_else(|| module_name(robot.attribute("name").unwrap_or("robot")));
    // The convention applies to DH rows only, and an imported chain has none.
    let mut chain = Chain {
        name,
        convention: Convention::Modified,
        gravity: options.gravity.unwrap_or(URDF_GRAVITY),
        rows,
        api: Api::Planar,
    };
    if let Some((row, problem)) = whole_chain_problem(&mut chain, None) {
        let span = row.and_then(|row| path.get(row)).map(|&j| tag_span(joints[j].node));
        found.add(span, row, "", ProblemKind::Chain(problem));
        return None;
    }
    Some((chain, reading))
}

/// A robot's `name` as a module name: as it is when it is one, else in snake case
/// (`UR5e` → `ur5e`, `my-robot` → `my_robot`; `robot_` before a leading digit), else `robot`.
pub fn module_name(name: &str) -> String {
    match name_problem(name) {
        None => name.to_owned(),
        Some(_) => suggest_name(name).unwrap_or_else(|| "robot".to_owned()),
    }
}

/// The byte offset of 1-based `row` and `column` (in characters) of `source`.
fn offset_of(source: &str, row: usize, column: usize) -> usize {
    let line_start: usize = source.split_inclusive('\n').take(row.saturating_sub(1)).map(str::len).sum();
    let line = &source[line_start.min(source.len())..];
    line_start + line.char_indices().nth(column.saturating_sub(1)).map_or(line.len(), |(i, _)| i)
}

/// Whether a node is xacro's: an element or attribute in xacro's namespace, or a `${…}` expression.
fn is_xacro(node: &Node) -> bool {
    let in_xacro = |namespace: Option<&str>| namespace.is_some_and(|uri| uri.contains("xacro"));
    node.is_element()
        && (in_xacro(node.tag_name().namespace())
            || node.attributes().any(|a| in_xacro(a.namespace()) || a.value().contains("${")))
}

/// The span of an element's start tag's name (`<joint` of `<joint name="…">`).
fn tag_span(node: Node) -> Range<usize> {
    let start = node.range().start;
    start..start + 1 + node.tag_name().name().len()
}

/// An element in words: "joint `elbow`", "link `forearm`".
fn named(tag: &str, node: Node) -> String {
    match node.attribute("name") {
        Some(name) => format!("{tag} `{name}`"),
        None => format!("a {tag}"),
    }
}

/// The links and joints by name and the tree they form.
struct Tree<'a> {
    /// Link name → index.
    index: BTreeMap<&'a str, usize>,
    /// Per link, the joint it hangs from.
    parent: Vec<Option<usize>>,
    /// Per link, the joints hanging from it, in file order.
    children: Vec<Vec<usize>>,
    root: usize,
    /// Per joint, its child link.
    child: Vec<Option<usize>>,
    /// Per joint, its parent link.
    parent_link: Vec<Option<usize>>,
}

impl Tree<'_> {
    /// The joints from `base` down to `tip`, base first (`tip` hangs below `base`).
    fn path(&self, base: usize, tip: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut link = tip;
        while link != base {
            let Some(joint) = self.parent[link] else { break };
            path.push(joint);
            link = self.parent_link[joint].unwrap_or(base);
        }
        path.reverse();
        path
    }

    /// Whether `link` hangs below `base` (or is it).
    fn below(&self, link: usize, base: usize) -> bool {
        let mut at = link;
        loop {
            if at == base {
                return true;
            }
            match self.parent[at].and_then(|joint| self.parent_link[joint]) {
                Some(up) => at = up,
                None => return false,
            }
        }
    }

    /// The leaves at or below `link`, in file order.
    fn leaves(&self, link: usize, into: &mut Vec<usize>) {
        let below: Vec<usize> = self.children[link].iter().filter_map(|&joint| self.child[joint]).collect();
        if below.is_empty() {
            into.push(link);
        }
        for child in below {
            self.leaves(child, into);
        }
    }

    /// Chain link `link`'s body with every branch off the chain (`path`) lumped in: links on
    /// fixed joints as they are, moving ones locked at zero (recorded in `reading`).
    fn lumped(
        &self,
        link: usize,
        path: &[usize],
        links: &[Link],
        joints: &[Joint],
        reading: &mut Reading,
    ) -> Option<MassProperties> {
        let mut body = links[link].body;
        let mut stack: Vec<(usize, Rigid)> = self.children[link]
            .iter()
            .filter(|joint| !path.contains(joint))
            .map(|&joint| (joint, Rigid::IDENTITY))
            .collect();
        while let Some((joint, above)) = stack.pop() {
            let Some(child) = self.child[joint] else { continue };
            let at = above.then(&placement(&joints[joint].origin));
            let (chain_link, branch) = (links[link].name.to_owned(), links[child].name.to_owned());
            if joints[joint].kind != Some(JointKind::Fixed) {
                reading.locked.push((joints[joint].name.to_owned(), chain_link.clone()));
            }
            reading.lumped.push((branch, chain_link));
            if let Some(branch_body) = &links[child].body {
                let carried = at.carry(branch_body);
                body = Some(body.map_or(carried, |body| body.combine(&carried)));
            }
            stack.extend(self.children[child].iter().rev().map(|&below| (below, at)));
        }
        body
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

    /// An attribute of `node`, recorded as missing when absent.
    fn required<'a>(&self, node: Node<'a, 'a>, element: &str, attribute: &'static str) -> Option<&'a str> {
        let value = node.attribute(attribute);
        if value.is_none() {
            self.problem(tag_span(node), UrdfProblem::MissingAttribute { element: element.to_owned(), attribute });
        }
        value
    }

    /// `N` numbers separated by white space in attribute `attribute` of `node`, finite; `default`
    /// when the attribute is absent (`None`: required).
    fn numbers<const N: usize>(
        &self,
        node: Node,
        element: &str,
        attribute: &'static str,
        default: Option<[f64; N]>,
    ) -> Option<[f64; N]> {
        let Some(attr) = node.attribute_node(attribute) else {
            if default.is_none() {
                self.problem(tag_span(node), UrdfProblem::MissingAttribute { element: element.to_owned(), attribute });
            }
            return default;
        };
        let text = attr.value();
        let described = format!("`{attribute}` of {element}");
        let parsed: Vec<Option<f64>> = text.split_whitespace().map(|word| word.parse().ok()).collect();
        let values: Option<Vec<f64>> = parsed.iter().copied().collect();
        match values {
            Some(values) if values.len() == N => {
                if let Some(&value) = values.iter().find(|value| !value.is_finite()) {
                    let problem = UrdfProblem::Value { element: described, problem: ValueProblem::NotFinite(value) };
                    self.problem(attr.range_value(), problem);
                    return None;
                }
                values.try_into().ok()
            }
            _ => {
                let problem = UrdfProblem::NotNumbers { element: described, expected: N, found: text.to_owned() };
                self.problem(attr.range_value(), problem);
                None
            }
        }
    }

    /// `<origin xyz rpy>` under `node` (zeros when absent), the angles snapped to multiples of π/2
    /// ([`URDF_SNAP_TOLERANCE`]).
    fn origin(&self, node: Node, element: &str) -> Option<([f64; 3], [f64; 3])> {
        let Some(origin) = child(node, "origin") else { return Some(([0.0; 3], [0.0; 3])) };
        let element = format!("{element}'s `<origin>`");
        let xyz = self.numbers::<3>(origin, &element, "xyz", Some([0.0; 3]));
        let rpy = self.numbers::<3>(origin, &element, "rpy", Some([0.0; 3]));
        Some((xyz?, rpy?.map(|angle| snap_within(angle, URDF_SNAP_TOLERANCE))))
    }

    fn links<'a>(&self, robot: Node<'a, 'a>) -> Vec<Link<'a>> {
        let mut links: Vec<Link<'a>> = Vec::new();
        for node in robot.children().filter(|node| node.has_tag_name("link")) {
            let Some(name) = self.required(node, "a link", "name") else { continue };
            if links.iter().any(|link| link.name == name) {
                self.problem(tag_span(node), UrdfProblem::DuplicateName { what: "link", name: name.to_owned() });
                continue;
            }
            let body = child(node, "inertial").and_then(|inertial| self.inertial(inertial, &named("link", node)));
            links.push(Link { name, node, body });
        }
        links
    }

    /// An `<inertial>` as a body in its link's frame: the tensor rotated by the origin's rpy, its
    /// centre at the origin's xyz; `None` for a massless one or one that could not be read.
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
        let mass_element = format!("{element}'s `<mass>`");
        let [mass] = self.numbers::<1>(mass_node?, &mass_element, "value", None)?;
        let inertia_node = inertia_node?;
        let inertia_element = format!("{element}'s `<inertia>`");
        let mut tensor = [0.0; 6];
        for (value, attribute) in tensor.iter_mut().zip(["ixx", "iyy", "izz", "ixy", "ixz", "iyz"]) {
            *value = self.numbers::<1>(inertia_node, &inertia_element, attribute, None)?[0];
        }
        if mass < 0.0 {
            let problem = UrdfProblem::Value { element: mass_element, problem: ValueProblem::NegativeMass(mass) };
            self.problem(tag_span(mass_node?), problem);
            return None;
        }
        if let Some(problem) = inertia_problem(&tensor) {
            let problem = UrdfProblem::Value { element: inertia_element.clone(), problem };
            if self.inertia_warn {
                self.found.warn(Some(tag_span(inertia_node)), None, "", ProblemKind::Urdf(problem));
            } else {
                self.problem(tag_span(inertia_node), problem);
                return None;
            }
        }
        if mass == 0.0 && tensor != [0.0; 6] {
            let problem = UrdfProblem::Value { element: inertia_element, problem: ValueProblem::ZeroMassWithInertia };
            self.problem(tag_span(inertia_node), problem);
            return None;
        }
        if mass == 0.0 {
            return None;
        }
        let body = MassProperties { mass, com: [0.0; 3], inertia: tensor };
        let rotated = Rigid { rotation: Origin { rpy, ..Origin::default() }.rotation(), translation: xyz };
        Some(rotated.carry(&body))
    }

    fn joints<'a>(&self, robot: Node<'a, 'a>) -> Vec<Joint<'a>> {
        let mut joints: Vec<Joint<'a>> = Vec::new();
        for node in robot.children().filter(|node| node.has_tag_name("joint")) {
            // A joint that cannot be read whole still joins its links, so that the tree is checked
            // without an error of its own for the link it would leave without a parent.
            let name = self.required(node, "a joint", "name").unwrap_or_default();
            if !name.is_empty() && joints.iter().any(|joint| joint.name == name) {
                self.problem(tag_span(node), UrdfProblem::DuplicateName { what: "joint", name: name.to_owned() });
            }
            joints.push(self.joint(node, name));
        }
        joints
    }

    /// A joint as far as it can be read: its problems recorded, what could not be read left at
    /// its default (no chain is built from it then).
    fn joint<'a>(&self, node: Node<'a, 'a>, name: &'a str) -> Joint<'a> {
        let element = named("joint", node);
        let type_name = self.required(node, &element, "type").unwrap_or_default();
        let (kind, mut unsupported, continuous) = match type_name {
            "revolute" => (Some(JointKind::Revolute), None, false),
            "continuous" => (Some(JointKind::Revolute), None, true),
            "prismatic" => (Some(JointKind::Prismatic), None, false),
            "fixed" => (Some(JointKind::Fixed), None, false),
            "floating" => (None, Some("a floating joint"), false),
            "planar" => (None, Some("a planar joint"), false),
            "" => (None, None, false),
            other => {
                let span = node.attribute_node("type").map_or_else(|| tag_span(node), |a| a.range_value());
                self.problem(span, UrdfProblem::UnknownJointType { joint: name.to_owned(), found: other.to_owned() });
                (None, None, false)
            }
        };
        if child(node, "mimic").is_some() {
            unsupported = Some("a mimic joint (its variable follows another joint's)");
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
        let axis = match (kind, child(node, "axis")) {
            // A fixed joint's axis means nothing (files write `0 0 0`): the rows' default stands.
            (Some(JointKind::Fixed) | None, _) => Some(Origin::default().axis),
            // URDF's default axis.
            (Some(_), None) => Some([1.0, 0.0, 0.0]),
            (Some(_), Some(axis)) => {
                let described = format!("{element}'s `<axis>`");
                let xyz = self.numbers::<3>(axis, &described, "xyz", Some([1.0, 0.0, 0.0]));
                let unit = xyz.and_then(unit_axis);
                if xyz.is_some() && unit.is_none() {
                    let span = axis.attribute_node("xyz").map_or_else(|| tag_span(axis), |a| a.range_value());
                    self.problem(span, UrdfProblem::Value { element: described, problem: ValueProblem::ZeroAxis });
                }
                unit
            }
        };
        let limits = match child(node, "limit") {
            Some(limit) => {
                let described = format!("{element}'s `<limit>`");
                let [lower] = self.numbers::<1>(limit, &described, "lower", Some([0.0])).unwrap_or_default();
                let [upper] = self.numbers::<1>(limit, &described, "upper", Some([0.0])).unwrap_or_default();
                if lower > upper && kind != Some(JointKind::Fixed) && !continuous {
                    let problem = ValueProblem::LimitsReversed { lower, upper };
                    self.problem(tag_span(limit), UrdfProblem::Value { element: described, problem });
                }
                // URDF's default limits are zero: an empty range means none was meant.
                let snapped = |limit| match kind {
                    Some(JointKind::Revolute) => snap_within(limit, URDF_SNAP_TOLERANCE),
                    _ => limit,
                };
                (lower < upper).then_some([snapped(lower), snapped(upper)])
            }
            None => None,
        };
        let friction = match child(node, "dynamics") {
            Some(dynamics) => {
                let described = format!("{element}'s `<dynamics>`");
                let [viscous] = self.numbers::<1>(dynamics, &described, "damping", Some([0.0])).unwrap_or_default();
                let [coulomb] = self.numbers::<1>(dynamics, &described, "friction", Some([0.0])).unwrap_or_default();
                for (value, attribute) in [(viscous, "damping"), (coulomb, "friction")] {
                    if value < 0.0 {
                        let span = dynamics.attribute_node(attribute).map_or_else(|| tag_span(dynamics), |a| a.range_value());
                        let element = format!("`{attribute}` of {described}");
                        self.problem(span, UrdfProblem::Value { element, problem: ValueProblem::Negative(value) });
                    }
                }
                Friction { viscous, coulomb }
            }
            None => Friction::default(),
        };
        let origin = Origin { xyz, rpy, axis: axis.unwrap_or_default() };
        Joint { name, node, kind, unsupported, continuous, parent, child: child_link, origin, limits, friction }
    }

    /// The tree the joints make of the links: each joint's links found, each link hung from at
    /// most one joint, no cycle, one root.
    fn tree<'a>(&self, links: &[Link<'a>], joints: &[Joint<'a>]) -> Option<Tree<'a>> {
        let index: BTreeMap<&str, usize> = links.iter().enumerate().map(|(i, link)| (link.name, i)).collect();
        let names: Vec<&str> = links.iter().map(|link| link.name).collect();
        let mut parent: Vec<Option<usize>> = vec![None; links.len()];
        let mut children = vec![Vec::new(); links.len()];
        let mut child_of = vec![None; joints.len()];
        let mut parent_link = vec![None; joints.len()];
        let mut fine = true;
        for (j, joint) in joints.iter().enumerate() {
            let mut find = |name: Option<&str>, tag: &str| {
                let name = name?;
                let found = index.get(name).copied();
                if found.is_none() {
                    fine = false;
                    let span = child(joint.node, tag).and_then(|n| n.attribute_node("link")).map(|a| a.range_value());
                    let problem = UrdfProblem::UnknownLink {
                        joint: joint.name.to_owned(),
                        link: name.to_owned(),
                        suggestion: closest(name, &names).map(str::to_owned),
                    };
                    self.problem(span.unwrap_or_else(|| tag_span(joint.node)), problem);
                }
                found
            };
            let (up, down) = (find(joint.parent, "parent"), find(joint.child, "child"));
            let (Some(up), Some(down)) = (up, down) else {
                fine = false;
                continue;
            };
            if let Some(first) = parent[down] {
                fine = false;
                let problem = UrdfProblem::TwoParents { link: links[down].name.to_owned(), first: joints[first].name.to_owned() };
                self.problem(tag_span(joint.node), problem);
                continue;
            }
            parent[down] = Some(j);
            children[up].push(j);
            child_of[j] = Some(down);
            parent_link[j] = Some(up);
        }
        if !fine {
            return None;
        }
        // A link whose chain of parents comes back to it lies on a cycle.
        for start in 0..links.len() {
            let mut at = start;
            for _ in 0..links.len() {
                match parent[at].and_then(|joint| parent_link[joint]) {
                    Some(up) if up == start => {
                        self.problem(tag_span(links[start].node), UrdfProblem::Cycle { link: links[start].name.to_owned() });
                        return None;
                    }
                    Some(up) => at = up,
                    None => break,
                }
            }
        }
        let roots: Vec<usize> = (0..links.len()).filter(|&link| parent[link].is_none()).collect();
        let [root] = roots[..] else {
            let span = roots.get(1).map_or(0..0, |&second| tag_span(links[second].node));
            let roots = roots.iter().map(|&link| links[link].name.to_owned()).collect();
            self.problem(span, UrdfProblem::Roots { roots });
            return None;
        };
        Some(Tree { index, parent, children, root, child: child_of, parent_link })
    }

    /// The chain's base and tip links, as asked or by default.
    fn ends<'a>(&self, links: &[Link<'a>], tree: &Tree<'a>, options: &UrdfOptions) -> Option<(usize, usize)> {
        let names: Vec<&str> = links.iter().map(|link| link.name).collect();
        let find = |end: &'static str, name: &str| {
            let found = tree.index.get(name).copied();
            if found.is_none() {
                let suggestion = closest(name, &names).map(str::to_owned);
                let problem = UrdfProblem::NoSuchLink { end, name: name.to_owned(), suggestion };
                self.found.add(None, None, "", ProblemKind::Urdf(problem));
            }
            found
        };
        let base = match &options.base {
            Some(name) => find("base", name)?,
            None => tree.root,
        };
        let tip = match &options.tip {
            Some(name) => find("tip", name)?,
            None => {
                let mut leaves = Vec::new();
                tree.leaves(base, &mut leaves);
                match leaves[..] {
                    [leaf] => leaf,
                    _ => {
                        let leaves = leaves.iter().map(|&leaf| links[leaf].name.to_owned()).collect();
                        let problem = UrdfProblem::AmbiguousTip { base: links[base].name.to_owned(), leaves };
                        self.problem(tag_span(links[base].node), problem);
                        return None;
                    }
                }
            }
        };
        if !tree.below(tip, base) {
            let problem = UrdfProblem::NotBelow { base: links[base].name.to_owned(), tip: links[tip].name.to_owned() };
            self.problem(tag_span(links[tip].node), problem);
            return None;
        }
        Some((base, tip))
    }
}

/// The first child element of `node` with tag `tag`.
fn child<'a>(node: Node<'a, 'a>, tag: &str) -> Option<Node<'a, 'a>> {
    node.children().find(|n| n.has_tag_name(tag))
}
