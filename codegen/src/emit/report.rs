//! Text summaries of a chain for people: the table at the top of every generated file (and of
//! `eomgen equations`), the overview `eomgen check` prints, and the number and letter formats
//! both use. The words come from `eomgen_runtime::chain` ([`Convention::name`],
//! [`Convention::formula`], [`JointKind::name`], [`JointKind::letter`]), so a summary never
//! spells a convention or a joint kind its own way.
//!
//! [`Convention::name`]: eomgen_runtime::chain::Convention::name
//! [`Convention::formula`]: eomgen_runtime::chain::Convention::formula
//! [`JointKind::name`]: eomgen_runtime::chain::JointKind::name
//! [`JointKind::letter`]: eomgen_runtime::chain::JointKind::letter

use std::fmt::Write;

use eomgen_runtime::chain::{Chain, Placement, Variable};

use crate::description::Reading;
use eomgen_runtime::reference::check_planar;

/// The chain's joints and DH table, as the generated file's header and `eomgen equations`
/// print them.
pub fn table(chain: &Chain) -> String {
    let [gx, gy, gz] = chain.gravity;
    let has_dh = chain.has_dh_rows();
    let placement = if has_dh {
        format!("{} DH: T = {}", chain.convention.name(), chain.convention.formula())
    } else {
        "rows placed as URDF joints".to_owned()
    };
    let mut text = format!(
        "Robot `{}`: {} joint variables ({}), {placement}.\nGravity [{gx}, {gy}, {gz}] m/s² in the base frame.\n\n",
        chain.name,
        chain.dof(),
        joint_letters(chain, true),
    );
    if has_dh {
        text.push_str("row  type       a (m)      alpha (rad)  d (m)      theta (rad)  mass (kg)  joint → link\n");
    }
    let mut origin_rows = Vec::new();
    for (i, row) in chain.rows.iter().enumerate() {
        let kind = row.kind.name();
        let mass = row.link.map_or("-".to_string(), |link| short_number(link.mass));
        let names = format!("{} → {}", chain.joint_name(i), chain.link_name(i));
        match row.placement {
            Placement::Dh(dh) => {
                let [a, alpha, d, theta] = [dh.a, dh.alpha, dh.d, dh.theta].map(short_number);
                // Writing into a String cannot fail.
                let _ = writeln!(
                    text,
                    "{:<4} {kind:<10} {a:<10} {alpha:<12} {d:<10} {theta:<12} {mass:<10} {names}",
                    i + 1
                );
            }
            Placement::Origin(origin) => origin_rows.push((i, kind, origin, mass, names)),
        }
    }
    if !origin_rows.is_empty() {
        if has_dh {
            text.push('\n');
        }
        text.push_str(
            "Rows placed as URDF joints: T = Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll), then the joint about or along axis.\n",
        );
        text.push_str(
            "row  type       xyz (m)                   rpy (rad)                 axis             mass (kg)  joint → link\n",
        );
        for (i, kind, origin, mass, names) in origin_rows {
            let triple = |v: [f64; 3]| v.map(short_number).join(" ");
            let (xyz, rpy, axis) = (triple(origin.xyz), triple(origin.rpy), triple(origin.axis));
            let _ = writeln!(text, "{:<4} {kind:<10} {xyz:<25} {rpy:<25} {axis:<16} {mass:<10} {names}", i + 1);
        }
    }
    let screws: Vec<String> = chain
        .joints()
        .filter_map(|joint| match joint.variable {
            Variable::Screw { pitch } => {
                Some(format!("`{}` {} m/rad", chain.joint_name(joint.row_index), short_number(pitch)))
            }
            Variable::Angle | Variable::Displacement => None,
        })
        .collect();
    if !screws.is_empty() {
        let _ = writeln!(text, "\nHelical joints turn by q and advance pitch · q along z: {}.", screws.join(", "));
    }
    text
}

/// What `eomgen check` prints: name, convention, joints (and their names), rows, total mass, gravity (followed by
/// `gravity_note`, where the gravity was taken rather than read), whether the chain is planar
/// (and if not, which row makes it spatial, [`check_planar`]) and its API.
pub fn summary(chain: &Chain, gravity_note: &str) -> String {
    let total_mass: f64 = chain.rows.iter().filter_map(|row| row.link).map(|link| link.mass).sum();
    let [gx, gy, gz] = chain.gravity;
    let convention = if chain.has_dh_rows() {
        format!("{}: {}", chain.convention.name(), chain.convention.formula())
    } else {
        "none: every row is placed as a URDF joint, Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll), then its axis".to_owned()
    };
    let planar = match check_planar(chain) {
        Ok(()) => "yes".to_owned(),
        Err(not_planar) => format!("no ({not_planar})"),
    };
    format!(
        "robot       {}\nconvention  {convention}\ndof         {} ({})\njoints      {}\nrows        {} ({})\n\
         total mass  {} kg\ngravity     [{gx}, {gy}, {gz}] m/s²{gravity_note}\nplanar      {planar}\napi         {}\n",
        chain.name,
        chain.dof(),
        joint_letters(chain, false),
        chain.joint_names().join(", "),
        chain.rows.len(),
        joint_letters(chain, true),
        short_number(total_mass),
        chain.api.name(),
    )
}

/// The rows' joint kinds as letters, `"R R"`; with `with_fixed`, fixed rows too (`"F P R R"`).
pub fn joint_letters(chain: &Chain, with_fixed: bool) -> String {
    let letters: Vec<String> = chain
        .rows
        .iter()
        .filter(|row| with_fixed || row.kind.variable().is_some())
        .map(|row| row.kind.letter().to_string())
        .collect();
    letters.join(" ")
}

/// A number for people: six significant digits, no trailing zeros (`1.5708`, `0.0000983294`).
pub fn short_number(value: f64) -> String {
    let rounded: f64 = format!("{value:.5e}").parse().unwrap_or(value);
    rounded.to_string()
}

/// What `eomgen check` adds for a URDF: the chain chosen, and the joints locked and the links
/// lumped off it.
pub fn urdf_summary(reading: &Reading) -> String {
    let (base, tip) = &reading.ends;
    let mut text = format!("{} chain  {base} → {tip}\n", reading.format);
    let listed = |pairs: &[(String, String)]| {
        pairs.iter().map(|(name, on)| format!("{name} (on {on})")).collect::<Vec<_>>().join(", ")
    };
    if !reading.locked.is_empty() {
        let _ = writeln!(text, "locked at 0 {}", listed(&reading.locked));
    }
    if !reading.lumped.is_empty() {
        let _ = writeln!(text, "lumped      {}", listed(&reading.lumped));
    }
    if !reading.ignored.is_empty() {
        let _ = writeln!(text, "not read    {} (no part of the rigid-body dynamics)", reading.ignored.join(", "));
    }
    text
}

/// What the gravity line of `eomgen check`'s [`summary`] adds for a URDF that gives none.
pub fn urdf_gravity_note(reading: &Reading) -> &'static str {
    if reading.default_gravity {
        " taken: a URDF gives none, and ROS's frames are z up (REP 103); --gravity sets it"
    } else {
        ""
    }
}
