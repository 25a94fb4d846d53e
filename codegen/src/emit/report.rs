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

use eomgen_runtime::chain::Chain;
use eomgen_runtime::reference::check_planar;

/// The chain's joints and DH table, as the generated file's header and `eomgen equations`
/// print them.
pub fn table(chain: &Chain) -> String {
    let [gx, gy, gz] = chain.gravity;
    let mut text = format!(
        "Robot `{}`: {} joint variables ({}), {} DH: T = {}.\nGravity [{gx}, {gy}, {gz}] m/s² in the base frame.\n\n",
        chain.name,
        chain.dof(),
        joint_letters(chain, true),
        chain.convention.name(),
        chain.convention.formula(),
    );
    text.push_str("row  type       a (m)      alpha (rad)  d (m)      theta (rad)  mass (kg)\n");
    for (i, row) in chain.rows.iter().enumerate() {
        let kind = row.kind.name();
        let mass = row.link.map_or("-".to_string(), |link| short_number(link.mass));
        let dh = row.dh;
        let [a, alpha, d, theta] = [dh.a, dh.alpha, dh.d, dh.theta].map(short_number);
        // Writing into a String cannot fail.
        let _ = writeln!(text, "{:<4} {kind:<10} {a:<10} {alpha:<12} {d:<10} {theta:<12} {mass}", i + 1);
    }
    text
}

/// What `eomgen check` prints: name, convention, joints, rows, total mass, gravity, whether the
/// chain is planar (and if not, which row makes it spatial, [`check_planar`]) and its API.
pub fn summary(chain: &Chain) -> String {
    let total_mass: f64 = chain.rows.iter().filter_map(|row| row.link).map(|link| link.mass).sum();
    let [gx, gy, gz] = chain.gravity;
    let planar = match check_planar(chain) {
        Ok(()) => "yes".to_owned(),
        Err(not_planar) => format!("no ({not_planar})"),
    };
    format!(
        "robot       {}\nconvention  {}: {}\ndof         {} ({})\nrows        {} ({})\n\
         total mass  {} kg\ngravity     [{gx}, {gy}, {gz}] m/s²\nplanar      {planar}\napi         {}\n",
        chain.name,
        chain.convention.name(),
        chain.convention.formula(),
        chain.dof(),
        joint_letters(chain, false),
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
