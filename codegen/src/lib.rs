//! eomgen's generator: robot description → numeric chain → symbolic equations → Rust module.
//!
//! See `ARCHITECTURE.md` at the repository root for the data flow and which module owns which
//! step. The command line (`src/main.rs`) and the `build.rs` API ([`Config`]) are thin shells
//! over the functions here.

pub mod config;
pub mod derive;
pub mod description;
pub mod emit;
pub mod equations;
pub mod error;
pub mod evaluate;
pub mod expr;
pub mod functions;
pub mod poly;

use std::path::Path;

use eomgen_runtime::chain::{Chain, Convention, JointKind};

pub use config::Config;
pub use derive::Model;
pub use description::{load, parse};
pub use emit::Scalar;
pub use error::Error;

/// The generated Rust module of `chain`, formatted, as the bytes to write. `description` is the
/// file it came from; only its file name goes into the header, so the output does not depend on
/// where the checkout lives.
pub fn generate(chain: &Chain, description: &Path, scalar: Scalar) -> String {
    let model = Model::derive(chain);
    let functions = functions::functions(&model);
    let source = description.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    emit::module(&functions, &chain.name, model.dof(), chain.rows.len(), scalar, &source, &summary(chain))
}

/// A few lines that say what the chain is: its joints and its DH table.
pub fn summary(chain: &Chain) -> String {
    let convention = match chain.convention {
        Convention::Standard => "standard (distal) DH: T = Rz(theta) Tz(d) Tx(a) Rx(alpha)",
        Convention::Modified => "modified (proximal) DH: T = Rx(alpha) Tx(a) Rz(theta) Tz(d)",
    };
    let letters: Vec<&str> = chain
        .rows
        .iter()
        .map(|row| match row.kind {
            JointKind::Revolute => "R",
            JointKind::Prismatic => "P",
            JointKind::Fixed => "F",
        })
        .collect();
    let [gx, gy, gz] = chain.gravity;
    let mut text = format!(
        "Robot `{}`: {} joint variables ({}), {}.\nGravity [{gx}, {gy}, {gz}] m/s² in the base frame.\n\n",
        chain.name,
        chain.dof(),
        letters.join(" "),
        convention
    );
    text.push_str("row  type       a (m)      alpha (rad)  d (m)      theta (rad)  mass (kg)\n");
    for (i, row) in chain.rows.iter().enumerate() {
        let kind = match row.kind {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
            JointKind::Fixed => "fixed",
        };
        let mass = row.link.map_or("-".to_string(), |link| format!("{}", link.mass));
        let dh = row.dh;
        text.push_str(&format!(
            "{:<4} {:<10} {:<10} {:<12} {:<10} {:<12} {}\n",
            i + 1,
            kind,
            dh.a,
            dh.alpha,
            dh.d,
            dh.theta,
            mass
        ));
    }
    text
}
