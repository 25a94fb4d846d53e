//! The kinematic tree of a format that describes one (URDF, MJCF): links and the
//! joints between them, checked to be one tree, the serial chain from a base link to a tip link
//! chosen in it, and every branch off the chain lumped into the chain link it hangs from, as
//! Pinocchio's `buildReducedModel` does with its joints locked at zero.
//!
//! Format-neutral: a reader hands over its links and joints by name, in its file's order, and
//! gets back the tree or [`TreeProblem`]s that name links and joints by their index in what it
//! handed over, for it to word in its own terms at its own places; a problem of the chain's ends
//! is already worded the same for every format ([`EndsProblem`], the reader giving its word for a
//! link), with the link to point at.

use std::collections::BTreeMap;

use eomgen_runtime::geometry::MassProperties;

use crate::error::EndsProblem;
use crate::model::frames::Rigid;
use crate::suggest::closest;

/// A link as a reader gives it: its name and its body, in its own frame.
pub(super) struct Link<'a> {
    pub name: &'a str,
    pub body: Option<MassProperties>,
}

/// A joint as a reader gives it: the names of the links it joins (`None` where the file gives
/// none, already reported by the reader), whether it is fixed (a moving joint off the chain is
/// locked at zero, and said so), and its child link's frame in its parent link's at zero.
pub(super) struct Joint<'a> {
    pub parent: Option<&'a str>,
    pub child: Option<&'a str>,
    pub fixed: bool,
    pub placement: Rigid,
}

/// Which link of a joint a problem is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum End {
    Parent,
    Child,
}

/// What keeps links and joints from being one tree with a chain in it. Links and joints are
/// indices into what the reader handed over.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum TreeProblem {
    /// Joint `joint` names, as its `end`, a link there is none of.
    UnknownLink { joint: usize, end: End, name: String, suggestion: Option<String> },
    /// Link `link` is the child of joint `first` and again of joint `second`.
    TwoParents { link: usize, first: usize, second: usize },
    /// The joints `joints` (each link's parent joint, in index order) close a cycle through
    /// link `link`.
    Cycle { link: usize, joints: Vec<usize> },
    /// More than one link is nobody's child (in index order).
    Roots { roots: Vec<usize> },
    /// The chain cannot end where it was asked to (or would by default), the links named; `at`,
    /// the link the problem is about, where there is one to point at.
    Ends { problem: EndsProblem, at: Option<usize> },
}

/// The links and joints as one tree.
pub(super) struct Tree<'a> {
    /// Link name → index.
    index: BTreeMap<&'a str, usize>,
    /// Per link, the joint it hangs from.
    parent: Vec<Option<usize>>,
    /// Per link, the joints hanging from it, in the reader's order.
    children: Vec<Vec<usize>>,
    root: usize,
    /// Per joint, its child link.
    child: Vec<Option<usize>>,
    /// Per joint, its parent link.
    parent_link: Vec<Option<usize>>,
}

/// What lumping the branches off a chain link gathered: its body with theirs, and what was
/// folded in.
pub(super) struct Lumped {
    pub body: Option<MassProperties>,
    /// The moving joints off the chain, locked at zero.
    pub locked: Vec<usize>,
    /// The links lumped into the chain link.
    pub links: Vec<usize>,
}

impl<'a> Tree<'a> {
    /// The tree `joints` make of `links`: each joint's links found, each link hung from at most
    /// one joint, no cycle, one root; otherwise every problem found, which is none without a link
    /// (nothing to name) or with a joint whose links the reader could not read (it reports those
    /// itself).
    pub fn new(links: &[Link<'a>], joints: &[Joint<'a>]) -> Result<Tree<'a>, Vec<TreeProblem>> {
        let index: BTreeMap<&str, usize> = links.iter().enumerate().map(|(i, link)| (link.name, i)).collect();
        let names: Vec<&str> = links.iter().map(|link| link.name).collect();
        let mut parent: Vec<Option<usize>> = vec![None; links.len()];
        let mut children = vec![Vec::new(); links.len()];
        let mut child_of = vec![None; joints.len()];
        let mut parent_link = vec![None; joints.len()];
        if links.is_empty() {
            return Err(Vec::new());
        }
        let mut problems = Vec::new();
        let mut fine = true;
        for (j, joint) in joints.iter().enumerate() {
            let mut find = |name: Option<&str>, end: End| {
                let name = name?;
                let found = index.get(name).copied();
                if found.is_none() {
                    let suggestion = closest(name, &names).map(str::to_owned);
                    problems.push(TreeProblem::UnknownLink { joint: j, end, name: name.to_owned(), suggestion });
                }
                found
            };
            let (up, down) = (find(joint.parent, End::Parent), find(joint.child, End::Child));
            let (Some(up), Some(down)) = (up, down) else {
                fine = false;
                continue;
            };
            if let Some(first) = parent[down] {
                problems.push(TreeProblem::TwoParents { link: down, first, second: j });
                continue;
            }
            parent[down] = Some(j);
            children[up].push(j);
            child_of[j] = Some(down);
            parent_link[j] = Some(up);
        }
        if !fine || !problems.is_empty() {
            return Err(problems);
        }
        if let Some((link, mut joints)) = cycle(&parent, &parent_link) {
            joints.sort_unstable();
            return Err(vec![TreeProblem::Cycle { link, joints }]);
        }
        let roots: Vec<usize> = (0..links.len()).filter(|&link| parent[link].is_none()).collect();
        let [root] = roots[..] else {
            // Without a cycle, some link is a root: there are several.
            return Err(vec![TreeProblem::Roots { roots }]);
        };
        Ok(Tree { index, parent, children, root, child: child_of, parent_link })
    }

    /// The tree `joints` make of `links` ([`Tree::new`]) and its chain's base and tip ([`Tree::ends`]).
    pub fn with_ends(
        links: &[Link<'a>],
        joints: &[Joint<'a>],
        base: Option<&str>,
        tip: Option<&str>,
    ) -> Result<(Tree<'a>, (usize, usize)), Vec<TreeProblem>> {
        let tree = Tree::new(links, joints)?;
        let ends = tree.ends(links, base, tip)?;
        Ok((tree, ends))
    }

    /// The link named `name`.
    pub fn link(&self, name: &str) -> Option<usize> {
        self.index.get(name).copied()
    }

    /// The chain's base and tip links: the ones named, or by default the root and the one leaf
    /// below the base. Both ends are looked up before either is missing, so that both are
    /// reported.
    pub fn ends(
        &self,
        links: &[Link],
        base: Option<&str>,
        tip: Option<&str>,
    ) -> Result<(usize, usize), Vec<TreeProblem>> {
        let names: Vec<&str> = links.iter().map(|link| link.name).collect();
        let mut problems = Vec::new();
        let mut find = |end: &'static str, name: &str| {
            let found = self.link(name);
            if found.is_none() {
                let suggestion = closest(name, &names).map(str::to_owned);
                let problem = EndsProblem::NoSuch { end, name: name.to_owned(), suggestion };
                problems.push(TreeProblem::Ends { problem, at: None });
            }
            found
        };
        let base = base.map_or(Some(self.root), |name| find("base", name));
        let tip = match (tip, base) {
            (Some(name), _) => find("tip", name),
            (None, Some(base)) => match self.leaves(base)[..] {
                [leaf] => Some(leaf),
                ref leaves => {
                    let leaves = leaves.iter().map(|&leaf| names[leaf].to_owned()).collect();
                    let problem = EndsProblem::AmbiguousTip { base: names[base].to_owned(), leaves };
                    problems.push(TreeProblem::Ends { problem, at: Some(base) });
                    None
                }
            },
            (None, None) => None,
        };
        let (Some(base), Some(tip)) = (base, tip) else { return Err(problems) };
        if !self.below(tip, base) {
            let above_both = self.common_ancestor(base, tip).filter(|&common| common != tip);
            let (base_name, tip_name) = (names[base].to_owned(), names[tip].to_owned());
            let above_both = above_both.map(|common| names[common].to_owned());
            let problem = EndsProblem::NotBelow { base: base_name, tip: tip_name, above_both };
            return Err(vec![TreeProblem::Ends { problem, at: Some(tip) }]);
        }
        Ok((base, tip))
    }

    /// The joints from `base` down to `tip`, base first (`tip` hangs below `base`).
    pub fn path(&self, base: usize, tip: usize) -> Vec<usize> {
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

    /// Chain link `link`'s body with every branch off the chain (`path`) lumped in: links on
    /// fixed joints as they are, moving ones locked at zero.
    pub fn lumped(&self, link: usize, path: &[usize], links: &[Link], joints: &[Joint]) -> Lumped {
        let mut lumped = Lumped { body: links[link].body, locked: Vec::new(), links: Vec::new() };
        let mut stack: Vec<(usize, Rigid)> = self.children[link]
            .iter()
            .filter(|joint| !path.contains(joint))
            .map(|&joint| (joint, Rigid::IDENTITY))
            .collect();
        while let Some((joint, above)) = stack.pop() {
            let Some(child) = self.child[joint] else { continue };
            let at = above.then(&joints[joint].placement);
            if !joints[joint].fixed {
                lumped.locked.push(joint);
            }
            lumped.links.push(child);
            if let Some(branch) = &links[child].body {
                let carried = at.carry(branch);
                lumped.body = Some(lumped.body.map_or(carried, |body| body.combine(&carried)));
            }
            stack.extend(self.children[child].iter().rev().map(|&below| (below, at)));
        }
        lumped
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

    /// The nearest link that both `a` and `b` hang below (or are), if they are in one tree.
    fn common_ancestor(&self, a: usize, b: usize) -> Option<usize> {
        let mut at = a;
        loop {
            if self.below(b, at) {
                return Some(at);
            }
            at = self.parent[at].and_then(|joint| self.parent_link[joint])?;
        }
    }

    /// The leaves at or below `link`, in the reader's order (a stack, not recursion: a file may
    /// nest links deeper than a thread's stack).
    fn leaves(&self, link: usize) -> Vec<usize> {
        let mut leaves = Vec::new();
        let mut stack = vec![link];
        while let Some(at) = stack.pop() {
            let below: Vec<usize> = self.children[at].iter().filter_map(|&joint| self.child[joint]).collect();
            if below.is_empty() {
                leaves.push(at);
            }
            stack.extend(below.into_iter().rev());
        }
        leaves
    }
}

/// A link on a cycle and the cycle's joints (each link's parent joint, round the cycle), if the
/// parent relation has one: every link walked up once, until a link already walked.
fn cycle(parent: &[Option<usize>], parent_link: &[Option<usize>]) -> Option<(usize, Vec<usize>)> {
    // 0: not walked; 1: on the current walk; 2: walked, and no cycle above it.
    let mut state = vec![0u8; parent.len()];
    for start in 0..parent.len() {
        let mut walk = Vec::new();
        let mut at = Some(start);
        while let Some(link) = at.filter(|&link| state[link] != 2) {
            if state[link] == 1 {
                let first = walk.iter().position(|&on| on == link).unwrap_or(0);
                let joints = walk[first..].iter().filter_map(|&on| parent[on]).collect();
                return Some((link, joints));
            }
            state[link] = 1;
            walk.push(link);
            at = parent[link].and_then(|joint| parent_link[joint]);
        }
        walk.into_iter().for_each(|link| state[link] = 2);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn body(mass: f64) -> Option<MassProperties> {
        Some(MassProperties { mass, com: [0.0; 3], inertia: [0.01, 0.01, 0.01, 0.0, 0.0, 0.0] })
    }

    fn joint<'a>(parent: &'a str, child: &'a str, fixed: bool) -> Joint<'a> {
        let placement = Rigid { translation: [0.1, 0.0, 0.0], ..Rigid::IDENTITY };
        Joint { parent: Some(parent), child: Some(child), fixed, placement }
    }

    /// base → arm → hand, and a finger off the arm on a moving joint, a camera off it on a
    /// fixed one.
    #[test]
    fn a_branch_is_lumped_into_the_chain_link_it_hangs_from() {
        let names = ["base", "arm", "hand", "finger", "camera"];
        let links: Vec<Link> = names.iter().map(|&name| Link { name, body: body(1.0) }).collect();
        let joints = [
            joint("base", "arm", false),
            joint("arm", "hand", false),
            joint("arm", "finger", false),
            joint("finger", "camera", true),
        ];
        let tree = Tree::new(&links, &joints).unwrap();
        // Two leaves below the base: no tip by default.
        let leaves = tree.ends(&links, None, None).unwrap_err();
        let problem = EndsProblem::AmbiguousTip { base: "base".into(), leaves: vec!["hand".into(), "camera".into()] };
        assert_eq!(leaves, [TreeProblem::Ends { problem, at: Some(0) }]);
        let (base, tip) = tree.ends(&links, None, Some("hand")).unwrap();
        let path = tree.path(base, tip);
        assert_eq!(path, [0, 1]);
        let arm = tree.lumped(1, &path, &links, &joints);
        assert_eq!((arm.locked, arm.links), (vec![2], vec![3, 4]));
        // The finger 0.1 m and the camera 0.2 m out along x, with the arm at its origin.
        let lumped = arm.body.unwrap();
        assert!((lumped.mass - 3.0).abs() < 1e-15 && (lumped.com[0] - 0.1).abs() < 1e-15, "{lumped:?}");
    }

    #[test]
    fn what_is_not_one_tree_is_said_by_index() {
        let links: Vec<Link> = ["a", "b", "c"].iter().map(|&name| Link { name, body: None }).collect();
        let cycle = [joint("a", "b", true), joint("b", "c", true), joint("c", "b", true)];
        assert_eq!(
            Tree::new(&links, &cycle).err(),
            Some(vec![TreeProblem::TwoParents { link: 1, first: 0, second: 2 }])
        );
        let looped = [joint("b", "c", true), joint("c", "b", true)];
        assert_eq!(Tree::new(&links, &looped).err(), Some(vec![TreeProblem::Cycle { link: 1, joints: vec![0, 1] }]));
        let apart = [joint("a", "b", true)];
        assert_eq!(Tree::new(&links, &apart).err(), Some(vec![TreeProblem::Roots { roots: vec![0, 2] }]));
        let unknown = [joint("a", "cc", true)];
        let problem =
            TreeProblem::UnknownLink { joint: 0, end: End::Child, name: "cc".into(), suggestion: Some("c".into()) };
        assert_eq!(Tree::new(&links, &unknown).err(), Some(vec![problem]));
    }
}
