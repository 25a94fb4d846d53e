//! Balancing by LQR on the generated derivatives: a cart-pole kept upright, and a PUMA 560 held
//! at a pose, each linearised by `eomgen_runtime::linearise` from its module's
//! `forward_dynamics_derivatives` and controlled at 1 kHz.
//!
//! ```text
//! cargo run --example balance [-- OUT_DIR] [--short]
//! ```
//!
//! 1. The cart-pole (`robots/cart_pole.toml`, a planar P R chain): linearised at the upright,
//!    sampled by zero-order hold at 1 ms, an LQR gain for the cart force from the discrete
//!    algebraic Riccati equation; the nonlinear closed loop simulated by RK4 at 1 kHz from the
//!    pole 0.25 rad off upright, the force sampled and held.
//! 2. The PUMA 560 (`robots/puma560.toml`, spatial): LQR about a held pose, gravity compensated
//!    by `gravity(q0)`, from 0.05 rad off at every joint; the simulation keeps the model's
//!    friction (the linearisation has its viscous part; Coulomb's is constant away from rest).
//!
//! Writes `balance.svg`, `balance_cart_pole.csv` and `balance_puma.csv` into OUT_DIR
//! (`target/experiments` by default), samples every 10 ms (50 ms with `--short`).

#[path = "support/balance.rs"]
mod balance;
#[path = "support/figures.rs"]
mod figures;

fn main() -> std::process::ExitCode {
    figures::main(balance::run)
}
