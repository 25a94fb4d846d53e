//! From a read [`Description`] to a [`Chain`]: every value is checked (finite, within bounds,
//! physically possible), angles are converted to radians, and the chain as a whole is checked
//! (rows, joint variables, planarity). Every problem is recorded in [`Findings`] and the checks
//! go on; a value that could not be checked is `None`, and no chain is built.
//!
//! # Bounds
//! Values beyond these magnitudes are taken for typing or unit mistakes ([`Measure::bound`]):
//!
//! | quantity                                       | bound            |
//! |------------------------------------------------|------------------|
//! | lengths: `a`, `d`, `com`, prismatic `limits`   | 1e6 m            |
//! | angles: `alpha`, `theta`, revolute `limits`    | 1e6 (as written) |
//! | `gravity` components                           | 1e4 m/s²         |
//! | `mass`                                         | 1e9 kg           |
//! | `inertia` entries                              | 1e12 kg·m²       |
//! | `friction` coefficients, `armature`            | 1e9              |
//!
//! and a chain has at most [`MAX_ROWS`] rows and [`MAX_JOINTS`] joint variables.
//!
//! # Warnings
//! Besides the inconsistent bodies a link accepts with `inertia_check = "warn"` (with
//! `"accept"` they are recorded apart, as accepted knowingly, and are no warning), three things
//! that are valid but look like slips are warned about, and taken as written:
//! - an angle in radians (`alpha`, `theta`, revolute `limits`: what `angles` applies to) larger
//!   than 2π that is, read as degrees, a whole multiple of 15°: `alpha = 90` without
//!   `angles = "degrees"` ([`degrees_in_radians`]);
//! - an `alpha` or `theta` in radians within [`NEAR_RIGHT_ANGLE`] of a non-zero multiple of π/2
//!   but not within [`SNAP_TOLERANCE`] of it, so not snapped: `alpha = 1.5708`
//!   ([`near_right_angle`]); a limit is not one, as nothing is computed from its sine;
//! - a chain with the spatial API that carries mass and gives no `gravity`: the default,
//!   [`DEFAULT_GRAVITY`], is along −y, as a planar arm drawn in x–y wants, while a spatial arm's
//!   base is usually z-up. The warning points at `name`, as it is about the whole description.

use std::f64::consts::{FRAC_PI_2, PI};
use std::ops::Range;

use eomgen_runtime::chain::{Api, Chain, Convention, Dh, Friction, JointKind, Origin, Placement, Row, SNAP_TOLERANCE};
use eomgen_runtime::geometry::{MassProperties, Placed, Shape};
use eomgen_runtime::reference::check_planar;
use nalgebra::Matrix3;

use super::Findings;
use super::format::{self, Angles, Description, InertiaCheck, Joint, Number, Numbers, Reported, Solid, Spanned};
use crate::error::{ChainProblem, FieldProblem, ProblemKind, ValueProblem};

/// The most rows a chain may have.
pub const MAX_ROWS: usize = 64;

/// The most joint variables a chain may have, whichever its API, for what generation costs. The
/// planar API's closed forms grow as N⁴ (the Coriolis terms): 24 joints take about 6 s and
/// 37 000 lines to generate, 32 joints 36 s and 1.7 GB. The spatial API's recursions grow from
/// O(N) (Newton–Euler) to O(N³) (`C` by differentiating the composite-rigid-body `M`): a generic
/// 24-joint spatial arm takes 15 s in a debug build, 310 MB and 67 000 lines, most of them
/// `coriolis_matrix`.
pub const MAX_JOINTS: usize = 24;

/// The longest accepted `name`.
pub const MAX_NAME_LEN: usize = 64;

/// Gravity when the description gives none, m/s², base frame.
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, -9.81, 0.0];

/// Relative tolerance of the inertia checks, times the largest principal moment.
const INERTIA_TOLERANCE: f64 = 1e-9;

/// How close (rad) an `alpha` or `theta` in radians must be to a non-zero multiple of π/2 to be
/// taken for a rounded one ([`near_right_angle`]), when it is not within [`SNAP_TOLERANCE`]:
/// `1.5708` is 3.7e-6 from π/2, `1.571` 2.0e-4, `3.14` 1.6e-3 from π (not warned about).
const NEAR_RIGHT_ANGLE: f64 = 1e-3;

/// What a number measures: its bound and its conversion to SI units.
#[derive(Clone, Copy, Debug)]
pub(super) enum Measure {
    Length,
    Angle(Angles),
    Acceleration,
    Mass,
    Inertia,
    /// Friction coefficients and armature.
    Coefficient,
    Density,
}

impl Measure {
    /// The largest accepted magnitude, as written, and its unit.
    pub(super) fn bound(self) -> (f64, &'static str) {
        match self {
            Measure::Length => (1e6, "m"),
            Measure::Angle(Angles::Radians) => (1e6, "rad"),
            Measure::Angle(Angles::Degrees) => (1e6, "degrees"),
            Measure::Acceleration => (1e4, "m/s²"),
            Measure::Mass => (1e9, "kg"),
            Measure::Inertia => (1e12, "kg·m²"),
            Measure::Coefficient => (1e9, "(SI units)"),
            Measure::Density => (1e5, "kg/m³"),
        }
    }

    /// The value in SI units (radians for angles).
    pub(super) fn to_si(self, value: f64) -> f64 {
        match self {
            Measure::Angle(Angles::Degrees) => snap(value * (PI / 180.0)),
            Measure::Angle(Angles::Radians) => snap(value),
            Measure::Length
            | Measure::Acceleration
            | Measure::Mass
            | Measure::Inertia
            | Measure::Coefficient
            | Measure::Density => value,
        }
    }
}

/// What becomes of a body's problem, for every reader.
pub(super) enum Verdict {
    /// An error.
    Reject,
    /// A warning; the body is taken.
    Warn,
    /// Taken knowingly: shown to a person reviewing the description, not to a build.
    Accept,
}

/// The body policy of every reader: a problem that a body may have as published
/// ([`ValueProblem::is_accepted_by_warn`]) is a warning under [`InertiaCheck::Warn`] (a TOML
/// link's `inertia_check = "warn"`, a URDF read with `inertia_warn`) and accepted under
/// [`InertiaCheck::Accept`]; every other one, and every one under [`InertiaCheck::Check`], is an
/// error.
pub(super) fn verdict(check: InertiaCheck, problem: &ValueProblem) -> Verdict {
    match check {
        InertiaCheck::Warn if problem.is_accepted_by_warn() => Verdict::Warn,
        InertiaCheck::Accept if problem.is_accepted_by_warn() => Verdict::Accept,
        InertiaCheck::Check | InertiaCheck::Warn | InertiaCheck::Accept => Verdict::Reject,
    }
}

/// What is wrong with a joint's friction coefficient (viscous or Coulomb) or its armature, every
/// reader's rule: a negative one, which would feed energy in.
pub(super) fn coefficient_problem(value: f64) -> Option<ValueProblem> {
    (value < 0.0).then_some(ValueProblem::Negative(value))
}

/// The unit of a joint's limits, every reader's: metres for a prismatic joint, angles (in the
/// file's unit) otherwise.
pub(super) fn limits_measure(kind: Option<JointKind>, angles: Angles) -> Measure {
    match kind {
        Some(JointKind::Prismatic) => Measure::Length,
        Some(JointKind::Revolute | JointKind::Helical { .. } | JointKind::Fixed) | None => Measure::Angle(angles),
    }
}

/// A joint's range `[lower, upper]` (SI units) as every reader takes it: `[0, 0]` is none (URDF's
/// default, both limits left at zero), any other `lower ≥ upper` is an error, a range with no
/// room to move.
pub(super) fn range(lower: f64, upper: f64) -> Result<Option<[f64; 2]>, ValueProblem> {
    if lower == 0.0 && upper == 0.0 {
        Ok(None)
    } else if lower >= upper {
        Err(ValueProblem::LimitsReversed { lower, upper })
    } else {
        Ok(Some([lower, upper]))
    }
}

/// `angle` (rad), or the multiple of π/2 within [`SNAP_TOLERANCE`] of it (computed as `k · π/2`),
/// so that `alpha = 90` in degrees and `alpha = 1.5707963267948966` give the same bits: the one
/// rounding of right angles, every reader's.
pub fn snap(angle: f64) -> f64 {
    let k = (angle / FRAC_PI_2).round();
    let multiple = k * FRAC_PI_2;
    // `+ 0.0` turns −0 into +0.
    if (angle - multiple).abs() <= SNAP_TOLERANCE { multiple + 0.0 } else { angle }
}

/// `axis` scaled to unit length, unchanged when it is one already (a coordinate axis stays
/// exact); `None` for a zero vector. The result is its own unit axis: one division can leave a
/// length an ulp off 1, which a second would move, so it is scaled again until it stays, and an
/// axis written as a reader read it (`eomgen import`'s) reads back to the same bits.
pub fn unit_axis(axis: [f64; 3]) -> Option<[f64; 3]> {
    let scaled = |axis: [f64; 3]| {
        let length = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
        match length {
            0.0 => None,
            1.0 => Some(axis),
            _ => Some(axis.map(|x| x / length)),
        }
    };
    let mut unit = scaled(axis)?;
    for _ in 0..4 {
        match scaled(unit) {
            Some(again) if again != unit => unit = again,
            _ => break,
        }
    }
    Some(unit)
}

/// The warning about an angle `value` written in radians that reads as degrees, if it does: its
/// magnitude is larger than 2π (no angle of a row needs more than a turn, though a limit might),
/// and it is a whole number of degrees that is a multiple of 15°, such as 90 or -180.
pub(super) fn degrees_in_radians(value: f64) -> Option<ValueProblem> {
    (value.abs() > 2.0 * PI && value % 15.0 == 0.0)
        .then(|| ValueProblem::LooksLikeDegrees { value, radians: Measure::Angle(Angles::Degrees).to_si(value) })
}

/// The warning about an angle `value` written in degrees that reads as radians, if it does: it is
/// within 1e-4 of a non-zero multiple of π/2 read as radians (1.5708, 3.1416, −1.570796), as
/// nobody writes 1.57° for a twist.
fn radians_in_degrees(value: f64) -> Option<ValueProblem> {
    let quarter_turns = (value / FRAC_PI_2).round();
    let near = quarter_turns != 0.0 && (value - quarter_turns * FRAC_PI_2).abs() <= 1e-4;
    near.then(|| ValueProblem::LooksLikeRadians { value, degrees: rounded_degrees(value) })
}

/// `radians` in degrees as a person writes them: a whole number when within 0.01° of one (the
/// rounded π/2 of 1.5708 is 90), two decimals otherwise.
fn rounded_degrees(radians: f64) -> f64 {
    let degrees = radians.to_degrees();
    if (degrees - degrees.round()).abs() < 0.01 { degrees.round() } else { (degrees * 100.0).round() / 100.0 }
}

/// The warning about an `alpha` or `theta` `value` written in radians that is a rounded non-zero
/// multiple of π/2, if it is: within [`NEAR_RIGHT_ANGLE`] of it, but not within
/// [`SNAP_TOLERANCE`] (which [`snap`] makes that multiple). A small angle near 0 is not one:
/// nobody rounds 0.
fn near_right_angle(value: f64) -> Option<ValueProblem> {
    let quarter_turns = (value / FRAC_PI_2).round();
    let multiple = quarter_turns * FRAC_PI_2;
    let distance = (value - multiple).abs();
    (quarter_turns != 0.0 && distance > SNAP_TOLERANCE && distance <= NEAR_RIGHT_ANGLE)
        .then_some(ValueProblem::NearRightAngle { value, quarter_turns, multiple })
}

/// Limits in degrees both under this in magnitude read as radians ([`LooksLikeRadians`](ValueProblem::LooksLikeRadians)).
const RADIAN_LIMITS: f64 = 7.0;

/// The slip a joint's range `limits`, as written in `angles`, looks like, if any, and the end it
/// is about: in radians, the first end that reads as degrees ([`degrees_in_radians`]); in
/// degrees, both ends under [`RADIAN_LIMITS`] in magnitude, as a range in radians is (±2π and
/// less) and one in degrees rarely is, about the first end that is not 0 (`[0, 0]`, no limits,
/// reads as neither).
pub(super) fn range_slip(limits: [f64; 2], angles: Angles) -> Option<(usize, ValueProblem)> {
    match angles {
        Angles::Radians => limits.iter().enumerate().find_map(|(end, &value)| Some((end, degrees_in_radians(value)?))),
        Angles::Degrees => {
            let end = limits.iter().position(|&value| value != 0.0)?;
            let value = limits[end];
            let radians = limits.iter().all(|value| value.abs() < RADIAN_LIMITS);
            radians.then(|| (end, ValueProblem::LooksLikeRadians { value, degrees: rounded_degrees(value) }))
        }
    }
}

/// The slip an `alpha`, `theta` or `rpy` angle written in `angles` looks like, if any.
fn angle_slip(value: f64, angles: Angles) -> Option<ValueProblem> {
    match angles {
        Angles::Radians => degrees_in_radians(value).or_else(|| near_right_angle(value)),
        Angles::Degrees => radians_in_degrees(value),
    }
}

/// Checks a description and builds its chain; `None` when `found` holds a problem (those of
/// reading it, and those found here).
pub(super) fn chain(description: &Description, found: &Findings) -> Option<Chain> {
    let check = Check { found, row: None };
    let name = description.name.as_ref().and_then(|name| check.name(name));
    let gravity = match &description.gravity {
        Ok(Some(gravity)) => check.array::<3>(gravity, "gravity", Measure::Acceleration),
        Ok(None) => Some(DEFAULT_GRAVITY),
        Err(Reported) => None,
    };
    let joints = description.joints.as_ref().ok()?;
    // Problems about a row name its joint from here on, where its name is one.
    let names = joints.iter().map(|joint| {
        let name = joint.as_ref()?.name.as_ref()?;
        label_problem(&name.value).is_none().then(|| name.value.clone())
    });
    found.name_rows(names.collect());
    if joints.is_empty() {
        check.chain_problem(None, ChainProblem::NoRows);
    }
    if let Some(Some(row)) = joints.get(MAX_ROWS) {
        check.chain_problem(row.span.clone(), ChainProblem::TooLong { rows: joints.len(), max: MAX_ROWS });
    }
    // The convention places DH rows; a file whose rows give no DH parameter needs none (a row
    // of zeros is the joint about z in either convention).
    let has_dh_rows = joints
        .iter()
        .flatten()
        .any(|joint| [&joint.a, &joint.alpha, &joint.d, &joint.theta].iter().any(|x| x.is_some()));
    let convention = match description.convention {
        Ok(Some(convention)) => Some(convention),
        Ok(None) if !has_dh_rows => Some(Convention::Modified),
        Ok(None) => {
            found.add(None, None, "convention", ProblemKind::Field(FieldProblem::Missing));
            None
        }
        Err(Reported) => None,
    };
    let rows: Vec<Option<Row>> = joints
        .iter()
        .enumerate()
        .map(|(index, joint)| {
            let check = Check { row: Some(index), ..check };
            joint.as_ref().and_then(|joint| check.row(joint, description.angles, convention))
        })
        .collect();
    for (index, joint) in joints.iter().enumerate() {
        let Some(joint) = joint else { continue };
        for (name, field, of) in [(&joint.name, "name", "joint"), (&joint.link_name, "link_name", "link")] {
            let Some(name) = name else { continue };
            let same = |other: &Option<Joint>| {
                other
                    .as_ref()
                    .and_then(|other| if of == "joint" { other.name.as_ref() } else { other.link_name.as_ref() })
                    .is_some_and(|other| other.value == name.value)
            };
            if let Some(first) = joints[..index].iter().position(same) {
                let check = Check { row: Some(index), ..check };
                check.reject::<()>(name.span(), field, ValueProblem::NameTaken { of, row: first + 1 });
            }
        }
    }
    // The chain as a whole is checked only when every row is readable and valid: the joint
    // count, planarity and the mass matrix need all of them.
    if !found.is_empty() {
        return None;
    }
    let mut chain = Chain {
        name: name?,
        convention: convention?,
        gravity: gravity?,
        rows: rows.into_iter().collect::<Option<_>>()?,
        api: Api::Planar,
    };
    match whole_chain_problem(&mut chain, description.api) {
        None => {
            if matches!(description.gravity, Ok(None)) {
                check.default_gravity(&chain, description.name.as_ref().and_then(Spanned::span));
            }
            Some(chain)
        }
        Some((row, problem)) => {
            let span = row.and_then(|row| joints[row].as_ref()).and_then(|joint| joint.span.clone());
            Check {
                row: row.filter(|_| matches!(problem, ChainProblem::MovesNoInertia | ChainProblem::NotPlanar { .. })),
                ..check
            }
            .chain_problem(span, problem);
            None
        }
    }
}

/// What is wrong with a chain of valid rows, if anything, and the row it points at: the first
/// of too few or too many joint variables, a joint out of the plane, a joint that moves no
/// inertia (checked in that order: each check assumes the ones before passed).
///
/// Also settles the chain's [`Api`]: the one `requested`, or planar when the chain moves in the
/// base x–y plane and spatial when it does not; a planar API for a chain that is not planar is
/// a problem.
pub(super) fn whole_chain_problem(chain: &mut Chain, requested: Option<Api>) -> Option<(Option<usize>, ChainProblem)> {
    let row_of_joint = |chain: &Chain, joint| chain.joint_indices().iter().position(|&j| j == Some(joint)).unwrap_or(0);
    if chain.dof() == 0 {
        return Some((None, ChainProblem::NoJointVariable));
    }
    if chain.dof() > MAX_JOINTS {
        return Some((
            Some(row_of_joint(chain, MAX_JOINTS)),
            ChainProblem::TooManyJoints { joints: chain.dof(), max: MAX_JOINTS },
        ));
    }
    chain.api = match (check_planar(chain), requested) {
        (Err(not_planar), Some(Api::Planar)) => {
            let problem = ChainProblem::NotPlanar {
                kind: not_planar.kind,
                axis: not_planar.axis,
                reason: format!("{}; {}", not_planar.reason, not_planar.advice),
            };
            return Some((Some(not_planar.row), problem));
        }
        (Err(_), None) | (_, Some(Api::Spatial)) => Api::Spatial,
        (Ok(()), None | Some(Api::Planar)) => Api::Planar,
    };
    first_joint_without_inertia(chain).map(|joint| (Some(row_of_joint(chain, joint)), ChainProblem::MovesNoInertia))
}

/// The first joint whose LDLᵀ pivot of `M(q)` vanishes at q = 0 or at a generic configuration:
/// it moves no mass or inertia that the joints before it do not already move, so `M` is
/// singular and forward dynamics undefined.
fn first_joint_without_inertia(chain: &Chain) -> Option<usize> {
    let n = chain.dof();
    let generic: Vec<f64> = (0..n).map(|j| 0.3 + 0.71 * j as f64).collect();
    [vec![0.0; n], generic].iter().find_map(|q| {
        let m = eomgen_runtime::reference::mass_matrix(chain, q);
        let scale = (0..n).map(|j| m[(j, j)].abs()).fold(f64::MIN_POSITIVE, f64::max);
        let mut l = vec![vec![0.0; n]; n];
        let mut d = vec![0.0; n];
        for j in 0..n {
            d[j] = m[(j, j)] - (0..j).map(|k| l[j][k] * l[j][k] * d[k]).sum::<f64>();
            if d[j] <= 1e-12 * scale {
                return Some(j);
            }
            for i in j + 1..n {
                l[i][j] = (m[(i, j)] - (0..j).map(|k| l[i][k] * l[j][k] * d[k]).sum::<f64>()) / d[j];
            }
        }
        None
    })
}

/// The context of the checks: where problems go, and the row being checked.
#[derive(Clone, Copy)]
struct Check<'a> {
    found: &'a Findings,
    row: Option<usize>,
}

impl Check<'_> {
    /// Records a value problem of `field` at `span`; nothing to return.
    fn reject<T>(&self, span: Option<Range<usize>>, field: &str, problem: ValueProblem) -> Option<T> {
        self.found.add(span, self.row, field, ProblemKind::Value(problem));
        None
    }

    /// A problem of a body's mass properties: when the problem is one that `"warn"` and
    /// `"accept"` take ([`ValueProblem::is_accepted_by_warn`]), a warning with `Warn` and an
    /// accepted finding with `Accept`; otherwise rejected.
    fn inconsistent(
        &self,
        check: InertiaCheck,
        span: Option<Range<usize>>,
        field: &str,
        problem: ValueProblem,
    ) -> Option<()> {
        match verdict(check, &problem) {
            Verdict::Warn => self.found.warn(span, self.row, field, ProblemKind::Value(problem)),
            Verdict::Accept => self.found.accept(span, self.row, field, ProblemKind::Value(problem)),
            Verdict::Reject => return self.reject(span, field, problem),
        }
        Some(())
    }

    fn chain_problem(&self, span: Option<Range<usize>>, problem: ChainProblem) {
        self.found.add(span, self.row, "", ProblemKind::Chain(problem));
    }

    /// Warns, at `span` (the `name`), that `chain`, which took the default gravity, is spatial,
    /// when it is and has a mass for gravity to act on. Says why it is spatial: the first row out
    /// of the base x–y plane, if any (`api = "spatial"` otherwise).
    fn default_gravity(&self, chain: &Chain, span: Option<Range<usize>>) {
        let has_mass = chain.rows.iter().any(|row| row.link.is_some_and(|link| link.mass > 0.0));
        if chain.api == Api::Spatial && has_mass {
            let out_of_plane = check_planar(chain).err().map(|not_planar| not_planar.row);
            let problem = ChainProblem::DefaultGravity { gravity: chain.gravity, out_of_plane };
            self.found.warn(span, None, "", ProblemKind::Chain(problem));
        }
    }

    /// An `alpha` or `theta` in `angles`, zero when absent; one that looks like a slip
    /// ([`degrees_in_radians`], [`near_right_angle`] in radians, [`radians_in_degrees`] in
    /// degrees) is warned about, and taken as written.
    fn angle(&self, number: &Option<Number>, field: &str, angles: Angles) -> Option<f64> {
        let value = self.optional(number, field, Measure::Angle(angles))?;
        if let Some(number) = number
            && let Some(problem) = angle_slip(number.value, angles)
        {
            self.found.warn(number.span(), self.row, field, ProblemKind::Value(problem));
        }
        Some(value)
    }

    /// A finite number within its measure's bound, in SI units.
    fn number(&self, number: &Number, field: &str, measure: Measure) -> Option<f64> {
        let value = number.value;
        if !value.is_finite() {
            return self.reject(number.span(), field, ValueProblem::NotFinite(value));
        }
        let (bound, unit) = measure.bound();
        if value.abs() > bound {
            return self.reject(number.span(), field, ValueProblem::TooLarge { value, bound, unit });
        }
        Some(measure.to_si(value))
    }

    /// An optional number, zero when absent.
    fn optional(&self, number: &Option<Number>, field: &str, measure: Measure) -> Option<f64> {
        number.as_ref().map_or(Some(0.0), |number| self.number(number, field, measure))
    }

    /// A number that must not be negative, zero when absent.
    fn non_negative(&self, number: &Option<Number>, field: &str) -> Option<f64> {
        let value = self.optional(number, field, Measure::Coefficient)?;
        match (number, coefficient_problem(value)) {
            (Some(number), Some(problem)) => self.reject(number.span(), field, problem),
            _ => Some(value),
        }
    }

    /// An array of exactly `N` numbers. One problem per field: the first bad entry.
    fn array<const N: usize>(&self, array: &Numbers, field: &str, measure: Measure) -> Option<[f64; N]> {
        let numbers = &array.value;
        if numbers.len() != N {
            let problem = ValueProblem::WrongLength { expected: N, found: numbers.len() };
            return self.reject(array.span(), field, problem);
        }
        let mut values = [0.0; N];
        for (value, number) in values.iter_mut().zip(numbers) {
            *value = self.number(number, field, measure)?;
        }
        Some(values)
    }

    fn name(&self, name: &Spanned<String>) -> Option<String> {
        match name_problem(&name.value) {
            None => Some(name.value.clone()),
            Some(reason) => {
                let suggestion = suggest_name(&name.value);
                self.reject(name.span(), "name", ValueProblem::BadName { reason, suggestion })
            }
        }
    }

    /// A joint's or a link's name, if it is one ([`label_problem`]).
    fn label(&self, name: &Spanned<String>, field: &str) -> Option<String> {
        match label_problem(&name.value) {
            None => Some(name.value.clone()),
            Some(reason) => self.reject(name.span(), field, ValueProblem::BadLabel { reason }),
        }
    }

    /// The row `joint`; `convention` is needed only for a shaped link's default centre of mass.
    fn row(&self, joint: &Joint, angles: Angles, convention: Option<Convention>) -> Option<Row> {
        let placement = if joint.origin.is_some() || joint.axis.is_some() {
            self.origin(joint, angles)
        } else {
            self.dh(joint, angles)
        };
        // An origin row's frame is on its joint, as a modified DH row's is: a shaped link's
        // default centre of mass is where the modified convention puts it.
        let convention = match placement {
            Some(Placement::Origin(_)) => Some(Convention::Modified),
            Some(Placement::Dh(_)) | None => convention,
        };
        let limits_measure = limits_measure(joint.kind, angles);
        // A fixed row's limits, friction and armature are wrong whatever their values.
        let (limits, friction, armature, max_velocity, max_effort) = if joint.kind == Some(JointKind::Fixed) {
            let nothing = self.nothing_moves(joint);
            (
                nothing.then_some(None),
                nothing.then(Friction::default),
                nothing.then_some(0.0),
                nothing.then_some(None),
                nothing.then_some(None),
            )
        } else {
            (
                self.limits(&joint.limits, limits_measure, matches!(joint.kind, Some(JointKind::Helical { .. }))),
                self.friction(&joint.friction),
                self.non_negative(&joint.armature, "armature"),
                self.rate_limit(&joint.max_velocity, "max_velocity"),
                self.rate_limit(&joint.max_effort, "max_effort"),
            )
        };
        let link = match &joint.link {
            None => Some((None, None)),
            Some(link) => self.link(link, convention),
        };
        let names = [(&joint.name, "name"), (&joint.link_name, "link_name")].map(|(name, field)| match name {
            Some(name) => self.label(name, field).map(Some),
            None => Some(None),
        });
        let [name, link_name] = names;
        let kind = self.kind(joint);
        let (link, shape) = link?;
        let (kind, placement) = (kind?, placement?);
        Some(Row {
            kind,
            placement,
            limits: limits?,
            friction: friction?,
            armature: armature?,
            max_velocity: max_velocity?,
            max_effort: max_effort?,
            link,
            shape,
            name: name?,
            link_name: link_name?,
        })
    }

    /// `max_velocity` or `max_effort`, if given: a positive number.
    fn rate_limit(&self, number: &Option<Number>, field: &str) -> Option<Option<f64>> {
        if number.is_none() {
            return Some(None);
        }
        match (number, self.non_negative(number, field)?) {
            (Some(number), value) if value == 0.0 => {
                self.reject(number.span(), field, ValueProblem::NotPositive(value))
            }
            (_, value) => Some(Some(value)),
        }
    }

    /// The row's joint kind, a helical joint's with its `pitch` (m/rad, whatever `angles` says):
    /// finite and not zero. A `pitch` on a row of another kind is rejected.
    fn kind(&self, joint: &Joint) -> Option<JointKind> {
        match (joint.kind?, &joint.pitch) {
            (JointKind::Helical { .. }, pitch) => {
                // A missing pitch was reported where the row was read.
                let pitch = pitch.as_ref()?;
                let value = self.number(pitch, "pitch", Measure::Length)?;
                if value == 0.0 {
                    return self.reject(pitch.span(), "pitch", ValueProblem::ZeroPitch);
                }
                Some(JointKind::Helical { pitch: value })
            }
            (_, Some(pitch)) => self.reject(pitch.span(), "pitch", ValueProblem::PitchWithoutScrew),
            (kind, None) => Some(kind),
        }
    }

    /// A row's DH parameters, each zero when absent.
    fn dh(&self, joint: &Joint, angles: Angles) -> Option<Placement> {
        let a = self.optional(&joint.a, "a", Measure::Length);
        let alpha = self.angle(&joint.alpha, "alpha", angles);
        let d = self.optional(&joint.d, "d", Measure::Length);
        let theta = self.angle(&joint.theta, "theta", angles);
        Some(Placement::Dh(Dh { a: a?, alpha: alpha?, d: d?, theta: theta? }))
    }

    /// A row's `origin = { xyz, rpy }` (zeros when absent; `rpy` in `angles`) and `axis`
    /// (`[0, 0, 1]` when absent, normalised), with no DH parameter beside them and no axis on a
    /// fixed row.
    fn origin(&self, joint: &Joint, angles: Angles) -> Option<Placement> {
        let mut fine = true;
        for (number, field) in [(&joint.a, "a"), (&joint.alpha, "alpha"), (&joint.d, "d"), (&joint.theta, "theta")] {
            if let Some(number) = number {
                fine = false;
                self.reject::<()>(number.span(), field, ValueProblem::DhWithOrigin);
            }
        }
        let origin = joint.origin.as_ref();
        let xyz = origin.and_then(|origin| origin.xyz.as_ref());
        let rpy = origin.and_then(|origin| origin.rpy.as_ref());
        let xyz = xyz.map_or(Some([0.0; 3]), |xyz| self.array::<3>(xyz, "origin.xyz", Measure::Length));
        let rpy = rpy.map_or(Some([0.0; 3]), |rpy| {
            let values = self.array::<3>(rpy, "origin.rpy", Measure::Angle(angles))?;
            // Warned of as `alpha` and `theta` are.
            for number in &rpy.value {
                if let Some(problem) = angle_slip(number.value, angles) {
                    self.found.warn(number.span(), self.row, "origin.rpy", ProblemKind::Value(problem));
                }
            }
            Some(values)
        });
        let axis = match (&joint.axis, joint.kind) {
            (None, _) => Some([0.0, 0.0, 1.0]),
            (Some(axis), Some(JointKind::Fixed)) => self.reject(axis.span(), "axis", ValueProblem::NotOnFixedRow),
            (Some(axis), _) => self.axis(axis),
        };
        let origin = Origin { xyz: xyz?, rpy: rpy?, axis: axis? };
        fine.then_some(Placement::Origin(origin))
    }

    /// A joint axis, normalised; a zero one is rejected.
    fn axis(&self, axis: &Numbers) -> Option<[f64; 3]> {
        let vector = self.array::<3>(axis, "axis", Measure::Coefficient)?;
        unit_axis(vector).or_else(|| self.reject(axis.span(), "axis", ValueProblem::ZeroAxis))
    }

    /// `limits = [lower, upper]`, if given; an angle range that reads as the other unit is warned
    /// about ([`range_slip`]), but not a helical joint's (`screw`), whose range is often many
    /// turns.
    fn limits(&self, limits: &Option<Numbers>, measure: Measure, screw: bool) -> Option<Option<[f64; 2]>> {
        let Some(limits) = limits else { return Some(None) };
        let [lower, upper] = self.array::<2>(limits, "limits", measure)?;
        let range = match range(lower, upper) {
            Ok(range) => range,
            Err(problem) => return self.reject(limits.span(), "limits", problem),
        };
        if screw {
            return Some(range);
        }
        if let (Measure::Angle(angles), [first, second]) = (measure, limits.value.as_slice())
            && let Some((end, problem)) = range_slip([first.value, second.value], angles)
        {
            self.found.warn([first, second][end].span(), self.row, "limits", ProblemKind::Value(problem));
        }
        Some(range)
    }

    fn friction(&self, friction: &Option<format::Friction>) -> Option<Friction> {
        let Some(friction) = friction else { return Some(Friction::default()) };
        let viscous = self.non_negative(&friction.viscous, "friction.viscous");
        let coulomb = self.non_negative(&friction.coulomb, "friction.coulomb");
        Some(Friction { viscous: viscous?, coulomb: coulomb? })
    }

    /// A fixed row has no joint variable, so nothing may describe its motion: records each of
    /// `limits`, `friction` and `armature` that is there; whether none is.
    fn nothing_moves(&self, joint: &Joint) -> bool {
        let on_fixed = |span, field| self.reject::<()>(span, field, ValueProblem::NotOnFixedRow);
        if let Some(limits) = &joint.limits {
            on_fixed(limits.span(), "limits");
        }
        if let Some(friction) = &joint.friction {
            let coefficient = [(&friction.viscous, "friction.viscous"), (&friction.coulomb, "friction.coulomb")]
                .into_iter()
                .find_map(|(number, field)| number.as_ref().map(|number| (number.span(), field)));
            let (span, field) = coefficient.unwrap_or((friction.span.clone(), "friction"));
            on_fixed(span, field);
        }
        if let Some(armature) = &joint.armature {
            on_fixed(armature.span(), "armature");
        }
        for (number, field) in [(&joint.max_velocity, "max_velocity"), (&joint.max_effort, "max_effort")] {
            if let Some(number) = number {
                on_fixed(number.span(), field);
            }
        }
        joint.limits.is_none()
            && joint.friction.is_none()
            && joint.armature.is_none()
            && joint.max_velocity.is_none()
            && joint.max_effort.is_none()
    }

    /// The body of a row (`None` for a zero mass with zero inertia) and the solid it is made of,
    /// if it is given by one.
    fn link(
        &self,
        link: &format::Link,
        convention: Option<Convention>,
    ) -> Option<(Option<MassProperties>, Option<Placed>)> {
        match link {
            format::Link::Given { mass, com, inertia, density, check } => {
                let body = self.given_link(mass, com, inertia, *check);
                match density {
                    Some(density) => self.reject(density.span(), "link.density", ValueProblem::DensityWithoutShape),
                    None => body.map(|body| (body, None)),
                }
            }
            format::Link::Shaped { solid, amount, com, inertia, check } => {
                let shape = self.shape(solid);
                let mass = match amount {
                    format::Amount::Both { density } => {
                        self.reject(density.span(), "link.density", ValueProblem::MassAndDensity)
                    }
                    format::Amount::Mass(mass) => self.mass(mass),
                    format::Amount::Density(density) => shape.as_ref().and_then(|shape| self.filled(shape, density)),
                };
                let com = match com {
                    Some(com) => self.array::<3>(com, "link.com", Measure::Length),
                    None => shape.as_ref().zip(convention).map(|(shape, convention)| default_com(shape, convention)),
                };
                if let Some(inertia) = inertia {
                    return self.reject(inertia.span(), "link.inertia", ValueProblem::InertiaWithShape);
                }
                if let Some(check) = check {
                    return self.reject(check.span(), "link.inertia_check", ValueProblem::InertiaCheckWithShape);
                }
                let (shape, mass, com) = (shape?, mass?, com?);
                Some(((mass != 0.0).then(|| shape.body(mass, com)), Some(Placed { shape, centroid: com })))
            }
        }
    }

    /// The mass of `shape` filled with `density`.
    fn filled(&self, shape: &Shape, density: &Number) -> Option<f64> {
        if let Shape::Rod { .. } = shape {
            return self.reject(density.span(), "link.density", ValueProblem::RodHasNoVolume);
        }
        let value = self.number(density, "link.density", Measure::Density)?;
        self.positive(density, value, "link.density")?;
        Some(shape.mass_for_density(value))
    }

    /// A body given by its mass properties; `Some(None)` for a zero mass with zero inertia. With
    /// `InertiaCheck::Warn` or `Accept`, a body inconsistent as published is kept (a zero mass
    /// with inertia becomes a massless body with that inertia) and its problems are warnings, or
    /// accepted findings.
    fn given_link(
        &self,
        mass: &Number,
        com: &Numbers,
        inertia: &Numbers,
        check: InertiaCheck,
    ) -> Option<Option<MassProperties>> {
        let mass_value = self.number(mass, "link.mass", Measure::Mass);
        let com = self.array::<3>(com, "link.com", Measure::Length);
        let inertia_values = self.array::<6>(inertia, "link.inertia", Measure::Inertia);
        // The mass and the inertia are judged together, whatever the centre of mass.
        let (mass_value, inertia_values) = (mass_value?, inertia_values?);
        if mass_value < 0.0 {
            return self.reject(mass.span(), "link.mass", ValueProblem::NegativeMass(mass_value));
        }
        if mass_value == 0.0 {
            if inertia_values.iter().all(|&entry| entry == 0.0) {
                return com.map(|_| None);
            }
            self.inconsistent(check, mass.span(), "link.mass", ValueProblem::ZeroMassWithInertia)?;
        }
        if let Some(problem) = inertia_problem(&inertia_values) {
            self.inconsistent(check, inertia.span(), "link.inertia", problem)?;
        }
        Some(Some(MassProperties { mass: mass_value, com: com?, inertia: inertia_values }))
    }

    /// A mass that is finite, within bounds and not negative.
    fn mass(&self, mass: &Number) -> Option<f64> {
        let value = self.number(mass, "link.mass", Measure::Mass)?;
        if value < 0.0 {
            return self.reject(mass.span(), "link.mass", ValueProblem::NegativeMass(value));
        }
        Some(value)
    }

    /// `value` (read from `number`) must be positive.
    fn positive(&self, number: &Number, value: f64, field: &str) -> Option<()> {
        if value > 0.0 { Some(()) } else { self.reject(number.span(), field, ValueProblem::NotPositive(value)) }
    }

    /// `N` positive lengths.
    fn dimensions<const N: usize>(&self, array: &Numbers, field: &str) -> Option<[f64; N]> {
        let values = self.array::<N>(array, field, Measure::Length)?;
        for (value, number) in values.iter().zip(&array.value) {
            self.positive(number, *value, field)?;
        }
        Some(values)
    }

    /// A solid with positive dimensions, and a tube with a hole.
    fn shape(&self, solid: &Solid) -> Option<Shape> {
        Some(match solid {
            Solid::Box(dimensions) => {
                let [length, width, height] = self.dimensions(dimensions, "link.shape.box")?;
                Shape::Box { length, width, height }
            }
            Solid::Tube(dimensions) => {
                let field = "link.shape.tube";
                let [length, width, height, wall] = self.dimensions(dimensions, field)?;
                if 2.0 * wall >= width.min(height) {
                    let problem = ValueProblem::WallTooThick { wall, width, height };
                    return self.reject(dimensions.value[3].span(), field, problem);
                }
                Shape::Tube { length, width, height, wall }
            }
            Solid::Cylinder(dimensions) => {
                let [length, radius] = self.dimensions(dimensions, "link.shape.cylinder")?;
                Shape::Cylinder { length, radius }
            }
            Solid::Rod(length) => {
                let value = self.number(length, "link.shape.rod", Measure::Length)?;
                self.positive(length, value, "link.shape.rod")?;
                Shape::Rod { length: value }
            }
        })
    }
}

/// Where a shape's centroid is when `com` is not given: the middle of a link that reaches from
/// the row's joint along x, `[−length/2, 0, 0]` in the standard convention (the row's frame is
/// at the link's far end), `[+length/2, 0, 0]` in the modified one (the frame is on the joint).
fn default_com(shape: &Shape, convention: Convention) -> [f64; 3] {
    let half = shape.length() / 2.0;
    match convention {
        Convention::Standard => [-half, 0.0, 0.0],
        Convention::Modified => [half, 0.0, 0.0],
    }
}

/// Why an inertia `[ixx, iyy, izz, ixy, ixz, iyz]` (about the centre of mass) cannot be a
/// rigid body's: a negative principal moment, or a moment larger than the sum of the other two.
pub(super) fn inertia_problem(inertia: &[f64; 6]) -> Option<ValueProblem> {
    let [ixx, iyy, izz, ixy, ixz, iyz] = *inertia;
    let tensor = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    let mut moments: [f64; 3] = tensor.symmetric_eigenvalues().into();
    moments.sort_by(f64::total_cmp);
    let [smallest, middle, largest] = moments;
    let tolerance = INERTIA_TOLERANCE * largest.abs().max(smallest.abs());
    if smallest < -tolerance {
        Some(ValueProblem::InertiaNotPositive { moments })
    } else if smallest + middle < largest - tolerance {
        Some(ValueProblem::InertiaTriangle { moments })
    } else {
        None
    }
}

/// Rust keywords (strict, reserved and edition-dependent, up to 2024) and the standard crates a
/// module of that name would shadow.
const RESERVED: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern", "false", "fn",
    "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return", "self",
    "static", "struct", "super", "trait", "true", "try", "type", "unsafe", "use", "where", "while", "abstract",
    "become", "box", "do", "final", "macro", "override", "priv", "typeof", "unsized", "virtual", "yield", "std",
    "core", "alloc",
];

/// The longest name a joint or a link may have, in characters.
pub const MAX_LABEL_LEN: usize = 128;

/// Why `name` cannot name a joint or a link, if it cannot: the generated module lists the names
/// in string constants and writes them in doc comments and messages, so they are one line of
/// printable text without backticks. Every reader checks its names here.
pub(super) fn label_problem(name: &str) -> Option<&'static str> {
    Some(if name.trim().is_empty() {
        "a name is not empty or blank"
    } else if name.chars().any(char::is_control) {
        "a name holds no control characters (line breaks, tabs)"
    } else if name.contains('`') {
        "a name holds no backticks"
    } else if name.chars().count() > MAX_LABEL_LEN {
        "a name may have at most 128 characters"
    } else {
        return None;
    })
}

/// Why `name` cannot be the generated module's name, if it cannot.
pub(super) fn name_problem(name: &str) -> Option<&'static str> {
    let Some(first) = name.chars().next() else {
        return Some("the name is empty");
    };
    Some(if name.chars().any(|c| c.is_ascii_uppercase()) {
        "a module name is snake_case: no uppercase letters"
    } else if !first.is_ascii_lowercase() {
        "a module name must start with a lowercase letter"
    } else if !name.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_') {
        "a module name holds only lowercase letters, digits and `_`"
    } else if RESERVED.contains(&name) {
        "this is a Rust keyword or a standard crate's name"
    } else if name.len() > MAX_NAME_LEN {
        "a module name may have at most 64 characters"
    } else {
        return None;
    })
}

/// A valid name close to `name`, if one is easy to make.
pub(super) fn suggest_name(name: &str) -> Option<String> {
    let mut snake = String::new();
    let mut previous: Option<char> = None;
    for c in name.chars() {
        if c.is_ascii_uppercase() {
            if previous.is_some_and(|p| p.is_ascii_lowercase() || p.is_ascii_digit()) {
                snake.push('_');
            }
            snake.push(c.to_ascii_lowercase());
        } else if c.is_ascii_alphanumeric() {
            snake.push(c);
        } else if !snake.ends_with('_') {
            snake.push('_');
        }
        previous = Some(c);
    }
    let mut snake = snake.trim_matches('_').to_owned();
    snake.truncate(MAX_NAME_LEN);
    if snake.is_empty() {
        return None;
    }
    if !snake.starts_with(|c: char| c.is_ascii_lowercase()) {
        snake = format!("robot_{snake}");
    }
    if RESERVED.contains(&snake.as_str()) {
        snake.push_str("_robot");
    }
    (name_problem(&snake).is_none() && snake != name).then_some(snake)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snaps_to_multiples_of_a_right_angle() {
        assert_eq!(snap(90.0 * (PI / 180.0)).to_bits(), FRAC_PI_2.to_bits());
        assert_eq!(snap(-90.0 * (PI / 180.0)).to_bits(), (-FRAC_PI_2).to_bits());
        assert_eq!(snap(180.0 * (PI / 180.0)).to_bits(), PI.to_bits());
        assert_eq!(snap(270.0 * (PI / 180.0)).to_bits(), (3.0 * FRAC_PI_2).to_bits());
        assert_eq!(snap(-0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(snap(3.0), 3.0);
        assert_eq!(snap(FRAC_PI_2 + 1e-8), FRAC_PI_2 + 1e-8);
        assert_eq!(snap(FRAC_PI_2 - 4.9e-12).to_bits(), FRAC_PI_2.to_bits());
    }

    #[test]
    fn inertia_checks() {
        // Thin rod along x: [0, I, I] is the limit case of the triangle inequality.
        assert_eq!(inertia_problem(&[0.0, 2.5e-5, 2.5e-5, 0.0, 0.0, 0.0]), None);
        assert_eq!(inertia_problem(&[1.0, 1.0, 1.0, 0.0, 0.0, 0.0]), None);
        assert_eq!(inertia_problem(&[0.0; 6]), None);
        assert!(matches!(inertia_problem(&[1.0, 1.0, 3.0, 0.0, 0.0, 0.0]), Some(ValueProblem::InertiaTriangle { .. })));
        assert!(matches!(
            inertia_problem(&[1.0, 1.0, 1.0, 2.0, 0.0, 0.0]),
            Some(ValueProblem::InertiaNotPositive { .. })
        ));
    }

    #[test]
    fn names() {
        assert_eq!(name_problem("paper_2dof"), None);
        assert!(name_problem("Paper").is_some());
        assert!(name_problem("2dof").is_some());
        assert!(name_problem("_arm").is_some());
        assert!(name_problem("arm-2").is_some());
        assert!(name_problem("type").is_some());
        assert!(name_problem("").is_some());
        assert!(name_problem(&"a".repeat(65)).is_some());
        assert_eq!(suggest_name("PaperArm").as_deref(), Some("paper_arm"));
        assert_eq!(suggest_name("2dof").as_deref(), Some("robot_2dof"));
        assert_eq!(suggest_name("type").as_deref(), Some("type_robot"));
        assert_eq!(suggest_name("my-arm").as_deref(), Some("my_arm"));
    }
}
