//! Which of the catalogue's functions a module has ([`Selection`]): what `Config::functions` and
//! `eomgen generate --functions` take, by function name or by group.
//!
//! Every entry belongs to exactly one [`Group`] (an exhaustive match, so a new entry must be
//! placed), and the default is every group, [`Selection::ALL`].

use super::{Generated, Trait};

/// A set of catalogue entries, emitted in catalogue order whatever order they were named in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Selection(u64);

/// The groups a selection may name, each entry in one: `core`, `derivatives`, `identification`,
/// `wrenches`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// The kinematics, the link poses and the equations of motion: the functions of the runtime's
    /// `Kinematics` and `Dynamics` traits, so that a module of this group alone implements both.
    Core,
    /// The derivatives of inverse and forward dynamics (the `Derivatives` trait).
    Derivatives,
    /// The dynamic parameters, the regressors and the functions of parameters given at run time.
    Identification,
    /// The joint reaction wrenches and the torques under a load at the tool.
    Wrenches,
}

impl Group {
    /// Every group, in the order `--help` lists them.
    pub const ALL: [Group; 4] = [Group::Core, Group::Derivatives, Group::Identification, Group::Wrenches];

    /// The name a selection gives it.
    pub fn name(self) -> &'static str {
        match self {
            Group::Core => "core",
            Group::Derivatives => "derivatives",
            Group::Identification => "identification",
            Group::Wrenches => "wrenches",
        }
    }

    /// Its entries, in catalogue order.
    pub fn selection(self) -> Selection {
        Selection::of(Generated::ALL.into_iter().filter(|entry| entry.group() == self))
    }
}

impl Generated {
    /// The group the entry belongs to.
    pub fn group(self) -> Group {
        match self {
            Generated::ToolPose
            | Generated::LinkPoses
            | Generated::ToolTransform
            | Generated::Jacobian
            | Generated::JacobianDotQd
            | Generated::MassMatrix
            | Generated::CoriolisMatrix
            | Generated::Coriolis
            | Generated::Gravity
            | Generated::InverseDynamics
            | Generated::ForwardDynamics
            | Generated::KineticEnergy
            | Generated::PotentialEnergy => Group::Core,
            Generated::InverseDynamicsDerivatives | Generated::ForwardDynamicsDerivatives => Group::Derivatives,
            Generated::StandardParameters
            | Generated::Regressor
            | Generated::BaseParameters
            | Generated::BaseRegressor
            | Generated::InverseDynamicsWith
            | Generated::MassMatrixWith
            | Generated::ForwardDynamicsWith => Group::Identification,
            Generated::InverseDynamicsLoaded | Generated::JointWrenches | Generated::JointWrenchesLoaded => {
                Group::Wrenches
            }
        }
    }

    fn bit(self) -> u64 {
        1 << (self as u32)
    }
}

impl Selection {
    /// Every function of the catalogue: the default.
    pub const ALL: Selection = Selection((1 << Generated::ALL.len()) - 1);

    /// No function.
    pub const NONE: Selection = Selection(0);

    /// The name of every group, then `all`: what a selection may name besides the functions.
    pub const GROUP_NAMES: [&str; 5] = ["core", "derivatives", "identification", "wrenches", "all"];

    /// The entries given.
    pub fn of(entries: impl IntoIterator<Item = Generated>) -> Selection {
        Selection(entries.into_iter().fold(0, |bits, entry| bits | entry.bit()))
    }

    /// The function or group called `name` (`all` for every function), if there is one.
    pub fn named(name: &str) -> Option<Selection> {
        if name == "all" {
            return Some(Selection::ALL);
        }
        let group = Group::ALL.into_iter().find(|group| group.name() == name).map(Group::selection);
        group.or_else(|| Generated::from_name(name).map(|entry| Selection::of([entry])))
    }

    /// Every name [`Selection::named`] knows: the groups, `all`, then the functions in catalogue
    /// order.
    pub fn names() -> Vec<&'static str> {
        Selection::GROUP_NAMES.into_iter().chain(Generated::ALL.into_iter().map(Generated::name)).collect()
    }

    /// The entries of both.
    #[must_use]
    pub fn with(self, other: Selection) -> Selection {
        Selection(self.0 | other.0)
    }

    /// Whether it has `entry`.
    pub fn contains(self, entry: Generated) -> bool {
        self.0 & entry.bit() != 0
    }

    /// Whether it has no entry.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// Its entries, in catalogue order.
    pub fn entries(self) -> impl Iterator<Item = Generated> {
        Generated::ALL.into_iter().filter(move |&entry| self.contains(entry))
    }

    /// Whether it has every method of `of`, so that the module implements that trait.
    pub fn implements(self, of: Trait) -> bool {
        Generated::ALL.into_iter().filter(|entry| entry.trait_of() == Some(of)).all(|entry| self.contains(entry))
    }
}

impl Default for Selection {
    fn default() -> Selection {
        Selection::ALL
    }
}

impl Generated {
    /// The runtime trait that has the entry as a method (the same in both APIs).
    pub fn trait_of(self) -> Option<Trait> {
        self.spec(eomgen_runtime::chain::Api::Spatial).in_trait
    }
}

#[cfg(test)]
mod tests {
    use eomgen_runtime::chain::Api;

    use super::*;

    #[test]
    fn the_groups_cover_the_catalogue_once() {
        let groups = Group::ALL.map(Group::selection);
        let union = groups.iter().fold(Selection::NONE, |all, group| all.with(*group));
        assert_eq!(union, Selection::ALL);
        let sizes: usize = groups.iter().map(|group| group.entries().count()).sum();
        assert_eq!(sizes, Generated::ALL.len(), "an entry is in two groups");
        let names: Vec<&str> = Group::ALL.iter().map(|group| group.name()).chain(["all"]).collect();
        assert_eq!(names, Selection::GROUP_NAMES);
    }

    #[test]
    fn core_implements_kinematics_and_dynamics_and_nothing_else_does_alone() {
        let core = Group::Core.selection();
        assert!(core.implements(Trait::Kinematics) && core.implements(Trait::Dynamics));
        assert!(!core.implements(Trait::Derivatives));
        assert!(Group::Derivatives.selection().implements(Trait::Derivatives));
        for api in [Api::Planar, Api::Spatial] {
            for entry in Generated::ALL {
                assert_eq!(entry.spec(api).in_trait, entry.trait_of(), "{entry}");
            }
        }
    }

    #[test]
    fn names_resolve_to_groups_and_functions() {
        assert_eq!(Selection::named("all"), Some(Selection::ALL));
        assert_eq!(Selection::named("mass_matrix"), Some(Selection::of([Generated::MassMatrix])));
        assert_eq!(Selection::named("wrenches").map(|s| s.entries().count()), Some(3));
        assert_eq!(Selection::named("mass"), None);
        let picked = Selection::of([Generated::Gravity, Generated::ToolPose]);
        assert_eq!(picked.entries().collect::<Vec<_>>(), [Generated::ToolPose, Generated::Gravity]);
    }
}
