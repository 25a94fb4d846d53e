//! The MJCF front-end: a robot as MuJoCo users have it, read into the same [`Chain`] a URDF
//! becomes, through the same tree ([`super::tree`]): each body a link, each `<joint>` a row, a
//! body without joints welded to its parent.
//!
//! What is read: `<compiler>` (`angle`, MJCF's default degrees; `eulerseq`; `inertiafromgeom`;
//! `coordinate="local"`; `autolimits`), `<option gravity>` (default `0 0 −9.81`), `<default>`
//! classes, nested, with `class` and `childclass`, for `joint`, `geom` and `site`, `<include>` of
//! files beside the model, and `<worldbody>`'s nested `<body>`s: placed by `pos` and one of
//! `quat`, `axisangle`, `euler`, `xyaxes`, `zaxis`; `hinge` and `slide` joints with `axis`, `pos`
//! (the axis through that point of the body), `ref`, `range` and `limited`, `armature`, `damping`
//! (viscous friction) and `frictionloss` (Coulomb); an `<inertial>`, or, as `inertiafromgeom`
//! says, the body's primitive geoms (`sphere`, `capsule`, `cylinder`, `box`, `ellipsoid`, placed
//! by `fromto` or `pos` and an orientation, of `mass` or `density`) as MuJoCo's compiler computes
//! them. A joint variable is MuJoCo's `qpos`: the body is as written at `q = ref`.
//!
//! A joint at a point of its body (`pos`) becomes a row whose frame is at that point, the body's
//! frame a fixed row after it; each further joint of a body is a row of its own, with a massless
//! link between (named `body/joint`). Sites may be tips. Branches off the chain are lumped as a
//! URDF's are. What does not enter the dynamics (`<actuator>`, `<tendon>`, `<sensor>`,
//! `<equality>`, `<contact>`) is listed in the [`Reading`]; what would change the dynamics and
//! eomgen does not model (a spring, a ball or free joint on the chain, a mesh body without an
//! `<inertial>`, compiler options that rescale inertia) is an error naming the element.

use std::collections::{BTreeMap, BTreeSet};
use std::f64::consts::PI;
use std::fs;
use std::io;
use std::ops::Range;
use std::path::Path;

use eomgen_runtime::chain::{Api, Chain, Convention, Friction, JointKind, Origin, Placement, Row};
use eomgen_runtime::geometry::MassProperties;
use roxmltree::{Document, Node};

use super::Findings;
use super::format::{Angles, InertiaCheck};
use super::tree::{self, Tree, TreeProblem};
use super::urdf::{ReadOptions, Reading, module_name};
use super::validate::{
    MAX_ROWS, Measure, Verdict, coefficient_problem, inertia_problem, label_problem, range, range_slip, snap,
    unit_axis, verdict, whole_chain_problem,
};
use super::xml::{self, NotXml, attribute_of, number_problem, tag_span, value_span, words};
use crate::error::{ChainProblem, MjcfProblem, ProblemKind, ValueProblem, io_reason};
use crate::model::frames::Rigid;
use crate::suggest::closest;

/// MuJoCo's default gravity, m/s².
const MJCF_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// MuJoCo's default geom density, kg/m³ (water's).
const DENSITY: f64 = 1000.0;

/// How many files one model may include, nested includes counted: a file that includes itself
/// stops here.
const MAX_INCLUDES: usize = 64;

/// The attributes that orient an element, in MJCF's order; an element takes one.
const ORIENTATIONS: [&str; 5] = ["quat", "axisangle", "euler", "xyaxes", "zaxis"];

/// Top-level sections that hold nothing of the rigid-body dynamics.
const IGNORED_SECTIONS: [&str; 5] = ["actuator", "tendon", "sensor", "equality", "contact"];

/// Compiler attributes that change the bodies' inertia as MuJoCo compiles them.
const INERTIA_OPTIONS: [&str; 5] = ["boundmass", "boundinertia", "balanceinertia", "settotalmass", "fusestatic"];

/// Reads the MJCF `source` of `file`; every problem goes to `found`. `None` when one was found.
pub(super) fn read(source: &str, file: &Path, options: &ReadOptions, found: &Findings) -> Option<(Chain, Reading)> {
    let main = match Document::parse(source) {
        Ok(document) => document,
        Err(error) => {
            let (span, fault) = xml::not_xml(source, &error, None);
            let problem = match fault {
                NotXml::Truncated => MjcfProblem::Truncated,
                NotXml::Namespace | NotXml::Message(_) => MjcfProblem::NotXml(message(fault, &error)),
            };
            found.add(Some(span), None, "", ProblemKind::Mjcf(problem));
            return None;
        }
    };
    let root = main.root_element();
    if root.tag_name().name() != "mujoco" {
        let problem = MjcfProblem::NotMujoco { found: root.tag_name().name().to_owned() };
        found.add(Some(tag_span(root)), None, "", ProblemKind::Mjcf(problem));
        return None;
    }
    let folder = file.parent().unwrap_or_else(|| Path::new(""));
    let included = included(&main, folder, found)?;
    let documents: Vec<Document> = included.iter().filter_map(|file| Document::parse(&file.text).ok()).collect();
    let model =
        Model { main: &main, included: &included, documents: &documents, found, inertia_warn: options.inertia_warn };
    model.read(options)
}

/// The parser's message without its position, which the rendering shows.
fn message(fault: NotXml, error: &roxmltree::Error) -> String {
    match fault {
        NotXml::Message(message) => message,
        NotXml::Namespace | NotXml::Truncated => error.to_string(),
    }
}

/// A file an `<include>` brings in.
struct Included {
    text: String,
    /// The document of the `<include>` (0 the model, `k + 1` the `k`-th included file), and the
    /// byte where its element starts there.
    at: (usize, usize),
    /// Where the model names it: the `file` of the outermost `<include>` that leads to it.
    anchor: Range<usize>,
}

/// Every file the model includes, nested ones too, each checked to be MJCF; `None` when one cannot
/// be read (recorded at its `<include>`).
fn included(main: &Document, folder: &Path, found: &Findings) -> Option<Vec<Included>> {
    let mut files: Vec<Included> = Vec::new();
    // The `<include>`s of document 0 first, then those of each file as it is read.
    let mut pending: Vec<(usize, usize, String, Range<usize>)> =
        includes(main).into_iter().map(|(start, name, span)| (0, start, name, span.clone())).collect();
    let mut fine = true;
    while let Some((document, start, name, anchor)) = pending.pop() {
        let problem = |reason: String| {
            found.add(
                Some(anchor.clone()),
                None,
                "",
                ProblemKind::Mjcf(MjcfProblem::Include { file: name.clone(), reason }),
            );
        };
        if files.len() == MAX_INCLUDES {
            problem(format!("the model includes more than {MAX_INCLUDES} files (does a file include itself?)"));
            return None;
        }
        // A file, not a folder or a device (`/dev/zero` would never end).
        let path = folder.join(&name);
        let text = match fs::metadata(&path).and_then(|metadata| {
            if metadata.is_file() { fs::read_to_string(&path) } else { Err(io::Error::other("it is not a file")) }
        }) {
            Ok(text) => text,
            Err(error) => {
                problem(io_reason(&error));
                fine = false;
                continue;
            }
        };
        match Document::parse(&text) {
            Ok(parsed) if parsed.root_element().has_tag_name("mujoco") => {
                let index = files.len() + 1;
                pending.extend(includes(&parsed).into_iter().map(|(at, inner, _)| (index, at, inner, anchor.clone())));
            }
            Ok(parsed) => {
                problem(format!("its top element is `<{}>`, not `<mujoco>`", parsed.root_element().tag_name().name()));
                fine = false;
                continue;
            }
            Err(error) => {
                problem(format!("it is not well-formed XML: {error}"));
                fine = false;
                continue;
            }
        }
        files.push(Included { text, at: (document, start), anchor });
    }
    fine.then_some(files)
}

/// The `<include>`s of `document`: where each starts, the file it names, and that name's span
/// (its tag's when it has no `file`).
fn includes(document: &Document) -> Vec<(usize, String, Range<usize>)> {
    document
        .descendants()
        .filter(|node| node.has_tag_name("include"))
        .map(|node| {
            (node.range().start, node.attribute("file").unwrap_or_default().to_owned(), value_span(node, "file"))
        })
        .collect()
}

/// `<compiler>`'s settings that the reading needs.
#[derive(Clone, Copy)]
struct Compiler {
    angles: Angles,
    /// Three of `xyzXYZ`: lower case about the axes as they turn, upper case about fixed ones.
    euler: [u8; 3],
    inertia_from_geoms: FromGeoms,
    autolimits: bool,
}

/// `inertiafromgeom`.
#[derive(Clone, Copy, PartialEq)]
enum FromGeoms {
    Always,
    Never,
    /// Where a body has no `<inertial>`.
    Auto,
}

/// One link of the tree: a body, or a massless link between two joints of one body, or a site.
struct Link<'a> {
    name: String,
    /// Whether the file gives the name (a body's, a site's, the world's), or the reader made it (an
    /// unnamed body's `body3`, a link between joints' `body/joint`).
    given: bool,
    node: Node<'a, 'a>,
    body: Option<MassProperties>,
}

/// One joint of the tree: a `<joint>`, or the weld of a body without joints to its parent, or
/// the fixed step from a joint's point to its body's frame, or a site's.
struct Joint<'a> {
    name: Option<String>,
    node: Node<'a, 'a>,
    parent: usize,
    child: usize,
    /// `None` for a weld.
    kind: Option<JointKind>,
    /// What the joint is, when eomgen does not model it on a chain (`"a `ball` joint"`).
    unsupported: Option<String>,
    placement: Rigid,
    axis: [f64; 3],
    limits: Option<[f64; 2]>,
    friction: Friction,
    armature: f64,
}

/// The model and what its reading shares.
struct Model<'a> {
    main: &'a Document<'a>,
    included: &'a [Included],
    documents: &'a [Document<'a>],
    found: &'a Findings,
    inertia_warn: bool,
}

/// Where a geom's or a site's defaults are: its tag, its class, and the classes.
type Defaults<'a, 'm> = (&'m str, &'m str, &'m BTreeMap<String, Class<'a>>);

/// A `<default>` class: its element and the class it is nested in.
struct Class<'a> {
    node: Node<'a, 'a>,
    parent: Option<String>,
}

/// What the walk of the bodies carries from a body to the bodies and elements in it.
struct Walk<'a, 'm> {
    compiler: Compiler,
    classes: &'m BTreeMap<String, Class<'a>>,
    links: Vec<Link<'a>>,
    joints: Vec<Joint<'a>>,
    /// Sites by name: the link of their body and their frame in it.
    sites: BTreeMap<String, (usize, Rigid, Node<'a, 'a>)>,
    /// The bodies walked so far, the world not counted.
    bodies: usize,
}

impl<'a> Model<'a> {
    /// The elements in `node`, an `<include>` replaced by the elements of the file it names.
    fn children(&self, node: Node<'a, 'a>) -> Vec<Node<'a, 'a>> {
        let document = self.document_of(node);
        let mut children = Vec::new();
        for child in node.children().filter(Node::is_element) {
            if child.has_tag_name("include") {
                let at = (document, child.range().start);
                if let Some(index) = self.included.iter().position(|file| file.at == at) {
                    let root = self.documents[index].root_element();
                    children.extend(self.children(root));
                }
            } else {
                children.push(child);
            }
        }
        children
    }

    /// The document `node` is in: 0 the model, `k + 1` the `k`-th included file.
    fn document_of(&self, node: Node) -> usize {
        let document = node.document();
        self.documents.iter().position(|d| std::ptr::eq(d, document)).map_or(0, |k| k + 1)
    }

    /// Where `node`'s `attribute` (its tag for `None`) is, in the model's text: an included file's
    /// elements are shown at the `<include>` that brings them in.
    fn span(&self, node: Node, attribute: Option<&str>) -> Range<usize> {
        match self.document_of(node) {
            0 => attribute.map_or_else(|| tag_span(node), |attribute| value_span(node, attribute)),
            k => self.included[k - 1].anchor.clone(),
        }
    }

    fn problem(&self, span: Range<usize>, problem: MjcfProblem) {
        self.found.add(Some(span), None, "", ProblemKind::Mjcf(problem));
    }

    fn reject(&self, node: Node, attribute: &str, element: &str, problem: ValueProblem) {
        let element = attribute_of(attribute, element);
        self.problem(self.span(node, Some(attribute)), MjcfProblem::Value { element, problem });
    }

    fn warn(&self, node: Node, attribute: &str, element: &str, problem: ValueProblem) {
        let problem = MjcfProblem::Value { element: attribute_of(attribute, element), problem };
        self.found.warn(Some(self.span(node, Some(attribute))), None, "", ProblemKind::Mjcf(problem));
    }

    /// Between `fewest` and `most` numbers in `value` (the attribute `attribute` of `node`),
    /// each finite and within `measure`'s bound.
    fn numbers(
        &self,
        node: Node,
        element: &str,
        attribute: &str,
        measure: Measure,
        (fewest, most): (usize, usize),
    ) -> Option<Vec<f64>> {
        let attr = node.attribute_node(attribute)?;
        let source = node.document().input_text();
        let parsed: Option<Vec<(f64, Range<usize>)>> = words(attr.value(), source, attr.range_value())
            .into_iter()
            .map(|(span, word)| Some((word.parse().ok()?, span)))
            .collect();
        let described = attribute_of(attribute, element);
        let Some(numbers) = parsed.filter(|numbers| (fewest..=most).contains(&numbers.len())) else {
            let problem = MjcfProblem::NotNumbers {
                element: described,
                expected: (fewest, most),
                found: attr.value().to_owned(),
            };
            self.problem(self.span(node, Some(attribute)), problem);
            return None;
        };
        if let Some(problem) = numbers.iter().find_map(|&(value, _)| number_problem(value, measure)) {
            self.problem(self.span(node, Some(attribute)), MjcfProblem::Value { element: described, problem });
            return None;
        }
        Some(numbers.into_iter().map(|(value, _)| value).collect())
    }

    /// Exactly `N` numbers, as [`Model::numbers`].
    fn array<const N: usize>(&self, node: Node, element: &str, attribute: &str, measure: Measure) -> Option<[f64; N]> {
        let numbers = self.numbers(node, element, attribute, measure, (N, N))?;
        Some(std::array::from_fn(|i| numbers[i]))
    }

    /// A keyword attribute's value among `known`, or `default` when absent.
    fn keyword(
        &self,
        value: Option<(&'a str, Node<'a, 'a>)>,
        element: &str,
        attribute: &str,
        known: &'static [&'static str],
        default: &'static str,
    ) -> Option<&'a str> {
        let Some((word, node)) = value else { return Some(default) };
        if known.contains(&word) {
            return Some(word);
        }
        let problem = MjcfProblem::Keyword { element: attribute_of(attribute, element), found: word.to_owned(), known };
        self.problem(self.span(node, Some(attribute)), problem);
        None
    }

    /// The model's chain, as `options` choose it.
    fn read(&self, options: &ReadOptions) -> Option<(Chain, Reading)> {
        let root = self.main.root_element();
        let top = self.children(root);
        let compiler = self.compiler(&top);
        let gravity = self.gravity(&top)?;
        let classes = self.classes(&top);
        let mut walk = Walk {
            compiler,
            classes: &classes,
            links: Vec::new(),
            joints: Vec::new(),
            sites: BTreeMap::new(),
            bodies: 0,
        };
        // The world is the root, whichever `<worldbody>` (there may be several, merged) is first.
        let world = top.iter().copied().find(|node| node.has_tag_name("worldbody")).unwrap_or(root);
        walk.links.push(Link { name: "world".to_owned(), given: true, node: world, body: None });
        for worldbody in top.iter().filter(|node| node.has_tag_name("worldbody")) {
            let class =
                self.class_of_attribute(*worldbody, "childclass", &classes).unwrap_or_else(|| "main".to_owned());
            self.bodies(*worldbody, 0, &class, &mut walk);
        }
        if !self.found.is_empty() {
            return None;
        }
        let Walk { mut links, mut joints, sites, .. } = walk;
        // A name the reader made gives way to the file's, so that the tree's names are its links.
        let mut taken: BTreeSet<String> =
            links.iter().filter(|link| link.given).map(|link| link.name.clone()).collect();
        for link in links.iter_mut().filter(|link| !link.given) {
            while taken.contains(&link.name) {
                link.name.push('\'');
            }
            taken.insert(link.name.clone());
        }
        // A site asked for as the tip is a link of its own, on a weld to its body's.
        if let Some(tip) = &options.tip
            && !links.iter().any(|link| &link.name == tip)
            && let Some(&(on, placement, node)) = sites.get(tip)
        {
            links.push(Link { name: tip.clone(), given: true, node, body: None });
            joints.push(weld(node, on, links.len() - 1, placement));
        }
        self.chain(&top, links, joints, gravity, options)
    }

    /// The `<compiler>`s' settings, every one of them checked (one that is wrong is recorded, and
    /// the model read on with MuJoCo's default for it, so that its other problems are found too).
    fn compiler(&self, top: &[Node<'a, 'a>]) -> Compiler {
        let mut compiler =
            Compiler { angles: Angles::Degrees, euler: *b"xyz", inertia_from_geoms: FromGeoms::Auto, autolimits: true };
        for node in top.iter().filter(|node| node.has_tag_name("compiler")) {
            let element = "`<compiler>`";
            let attribute = |name: &str| node.attribute(name).map(|value| (value, *node));
            match self.keyword(attribute("angle"), element, "angle", &["degree", "radian"], "") {
                Some("degree") => compiler.angles = Angles::Degrees,
                Some("radian") => compiler.angles = Angles::Radians,
                // Not given, or not a keyword (recorded): MuJoCo's default stands.
                _ => {}
            }
            match self.keyword(attribute("inertiafromgeom"), element, "inertiafromgeom", &["true", "false", "auto"], "")
            {
                Some("true") => compiler.inertia_from_geoms = FromGeoms::Always,
                Some("false") => compiler.inertia_from_geoms = FromGeoms::Never,
                Some("auto") => compiler.inertia_from_geoms = FromGeoms::Auto,
                // Not given, or not a keyword (recorded): MuJoCo's default stands.
                _ => {}
            }
            match self.keyword(attribute("autolimits"), element, "autolimits", &["true", "false"], "") {
                Some("true") => compiler.autolimits = true,
                Some("false") => compiler.autolimits = false,
                // Not given, or not a keyword (recorded): MuJoCo's default stands.
                _ => {}
            }
            self.keyword(attribute("coordinate"), element, "coordinate", &["local"], "local");
            if let Some(sequence) = node.attribute("eulerseq") {
                let bytes = sequence.as_bytes();
                match bytes {
                    [a, b, c] if bytes.iter().all(|byte| b"xyzXYZ".contains(byte)) => compiler.euler = [*a, *b, *c],
                    _ => {
                        let problem = MjcfProblem::Keyword {
                            element: attribute_of("eulerseq", element),
                            found: sequence.to_owned(),
                            known: &[
                                "three of x, y, z (about the turning axes) or X, Y, Z (about fixed ones), such as `xyz` or `ZYX`",
                            ],
                        };
                        self.problem(self.span(*node, Some("eulerseq")), problem);
                    }
                }
            }
            for option in INERTIA_OPTIONS {
                if node.attribute(option).is_some() {
                    let problem = MjcfProblem::Unsupported {
                        element: attribute_of(option, element),
                        what: "an option that changes the bodies' inertia as MuJoCo compiles them".to_owned(),
                        help: "give the bodies' inertia as they are (an `<inertial>` per body), and remove the option",
                    };
                    self.problem(self.span(*node, Some(option)), problem);
                }
            }
        }
        compiler
    }

    /// `<option gravity>`, MuJoCo's default when none says.
    fn gravity(&self, top: &[Node<'a, 'a>]) -> Option<[f64; 3]> {
        let mut gravity = MJCF_GRAVITY;
        for node in top.iter().filter(|node| node.has_tag_name("option")) {
            if node.attribute("gravity").is_some() {
                gravity = self.array::<3>(*node, "`<option>`", "gravity", Measure::Acceleration)?;
            }
        }
        Some(gravity)
    }

    /// Every `<default>` class by name, the top one `main` (or its own `class`).
    fn classes(&self, top: &[Node<'a, 'a>]) -> BTreeMap<String, Class<'a>> {
        let mut classes = BTreeMap::new();
        let mut stack: Vec<(Node<'a, 'a>, Option<String>)> =
            top.iter().filter(|node| node.has_tag_name("default")).rev().map(|node| (*node, None)).collect();
        while let Some((node, parent)) = stack.pop() {
            let name = node
                .attribute("class")
                .map_or_else(|| if parent.is_none() { "main".to_owned() } else { String::new() }, str::to_owned);
            if name.is_empty() {
                self.problem(
                    self.span(node, None),
                    MjcfProblem::MissingAttribute { element: "a nested `<default>`".to_owned(), attribute: "class" },
                );
                continue;
            }
            if classes.contains_key(&name) {
                self.problem(
                    self.span(node, Some("class")),
                    MjcfProblem::DuplicateName { what: "default class", name },
                );
                continue;
            }
            let nested: Vec<Node<'a, 'a>> =
                self.children(node).into_iter().filter(|child| child.has_tag_name("default")).collect();
            stack.extend(nested.into_iter().rev().map(|child| (child, Some(name.clone()))));
            classes.entry(name).or_insert(Class { node, parent });
        }
        classes
    }

    /// The class of an element: its own `class`, checked, else `inherited` (the `childclass` of
    /// the body it is in or above it).
    fn class_of(&self, node: Node, inherited: Option<&str>, classes: &BTreeMap<String, Class>) -> Option<String> {
        match node.attribute("class") {
            Some(_) => self.class_of_attribute(node, "class", classes),
            None => inherited.map(str::to_owned),
        }
    }

    /// The value of `attribute` of `node` (a `tag` element of class `class`): its own, else its
    /// class's, else the class that class is nested in, up to `main`; with the element that says it.
    fn attribute(
        &self,
        node: Node<'a, 'a>,
        tag: &str,
        attribute: &str,
        class: &str,
        classes: &BTreeMap<String, Class<'a>>,
    ) -> Option<(&'a str, Node<'a, 'a>)> {
        if let Some(value) = node.attribute(attribute) {
            return Some((value, node));
        }
        let mut at = classes.get(class);
        while let Some(Class { node: default, parent }) = at {
            let holder = self.children(*default).into_iter().find(|child| child.has_tag_name(tag));
            if let Some((value, holder)) = holder.and_then(|holder| Some((holder.attribute(attribute)?, holder))) {
                return Some((value, holder));
            }
            at = parent.as_ref().and_then(|parent| classes.get(parent));
        }
        None
    }

    /// The bodies in `node`, hung below link `parent`, their elements of class `class` unless they
    /// say otherwise. Depth first in file order, as MuJoCo numbers bodies; a stack, not recursion.
    fn bodies(&self, node: Node<'a, 'a>, parent: usize, class: &str, walk: &mut Walk<'a, '_>) {
        let mut stack: Vec<(Node<'a, 'a>, usize, String)> = Vec::new();
        let push = |stack: &mut Vec<_>, elements: &[Node<'a, 'a>], parent: usize, class: &str| {
            let bodies = elements.iter().filter(|child| child.has_tag_name("body"));
            stack.extend(bodies.rev().map(|&body| (body, parent, class.to_owned())));
        };
        let elements = self.children(node);
        self.sites(&elements, parent, class, walk);
        self.unsupported_elements(node, &elements);
        push(&mut stack, &elements, parent, class);
        while let Some((body, parent, class)) = stack.pop() {
            let class = match body.attribute("childclass") {
                Some(_) => {
                    let checked = self.class_of_attribute(body, "childclass", walk.classes);
                    checked.unwrap_or(class)
                }
                None => class,
            };
            let elements = self.children(body);
            let link = self.body(body, &elements, parent, &class, walk);
            push(&mut stack, &elements, link, &class);
        }
    }

    /// The class an element's `attribute` (`class`, or a body's `childclass`) names, if the file
    /// has it (recorded if not).
    fn class_of_attribute(&self, node: Node, attribute: &str, classes: &BTreeMap<String, Class>) -> Option<String> {
        let class = node.attribute(attribute)?;
        if classes.contains_key(class) {
            return Some(class.to_owned());
        }
        let names: Vec<&str> = classes.keys().map(String::as_str).collect();
        let element = if node.has_tag_name("body") || node.has_tag_name("worldbody") {
            body_named(node)
        } else {
            element_named(node)
        };
        let problem = MjcfProblem::UnknownClass {
            element,
            class: class.to_owned(),
            suggestion: closest(class, &names).map(str::to_owned),
        };
        self.problem(self.span(node, Some(attribute)), problem);
        None
    }

    /// Elements MuJoCo has in a body that eomgen does not read and that would change the bodies.
    fn unsupported_elements(&self, node: Node<'a, 'a>, elements: &[Node<'a, 'a>]) {
        for &child in elements {
            let tag = child.tag_name().name();
            if matches!(tag, "frame" | "composite" | "flexcomp" | "replicate" | "attach") {
                let problem = MjcfProblem::Unsupported {
                    element: format!("`<{tag}>` in {}", body_named(node)),
                    what: format!("a `<{tag}>`"),
                    help: "compile the model with MuJoCo and save it (`mj_saveLastXML`), which writes plain bodies",
                };
                self.problem(self.span(child, None), problem);
            }
        }
    }

    /// One body below link `parent`, with the elements in it: its link (the last of its links,
    /// whose frame is the body's), its joints, its mass and its sites.
    fn body(
        &self,
        node: Node<'a, 'a>,
        elements: &[Node<'a, 'a>],
        parent: usize,
        class: &str,
        walk: &mut Walk<'a, '_>,
    ) -> usize {
        // MuJoCo's number of the body: the world is 0, the others in file order, depth first.
        walk.bodies += 1;
        let name = node.attribute("name").map_or_else(|| format!("body{}", walk.bodies), str::to_owned);
        if node.attribute("name").is_some_and(|name| walk.links.iter().any(|link| link.given && link.name == name)) {
            self.problem(
                self.span(node, Some("name")),
                MjcfProblem::DuplicateName { what: "body", name: name.clone() },
            );
        }
        if let Some(reason) = node.attribute("name").and_then(label_problem) {
            self.reject(node, "name", "a body", ValueProblem::BadLabel { reason });
        }
        let element = body_named(node);
        let placement = self.frame(node, &element, walk.compiler, None).unwrap_or(Rigid::IDENTITY);
        let mut previous = parent;
        // The transform from the last link made to where the next joint's frame is placed.
        let mut step = placement;
        let joint_nodes: Vec<Node<'a, 'a>> = elements
            .iter()
            .copied()
            .filter(|child| child.has_tag_name("joint") || child.has_tag_name("freejoint"))
            .collect();
        for (k, joint_node) in joint_nodes.iter().enumerate() {
            let joint_class = self.class_of(*joint_node, Some(class), walk.classes).unwrap_or_else(|| class.to_owned());
            let (mut joint, point) = self.joint(*joint_node, &joint_class, walk);
            joint.placement = step.then(&joint.placement);
            let last = k + 1 == joint_nodes.len();
            let at_body = point == [0.0; 3];
            let (link_name, given) = if last && at_body {
                (name.clone(), node.attribute("name").is_some())
            } else {
                let joint_name = joint.name.clone().unwrap_or_else(|| format!("joint{}", walk.joints.len()));
                (format!("{name}/{joint_name}"), false)
            };
            walk.links.push(Link { name: link_name, given, node: *joint_node, body: None });
            joint.parent = previous;
            joint.child = walk.links.len() - 1;
            previous = joint.child;
            walk.joints.push(joint);
            step = Rigid { translation: point.map(|x| -x), ..Rigid::IDENTITY };
        }
        if joint_nodes.is_empty() || step.translation != [0.0; 3] {
            walk.links.push(Link { name: name.clone(), given: node.attribute("name").is_some(), node, body: None });
            walk.joints.push(weld(node, previous, walk.links.len() - 1, step));
        }
        let link = walk.links.len() - 1;
        walk.links[link].node = node;
        walk.links[link].body = self.mass(elements, &element, class, walk);
        self.sites(elements, link, class, walk);
        self.unsupported_elements(node, elements);
        link
    }

    /// The sites among a body's `elements`, on link `link`, whose frame is the body's.
    fn sites(&self, elements: &[Node<'a, 'a>], link: usize, class: &str, walk: &mut Walk<'a, '_>) {
        for &site in elements.iter().filter(|child| child.has_tag_name("site")) {
            let class = self.class_of(site, Some(class), walk.classes).unwrap_or_else(|| class.to_owned());
            let Some(name) = site.attribute("name") else { continue };
            let element = format!("site `{name}`");
            let Some(placement) = self.frame(site, &element, walk.compiler, Some(("site", &class, walk.classes)))
            else {
                continue;
            };
            if walk.sites.insert(name.to_owned(), (link, placement, site)).is_some() {
                self.problem(
                    self.span(site, Some("name")),
                    MjcfProblem::DuplicateName { what: "site", name: name.to_owned() },
                );
            }
        }
    }

    /// A `<joint>` (or `<freejoint>`) of class `class`: its frame (at its `pos`, turned or moved
    /// back by its `ref`) in the body's, its axis, limits, friction and armature; and its `pos`.
    fn joint(&self, node: Node<'a, 'a>, class: &str, walk: &Walk<'a, '_>) -> (Joint<'a>, [f64; 3]) {
        let name = node.attribute("name").map(str::to_owned);
        let element = name.as_ref().map_or_else(|| "a joint".to_owned(), |name| format!("joint `{name}`"));
        let mut joint = Joint {
            name: name.clone(),
            node,
            parent: 0,
            child: 0,
            kind: None,
            unsupported: None,
            placement: Rigid::IDENTITY,
            axis: [0.0, 0.0, 1.0],
            limits: None,
            friction: Friction::default(),
            armature: 0.0,
        };
        if let Some(reason) = name.as_deref().and_then(label_problem) {
            self.reject(node, "name", "a joint", ValueProblem::BadLabel { reason });
        }
        if node.has_tag_name("freejoint") {
            joint.unsupported = Some("a free joint".to_owned());
            return (joint, [0.0; 3]);
        }
        let get = |attribute: &str| self.attribute(node, "joint", attribute, class, walk.classes);
        let kinds: &'static [&'static str] = &["hinge", "slide", "ball", "free"];
        let kind = match self.keyword(get("type"), &element, "type", kinds, "hinge") {
            Some("hinge") => JointKind::Revolute,
            Some("slide") => JointKind::Prismatic,
            Some(other) => {
                joint.unsupported = Some(format!("a `{other}` joint"));
                return (joint, [0.0; 3]);
            }
            None => return (joint, [0.0; 3]),
        };
        let angles = walk.compiler.angles;
        let read = |attribute: &str, measure: Measure, count: usize| -> Option<Vec<f64>> {
            let (_, holder) = get(attribute)?;
            self.numbers(holder, &element, attribute, measure, (count, count))
        };
        let point = read("pos", Measure::Length, 3).map_or([0.0; 3], |p| [p[0], p[1], p[2]]);
        let axis = match read("axis", Measure::Coefficient, 3) {
            Some(axis) => unit_axis([axis[0], axis[1], axis[2]]).unwrap_or_else(|| {
                if let Some((_, holder)) = get("axis") {
                    self.reject(holder, "axis", &element, ValueProblem::ZeroAxis);
                }
                [0.0, 0.0, 1.0]
            }),
            None => [0.0, 0.0, 1.0],
        };
        let measure = match kind {
            JointKind::Revolute => Measure::Angle(angles),
            _ => Measure::Length,
        };
        let reference = read("ref", measure, 1).map_or(0.0, |r| measure.to_si(r[0]));
        let placement_turn = match kind {
            JointKind::Revolute => Rigid { rotation: axis_angle(axis, -reference), translation: point },
            _ => Rigid { translation: std::array::from_fn(|i| point[i] - axis[i] * reference), ..Rigid::IDENTITY },
        };
        if let Some(stiffness) = read("stiffness", Measure::Coefficient, 1)
            && stiffness[0] != 0.0
            && let Some((_, holder)) = get("stiffness")
        {
            let problem = MjcfProblem::Unsupported {
                element: attribute_of("stiffness", &element),
                what: "a spring".to_owned(),
                help: "eomgen's τ has no joint springs: remove `stiffness`, and add the spring's torque \
                       `−stiffness (q − springref)` to what the generated functions give",
            };
            self.problem(self.span(holder, Some("stiffness")), problem);
        }
        // `limited="auto"` (the default) limits a joint that gives a `range`, under `autolimits`.
        let limited = match self.keyword(get("limited"), &element, "limited", &["true", "false", "auto"], "auto") {
            Some("true") => true,
            Some("auto") => walk.compiler.autolimits,
            _ => false,
        };
        let limits = match get("range") {
            Some((_, holder)) if limited => self.limits(holder, &element, measure),
            _ => None,
        };
        let coefficient = |attribute: &str| -> f64 {
            let Some(value) = read(attribute, Measure::Coefficient, 1) else { return 0.0 };
            if let Some(problem) = coefficient_problem(value[0])
                && let Some((_, holder)) = get(attribute)
            {
                self.reject(holder, attribute, &element, problem);
            }
            value[0]
        };
        joint.friction = Friction { viscous: coefficient("damping"), coulomb: coefficient("frictionloss") };
        joint.armature = coefficient("armature");
        joint.kind = Some(kind);
        joint.placement = placement_turn;
        joint.axis = axis;
        joint.limits = limits;
        (joint, point)
    }

    /// A joint's `range`, in SI units, by the rule of every reader ([`range`]); an angle range that
    /// reads as the other unit is warned about.
    fn limits(&self, holder: Node, element: &str, measure: Measure) -> Option<[f64; 2]> {
        let [lower, upper] = self.array::<2>(holder, element, "range", measure)?;
        if let Measure::Angle(angles) = measure
            && let Some((_, problem)) = range_slip([lower, upper], angles)
        {
            self.warn(holder, "range", element, problem);
        }
        match range(measure.to_si(lower), measure.to_si(upper)) {
            Ok(limits) => limits,
            Err(problem) => {
                self.reject(holder, "range", element, problem);
                None
            }
        }
    }

    /// The frame an element's `pos` and orientation (one of `quat`, `axisangle`, `euler`,
    /// `xyaxes`, `zaxis`) put it at, in its parent's.
    fn frame(
        &self,
        node: Node<'a, 'a>,
        element: &str,
        compiler: Compiler,
        defaults: Option<Defaults<'a, '_>>,
    ) -> Option<Rigid> {
        // An attribute of the element's own, else (for a geom or a site) of its class.
        let holder = |attribute: &str| -> Option<Node<'a, 'a>> {
            if node.attribute(attribute).is_some() {
                return Some(node);
            }
            let (tag, class, classes) = defaults?;
            self.attribute(node, tag, attribute, class, classes).map(|(_, holder)| holder)
        };
        let translation = match holder("pos") {
            Some(at) => self.array::<3>(at, element, "pos", Measure::Length)?,
            None => [0.0; 3],
        };
        // An orientation the element gives replaces its class's, whichever attribute each uses.
        let own: Vec<(&'static str, Node<'a, 'a>)> =
            ORIENTATIONS.into_iter().filter(|a| node.attribute(*a).is_some()).map(|a| (a, node)).collect();
        let given =
            if own.is_empty() { ORIENTATIONS.into_iter().filter_map(|a| Some((a, holder(a)?))).collect() } else { own };
        let rotation = self.orientation(&given, element, compiler)?;
        Some(Rigid { rotation, translation })
    }

    /// An element's orientation: the one of [`ORIENTATIONS`] it gives (`given`, each with the
    /// element that says it), the identity for none.
    fn orientation(&self, given: &[(&'static str, Node)], element: &str, compiler: Compiler) -> Option<[[f64; 3]; 3]> {
        let angle = Measure::Angle(compiler.angles);
        let Some(&(_, node)) = given.first() else { return Some(Rigid::IDENTITY.rotation) };
        let names: Vec<&'static str> = given.iter().map(|&(name, _)| name).collect();
        match names[..] {
            ["quat"] => {
                let [w, x, y, z] = self.array::<4>(node, element, "quat", Measure::Coefficient)?;
                let norm = (w * w + x * x + y * y + z * z).sqrt();
                if norm == 0.0 {
                    self.reject(node, "quat", element, ValueProblem::ZeroAxis);
                    return None;
                }
                Some(quaternion([w / norm, x / norm, y / norm, z / norm]))
            }
            ["axisangle"] => {
                let [x, y, z, a] = self.array::<4>(node, element, "axisangle", Measure::Coefficient)?;
                let Some(axis) = unit_axis([x, y, z]) else {
                    self.reject(node, "axisangle", element, ValueProblem::ZeroAxis);
                    return None;
                };
                Some(axis_angle(axis, angle.to_si(a)))
            }
            ["euler"] => {
                let angles = self.array::<3>(node, element, "euler", angle)?;
                let mut rotation = Rigid::IDENTITY.rotation;
                for (&letter, value) in compiler.euler.iter().zip(angles) {
                    let axis = match letter.to_ascii_lowercase() {
                        b'x' => [1.0, 0.0, 0.0],
                        b'y' => [0.0, 1.0, 0.0],
                        _ => [0.0, 0.0, 1.0],
                    };
                    let turn = axis_angle(axis, angle.to_si(value));
                    rotation =
                        if letter.is_ascii_lowercase() { product(&rotation, &turn) } else { product(&turn, &rotation) };
                }
                Some(rotation)
            }
            ["xyaxes"] => {
                let [x0, x1, x2, y0, y1, y2] = self.array::<6>(node, element, "xyaxes", Measure::Coefficient)?;
                let x = unit_axis([x0, x1, x2]);
                let y = x.and_then(|x| {
                    let along = x[0] * y0 + x[1] * y1 + x[2] * y2;
                    unit_axis([y0 - along * x[0], y1 - along * x[1], y2 - along * x[2]])
                });
                let (Some(x), Some(y)) = (x, y) else {
                    self.reject(node, "xyaxes", element, ValueProblem::ZeroAxis);
                    return None;
                };
                let z = cross(x, y);
                Some(std::array::from_fn(|i| [x[i], y[i], z[i]]))
            }
            ["zaxis"] => {
                let [x, y, z] = self.array::<3>(node, element, "zaxis", Measure::Coefficient)?;
                let Some(axis) = unit_axis([x, y, z]) else {
                    self.reject(node, "zaxis", element, ValueProblem::ZeroAxis);
                    return None;
                };
                Some(z_onto(axis))
            }
            _ => {
                let (second, at) = given[1];
                let problem = MjcfProblem::TwoOrientations { element: element.to_owned(), given: names.clone() };
                self.problem(self.span(at, Some(second)), problem);
                None
            }
        }
    }

    /// A body's mass properties in its frame, from the `elements` in it: its `<inertial>`, or its
    /// geoms', as `inertiafromgeom` says; `None` for a massless body.
    fn mass(
        &self,
        elements: &[Node<'a, 'a>],
        element: &str,
        class: &str,
        walk: &Walk<'a, '_>,
    ) -> Option<MassProperties> {
        let inertial = elements.iter().copied().find(|child| child.has_tag_name("inertial"));
        let from_geoms = match walk.compiler.inertia_from_geoms {
            FromGeoms::Always => true,
            FromGeoms::Never => false,
            FromGeoms::Auto => inertial.is_none(),
        };
        if !from_geoms {
            return inertial.and_then(|inertial| self.inertial(inertial, element, walk.compiler));
        }
        let mut body: Option<MassProperties> = None;
        for &geom in elements.iter().filter(|child| child.has_tag_name("geom")) {
            let geom_class = self.class_of(geom, Some(class), walk.classes).unwrap_or_else(|| class.to_owned());
            if let Some(part) = self.geom(geom, element, &geom_class, walk) {
                body = Some(body.map_or(part, |body| body.combine(&part)));
            }
        }
        body.filter(|body| body.mass > 0.0)
    }

    /// An `<inertial>`, in its body's frame, checked as every reader's bodies are.
    fn inertial(&self, node: Node, body: &str, compiler: Compiler) -> Option<MassProperties> {
        let element = format!("{body}'s `<inertial>`");
        for attribute in ["pos", "mass"] {
            if node.attribute(attribute).is_none() {
                let attribute = if attribute == "pos" { "pos" } else { "mass" };
                self.problem(
                    self.span(node, None),
                    MjcfProblem::MissingAttribute { element: element.clone(), attribute },
                );
                return None;
            }
        }
        let frame = self.frame(node, &element, compiler, None)?;
        let [mass] = self.array::<1>(node, &element, "mass", Measure::Mass)?;
        let tensor = match (node.attribute("diaginertia"), node.attribute("fullinertia")) {
            (Some(_), None) => {
                let [a, b, c] = self.array::<3>(node, &element, "diaginertia", Measure::Inertia)?;
                [a, b, c, 0.0, 0.0, 0.0]
            }
            (None, Some(_)) => {
                let [a, b, c, ab, ac, bc] = self.array::<6>(node, &element, "fullinertia", Measure::Inertia)?;
                [a, b, c, ab, ac, bc]
            }
            _ => {
                self.problem(
                    self.span(node, None),
                    MjcfProblem::MissingAttribute {
                        element: element.clone(),
                        attribute: "diaginertia` or `fullinertia",
                    },
                );
                return None;
            }
        };
        if mass < 0.0 {
            self.reject(node, "mass", &element, ValueProblem::NegativeMass(mass));
            return None;
        }
        if mass == 0.0 {
            if tensor == [0.0; 6] {
                return None;
            }
            self.inconsistent(node, "mass", &element, ValueProblem::ZeroMassWithInertia)?;
        }
        if let Some(problem) = inertia_problem(&tensor) {
            let attribute = if node.attribute("diaginertia").is_some() { "diaginertia" } else { "fullinertia" };
            self.inconsistent(node, attribute, &element, problem)?;
        }
        Some(frame.carry(&MassProperties { mass, com: [0.0; 3], inertia: tensor }))
    }

    /// A body inconsistent as published, by the policy of every reader ([`verdict`]).
    fn inconsistent(&self, node: Node, attribute: &str, element: &str, problem: ValueProblem) -> Option<()> {
        let check = if self.inertia_warn { InertiaCheck::Warn } else { InertiaCheck::Check };
        match verdict(check, &problem) {
            Verdict::Warn => {
                self.warn(node, attribute, element, problem);
                Some(())
            }
            Verdict::Reject | Verdict::Accept => {
                self.reject(node, attribute, element, problem);
                None
            }
        }
    }

    /// A geom's mass properties in its body's frame, as MuJoCo's compiler computes a primitive's:
    /// `mass`, or `density` (default 1000 kg/m³) times its volume; `None` for a massless one.
    fn geom(&self, node: Node<'a, 'a>, body: &str, class: &str, walk: &Walk<'a, '_>) -> Option<MassProperties> {
        let element = match node.attribute("name") {
            Some(name) => format!("geom `{name}`"),
            None => format!("a geom of {body}"),
        };
        let get = |attribute: &str| self.attribute(node, "geom", attribute, class, walk.classes);
        let types: &'static [&'static str] =
            &["plane", "hfield", "sphere", "capsule", "ellipsoid", "cylinder", "box", "mesh", "sdf"];
        let shape = self.keyword(get("type"), &element, "type", types, "sphere")?;
        let read = |attribute: &str, measure: Measure, count: (usize, usize)| -> Option<Vec<f64>> {
            let (_, holder) = get(attribute)?;
            self.numbers(holder, &element, attribute, measure, count)
        };
        let mass = match get("mass") {
            Some(_) => Some(read("mass", Measure::Mass, (1, 1))?[0]),
            None => None,
        };
        if mass == Some(0.0) {
            return None;
        }
        let density = match get("density") {
            Some(_) => read("density", Measure::Density, (1, 1))?[0],
            None => DENSITY,
        };
        if mass.is_none() && density == 0.0 {
            return None;
        }
        if matches!(shape, "plane" | "hfield" | "mesh" | "sdf") {
            let problem = MjcfProblem::Unsupported {
                element,
                what: format!("a `{shape}` geom whose mass eomgen would have to compute"),
                help: "give the body an `<inertial>` (MuJoCo's compiled model has it: `body_mass`, `body_inertia`), \
                       or the geom `mass=\"0\"` if it carries none",
            };
            let (_, holder) = get("type").unwrap_or(("", node));
            self.problem(self.span(holder, Some("type")), problem);
            return None;
        }
        let fromto = match get("fromto") {
            Some(_) => Some(read("fromto", Measure::Length, (6, 6))?),
            None => None,
        };
        let needed = match (shape, fromto.is_some()) {
            ("sphere", _) => 1,
            ("capsule" | "cylinder", true) => 1,
            ("capsule" | "cylinder", false) | ("box" | "ellipsoid", true) => 2,
            _ => 3,
        };
        let size = read("size", Measure::Length, (1, 3));
        let Some(size) = size.as_ref().filter(|size| size.len() >= needed) else {
            if get("size").is_none() || size.is_some() {
                let (_, holder) = get("size").unwrap_or(("", node));
                let problem = MjcfProblem::NotNumbers {
                    element: attribute_of("size", &element),
                    expected: (needed, 3),
                    found: get("size").map_or("", |(value, _)| value).to_owned(),
                };
                self.problem(self.span(holder, Some("size")), problem);
            }
            return None;
        };
        if let Some(&bad) = size.iter().take(needed).find(|&&s| s <= 0.0) {
            let (_, holder) = get("size").unwrap_or(("", node));
            self.reject(holder, "size", &element, ValueProblem::NotPositive(bad));
            return None;
        }
        let (frame, half) = match &fromto {
            Some(ends) => {
                if shape == "sphere" {
                    let problem = MjcfProblem::Unsupported {
                        element: attribute_of("fromto", &element),
                        what: "a sphere placed by `fromto`".to_owned(),
                        help: "MuJoCo takes `fromto` for capsules, cylinders, boxes and ellipsoids: place a sphere by `pos`",
                    };
                    self.problem(self.span(node, Some("fromto")), problem);
                    return None;
                }
                let along = [ends[3] - ends[0], ends[4] - ends[1], ends[5] - ends[2]];
                let length = (along[0] * along[0] + along[1] * along[1] + along[2] * along[2]).sqrt();
                let Some(axis) = unit_axis(along) else {
                    self.reject(node, "fromto", &element, ValueProblem::ZeroAxis);
                    return None;
                };
                let middle = std::array::from_fn(|i| (ends[i] + ends[i + 3]) / 2.0);
                (Rigid { rotation: z_onto(axis), translation: middle }, Some(length / 2.0))
            }
            None => (self.frame(node, &element, walk.compiler, Some(("geom", class, walk.classes)))?, None),
        };
        let [a, b, c] = match (shape, half) {
            ("sphere", _) => [size[0]; 3],
            ("capsule" | "cylinder", Some(h)) => [size[0], size[0], h],
            ("capsule" | "cylinder", None) => [size[0], size[0], size[1]],
            (_, Some(h)) => [size[0], size[1], h],
            (_, None) => [size[0], size[1], size[2]],
        };
        let (volume, moments) = primitive(shape, [a, b, c]);
        let mass = mass.unwrap_or(density * volume);
        let body = MassProperties {
            mass,
            com: [0.0; 3],
            inertia: [mass * moments[0], mass * moments[1], mass * moments[2], 0.0, 0.0, 0.0],
        };
        Some(frame.carry(&body))
    }

    /// The chain from the base to the tip of `links` and `joints`.
    fn chain(
        &self,
        top: &[Node<'a, 'a>],
        links: Vec<Link<'a>>,
        joints: Vec<Joint<'a>>,
        gravity: [f64; 3],
        options: &ReadOptions,
    ) -> Option<(Chain, Reading)> {
        let tree_links: Vec<tree::Link> =
            links.iter().map(|link| tree::Link { name: &link.name, body: link.body }).collect();
        let tree_joints: Vec<tree::Joint> = joints
            .iter()
            .map(|joint| tree::Joint {
                parent: Some(&links[joint.parent].name),
                child: Some(&links[joint.child].name),
                fixed: joint.kind.is_none() && joint.unsupported.is_none(),
                placement: joint.placement,
            })
            .collect();
        let ends = Tree::with_ends(&tree_links, &tree_joints, options.base.as_deref(), options.tip.as_deref());
        let (tree, (base, tip)) = match ends {
            Ok(found) => found,
            Err(problems) => {
                problems.into_iter().for_each(|problem| self.tree_problem(problem, &links));
                return None;
            }
        };
        let path = tree.path(base, tip);
        let ignored = IGNORED_SECTIONS
            .iter()
            .filter(|section| top.iter().any(|node| node.has_tag_name(**section)))
            .map(|section| format!("<{section}>"))
            .collect();
        let mut reading = Reading {
            format: "mjcf",
            ends: (links[base].name.clone(), links[tip].name.clone()),
            ignored,
            ..Reading::default()
        };
        if path.len() > MAX_ROWS {
            let (problem, joint) = (ChainProblem::TooLong { rows: path.len(), max: MAX_ROWS }, &joints[path[MAX_ROWS]]);
            let named = (joint.name.clone().unwrap_or_default(), links[joint.child].name.clone());
            self.problem(
                self.span(joint.node, None),
                MjcfProblem::Chain { problem, ends: reading.ends, joint: Some(named) },
            );
            return None;
        }
        let mut rows = Vec::with_capacity(path.len());
        for &j in &path {
            let joint = &joints[j];
            if let Some(what) = &joint.unsupported {
                let problem = MjcfProblem::Unsupported {
                    element: joint.name.as_ref().map_or_else(
                        || "a joint on the chain".to_owned(),
                        |name| format!("joint `{name}` on the chain"),
                    ),
                    what: what.clone(),
                    help: "eomgen takes serial chains of hinge and slide joints: choose a chain that avoids this \
                           joint (`--base`, `--tip`), or remove it",
                };
                self.problem(self.span(joint.node, None), problem);
                continue;
            }
            let lumped = tree.lumped(joint.child, &path, &tree_links, &tree_joints);
            let on = &links[joint.child].name;
            let joint_name = |j: usize| joints[j].name.clone().unwrap_or_else(|| format!("joint {j}"));
            reading.locked.extend(lumped.locked.iter().map(|&j| (joint_name(j), on.clone())));
            reading.lumped.extend(lumped.links.iter().map(|&l| (links[l].name.clone(), on.clone())));
            let kind = joint.kind.unwrap_or(JointKind::Fixed);
            let origin =
                Origin { xyz: joint.placement.translation, rpy: rpy(&joint.placement.rotation), axis: joint.axis };
            let mut row = Row::new(kind, Placement::Origin(origin));
            row.limits = joint.limits;
            row.friction = joint.friction;
            row.armature = joint.armature;
            row.link = lumped.body;
            row.name = joint.name.clone().filter(|_| kind != JointKind::Fixed);
            row.link_name = Some(on.clone());
            rows.push(row);
        }
        if !self.found.is_empty() {
            return None;
        }
        let name = match &options.name {
            Some(name) => self.asked(xml::asked_name(name))?,
            None => module_name(self.main.root_element().attribute("model").unwrap_or("robot")),
        };
        let gravity = match options.gravity {
            Some(asked) => self.asked(xml::asked_gravity(asked))?,
            None => gravity,
        };
        let mut chain = Chain { name, convention: Convention::Modified, gravity, rows, api: Api::Planar };
        if let Some((row, problem)) = whole_chain_problem(&mut chain, None) {
            let joint = path.get(row.unwrap_or(0)).map(|&j| &joints[j]);
            let span = joint.map_or_else(|| tag_span(self.main.root_element()), |joint| self.span(joint.node, None));
            let joint = joint.map(|joint| (joint.name.clone().unwrap_or_default(), links[joint.child].name.clone()));
            self.problem(span, MjcfProblem::Chain { problem, ends: reading.ends, joint });
            return None;
        }
        Some((chain, reading))
    }

    /// What the options ask for (`--name`, `--gravity`), if it is acceptable; else recorded.
    fn asked<T>(&self, asked: Result<T, (String, ValueProblem)>) -> Option<T> {
        asked
            .map_err(|(element, problem)| {
                self.found.add(None, None, "", ProblemKind::Mjcf(MjcfProblem::Value { element, problem }));
            })
            .ok()
    }

    /// Words a problem of the tree at the body it is about. The bodies' nesting makes one tree of
    /// them, so only the chain's ends can be wrong.
    fn tree_problem(&self, problem: TreeProblem, links: &[Link]) {
        let (span, problem) = match problem {
            TreeProblem::Ends { problem, at } => {
                (at.map(|l| self.span(links[l].node, None)), MjcfProblem::Ends(problem))
            }
            // The bodies' nesting is one tree, and their names are unique (the file's checked, the
            // reader's made to give way): only a name given twice could make these, reported where
            // the second is read, so nothing is left to say.
            TreeProblem::UnknownLink { .. }
            | TreeProblem::TwoParents { .. }
            | TreeProblem::Cycle { .. }
            | TreeProblem::Roots { .. } => return,
        };
        self.found.add(span, None, "", ProblemKind::Mjcf(problem));
    }
}

/// A weld of link `child` to link `parent` at `placement`.
fn weld<'a>(node: Node<'a, 'a>, parent: usize, child: usize, placement: Rigid) -> Joint<'a> {
    Joint {
        name: None,
        node,
        parent,
        child,
        kind: None,
        unsupported: None,
        placement,
        axis: [0.0, 0.0, 1.0],
        limits: None,
        friction: Friction::default(),
        armature: 0.0,
    }
}

/// A joint, geom or site in words: "joint `elbow`", "a geom".
fn element_named(node: Node) -> String {
    let tag = node.tag_name().name();
    match node.attribute("name") {
        Some(name) => format!("{tag} `{name}`"),
        None => format!("a {tag}"),
    }
}

/// `body `name``, or `a body` for an unnamed one.
fn body_named(node: Node) -> String {
    match node.attribute("name") {
        Some(name) if node.has_tag_name("worldbody") => format!("`<worldbody>` `{name}`"),
        Some(name) => format!("body `{name}`"),
        None if node.has_tag_name("worldbody") => "`<worldbody>`".to_owned(),
        None => "a body".to_owned(),
    }
}

/// A primitive's volume and its principal moments per unit mass about its centre, along its own
/// axes (z the long one of a capsule or cylinder), for half-sizes `[a, b, c]` (a capsule's and a
/// cylinder's `c` is half the length of the cylinder part).
fn primitive(shape: &str, [a, b, c]: [f64; 3]) -> (f64, [f64; 3]) {
    match shape {
        "sphere" => (4.0 / 3.0 * PI * a.powi(3), [0.4 * a * a; 3]),
        "capsule" => {
            // A cylinder of length 2c and two half spheres, each 3a/8 from its flat face to its
            // centre of mass and 83/320 a² about its own centre.
            let (cylinder, sphere) = (PI * a * a * 2.0 * c, 4.0 / 3.0 * PI * a.powi(3));
            let volume = cylinder + sphere;
            let (wc, ws) = (cylinder / volume, sphere / volume);
            let across = wc * (a * a / 4.0 + (2.0 * c).powi(2) / 12.0) + ws * (0.4 * a * a + c * c + 0.75 * c * a);
            (volume, [across, across, wc * a * a / 2.0 + ws * 0.4 * a * a])
        }
        "cylinder" => {
            let across = (3.0 * a * a + 4.0 * c * c) / 12.0;
            (PI * a * a * 2.0 * c, [across, across, a * a / 2.0])
        }
        "ellipsoid" => {
            (4.0 / 3.0 * PI * a * b * c, [(b * b + c * c) / 5.0, (a * a + c * c) / 5.0, (a * a + b * b) / 5.0])
        }
        // A box of half-sizes a, b, c.
        _ => (8.0 * a * b * c, [(b * b + c * c) / 3.0, (a * a + c * c) / 3.0, (a * a + b * b) / 3.0]),
    }
}

/// The rotation of the unit quaternion `[w, x, y, z]`, row-major.
fn quaternion([w, x, y, z]: [f64; 4]) -> [[f64; 3]; 3] {
    [
        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
        [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
        [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)],
    ]
}

/// The rotation by `angle` (rad) about the unit `axis`, exact at multiples of π/2 about a
/// coordinate axis.
fn axis_angle(axis: [f64; 3], angle: f64) -> [[f64; 3]; 3] {
    let (c, s) = eomgen_runtime::chain::cos_sin_snapped(angle);
    let [x, y, z] = axis;
    let t = 1.0 - c;
    [
        [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
        [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
        [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
    ]
}

/// The least rotation that turns z onto the unit `axis`, as MuJoCo's compiler turns a `zaxis` or
/// a `fromto`: about `z × axis`, about x when `axis` is ±z.
fn z_onto(axis: [f64; 3]) -> [[f64; 3]; 3] {
    let about = cross([0.0, 0.0, 1.0], axis);
    let sine = (about[0] * about[0] + about[1] * about[1]).sqrt();
    let angle = sine.atan2(axis[2]);
    let about = if sine < 1e-10 { [1.0, 0.0, 0.0] } else { about.map(|x| x / sine) };
    axis_angle(about, angle)
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn product(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

/// Roll, pitch and yaw of `rotation` (`Rz(yaw) Ry(pitch) Rx(roll)`, as an origin row's), each
/// snapped to right angles as every reader's.
fn rpy(rotation: &[[f64; 3]; 3]) -> [f64; 3] {
    let r = rotation;
    let cos_pitch = r[0][0].hypot(r[1][0]);
    let pitch = (-r[2][0]).atan2(cos_pitch);
    let [roll, yaw] = if cos_pitch > 1e-12 {
        [r[2][1].atan2(r[2][2]), r[1][0].atan2(r[0][0])]
    } else {
        // Pitch ±π/2: only roll ∓ yaw is defined; yaw is taken as 0.
        [(-r[1][2]).atan2(r[1][1]), 0.0]
    };
    [roll, pitch, yaw].map(snap)
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::super::{ReadOptions, read_text};
    use crate::error::{MjcfProblem, ProblemKind, ValueProblem};

    /// A one-hinge model whose body is given by `body` and whose hinge has the attributes `joint`.
    fn pendulum(compiler: &str, joint: &str, body: &str) -> String {
        format!(
            "<mujoco model=\"pendulum\">{compiler}<worldbody><body name=\"pole\">\
             <joint name=\"hinge\" axis=\"0 1 0\" {joint}/>{body}</body></worldbody></mujoco>"
        )
    }

    /// MuJoCo's compiled model diagonalises a `fullinertia` to about 1e-7 of it (mju_eig3), so the
    /// MuJoCo check leaves it out: here it is read as given.
    #[test]
    fn a_full_inertia_is_the_tensor_given() {
        let body = "<inertial pos=\"0.1 0 0\" mass=\"2\" fullinertia=\"0.004 0.012 0.011 0.0003 -0.0002 0.0004\"/>";
        let loaded = read_text(&pendulum("", "", body), Path::new("pendulum.xml"), &ReadOptions::default()).unwrap();
        let link = loaded.chain.rows[0].link.unwrap();
        assert_eq!((link.mass, link.com), (2.0, [0.1, 0.0, 0.0]));
        assert_eq!(link.inertia, [0.004, 0.012, 0.011, 0.0003, -0.0002, 0.0004]);
    }

    /// MJCF's angles are degrees unless the compiler says radians: a range that reads as the other
    /// unit is warned about, and taken as the file says.
    #[test]
    fn an_angle_range_that_reads_as_the_other_unit_is_warned_about() {
        let body = "<geom type=\"sphere\" size=\"0.1\" pos=\"0 0 -0.5\"/>";
        let cases = [
            ("", "range=\"-1.5 1.5\"", [-1.5_f64.to_radians(), 1.5_f64.to_radians()]),
            ("<compiler angle=\"radian\"/>", "range=\"-180 180\"", [-180.0, 180.0]),
        ];
        for (compiler, joint, limits) in cases {
            let source = pendulum(compiler, joint, body);
            let loaded = read_text(&source, Path::new("pendulum.xml"), &ReadOptions::default()).unwrap();
            assert_eq!(loaded.chain.rows[0].limits, Some(limits), "{source}");
            let [warning] = &loaded.warnings[..] else { panic!("{source}: {:?}", loaded.warnings) };
            let ProblemKind::Mjcf(MjcfProblem::Value { problem, .. }) = &warning.problem.kind else {
                panic!("{warning:?}")
            };
            let slip = match problem {
                ValueProblem::LooksLikeRadians { degrees, .. } => format!("radians ({degrees}°)"),
                ValueProblem::LooksLikeDegrees { radians, .. } => format!("degrees ({radians} rad)"),
                other => panic!("{other:?}"),
            };
            println!("{joint} with {compiler:?}: reads as {slip}\n{warning}");
        }
    }

    /// A hinge at a point of its body (`pos`) turns the body about that point; with a `ref`, the
    /// body is as written at `q = ref`.
    #[test]
    fn a_joint_at_a_point_turns_its_body_about_it() {
        let source = "<mujoco><compiler angle=\"radian\"/><worldbody><body name=\"arm\" pos=\"0 0 1\">\
                      <joint name=\"hinge\" axis=\"0 0 1\" pos=\"0.5 0 0\" ref=\"0.3\"/>\
                      <geom type=\"sphere\" size=\"0.1\"/></body></worldbody></mujoco>";
        let chain = read_text(source, Path::new("arm.xml"), &ReadOptions::default()).unwrap().chain;
        let at_ref = eomgen_runtime::reference::tool_transform(&chain, &[0.3]);
        let turned = eomgen_runtime::reference::tool_transform(&chain, &[0.3 + std::f64::consts::FRAC_PI_2]);
        // At ref, the body as written: at (0, 0, 1). A quarter turn more about the axis through
        // (0.5, 0, 1) takes its origin to (0.5, −0.5, 1).
        let origin = |t: &nalgebra::Matrix4<f64>| [t[(0, 3)], t[(1, 3)], t[(2, 3)]];
        for (actual, expected) in [(origin(&at_ref), [0.0, 0.0, 1.0]), (origin(&turned), [0.5, -0.5, 1.0])] {
            assert!(actual.iter().zip(expected).all(|(a, e)| (a - e).abs() < 1e-15), "{actual:?} {expected:?}");
        }
    }

    /// The names the reader makes (an unnamed body's, a link between two joints of a body) give way
    /// to the file's own, which they could spell.
    #[test]
    fn a_name_the_reader_makes_gives_way_to_the_files() {
        let source = "<mujoco><worldbody><body name=\"arm\"><joint name=\"hinge\"/><joint name=\"twist\" axis=\"1 0 0\"/>\
                      <geom size=\"0.1\"/><body pos=\"0 0 1\"><joint axis=\"0 1 0\"/><geom size=\"0.1\"/>\
                      <body name=\"arm/hinge\" pos=\"0 0 1\"><joint axis=\"0 1 0\"/><geom size=\"0.1\"/>\
                      <body name=\"body2\" pos=\"0 0 1\"><joint axis=\"0 1 0\"/><geom size=\"0.1\"/>\
                      </body></body></body></body></worldbody></mujoco>";
        let chain = read_text(source, Path::new("arm.xml"), &ReadOptions::default()).unwrap().chain;
        let links: Vec<String> = (0..chain.rows.len()).map(|row| chain.link_name(row)).collect();
        assert_eq!(links, ["arm/hinge'", "arm", "body2'", "arm/hinge", "body2"]);
    }
}
