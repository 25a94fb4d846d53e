//! A chain's DH table, derived from its joint axes (`eomgen import --dh`): the modified (Craig)
//! convention's frames put on the axes as the textbook does, each row's four parameters read off
//! the frames, the bodies carried into them.
//!
//! Frame `i` has its z axis on joint `i`'s axis (its direction kept, so `q` turns the same way)
//! and its x axis along the common normal to the next axis (of its two directions, the one nearer
//! the description's own frame's x, so that frames that are DH frames already are kept), its
//! origin where that normal meets axis `i`; for parallel axes the normal through the previous frame's origin is taken, for
//! coincident ones the previous x axis (so that `d` and `θ` are zero where they can be). The last
//! frame's origin is where the previous x axis meets its axis (`d = 0`), its x axis the tool
//! frame's where that lies across the axis. Row `i` is then
//! `Rx(α) Tx(a) Rz(θ) Tz(d)` from frame `i − 1` to frame `i`; the base frame is the chain's, so
//! the first row is a DH row only when joint 1's axis lies across the base's x axis, and the
//! tool frame is a fixed row after the last joint, a DH row where it can be one. A row that
//! cannot be one is written as an origin row, and named.

use eomgen_runtime::chain::{Chain, Convention, Dh, Factor, JointKind, Origin, Placement, Row, Variable};

use super::validate::snap;
use crate::model::frames::{JointFrames, Rigid};

/// How far (relative) a placement may be from a DH row's to be written as one.
const TOLERANCE: f64 = 1e-10;

/// A chain rewritten as a modified DH table.
pub struct DhTable {
    /// The chain: its joint rows and a tool row, in the modified convention.
    pub chain: Chain,
    /// The rows (0-based) written by `origin` because no DH row places them.
    pub not_dh: Vec<usize>,
}

/// `chain` as a modified DH table ([`DhTable`]): the same joints, bodies, tool frame, friction,
/// armature and limits, in the frames the convention puts on its axes.
pub fn dh_table(chain: &Chain) -> DhTable {
    let frames = JointFrames::from_rows(chain);
    // Each joint frame in the base frame at q = 0 (its variable at its offset).
    let mut joint_frames = Vec::with_capacity(frames.dof());
    let mut at = Rigid::IDENTITY;
    for joint in &frames.joints {
        // A helical joint at `q = 0` has not advanced: only its angle's offset places it.
        let motion = match joint.joint.variable() {
            Variable::Angle | Variable::Screw { .. } => Factor::RotZ(joint.offset),
            Variable::Displacement => Factor::TransZ(joint.offset),
        };
        at = at.then(&joint.placement).then(&Rigid::from(motion));
        joint_frames.push(at);
    }
    let tool = frames.tool();
    let tool_in_base = match tool.on {
        Some(j) => joint_frames[j].then(&tool.placement),
        None => tool.placement,
    };
    let mut rows = Vec::with_capacity(frames.dof() + 2);
    let mut not_dh = Vec::new();
    let mut push = |row: Row, rows: &mut Vec<Row>, placement: &Rigid| {
        let (placement, is_dh) = row_placement(placement);
        if !is_dh {
            not_dh.push(rows.len());
        }
        rows.push(Row { placement, ..row });
    };
    if let Some(body) = frames.base_body {
        // The bodies before the first joint never move; a fixed row of zeros keeps them.
        rows.push(Row { link: Some(body), ..Row::new(JointKind::Fixed, Dh::default()) });
    }
    let mut previous = Rigid::IDENTITY;
    let joint_rows = chain.joints().map(|joint| joint.row);
    for (j, (joint, row)) in frames.joints.iter().zip(joint_rows).enumerate() {
        let next_axis = joint_frames.get(j + 1).map(axis_line);
        let frame = dh_frame(&joint_frames[j], &previous, next_axis, &tool_in_base);
        // The joint frame in the DH frame differs by a turn about z and a shift along it.
        let offset = frame.inverse().then(&joint_frames[j]);
        let dh_row = Row {
            kind: row.kind,
            placement: Placement::Dh(Dh::default()),
            limits: row.limits,
            friction: joint.friction,
            armature: joint.armature,
            max_velocity: row.max_velocity,
            max_effort: row.max_effort,
            link: joint.body.map(|body| offset.carry(&body)),
            shape: None,
            name: row.name.clone(),
            link_name: row.link_name.clone(),
        };
        push(dh_row, &mut rows, &previous.inverse().then(&frame));
        previous = frame;
    }
    let tool_row = previous.inverse().then(&tool_in_base);
    if tool_row != Rigid::IDENTITY {
        // The tool frame is the last row's: a fixed last row (a flange) keeps its names.
        let last = chain.rows.last().filter(|row| row.kind == JointKind::Fixed);
        let names = last.map(|row| (row.name.clone(), row.link_name.clone())).unwrap_or_default();
        let tool = Row { name: names.0, link_name: names.1, ..Row::new(JointKind::Fixed, Dh::default()) };
        push(tool, &mut rows, &tool_row);
    }
    let chain = Chain { rows, convention: Convention::Modified, ..chain.clone() };
    DhTable { chain, not_dh }
}

/// A joint axis as a point on it and its unit direction, in the base frame.
fn axis_line(frame: &Rigid) -> ([f64; 3], [f64; 3]) {
    (frame.translation, column(&frame.rotation, 2))
}

/// Joint `joint`'s DH frame: z on its axis, x along the common normal to `next` (the next axis;
/// `None` for the last joint, whose x follows the tool's), after the frame `previous`.
fn dh_frame(joint: &Rigid, previous: &Rigid, next: Option<([f64; 3], [f64; 3])>, tool: &Rigid) -> Rigid {
    let (p, z) = axis_line(joint);
    let previous_origin = previous.translation;
    let previous_x = column(&previous.rotation, 0);
    // The point of this axis nearest `point`.
    let foot = |point: [f64; 3]| add(p, scale(z, dot(sub(point, p), z)));
    // `v` with its part along z taken out, made a unit vector; `None` when nothing is left.
    let across = |v: [f64; 3]| unit(sub(v, scale(z, dot(v, z))));
    let (origin, x) = match next {
        Some((p2, z2)) => {
            let normal = cross(z, z2);
            if norm(normal) > TOLERANCE {
                // Skew or intersecting: the common normal's foot on this axis.
                let w = sub(p, p2);
                let (b, d, e) = (dot(z, z2), dot(z, w), dot(z2, w));
                let t = (b * e - d) / (1.0 - b * b);
                let s = (e - b * d) / (1.0 - b * b);
                let (origin, far) = (add(p, scale(z, t)), add(p2, scale(z2, s)));
                let x = unit(sub(far, origin)).or_else(|| unit(normal)).unwrap_or(previous_x);
                (origin, x)
            } else {
                // Parallel: the normal through the previous origin's foot.
                let origin = foot(previous_origin);
                let x = across(sub(p2, origin)).or_else(|| across(previous_x)).unwrap_or(any_across(z));
                (origin, x)
            }
        }
        None => {
            // Where the previous x axis meets this one (d = 0), the tool's x where it lies across.
            let origin = foot(previous_origin);
            let x = across(column(&tool.rotation, 0)).or_else(|| across(previous_x)).unwrap_or(any_across(z));
            (origin, x)
        }
    };
    // Of the two directions of the normal, the one nearer the joint frame's own x axis: where the
    // description's frames are DH frames already (a URDF made from a DH table), they are kept.
    let x = if dot(x, column(&joint.rotation, 0)) < -TOLERANCE { scale(x, -1.0) } else { x };
    let y = cross(z, x);
    let rotation = std::array::from_fn(|i| [x[i], y[i], z[i]]);
    Rigid { rotation, translation: origin }
}

/// `placement` as a modified DH row, or as an origin row when it is none; whether it is one.
fn row_placement(placement: &Rigid) -> (Placement, bool) {
    match dh_of(placement) {
        Some(dh) => (Placement::Dh(dh), true),
        None => (Placement::Origin(origin_of(placement)), false),
    }
}

/// The DH parameters of `Rx(α) Tx(a) Rz(θ) Tz(d) = placement`, if it is such a product:
/// `R = Rx(α) Rz(θ)` (so `R₀₂ = 0`) and `t = (a, −sin α d, cos α d)`.
fn dh_of(placement: &Rigid) -> Option<Dh> {
    let (r, t) = (&placement.rotation, placement.translation);
    let alpha = snap((-r[1][2]).atan2(r[2][2]));
    let theta = snap((-r[0][1]).atan2(r[0][0]));
    let (ca, sa) = eomgen_runtime::chain::cos_sin_snapped(alpha);
    // `+ 0.0` turns −0 into +0.
    let dh = Dh { a: t[0] + 0.0, alpha, d: -sa * t[1] + ca * t[2] + 0.0, theta };
    let rebuilt = [Factor::RotX(alpha), Factor::TransX(dh.a), Factor::RotZ(theta), Factor::TransZ(dh.d)]
        .into_iter()
        .fold(Rigid::IDENTITY, |product, f| product.then(&Rigid::from(f)));
    let scale = 1.0 + norm(t);
    let close = (0..3).all(|i| {
        (rebuilt.translation[i] - t[i]).abs() <= TOLERANCE * scale
            && (0..3).all(|k| (rebuilt.rotation[i][k] - r[i][k]).abs() <= TOLERANCE)
    });
    close.then_some(dh)
}

/// `placement` as an origin row about z: its translation and its rotation's roll, pitch, yaw.
fn origin_of(placement: &Rigid) -> Origin {
    let r = &placement.rotation;
    let cos_pitch = r[0][0].hypot(r[1][0]);
    let pitch = (-r[2][0]).atan2(cos_pitch);
    let (roll, yaw) = if cos_pitch > TOLERANCE {
        (r[2][1].atan2(r[2][2]), r[1][0].atan2(r[0][0]))
    } else {
        // Pitch at ±π/2: only roll − yaw (or + yaw) is defined; yaw is taken as zero.
        ((-r[1][2]).atan2(r[1][1]), 0.0)
    };
    Origin { xyz: placement.translation, rpy: [roll, pitch, yaw].map(snap), ..Origin::default() }
}

/// Some unit vector across `z`.
fn any_across(z: [f64; 3]) -> [f64; 3] {
    let helper = if z[0].abs() < 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
    unit(cross(cross(z, helper), z)).unwrap_or([1.0, 0.0, 0.0])
}

fn column(m: &[[f64; 3]; 3], k: usize) -> [f64; 3] {
    [m[0][k], m[1][k], m[2][k]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|i| a[i] * b[i]).sum()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| a[i] + b[i])
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| a[i] - b[i])
}

fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    a.map(|x| x * s)
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// `a` made a unit vector; `None` when it is (nearly) zero.
fn unit(a: [f64; 3]) -> Option<[f64; 3]> {
    let length = norm(a);
    (length > TOLERANCE).then(|| a.map(|x| x / length))
}
