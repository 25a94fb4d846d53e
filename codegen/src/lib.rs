//! eomgen's generator: robot description → numeric chain → symbolic equations → Rust module.
//!
//! See `ARCHITECTURE.md` at the repository root for the data flow and which module owns which
//! step. The command line (`src/main.rs`) and the `build.rs` API ([`Config`]) are thin shells
//! over the functions here.

pub mod description;
pub mod error;

pub use description::{load, parse};
pub use error::Error;
